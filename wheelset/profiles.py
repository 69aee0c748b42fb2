"""Wheel and rail profiles: the built-in standard shapes, points, files.

A profile is a single-valued curve ``height(lateral)`` sampled as points, in SI
units (metres), with a fixed frame per kind:

*Wheel* (:class:`Wheel`), in the wheel's own profile plane:
    ``lateral`` from the taping line (the nominal running circle), **positive
    towards the field side** (the wheel's outer face), so the flange lies at
    negative lateral; ``height`` is the increase of the wheel *radius* over the
    taping-line radius (positive towards the flange tip): ``height(0) == 0``.

*Rail* (:class:`Rail`), in the rail's own plane, not inclined:
    ``lateral`` from the rail's reference (the head's centre line for
    :func:`rail_60e1`), **positive towards the field side** (the gauge face at
    negative lateral); ``height`` upwards, 0 at the top of the head.

Placing the profiles on a wheelset and a track (flange-back spacing, gauge,
inclination) is a separate step; this module only holds the curves.

The built-in profiles (:func:`s1002`, :func:`rail_60e1`, :func:`cone`,
:func:`circle`) are sampled from their exact definitions at every segment
junction and at most 0.1 mm of arc length apart in between (so steep parts get
proportionally finer lateral spacing), the spacing halving four times towards
each junction.  A C2 cubic interpolating spline through the points then
reproduces the arcs and straight parts to 1.1e-8 m (60E1) and 6e-8 m (S1002,
whose published coefficients themselves leave a 1.2e-7 m step at s = -35 mm;
within 0.01 mm of its back face, where the R20.5 arc turns vertical, the error
grows to 1.4e-5 m, out of any contact's reach); the tests measure it.

Files: :func:`read_wheel` / :func:`read_rail` read the SIMPACK ASCII profile
format (``.prw`` wheel, ``.prr`` rail) and plain two-column text/CSV;
:func:`write_simpack` and :func:`write_csv` write them atomically.
"""
import math
import os
import re
import stat
import tempfile

import numpy as np

__all__ = ["Profile", "Wheel", "Rail", "s1002", "rail_60e1", "cone", "circle",
           "read_wheel", "read_rail", "write_simpack", "write_csv"]

#: largest profile file the readers accept (bytes)
MAX_FILE_BYTES = 50 * 1024 * 1024

#: arc-length spacing of the built-in profiles' samples (m)
SAMPLE_SPACING = 0.1e-3

_UNIT_FACTOR = {"m": 1.0, "mm": 1e-3}


# --------------------------------------------------------------------------
# Splines (NumPy only): the natural interpolating cubic and Reinsch's smoothing
# cubic share one banded system.

def _banded_spd_solve(diag0, diag1, diag2, rhs):
    """Solve ``A x = rhs`` for a symmetric positive definite pentadiagonal ``A``.

    ``diag0`` is the main diagonal (length m), ``diag1`` and ``diag2`` the first
    and second super-diagonals (lengths m-1, m-2).  LDL^T without pivoting,
    which is stable for SPD matrices.
    """
    m = diag0.size
    # plain Python floats: the recurrences are sequential, and list indexing is
    # several times faster than NumPy scalar indexing
    a0 = diag0.tolist()
    a1 = diag1.tolist()
    a2 = diag2.tolist()
    dl, l1l, l2l = [0.0] * m, [0.0] * max(m - 1, 0), [0.0] * max(m - 2, 0)
    for i in range(m):
        v = a0[i]
        if i >= 1:
            v -= l1l[i - 1] ** 2 * dl[i - 1]
        if i >= 2:
            v -= l2l[i - 2] ** 2 * dl[i - 2]
        dl[i] = v
        if i + 1 < m:
            w = a1[i]
            if i >= 1:
                w -= l2l[i - 1] * l1l[i - 1] * dl[i - 1]
            l1l[i] = w / v
        if i + 2 < m:
            l2l[i] = a2[i] / v
    # forward (unit lower), diagonal, backward
    z = rhs.astype(np.float64).tolist()
    for i in range(m):
        if i >= 1:
            z[i] -= l1l[i - 1] * z[i - 1]
        if i >= 2:
            z[i] -= l2l[i - 2] * z[i - 2]
    for i in range(m):
        z[i] /= dl[i]
    for i in range(m - 1, -1, -1):
        if i + 1 < m:
            z[i] -= l1l[i] * z[i + 1]
        if i + 2 < m:
            z[i] -= l2l[i] * z[i + 2]
    return np.array(z)


def _reinsch_matrices(x):
    """The banded pieces of Reinsch's formulation for knots ``x``.

    Q (n x n-2) has columns ``1/h[i-1], -1/h[i-1]-1/h[i], 1/h[i]`` at rows
    ``i-1, i, i+1``; R (n-2 x n-2) is tridiagonal with ``(h[i-1]+h[i])/3`` and
    ``h[i]/6``.  The natural cubic spline through ``(x, g)`` has second
    derivatives ``gamma`` (zero at the ends) with ``Q^T g = R gamma``.
    """
    h = np.diff(x)
    qa = 1.0 / h[:-1]                 # row i-1
    qc = 1.0 / h[1:]                  # row i+1
    qb = -qa - qc                     # row i
    r0 = (h[:-1] + h[1:]) / 3.0
    r1 = h[1:-1] / 6.0
    return h, qa, qb, qc, r0, r1


def _qt_times(qa, qb, qc, g):
    return qa * g[:-2] + qb * g[1:-1] + qc * g[2:]


def _q_times(qa, qb, qc, gamma):
    out = np.zeros(gamma.size + 2)
    out[:-2] += qa * gamma
    out[1:-1] += qb * gamma
    out[2:] += qc * gamma
    return out


def _smoothing_solve(x, y, lam, parts):
    """Reinsch's smoothing spline for weight ``lam``: values g and curvatures gamma."""
    h, qa, qb, qc, r0, r1 = parts
    # Q^T Q is pentadiagonal: column i of Q touches rows i-1..i+1
    d0 = r0 + lam * (qa * qa + qb * qb + qc * qc)
    d1 = r1 + lam * (qb[:-1] * qa[1:] + qc[:-1] * qb[1:])
    d2 = lam * (qc[:-2] * qa[2:])
    gamma = _banded_spd_solve(d0, d1, d2, _qt_times(qa, qb, qc, y))
    g = y - lam * _q_times(qa, qb, qc, gamma)
    return g, gamma


def _smooth(x, y, tol):
    """Heights of the smoothing cubic spline whose RMS residual is ``tol``.

    Minimises ``sum (y - g)^2 + lam * integral g''^2`` (Reinsch 1967) and picks
    ``lam`` by bisection on ``log lam`` so that ``sqrt(mean((y - g)^2)) <= tol``
    with the largest such ``lam`` (to 1e-3 relative in ``lam``).  If even the
    straight least-squares line is within ``tol`` the line is returned.
    """
    parts = _reinsch_matrices(x)

    def rms(lam):
        g, _ = _smoothing_solve(x, y, lam, parts)
        return math.sqrt(float(np.mean((y - g) ** 2))), g

    line = np.polyval(np.polyfit(x - x.mean(), y, 1), x - x.mean())
    if math.sqrt(float(np.mean((y - line) ** 2))) <= tol:
        return line
    h = parts[0]
    scale = float(np.mean(h)) ** 3    # balances R (~h) against Q^T Q (~1/h^2)
    lo, hi = math.log(scale) - 60.0, math.log(scale) + 60.0
    r_hi, g_hi = rms(math.exp(hi))
    if r_hi <= tol:
        return g_hi
    g_lo = y.copy()
    while hi - lo > 1e-3:
        mid = 0.5 * (lo + hi)
        r, g = rms(math.exp(mid))
        if r <= tol:
            lo, g_lo = mid, g
        else:
            hi = mid
    return g_lo


