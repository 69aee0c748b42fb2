"""Pose, equilibrium, orbits, phase portraits and the linearisation of a
wheelset with real profiles: the bicone's API (``position``, ``orbit``,
``phase_portrait``, ``linearise``) on the 3D contact with yaw.

The numerics are the C core's (``csrc/ws_yaw.c``: the contact, the no-slip
rates, the motion with located contact jumps); this module composes those
calls.  State ``(y, psi)``; the roll ``theta`` and the centre's height are
solved so that both wheels touch their rails.  :class:`ProfileWheelset`
delegates to the functions here.
"""
import math
import os
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass

import numpy as np

from . import _core
from ._errors import as_float_array, integer, real_scalar
from ._profile_motion import _amplitudes, _pose, _raise_bad, _tolerances, _why, contact, \
    jump_fields, wavelength

__all__ = ["ProfileEquilibrium", "ProfileOrbit", "ProfilePhasePortrait",
           "ProfileLinearisation"]

#: half-width of the lateral range searched for the equilibrium and its branch [m]
EQ_SEARCH = 0.008
#: most samples of one orbit
N_MAX = 10_000_000


def _S(a):
    a = np.asarray(a, dtype=float)
    return a[()] if a.ndim == 0 else a


# ------------------------------------------------------------------ position
def position(pw, y, psi):
    """``(roll, z)`` solved for contact at poses ``(y, psi)``; see
    :meth:`ProfileWheelset.position`."""
    c = contact(pw, y, psi)
    return _S(c.roll), _S(c.z)


# --------------------------------------------------------------- equilibrium
@dataclass(frozen=True)
class ProfileEquilibrium:
    """The centred equilibrium of a profile wheelset: steady rolling at zero yaw.

    Attributes
    ----------
    y : float
        Lateral position of the equilibrium [m]: where the zero-yaw yaw
        rate vanishes (``delta_r(y) = 0``); exactly 0 for a mirror-symmetric
        pair.
    roll, z : float
        Roll [rad] and height of the centre [m] there.
    branch : (float, float)
        The zero-yaw interval of ``y`` around ``y`` between the nearest
        contact jumps [m] (the ends of the search range, ``y +- 8 mm``,
        where there is none): the smooth piece of the field that holds the
        equilibrium.
    smooth : bool
        ``False`` where the equilibrium lies at a contact jump (``delta_r``
        changes sign by jumping): the field is discontinuous there and has
        no linearisation.
    symmetric : bool
        ``True`` for a mirror-symmetric pair (equilibrium at 0 exactly).
    """
    y: float
    roll: float
    z: float
    branch: tuple
    smooth: bool
    symmetric: bool


def _mirror_symmetric(pw):
    """Whether the placed points of the right wheel/rail are the left's mirrored exactly."""
    (xwl, rwl), (xwr, rwr), (xrl, zrl), (xrr, zrr) = pw._pts
    return (xwl.shape == xwr.shape and xrl.shape == xrr.shape
            and np.array_equal(xwl, -xwr[::-1]) and np.array_equal(rwl, rwr[::-1])
            and np.array_equal(xrl, -xrr[::-1]) and np.array_equal(zrl, zrr[::-1]))


def _yaw_rate0(pw, y):
    """dpsi/dt at zero yaw and v = 1 for an array of y, NaN where the contact fails."""
    y = np.ascontiguousarray(np.atleast_1d(np.asarray(y, float)))
    _, r, st = _core.ycontact(pw._pair, y, np.zeros_like(y), np.ones_like(y))
    out = r[:, 0].copy()
    out[st < 0] = np.nan
    return out


def _ydot_per_psi_sign(pw, y0):
    _, r, st = _core.ycontact(pw._pair, np.array([y0, y0]), np.array([1e-4, -1e-4]),
                              np.ones(2))
    if np.any(st < 0):
        raise ValueError(f"no contact near the equilibrium y = {y0:.6g} m: {_why(st[st < 0][0])}")
    return math.copysign(1.0, r[0, 3] - r[1, 3])


