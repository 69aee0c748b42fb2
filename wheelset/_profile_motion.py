"""The exact kinematic oscillation of a wheelset with real profiles: the 3D
contact with yaw, the no-slip rates, trajectories with contact jumps, and
the wavelength against amplitude.

The numerics are the C core's (``csrc/ws_yaw.c``); this module validates
inputs and names the core's arrays.  :class:`ProfileWheelset` delegates to
the functions here.

Pose variables: ``(y, psi)``, the lateral displacement and the yaw.  The roll
``theta`` (the rotation about the track axis; the paper's "pitch") and the
height of the centre are solved so that both wheels touch their rails.  For
real profiles ``y`` and ``psi`` stay continuous through a contact jump, while
the roll's rate jumps, so ``(y, psi)`` is the state of the motion.
"""
import math
from dataclasses import dataclass

import numpy as np

from . import _core
from ._errors import as_float_array, real_scalar

__all__ = ["YawContact", "ProfileTrajectory"]

#: the contact with yaw is solved for |psi| below this [rad]
PSI_LIMIT = 0.2

_WHY = {
    _core.WS_ENOCONTACT: "a wheel is nowhere above its rail (derailed)",
    _core.WS_ECONVERGE: "the contact iteration did not converge (a branch of the contact "
                        "ended, or the roll iteration failed)",
    _core.WS_EDOMAIN: "the motion reached the end of the single-contact model: a contact at "
                      "the flange (contact angle 45 degrees), or a yaw of "
                      f"{PSI_LIMIT} rad",
    _core.WS_ESINGULAR: "the line through the contact points gives no finite rolling rate",
    _core.WS_ENOORBIT: "no closed orbit: psi does not return to zero within 100 m of track, "
                       "or the start lies at the end of a profile's data",
    _core.WS_EMAXSTEPS: "too many contact jumps or integrator steps (persistent two-point "
                        "contact, or a chattering jump)",
    _core.WS_ESTEPSIZE: "the integrator's step size underflowed (the contact branch ends "
                        "where the motion needs it)",
    _core.WS_ERHS: "the contact failed inside the integration",
}


def _why(code):
    return _WHY.get(int(code), f"C core status {int(code)}")


def _fmt(x):
    return np.array2string(np.asarray(x), precision=6, threshold=6, edgeitems=2)


@dataclass(frozen=True, repr=False)
class YawContact:
    """The 3D contact of a profile wheelset at poses ``(y, psi)``.

    Arrays have the broadcast shape of ``(y, psi)`` (``...``); per-wheel
    fields have a last axis ``[left, right]``.  SI units, radians.

    Attributes
    ----------
    y, psi : ndarray
        The pose given: lateral displacement [m] and yaw [rad].
    roll : ndarray
        Roll angle theta solved for contact, left wheel up positive [rad].
    z : ndarray
        Height of the centre above its centred, unyawed position [m].
    wheel_lateral : ndarray, shape (..., 2)
        Contact point on each wheel in its profile coordinates (from the
        taping line, positive towards the field side) [m].
    delta : ndarray, shape (..., 2)
        Angle of the contact on its wheel circle, 0 at the circle's lowest
        point in the body frame [rad].
    points : ndarray, shape (..., 2, 3)
        Contact points in the track frame, ``X`` relative to the centre [m].
    normals : ndarray, shape (..., 2, 3)
        Unit contact normals, from the wheel into the rail.
    rolling_radius : ndarray, shape (..., 2)
        Distance of each contact point from the axle [m].
    contact_angle : ndarray, shape (..., 2)
        Tilt of each normal from the vertical in the cross-section, positive
        where the rail rises towards the field side [rad].
    shift : ndarray, shape (..., 2)
        Longitudinal shift of each contact: signed distance ahead (+X) of
        the vertical plane through the axle [m].
    second_gap : ndarray, shape (..., 2)
        Gap of the next-lowest local minimum of each wheel's gap above the
        contact's: how far a second contact point is from touching [m].
    flange : ndarray of bool, shape (..., 2)
        ``True`` where the contact angle exceeds 45 degrees (flange branch;
        ``False``: tread branch).
    status : ndarray of int
        0, or ``WS_WEDGE`` (3) where a contact lies at the end of a
        profile's data.
    """
    y: np.ndarray
    psi: np.ndarray
    roll: np.ndarray
    z: np.ndarray
    wheel_lateral: np.ndarray
    delta: np.ndarray
    points: np.ndarray
    normals: np.ndarray
    rolling_radius: np.ndarray
    contact_angle: np.ndarray
    shift: np.ndarray
    second_gap: np.ndarray
    flange: np.ndarray
    status: np.ndarray

    def __repr__(self):
        return (f"YawContact(y={_fmt(self.y)}, psi={_fmt(self.psi)}, roll={_fmt(self.roll)}, "
                f"shift={_fmt(self.shift)})")