# --------------------------------------------------------------------------
# Validation of points

#: profile coordinates beyond this are no wheel or rail (and would overflow
#: the spline's arithmetic) [m]
MAX_COORDINATE = 1000.0
#: largest extent of a built-in cone or circle [m]: wider profiles would only
#: be millions of samples, never touched by a rail
MAX_HALF_WIDTH = 1.0


def _as_points(value, name):
    if isinstance(value, (str, bytes)):
        raise TypeError(f"{name} must be an array of real numbers, not {type(value).__name__}")
    if isinstance(value, np.ma.MaskedArray):
        raise TypeError(f"{name} is a masked array: its mask would be lost; pass "
                        f"{name}.compressed() (both coordinates alike) or {name}.filled(...)")
    try:
        arr = np.asarray(value)
    except ValueError as exc:
        raise ValueError(f"{name} must be a 1-D array of real numbers: {exc}") from None
    if arr.dtype.kind not in "biuf":
        raise TypeError(f"{name} must be an array of real numbers, not dtype {arr.dtype}")
    if arr.ndim != 1:
        raise ValueError(f"{name} must be 1-D, got shape {arr.shape}")
    return np.array(arr, dtype=np.float64)


def _segments_cross(p, q, r, s):
    """Whether segment p-q properly crosses or touches segment r-s (arrays of r, s)."""
    def orient(a, b, c):
        return np.sign((b[..., 0] - a[..., 0]) * (c[..., 1] - a[..., 1])
                       - (b[..., 1] - a[..., 1]) * (c[..., 0] - a[..., 0]))
    o1, o2 = orient(p, q, r), orient(p, q, s)
    o3, o4 = orient(r, s, p), orient(r, s, q)
    return (o1 * o2 <= 0) & (o3 * o4 <= 0) & ~((o1 == 0) & (o2 == 0))


def _first_self_intersection(lat, hgt):
    """(i, j) of the first pair of non-adjacent polyline segments that meet, or None."""
    pts = np.column_stack((lat, hgt))
    n = pts.shape[0]
    if n > 20000:            # O(n^2): only the error path uses it; skip huge inputs
        return None
    for i in range(n - 3):
        j = np.arange(i + 2, n - 1)
        hit = _segments_cross(pts[i], pts[i + 1], pts[j], pts[j + 1])
        if hit.any():
            return i, int(j[np.argmax(hit)])
    return None


def _clean_points(lateral, height, units, smooth):
    if not isinstance(units, str) or units not in _UNIT_FACTOR:
        raise ValueError(f"units must be 'm' or 'mm', got {units!r}")
    lat = _as_points(lateral, "lateral")
    hgt = _as_points(height, "height")
    if lat.size != hgt.size:
        raise ValueError(f"lateral and height must have the same length, got {lat.size} "
                         f"and {hgt.size}")
    for arr, name in ((lat, "lateral"), (hgt, "height")):
        bad = np.nonzero(~np.isfinite(arr))[0]
        if bad.size:
            raise ValueError(f"{name}[{bad[0]}] is {arr[bad[0]]}: profile points must be "
                             "finite (no NaN or inf)")
    f = _UNIT_FACTOR[units]
    lat, hgt = lat * f, hgt * f
    for arr, name in ((lat, "lateral"), (hgt, "height")):
        big = np.nonzero(np.abs(arr) > MAX_COORDINATE)[0]
        if big.size:
            raise ValueError(f"{name}[{big[0]}] is {arr[big[0]]:.6g} m: profile coordinates must "
                             f"be within +-{MAX_COORDINATE:g} m (wrong units?)")
    if lat.size >= 2 and lat[-1] < lat[0]:       # decreasing order: reverse it
        lat, hgt = lat[::-1].copy(), hgt[::-1].copy()
        order_note = " (after reversing the decreasing input order)"
    else:
        order_note = ""
    if lat.size >= 2:
        keep = np.ones(lat.size, dtype=bool)
        keep[1:] = ~((lat[1:] == lat[:-1]) & (hgt[1:] == hgt[:-1]))
        lat, hgt = lat[keep], hgt[keep]
    if lat.size < 5:
        raise ValueError(f"a profile needs at least 5 distinct points, got {lat.size}")
    d = np.diff(lat)
    same = np.nonzero(d == 0)[0]
    back = np.nonzero(d < 0)[0]
    if back.size:
        cross = _first_self_intersection(lat, hgt)
        if cross is not None:
            i, j = cross
            raise ValueError(f"the profile self-intersects: segment {i}-{i + 1} meets "
                             f"segment {j}-{j + 1}{order_note}")
        k = back[0] + 1
        raise ValueError(f"lateral goes back at index {k} ({lat[k]:.9g} m after "
                         f"{lat[k - 1]:.9g} m){order_note}: the profile is not a function "
                         "height(lateral)")
    if same.size:
        k = same[0]
        raise ValueError(f"points {k} and {k + 1} have the same lateral {lat[k]:.9g} m but "
                         f"different heights{order_note}: the profile is not a function "
                         "height(lateral)")
    if smooth is not None:
        try:
            tol = float(smooth)
        except (TypeError, ValueError):
            raise TypeError(f"smooth must be a tolerance in m (a real number), got "
                            f"{smooth!r}") from None
        if not (math.isfinite(tol) and tol > 0):
            raise ValueError(f"smooth must be a finite tolerance > 0 (m), got {smooth!r}")
        hgt = _smooth(lat, hgt, tol)
    return np.ascontiguousarray(lat), np.ascontiguousarray(hgt)


# --------------------------------------------------------------------------
# Profiles

