"""The :class:`Wheelset` geometry and every pointwise quantity of the model.

Equation numbers refer to Antali, Stepan & Hogan (2015), "Kinematic
oscillations of railway wheelsets" (``paper``); corrections to the paper are
marked *corrected* and listed in the README.
"""
import math
from dataclasses import dataclass

import numpy as np

from . import _core
import functools

from ._dynamics import Dynamics
from ._errors import (as_float_array, broadcast_inputs, broadcast_shape, check_status, finite_result, integer,
                      real_scalar, scalar_or_array, warn_cone)

__all__ = ["Wheelset", "Contact", "Linearisation", "FixedPoints", "OrbitInfo", "Orbit",
           "rotation_matrix"]

_S = scalar_or_array


#: ufunc -> index of its kernel for _core.scalar (plain ufuncs only)
_SCALAR_INDEX = {getattr(_core, name): i for name, i in _core.SCALAR_INDEX.items()
                 if getattr(_core, name).signature is None}


#: the amplitude keywords' description, shared by the orbit methods' docstrings
_AMPLITUDES_DOC = """ the yaw amplitude [rad], the roll amplitude [rad], the
            lateral amplitude [m] (as EN 15302 quotes it, e.g. 0.003) or the
            value of :meth:`first_integral` on the orbit; each below the
            separatrix (:attr:`psi_max_closed`, :attr:`level_max_closed`) and at
            least 1e-12 rad, 1e-12 rad, 1e-12 d, 1e-24 respectively (below, the
            orbit is linear: call the method without an amplitude)."""


def _amplitude_doc(f):
    """Fill ``{AMPLITUDES}`` in ``f``'s docstring with the amplitude keywords' text."""
    f.__doc__ = f.__doc__.replace("{AMPLITUDES}", _AMPLITUDES_DOC)
    return f



def _fmt(x):
    return np.array2string(np.asarray(x), precision=6, threshold=6, edgeitems=2) \
        if np.ndim(x) else f"{float(x):.6g}"


@dataclass(frozen=True, repr=False)
class Contact:
    """The contact configuration of a pose (arrays broadcast over the inputs).

    Index 0 of the last axis of the two-element fields is the left contact
    (``+``, the rail at ``y = +d``), index 1 the right contact (``-``).

    Attributes
    ----------
    y, z : ndarray
        Lateral and vertical position of the centre [m], eq. (34) and
        eq. (35) corrected (``z = 0`` in steady rolling).
    chi, delta : ndarray, shape (..., 2)
        Wheel surface parameters of eq. (15) [m], [rad].
    xi, gamma : ndarray, shape (..., 2)
        Rail surface parameters of eq. (14) [m], [rad].
    points : ndarray, shape (..., 2, 3)
        Track-frame coordinates of the contact points [m].
    normals : ndarray, shape (..., 2, 3)
        Unit contact normals, from the wheel into the rail.
    rolling_radius : ndarray, shape (..., 2)
        Distance of each contact point from the axle [m] (``R0`` at rest).
    contact_angle : ndarray, shape (..., 2)
        Tilt of each normal from the vertical, positive outwards [rad]
        (``alpha`` at rest).
    status : ndarray of int
        ``0``, or ``WS_WCONE`` (1) where a contact lies off its cone's flank.
    """
    y: np.ndarray
    z: np.ndarray
    chi: np.ndarray
    delta: np.ndarray
    xi: np.ndarray
    gamma: np.ndarray
    points: np.ndarray
    normals: np.ndarray
    rolling_radius: np.ndarray
    contact_angle: np.ndarray
    status: np.ndarray

    def __repr__(self):
        return (f"Contact(y={_fmt(self.y)}, z={_fmt(self.z)}, chi={_fmt(self.chi)}, "
                f"rolling_radius={_fmt(self.rolling_radius)}, "
                f"contact_angle={_fmt(self.contact_angle)})")


@dataclass(frozen=True)
class Linearisation:
    """Linear and cubic coefficients of the field at steady rolling, eqs. (54)-(60).

    ``psi' = a01 theta + a03 theta**3 + a21 theta psi**2`` and
    ``theta' = b10 psi + b30 psi**3 + b12 psi theta**2`` in physical time
    (the form of (58)); all in 1/s.  ``omega`` is (56), ``lyapunov`` the
    Poincare-Lyapunov constant (60) (identically 0: the field is reversible),
    ``spin_rate`` the steady spin of (53), ``v / R0``.
    """
    v: float
    a01: float
    b10: float
    omega: float
    a03: float
    a21: float
    b30: float
    b12: float
    lyapunov: float
    spin_rate: float


@dataclass(frozen=True)
class FixedPoints:
    """Fixed points and singular lines of the reduced field (Sect. 5, Fig. 5).

    Attributes
    ----------
    origin : tuple
        ``(0, 0)``, steady rolling: a centre with pseudo-time eigenvalues
        ``+-1j * eig_origin``.
    saddles : ndarray, shape (n, 2)
        ``(psi, theta)`` of the saddles on the psi axis (``n`` is 0 or 2).
    eig_saddle : float
        Pseudo-time eigenvalues at the saddles are ``+-eig_saddle`` (NaN if none).
    psi_singular : float
        The singular lines ``|psi| = atan(1/h)``, where ``|h tan psi| = 1``.
    """
    origin: tuple
    saddles: np.ndarray
    eig_origin: float
    eig_saddle: float
    psi_singular: float


@dataclass(frozen=True)
class OrbitInfo:
    """Amplitudes and period of closed orbits, from the first integral.

    Arrays broadcast over the requested amplitudes.  ``wavelength`` [m] is the
    track length of one cycle (``v T``, independent of ``v``); ``tau_period``
    the period in the pseudo-time of (48); ``level`` the first integral.
    """
    psi_max: np.ndarray
    theta_max: np.ndarray
    y_max: np.ndarray
    level: np.ndarray
    tau_period: np.ndarray
    wavelength: np.ndarray


@dataclass(frozen=True, repr=False)
class Orbit:
    """A closed orbit sampled densely without integration (a level set of the first integral)."""
    psi: np.ndarray
    theta: np.ndarray
    info: OrbitInfo

    def __repr__(self):
        i = self.info
        return (f"Orbit(n={self.psi.shape[-1]}, psi_max={_fmt(i.psi_max)}, "
                f"theta_max={_fmt(i.theta_max)}, y_max={_fmt(i.y_max)}, "
                f"wavelength={_fmt(i.wavelength)})")


