"""Exact reference trajectories for checking multibody (MBS) codes."""
import numpy as np

from ._tables import SI_UNITS

__all__ = ["reference_trajectory", "profile_reference_trajectory", "theta_from_y", "MAX_SAMPLES"]

#: most samples :func:`reference_trajectory` writes (8 columns: 640 MB in memory)
MAX_SAMPLES = 10_000_000


def theta_from_y(g, psi, y):
    """The roll ``theta`` with ``g.position(psi, theta)[0] == y``.

    Newton's method from the linear guess, on the exact lateral position of
    (34).  The paper calls theta the pitch; railway engineers call this
    rotation about the track axis the roll.

    Parameters
    ----------
    g : Wheelset
    psi : float
        Yaw [rad].
    y : float
        Lateral displacement of the wheelset centre [m].

    Returns
    -------
    float
        Roll theta [rad].

    Raises
    ------
    ValueError
        No roll angle gives ``y`` at this ``psi``.

    Examples
    --------
    >>> import wheelset
    >>> from wheelset.mbs import theta_from_y
    >>> g = wheelset.standard_gauge(0.2)
    >>> th = theta_from_y(g, 0.0, 0.003)
    >>> bool(abs(float(g.position(0.0, th)[0]) - 0.003) < 1e-15)
    True
    """
    psi, y = float(psi), float(y)
    e = 1e-7
    slope0 = (float(g.position(psi, e)[0]) - float(g.position(psi, -e)[0])) / (2 * e)
    if slope0 == 0:
        raise ValueError("y does not depend on theta at this psi")
    th = y / slope0
    for _ in range(60):
        f = float(g.position(psi, th)[0]) - y
        df = (float(g.position(psi, th + e)[0]) - float(g.position(psi, th - e)[0])) / (2 * e)
        step = f / df
        th -= step
        if abs(step) < 1e-15 * max(1.0, abs(th)):
            break
    if not abs(float(g.position(psi, th)[0]) - y) <= 1e-12 * max(1.0, abs(y)) + 1e-15:
        raise ValueError(f"no roll angle gives y = {y:g} m at psi = {psi:g} rad")
    return th