class Profile:
    """A profile curve ``height(lateral)`` as points (m); immutable.

    Use :class:`Wheel` or :class:`Rail`; their docstrings state each frame.

    Parameters
    ----------
    lateral, height : array_like
        The points, in increasing or decreasing lateral order (a decreasing
        order is reversed).  Exact duplicate consecutive points are dropped.
    units : {"m", "mm"}
        Units of ``lateral`` and ``height``.
    name : str
        A description, e.g. ``"S1002 (EN 13715), flange thickness 32.5 mm"``.
    smooth : float, optional
        If given, a tolerance (m): the heights are replaced by a smoothing cubic
        spline's (Reinsch's, with the largest smoothing whose RMS residual is at
        most ``smooth``), for noisy measured data.  Not a default: measured
        points are kept as they are unless you ask.
    source : str, optional
        Where the points came from (a file path, a standard).

    Raises
    ------
    ValueError
        Fewer than 5 points, NaN or inf, a lateral that goes back (not a
        function), two points with the same lateral and different heights, a
        self-intersecting polyline, units other than "m"/"mm"; the message names
        the index.
    """

    kind = "profile"
    __slots__ = ("lateral", "height", "name", "source", "_dims")

    def __init__(self, lateral, height, *, units="m", name="", smooth=None, source=""):
        lat, hgt = _clean_points(lateral, height, units, smooth)
        self._init(lat, hgt, str(name), str(source))

    def _init(self, lat, hgt, name, source):
        lat.flags.writeable = False
        hgt.flags.writeable = False
        object.__setattr__(self, "lateral", lat)
        object.__setattr__(self, "height", hgt)
        object.__setattr__(self, "name", name)
        object.__setattr__(self, "source", source)
        object.__setattr__(self, "_dims", None)

    @classmethod
    def _trusted(cls, lat, hgt, name, source):
        obj = cls.__new__(cls)
        obj._init(np.ascontiguousarray(lat, dtype=np.float64),
                  np.ascontiguousarray(hgt, dtype=np.float64), name, source)
        return obj

    def __setattr__(self, key, value):
        raise AttributeError(f"{type(self).__name__} is immutable")

    def __delattr__(self, key):
        raise AttributeError(f"{type(self).__name__} is immutable")

    def __len__(self):
        return self.lateral.size

    def __repr__(self):
        return (f"{type(self).__name__}(name={self.name!r}, {self.lateral.size} points, "
                f"lateral {self.lateral[0]:.6g} .. {self.lateral[-1]:.6g} m)")

    def mirrored(self):
        """The profile of the other side: ``lateral -> -lateral`` (re-sorted).

        Used for the opposite wheel or rail, whose field side points the other
        way in a common frame.  ``p.mirrored().mirrored()`` equals ``p``.
        """
        name = self.name[:-len(" (mirrored)")] if self.name.endswith(" (mirrored)") \
            else self.name + " (mirrored)"
        return type(self)._trusted(-self.lateral[::-1], self.height[::-1], name, self.source)


class Wheel(Profile):
    """A wheel profile in the wheel's own profile plane.

    ``lateral`` (m) from the taping line, positive towards the field side (the
    outer face), so the flange is at negative lateral and the flange back face
    is the profile's most negative lateral point; ``height`` (m) is the
    increase of the wheel radius over the taping-line radius, positive towards
    the flange tip (``height(0) == 0``; the flange tip of S1002 is at +28 mm).

    Parameters are those of :class:`Profile`.  The dimensions of EN 15313
    (:meth:`flange_height`, :meth:`flange_thickness`, :meth:`qr`) are measured
    on the natural cubic spline through the points, all three in one pass of
    the C core (``csrc/ws_dims.c``, without the GIL) the first time one is
    asked for.
    """

    kind = "wheel"
    __slots__ = ()

    def _measure(self):
        """The EN 15313 points, measured once per wheel in the C core (without
        the GIL): ``(fail, h0, tip lateral, tip height, x_sd, x_qr)``, with
        ``fail`` a ``WS_DIMS_*`` code naming the first measurement that failed."""
        if self._dims is None:
            from . import _core
            object.__setattr__(self, "_dims", _core.wheel_dims(self.lateral, self.height))
        return self._dims

    def _flange(self):
        """(taping height, tip lateral, tip height), or ValueError."""
        from . import _core
        fail, h0, tip_lat, tip_h, _, _ = self._measure()
        lat = self.lateral
        if fail == _core.WS_DIMS_NOTAPING:
            raise ValueError(f"the taping line (lateral 0) is outside the profile "
                             f"({lat[0]:.6g} .. {lat[-1]:.6g} m): cannot measure flange "
                             "dimensions")
        if fail == _core.WS_DIMS_NOFLANGE:
            raise ValueError("no flange found: the profile does not rise more than 10 mm "
                             "above the taping line at negative lateral (the flange side)")
        return h0, tip_lat, tip_h

    def flange_height(self):
        """Flange height Sh (m), EN 15313: flange tip above the taping line.

        The flange tip is the highest point at negative lateral; the taping line
        is at lateral 0.  28 mm for nominal S1002.
        """
        h0, _, tip_h = self._flange()
        return tip_h - h0

    def _sd_point(self):
        from . import _core
        self._flange()
        if self._measure()[0] == _core.WS_DIMS_NOSD:
            raise ValueError("flange thickness: the flank does not pass 10 mm above the "
                             "taping line between the flange tip and the taping line")
        return self._measure()[4]

    def flange_thickness(self):
        """Flange thickness Sd (m), EN 15313.

        The lateral distance from the flange back face to the flange flank,
        measured 10 mm above the taping line.  The back-face reference is the
        profile's most negative lateral point (``lateral[0]``), which must be
        the wheel's inner face, as it is for :func:`s1002` (the vertical back
        face at -70 mm); the flank point is the first crossing of
        ``height(0) + 10 mm`` on the tread side of the flange tip.  32.5 mm for
        nominal S1002.
        """
        return self._sd_point() - float(self.lateral[0])

    def qr(self):
        """Flange slope dimension qR (m), EN 15313.

        The lateral distance between the flank point 2 mm below the flange tip
        and the flank point where Sd is measured (10 mm above the taping line).
        About 10.8 mm for nominal S1002.
        """
        from . import _core
        x_sd = self._sd_point()
        if self._measure()[0] == _core.WS_DIMS_NOQR:
            raise ValueError("qR: the flank does not pass 2 mm below the flange tip")
        return x_sd - self._measure()[5]


class Rail(Profile):
    """A rail profile in the rail's own plane, not inclined.

    ``lateral`` (m) from the rail's reference (the head's centre line for
    :func:`rail_60e1`), positive towards the field side (the gauge face at
    negative lateral); ``height`` (m) upwards, 0 at the top of the head.

    Parameters are those of :class:`Profile`.
    """

    kind = "rail"
    __slots__ = ()


# --------------------------------------------------------------------------
# Built-in profiles: piecewise exact definitions, sampled

# The definitions below are in mm; the samplers take the spacing in the same unit.
_STEP_MM = SAMPLE_SPACING * 1e3
#: how many times the sample spacing halves towards each junction
_JUNCTION_LEVELS = 4


def _param(n, levels=_JUNCTION_LEVELS):
    """n equal steps on [0, 1], with each end step halved ``levels`` times.

    A C2 spline cannot follow the jump of curvature at a junction of arcs and
    lines exactly; its error there scales with the square of the local
    spacing, so the spacing shrinks geometrically towards every junction.
    """
    t = np.linspace(0.0, 1.0, n + 1)
    extra = 0.5 ** np.arange(1, levels + 1) / n
    return np.unique(np.concatenate((t, extra, 1.0 - extra)))


def _sample_line(p0, p1, step=_STEP_MM):
    n = max(1, math.ceil(math.hypot(p1[0] - p0[0], p1[1] - p0[1]) / step))
    t = _param(n)
    return p0[0] + t * (p1[0] - p0[0]), p0[1] + t * (p1[1] - p0[1])


def _sample_arc(centre, radius, a0, a1, step=_STEP_MM):
    """Points on the circle ``centre + radius (cos a, sin a)`` for a from a0 to a1."""
    n = max(1, math.ceil(abs(a1 - a0) * radius / step))
    a = a0 + (a1 - a0) * _param(n)
    return centre[0] + radius * np.cos(a), centre[1] + radius * np.sin(a)