def bracketed_root(f, a, b, fa=None, fb=None, *, xtol=1e-16, maxiter=200):
    """A root of the scalar function ``f`` in ``[a, b]``, ``f(a) f(b) <= 0``.

    Brent's method (inverse quadratic interpolation, secant, bisection when
    they do not shrink the bracket fast enough), in the form of SciPy's
    ``brentq``: it converges also where ``f`` jumps across zero (a contact
    jump; the root is then the jump).  Stops when the bracket is below
    ``xtol`` plus a few ulps.  (SciPy is not a dependency of the package.)
    """
    rtol = 4 * np.finfo(float).eps
    xpre, xcur = float(a), float(b)
    fpre = float(f(xpre)) if fa is None else float(fa)
    fcur = float(f(xcur)) if fb is None else float(fb)
    if not (math.isfinite(fpre) and math.isfinite(fcur)) or fpre * fcur > 0:
        raise ValueError(f"no sign change of the function on [{a:.17g}, {b:.17g}]")
    if fpre == 0:
        return xpre
    if fcur == 0:
        return xcur
    xblk = fblk = spre = scur = 0.0
    for _ in range(maxiter):
        if fpre != 0 and fcur != 0 and (fpre < 0) != (fcur < 0):
            xblk, fblk = xpre, fpre
            spre = scur = xcur - xpre
        if abs(fblk) < abs(fcur):
            xpre, xcur, xblk = xcur, xblk, xcur
            fpre, fcur, fblk = fcur, fblk, fcur
        delta = 0.5 * (xtol + rtol * abs(xcur))
        sbis = 0.5 * (xblk - xcur)
        if fcur == 0 or abs(sbis) < delta:
            return xcur
        if abs(spre) > delta and abs(fcur) < abs(fpre):
            if xpre == xblk:        # secant
                stry = -fcur * (xcur - xpre) / (fcur - fpre)
            else:                   # inverse quadratic interpolation
                dpre = (fpre - fcur) / (xpre - xcur)
                dblk = (fblk - fcur) / (xblk - xcur)
                stry = -fcur * (fblk * dblk - fpre * dpre) / (dblk * dpre * (fblk - fpre))
            if 2 * abs(stry) < min(abs(spre), 3 * abs(sbis) - delta):
                spre, scur = scur, stry
            else:
                spre = scur = sbis
        else:
            spre = scur = sbis
        xpre, fpre = xcur, fcur
        xcur += scur if abs(scur) > delta else (delta if sbis > 0 else -delta)
        fcur = float(f(xcur))
        if not math.isfinite(fcur):
            raise ValueError(f"the function is not finite at {xcur:.17g}")
    return xcur