def _pose(y, psi):
    y = as_float_array(y, "y")
    psi = as_float_array(psi, "psi")
    y, psi = np.broadcast_arrays(y, psi)
    if not (np.all(np.isfinite(y)) and np.all(np.isfinite(psi))):
        raise ValueError("y and psi must be finite")
    if np.any(np.abs(psi) >= PSI_LIMIT):
        raise ValueError(f"psi must be in (-{PSI_LIMIT}, {PSI_LIMIT}) rad")
    return y, psi


def _unpack(pw, tab, y, psi, status):
    shape = y.shape

    def two(a):
        return tab[:, a:a + 2].reshape(shape + (2,))

    def three(a):
        return tab[:, a:a + 6].reshape(shape + (2, 3))

    return YawContact(
        y=y.copy(), psi=psi.copy(), roll=tab[:, 0].reshape(shape),
        z=(tab[:, 1] - pw._zc0).reshape(shape), wheel_lateral=pw._wheel_lateral(two(2)),
        delta=two(4), points=three(6), normals=three(12), rolling_radius=two(18),
        contact_angle=two(20), shift=two(22), second_gap=two(24),
        flange=two(28) > 0.5, status=status.reshape(shape))


def _raise_bad(status, y, psi, what):
    bad = status < 0
    if bad.any():
        i = int(np.flatnonzero(bad.ravel())[0])
        raise ValueError(f"no {what} at y = {y.ravel()[i]:.6g} m, psi = {psi.ravel()[i]:.6g} rad:"
                         f" {_why(status.ravel()[i])} ({int(bad.sum())} of {bad.size} poses)")


def contact(pw, y, psi):
    """The 3D contact at poses ``(y, psi)``; see :meth:`ProfileWheelset.contact`."""
    y, psi = _pose(y, psi)
    tab, _, st = _core.ycontact(pw._pair, np.ascontiguousarray(y.ravel()),
                                np.ascontiguousarray(psi.ravel()))
    _raise_bad(st, y, psi, "contact")
    return _unpack(pw, tab, y, psi, st)


def rates(pw, y, psi, v):
    """No-slip rates at ``(y, psi)`` and speed ``v``; see :meth:`ProfileWheelset.rates`."""
    y, psi = _pose(y, psi)
    v = as_float_array(v, "v")
    if not np.all(np.isfinite(v)):
        raise ValueError("v must be finite")
    y, psi, v = np.broadcast_arrays(y, psi, v)
    _, r, st = _core.ycontact(pw._pair, np.ascontiguousarray(y.ravel()),
                              np.ascontiguousarray(psi.ravel()), np.ascontiguousarray(v.ravel()))
    _raise_bad(st, y, psi, "rolling rate")
    r = r.reshape(y.shape + (5,))
    return tuple(r[..., i] for i in range(5))


def _amplitudes(y_max):
    ym = as_float_array(y_max, "y_max")
    if not np.all(np.isfinite(ym)) or np.any(ym <= 0) or np.any(ym > 0.02):
        raise ValueError("y_max must be in (0, 0.02] m")
    return ym


