"""A wheelset with real wheel and rail profiles: placement, the zero-yaw contact
geometry functions and the EN 15302 equivalent conicity.

The numerics are the C core's (``csrc/ws_profile.c``); this module places the
profiles (flange-back spacing, gauge 14 mm below the top of the rails, rail
inclination) and turns the core's tables into named NumPy arrays.

Frames (SI units, radians): the track frame has ``Y`` lateral, positive
towards the left rail, and ``Z`` up, ``Z = 0`` at the top of the rails; the
wheelset's body frame has the axle along ``Yb``.  Index 0 of every
two-element axis is the left wheel/rail, index 1 the right.
"""
import math
import os
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field

import numpy as np

from . import _core
from ._errors import as_float_array, real_scalar

__all__ = ["ProfileWheelset", "ContactGeometry"]

#: depth below the top of the rail at which the gauge is measured (EN 13674-1) [m]
GAUGE_DEPTH = 0.014
#: lateral distance of the taping line from the wheel's back face (EN 13715) [m]
TAPING_LINE = 0.070


def _fmt(x):
    return np.array2string(np.asarray(x), precision=6, threshold=6, edgeitems=2)


@dataclass(frozen=True, repr=False)
class ContactGeometry:
    """The contact geometry functions at zero yaw, over an array of ``y``.

    Arrays have the shape of the ``y`` given (``...``); per-wheel fields have a
    last axis of length 2, ``[left, right]``.  SI units, radians.

    Attributes
    ----------
    y : ndarray
        Lateral displacement of the wheelset, positive to the left [m].
    roll : ndarray
        Roll angle (theta, the rotation about the track axis; the paper's
        "pitch"), positive when the left wheel rises [rad].
    z : ndarray
        Height of the wheelset's centre above its centred position [m].
    delta_r : ndarray
        Rolling radius difference ``r_left - r_right`` [m].
    rolling_radius : ndarray, shape (..., 2)
        Distance of each contact point from the axle [m].
    contact_angle : ndarray, shape (..., 2)
        Tilt of each contact normal from the vertical, positive when the
        rail surface rises towards the field side (tread and flange) [rad].
    wheel_lateral : ndarray, shape (..., 2)
        Contact point on each wheel, in the wheel's profile coordinates
        (from the taping line, positive towards the field side) [m].
    rail_lateral, rail_height : ndarray, shape (..., 2)
        Contact point on each rail in track coordinates (``Y``, ``Z``) [m].
    second_gap : ndarray, shape (..., 2)
        Vertical gap at the next-lowest local minimum of each wheel's gap: how
        far a second contact point is from touching [m] (``inf`` if none).
    two_point : ndarray of bool
        ``True`` where a second point on either wheel is within
        ``two_point_gap`` of contact (two-point or near two-point contact).
    flange : ndarray of bool, shape (..., 2)
        ``True`` where the contact angle exceeds ``flange_angle``.
    jumps : ndarray
        ``y`` of each jump of a contact point found between the given ``y``
        (sorted), located by bisection to ``jump_ytol`` [m].
    jump_wheel : ndarray of int
        Which wheel's contact jumps at each of ``jumps`` (0 left, 1 right).
    jump_from, jump_to : ndarray
        The contact point on that wheel just below and just above the jump,
        in the wheel's profile coordinates [m].
    status : ndarray of int
        The core's status per ``y``: 0, or ``WS_WEDGE`` (3) where a contact
        lies at the end of a profile's data.
    two_point_gap, flange_angle : float
        The thresholds used [m], [rad].
    """
    y: np.ndarray
    roll: np.ndarray
    z: np.ndarray
    delta_r: np.ndarray
    rolling_radius: np.ndarray
    contact_angle: np.ndarray
    wheel_lateral: np.ndarray
    rail_lateral: np.ndarray
    rail_height: np.ndarray
    second_gap: np.ndarray
    two_point: np.ndarray
    flange: np.ndarray
    jumps: np.ndarray
    jump_wheel: np.ndarray
    jump_from: np.ndarray
    jump_to: np.ndarray
    status: np.ndarray
    two_point_gap: float = field(default=1e-5)
    flange_angle: float = field(default=math.radians(45.0))

    def __repr__(self):
        return (f"ContactGeometry(y={_fmt(self.y)}, roll={_fmt(self.roll)}, "
                f"delta_r={_fmt(self.delta_r)}, jumps={_fmt(self.jumps)}, "
                f"two_point={int(np.sum(self.two_point))} of {np.size(self.two_point)})")


def _incline(lateral, height, beta):
    """Rotate a rail profile by ``beta`` towards the track centre (the head's
    top then rises towards the field side, as a 1:40 tread does)."""
    c, s = math.cos(beta), math.sin(beta)
    return lateral * c - height * s, lateral * s + height * c