def equilibrium(pw):
    """The centred equilibrium; cached on the wheelset.  See
    :meth:`ProfileWheelset.equilibrium`."""
    eq = getattr(pw, "_equilibrium_cache", None)
    if eq is not None:
        return eq
    sym = _mirror_symmetric(pw)
    grid = np.linspace(-EQ_SEARCH, EQ_SEARCH, 1601)
    cg = pw.contact_geometry(grid)
    cg_jumps = np.unique(cg.jumps)
    f = lambda y: _yaw_rate0(pw, y)[0]
    if sym:
        y_eq = 0.0
        smooth = not np.any(np.abs(cg_jumps) < 1e-9)
    else:
        # a centre needs (d ydot / d psi) (d psidot / d y) < 0
        sa = _ydot_per_psi_sign(pw, 0.0)

        def centre_bracket(fg):
            ok = np.isfinite(fg[:-1]) & np.isfinite(fg[1:])
            down = np.flatnonzero(ok & (sa * fg[:-1] > 0) & (sa * fg[1:] <= 0))
            return (int(down[np.argmin(np.abs(0.5 * (grid[down] + grid[down + 1])))])
                    if down.size else None)

        # The zero-yaw yaw rate has the sign of -delta_r (the wheel rolling on
        # the larger radius runs ahead), so the zero-yaw table already computed
        # points to the bracket; the 3D rates are evaluated at its two ends
        # only, and on the whole grid where they do not confirm it.
        i = centre_bracket(-cg.delta_r)
        fi = _yaw_rate0(pw, grid[[i, i + 1]]) if i is not None else None
        if i is None or not (sa * fi[0] > 0 and sa * fi[1] <= 0):
            fg = _yaw_rate0(pw, grid)
            i = centre_bracket(fg)
            if i is None:
                raise ValueError("no stable centre: the zero-yaw yaw rate (delta_r) does not "
                                 f"change sign towards the centre within +-{EQ_SEARCH * 1e3:g} "
                                 "mm (a profile pair that steers the wheelset to a flange)")
            fi = fg[[i, i + 1]]
        a, b = float(grid[i]), float(grid[i + 1])
        y_eq = bracketed_root(f, a, b, fi[0], fi[1])
        # at a jump, delta_r changes sign by jumping: the root is the jump
        near = cg_jumps[np.abs(cg_jumps - y_eq) < 1e-8]
        smooth = near.size == 0
        if not smooth:
            y_eq = float(near[0])
    lo = cg_jumps[cg_jumps < y_eq - 1e-9]
    hi = cg_jumps[cg_jumps > y_eq + 1e-9]
    branch = (float(lo.max()) if lo.size else y_eq - EQ_SEARCH,
              float(hi.min()) if hi.size else y_eq + EQ_SEARCH)
    c = contact(pw, y_eq, 0.0)
    if np.any(c.flange):
        ang = float(np.degrees(np.max(c.contact_angle)))
        raise ValueError(f"the equilibrium y = {y_eq:.6g} m lies in flange contact (contact "
                         f"angle {ang:.3g} degrees): the pair steers the wheelset onto a flange, "
                         "where the single-point kinematic model ends")
    eq = ProfileEquilibrium(y=float(y_eq), roll=float(c.roll), z=float(c.z), branch=branch,
                            smooth=bool(smooth), symmetric=bool(sym))
    pw._equilibrium_cache = eq
    return eq


def centre_start(pw, y_max):
    """``y_eq + y_max``: the start of the orbit of amplitude ``y_max``."""
    y_eq = equilibrium(pw).y
    return y_max if y_eq == 0.0 else y_eq + y_max


# ------------------------------------------------------------------- orbits
@dataclass(frozen=True, repr=False)
class ProfileOrbit:
    """One closed orbit of a profile wheelset in the ``(y, psi)`` plane.

    Attributes
    ----------
    y, psi : ndarray, shape (n,)
        The orbit once round from ``(y_start, 0)``, equally spaced in the
        distance travelled (the first point is not repeated) [m], [rad].
    s : ndarray, shape (n,)
        Distance along the track of each sample from the start [m].
    roll, z : ndarray, shape (n,)
        Roll [rad] and height of the centre [m] solved for contact.
    y_max : float
        Amplitude: ``y_start - y_eq`` [m].
    y_eq : float
        The equilibrium's lateral position (:meth:`ProfileWheelset.equilibrium`) [m].
    y_start, y_min : float
        The two lateral turning points (``psi = 0``) [m]; ``y_min`` is
        ``y_eq - y_max`` only for a symmetric pair.
    psi_max, psi_min : float
        Largest and smallest yaw on the orbit [rad], located to 1e-6 of
        the wavelength in ``s`` (about 1e-11 relative in ``psi``).
    wavelength : float
        Track length of one cycle [m].
    jump_s, jump_y, jump_psi : ndarray
        Distance from the start [m] and pose of each contact jump once round.
    jump_wheel : ndarray of int
        The wheel whose contact jumps (0 left, 1 right).
    jump_from, jump_to : ndarray
        Contact point on that wheel before / after, in its profile
        coordinates [m].
    """
    y: np.ndarray
    psi: np.ndarray
    s: np.ndarray
    roll: np.ndarray
    z: np.ndarray
    y_max: float
    y_eq: float
    y_start: float
    y_min: float
    psi_max: float
    psi_min: float
    wavelength: float
    jump_s: np.ndarray
    jump_y: np.ndarray
    jump_psi: np.ndarray
    jump_wheel: np.ndarray
    jump_from: np.ndarray
    jump_to: np.ndarray

    def __repr__(self):
        return (f"ProfileOrbit(n={self.y.size}, y_max={self.y_max:.6g} m, "
                f"psi_max={self.psi_max:.6g} rad, wavelength={self.wavelength:.6g} m, "
                f"{self.jump_s.size} contact jumps)")