def _tolerances(rtol, atol, max_jumps):
    rtol = real_scalar(rtol, "rtol", positive=True)
    if not 1e-14 <= rtol < 1e-2:
        raise ValueError(f"rtol must be in [1e-14, 1e-2), got {rtol}")
    atol = real_scalar(atol, "atol")
    if atol < 0:
        raise ValueError(f"atol must be >= 0, got {atol}")
    if isinstance(max_jumps, bool) or not isinstance(max_jumps, (int, np.integer)) or \
            not 0 <= max_jumps <= 1000000:
        raise ValueError(f"max_jumps must be an integer in [0, 1e6], got {max_jumps!r}")
    return rtol, atol, int(max_jumps)


def _flange_note(pw, a):
    """Why an orbit may fail: it reaches the flange, where the contact passes
    through folds of the gap and the single-point rigid model ends."""
    try:
        cg = pw.contact_geometry(np.linspace(-a, a, 201))
    except ValueError:
        return ""
    if not cg.flange.any():
        return ""
    i = int(np.flatnonzero(cg.flange.any(axis=-1))[0])
    return (f"; the orbit reaches flange contact (contact angle above 45 degrees at "
            f"y = {cg.y[i]:.4g} m at zero yaw), where the single-point kinematic model ends")


def _end_reason(pw, status, a):
    """Why a motion through lateral positions up to ``|a|`` ended: the core's
    reason, and the flange where the zero-yaw geometry shows one on the way
    (for the core's end of the single-contact model, that is the reason)."""
    note = _flange_note(pw, a)
    if note and int(status) == _core.WS_EDOMAIN:
        return note[2:]
    return _why(status) + note


def wavelength(pw, y_max, *, rtol=1e-10, atol=1e-13, max_jumps=1000, full=False):
    """Exact wavelength through ``(y_max, psi = 0)``; see :meth:`ProfileWheelset.wavelength`."""
    from ._profile_orbits import centre_start
    ym = _amplitudes(y_max)
    rtol, atol, max_jumps = _tolerances(rtol, atol, max_jumps)
    # the amplitude is measured from the equilibrium (0 for a symmetric pair)
    start = centre_start(pw, ym)
    lam, ymin, nj, st = _core.ywavelength(pw._pair, np.ascontiguousarray(start.ravel()),
                                          rtol, atol, max_jumps)
    if np.any(st < 0):
        i = int(np.flatnonzero(st < 0)[0])
        a = float(start.ravel()[i])
        raise ValueError(f"no kinematic orbit through y = {a:.6g} m (amplitude "
                         f"{float(ym.ravel()[i]):.6g} m): {_end_reason(pw, st[i], a)}")
    lam = lam.reshape(ym.shape)
    if full:
        return (lam[()] if lam.ndim == 0 else lam, ymin.reshape(ym.shape),
                nj.reshape(ym.shape))
    return lam[()] if lam.ndim == 0 else lam


def period(pw, v, y_max, **kw):
    """Period ``lambda / |v|`` [s]; see :meth:`ProfileWheelset.period`."""
    v = as_float_array(v, "v")
    if not np.all(np.isfinite(v)) or np.any(v == 0):
        raise ValueError("v must be finite and non-zero")
    out = np.asarray(wavelength(pw, y_max, **kw)) / np.abs(v)
    return out[()] if out.ndim == 0 else out


def equivalent_conicity_exact(pw, y_max, **kw):
    """``(2 pi / lambda)^2 r0 e0`` from the exact wavelength; see
    :meth:`ProfileWheelset.equivalent_conicity`."""
    lam = np.asarray(wavelength(pw, y_max, **kw))
    out = (2 * math.pi / lam) ** 2 * pw.r0 * pw.e0
    return out[()] if out.ndim == 0 else out