#: steepest rail slope kept for the contact search (89 degrees); steeper parts
#: of an inclined flank are never touched by a wheel and make the spline stiff
MAX_RAIL_SLOPE = 50.0


def _monotone_run(u, z, name):
    """The longest run of the profile around its highest point along which the
    lateral coordinate increases and the slope stays below MAX_RAIL_SLOPE:
    inclining a near-vertical flank can make a rail profile double-valued (a
    1:20 flank inclined 1:20 is vertical), and the contact only needs the head."""
    top = int(np.argmax(z))
    # ok[i]: the step from point i to i + 1 goes forward and is not too steep;
    # the run extends from the top to the nearest bad step on either side
    du = np.diff(u)
    ok = (du > 1e-9) & (np.abs(np.diff(z)) < MAX_RAIL_SLOPE * du)
    bad = np.flatnonzero(~ok[:top])
    lo = int(bad[-1]) + 1 if bad.size else 0
    bad = np.flatnonzero(~ok[top:])
    hi = top + int(bad[0]) if bad.size else len(u) - 1
    if hi - lo + 1 < 5:
        raise ValueError(f"{name}: fewer than 5 points of the inclined rail head are a "
                         "function of the lateral coordinate")
    return u[lo:hi + 1], z[lo:hi + 1]


def _gauge_point(u, z, name):
    """Lateral of the gauge face 14 mm below the top (the gauge side is at
    negative lateral), interpolated on the profile's gauge-side run."""
    top = int(np.argmax(z))
    target = z[top] - GAUGE_DEPTH
    below = np.flatnonzero(z[:top + 1] <= target)
    if below.size == 0:
        raise ValueError(f"{name}: the profile does not reach {GAUGE_DEPTH * 1e3:g} mm below "
                         "the top of the rail on the gauge side, where the gauge is measured "
                         f"(it reaches {1e3 * (z[top] - z[:top + 1].min()):.3g} mm)")
    i = int(below[-1])      # last point at or below the gauge depth before the top
    # linear interpolation between i and i+1, which straddle the depth
    t = (target - z[i]) / (z[i + 1] - z[i])
    return u[i] + t * (u[i + 1] - u[i])


#: points per piece of a long contact table (see ProfileWheelset._table)
_TABLE_PIECE = 1024