def _run(pw, y0, s, rtol, atol, max_jumps):
    x, tab, lam, jumps, st = _core.ysimulate(pw._pair, float(y0), 0.0,
                                             np.ascontiguousarray(s, dtype=float),
                                             rtol, atol, max_jumps)
    if st < 0:
        raise ValueError(f"no kinematic orbit through y = {y0:.6g} m, psi = 0: {_why(st)}")
    return x, tab, lam, jumps


def _psi_extremes(pw, y0, lam, s, psi, rtol, atol, max_jumps):
    """Largest and smallest yaw along the orbit from samples ``(s, psi)`` over
    one wavelength: zoom on both at once, 257 samples over +-2 spacings, 128
    times finer each pass, until the spacing is below 1e-6 of the wavelength
    (psi is smooth, or has a corner at a jump; a quadratic extreme is then
    found to about 1e-11 relative).  Each pass is one call of the motion."""
    ds = 2.0 * lam / s.size
    at = [float(s[np.argmax(psi)]), float(s[np.argmin(psi)])]
    best = [float(psi.max()), float(psi.min())]
    while ds > 1e-6 * lam:
        grids = [c + np.linspace(-ds, ds, 257) for c in at]
        order = np.argsort([at[0], at[1]])
        grid = np.concatenate([grids[i] for i in order])
        if np.any(np.diff(grid) < 0):      # the two windows overlap: zoom one at a time
            grid = np.sort(grid)
        x, _, _, _ = _run(pw, y0, grid, rtol, atol, max_jumps)
        for k, sg in ((0, 1.0), (1, -1.0)):
            inwin = np.abs(grid - at[k]) <= ds
            i = np.flatnonzero(inwin)[np.argmax(sg * x[inwin, 1])]
            at[k], best[k] = float(grid[i]), float(x[i, 1])
        ds /= 128.0
    return best[0], best[1]


def orbit(pw, n=256, *, y_max, rtol=1e-10, atol=1e-13, max_jumps=1000):
    """The closed orbit of amplitude ``y_max``; see :meth:`ProfileWheelset.orbit`."""
    n = integer(n, "n", 1, N_MAX)
    ym = _amplitudes(y_max)
    if ym.ndim:
        raise TypeError("orbit() takes one amplitude y_max; use phase_portrait() for many")
    a = float(ym)
    rtol, atol, max_jumps = _tolerances(rtol, atol, max_jumps)
    eq = equilibrium(pw)
    lam, ymin, _ = wavelength(pw, a, rtol=rtol, atol=atol, max_jumps=max_jumps, full=True)
    lam, ymin = float(lam), float(ymin)
    y0 = centre_start(pw, a)
    s = np.linspace(0.0, lam, n, endpoint=False)
    # one run: the samples, a coarse grid for the extremes, and the end of the
    # cycle (so that every jump once round is reported)
    coarse = np.linspace(0.0, lam, 129)
    run = np.concatenate([s, coarse])
    order = np.argsort(run, kind="stable")
    x, tab, _, jumps = _run(pw, y0, run[order], rtol, atol, max_jumps)
    back = np.empty_like(order)
    back[order] = np.arange(order.size)
    xs, ts, xc = x[back[:n]], tab[back[:n]], x[back[n:]]
    pmax, pmin = _psi_extremes(pw, y0, lam, coarse[:-1], xc[:-1, 1], rtol, atol, max_jumps)
    jumps = jumps[jumps[:, 0] < lam]
    j = jump_fields(pw, jumps)
    return ProfileOrbit(
        y=xs[:, 0].copy(), psi=xs[:, 1].copy(), s=s, roll=ts[:, 0].copy(),
        z=ts[:, 1] - pw._zc0, y_max=a, y_eq=eq.y, y_start=y0, y_min=ymin,
        psi_max=pmax, psi_min=pmin, wavelength=lam,
        jump_s=j["s"], jump_y=j["y"], jump_psi=j["psi"], jump_wheel=j["wheel"],
        jump_from=j["from"], jump_to=j["to"])