def _sample_function(f, df, s0, s1, step=_STEP_MM):
    """Points of ``y = f(s)`` on [s0, s1], at most ``step`` of arc length apart."""
    s = np.linspace(s0, s1, 4001)
    ds = np.hypot(1.0, df(s)) * abs(s1 - s0) / 4000.0
    arc = np.concatenate(([0.0], np.cumsum(0.5 * (ds[1:] + ds[:-1]))))
    n = max(1, math.ceil(arc[-1] / step))
    t = np.interp(arc[-1] * _param(n), arc, s)
    t[0], t[-1] = s0, s1
    return t, f(t)


def _join(pieces):
    """Concatenate sampled pieces (each sorted by lateral), sharing junction points."""
    xs, ys = [], []
    for k, (x, y) in enumerate(pieces):
        x, y = np.asarray(x, dtype=np.float64), np.asarray(y, dtype=np.float64)
        if x[0] > x[-1]:
            x, y = x[::-1], y[::-1]
        if k:
            x, y = x[1:], y[1:]
        xs.append(x)
        ys.append(y)
    return np.concatenate(xs), np.concatenate(ys)


# S1002 (EN 13715, UIC 510-2): the published piecewise definition, in mm, with
# s the lateral coordinate from the taping line, positive towards the field
# side, and F(s) the radius increase over the taping-line radius.  Coefficients
# as published by H. Netter (DLR Oberpfaffenhofen) and used in the wheelset
# test problem of Hairer & Wanner's DAE test set.
_S1002_A = (1.364323640, 0.066666667)
_S1002_B = (0.0, 3.358537058e-02, 1.565681624e-03, 2.810427944e-05, 5.844240864e-08,
            1.562379023e-08, 5.309217349e-15, 5.957839843e-12, 2.646656573e-13)
_S1002_C = (4.320221063e+03, 1.038384026e+03, 1.065501873e+02, 6.051367875,
            2.054332446e-01, 4.169739389e-03, 4.687195829e-05, 2.252755540e-07)
_S1002_D = (16.446, 13.0, 26.210665)            # F = AD - sqrt(BD^2 - (s + CD)^2)
_S1002_E = (93.576667419, 2.747477419)          # F = -AE - BE s
_S1002_F = (8.834924130, 20.0, 58.558326413)     # F = AF + sqrt(BF^2 - (s + CF)^2)
_S1002_G = (16.0, 12.0, 55.0)
_S1002_H = (9.519259302, 20.5, 49.5)
#: section boundaries (mm), from the flange back face to the tread's outer end
_S1002_BOUNDS = (-70.0, -62.764705882, -49.662510381, -39.764473993, -38.426669071,
                 -35.0, -26.0, 32.15796, 60.0)


def _s1002_sections():
    """The eight sections H..A as (name, s0, s1, F, dF/ds, arc) in mm; arc is
    (centre_s, centre_F, radius, sign) for circular sections, sign +1 for the
    upper half of the circle."""
    b = _S1002_BOUNDS
    sgn_b = np.array([(-1.0) ** k for k in range(9)])        # + - + - ...
    cb = np.array(_S1002_B) * sgn_b
    sgn_c = -np.ones(8)
    cc = np.array(_S1002_C) * sgn_c

    def poly(c):
        p = np.polynomial.Polynomial(c)
        return p, p.deriv()

    pa, dpa = poly([_S1002_A[0], -_S1002_A[1]])
    pb, dpb = poly(cb)
    pc, dpc = poly(cc)
    pe, dpe = poly([-_S1002_E[0], -_S1002_E[1]])

    def arc(a, r, c, sign):
        def f(s):
            return a + sign * np.sqrt(np.maximum(r * r - (s + c) ** 2, 0.0))

        def df(s):
            return -sign * (s + c) / np.sqrt(np.maximum(r * r - (s + c) ** 2, 1e-300))
        return f, df, (-c, a, r, sign)

    fh, dfh, ah = arc(*_S1002_H, +1.0)
    fg, dfg, ag = arc(*_S1002_G, +1.0)
    ff, dff, af = arc(*_S1002_F, +1.0)
    fd, dfd, ad = arc(*_S1002_D, -1.0)
    return [("H", b[0], b[1], fh, dfh, ah), ("G", b[1], b[2], fg, dfg, ag),
            ("F", b[2], b[3], ff, dff, af), ("E", b[3], b[4], pe, dpe, None),
            ("D", b[4], b[5], fd, dfd, ad), ("C", b[5], b[6], pc, dpc, None),
            ("B", b[6], b[7], pb, dpb, None), ("A", b[7], b[8], pa, dpa, None)]


def _s1002_exact(s_mm):
    """F(s) of the S1002 definition (mm in, mm out), for checking samples."""
    s = np.asarray(s_mm, dtype=np.float64)
    out = np.full(s.shape, np.nan)
    for _, s0, s1, f, _, _ in _s1002_sections():
        sel = (s >= s0) & (s <= s1)
        out[sel] = f(s[sel])
    return out


def s1002(flange_thickness=0.0325):
    """The S1002 wheel profile of EN 13715 (UIC 510-2), nominal.

    Sampled from the published piecewise definition (sections A..H: straight
    tread end, 8th-degree polynomial tread, 7th-degree polynomial flange root,
    arcs R13, straight flank, arcs R20, R12 (flange tip), R20.5 (flange back)),
    with the section boundaries of the definition (in mm from the taping line,
    positive towards the field side)::

        H -70 .. -62.7647  G .. -49.6625  F .. -39.7645  E .. -38.4267
        D .. -35  C .. -26  B .. +32.158  A .. +60

    The profile runs from the flange back face (-70 mm, where the R20.5 arc
    turns vertical: the taping line is 70 mm from the back face) to the tread's
    outer end (+60 mm); dimensions: flange height Sh = 28 mm (the R12 tip at
    -55 mm), flange thickness Sd = 32.5 mm (flank at -37.5 mm, 10 mm above the
    taping line), qR = 10.79 mm, tread slope 0.0336 at the taping line
    (between 1:40 and 1:20).  Points at every junction and at most 0.1 mm of arc
    length apart (arcs sampled exactly by angle).

    Parameters
    ----------
    flange_thickness : float
        Sd (m).  Only the nominal 0.0325 is built: the published piecewise
        definition is for Sd = 32.5 mm, and EN 13715's construction of the
        thinner-flange variants could not be checked here, so other values
        raise ``ValueError`` rather than return an unverified shape.

    Returns
    -------
    Wheel
    """
    try:
        sd = float(flange_thickness)
    except (TypeError, ValueError):
        raise TypeError(f"flange_thickness must be a real number (m), got "
                        f"{flange_thickness!r}") from None
    if not (math.isfinite(sd) and abs(sd - 0.0325) <= 1e-12):
        raise ValueError(f"flange_thickness: only the nominal S1002 with Sd = 0.0325 m is "
                         f"built (its published definition); got {flange_thickness!r}")
    pieces = []
    for _, s0, s1, f, df, arc in _s1002_sections():
        if arc is None:
            pieces.append(_sample_function(f, df, s0, s1))
            continue
        cs, cf, r, sign = arc
        # angles of the two ends on the circle; the F values are exact on the arc
        a0 = math.atan2(sign * math.sqrt(max(r * r - (s0 - cs) ** 2, 0.0)), s0 - cs)
        a1 = math.atan2(sign * math.sqrt(max(r * r - (s1 - cs) ** 2, 0.0)), s1 - cs)
        x, y = _sample_arc((cs, cf), r, a0, a1)
        x[0], x[-1] = s0, s1
        y[0], y[-1] = f(np.array(s0)), f(np.array(s1))
        pieces.append((x, y))
    x, y = _join(pieces)
    return Wheel._trusted(x * 1e-3, y * 1e-3,
                          "S1002 (EN 13715), flange height 28 mm, flange thickness 32.5 mm",
                          "EN 13715 / UIC 510-2 S1002 piecewise definition (built in)")