def reference_trajectory(g, v=30.0, *, psi0=None, theta0=None, y0=None, y_max=3e-3,
                         periods=None, duration=None, samples=None, rtol=1e-11, atol=1e-14):
    """An exact reference trajectory and its metadata, for ``python -m wheelset reference``.

    Parameters
    ----------
    g : Wheelset or ProfileWheelset
        A bicone, or real profiles (then :func:`profile_reference_trajectory`).
    v : float
        Forward speed [m/s], > 0.
    psi0, theta0 : float, optional
        Initial yaw and roll [rad].
    y0 : float, optional
        Initial lateral position [m]; sets ``theta0`` from ``psi0`` (default
        0) by :func:`theta_from_y`.  With none of the three: the lateral
        extremum of the orbit with amplitude ``y_max`` (``psi0 = 0``).
    y_max : float
        Lateral amplitude [m] of the default start.
    periods, duration : float, optional
        Length in periods (default 10) or in seconds.
    samples : int, optional
        Equally spaced samples, 10 to :data:`MAX_SAMPLES` (default 200 per
        period).
    rtol, atol : float
        Integrator tolerances.

    Returns
    -------
    data : dict of ndarray
        ``t`` [s], ``x, y, z`` [m], ``psi, theta, phi`` [rad].
    metadata : dict
        Geometry, speed, initial state, orbit (wavelength, period, first
        integral), integrator, units and package version.

    Raises
    ------
    ValueError
        Steady rolling or no closed orbit through the start, too many
        samples, a failed integration.
    """
    from . import __version__
    from ._errors import real_scalar
    from ._profile_wheelset import ProfileWheelset
    if isinstance(g, ProfileWheelset):
        return profile_reference_trajectory(g, v, psi0=psi0, theta0=theta0, y0=y0, y_max=y_max,
                                            periods=periods, duration=duration,
                                            samples=samples, rtol=rtol, atol=atol)
    v = real_scalar(v, "v", positive=True)
    if theta0 is not None and y0 is not None:
        raise ValueError("give theta0 or y0, not both")
    if psi0 is None and theta0 is None and y0 is None:
        oi = g.orbit_info(y_max=y_max)
        psi0, theta0 = 0.0, float(oi.theta_max)
    psi0 = 0.0 if psi0 is None else float(psi0)
    if abs(psi0) >= g.psi_singular:
        raise ValueError(f"psi0 = {psi0} is beyond the singular line |psi| = {g.psi_singular:.6g}")
    if y0 is not None:
        theta0 = theta_from_y(g, psi0, y0)
    theta0 = 0.0 if theta0 is None else float(theta0)
    level = float(g.first_integral(psi0, theta0))
    if level <= 0:
        raise ValueError("the initial state is steady rolling (psi0 = theta0 = 0): nothing "
                         "oscillates")
    try:
        oi = g.orbit_info(level=level)
        T = float(oi.wavelength) / v
        orbit = {"y_max": float(oi.y_max), "psi_max": float(oi.psi_max),
                 "theta_max": float(oi.theta_max), "wavelength": float(oi.wavelength),
                 "period": T, "first_integral": level}
    except ValueError:
        raise ValueError("the initial state lies on no closed orbit (beyond the separatrix or "
                         "the singular lines)") from None
    duration, n = _lengths(v, T, periods, duration, samples)
    t = np.linspace(0.0, duration, n)
    tr = g.simulate(psi0, theta0, (0.0, duration), v, t_eval=t, rtol=rtol, atol=atol,
                    max_steps=5_000_000)
    if not tr.success or len(tr.t) != n:
        raise ValueError(f"the integration failed: {tr.message}")
    y_start, z_start = g.position(psi0, theta0)
    data = {"t": tr.t, "x": tr.x, "y": tr.y, "z": tr.z, "psi": tr.psi, "theta": tr.theta,
            "phi": tr.phi}
    meta = {
        "format": "wheelset reference trajectory",
        "wheelset_version": __version__,
        "model": "exact kinematic oscillation, bicone wheels on cylindrical rails, no slip "
                 "(Antali, Stepan & Hogan 2015, with the package's corrections)",
        "geometry": {"alpha": g.alpha, "d0": g.d0, "R0": g.R0, "r": g.r, "h": g.h, "d": g.d,
                     "R": g.R, "z0": g.z0, "k": g.k, "l": g.l},
        "v": v,
        "initial_state": {"t0": 0.0, "x0": 0.0, "psi0": psi0, "theta0": theta0, "phi0": 0.0,
                          "y0": float(y_start), "z0": float(z_start)},
        "orbit": orbit,
        "integrator": {"method": "DOP853", "rtol": rtol, "atol": atol},
        "tolerances": {"first_integral_drift": float(np.max(np.abs(tr.first_integral() - level)))
                       / level},
        "units": dict(SI_UNITS),
        "columns": list(data),
    }
    return data, meta


def _lengths(v, T, periods, duration, samples):
    if duration is None:
        duration = (10.0 if periods is None else float(periods)) * T
    n = int(samples) if samples is not None else max(10, int(round(200 * duration / T)) + 1)
    if not 10 <= n <= MAX_SAMPLES:
        raise ValueError(f"samples must be between 10 and {MAX_SAMPLES}, got {n}"
                         + ("" if samples is not None else " (200 per period)"))
    return duration, n