def orbit_samples(pw, amplitudes, n, *, workers=None, rtol=1e-10, atol=1e-13, max_jumps=1000):
    """For each amplitude, ``(s, y, psi, roll, wavelength)`` of the orbit once
    round at ``n`` samples, without the refinement of the extremes (for
    :func:`wheelset.compare`); on threads (the core releases the GIL)."""
    amps = _amplitudes(amplitudes).ravel()
    lams = np.atleast_1d(wavelength(pw, amps, rtol=rtol, atol=atol, max_jumps=max_jumps))

    def one(k):
        lam = float(lams[k])
        s = np.linspace(0.0, lam, n, endpoint=False)
        x, tab, _, _ = _run(pw, centre_start(pw, float(amps[k])), s, rtol, atol, max_jumps)
        return s, x[:, 0].copy(), x[:, 1].copy(), tab[:, 0].copy(), lam

    nw = min(workers or os.cpu_count() or 1, amps.size)
    if nw <= 1:
        return [one(k) for k in range(amps.size)]
    with ThreadPoolExecutor(nw) as ex:
        return list(ex.map(one, range(amps.size)))


@dataclass(frozen=True, repr=False)
class ProfilePhasePortrait:
    """Several closed orbits of a profile wheelset in the ``(y, psi)`` plane.

    Attributes
    ----------
    y, psi, s : ndarray, shape (m, n)
        Row ``i`` is the orbit of amplitude ``y_max[i]`` once round (as
        :attr:`ProfileOrbit.y`, ``psi``, ``s``).
    y_max, wavelength, psi_max : ndarray, shape (m,)
        Amplitude [m], wavelength [m] and largest yaw [rad] of each orbit.
    orbits : list of ProfileOrbit
        The rows as orbits (with roll, height and contact jumps).
    """
    y: np.ndarray
    psi: np.ndarray
    s: np.ndarray
    y_max: np.ndarray
    wavelength: np.ndarray
    psi_max: np.ndarray
    orbits: list

    def __repr__(self):
        return (f"ProfilePhasePortrait(m={self.y.shape[0]}, n={self.y.shape[1]}, "
                f"y_max={np.array2string(self.y_max, precision=4, threshold=6)})")


def phase_portrait(pw, amplitudes, n=256, *, workers=None, rtol=1e-10, atol=1e-13,
                   max_jumps=1000):
    """Orbits of several amplitudes on threads; see :meth:`ProfileWheelset.phase_portrait`."""
    amps = _amplitudes(amplitudes).ravel()
    if amps.size == 0:
        raise ValueError("amplitudes must hold at least one amplitude")
    n = integer(n, "n", 1, N_MAX)
    if workers is not None:
        workers = integer(workers, "workers", 1, 1024)
    rtol, atol, max_jumps = _tolerances(rtol, atol, max_jumps)
    equilibrium(pw)       # once, before the threads share the cache

    def one(a):
        return orbit(pw, n, y_max=float(a), rtol=rtol, atol=atol, max_jumps=max_jumps)

    nw = min(workers or os.cpu_count() or 1, amps.size)
    if nw <= 1:
        orbits = [one(a) for a in amps]
    else:
        # the core's ywavelength and ysimulate release the GIL
        with ThreadPoolExecutor(nw) as ex:
            orbits = list(ex.map(one, amps))
    return ProfilePhasePortrait(
        y=np.stack([o.y for o in orbits]), psi=np.stack([o.psi for o in orbits]),
        s=np.stack([o.s for o in orbits]), y_max=amps.copy(),
        wavelength=np.array([o.wavelength for o in orbits]),
        psi_max=np.array([o.psi_max for o in orbits]), orbits=orbits)