# 60E1 (EN 13674-1) head, in mm, lateral from the head's centre line, height
# from the crown (upwards): the crown arc R300 (centre on the centre line, 300
# below the crown) to lateral +-10.228 (20.456 mm between its ends), R80 to
# +-26.0265 (52.053 mm between its ends), R13 to the tangent points of the 1:20
# flanks (the head width, 72 mm, between them), then the flanks.
_60E1_R = (300.0, 80.0, 13.0)
_60E1_X = (20.456 / 2.0, 52.053 / 2.0)
_60E1_FLANK = 1.0 / 20.0
_60E1_FLANK_DEPTH = 20.0      # how far below the flank's start the profile is kept: to 34 mm below the crown, past the reach of a 28 mm flange


def _60e1_geometry():
    """Centres and junctions of the 60E1 head's half (lateral >= 0), mm."""
    r300, r80, r13 = _60E1_R
    x1, x2 = _60E1_X
    c300 = np.array([0.0, -r300])
    p1 = c300 + r300 * np.array([x1 / r300, math.sqrt(1.0 - (x1 / r300) ** 2)])
    c80 = c300 + (r300 - r80) / r300 * (p1 - c300)          # tangent internally at p1
    p2 = np.array([x2, c80[1] + math.sqrt(r80 ** 2 - (x2 - c80[0]) ** 2)])
    c13 = c80 + (r80 - r13) / r80 * (p2 - c80)              # tangent internally at p2
    normal = np.array([1.0, _60E1_FLANK]) / math.hypot(1.0, _60E1_FLANK)
    p3 = c13 + r13 * normal                                 # tangent to the 1:20 flank
    p4 = p3 + np.array([_60E1_FLANK * _60E1_FLANK_DEPTH, -_60E1_FLANK_DEPTH])
    return dict(c300=c300, c80=c80, c13=c13, p0=np.array([0.0, 0.0]), p1=p1, p2=p2,
                p3=p3, p4=p4)


def rail_60e1():
    """The head of the 60E1 rail (EN 13674-1; UIC60 is its old name), not inclined.

    From the published head geometry (mm): crown arc R300 between laterals
    +-10.228, arcs R80 to +-26.0265, arcs R13 to the tangent points of the
    1:20 flanks at +-36.000 (head width 72 mm, 14.30 mm below the crown), then
    the flanks for 20 mm of depth (34.3 mm below the crown, beyond the reach of a
    28 mm flange).  The profile is a single-valued function of
    lateral everywhere (the flanks are steep but not vertical: slope 20).
    Lateral from the head's centre line, height 0 at the crown.  Points at
    every junction and at most 0.1 mm of arc length apart.

    Returns
    -------
    Rail
    """
    g = _60e1_geometry()
    r300, r80, r13 = _60E1_R

    def ang(c, p):
        return math.atan2(p[1] - c[1], p[0] - c[0])

    half = [
        _sample_arc(g["c300"], r300, math.pi / 2, ang(g["c300"], g["p1"])),
        _sample_arc(g["c80"], r80, ang(g["c80"], g["p1"]), ang(g["c80"], g["p2"])),
        _sample_arc(g["c13"], r13, ang(g["c13"], g["p2"]), ang(g["c13"], g["p3"])),
        _sample_line(g["p3"], g["p4"]),
    ]
    x, y = _join(half)
    x[0] = 0.0
    lat = np.concatenate((-x[:0:-1], x))
    hgt = np.concatenate((y[:0:-1], y))
    return Rail._trusted(lat * 1e-3, hgt * 1e-3, "60E1 (EN 13674-1) rail head",
                         "EN 13674-1 60E1 head geometry: R300, R80, R13, 1:20 flanks "
                         "(built in)")


def _real(value, name):
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise TypeError(f"{name} must be a real number, got {value!r}") from None
    if not math.isfinite(x):
        raise ValueError(f"{name} must be finite, got {value!r}")
    return x


def cone(alpha, half_width=0.07):
    """The paper's conical wheel: ``height = -tan(alpha) * lateral``.

    A straight line over ``|lateral| <= half_width`` (radius growing towards
    the flange side, negative lateral), sampled every 0.1 mm.

    Parameters
    ----------
    alpha : float
        Cone half-angle complement of the paper (rad): ``h = tan(alpha)`` is the
        conicity; ``0 <= alpha < pi/2``.
    half_width : float
        Half the lateral extent (m), > 0.
    """
    alpha = _real(alpha, "alpha")
    hw = _real(half_width, "half_width")
    if not 0.0 <= alpha < math.pi / 2:
        raise ValueError(f"alpha must satisfy 0 <= alpha < pi/2 (rad), got {alpha!r}")
    if not 0.0 < hw <= MAX_HALF_WIDTH:
        raise ValueError(f"half_width must be in (0, {MAX_HALF_WIDTH:g}] (m), got {half_width!r}")
    n = max(4, math.ceil(2 * hw / SAMPLE_SPACING))
    lat = np.linspace(-hw, hw, n + 1)
    return Wheel._trusted(lat, -math.tan(alpha) * lat,
                          f"cone, alpha = {alpha:.9g} rad (conicity {math.tan(alpha):.6g})",
                          "profiles.cone (built in)")


def circle(r, half_width=None):
    """The paper's cylindrical rail: ``height = sqrt(r^2 - u^2) - r``.

    Parameters
    ----------
    r : float
        Rail radius (m), > 0.
    half_width : float, optional
        Half the lateral extent (m), ``0 < half_width < r``.  Default: 36 mm
        (half the 60E1 head width) or ``r sin 80 deg`` if smaller, so that the
        slope stays finite.

    Returns
    -------
    Rail
        Sampled uniformly in angle, at most 0.1 mm of arc apart.
    """
    r = _real(r, "r")
    if not 0.0 < r <= 1e6:
        raise ValueError(f"r must be in (0, 1e6] (m), got {r!r}")
    if half_width is None:
        hw = min(0.036, r * math.sin(math.radians(80.0)))
    else:
        hw = _real(half_width, "half_width")
        if not 0.0 < hw < r:
            raise ValueError(f"half_width must satisfy 0 < half_width < r = {r!r} (m), got "
                             f"{half_width!r}")
        if hw > MAX_HALF_WIDTH:
            raise ValueError(f"half_width must be at most {MAX_HALF_WIDTH:g} m, got {half_width!r}")
    a = math.asin(hw / r)
    n = max(4, math.ceil(2 * a * r / SAMPLE_SPACING))
    t = np.linspace(-a, a, n + 1)
    lat = r * np.sin(t)
    lat[0], lat[-1] = -hw, hw
    hgt = np.sqrt(np.maximum(r * r - lat * lat, 0.0)) - r
    return Rail._trusted(lat, hgt, f"circle, r = {r:.9g} m", "profiles.circle (built in)")