class ProfileWheelset:
    """A wheelset with real wheel and rail profiles, placed on a track.

    Build it with :meth:`wheelset.Wheelset.from_profiles` (or, for the
    paper's bicone through the same machinery, :meth:`Wheelset.as_profiles`).

    Attributes
    ----------
    wheels : tuple of profiles.Wheel
        ``(left, right)`` wheel profiles, each in its own profile frame.
    rails : tuple of profiles.Rail
        ``(left, right)`` rail profiles, each in its own frame (not inclined).
    R0 : tuple of float
        Rolling radius of each wheel at its taping line [m].
    r0 : float
        Mean rolling radius of the centred wheelset [m].
    e0 : float
        Half the lateral distance between the two contact points of the
        centred wheelset [m] (EN 15302's ``e0``).
    """

    def __init__(self, wheels, rails, *, taping_axial, R0, rail_origin, inclination,
                 scan=5e-4, description=""):
        self.wheels = tuple(wheels)
        self.rails = tuple(rails)
        self.R0 = tuple(float(x) for x in R0)
        self.taping_axial = tuple(float(x) for x in taping_axial)
        self.inclination = tuple(float(x) for x in inclination)
        self.description = description
        self.scan = float(scan)
        pts = []
        # wheels: rho(Yb) against the body-frame axial coordinate, increasing
        for k, (w, b, R) in enumerate(zip(self.wheels, self.taping_axial, self.R0)):
            q, hgt = np.asarray(w.lateral, float), np.asarray(w.height, float)
            yb = b + q if k == 0 else -(b + q)
            rho = R + hgt
            order = np.argsort(yb)
            pts.append((np.ascontiguousarray(yb[order]), np.ascontiguousarray(rho[order])))
        self._rail_pts = []
        for k, (r, (Y0, Z0), beta) in enumerate(zip(self.rails, rail_origin, self.inclination)):
            name = f"{'left' if k == 0 else 'right'} rail profile"
            u, hgt = _incline(np.asarray(r.lateral, float), np.asarray(r.height, float), beta)
            u, hgt = _monotone_run(u, hgt, name)
            Y = Y0 + u if k == 0 else -(Y0 + u)
            order = np.argsort(Y)
            pts.append((np.ascontiguousarray(Y[order]), np.ascontiguousarray((Z0 + hgt)[order])))
        self._pts = pts
        (xwl, rwl), (xwr, rwr), (xrl, zrl), (xrr, zrr) = pts
        self._pair = _core.profile_pair(xwl, rwl, xwr, rwr, xrl, zrl, xrr, zrr, self.scan)
        rest = self._table(np.zeros(1), ytol=1e-9)
        st = int(rest["status"][0])
        if st == _core.WS_ENOCONTACT:
            raise ValueError("the wheels do not reach the rails: check gauge and flange_back "
                             "(a wheel is nowhere above its rail)")
        if st < 0:
            raise ValueError("the wheels do not sit on the rails at y = 0 (no consistent contact "
                             f"of both wheels, C core status {st}): check gauge, flange_back "
                             "and the profiles' extent")
        t = rest["table"][0]
        if st == _core.WS_WEDGE:
            side = "left" if t[16] else "right"
            raise ValueError(f"at y = 0 the {side} contact lies at the end of a profile's data: "
                             "the wheels do not sit on the rail heads (check gauge, "
                             "flange_back and the profiles' extent)")
        self._zc0 = float(t[1])
        self.e0 = 0.5 * float(t[4] - t[5])
        self.r0 = 0.5 * float(t[8] + t[9])
        angles = t[10:12]
        if np.any(angles > math.radians(45.0)):
            raise ValueError(f"flange contact at y = 0 (contact angles {np.degrees(angles)} deg):"
                             " the gauge is too narrow for this flange-back spacing")

    def __repr__(self):
        return (f"ProfileWheelset({self.description or 'profiles'}; R0={self.R0[0]:.6g} m, "
                f"e0={self.e0:.6g} m, r0={self.r0:.6g} m)")

    # ---------------------------------------------------------------- core calls
    def _table(self, y, ytol, maxjumps=256, workers=None):
        """The core's table over sorted ``y``; long tables are cut into
        pieces of about ``_TABLE_PIECE`` points, computed on up to
        ``workers`` threads (the core releases the GIL), and a jump that
        falls between two pieces is looked for between their end points.

        The cut depends on the number of points only, never on the threads
        or the machine's cores: each piece's contact search starts afresh,
        which moves delta_r near the jumps in the last digits, so a cut per
        core would make the results depend on the machine."""
        y = np.ascontiguousarray(y, dtype=float)
        npiece = max(1, -(-y.size // _TABLE_PIECE))
        if npiece == 1:
            return _core.profile_table(self._pair, y, float(ytol), int(maxjumps))
        nw = min(workers or os.cpu_count() or 1, npiece)
        bounds = np.linspace(0, y.size, npiece + 1).astype(int)
        chunks = [y[a:b] for a, b in zip(bounds[:-1], bounds[1:])]
        seams = [np.array([y[b - 1], y[b]]) for b in bounds[1:-1]]
        run = lambda c: _core.profile_table(self._pair, c, float(ytol), int(maxjumps))
        if nw == 1:
            parts = [run(c) for c in chunks + seams]
        else:
            with ThreadPoolExecutor(nw) as ex:
                parts = list(ex.map(run, chunks + seams))
        out = {"table": np.concatenate([p["table"] for p in parts[:npiece]]),
               "status": np.concatenate([p["status"] for p in parts[:npiece]])}
        jumps = [(p["jump_y"][:min(p["njumps"], maxjumps)], p["jump_side"][:min(p["njumps"], maxjumps)],
                  p["jump_from"][:min(p["njumps"], maxjumps)], p["jump_to"][:min(p["njumps"], maxjumps)])
                 for p in parts]
        jy = np.concatenate([j[0] for j in jumps])
        order = np.argsort(jy, kind="stable")
        out["jump_y"] = jy[order]
        out["jump_side"] = np.concatenate([j[1] for j in jumps])[order]
        out["jump_from"] = np.concatenate([j[2] for j in jumps])[order]
        out["jump_to"] = np.concatenate([j[3] for j in jumps])[order]
        out["njumps"] = int(jy.size)
        return out

    def _wheel_lateral(self, Yb):
        """Body-frame axial coordinate to each wheel's profile coordinate."""
        return np.stack([Yb[..., 0] - self.taping_axial[0], -Yb[..., 1] - self.taping_axial[1]],
                        axis=-1)

    def contact_geometry(self, y, *, two_point_gap=1e-5, flange_angle=math.radians(45.0),
                         jump_ytol=1e-9):
        """The contact geometry functions at zero yaw, as EN 15302 and MBS tables use them.

        Parameters
        ----------
        y : array_like
            Lateral displacements of the wheelset [m], any shape; jumps of a
            contact point are looked for between neighbouring values of the
            sorted ``y``, so a dense, regular ``y`` finds them all.
        two_point_gap : float, optional
            A second point within this vertical gap of contact flags
            ``two_point`` [m] (default 0.01 mm).
        flange_angle : float, optional
            Contact angles above this are flagged ``flange`` [rad]
            (default 45 degrees).
        jump_ytol : float, optional
            Resolution in ``y`` to which each jump is located [m].

        Returns
        -------
        ContactGeometry

        Notes
        -----
        At zero yaw the lower boundary of the wheel's projection along the
        track is its generator, so the contact is the global minimum of the
        vertical gap between the rolled wheel profile and the rail profile
        (rigid contact, both curves tangent there), with the roll fixed by
        both wheels touching.  Computed in the C core without the GIL.
        """
        y = as_float_array(y, "y")
        if not np.all(np.isfinite(y)):
            raise ValueError("y must be finite")
        gap = real_scalar(two_point_gap, "two_point_gap", positive=True)
        fang = real_scalar(flange_angle, "flange_angle", positive=True)
        ytol = real_scalar(jump_ytol, "jump_ytol", positive=True)
        shape = y.shape
        flat = y.ravel()
        order = np.argsort(flat, kind="stable")
        res = self._table(flat[order], ytol)
        st_sorted = res["status"]
        bad = st_sorted < 0
        if bad.any():
            i = int(np.flatnonzero(bad)[0])
            code = int(st_sorted[i])
            why = {_core.WS_ENOCONTACT: "a wheel is nowhere above its rail (derailed)",
                   _core.WS_ECONVERGE: "the roll iteration did not converge"}.get(
                       code, f"C core status {code}")
            raise ValueError(f"no contact at y = {flat[order][i]:.6g} m: {why} "
                             f"({int(bad.sum())} of {flat.size} values of y)")
        tab = np.empty_like(res["table"])
        tab[order] = res["table"]
        status = np.empty(flat.size, dtype=np.intc)
        status[order] = st_sorted

        def two(a, b):
            return tab[:, a:b].reshape(shape + (2,))

        nj = min(int(res["njumps"]), res["jump_y"].size)
        jside = res["jump_side"][:nj].astype(np.intp)
        taping = np.asarray(self.taping_axial)[jside]
        sign = np.where(jside == 0, 1.0, -1.0)
        Yb = two(2, 4)
        rr = two(8, 10)
        ang = two(10, 12)
        sgap = two(12, 14)
        return ContactGeometry(
            y=y.copy(), roll=tab[:, 0].reshape(shape), z=(tab[:, 1] - self._zc0).reshape(shape),
            delta_r=(rr[..., 0] - rr[..., 1]), rolling_radius=rr, contact_angle=ang,
            wheel_lateral=self._wheel_lateral(Yb), rail_lateral=two(4, 6),
            rail_height=two(6, 8), second_gap=sgap,
            two_point=np.any(sgap < gap, axis=-1), flange=ang > fang,
            jumps=res["jump_y"][:nj].copy(), jump_wheel=jside,
            jump_from=sign * res["jump_from"][:nj] - taping,
            jump_to=sign * res["jump_to"][:nj] - taping,
            status=status.reshape(shape), two_point_gap=gap, flange_angle=fang)

    def delta_r(self, y):
        """Rolling radius difference ``r_left - r_right`` at zero yaw [m]."""
        return self.contact_geometry(y).delta_r

    # --------------------------------------------------------------- conicity
    def _dr_table(self, ymax, dy):
        """delta_r on [-ymax, ymax] in smooth pieces split at the jumps, the
        jump's two one-sided limits recorded at the same y (the core's
        convention for a discontinuity)."""
        n = max(8, int(math.ceil(2 * ymax / dy)) + 1)
        ys = np.linspace(-ymax, ymax, n)
        cg = self.contact_geometry(ys)
        jumps = np.unique(cg.jumps)
        eps = 4e-9
        edges = np.concatenate([[-ymax], jumps, [ymax]])
        # the one-sided limits at each jump (just below and just above it),
        # and filler points for pieces too short to hold the table's points
        ends = np.ravel([(a + eps, b - eps) for a, b in zip(edges[:-1], edges[1:])])
        extra = [np.linspace(a + 2 * eps, b - 2 * eps, 8) for a, b in zip(edges[:-1], edges[1:])
                 if np.count_nonzero((ys > a + 2 * eps) & (ys < b - 2 * eps)) < 6]
        probe = np.concatenate([ends] + extra)
        pd = self.contact_geometry(probe).delta_r
        end_dr = pd[:ends.size].reshape(-1, 2)
        extra_dr = iter(np.split(pd[ends.size:], len(extra)) if extra else [])
        extra_y = iter(extra)
        yt, dr = [], []
        for k, (a, b) in enumerate(zip(edges[:-1], edges[1:])):
            inside = (ys > a + 2 * eps) & (ys < b - 2 * eps)
            if np.count_nonzero(inside) < 6:
                iy, idr = next(extra_y), next(extra_dr)
            else:
                iy, idr = ys[inside], cg.delta_r[inside]
            # the ends of the table keep their own values; at a jump the
            # one-sided limit is recorded at the jump itself
            ya = a if k > 0 else -ymax
            yb = b if k < len(edges) - 2 else ymax
            da = end_dr[k, 0] if k > 0 else cg.delta_r[0]
            db = end_dr[k, 1] if k < len(edges) - 2 else cg.delta_r[-1]
            keep = (iy > ya) & (iy < yb)
            yt.append(np.concatenate([[ya], iy[keep], [yb]]))
            dr.append(np.concatenate([[da], idr[keep], [db]]))
        return np.concatenate(yt), np.concatenate(dr)

    def equivalent_conicity(self, y_max, method="en15302", *, dy=1e-5):
        """Equivalent conicity ``tan gamma_e`` at lateral amplitudes ``y_max``.

        Parameters
        ----------
        y_max : float or array_like
            Lateral amplitude of the wheelset (half its peak-to-peak) [m],
            > 0 and at most 20 mm.
        method : {"en15302", "exact"}
            ``"exact"``: ``(2 pi / lambda)^2 r0 e0`` from the exact 3D
            kinematic wavelength of :meth:`wavelength` (amplitude measured
            from the :meth:`equilibrium`; ``e0`` half the
            distance between the contact points at rest, ``r0`` the rolling
            radius at rest).
            ``"en15302"``: the EN 15302 integration method.  The wheelset's
            lateral motion along the track obeys the nonlinear equation
            ``y'' + delta_r(y) / (2 e0 r0) = 0`` (``'`` is d/dx, ``delta_r``
            the zero-yaw rolling radius difference of :meth:`contact_geometry`,
            roll included), whose periodic solution of amplitude ``y_max``
            has wavelength ``lambda``; then
            ``tan gamma_e = e0 r0 (2 pi / lambda)^2``, the conicity of the cone
            wheelset with that wavelength by Klingel's formula (7).
        dy : float, optional
            Spacing of the ``delta_r`` table [m] (default 0.01 mm).

        Returns
        -------
        float or ndarray
            ``tan gamma_e`` [1], shaped like ``y_max``.

        Notes
        -----
        Assumptions of the method: zero yaw in the contact geometry, the
        kinematic (no-slip, Klingel) relation between yaw and lateral
        motion, small angles, ``e0`` and ``r0`` of the centred wheelset.
        ``lambda`` is the exact period of that equation, by Gauss-Legendre
        quadrature of the energy integral on the smooth pieces of ``delta_r``
        (split at the contact jumps, where ``delta_r`` is discontinuous and
        the potential is not); for an asymmetric pair the turning points
        ``y1 < y2`` satisfy ``U(y1) = U(y2)`` and ``(y2 - y1)/2 = y_max``.
        The standard's other methods (the linearised harmonic method of its
        annex, the UIC 519 regression) are not implemented.
        """
        if method == "exact":
            from . import _profile_motion
            return _profile_motion.equivalent_conicity_exact(self, y_max)
        if method != "en15302":
            raise ValueError(f"method must be 'en15302' or 'exact', got {method!r}")
        ym = as_float_array(y_max, "y_max")
        if not np.all(np.isfinite(ym)) or np.any(ym <= 0) or np.any(ym > 0.02):
            raise ValueError("y_max must be in (0, 0.02] m")
        dy = real_scalar(dy, "dy", positive=True)
        # a table just past the amplitudes serves symmetric and mildly
        # asymmetric pairs; one reaching further is tried only for the
        # amplitudes whose turning points lie beyond it (far flange-side
        # contacts of measured profiles are where the contact is hardest)
        flat = ym.ravel()
        yt, dr = self._dr_table(1.25 * float(ym.max()) + 5e-4, dy)
        lam, _, _, st = _core.en15302(yt, dr, self.e0 * self.r0, flat)
        again = st == _core.WS_ENOORBIT
        if np.any(again):
            yt, dr = self._dr_table(2.2 * float(flat[again].max()) + 1e-3, dy)
            lam2, _, _, st2 = _core.en15302(yt, dr, self.e0 * self.r0, flat[again])
            lam[again], st[again] = lam2, st2
        if np.any(st < 0):
            i = int(np.flatnonzero(st < 0)[0])
            code = int(st[i])
            why = {_core.WS_ENOORBIT: "delta_r does not restore the wheelset to a closed "
                                      "oscillation of this amplitude",
                   _core.WS_ECONVERGE: "the quadrature did not converge"}.get(
                       code, f"C core status {code}")
            raise ValueError(f"no EN 15302 wavelength at y_max = {ym.ravel()[i]:.6g} m: {why}")
        out = (self.e0 * self.r0 * (2 * math.pi / lam) ** 2).reshape(ym.shape)
        return out[()] if out.ndim == 0 else out

    def wavelength_en15302(self, y_max, *, dy=1e-5):
        """The EN 15302 wavelength ``lambda`` [m] behind :meth:`equivalent_conicity`."""
        tg = np.asarray(self.equivalent_conicity(y_max, dy=dy))
        out = 2 * math.pi * np.sqrt(self.e0 * self.r0 / tg)
        return out[()] if out.ndim == 0 else out

    # ------------------------------------------- 3D contact with yaw and motion
    # (numerics in csrc/ws_yaw.c; validation and naming in _profile_motion.py)
    def contact(self, y, psi):
        """The 3D contact of both wheels at poses ``(y, psi)``, with yaw.

        Parameters
        ----------
        y : array_like
            Lateral displacement of the centre [m].
        psi : array_like
            Yaw angle [rad], ``|psi| < 0.2``; broadcast against ``y``.

        Returns
        -------
        YawContact
            Roll and height solved for contact; per wheel the contact point,
            normal, rolling radius, contact angle, the longitudinal shift of
            the contact ahead of the axle's vertical plane and the branch
            (``flange``: contact angle above 45 degrees).

        Raises
        ------
        ValueError
            Non-finite input, ``|psi| >= 0.2``, or a pose where both wheels
            cannot touch (derailed, or the contact iteration failed), naming
            the first such pose and how many there are.

        Notes
        -----
        The rail is prismatic, so the gap of a wheel point depends only on
        its projection onto the rail's cross-section; each wheel circle
        projects to an ellipse, and the contact is where the envelope of
        those ellipses touches the rail profile (the global minimum of the
        vertical gap over both wheel surface parameters, zero).  The paper's
        tangency and coincidence conditions (17)-(18) hold there exactly.
        At ``psi = 0`` it is :meth:`contact_geometry`; for the bicone it is
        eqs. (24)-(35) corrected.
        """
        from . import _profile_motion
        return _profile_motion.contact(self, y, psi)

    def rates(self, y, psi, v):
        """Rates of rolling without slip at ``(y, psi)`` and forward speed ``v``.

        Parameters
        ----------
        y : array_like
            Lateral displacement of the centre [m].
        psi : array_like
            Yaw [rad], ``|psi| < 0.2``.
        v : array_like
            Forward speed [m/s], finite; ``y, psi, v`` broadcast together.

        Returns
        -------
        tuple of ndarray
            ``(dpsi/dt, dtheta/dt, dphi/dt, dy/dt, dz/dt)`` [rad/s, m/s].

        Raises
        ------
        ValueError
            Non-finite input, ``|psi| >= 0.2``, no contact at a pose, or a
            pose where the line through the contact points gives no finite
            rolling rate.

        Notes
        -----
        Both material contact points are at rest, so the wheelset turns about
        the line through them, at the rate that gives its centre the forward
        speed ``v`` (the paper's (19)-(20)); the Euler rates follow from the
        angular velocity of the rotation (11).  For the bicone this is
        (44)-(46) with the corrected (45).
        """
        from . import _profile_motion
        return _profile_motion.rates(self, y, psi, v)

    def wavelength(self, y_max, *, rtol=1e-10, atol=1e-13, max_jumps=1000):
        """Exact wavelength [m] of the kinematic oscillation through ``(y_max, psi = 0)``.

        Parameters
        ----------
        y_max : float or array_like
            Lateral amplitude [m], in (0, 0.02], measured from the
            equilibrium ``y_eq`` (:meth:`equilibrium`; 0 for a symmetric
            pair): the orbit passes through ``(y_eq + y_max, psi = 0)``.
        rtol, atol : float, optional
            Integrator tolerances on ``(y, psi)``.
        max_jumps : int, optional
            More contact jumps on the half orbit stop with an error.

        Returns
        -------
        numpy.float64 or ndarray
            Wavelength [m], shaped like ``y_max``.

        Raises
        ------
        ValueError
            An amplitude outside (0, 0.02]; bad tolerances; an orbit that
            reaches persistent flange or two-point contact, loses contact or
            does not close (the message names the cause and, where it
            applies, the flange contact at zero yaw); a pair with no stable
            centre.

        Notes
        -----
        The motion is reversible (``psi -> -psi`` with the direction of
        travel reversed maps motions onto motions), so the orbit through
        ``(y_max, 0)`` is closed and the wavelength is twice the distance to
        the next ``psi = 0``.  Contact jumps are located as events on the
        state and the motion continues on the new branch.  Accuracy: about
        ``1e-9`` relative for the bicone through :meth:`Wheelset.as_profiles`
        against the closed-form quadrature; for real profiles the contact is
        solved to rounding, the integration to ``rtol``.
        """
        from . import _profile_motion
        return _profile_motion.wavelength(self, y_max, rtol=rtol, atol=atol,
                                          max_jumps=max_jumps)

    def period(self, v, y_max, **kw):
        """Period ``wavelength(y_max) / |v|`` [s].

        Parameters
        ----------
        v : float or array_like
            Forward speed [m/s], finite and non-zero.
        y_max : float or array_like
            Amplitude from the equilibrium [m], as :meth:`wavelength`.
        **kw
            ``rtol``, ``atol``, ``max_jumps`` of :meth:`wavelength`.

        Returns
        -------
        numpy.float64 or ndarray
            Period [s], broadcast over ``v`` and ``y_max``.

        Raises
        ------
        ValueError
            ``v`` zero or not finite; as :meth:`wavelength`.
        """
        from . import _profile_motion
        return _profile_motion.period(self, v, y_max, **kw)

    def simulate(self, y0, psi0, v, t, *, rtol=1e-10, atol=1e-13, max_jumps=100000):
        """The kinematic motion from ``(y0, psi0)`` at speed ``v`` > 0, sampled at times ``t``.

        The state ``(y, psi)`` is integrated in the distance ``v t`` (DOP853)
        on the current contact branch; each contact jump is located as an
        event (another local minimum of a wheel's gap reaching the
        contact's), the integration stops there and continues on the new
        branch, so no step uses a branch past its jump.  The motion is
        reversible, so every motion that crosses ``psi = 0`` is a closed
        orbit: the half orbit between two crossings is integrated once and
        every sample is mapped onto it, so the phase error does not grow
        with the span beyond that of the wavelength (about 1e-8 relative).

        Parameters
        ----------
        y0 : float
            Initial lateral displacement [m].
        psi0 : float
            Initial yaw [rad], ``|psi0| < 0.2``.
        v : float
            Forward speed [m/s], > 0 (run backwards by mirroring ``psi``).
        t : array_like
            Sample times [s], finite, non-decreasing, >= 0.
        rtol, atol : float, optional
            Integrator tolerances on ``(y, psi)``.
        max_jumps : int, optional
            More contact jumps stop with an error.

        Returns
        -------
        ProfileTrajectory
            ``t, x, y, psi``, the contact at every sample (roll, height,
            contact points, ...), the orbit's wavelength and the jumps.

        Raises
        ------
        ValueError
            Bad input (naming the parameter); a motion that does not cross
            ``psi = 0`` within 100 m (not an oscillation), reaches
            persistent flange or two-point contact or loses contact (the
            message names the cause).
        """
        from . import _profile_motion
        return _profile_motion.simulate(self, y0, psi0, v, t, rtol=rtol, atol=atol,
                                        max_jumps=max_jumps)

    # ------------------------------- pose, equilibrium, orbits, linearisation
    # (composed from the core's calls in _profile_orbits.py)
    def position(self, y, psi):
        """Roll and height of the wheelset at poses ``(y, psi)``, solved for contact.

        The bicone's :meth:`Wheelset.position` gives ``(y, z)`` from
        ``(psi, theta)``; for profiles the state is ``(y, psi)`` (``y`` stays
        continuous through a contact jump, the roll's rate does not), so this
        is its inverse in the roll: the ``theta`` at which both wheels touch
        their rails, and the centre's height.

        Parameters
        ----------
        y : float or array_like
            Lateral displacement of the centre [m], positive to the left.
        psi : float or array_like
            Yaw [rad], ``|psi| < 0.2``; broadcast against ``y``.

        Returns
        -------
        roll, z : numpy.float64 or ndarray
            Roll theta [rad] (left wheel up positive; the paper's "pitch")
            and height of the centre above its centred, unyawed position
            [m], in the broadcast shape of the inputs.

        Raises
        ------
        ValueError
            Non-finite input, ``|psi| >= 0.2``, or no contact of both wheels
            at a pose (derailed, or the contact iteration failed), naming
            the pose.

        Notes
        -----
        For the bicone through :meth:`Wheelset.as_profiles`,
        ``roll, z = pw.position(*bicone.position(psi, theta)[:1], psi)``
        gives back ``theta`` and the corrected (35) to about 1e-12.
        """
        from . import _profile_orbits
        return _profile_orbits.position(self, y, psi)

    def equilibrium(self):
        """The centred equilibrium: steady rolling at zero yaw.

        Returns
        -------
        ProfileEquilibrium
            ``y`` where the zero-yaw yaw rate vanishes (``delta_r(y) = 0``;
            0 for a mirror-symmetric pair), the roll and height there, the
            smooth branch of the contact around it (between the nearest
            contact jumps) and whether it lies at a jump.  Computed once and
            cached.

        Raises
        ------
        ValueError
            No stable centre within +-8 mm (``delta_r`` does not restore the
            wheelset towards a centre), or the centre lies in flange contact.

        Notes
        -----
        The nearest zero of ``dpsi/dt(y, psi = 0)`` to ``y = 0`` at which
        ``(d ydot/d psi) (d psidot/d y) < 0`` (a centre), from a 0.01 mm
        grid refined by Brent's method on the core's rates.  Where the
        zero-yaw yaw rate changes sign by a contact jump the equilibrium is
        the jump (``smooth`` is ``False``).  For an asymmetric pair (different
        wheels, radii or rails) it is not at ``y = 0``: the amplitudes of
        :meth:`wavelength`, :meth:`orbit` and
        ``equivalent_conicity(method="exact")`` are measured from it.
        """
        from . import _profile_orbits
        return _profile_orbits.equilibrium(self)

    def orbit(self, n=256, *, y_max, rtol=1e-10, atol=1e-13, max_jumps=1000):
        """The closed orbit of lateral amplitude ``y_max``, sampled at ``n`` points once round.

        Parameters
        ----------
        n : int, optional
            Number of samples, in [1, 1e7], equally spaced in the distance
            travelled (default 256).
        y_max : float
            Amplitude [m], in (0, 0.02]: the orbit passes through
            ``(y_eq + y_max, psi = 0)``, ``y_eq`` the :meth:`equilibrium`.
        rtol, atol : float, optional
            Integrator tolerances on ``(y, psi)``.
        max_jumps : int, optional
            More contact jumps on a half orbit stop with an error.

        Returns
        -------
        ProfileOrbit
            ``y, psi, s, roll, z`` of shape ``(n,)``, the turning points
            ``y_start, y_min``, ``psi_max, psi_min``, the ``wavelength`` and
            every contact jump once round.

        Raises
        ------
        TypeError
            More than one amplitude (use :meth:`phase_portrait`).
        ValueError
            An amplitude outside (0, 0.02], or an orbit that reaches
            persistent flange or two-point contact or loses contact (the
            single-point model ends there; the message names the cause).

        Notes
        -----
        The orbit is the motion from ``(y_eq + y_max, 0)`` over one
        wavelength (:meth:`simulate`'s reversible half orbit, so the first
        and last samples meet exactly).  ``psi_max`` is located by
        successive refinement along the orbit to 1e-6 of the wavelength.
        """
        from . import _profile_orbits
        return _profile_orbits.orbit(self, n, y_max=y_max, rtol=rtol, atol=atol,
                                     max_jumps=max_jumps)

    def phase_portrait(self, amplitudes, n=256, *, workers=None, rtol=1e-10, atol=1e-13,
                       max_jumps=1000):
        """Closed orbits of several amplitudes, as ``(m, n)`` arrays.

        Parameters
        ----------
        amplitudes : array_like
            Lateral amplitudes [m], each in (0, 0.02] (see :meth:`orbit`).
        n : int, optional
            Samples per orbit (default 256).
        workers : int, optional
            Threads (default: the machine's cores): the core's wavelength
            and motion release the GIL, so the orbits run in parallel.
        rtol, atol, max_jumps : optional
            As :meth:`orbit`.

        Returns
        -------
        ProfilePhasePortrait
            ``y, psi, s`` of shape ``(m, n)``, ``y_max, wavelength, psi_max``
            of shape ``(m,)`` and the rows as :class:`ProfileOrbit`.

        Raises
        ------
        ValueError
            As :meth:`orbit`, for the first amplitude that fails.
        """
        from . import _profile_orbits
        return _profile_orbits.phase_portrait(self, amplitudes, n, workers=workers, rtol=rtol,
                                              atol=atol, max_jumps=max_jumps)

    def linearise(self, v):
        """Linear coefficients of the ``(y, psi)`` field at the centred equilibrium.

        Parameters
        ----------
        v : float
            Forward speed [m/s], finite and non-zero.

        Returns
        -------
        ProfileLinearisation
            ``dy/dt = a psi``, ``dpsi/dt = b (y - y_eq)``; ``omega =
            sqrt(-a b)`` [rad/s], the linear wavelength and the equivalent
            conicity ``(omega / v)^2 r0 e0`` they imply, the bicone's
            ``a01, b10`` of (54)-(55) through the roll slope, and the range
            of ``y`` (the contact branch between the nearest jumps) where the
            linearisation holds.

        Raises
        ------
        ValueError
            ``v`` zero or not finite; the equilibrium lies at a contact jump
            (no linearisation of a discontinuous field); the equilibrium is
            not a centre.

        Notes
        -----
        Central differences of the core's no-slip rates at steps ``h`` and
        ``h/2`` combined by one Richardson step (error ``O(h^4)``; the
        same with ``2h, h`` gives the error estimate), with
        ``h = min(0.01 mm, a twentieth of the distance to the nearest jump)`` in
        ``y`` and 1e-4 rad in ``psi``.  For S1002/60E1 at 1:40 the contact
        of one wheel jumps at ``y = +-0.2259 mm``, so this is the linear
        field of the central branch: it gives the wavelength of orbits with
        ``y_max`` well inside 0.2259 mm only.  For the bicone through
        :meth:`Wheelset.as_profiles` it is (54)-(56) to about 1e-9.
        """
        from . import _profile_orbits
        return _profile_orbits.linearise(self, v)