def rotation_matrix(psi, theta, phi=0.0):
    """The wheelset's rotation ``R = Rx(theta) Rz(psi) Ry(phi)`` of eq. (11).

    Body frame to track frame; broadcasts over its inputs and returns shape
    ``(..., 3, 3)``.  Use it to place a wheelset in another code from the pose
    that :meth:`Wheelset.simulate` returns.
    """
    psi, theta, phi = broadcast_inputs((psi, theta, phi), ("psi", "theta", "phi"))
    if not (np.all(np.isfinite(psi)) and np.all(np.isfinite(theta)) and np.all(np.isfinite(phi))):
        raise ValueError("psi, theta and phi must be finite")
    # the core's ws_rotation: the same formula the contact geometry uses
    out = _core.rotation(psi, theta, phi)
    return np.stack(out[:9], axis=-1).reshape(np.shape(psi) + (3, 3))


#: The geometries Wheelset accepts.  Inside these every method gives finite
#: results (or an error naming an input); outside, quantities such as 1 - l =
#: d0/d or the frequency underflow or overflow (tests/test_fuzz.py checks it).
ALPHA_RANGE = (1e-4, 1.5)        # [rad]: conicity h = tan(alpha) in [1e-4, 14.1]
D0_RANGE = (1e-6, 1e6)           # [m]: the length scale
R0_RATIO = (1e-2, 1e2)           # R0/d0
R_RATIO_MAX = 10.0               # r/d0 in (0, 10]: l <= 10/11

#: Smallest amplitudes of orbit(), orbit_info(), wavelength(), ...: below them
#: the orbit is the linear one to far below double precision (use the methods
#: without an amplitude), and the level of the first integral ~ psi^2
#: approaches underflow.  y_max is relative to d, the length scale.
AMPLITUDE_MIN = {"psi_max": 1e-12, "theta_max": 1e-12, "y_max": 1e-12, "level": 1e-24}

#: sample counts of orbit() and separatrix()
N_MAX = 100_000_000


def _check_geometry(alpha, d0, R0, r):
    """Refuse geometries outside the accepted ranges, naming the parameter."""
    lo, hi = ALPHA_RANGE
    if not lo <= alpha <= hi:
        raise ValueError(f"alpha must be in [{lo:g}, {hi:g}] rad (conicity tan(alpha) in "
                         f"[{math.tan(lo):.3g}, {math.tan(hi):.3g}]), got {alpha}")
    lo, hi = D0_RANGE
    if not lo <= d0 <= hi:
        raise ValueError(f"d0 must be in [{lo:g}, {hi:g}] m, got {d0}")
    lo, hi = R0_RATIO
    if not lo <= R0 / d0 <= hi:
        raise ValueError(f"R0 must be within [{lo:g}, {hi:g}] times d0 = {d0:g} m, "
                         f"got R0 = {R0} (R0/d0 = {R0 / d0:.3g})")
    if not r / d0 <= R_RATIO_MAX:
        raise ValueError(f"r must be at most {R_RATIO_MAX:g} d0 = {R_RATIO_MAX * d0:g} m "
                         f"(so that 1 - l = d0/d keeps its digits), got r = {r}")


_AMP_KINDS = (("psi_max", _core.WS_AMP_PSI), ("theta_max", _core.WS_AMP_THETA),
              ("y_max", _core.WS_AMP_Y), ("level", _core.WS_AMP_LEVEL))


def _delegate(name):
    """A Wheelset method that calls the same method of its Dynamics."""
    def method(self, *args, **kwargs):
        return getattr(self._dynamics, name)(*args, **kwargs)
    return functools.wraps(getattr(Dynamics, name))(method)