@dataclass(frozen=True, repr=False)
class ProfileTrajectory:
    """A kinematic motion of a profile wheelset, sampled in time.

    Attributes
    ----------
    t : ndarray
        Sample times [s].
    x : ndarray
        Distance along the track, ``v t`` [m].
    y, psi : ndarray
        Lateral displacement [m] and yaw [rad] (continuous through jumps).
    contact : YawContact
        The contact at every sample (roll, height, contact points, ...);
        ``second_gap`` is NaN where the contact was followed along its
        branch rather than found by a global search.
    wavelength : float
        Length of track of one period of this (closed) orbit [m].
    jump_t, jump_y, jump_psi : ndarray
        Time [s] and pose of each contact jump in the span, located as an
        event on the state.
    jump_wheel : ndarray of int
        The wheel whose contact jumps (0 left, 1 right).
    jump_from, jump_to : ndarray
        Contact point on that wheel before / after, in its profile
        coordinates [m].
    """
    t: np.ndarray
    x: np.ndarray
    y: np.ndarray
    psi: np.ndarray
    contact: YawContact
    wavelength: float
    jump_t: np.ndarray
    jump_y: np.ndarray
    jump_psi: np.ndarray
    jump_wheel: np.ndarray
    jump_from: np.ndarray
    jump_to: np.ndarray

    @property
    def theta(self):
        """The roll at every sample, ``contact.roll`` [rad] (the bicone's
        :class:`Trajectory` name, so :func:`wheelset.compare` reads it)."""
        return self.contact.roll

    @property
    def z(self):
        """Height of the centre at every sample, ``contact.z`` [m]."""
        return self.contact.z

    def __repr__(self):
        return (f"ProfileTrajectory({self.t.size} samples to t = {self.t[-1]:.6g} s, "
                f"wavelength {self.wavelength:.6g} m, {self.jump_t.size} contact jumps)")


def simulate(pw, y0, psi0, v, t, *, rtol=1e-10, atol=1e-13, max_jumps=100000):
    """Trajectory from ``(y0, psi0)``; see :meth:`ProfileWheelset.simulate`."""
    y0 = real_scalar(y0, "y0")
    psi0 = real_scalar(psi0, "psi0")
    if abs(psi0) >= PSI_LIMIT:
        raise ValueError(f"psi0 must be in (-{PSI_LIMIT}, {PSI_LIMIT}) rad")
    v = real_scalar(v, "v")
    if v <= 0:
        raise ValueError(f"v must be > 0 (the motion is reversible: run backwards by "
                         f"mirroring psi), got {v}")
    t = as_float_array(t, "t").ravel()
    if t.size < 1 or not np.all(np.isfinite(t)) or np.any(t < 0) or np.any(np.diff(t) < 0):
        raise ValueError("t must be a non-empty, finite, non-decreasing array of times >= 0")
    rtol, atol, max_jumps = _tolerances(rtol, atol, max_jumps)
    s = np.ascontiguousarray(v * t)
    x, tab, lam, jumps, st = _core.ysimulate(pw._pair, y0, psi0, s, rtol, atol, max_jumps)
    if st < 0:
        raise ValueError(f"no kinematic motion from y0 = {y0:.6g} m, psi0 = {psi0:.6g} rad: "
                         f"{_end_reason(pw, st, abs(y0))}")
    con = _unpack(pw, tab, x[:, 0], x[:, 1], np.zeros(t.size, dtype=np.intc))
    j = jump_fields(pw, jumps)
    return ProfileTrajectory(
        t=t.copy(), x=s, y=x[:, 0].copy(), psi=x[:, 1].copy(), contact=con, wavelength=lam,
        jump_t=j["s"] / v, jump_y=j["y"], jump_psi=j["psi"], jump_wheel=j["wheel"],
        jump_from=j["from"], jump_to=j["to"])


def jump_fields(pw, jumps):
    """The core's jump rows ``(s, y, psi, wheel, Yb from, Yb to)`` as named
    arrays, the contact points in each wheel's profile coordinates."""
    taping = np.asarray(pw.taping_axial)
    side = jumps[:, 3].astype(np.intp)
    sign = np.where(side == 0, 1.0, -1.0)
    return {"s": jumps[:, 0].copy(), "y": jumps[:, 1].copy(), "psi": jumps[:, 2].copy(),
            "wheel": side, "from": sign * jumps[:, 4] - taping[side],
            "to": sign * jumps[:, 5] - taping[side]}