# --------------------------------------------------------------------------
# Files

def _read_text(path):
    """The file's text, refusing non-regular files and files over MAX_FILE_BYTES."""
    path = os.fspath(path)
    try:
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0))
    except IsADirectoryError:
        raise ValueError(f"{path} is a directory, not a profile file") from None
    try:
        st = os.fstat(fd)
        if stat.S_ISDIR(st.st_mode):
            raise ValueError(f"{path} is a directory, not a profile file")
        if not stat.S_ISREG(st.st_mode):
            raise ValueError(f"{path} is not a regular file (a FIFO, device or socket): "
                             "refused")
        if st.st_size > MAX_FILE_BYTES:
            raise ValueError(f"{path} is {st.st_size} bytes, larger than the "
                             f"{MAX_FILE_BYTES} bytes a profile file may have")
        chunks, total = [], 0
        while True:
            b = os.read(fd, 1 << 20)
            if not b:
                break
            total += len(b)
            if total > MAX_FILE_BYTES:
                raise ValueError(f"{path} grew beyond {MAX_FILE_BYTES} bytes while reading")
            chunks.append(b)
    finally:
        os.close(fd)
    data = b"".join(chunks)
    if b"\x00" in data:
        raise ValueError(f"{path} holds NUL bytes: not a text profile file")
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError:
        return data.decode("latin-1")


def _is_simpack(path, text):
    ext = os.path.splitext(os.fspath(path))[1].lower()
    if ext in (".prw", ".prr"):
        return True
    # the regex needs one of these literal words: a plain substring test (memchr
    # speed) spares a CSV file the line-by-line regex scan
    if "header.begin" not in text and "spline.begin" not in text:
        return False
    return re.search(r"^\s*(header|spline)\.begin\b", text, re.M) is not None


# Fast reading of the numeric block (issue 10: a fleet reads thousands of
# files, and a Python loop over each line held the GIL for most of the read).
# The fast path takes a block only where it is sure to give what the line loop
# gives: plain ASCII with "\n" line ends only (then str.splitlines and
# str.strip see the same lines and blanks as the splits below) and every line
# of the block exactly k numbers (checked by a sentinel token after each
# line), parsed by float() as the loop does.  Anything else, and every error
# with its message and line number, is the line loop's.
_ODD_CHARS = "\r\x0b\x0c\x1c\x1d\x1e\x1f"
_PT_BEGIN = re.compile(r"^[ \t]*point\.begin[ \t]*(?:![^\n]*)?$", re.M | re.I)
_PT_END = re.compile(r"[ \t]*point\.end[ \t]*(?:![^\n]*)?$", re.M | re.I)


def _plain_lines(text):
    """Whether ``text`` is ASCII with "\n" the only line break (substring
    tests: faster than a regex character class over the whole text)."""
    return text.isascii() and not any(c in text for c in _ODD_CHARS)


def _rows(block, sep, widths):
    """The rows of ``block`` (lines ending in "\n") as an (n, k) array if every
    line splits at ``sep`` (None: whitespace) into the same k in ``widths``
    fields that float() reads, else None."""
    if sep is None:
        tokens = block.replace("\n", " ; ").split()
    else:
        tokens = block[:-1].replace("\n", sep + ";" + sep).split(sep) + [";"]
    for k in widths:
        marks = tokens[k::k + 1]
        if len(tokens) == (k + 1) * len(marks) and marks.count(";") == len(marks):
            del tokens[k::k + 1]
            try:
                vals = list(map(float, tokens))
            except ValueError:
                return None
            if not vals:
                return None
            return np.array(vals, dtype=np.float64).reshape(-1, k)
    return None


def _simpack_fast_block(text):
    """(start, end, points) of the first point block if the fast path reads it:
    ``text[start:end]`` are its data lines, ``points`` their (y, z); else None."""
    if not _plain_lines(text):
        return None
    m = _PT_BEGIN.search(text)
    if m is None or m.end() >= len(text):
        return None
    # the end: the first "point.end" after it, which must be a whole line (a
    # search for the line pattern through the block costs as much as reading it)
    at = text.find("point.end", m.end())
    if at < 0:
        return None
    e = _PT_END.match(text, text.rfind("\n", 0, at) + 1)
    if e is None:
        return None
    start = m.end() + 1
    # comment and blank lines at the block's head (the loop skips them)
    while start < e.start():
        nl = text.index("\n", start)
        line = text[start:nl].strip()
        if line and not line.startswith("!"):
            break
        start = nl + 1
    block = text[start:e.start()].rstrip(" \t\n") + "\n"   # trailing blanks: skipped
    if block == "\n":
        return None
    rows = _rows(block.replace(",", " "), None, (2, 3))
    if rows is None:
        return None
    return start, e.start(), rows[:, :2]


def _strip_bang(line):
    return line.split("!", 1)[0].strip()


def _parse_simpack(path, text):
    """(kind, y, z, settings, declared units or None, comment) of a SIMPACK file."""
    header, settings, points = {}, {}, []
    fast = _simpack_fast_block(text)
    if fast is None:
        _simpack_lines(path, enumerate(text.splitlines(), 1), header, settings, points)
        first = np.empty((0, 2))
    else:
        start, end, first = fast
        before = text[:start].splitlines()
        state = _simpack_lines(path, enumerate(before, 1), header, settings, points)
        _simpack_lines(path, enumerate(text[end:].splitlines(),
                                       len(before) + text.count("\n", start, end) + 1),
                       header, settings, points, state)
    return _simpack_result(path, header, settings, first, points)


def _simpack_lines(path, numbered, header, settings, points, block=None):
    """The line loop of the SIMPACK reader over ``(lineno, line)`` pairs: fills
    ``header``, ``settings`` and ``points``; returns the block it ends in."""
    for lineno, raw in numbered:
        s = raw.strip()
        if not s or s.startswith("!"):
            continue
        body = _strip_bang(s)
        if not body:
            continue
        low = body.lower()
        if low in ("header.begin", "spline.begin", "point.begin"):
            block = low.split(".")[0]
            continue
        if low in ("header.end", "spline.end"):
            block = None
            continue
        if low == "point.end":
            block = "spline"
            continue
        if block == "point":
            fields = body.replace(",", " ").split()
            if len(fields) not in (2, 3):
                raise ValueError(f"{path}, line {lineno}: a point needs 2 columns (y z) or "
                                 f"3 (y z weight), got {len(fields)}")
            try:
                y, z = float(fields[0]), float(fields[1])
                if len(fields) == 3:
                    float(fields[2])
            except ValueError:
                raise ValueError(f"{path}, line {lineno}: cannot read the point "
                                 f"{body!r}") from None
            points.append((y, z))
            continue
        if "=" in body and block in ("header", "spline"):
            key, value = (t.strip() for t in body.split("=", 1))
            (header if block == "header" else settings)[key.lower()] = value
    return block