class Wheelset:
    """A bicone wheelset on two cylindrical rails (the paper's Fig. 3, left).

    Parameters
    ----------
    alpha : float
        Half cone angle of the wheel profile, ``1e-4 <= alpha <= 1.5`` [rad];
        the conicity is ``h = tan(alpha)`` (1e-4 to 14.1).
    d0 : float
        Nominal semi-gauge: lateral distance of each contact point from the
        centre in steady rolling, ``1e-6 <= d0 <= 1e6`` [m] (0.75 m for
        standard gauge).
    R0 : float
        Nominal rolling radius, ``0.01 <= R0/d0 <= 100`` [m].
    r : float
        Radius of the rail cylinders (the rail head's crown radius),
        ``0 < r <= 10 d0`` [m].

    Raises
    ------
    ValueError
        A parameter outside these ranges, named in the message.  Inside them
        every method gives finite results or an error naming its input (a
        result that would overflow, e.g. ``rates`` at ``v = 1e308``).

    Notes
    -----
    Derived (Fig. 3 caption, *corrected*, and eq. (27)): ``h = tan alpha``,
    ``d = d0 + r sin alpha``, ``R = R0 + d0 h`` (the paper prints
    ``R0 - d0 h``), ``z0 = R0 + r cos alpha``, ``k = R/(d h)``,
    ``l = r sin(alpha)/d``.

    Examples
    --------
    >>> import math, wheelset
    >>> g = wheelset.Wheelset(alpha=math.atan(0.2), d0=0.75, R0=0.46, r=0.3)
    >>> round(float(g.omega(30.0) / g.omega_klingel(30.0)), 6)   # 1/sqrt(1 - l), eq. (57)
    1.038483
    >>> round(1 / math.sqrt(1 - g.l), 6)
    1.038483
    """

    def __init__(self, alpha, d0, R0, r):
        alpha = real_scalar(alpha, "alpha")
        if not 0.0 < alpha < 0.5 * math.pi:
            raise ValueError(f"alpha must be in (0, pi/2) rad, got {alpha}")
        vals = [alpha]
        for name, val in (("d0", d0), ("R0", R0), ("r", r)):
            vals.append(real_scalar(val, name, positive=True))
        _check_geometry(*vals)
        self._p = tuple(vals)
        out = _core.geometry(*self._p)
        check_status(out[-1], self._p, ("alpha", "d0", "R0", "r"))
        self._h, self._d, self._R, self._z0, self._k, self._l = (float(x) for x in out[:-1])
        fp = _core.fixed_points(*self._p)
        self._psi_singular = float(fp[4])
        self._dynamics = Dynamics(self)
        lim = _core.orbit_limits(*self._p)
        self._psi_lim, self._level_lim = float(lim[0]), float(lim[1])

    @staticmethod
    def from_profiles(wheel, rail, *, R0=0.46, flange_back=1.360, gauge=1.435,
                      inclination=1 / 40, wheel_right=None, rail_left=None, scan=5e-4):
        """A wheelset with real wheel and rail profiles (S1002 on 60E1, measured pairs).

        Parameters
        ----------
        wheel : profiles.Wheel
            The left wheel's profile; mirrored for the right wheel unless
            ``wheel_right`` is given.
        rail : profiles.Rail
            The right rail's profile (not inclined: ``inclination`` does it);
            mirrored for the left rail unless ``rail_left`` is given.
        R0 : float or (float, float), optional
            Rolling radius at the taping line, 70 mm from the wheel's back
            face (EN 13715) [m]; a pair gives (left, right).
        flange_back : float, optional
            Distance between the two wheels' back faces [m] (1.360 m).
        gauge : float, optional
            Track gauge, between the rails' gauge faces 14 mm below the top
            of the rails (EN 13674-1) [m] (1.435 m).
        inclination : float, optional
            Rail inclination as a slope (1/40, 1/20), towards the track
            centre; 0 for rail profiles that are already inclined.
        wheel_right, rail_left : optional
            The other wheel and rail, each in its own frame, for asymmetric
            and worn pairs.
        scan : float, optional
            Spacing of the core's global contact search along each wheel [m]
            (0.5 mm).  A dip of the gap narrower than this (the noise of a
            raw measured profile) can hide the global minimum: smooth such
            profiles (``profiles.Wheel(..., smooth=tol)``) or set ``scan`` to
            their point spacing.

        Returns
        -------
        ProfileWheelset

        Raises
        ------
        ValueError
            If the wheels do not reach the rails, the centred wheelset has a
            flange contact, or a rail profile does not reach the gauge depth.
        """
        from ._profile_wheelset import ProfileWheelset, _gauge_point, _incline
        for name, p, kind in (("wheel", wheel, "wheel"), ("rail", rail, "rail"),
                              ("wheel_right", wheel_right, "wheel"),
                              ("rail_left", rail_left, "rail")):
            if p is None and name in ("wheel_right", "rail_left"):
                continue
            if getattr(p, "kind", None) != kind:
                raise TypeError(f"{name} must be a wheelset.profiles.{kind.capitalize()}, "
                                f"got {type(p).__name__}")
        R0s = np.broadcast_to(as_float_array(R0, "R0"), (2,)) if np.ndim(R0) else \
            np.array([real_scalar(R0, "R0", positive=True)] * 2)
        if not np.all(np.isfinite(R0s)) or np.any(R0s <= 0):
            raise ValueError(f"R0 must be > 0 and finite, got {R0}")
        fb = real_scalar(flange_back, "flange_back", positive=True)
        ga = real_scalar(gauge, "gauge", positive=True)
        inc = real_scalar(inclination, "inclination")
        if not 0.0 <= inc <= 0.2:
            raise ValueError(f"inclination must be a slope in [0, 0.2] (1/40 = 0.025), got {inc}")
        if not fb < ga:
            raise ValueError(f"flange_back ({fb} m) must be less than the gauge ({ga} m)")
        beta = math.atan(inc)
        rails = (rail_left if rail_left is not None else rail, rail)
        origins = []
        for k, r in enumerate(rails):
            u, hgt = _incline(np.asarray(r.lateral), np.asarray(r.height), beta)
            name = "rail_left" if (k == 0 and rail_left is not None) else "rail"
            ug = _gauge_point(u, hgt, name)
            origins.append((0.5 * ga - ug, -float(np.max(hgt))))
        wheels = (wheel, wheel_right if wheel_right is not None else wheel)
        b = 0.5 * fb + 0.070
        desc = f"{getattr(wheel, 'name', '') or 'wheel'} on {getattr(rail, 'name', '') or 'rail'}" \
            f" 1:{1 / inc:.0f}" if inc > 0 else \
            f"{getattr(wheel, 'name', '') or 'wheel'} on {getattr(rail, 'name', '') or 'rail'}"
        return ProfileWheelset(wheels, rails, taping_axial=(b, b), R0=tuple(R0s),
                               rail_origin=origins, inclination=(beta, beta), scan=scan,
                               description=desc)

    def as_profiles(self, scan=5e-4):
        """This bicone on cylinders, built through the profile machinery.

        The wheels become ``profiles.cone(alpha)``, the rails
        ``profiles.circle(r)``, placed so that the centred contact is at
        lateral ``+-d0`` and radius ``R0``: every result of the profile route
        can then be checked against the closed forms.

        Parameters
        ----------
        scan : float, optional
            Spacing of the core's global contact search along each wheel [m]
            (0.5 mm).  A dip of the gap narrower than this (the noise of a
            raw measured profile) can hide the global minimum: smooth such
            profiles (``profiles.Wheel(..., smooth=tol)``) or set ``scan`` to
            their point spacing.

        Returns
        -------
        ProfileWheelset
        """
        from . import profiles
        from ._profile_wheelset import ProfileWheelset
        a, d0, R0, r = self._p
        w = profiles.cone(a)
        rl = profiles.circle(r, half_width=min(0.95 * r, r * math.sin(a) + 0.05))
        return ProfileWheelset((w, w), (rl, rl), taping_axial=(d0, d0), R0=(R0, R0),
                               rail_origin=[(self._d, r - self._z0)] * 2, inclination=(0.0, 0.0),
                               scan=scan, description=f"bicone h={self._h:.6g} on r={r:.6g} m")

    @classmethod
    def from_dimensionless(cls, h, l, k, d=1.0):
        """The geometry with the paper's dimensionless parameters (27).

        Parameters
        ----------
        h : float
            Conicity ``tan alpha``, > 0.
        l : float
            ``r sin(alpha) / d``, in (0, 1).
        k : float
            ``R / (d h)``, with ``k > 1 - l``.
        d : float, optional
            Semi-distance of the rail axes, the length scale [m] (default 1).

        Returns
        -------
        Wheelset

        Raises
        ------
        ValueError
            Outside the ranges above, or where the geometry they give lies
            outside :class:`Wheelset`'s accepted ranges (``d0 = d (1-l)``,
            ``R0 = d h (k-1+l)``, ``r = l d sqrt(1+h^2)/h``); the message names
            the inputs and the range.

        Examples
        --------
        The set of the paper's Fig. 5:

        >>> g = Wheelset.from_dimensionless(h=0.5, l=0.1, k=1.36)
        >>> round(g.h, 12), round(g.l, 12), round(g.k, 12)
        (0.5, 0.1, 1.36)
        """
        h = real_scalar(h, "h", positive=True)
        l = real_scalar(l, "l")
        k = real_scalar(k, "k")
        d = real_scalar(d, "d", positive=True)
        if not 0.0 < l < 1.0:
            raise ValueError(f"l must be in (0, 1), got {l}")
        # the core inverts (27) and refuses k <= 1 - l (R0 = d h (k - 1 + l)
        # must be positive beyond rounding): with h, l, d checked, its refusal
        # names k
        try:
            params = _core.geometry_from_hlk(h, l, k, d)
        except ValueError:
            raise ValueError(f"k must be > 1 - l = {1.0 - l:.6g} (so that R0 > 0), got {k}") \
                from None
        try:
            return cls(*params)
        except ValueError as exc:
            raise ValueError(f"h={h}, l={l}, k={k}, d={d} give a geometry outside the "
                             f"accepted ranges: {exc}") from None

    @classmethod
    def from_conicity(cls, h, d0, R0, r):
        """The geometry with the conicity ``h = tan(alpha)`` instead of the cone angle.

        Parameters
        ----------
        h : float
            Conicity ``tan alpha``, finite and > 0.
        d0, R0, r : float
            Nominal semi-gauge, rolling radius, rail radius [m], in the ranges
            of :class:`Wheelset`.

        Returns
        -------
        Wheelset
            ``Wheelset(atan(h), d0, R0, r)``.

        Raises
        ------
        ValueError
            A parameter not finite or not > 0, or a geometry outside the
            model.

        Examples
        --------
        >>> g = Wheelset.from_conicity(0.15, d0=0.7175, R0=0.5, r=0.35)
        >>> round(g.h, 15), g.d0
        (0.15, 0.7175)
        """
        h = real_scalar(h, "h", positive=True)
        return cls(math.atan(h), d0, R0, r)

    # -------------------------------------------------------------- parameters
    alpha = property(lambda s: s._p[0], doc="Half cone angle [rad].")
    d0 = property(lambda s: s._p[1], doc="Nominal semi-gauge [m].")
    R0 = property(lambda s: s._p[2], doc="Nominal rolling radius [m].")
    r = property(lambda s: s._p[3], doc="Rail radius [m].")
    h = property(lambda s: s._h, doc="Conicity tan(alpha) [1].")
    d = property(lambda s: s._d, doc="Semi-distance of the rail axes, d0 + r sin(alpha) [m].")
    R = property(lambda s: s._R, doc="Base-circle radius of the bicone, R0 + d0 h [m] (corrected).")
    z0 = property(lambda s: s._z0, doc="Depth of the rail axes below the centre, R0 + r cos(alpha) [m].")
    k = property(lambda s: s._k, doc="R / (d h), eq. (27) [1].")
    l = property(lambda s: s._l, doc="r sin(alpha) / d, eq. (27) [1].")
    psi_singular = property(lambda s: s._psi_singular,
                            doc="The singular lines ``|psi| = atan(1/h)`` [rad].")

    # time histories: composed, see wheelset._dynamics.Dynamics
    simulate = _delegate("simulate")
    phase_portrait = _delegate("phase_portrait")
    vector_field = _delegate("vector_field")
    psi_max_closed = property(lambda s: s._psi_lim,
                              doc="Closed orbits exist for psi_max below this: the saddles "
                                  "if there are any, else the singular lines [rad].  "
                                  "(Orbits near it may leave the cone flanks: "
                                  "ModelDomainWarning.)")
    level_max_closed = property(lambda s: s._level_lim,
                                doc="Closed orbits exist for first-integral levels below this [1].")

    def __repr__(self):
        return (f"Wheelset(alpha={self.alpha!r}, d0={self.d0!r}, R0={self.R0!r}, r={self.r!r})"
                f"  # h={self.h:.6g}, d={self.d:.6g}, R={self.R:.6g}, k={self.k:.6g}, l={self.l:.6g}")

    def __eq__(self, other):
        return isinstance(other, Wheelset) and self._p == other._p

    def __hash__(self):
        return hash(self._p)

    @property
    def params(self):
        """``(alpha, d0, R0, r)``, the independent parameters."""
        return self._p

    def _call(self, ufunc, args, names, ctx=None):
        k = _SCALAR_INDEX.get(ufunc)
        if k is not None:
            for a in args:
                if type(a) is not float:
                    break
            else:
                # Python floats: one element through the same kernel, without
                # the ufunc machinery; errors take the general path for their
                # message
                out = _core.scalar(k, self._p, *args)
                if out[-1] == 0:
                    return out[:-1], 0
        arrs = [as_float_array(a, n) for a, n in zip(args, names)]
        broadcast_shape(arrs, names)
        out = ufunc(*self._p, *arrs)
        check_status(out[-1], arrs, names, ctx or {"psi_singular": self._psi_singular})
        return out[:-1], out[-1]

    # ------------------------------------------------------------ frequencies
    def omega(self, v):
        """Exact angular frequency of small oscillations at speed ``v``, eq. (56).

        ``omega = (|v| / d0) sqrt(h d / R0) = |v| / (d (1 - l) sqrt(k - 1 + l))``.

        Parameters
        ----------
        v : float or array_like
            Signed forward speed [m/s], finite: ``v < 0`` runs the wheelset
            backwards along the track (every rate changes sign, the same
            motion traced in reverse), so frequencies and periods depend on
            ``|v|`` only.

        Returns
        -------
        numpy.float64 or ndarray
            Angular frequency [rad/s], shaped like ``v``.

        Raises
        ------
        ValueError
            ``v`` not finite, or so large that the result overflows (the
            message names ``v``).

        Examples
        --------
        >>> import wheelset
        >>> g = wheelset.standard_gauge(0.2)
        >>> round(float(g.omega(30.0)), 6)
        23.720618
        """
        return _S(self._call(_core.frequencies, (v,), ("v",))[0][0])

    def omega_klingel(self, v):
        """Klingel's approximate angular frequency, eq. (7): ``|v| sqrt(h / (R0 d0))``.

        Parameters
        ----------
        v : float or array_like
            Forward speed [m/s], finite.

        Returns
        -------
        numpy.float64 or ndarray
            Angular frequency [rad/s], shaped like ``v``; below :meth:`omega`
            by the factor ``sqrt(1 - l)`` of (57).

        Raises
        ------
        ValueError
            ``v`` not finite.

        Examples
        --------
        >>> import wheelset
        >>> round(float(wheelset.standard_gauge(0.2).omega_klingel(30.0)), 6)
        22.84161
        """
        return _S(self._call(_core.frequencies, (v,), ("v",))[0][1])

    def klingel_ratio(self):
        """``omega_K / omega = sqrt(1 - l)``, eq. (57), independent of the speed.

        Returns
        -------
        float
            The ratio, in (0, 1).

        Examples
        --------
        >>> import wheelset
        >>> round(float(wheelset.standard_gauge(0.2).klingel_ratio()), 6)
        0.962943
        """
        return np.float64(math.sqrt(1.0 - self.l))

    def klingel_error(self):
        """Relative error of Klingel's frequency, ``1 - omega_K / omega = 1 - sqrt(1 - l)``, eq. (57).

        The wavelength error is ``1 / sqrt(1 - l) - 1``, slightly larger
        (3.8 % against 3.7 % for the standard gauge at ``h = 0.2``).

        Returns
        -------
        float
            The relative frequency error, in (0, 1).

        Examples
        --------
        >>> import wheelset
        >>> round(float(wheelset.standard_gauge(0.2).klingel_error()), 6)
        0.037057
        """
        return np.float64(1.0 - self.klingel_ratio())

    def wavelength_klingel(self):
        """Klingel's wavelength ``2 pi sqrt(R0 d0 / h)``, from eq. (7).

        Returns
        -------
        float
            Wavelength [m].

        Examples
        --------
        >>> import wheelset
        >>> round(float(wheelset.standard_gauge(0.2).wavelength_klingel()), 6)
        8.252289
        """
        return np.float64(2.0 * math.pi / float(self.omega_klingel(1.0)))

    def joly_conicity(self, r_w):
        """Joly's equivalent conicity (9), ``h r_w / (r_w - r)``, for a profile radius ``r_w``.

        ``r_w = inf`` (the conical wheel) gives ``h``, i.e. Klingel's formula.

        Parameters
        ----------
        r_w : float or array_like
            Transverse radius of the wheel profile [m], ``r_w > r``
            (``inf`` allowed).

        Returns
        -------
        numpy.float64 or ndarray
            Equivalent conicity [1], shaped like ``r_w``.

        Raises
        ------
        ValueError
            ``r_w <= r`` or NaN.

        Examples
        --------
        >>> import wheelset
        >>> g = wheelset.standard_gauge(0.2)
        >>> float(g.joly_conicity(float("inf")))
        0.2
        >>> round(float(g.joly_conicity(1.0)), 6)      # 0.2 / (1 - 0.3)
        0.285714
        """
        (hj,), _ = self._call(_core.joly_conicity, (r_w,), ("r_w",),
                              {"psi_singular": 0})
        return _S(hj)

    # --------------------------------------------------------------- geometry
    def position(self, psi, theta):
        """Lateral and vertical position ``(y, z)`` of the wheelset centre.

        Eq. (34), and eq. (35) *corrected* (the printed (35) lacks ``-z0`` and
        gives ``z = z0`` in steady rolling); ``z = 0`` in steady rolling.

        Parameters
        ----------
        psi : float or array_like
            Yaw [rad], ``|h tan psi| < 1``.
        theta : float or array_like
            Roll (theta; the paper's pitch) [rad]; broadcasts with ``psi``.

        Returns
        -------
        y, z : numpy.float64 or ndarray
            Lateral and vertical position [m], broadcast shape of the inputs.

        Raises
        ------
        ValueError
            A state beyond the singular lines or with no contact geometry.

        Examples
        --------
        >>> import wheelset
        >>> g = wheelset.standard_gauge(0.2)
        >>> y, z = g.position(0.0, 1e-3)
        >>> round(float(y), 10), round(float(z), 10)
        (0.0032899973, 3.748e-06)
        """
        (y, z), _ = self._call(_core.position, (psi, theta), ("psi", "theta"))
        return _S(y), _S(z)

    def contact(self, psi, theta, phi=0.0, x=0.0):
        """The full contact configuration of a pose, eqs. (14)-(35).

        Parameters
        ----------
        psi, theta : float or array_like
            Yaw and roll [rad], ``|h tan psi| < 1``.
        phi : float or array_like, optional
            Spin [rad] (moves the material points, not the contact).
        x : float or array_like, optional
            Position along the track [m].

        Returns
        -------
        Contact
            Centre position, surface parameters, contact points and normals,
            rolling radii and contact angles of both contacts, and a status
            per state (see :class:`Contact`); broadcast shape of the inputs.

        Raises
        ------
        ValueError
            A state beyond the singular lines.

        Examples
        --------
        >>> import wheelset
        >>> c = wheelset.standard_gauge(0.2).contact(0.0, 0.0)
        >>> c.chi.tolist(), c.rolling_radius.round(12).tolist()     # at rest: +-d0, R0
        ([0.75, -0.75], [0.46, 0.46])
        """
        (packed,), st = self._call(_core.contact, (psi, theta, phi, x),
                                   ("psi", "theta", "phi", "x"))
        two = lambda i: packed[..., i:i + 2]
        return Contact(y=_S(packed[..., 0]), z=_S(packed[..., 1]), chi=two(2), delta=two(4),
                       xi=two(6), gamma=two(8), rolling_radius=two(10), contact_angle=two(12),
                       points=packed[..., 14:20].reshape(packed.shape[:-1] + (2, 3)),
                       normals=packed[..., 20:26].reshape(packed.shape[:-1] + (2, 3)),
                       status=st)

    def contact_points(self, psi, theta, phi=0.0, x=0.0):
        """Track-frame coordinates of the two contact points (from :meth:`contact`).

        Parameters
        ----------
        psi, theta : float or array_like
            Yaw and roll [rad].
        phi, x : float or array_like, optional
            Spin [rad] and position along the track [m].

        Returns
        -------
        ndarray, shape (..., 2, 3)
            ``[left, right]`` points ``(x, y, z)`` [m].

        Raises
        ------
        ValueError
            A state beyond the singular lines.

        Examples
        --------
        >>> import wheelset
        >>> wheelset.standard_gauge(0.2).contact_points(0.0, 0.0).round(6).tolist()
        [[0.0, 0.75, -0.46], [0.0, -0.75, -0.46]]
        """
        return self.contact(psi, theta, phi, x).points

    # ------------------------------------------------------------------ field
    def B(self, psi, theta, v):
        """The time scale ``B = d tau / dt`` of eq. (43), with the erratum's factor.

        Parameters
        ----------
        psi, theta : float or array_like
            Yaw and roll [rad], ``|h tan psi| < 1``.
        v : float or array_like
            Forward speed [m/s].

        Returns
        -------
        numpy.float64 or ndarray
            ``B`` [1/s], broadcast shape of the inputs.

        Raises
        ------
        ValueError
            A state beyond the singular lines.

        Examples
        --------
        >>> import wheelset
        >>> round(float(wheelset.standard_gauge(0.2).B(0.0, 0.0, 30.0)), 6)
        70.333464
        """
        (b,), _ = self._call(_core.B, (psi, theta, v), ("psi", "theta", "v"))
        return _S(b)

    def rates(self, psi, theta, v):
        """Rates ``(dpsi/dt, dtheta/dt, dphi/dt)`` of rolling without slip at speed ``v``.

        ``v`` is signed: ``rates(psi, theta, -v) = -rates(psi, theta, v)``
        (running backwards); results that would overflow raise ``ValueError``.

        Eqs. (44), (45) *corrected*, (46): ``psi' = -sin(theta) B``,
        ``theta' = h^2 sin(psi) (k - C) B / (cos^2 psi - h^2 sin^2 psi)``,
        ``phi' = C B`` with ``C = (cos theta cos psi - l) / cos^2 psi``.
        The paper's (45) has ``1 - h^2 tan^2 psi`` in the denominator.

        Parameters
        ----------
        psi, theta : float or array_like
            Yaw and roll [rad], ``|h tan psi| < 1``.
        v : float or array_like
            Forward speed [m/s].

        Returns
        -------
        dpsi, dtheta, dphi : numpy.float64 or ndarray
            Rates [rad/s], broadcast shape of the inputs.

        Raises
        ------
        ValueError
            A state beyond the singular lines.

        Examples
        --------
        >>> import wheelset
        >>> dpsi, dtheta, dphi = wheelset.standard_gauge(0.2).rates(0.01, 0.0, 30.0)
        >>> round(float(dtheta), 6), round(float(dphi), 4)
        (0.080007, 65.2215)
        """
        out, _ = self._call(_core.rates, (psi, theta, v), ("psi", "theta", "v"))
        return out if type(out) is tuple else tuple(_S(o) for o in out)

    def field(self, psi, theta, v=None, time="pseudo"):
        """The reduced vector field ``(dpsi, dtheta)``.

        Parameters
        ----------
        psi, theta : float or array_like
            Yaw and roll [rad], ``|h tan psi| < 1``.
        v : float, optional
            Forward speed [m/s]; needed for ``time="physical"``.
        time : {"pseudo", "physical"}
            ``"pseudo"``: eqs. (50), (51) *corrected*, with respect to the
            pseudo-time tau of (48) [rad per unit tau]; ``"physical"``:
            (44)-(45) [rad/s].

        Returns
        -------
        dpsi, dtheta : numpy.float64 or ndarray

        Raises
        ------
        TypeError
            ``time="physical"`` without ``v``.
        ValueError
            An unknown ``time`` or a state beyond the singular lines.

        Examples
        --------
        >>> import wheelset
        >>> dpsi, dtheta = wheelset.standard_gauge(0.2).field(0.01, 0.0)
        >>> float(dpsi) == 0.0, round(float(dtheta), 8)
        (True, 0.00113752)
        """
        if time == "pseudo":
            out, _ = self._call(_core.field_pseudo, (psi, theta), ("psi", "theta"))
            return _S(out[0]), _S(out[1])
        if time == "physical":
            if v is None:
                raise TypeError("field(time='physical') needs the speed v")
            return self.rates(psi, theta, v)[:2]
        raise ValueError(f"time must be 'pseudo' or 'physical', got {time!r}")

    def jacobian(self, psi, theta):
        """Jacobian of the pseudo-time field (50)-(51) with respect to ``(psi, theta)``.

        Parameters
        ----------
        psi, theta : float or array_like
            Yaw and roll [rad], ``|h tan psi| < 1``.

        Returns
        -------
        ndarray, shape (..., 2, 2)
            ``[[dpsi'/dpsi, dpsi'/dtheta], [dtheta'/dpsi, dtheta'/dtheta]]``.

        Raises
        ------
        ValueError
            A state beyond the singular lines.

        Examples
        --------
        At steady rolling the off-diagonal terms are the linear coefficients
        of (54) in pseudo-time, ``-1`` and ``h^2 (k - 1 + l)``:

        >>> import wheelset
        >>> g = wheelset.standard_gauge(0.2)
        >>> J = g.jacobian(0.0, 0.0)
        >>> float(J[0, 1]), round(float(J[1, 0]), 8), round(g.h ** 2 * (g.k - 1 + g.l), 8)
        (-1.0, 0.11374386, 0.11374386)
        """
        out, _ = self._call(_core.jacobian_pseudo, (psi, theta), ("psi", "theta"))
        return np.stack(out, axis=-1).reshape(np.shape(out[0]) + (2, 2))

    def first_integral(self, psi, theta):
        """The first integral ``Phi(psi, theta)``, constant along every motion (not in the paper).

        ``Phi = E(0, 0) - E(psi, theta)`` with
        ``E = cos(theta)/q - A/(q cos psi) - (l/h) atan(q cos(psi)/h)``,
        ``q = sqrt(1 - h^2 tan^2 psi)``, ``A = h^2 k/(1+h^2) + l``.  Zero in
        steady rolling, ``~ theta^2/2 + h^2 (k-1+l) psi^2/2`` near it;
        derived from the corrected (51) by an integrating factor.

        Parameters
        ----------
        psi, theta : float or array_like
            Yaw and roll [rad], ``|h tan psi| < 1``.

        Returns
        -------
        numpy.float64 or ndarray
            ``Phi`` [1], broadcast shape of the inputs.

        Raises
        ------
        ValueError
            A state beyond the singular lines.

        Examples
        --------
        >>> import wheelset
        >>> g = wheelset.standard_gauge(0.2)
        >>> float(g.first_integral(0.0, 0.0))
        0.0
        >>> q = 0.5e-6 + 0.5 * g.h ** 2 * (g.k - 1 + g.l) * 1e-4   # the quadratic form
        >>> bool(abs(float(g.first_integral(0.01, 1e-3)) / q - 1) < 1e-3)
        True
        """
        (e,), _ = self._call(_core.first_integral, (psi, theta), ("psi", "theta"))
        return _S(e)

    # -------------------------------------------------------- linearisation
    def linearise(self, v):
        """Linear and cubic coefficients at steady rolling and speed ``v``, eqs. (54)-(60).

        Parameters
        ----------
        v : float
            Forward speed [m/s], finite.

        Returns
        -------
        Linearisation
            ``a01, b10`` of (54)-(55) [1/s], the frequency ``omega`` of (56)
            [rad/s], the cubic coefficients ``a03, a21, b30, b12`` of (58)
            [1/s], the Poincare-Lyapunov constant (60) (zero: the field is
            reversible) and the steady spin rate ``v / R0`` of (53).

        Raises
        ------
        ValueError
            ``v`` not finite.

        Examples
        --------
        >>> import math, wheelset
        >>> lin = wheelset.standard_gauge(0.2).linearise(30.0)
        >>> bool(abs(lin.omega - math.sqrt(-lin.a01 * lin.b10)) < 1e-12), lin.lyapunov
        (True, 0.0)
        """
        v = real_scalar(v, "v")
        out, _ = self._call(_core.linearise, (v,), ("v",))
        return Linearisation(v, *(float(o) for o in out))

    def fixed_points(self):
        """Origin, saddles and singular lines of the reduced field (Sect. 5, Fig. 5).

        Returns
        -------
        FixedPoints
            The centre at steady rolling, the saddles on the psi axis (none
            for most railway geometries, ``4 k l > 1``), their pseudo-time
            eigenvalues and the singular yaw ``atan(1/h)`` [rad].

        Examples
        --------
        >>> import wheelset
        >>> fp = wheelset.fig5().fixed_points()
        >>> fp.saddles[:, 0].round(4).tolist(), round(fp.psi_singular, 4)
        ([-0.9073, 0.9073], 1.1071)
        """
        n, psi_s, eig_s, eig_o, psi_sing = (float(x) for x in _core.fixed_points(*self._p)[:-1])
        saddles = np.array([[-psi_s, 0.0], [psi_s, 0.0]]) if n else np.empty((0, 2))
        return FixedPoints(origin=(0.0, 0.0), saddles=saddles, eig_origin=eig_o,
                           eig_saddle=eig_s, psi_singular=psi_sing)

    # ------------------------------------------------------------------ orbits
    def _amplitude(self, kw):
        given = [(n, code, kw[n]) for n, code in _AMP_KINDS if kw.get(n) is not None]
        if len(given) != 1:
            raise TypeError("give exactly one amplitude: psi_max=, theta_max=, y_max= or level=")
        name, code, val = given[0]
        arr = as_float_array(val, name)
        if not np.all(np.isfinite(arr)):
            raise ValueError(f"{name} must be finite")
        floor = AMPLITUDE_MIN[name] * (self.d if name == "y_max" else 1.0)
        if not np.all(arr >= floor):
            raise ValueError(f"{name} must be >= {floor:.3g}{' (1e-12 d)' if name == 'y_max' else ''}"
                             f" (got {arr[~(arr >= floor)].flat[0]}); for the small-amplitude "
                             "limit call the method without an amplitude")
        return name, code, arr

    @_amplitude_doc
    def orbit_info(self, *, psi_max=None, theta_max=None, y_max=None, level=None):
        """Closed orbits with the given amplitude(s): amplitudes, level and period.

        Periods are computed by quadrature along the level set of the first
        integral, with the square-root end points removed by
        ``psi = psi_max sin u``; converged to 1e-14 relative.  Warns
        (:class:`ModelDomainWarning`) where the orbit exists but a contact
        leaves its cone flank on it.

        Parameters
        ----------
        psi_max, theta_max, y_max, level : float or array_like, optional
            Exactly one:{AMPLITUDES}

        Returns
        -------
        OrbitInfo
            ``psi_max`` [rad], ``theta_max`` [rad], ``y_max`` [m], ``level``,
            ``tau_period`` (pseudo-time of (48)) and ``wavelength`` [m],
            shaped like the amplitude given.

        Raises
        ------
        TypeError
            Not exactly one amplitude given.
        ValueError
            An amplitude not finite and > 0, or without a closed orbit (beyond
            the separatrix or the singular lines).

        Examples
        --------
        >>> import wheelset
        >>> oi = wheelset.standard_gauge(0.2).orbit_info(y_max=0.003)
        >>> round(float(oi.psi_max), 8), round(float(oi.wavelength), 6)
        (0.00270372, 7.946496)
        """
        name, code, arr = self._amplitude(dict(psi_max=psi_max, theta_max=theta_max,
                                               y_max=y_max, level=level))
        out = _core.orbit(*self._p, float(code), arr)
        check_status(out[-1], [arr], [name], {"psi_lim": self._psi_lim,
                                              "level_lim": self._level_lim})
        warn_cone(out[-1], "orbit")
        return OrbitInfo(*(_S(o) for o in out[:-1]))

    @_amplitude_doc
    def wavelength(self, *, psi_max=None, theta_max=None, y_max=None, level=None):
        """Wavelength ``v T`` of the oscillation, independent of ``v``.

        Parameters
        ----------
        psi_max, theta_max, y_max, level : float or array_like, optional
            At most one:{AMPLITUDES}
            With none: the small-amplitude limit ``2 pi v / omega`` of (56).

        Returns
        -------
        float or numpy.float64 or ndarray
            Wavelength [m]: the linear one with no amplitude, else the exact
            nonlinear one (see :meth:`orbit_info`), shaped like the amplitude.

        Raises
        ------
        TypeError
            Not exactly one amplitude given.
        ValueError
            An amplitude not finite and > 0, or without a closed orbit (beyond
            the separatrix or the singular lines).

        Examples
        --------
        >>> import wheelset
        >>> g = wheelset.standard_gauge(0.2)
        >>> round(float(g.wavelength()), 6), round(float(g.wavelength(y_max=0.003)), 6)
        (7.946486, 7.946496)
        """
        kw = dict(psi_max=psi_max, theta_max=theta_max, y_max=y_max, level=level)
        if all(v is None for v in kw.values()):
            return np.float64(2.0 * math.pi / float(self.omega(1.0)))
        return self.orbit_info(**kw).wavelength

    @_amplitude_doc
    def period(self, v, *, psi_max=None, theta_max=None, y_max=None, level=None):
        """Period ``T = wavelength / |v|`` (small-amplitude limit ``2 pi / omega`` with no amplitude).

        Parameters
        ----------
        v : float or array_like
            Forward speed [m/s], finite and non-zero.
        psi_max, theta_max, y_max, level : float or array_like, optional
            At most one:{AMPLITUDES}

        Returns
        -------
        numpy.float64 or ndarray
            Period [s].

        Raises
        ------
        ValueError
            ``v`` zero or not finite; a bad amplitude (see :meth:`orbit_info`).

        Examples
        --------
        >>> import wheelset
        >>> round(float(wheelset.standard_gauge(0.2).period(30.0)), 6)
        0.264883
        """
        v = as_float_array(v, "v")
        if not np.all(np.isfinite(v)) or np.any(v == 0):
            raise ValueError("v must be finite and non-zero")
        lam = self.wavelength(psi_max=psi_max, theta_max=theta_max, y_max=y_max, level=level)
        broadcast_shape([lam, v], ["amplitude", "v"])
        with np.errstate(over="ignore"):
            T = lam / np.abs(v)
        return _S(finite_result(T, "v is too small in magnitude: the period "
                                   "wavelength/|v| overflows double precision"))

    @_amplitude_doc
    def frequency(self, v, *, psi_max=None, theta_max=None, y_max=None, level=None):
        """Angular frequency ``2 pi / T`` at the given amplitude (``omega`` of (56) with none).

        Parameters
        ----------
        v : float or array_like
            Forward speed [m/s], finite and non-zero.
        psi_max, theta_max, y_max, level : float or array_like, optional
            At most one:{AMPLITUDES}

        Returns
        -------
        numpy.float64 or ndarray
            Angular frequency [rad/s].

        Raises
        ------
        ValueError
            ``v`` zero or not finite; a bad amplitude (see :meth:`orbit_info`).

        Examples
        --------
        >>> import wheelset
        >>> g = wheelset.standard_gauge(0.2)
        >>> bool(abs(float(g.frequency(30.0)) / float(g.omega(30.0)) - 1) < 1e-12)
        True
        """
        T = self.period(v, psi_max=psi_max, theta_max=theta_max, y_max=y_max, level=level)
        with np.errstate(over="ignore", divide="ignore"):
            f = 2.0 * math.pi / T
        return _S(finite_result(f, "v is too large in magnitude: the frequency 2 pi/T "
                                   "overflows"))

    @_amplitude_doc
    def equivalent_conicity(self, *, psi_max=None, theta_max=None, y_max=None, level=None):
        """Equivalent conicity, eq. (8) *corrected*: ``h* = omega^2 R0 d0 / v^2``.

        The conicity that makes Klingel's (7) give the exact frequency; it is
        independent of ``v``.  The paper prints (8) upside down.

        Parameters
        ----------
        psi_max, theta_max, y_max, level : float or array_like, optional
            At most one:{AMPLITUDES}
            With none: the linear value ``h / (1 - l)``.

        Returns
        -------
        numpy.float64 or ndarray
            Equivalent conicity [1].

        Raises
        ------
        TypeError
            Not exactly one amplitude given.
        ValueError
            An amplitude not finite and > 0, or without a closed orbit (beyond
            the separatrix or the singular lines).

        Examples
        --------
        >>> import wheelset
        >>> g = wheelset.standard_gauge(0.2)
        >>> round(float(g.equivalent_conicity()), 8), round(g.h / (1 - g.l), 8)
        (0.21568929, 0.21568929)
        """
        lam = self.wavelength(psi_max=psi_max, theta_max=theta_max, y_max=y_max, level=level)
        om = 2.0 * math.pi / np.asarray(lam)
        (hs,), _ = self._call(_core.equivalent_conicity, (1.0, om), ("v", "omega"))
        return _S(hs)

    @_amplitude_doc
    def orbit(self, n=256, *, psi_max=None, theta_max=None, y_max=None, level=None):
        """The closed orbit with one amplitude, sampled at ``n`` points without integration.

        Parameters
        ----------
        n : int
            Number of points, an integer in [1, 1e8].
        psi_max, theta_max, y_max, level : float, optional
            Exactly one:{AMPLITUDES}

        Returns
        -------
        Orbit
            ``psi``, ``theta`` [rad], arrays of shape ``(n,)`` once round the
            orbit (a closed curve: the first point is not repeated), and its
            :class:`OrbitInfo`.

        Raises
        ------
        TypeError
            Not exactly one amplitude, or more than one value.
        ValueError
            An amplitude not finite and > 0, or without a closed orbit (beyond
            the separatrix or the singular lines).

        Examples
        --------
        >>> import wheelset
        >>> o = wheelset.standard_gauge(0.2).orbit(8, y_max=0.003)
        >>> o.psi.shape, round(float(o.psi.max()), 8)
        ((8,), 0.00270372)
        """
        n = integer(n, "n", 1, N_MAX)
        info = self.orbit_info(psi_max=psi_max, theta_max=theta_max, y_max=y_max, level=level)
        if np.ndim(info.psi_max):
            raise TypeError("orbit() takes one amplitude; use orbit_info() for many")
        u = np.linspace(0.0, 2.0 * math.pi, n, endpoint=False)
        psi, theta, st = _core.orbit_point(*self._p, info.psi_max, u)
        check_status(st, [u], ["u"])
        return Orbit(psi=psi, theta=theta, info=info)

    def separatrix(self, n=256):
        """The heteroclinic loop through the two saddles (the paper's Fig. 5).

        Parameters
        ----------
        n : int
            Number of intervals, an integer in [1, 1e8]; ``n + 1`` points (the
            loop is closed).

        Returns
        -------
        psi, theta : ndarray, shape (n + 1,)
            Yaw and roll [rad] along the loop.

        Raises
        ------
        ValueError
            The geometry has no saddles (most railway geometries:
            ``4 k l > 1``); the closed orbits then reach towards the singular
            lines.

        Examples
        --------
        >>> import wheelset
        >>> psi, theta = wheelset.fig5().separatrix(8)
        >>> psi.shape, round(float(abs(psi).max()), 4)
        ((9,), 0.9073)
        """
        n = integer(n, "n", 1, N_MAX)
        fp = self.fixed_points()
        if not len(fp.saddles):
            raise ValueError("this geometry has no saddles on the psi axis (4 k l > 1 or "
                             "they lie beyond the singular lines), hence no separatrix")
        psi_s = fp.saddles[1, 0]
        u = np.linspace(0.0, 2.0 * math.pi, n + 1)
        psi, theta, st = _core.orbit_point(*self._p, psi_s, u)
        check_status(st, [u], ["u"])
        return psi, theta

    def nonlinearity(self, amplitude="y_max"):
        """First amplitude correction of the wavelength: ``lambda ~ lambda0 (1 + c A^2)``.

        Computed from the exact quadrature at two small amplitudes with
        Richardson extrapolation.

        Parameters
        ----------
        amplitude : {"y_max", "psi_max", "theta_max"}
            The amplitude ``A``: lateral [m] or yaw or roll [rad].

        Returns
        -------
        float
            ``c`` [1/m^2 for ``"y_max"``, 1/rad^2 otherwise].

        Raises
        ------
        ValueError
            An unknown ``amplitude``.

        Examples
        --------
        >>> import wheelset
        >>> g = wheelset.standard_gauge(0.2)
        >>> c = g.nonlinearity("y_max")
        >>> bool(abs(float(g.wavelength(y_max=1e-3)) / g.wavelength() - 1 - c * 1e-6) < 1e-9)
        True
        """
        if amplitude not in ("y_max", "psi_max", "theta_max"):
            raise ValueError("amplitude must be 'y_max', 'psi_max' or 'theta_max'")
        lam0 = self.wavelength()
        # amplitudes small enough for the A^4 term to be negligible but large
        # enough that lambda/lambda0 - 1 keeps many digits: the orbit through
        # psi_max = 0.01 (scaled into the domain) measured in each amplitude,
        # by the core's own orbit computation
        p = 1e-2 * min(1.0, 0.2 * self._psi_lim)
        f, A2 = [], []
        for info in (self.orbit_info(psi_max=p), self.orbit_info(psi_max=p / 2)):
            a2 = float(getattr(info, amplitude)) ** 2
            f.append((float(info.wavelength) / lam0 - 1.0) / a2)
            A2.append(a2)
        # f = c + e A^2 + ...: eliminate e between the two orbits
        return np.float64((f[1] * A2[0] - f[0] * A2[1]) / (A2[0] - A2[1]))