# ------------------------------------------------------------ linearisation
@dataclass(frozen=True)
class ProfileLinearisation:
    """The linear field of a profile wheelset at its centred equilibrium.

    ``dy/dt = a psi`` and ``dpsi/dt = b (y - y_eq)`` for small ``psi`` and
    ``y - y_eq`` inside ``y_range`` (physical time).

    Attributes
    ----------
    v : float
        Forward speed [m/s].
    y_eq : float
        Equilibrium lateral position [m].
    a : float
        ``d(dy/dt)/dpsi`` [m/s per rad].
    b : float
        ``d(dpsi/dt)/dy`` [rad/s per m].
    omega : float
        ``sqrt(-a b)`` [rad/s], the small-amplitude angular frequency.
    wavelength : float
        ``2 pi |v| / omega`` [m].
    conicity : float
        The equivalent conicity it implies, ``(omega / v)^2 r0 e0``.
    roll_slope : float
        ``d theta / d y`` at the equilibrium [rad/m]; with it the bicone's
        (54)-(55) in ``(psi, theta)``: ``a01 = b / roll_slope``,
        ``b10 = a roll_slope``.
    a01, b10 : float
        Those two [1/s].
    y_range : (float, float)
        The zero-yaw branch of the contact that holds the equilibrium,
        between the nearest contact jumps [m]: the linear field holds for
        orbits inside it only (for S1002/60E1 1:40, ``|y| < 0.2259 mm``).
    step : float
        Half-width in ``y`` of the finite-difference stencil [m].
    error : float
        Estimated relative error of ``omega`` from the differencing (not
        that of the contact geometry): the change of the
        Richardson-combined differences between steps ``(2h, h)`` and
        ``(h, h/2)``.
    """
    v: float
    y_eq: float
    a: float
    b: float
    omega: float
    wavelength: float
    conicity: float
    roll_slope: float
    a01: float
    b10: float
    y_range: tuple
    step: float
    error: float


def _richardson(fun, x0, h):
    """Central differences at steps 2h, h and h/2, each pair combined to
    O(h^4) by a Richardson step; returns the finer combination and its
    change from the coarser one (an error estimate)."""
    xs = x0 + np.array([2 * h, -2 * h, h, -h, 0.5 * h, -0.5 * h])
    f = fun(xs)
    d0 = (f[0] - f[1]) / (4 * h)
    d1 = (f[2] - f[3]) / (2 * h)
    d2 = (f[4] - f[5]) / h
    r1 = (4.0 * d1 - d0) / 3.0
    r2 = (4.0 * d2 - d1) / 3.0
    return float(r2), float(abs(r2 - r1))


def linearise(pw, v):
    """Linear coefficients at the equilibrium; see :meth:`ProfileWheelset.linearise`."""
    v = real_scalar(v, "v")
    if v == 0:
        raise ValueError("v must be non-zero (the rates scale with v; at rest nothing moves)")
    eq = equilibrium(pw)
    if not eq.smooth:
        raise ValueError(f"the equilibrium y = {eq.y:.6g} m lies at a contact jump: the "
                         "field is discontinuous there and has no linearisation")
    lo, hi = eq.branch
    width = min(eq.y - lo, hi - eq.y)
    h = min(1e-5, 0.05 * width)
    if h < 1e-9:
        raise ValueError(f"the smooth branch around the equilibrium is too narrow "
                         f"({width:.3g} m) for a linearisation")
    k = 1e-4

    def rates_at(y, psi):
        y, psi = _pose(y, psi)
        _, r, st = _core.ycontact(pw._pair, np.ascontiguousarray(y.ravel()),
                                  np.ascontiguousarray(psi.ravel()),
                                  np.full(y.size, v))
        _raise_bad(st, y, psi, "rolling rate")
        return r

    a, ea = _richardson(lambda p: rates_at(eq.y, p)[:, 3], 0.0, k)
    b, eb = _richardson(lambda y: rates_at(y, 0.0)[:, 0], eq.y, h)
    sig, _ = _richardson(lambda y: contact(pw, y, 0.0).roll, eq.y, h)
    if sig == 0:
        raise ValueError("the roll does not change with y at the equilibrium")
    if not a * b < 0:
        raise ValueError(f"the equilibrium y = {eq.y:.6g} m is not a centre (a b = {a * b:.3g}"
                         " >= 0): no oscillation")
    omega = math.sqrt(-a * b)
    err = 0.5 * (ea / abs(a) + eb / abs(b))
    return ProfileLinearisation(
        v=v, y_eq=eq.y, a=a, b=b, omega=omega, wavelength=2 * math.pi * abs(v) / omega,
        conicity=(omega / v) ** 2 * pw.r0 * pw.e0, roll_slope=sig, a01=b / sig, b10=a * sig,
        y_range=(lo, hi), step=h, error=err)