def _simpack_result(path, header, settings, first, points):
    """The SIMPACK reader's result from the header, the settings, the points
    of the fast block (an (n, 2) array) and those of the line loop."""
    if "type" not in header:
        raise ValueError(f"{path}: no 'type' in the SIMPACK header (0 = rail, 1 = wheel)")
    try:
        ptype = int(float(header["type"]))
    except ValueError:
        raise ValueError(f"{path}: SIMPACK header type {header['type']!r} is not 0 or 1") \
            from None
    if ptype not in (0, 1):
        raise ValueError(f"{path}: SIMPACK header type {ptype} is not 0 (rail) or 1 (wheel)")
    if not points and not len(first):
        raise ValueError(f"{path}: no points between point.begin and point.end")

    def num(key, default):
        if key not in settings:
            return default
        try:
            return float(settings[key].strip("'\""))
        except ValueError:
            raise ValueError(f"{path}: SIMPACK setting {key} = {settings[key]!r} is not a "
                             "number") from None

    declared = set()
    if "units.len.f" in settings:
        f = num("units.len.f", 1.0)
        if f == 1.0:
            declared.add("m")
        elif f == 1000.0:
            declared.add("mm")
        else:
            raise ValueError(f"{path}: units.len.f = {f} (user length per metre): only 1 "
                             "(m) and 1000 (mm) are supported")
    if "units.len" in settings:
        u = settings["units.len"].strip("'\" ").lower()
        if u not in _UNIT_FACTOR:
            raise ValueError(f"{path}: units.len = {u!r}: only 'm' and 'mm' are supported")
        declared.add(u)
    if len(declared) > 1:
        raise ValueError(f"{path}: conflicting units declarations {sorted(declared)} "
                         "(units.len and units.len.f)")
    ang_f = num("units.ang.f", 1.0)
    if not ang_f > 0:
        raise ValueError(f"{path}: units.ang.f must be > 0, got {ang_f}")
    opts = dict(dist_min=num("point.dist.min", 0.0), shift_y=num("shift.y", 0.0),
                shift_z=num("shift.z", 0.0), rotate=num("rotate", 0.0) / ang_f,
                bound_y=(num("bound.y.min", 1.0), num("bound.y.max", 0.0)),
                bound_z=(num("bound.z.min", 1.0), num("bound.z.max", 0.0)),
                mirror_y=num("mirror.y", 0.0) == 1.0, mirror_z=num("mirror.z", 0.0) == 1.0,
                inversion=num("inversion", 0.0) == 1.0)
    pts = np.concatenate([first, np.array(points, dtype=np.float64).reshape(-1, 2)])
    comment = settings.get("comment", "").strip().strip("'\"").strip()
    return ("rail" if ptype == 0 else "wheel"), pts[:, 0], pts[:, 1], opts, \
        (declared.pop() if declared else None), comment


def _simpack_transform(y, z, o):
    """SIMPACK's processing of the raw points, in its numbered order.

    1 drop points closer than point.dist.min to the last kept one; 2 add
    shift.y / shift.z; 3 rotate by ``rotate`` about the x axis (positive turns
    +y towards +z); 4 keep the points inside bound.y / bound.z (a bound whose
    min is not below its max is off, as SIMPACK writes it by default); 5 mirror
    y and/or z (negate); 6 invert the point order.  All in the file's length
    unit.
    """
    if o["dist_min"] > 0:
        keep = [0]
        for i in range(1, y.size):
            if math.hypot(y[i] - y[keep[-1]], z[i] - z[keep[-1]]) >= o["dist_min"]:
                keep.append(i)
        y, z = y[keep], z[keep]
    y, z = y + o["shift_y"], z + o["shift_z"]
    if o["rotate"]:
        c, s = math.cos(o["rotate"]), math.sin(o["rotate"])
        y, z = c * y - s * z, s * y + c * z
    for arr_lo_hi, vals in ((o["bound_y"], "y"), (o["bound_z"], "z")):
        lo, hi = arr_lo_hi
        if lo < hi:
            v = y if vals == "y" else z
            sel = (v >= lo) & (v <= hi)
            y, z = y[sel], z[sel]
    if o["mirror_y"]:
        y = -y
    if o["mirror_z"]:
        z = -z
    if o["inversion"]:
        y, z = y[::-1], z[::-1]
    return y, z


_UNIT_LINE = re.compile(r"^\s*[#%!]+\s*units?\s*[:=]\s*\[?\s*([A-Za-z]+)\s*\]?\s*$", re.I)
_KIND_LINE = re.compile(r"^\s*[#%!]+\s*kind\s*[:=]\s*([A-Za-z]+)\s*$", re.I)
_COL_UNIT = re.compile(r"(?:[\[\(]\s*([A-Za-z]+)\s*[\]\)]\s*$)|(?:[_\s]([A-Za-z]+)\s*$)")


def _split_fields(line):
    if ";" in line:
        return [f.strip().replace(",", ".") for f in line.split(";")]
    if "," in line:
        return [f.strip() for f in line.split(",")]
    return line.split()


def _text_rows(tail):
    """The (n, 2) rows of a two-column file's tail (plain text from its first
    row on) if every line is a row the line loop reads the same, else None."""
    tail = tail.rstrip(" \t\n") + "\n"     # trailing blank lines: skipped by the loop
    if ";" in tail:                           # decimal commas: the loop's
        return None
    return _rows(tail, "," if "," in tail else None, (2,))


def _parse_text(path, text):
    """(y, z, declared units or None, declared kind or None) of a two-column file."""
    declared = {}        # unit -> where it was declared
    kind = None
    ys, zs = [], []
    header_seen = False
    plain = _plain_lines(text)
    pos = 0           # where the line starts in text (when plain)
    for lineno, raw in enumerate(text.splitlines(), 1):
        here, pos = pos, pos + len(raw) + 1
        s = raw.strip()
        if not s:
            continue
        if s[0] in "#%!" or s.startswith("//"):
            m = _UNIT_LINE.match(s)
            if m:
                u = m.group(1).lower()
                if u not in _UNIT_FACTOR:
                    raise ValueError(f"{path}, line {lineno}: units {u!r} are not 'm' or 'mm'")
                declared.setdefault(u, f"line {lineno}")
            mk = _KIND_LINE.match(s)
            if mk:
                kind = mk.group(1).lower()
            continue
        fields = [f for f in _split_fields(s) if f != ""]
        try:
            vals = [float(f) for f in fields]
        except ValueError:
            vals = None
        if vals is None:
            if ys or header_seen:
                raise ValueError(f"{path}, line {lineno}: cannot read two numbers from "
                                 f"{s!r}")
            header_seen = True
            for col in fields:
                m = _COL_UNIT.search(col.strip())
                if m:
                    u = (m.group(1) or m.group(2)).lower()
                    if u in _UNIT_FACTOR:
                        declared.setdefault(u, f"the header (line {lineno})")
            continue
        if len(vals) != 2:
            raise ValueError(f"{path}, line {lineno}: expected 2 columns (lateral, height), "
                             f"got {len(vals)}")
        if plain and not ys:
            # the first row: if every line from here on is a row, read them at once
            rows = _text_rows(text[here:])
            if rows is not None:
                ys, zs = rows[:, 0], rows[:, 1]
                break
        ys.append(vals[0])
        zs.append(vals[1])
    if len(declared) > 1:
        where = ", ".join(f"{u!r} in {w}" for u, w in sorted(declared.items()))
        raise ValueError(f"{path}: conflicting units declarations: {where}")
    if not len(ys):
        raise ValueError(f"{path}: no points found")
    return np.array(ys), np.array(zs), (next(iter(declared)) if declared else None), kind