def profile_reference_trajectory(pw, v=30.0, *, psi0=None, theta0=None, y0=None, y_max=3e-3,
                                 periods=None, duration=None, samples=None, rtol=1e-11,
                                 atol=1e-14, spec=None):
    """An exact reference trajectory of a wheelset with real profiles.

    Parameters
    ----------
    pw : ProfileWheelset
    v : float
        Forward speed [m/s], > 0.
    psi0 : float, optional
        Initial yaw [rad] (default 0).
    theta0 : None
        Not accepted: the state of a profile wheelset is ``(y, psi)``, the
        roll is solved by the contact.
    y0 : float, optional
        Initial lateral position [m].  Without it: ``y_eq + y_max`` (the
        lateral extremum of the orbit of amplitude ``y_max`` measured from
        the equilibrium, ``psi0 = 0``).
    y_max : float
        Amplitude [m] of the default start.
    periods, duration : float, optional
        Length in periods (default 10) or in seconds.
    samples : int, optional
        Equally spaced samples, 10 to :data:`MAX_SAMPLES` (default 200 per
        period).
    rtol, atol : float
        Integrator tolerances on ``(y, psi)``.
    spec : dict, optional
        How the profiles were given (``wheel``, ``rail``, ``inclination``,
        ``gauge``, ``flange_back``, ``R0``), stored in the metadata so that
        ``python -m wheelset compare`` can rebuild the wheelset.

    Returns
    -------
    data : dict of ndarray
        ``t`` [s], ``x, y`` [m], ``psi`` [rad], ``roll`` [rad] (read back
        as ``theta``), ``z`` [m], and per wheel (``_left``, ``_right``) the
        ``rolling_radius`` [m], ``contact_angle`` [rad], ``wheel_lateral``
        [m] (contact point on the wheel from the taping line) and ``shift``
        [m] (longitudinal shift of the contact ahead of the axle).
    metadata : dict
        Profiles, speed, initial state, orbit (wavelength, period, psi_max,
        turning points, contact jumps per period), integrator, units.

    Raises
    ------
    ValueError
        ``theta0`` given, steady rolling, a start whose motion is no closed
        orbit or reaches persistent flange contact (the message names the
        cause), too many samples.
    """
    from . import __version__
    from ._errors import real_scalar
    from ._tables import SI_UNITS
    v = real_scalar(v, "v", positive=True)
    if theta0 is not None:
        raise ValueError("theta0 is solved for a profile wheelset (its state is y, psi): give "
                         "y0 and psi0")
    eq = pw.equilibrium()
    psi0 = 0.0 if psi0 is None else real_scalar(psi0, "psi0")
    if y0 is None:
        y0 = eq.y + real_scalar(y_max, "y_max", positive=True) if psi0 == 0.0 else eq.y
    y0 = real_scalar(y0, "y0")
    if y0 == eq.y and psi0 == 0.0:
        raise ValueError("the initial state is the equilibrium (steady rolling): nothing "
                         "oscillates")
    probe = pw.simulate(y0, psi0, v, np.array([0.0]), rtol=rtol, atol=atol)
    lam = float(probe.wavelength)
    T = lam / v
    duration, n = _lengths(v, T, periods, duration, samples)
    t = np.linspace(0.0, duration, n)
    tr = pw.simulate(y0, psi0, v, t, rtol=rtol, atol=atol)
    # the orbit through the start: its psi = 0 turning points and its extremes
    o = pw.orbit(512, y_max=float(np.max(tr.y)) - eq.y, rtol=rtol, atol=atol) \
        if np.max(tr.y) > eq.y else None
    c = tr.contact
    data = {"t": tr.t, "x": tr.x, "y": tr.y, "psi": tr.psi, "roll": c.roll, "z": c.z}
    for k, side in enumerate(("left", "right")):
        data[f"rolling_radius_{side}"] = c.rolling_radius[:, k]
        data[f"contact_angle_{side}"] = c.contact_angle[:, k]
        data[f"wheel_lateral_{side}"] = c.wheel_lateral[:, k]
        data[f"shift_{side}"] = c.shift[:, k]
    orbit = {"wavelength": lam, "period": T, "y_eq": eq.y,
             "jumps_per_period": None if o is None else int(o.jump_s.size),
             "jumps_in_record": int(tr.jump_t.size)}
    if o is not None:
        orbit.update({"y_max": o.y_max, "y_start": o.y_start, "y_min": o.y_min,
                      "psi_max": o.psi_max, "psi_min": o.psi_min,
                      "roll_half_range": 0.5 * float(o.roll.max() - o.roll.min())})
    units = dict(SI_UNITS)
    units.pop("theta")
    units.pop("phi")
    units["roll"] = "rad"
    units.update({f"{q}_{sd}": u for sd in ("left", "right")
                  for q, u in (("rolling_radius", "m"), ("contact_angle", "rad"),
                               ("wheel_lateral", "m"), ("shift", "m"))})
    meta = {
        "format": "wheelset reference trajectory",
        "wheelset_version": __version__,
        "model": "exact kinematic oscillation, real wheel and rail profiles, 3D contact with "
                 "yaw, one contact point per wheel, no slip; contact jumps located as events",
        "profile_geometry": {"description": pw.description, "R0": list(pw.R0), "r0": pw.r0,
                             "e0": pw.e0, "inclination": list(pw.inclination)},
        "v": v,
        "initial_state": {"t0": 0.0, "x0": 0.0, "y0": y0, "psi0": psi0,
                          "roll0": float(c.roll[0]), "z0": float(c.z[0])},
        "orbit": orbit,
        "integrator": {"method": "DOP853 on (y, psi) in the distance, restarted at each "
                                 "contact jump; periodic continuation of one orbit",
                       "rtol": rtol, "atol": atol},
        "units": units,
        "columns": list(data),
    }
    if spec is not None:
        meta["profiles"] = dict(spec)
    return data, meta