def _resolve_units(path, declared, units):
    if units is not None and (not isinstance(units, str) or units not in _UNIT_FACTOR):
        raise ValueError(f"units must be 'm', 'mm' or None, got {units!r}")
    if declared is not None and units is not None and declared != units:
        raise ValueError(f"{path}: conflicting units declarations: the file says "
                         f"{declared!r}, units={units!r} was passed")
    u = declared if declared is not None else units
    if u is None:
        raise ValueError(f"units of {path} unknown: add a '# units: mm' line or pass units=")
    return u


def _read(path, kind, units):
    cls = Wheel if kind == "wheel" else Rail
    text = _read_text(path)
    spath = os.fspath(path)
    if _is_simpack(path, text):
        fkind, y, z, opts, declared, comment = _parse_simpack(spath, text)
        if fkind != kind:
            raise ValueError(f"{spath} is a SIMPACK {fkind} profile (header type "
                             f"{0 if fkind == 'rail' else 1}), not a {kind} profile")
        u = _resolve_units(spath, declared, units)
        y, z = _simpack_transform(y, z, opts)
        if y.size == 0:
            raise ValueError(f"{spath}: no points left inside the SIMPACK bounds")
        # SIMPACK's profile frame: y towards the field side, z downwards.  A
        # wheel's z grows towards the flange tip (the radius increase); a
        # rail's height is -z.
        height = z if kind == "wheel" else -z
        name = comment or os.path.basename(spath)
        try:
            return cls(y, height, units=u, name=name, source=spath)
        except ValueError as exc:
            raise ValueError(f"{spath}: {exc}") from None
    y, z, declared, fkind = _parse_text(spath, text)
    if fkind is not None and fkind != kind:
        raise ValueError(f"{spath} declares kind {fkind!r}, not a {kind} profile")
    u = _resolve_units(spath, declared, units)
    try:
        return cls(y, z, units=u, name=os.path.basename(spath), source=spath)
    except ValueError as exc:
        raise ValueError(f"{spath}: {exc}") from None


def read_wheel(path, *, units=None):
    """Read a wheel profile from a SIMPACK ``.prw`` file or two-column text/CSV.

    SIMPACK ASCII (recognised by the ``.prw``/``.prr`` extension or a
    ``header.begin``/``spline.begin`` block): the header's ``type`` must be 1
    (wheel); the points between ``point.begin`` and ``point.end`` (``y z`` and
    an optional weight column, which is ignored; lines starting with ``!`` are
    comments) are processed as SIMPACK does (see the order below) and
    converted from SIMPACK's frame (y towards the field side, z downwards, for
    a wheel the radius increase) to :class:`Wheel`'s.  Processing, in the
    file's length unit: point.dist.min, shift.y/z, rotate (about x, +y turns
    towards +z), bound.y/z (active when min < max), mirror.y/z, inversion;
    then ``units.len.f`` (1000 for mm, 1 for m) or ``units.len``.

    Text/CSV: two numeric columns (lateral, height in :class:`Wheel`'s frame),
    separated by commas, semicolons (then a decimal comma is allowed) or
    whitespace; lines starting with ``#`` are comments.  Units come from a
    header (``y_mm,z_mm``, ``lateral [mm], height [mm]``) or a ``# units: mm``
    line, else from ``units=``; conflicting declarations raise.

    Parameters
    ----------
    path : str or os.PathLike
    units : {"m", "mm"}, optional
        Only needed when the file does not declare its units.

    Raises
    ------
    ValueError
        Unknown or conflicting units, a rail file, unreadable lines (with the
        line number), bad points (see :class:`Profile`), a file over 50 MB or
        not a regular file.
    """
    return _read(path, "wheel", units)


def read_rail(path, *, units=None):
    """Read a rail profile from a SIMPACK ``.prr`` file or two-column text/CSV.

    As :func:`read_wheel`, with header ``type`` 0 (rail), and SIMPACK's z
    (downwards) turned into :class:`Rail`'s upward height.  A file's frame is
    kept: a file that is already inclined stays inclined.
    """
    return _read(path, "rail", units)


def _atomic_write(path, text):
    path = os.fspath(path)
    folder = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(dir=folder, prefix="." + os.path.basename(path) + ".",
                               suffix=".tmp")
    try:
        with os.fdopen(fd, "w", encoding="utf-8", newline="\n") as fh:
            fh.write(text)
            fh.flush()
            os.fsync(fh.fileno())
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise


def _check_profile(profile):
    if not isinstance(profile, (Wheel, Rail)):
        raise TypeError(f"profile must be a Wheel or a Rail, not {type(profile).__name__}")


def write_simpack(profile, path):
    """Write ``profile`` as a SIMPACK ASCII profile (``.prw`` wheel, ``.prr`` rail).

    No processing settings (no shift, rotation, mirroring or inversion), lengths
    in mm (``units.len.f = 1000``), SIMPACK's frame (z downwards: a wheel's z is
    its height, a rail's z is minus its height).  Written to a temporary file in
    the same folder, then moved into place, so no half-written file remains.
    """
    _check_profile(profile)
    wheel = isinstance(profile, Wheel)
    z = profile.height if wheel else -profile.height
    comment = profile.name.replace("'", "").replace("!", "")
    lines = [
        "! SIMPACK Rail-Wheel Profile, written by wheelset.profiles",
        "  header.begin",
        "    version       =  1",
        f"    type          =  {1 if wheel else 0}          ! 0=rail profile, 1=wheel profile",
        "  header.end",
        "  spline.begin",
        f"    comment        = '{comment}'",
        "    shift.y        = +0.0",
        "    shift.z        = +0.0",
        "    rotate         = +0.0",
        "    mirror.y       =  0",
        "    mirror.z       =  0",
        "    inversion      =  0",
        "    units.len.f    = +1.000000000000000e+03   ! mm",
        "    units.ang.f    = +1.000000000000000e+00",
        "    point.begin",
        "    ! y (mm)  z (mm, downwards)",
    ]
    lines += [f"{a!r}\t{b!r}" for a, b in zip((profile.lateral * 1e3).tolist(),
                                              (z * 1e3).tolist())]
    lines += ["    point.end", "  spline.end", ""]
    _atomic_write(path, "\n".join(lines))


def write_csv(profile, path, units="mm"):
    """Write ``profile`` as a two-column CSV with its units in the header.

    Columns ``lateral_<units>,height_<units>`` in ``profile``'s own frame, with
    ``# kind:`` and ``# units:`` lines that :func:`read_wheel` /
    :func:`read_rail` understand.  Atomic, as :func:`write_simpack`.
    """
    _check_profile(profile)
    if not isinstance(units, str) or units not in _UNIT_FACTOR:
        raise ValueError(f"units must be 'm' or 'mm', got {units!r}")
    f = 1.0 / _UNIT_FACTOR[units]
    name = profile.name.replace("\n", " ")
    lines = [f"# {name}", f"# kind: {profile.kind}", f"# units: {units}",
             f"lateral_{units},height_{units}"]
    lines += [f"{a!r},{b!r}" for a, b in zip((profile.lateral * f).tolist(),
                                             (profile.height * f).tolist())]
    lines.append("")
    _atomic_write(path, "\n".join(lines))
