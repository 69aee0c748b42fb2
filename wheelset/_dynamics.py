"""Trajectories and phase portraits: time histories of the full pose, in C.

:class:`Dynamics` is composed into :class:`wheelset.Wheelset`, which delegates
``simulate``, ``phase_portrait`` and ``vector_field`` to it.  The integrator is the core's DOP853
(error control, dense output, event location on the dense output); only
``(psi, theta, phi)`` are integrated, and ``x, y, z`` and the contact follow
exactly from the pose.
"""
import math
import os
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field

import numpy as np

from . import _core
from ._errors import (as_float_array, broadcast_inputs, event_list, event_options, integer,
                      real_scalar, simulation_speed, time_span)

__all__ = ["Dynamics", "Trajectory", "DenseSolution", "PhasePortrait", "EVENTS"]

#: built-in events: name -> (kind, value)
EVENTS = {
    "yaw_zero": (_core.WS_EV_PSI, 0.0),
    "pitch_zero": (_core.WS_EV_THETA, 0.0),
    "lateral_zero": (_core.WS_EV_Y, 0.0),
    "yaw_extremum": (_core.WS_EV_YAW_EXT, 0.0),
    "lateral_extremum": (_core.WS_EV_Y_EXT, 0.0),
    "pitch_extremum": (_core.WS_EV_PITCH_EXT, 0.0),
}
#: simulate(method=...) -> the core's WS_METHOD_*
_METHODS = {"DOP853": 0, "auto": 1}
_LEVEL_KINDS = {"psi": _core.WS_EV_PSI, "theta": _core.WS_EV_THETA, "y": _core.WS_EV_Y,
                "x": _core.WS_EV_X}

_STATUS_MESSAGES = {
    0: "The solver successfully reached the end of the integration interval.",
    _core.WS_WTERMINAL: "A termination event occurred.",
    _core.WS_EMAXSTEPS: "The step-count limit max_steps was reached.",
    _core.WS_ESTEPSIZE: "The step size became too small (the solution is close to a singularity).",
    _core.WS_ENONFINITE: "A non-finite value appeared in the solution.",
    _core.WS_EDOMAIN: "The state left the model's domain (|h tan psi| >= 1).",
    _core.WS_ESINGULAR: "B(psi, theta) of (43) became singular: the rolling constraints have no solution.",
    _core.WS_EBUFFER: "The output buffer was full.",
}
_DOMAIN_SINGULAR = ("The trajectory reached the singular line |h tan psi| = 1 "
                    "(1 - h^2 tan^2 psi fell below margin): the single-contact model ends here.")
_DOMAIN_FLANK = ("A contact reached the edge of its cone flank (a cone apex, rolling radius 0, "
                 "or the central ridge chi = 0): the single-contact model ends here.")
_DOMAIN_B = ("The trajectory reached a singular B(psi, theta) of (43) (its denominator fell "
             "below margin times its value at rest): the model ends here.")


_SAMPLE_OUTSIDE = ("A sample left the model's domain between two steps (tighten rtol/atol); "
                   "the samples before it are intact.")


def _end_of_run(status, last_event, nuser):
    """(message, status) of a run from the core's status and its last event.

    A terminal event gets SciPy's code 1; one of the domain events (after the
    ``nuser`` user events) is the end of the model, a negative status.
    """
    if status == _core.WS_WTERMINAL and last_event >= nuser:
        # the domain events follow the user's, at the core's offsets
        return {_core.WS_TRAJ_EV_SINGULAR: (_DOMAIN_SINGULAR, _core.WS_EDOMAIN),
                _core.WS_TRAJ_EV_BSING: (_DOMAIN_B, _core.WS_ESINGULAR),
                _core.WS_TRAJ_EV_FLANK: (_DOMAIN_FLANK, _core.WS_EDOMAIN)}[last_event - nuser]
    message = _STATUS_MESSAGES.get(status, f"C core status {status}")
    return message, (1 if status == _core.WS_WTERMINAL else status)


def _parse_events(events):
    events = event_list(events)
    specs, names = [], []
    for ev in events:
        if isinstance(ev, str):
            ev = {"name": ev}
        if isinstance(ev, tuple):
            ev = {"name": ev[0], **(ev[1] if len(ev) > 1 else {})}
        if not isinstance(ev, dict):
            raise TypeError("each event must be a name, e.g. 'yaw_zero', or a dict "
                            "like {'name': 'psi', 'value': 0.01, 'direction': 1, 'terminal': 2}")
        ev = dict(ev)
        name = ev.pop("name", None)
        direction, terminal = event_options(ev.pop("direction", 0), ev.pop("terminal", 0))
        value = ev.pop("value", None)
        if ev:
            raise TypeError(f"unknown event keys {sorted(ev)}")
        if name in EVENTS:
            kind, level = EVENTS[name]
            if value is not None:
                raise TypeError(f"event {name!r} takes no value")
        elif name in _LEVEL_KINDS:
            kind = _LEVEL_KINDS[name]
            level = real_scalar(0.0 if value is None else value, f"event {name!r} value")
        else:
            raise ValueError(f"unknown event {name!r}; built-in: {sorted(EVENTS)} "
                             f"or a level crossing of {sorted(_LEVEL_KINDS)} with value=")
        specs.append((kind, float(level), direction, terminal))
        names.append(name if value is None else f"{name}={level:g}")
    if len(specs) > _core.WS_TRAJ_NUSER:
        raise ValueError(f"at most {_core.WS_TRAJ_NUSER} events per trajectory")
    return specs, names


class DenseSolution:
    """The continuous solution of a :class:`Trajectory`, called like SciPy's ``OdeSolution``.

    ``sol(t)`` gives the integrated state at ``t`` (physical time, or the
    pseudo-time tau for ``time="pseudo"``): shape ``(n,)`` for a scalar
    ``t``, ``(n, m)`` for ``m`` times, with ``n = 3`` components
    ``(psi, theta, phi)`` [rad], plus the physical time ``t`` [s] in
    pseudo time.  On the periodic representation it is the one period,
    reduced modulo the period (``phi`` advancing per period); otherwise the
    7th-order continuous extension of every DOP853 step.

    Parameters
    ----------
    t : float or array_like
        Times within the trajectory's span ``[t_min, t_max]``.

    Returns
    -------
    ndarray of float64

    Raises
    ------
    ValueError
        If a time is not finite or lies outside the span.

    Examples
    --------
    >>> import wheelset
    >>> g = wheelset.standard_gauge(conicity=0.2)
    >>> tr = g.simulate(0.002, 0.0, (0, 10), 30.0, t_eval=[0, 10])
    >>> tr.sol([0.0, 10.0]).shape, tr.sol(5.0).shape
    ((3, 2), (3,))
    """

    def __init__(self, dense, n, t0, t_final, period, shift):
        self._dense, self._n, self._t0, self._t1 = dense, n, t0, t_final
        self._dir = 1.0 if t_final >= t0 else -1.0
        self._period, self._shift = period, shift
        self.t_min, self.t_max = min(t0, t_final), max(t0, t_final)

    def __call__(self, t):
        arr = as_float_array(t, "t")
        flat = np.atleast_1d(arr).ravel()
        if not np.all(np.isfinite(flat)):
            raise ValueError("t must be finite")
        if flat.size and (flat.min() < self.t_min or flat.max() > self.t_max):
            raise ValueError(f"t must lie within the trajectory's span "
                             f"[{self.t_min:.17g}, {self.t_max:.17g}]")
        y, st = _core.dense_eval(self._dense, self._n, self._t0, self._dir, self._period,
                                 self._shift, np.ascontiguousarray(flat))
        if np.any(st != 0):
            raise ValueError("t lies outside the stored dense output")
        return y[0] if arr.ndim == 0 else y.T.reshape((self._n,) + arr.shape)

    def __repr__(self):
        kind = f"periodic, T={self._period:.17g} s" if self._period > 0 else "DOP853 steps"
        return f"DenseSolution([{self.t_min:.6g}, {self.t_max:.6g}], {len(self._dense)} records, {kind})"


@dataclass(repr=False)
class Trajectory:
    """A time history of the full 3D pose, shaped like SciPy's ``OdeResult``.

    Attributes
    ----------
    t : ndarray
        Physical time [s] of the samples (also for ``time="pseudo"``).
    tau : ndarray or None
        Pseudo-time of (48) of the samples, for ``time="pseudo"``.
    psi, theta, phi : ndarray
        Yaw, roll (theta; the paper's "pitch") and spin [rad].
    x, y, z : ndarray
        Track position, lateral displacement and vertical position of the
        centre [m] (``y`` is the lateral displacement, as railway engineers
        read it, not the state vector).
    t_events : list of ndarray
        Per requested event, the physical times [s] of its occurrences.
    state_events : list of ndarray
        Per requested event, the states ``(psi, theta, phi)`` [rad] at its
        occurrences, shape ``(k, 3)``.
    y_events : list of ndarray
        Per requested event, the lateral displacement ``y`` [m] at its
        occurrences (e.g. the lateral amplitudes at ``"lateral_extremum"``).
    tau_events : list of ndarray or None
        Per requested event, the pseudo-times, for ``time="pseudo"``.
    status : int
        SciPy's codes where the meaning is the same: 0 the end of the span
        was reached, 1 a terminal event occurred; negative: the run ended
        early (the C core's code, see ``message``), the samples up to there
        are intact.
    message : str
    method : str
        ``"periodic"`` (one period from the orbit's period by quadrature,
        repeated) or ``"DOP853"`` (the integrator over the whole span).
    period : numpy.float64 or None
        The period [s] used by the periodic representation.
    v : numpy.float64
        Forward speed [m/s].
    sol : DenseSolution or None
        The continuous solution (always on the periodic representation,
        with ``dense_output=True`` otherwise).
    nfev, njev, nlu : int
        Right-hand-side evaluations (no Jacobians or LU: an explicit method).
    success : bool
        ``status >= 0``.
    """
    t: np.ndarray
    psi: np.ndarray
    theta: np.ndarray
    phi: np.ndarray
    x: np.ndarray
    y: np.ndarray
    z: np.ndarray
    tau: object
    t_events: list
    state_events: list
    y_events: list
    tau_events: object
    event_names: list
    status: int
    message: str
    nfev: int
    naccept: int
    nreject: int
    v: float
    method: str = "DOP853"
    period: object = None
    sol: object = None
    geometry: object = field(default=None)

    njev = 0
    nlu = 0

    @property
    def success(self):
        """``status >= 0``: the span's end or a terminal event was reached (per row for a batch)."""
        return np.asarray(self.status) >= 0 if np.ndim(self.status) else self.status >= 0

    def __repr__(self):
        if np.ndim(self.psi) > 1:
            return (f"Trajectory(batch of {np.size(self.status)}, shape={np.shape(self.psi)}, "
                    f"ended_early={int(np.sum(np.asarray(self.status) < 0))})")
        ev = ", ".join(f"{n}: {len(t)}" for n, t in zip(self.event_names, self.t_events))
        span = f"[{self.t[0]:.6g}, {self.t[-1]:.6g}]" if len(self.t) else "[]"
        return (f"Trajectory(n={len(self.t)}, t={span} s, method={self.method!r}, "
                f"status={self.status}, message={self.message!r}, nfev={self.nfev}, "
                f"t_events={{{ev}}})")

    def contact(self):
        """The contact configuration at every sample, eqs. (14)-(35).

        Returns
        -------
        Contact
            As :meth:`wheelset.Wheelset.contact` at ``(psi, theta, phi, x)``.

        Examples
        --------
        >>> import wheelset
        >>> g = wheelset.standard_gauge(conicity=0.2)
        >>> c = g.simulate(0.002, 0.0, (0, 0.5), 30.0, t_eval=[0, 0.25, 0.5]).contact()
        >>> c.chi.shape
        (3, 2)
        """
        return self.geometry.contact(self.psi, self.theta, self.phi, self.x)

    def contact_tracks(self):
        """Contact-point tracks on the rails and the wheels.

        Returns
        -------
        dict
            ``rail_points`` (n, 2, 3) [m], ``xi`` (n, 2) [m], ``gamma``
            (n, 2) [rad], ``chi`` (n, 2) [m], ``delta`` (n, 2) [rad];
            index 0 is the left contact.

        Examples
        --------
        >>> import wheelset
        >>> g = wheelset.standard_gauge(conicity=0.2)
        >>> tr = g.simulate(0.002, 0.0, (0, 0.5), 30.0, t_eval=[0, 0.5])
        >>> tr.contact_tracks()["rail_points"].shape
        (2, 2, 3)
        """
        c = self.contact()
        return {"rail_points": c.points, "xi": c.xi, "gamma": c.gamma, "chi": c.chi,
                "delta": c.delta}

    def first_integral(self):
        """The first integral at every sample.

        Returns
        -------
        ndarray
            Phi(psi, theta) [1], constant to integration accuracy.

        Examples
        --------
        >>> import numpy as np, wheelset
        >>> g = wheelset.standard_gauge(conicity=0.2)
        >>> fi = g.simulate(0.002, 0.0, (0, 5), 30.0, t_eval=np.linspace(0, 5, 9)).first_integral()
        >>> bool(np.ptp(fi) <= 1e-9 * fi[0])     # conserved, up to rounding of Phi itself
        True
        """
        return self.geometry.first_integral(self.psi, self.theta)


@dataclass(frozen=True, repr=False)
class PhasePortrait:
    """Many trajectories in the ``(psi, theta)`` plane.

    ``psi`` and ``theta`` [rad] have shape ``(m, n)``, padded with NaN after
    ``lengths[i]`` samples; ``t`` [s] likewise.  ``status`` per row (as
    :attr:`Trajectory.status`); ``trajectories`` holds the rows as
    :class:`Trajectory` objects.
    """
    t: np.ndarray
    psi: np.ndarray
    theta: np.ndarray
    lengths: np.ndarray
    status: np.ndarray
    trajectories: list

    def __repr__(self):
        return (f"PhasePortrait(m={len(self.lengths)}, max_len={self.psi.shape[1]}, "
                f"ended_early={int(np.sum(self.status < 0))})")


def _real(value, name):
    """A finite Python float; Python floats skip the conversion (the common case)."""
    if type(value) is float and math.isfinite(value):
        return value
    return real_scalar(value, name)


def _tolerance(value, name, time):
    """rtol/atol as four per-component values (psi, theta, phi, t)."""
    if type(value) is float:
        return (value,) * 4
    arr = as_float_array(value, name)
    n = 4 if time == "pseudo" else 3
    if arr.ndim == 0:
        arr = np.full(4, float(arr))
    elif arr.ndim == 1 and arr.size in (3, n):
        arr = np.append(arr, arr[2]) if arr.size == 3 else arr.copy()
    else:
        raise ValueError(f"{name} must be a scalar or have one value per component "
                         f"(psi, theta, phi{', t' if n == 4 else ''}), got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must be finite, got {arr}")
    return tuple(arr.tolist())


class Dynamics:
    """Time integration of one geometry: what :class:`wheelset.Wheelset`'s
    ``simulate``, ``phase_portrait`` and ``vector_field`` delegate to.

    Composed into the geometry rather than mixed in: it keeps its own copy of
    the parameters and uses only the geometry's public API (``params``,
    ``psi_singular``, ``B``), so each class owns its data.

    Parameters
    ----------
    geometry : wheelset.Wheelset
        The wheelset whose motion is computed.
    """

    def __init__(self, geometry):
        self._g = geometry
        self._p = tuple(geometry.params)

    def simulate(self, psi0, theta0, t_span, v, phi0=0.0, x0=0.0, *, rtol=1e-10, atol=1e-12,
                 t_eval=None, max_step=math.inf, max_steps=200000, events=None,
                 time="physical", margin=1e-6, method="auto", dense_output=False,
                 workers=None):
        """The motion from ``(psi0, theta0)`` at speed ``v``: rates (44)-(47), or (48)-(51).

        Parameters
        ----------
        psi0, theta0 : float or array_like
            Initial yaw and roll (theta) [rad]; ``|h tan psi0| < 1``, inside
            the physical domain (B of (43) finite, contacts on their cone
            flanks) for ``time="physical"``.  Arrays (broadcast against each
            other) give a batch: see Returns.
        t_span : (float, float)
            Interval of the independent variable: physical time [s], or the
            pseudo-time tau of (48) for ``time="pseudo"``.  ``t1 < t0``
            integrates backward; ``|t0|, |t1| <= 1e100``.
        v : float
            Signed forward speed [m/s], ``1e-100 <= |v| <= 1e100``; ``v < 0``
            runs backwards along the track.
        phi0, x0 : float
            Initial spin [rad] and track position [m].
        rtol, atol : float or sequence
            Tolerances of the DOP853 error control, ``1e-15 <= rtol <= 1e-3``
            and ``0 <= atol <= 1e-3`` (looser ones give no meaningful
            trajectory and are refused): one value for all components, or
            one per component ``(psi, theta, phi)``, plus ``t`` for
            ``time="pseudo"`` (default for ``t``: that of ``phi``).  The
            periodic representation uses the tighter of these and
            ``1e-13`` / ``1e-15``.
        t_eval : array_like, optional
            Times at which to sample the solution (within ``t_span``,
            sorted in the direction of integration).  Default: every step.
            Required for a batch.
        max_step, max_steps : float, int
            Step-size [s] and step-count (``1..5e7``) limits.
        events : str, dict or list, optional
            Built-in events (``"yaw_zero"``, ``"lateral_zero"``,
            ``"pitch_zero"``, ``"yaw_extremum"``, ``"lateral_extremum"``,
            ``"pitch_extremum"``) or level crossings
            ``{"name": "psi"|"theta"|"y"|"x", "value": ...}``; any may carry
            ``direction`` (-1, 0, 1) and ``terminal`` (stop at the N-th).
            Located by root finding on the dense output.  Not with a batch;
            an ``"x"`` event makes ``method="auto"`` use DOP853.
        time : {"physical", "pseudo"}
            Independent variable: t of (44)-(47), or tau of (50)-(51) (the
            result's ``t`` is then t(tau), and ``tau`` the samples).  The
            pseudo-time flow also crosses the curves where B is singular
            (through the saddles); beyond them dt/dtau < 0 and the motion
            is no longer a physical rolling motion.
        margin : float
            In ``(0, 0.5)``.  The trajectory ends, with a status and
            message, where ``1 - h^2 tan^2 psi`` or (in physical time) the
            normalised denominator of (43) or a contact's flank margin falls
            below ``margin``: there the model itself ends.
        method : {"auto", "DOP853"}
            ``"auto"``: in physical time, a start on a closed orbit inside
            the domain is computed as a periodic function: the period from
            the quadrature of the first integral's level set, one period
            integrated to near machine precision, any span evaluated from it
            (cost and error independent of the number of periods; events
            from the same representation); everything else with DOP853.
            ``"DOP853"``: the integrator over the whole span.
            ``Trajectory.method`` says which was used.
        dense_output : bool
            Keep the continuous extension of every step as ``sol`` (always
            kept on the periodic representation).
        workers : int, optional
            Threads for a batch (default: the machine's cores); each row is
            computed in C without the GIL, bit for bit as a single run.

        Returns
        -------
        Trajectory
            For a batch, the arrays ``t, psi, theta, phi, x, y, z`` have
            shape ``starts.shape + (len(t_eval),)``, NaN after the samples
            a row reached; ``status``, ``nfev``, ``period`` are arrays of
            ``starts.shape``, ``method`` and ``message`` lists.

        Raises
        ------
        ValueError
            A parameter outside its range (named in the message), a start
            outside the model's domain.
        TypeError
            A parameter of the wrong type.
        KeyboardInterrupt
            On Ctrl-C (checked every few milliseconds); nothing is returned.

        Examples
        --------
        >>> import numpy as np, wheelset
        >>> g = wheelset.standard_gauge(conicity=0.2)
        >>> T = float(g.period(30.0, psi_max=0.002))
        >>> tr = g.simulate(0.002, 0.0, (0, 100 * T), 30.0, t_eval=[0, 50 * T, 100 * T])
        >>> tr.method, tr.status
        ('periodic', 0)
        >>> bool(np.allclose(tr.psi, 0.002, rtol=0, atol=1e-14))
        True
        """
        if time not in ("physical", "pseudo"):
            raise ValueError(f"time must be 'physical' or 'pseudo', got {time!r}")
        batch = not (type(psi0) is float and type(theta0) is float) and \
            (np.ndim(psi0) > 0 or np.ndim(theta0) > 0)
        if batch:
            P0, Q0 = np.broadcast_arrays(as_float_array(psi0, "psi0"),
                                         as_float_array(theta0, "theta0"))
            for arr, name in ((P0, "psi0"), (Q0, "theta0")):
                if not np.all(np.isfinite(arr)):
                    raise ValueError(f"{name} must be finite")
            starts = [(P0.ravel(), "psi0"), (Q0.ravel(), "theta0")]
        else:
            psi0 = _real(psi0, "psi0")
            theta0 = _real(theta0, "theta0")
            starts = [(psi0, "psi0"), (theta0, "theta0")]
        phi0 = _real(phi0, "phi0")
        x0 = _real(x0, "x0")
        # Python floats in range skip the general checks (the common case)
        v = v if type(v) is float and 1e-100 <= abs(v) <= 1e100 else simulation_speed(v)
        if (type(t_span) is tuple and len(t_span) == 2 and type(t_span[0]) is float
                and type(t_span[1]) is float and abs(t_span[0]) <= 1e100
                and abs(t_span[1]) <= 1e100):
            t0, t1 = t_span
        else:
            t0, t1 = time_span(t_span)
        rtol = _tolerance(rtol, "rtol", time)
        # Looser tolerances let a step jump across the model's singular lines
        # or give samples far outside the domain: nothing meaningful.
        if not (min(rtol) >= 1e-15 and max(rtol) <= 1e-3):
            raise ValueError(f"rtol must be in [1e-15, 1e-3] (below: beyond double "
                             f"precision; above: no meaningful trajectory), got {rtol}")
        atol = _tolerance(atol, "atol", time)
        if not (min(atol) >= 0 and max(atol) <= 1e-3):
            raise ValueError(f"atol must be in [0, 1e-3] (absolute, in rad and s: above "
                             f"it the error control no longer sees the motion), got {atol}")
        if method not in _METHODS:
            raise ValueError(f"method must be one of {sorted(_METHODS)}, got {method!r}")
        if not isinstance(dense_output, (bool, np.bool_)):
            raise TypeError(f"dense_output must be True or False, got {dense_output!r}")
        max_step = max_step if type(max_step) is float else real_scalar(max_step, "max_step",
                                                                         finite=False)
        if not max_step > 0:
            raise ValueError(f"max_step must be > 0, got {max_step}")
        if isinstance(max_steps, bool) or not isinstance(max_steps, (int, np.integer)):
            raise TypeError("max_steps must be an integer")
        if not 1 <= max_steps <= 50_000_000:
            raise ValueError(f"max_steps must be in [1, 5e7], got {max_steps}")
        margin = _real(margin, "margin")
        if not 0.0 < margin < 0.5:
            raise ValueError(f"margin must be in (0, 0.5), got {margin}")
        psi_a, theta_a = starts[0][0], starts[1][0]
        # a float start is compared without NumPy (a scalar call's fast path)
        if (abs(psi_a) >= self._g.psi_singular if not batch
                else np.any(np.abs(psi_a) >= self._g.psi_singular)):
            bad = float(np.max(np.abs(psi_a)))
            raise ValueError(f"psi0 must satisfy |h tan psi0| < 1, i.e. |psi0| < "
                             f"{self._g.psi_singular:.6g} rad, got {bad}")
        if batch:
            self._check_starts(psi_a, theta_a, v, time)
        if t_eval is not None:
            if not (type(t_eval) is np.ndarray and t_eval.dtype == np.float64):
                t_eval = as_float_array(t_eval, "t_eval")
            if t_eval.ndim != 1:
                raise ValueError("t_eval must be one-dimensional")
            if batch:
                self._check_t_eval(t_eval, t0, t1)
        pseudo = time == "pseudo"
        if batch:
            if t_eval is None:
                raise ValueError("t_eval is required with arrays of starts (one common "
                                 "set of sample times)")
            if events is not None:
                raise ValueError("events are not available for a batch: call simulate "
                                 "once per start for events")
            if dense_output:
                raise ValueError("dense_output is not available for a batch")
            return self._simulate_batch(P0.shape, psi_a, theta_a, phi0, x0, t0, t1, v, pseudo,
                                        rtol, atol, max_step, max_steps, margin, t_eval,
                                        _METHODS[method], workers)
        if workers is not None:
            raise ValueError("workers applies to a batch (arrays of starts) only")
        specs, names = _parse_events(events)
        try:
            r = _core.simulate(self._p, (psi0, theta0, phi0), t0, t1, v, x0, pseudo,
                               tuple(rtol), tuple(atol), max_step, int(max_steps), margin, t_eval,
                               specs, _METHODS[method], bool(dense_output))
        except ValueError:
            # the core checks t_eval itself; name the problem only when it fails
            if t_eval is not None:
                self._check_t_eval(t_eval, t0, t1)
            raise
        if "start_outside" in r:
            self._check_starts(psi0, theta0, v, time)
            raise ValueError(f"psi0={psi0}, theta0={theta0} lies outside the model's domain")
        return self._trajectory(r, pseudo, v, x0, specs, names, t0, t1)

    def _check_starts(self, psi0, theta0, v, time):
        """Raise, naming the start, if a start lies outside the model's domain."""
        if time == "physical":
            q2, bden, flank, dst = _core.domain(*self._p, psi0, theta0)
            if np.any(dst < 0) or not np.all(bden > 0):
                self._g.B(psi0, theta0, v)   # raises naming psi/theta where B is singular
            if not np.all(flank > 0):
                i = int(np.argmin(flank)) if np.ndim(flank) else ()
                raise ValueError(f"psi0={np.asarray(psi0)[i]}, theta0={np.asarray(theta0)[i]}: "
                                 "a contact lies off its cone flank here, outside the physical "
                                 "single-contact model (time='pseudo' integrates the field there)")

    @staticmethod
    def _check_t_eval(t_eval, t0, t1):
        if not np.all(np.isfinite(t_eval)):
            raise ValueError("t_eval must be finite")
        lo, hi = min(t0, t1), max(t0, t1)
        if t_eval.size and (t_eval.min() < lo or t_eval.max() > hi):
            raise ValueError(f"t_eval must lie within t_span [{lo}, {hi}]")
        d = np.diff(t_eval) * (1.0 if t1 >= t0 else -1.0)
        if np.any(d < 0):
            raise ValueError("t_eval must be sorted in the direction of integration")

    def _simulate_batch(self, shape, psi0, theta0, phi0, x0, t0, t1, v, pseudo, rtol, atol,
                        max_step, max_steps, margin, t_eval, method, workers):
        """Rows of a batch in C on threads; each row as a single run (see simulate)."""
        m, k, n = psi0.size, t_eval.size, 4 if pseudo else 3
        if workers is None:
            workers = os.cpu_count() or 1
        if isinstance(workers, bool) or not isinstance(workers, (int, np.integer)) or workers < 1:
            raise ValueError(f"workers must be a positive integer, got {workers!r}")
        workers = int(min(workers, max(m, 1)))
        y0s = np.ascontiguousarray(np.stack([psi0, theta0, np.full(m, phi0)], axis=1))
        # the state components, y and z as (m, k) planes, laid out by the core
        planes = np.empty((n + 2, m, k))
        info = np.zeros((m, 7))
        cancel = np.zeros(1, dtype=np.int64)
        args = (self._p, y0s, t0, t1, v, x0, pseudo, tuple(rtol), tuple(atol), max_step,
                int(max_steps), margin, t_eval, method)
        if workers == 1:
            _core.simulate_many(*args, 0, 1, planes, info, cancel)
        else:
            # the calling thread takes a share too: it is the one that sees
            # Ctrl-C, and tells the others through cancel
            with ThreadPoolExecutor(max_workers=workers - 1) as ex:
                futs = [ex.submit(_core.simulate_many, *args, w, workers, planes, info, cancel)
                        for w in range(1, workers)]
                try:
                    _core.simulate_many(*args, 0, workers, planes, info, cancel)
                finally:
                    for f in futs:
                        f.result()
        done = info[:, 0].astype(np.intp)
        status = info[:, 1].astype(int)
        ok_message = _end_of_run(0, -1, 0)[0]
        messages = [ok_message] * m
        for i in np.flatnonzero(status):
            messages[i], status[i] = _end_of_run(int(status[i]), int(info[i, 5]), 0)
        # the domain events watch the step ends; a sample between them that
        # left the model ends its row there (the core found it and wrote NaN
        # from there on)
        inside = info[:, 6].astype(np.intp)
        for i in np.flatnonzero(inside < done):
            done[i], status[i] = inside[i], _core.WS_EDOMAIN
            messages[i] = _SAMPLE_OUTSIDE
        psi, theta, phi = planes[0], planes[1], planes[2]
        y, z = planes[n], planes[n + 1]
        filled = np.arange(k) < done[:, None]
        t = planes[3] if pseudo else np.where(filled, t_eval, np.nan)
        rs = lambda a: a.reshape(shape + a.shape[1:])
        return Trajectory(t=rs(t), psi=rs(psi), theta=rs(theta), phi=rs(phi),
                          x=rs(x0 + v * t), y=rs(y), z=rs(z),
                          tau=rs(np.where(filled, t_eval, np.nan)) if pseudo else None,
                          t_events=[], state_events=[], y_events=[], tau_events=None,
                          event_names=[], status=rs(status), message=messages,
                          nfev=rs(info[:, 2].astype(int)), naccept=None, nreject=None,
                          v=np.float64(v),
                          method=["periodic" if u else "DOP853" for u in info[:, 4]],
                          period=rs(np.where(info[:, 4] > 0, info[:, 3], np.nan)), sol=None,
                          geometry=self._g)

    def _trajectory(self, r, pseudo, v, x0, specs, names, t0, t1):
        if r["t_eval"] is not None:
            s, Y = r["t_eval"][:r["n_eval_done"]], r["y_eval"]
        else:
            s, Y = r["t_steps"], r["y_steps"]
        m = len(s)
        status = r["status"]
        which, tev, yev = r["which_ev"], r["t_ev"], r["y_ev"]
        nuser = len(specs)
        message, status = _end_of_run(status, int(which[-1]) if len(which) else -1, nuser)
        if status == _core.WS_ESTEPSIZE and m:
            # The step size collapses just before a domain event can fire when
            # the field blows up fast; name the cause from the last state.
            message = self._domain_message(Y[m - 1, 0], Y[m - 1, 1], pseudo) or message
        y, z = r["y"], r["z"]
        if r["n_inside"] < m:
            # the domain events watch the step ends; a sample of the dense
            # output between them was outside the model (the core found it)
            m = r["n_inside"]
            s, Y, y, z = s[:m], Y[:m], y[:m].copy(), z[:m].copy()
            status = _core.WS_EDOMAIN
            message = _SAMPLE_OUTSIDE
        t = Y[:, 3].copy() if pseudo else np.array(s)
        psi, theta, phi = Y[:, 0].copy(), Y[:, 1].copy(), Y[:, 2].copy()
        if nuser:
            ev_y = r["ev_y"]
            t_events = [tev[which == i] if not pseudo else yev[which == i, 3]
                        for i in range(nuser)]
            state_events = [yev[which == i, :3] for i in range(nuser)]
            y_events = [ev_y[which == i] for i in range(nuser)]
            tau_events = [tev[which == i] for i in range(nuser)] if pseudo else None
        else:
            t_events, state_events, y_events = [], [], []
            tau_events = [] if pseudo else None
        period = np.float64(r["period"]) if r["method"] == "periodic" else None
        sol = None
        if r["dense"] is not None and len(r["dense"]):
            n = 4 if pseudo else 3
            sol = DenseSolution(r["dense"], n, t0, r["t_final"] if status != 0 else t1,
                                period or 0.0, r["shift"])
        return Trajectory(t=t, psi=psi, theta=theta, phi=phi,
                          x=t * v if x0 == 0.0 else x0 + v * t, y=y, z=z,
                          tau=np.array(s) if pseudo else None, t_events=t_events,
                          state_events=state_events, y_events=y_events, tau_events=tau_events,
                          event_names=names, status=int(status), message=message,
                          nfev=int(r["nfev"]), naccept=int(r["naccept"]),
                          nreject=int(r["nreject"]), v=np.float64(v), method=r["method"],
                          period=period,
                          sol=sol, geometry=self._g)

    def _domain_message(self, psi, theta, pseudo):
        """Name the end of the model next to (psi, theta), from the same three
        measures the terminal domain events use (ws_domain)."""
        q2, bden, flank, st = _core.domain(*self._p, psi, theta)
        if st < 0 or q2 < 1e-3:
            return _DOMAIN_SINGULAR.replace("fell below margin", f"= {float(q2):.2g}")
        if not pseudo and flank < 1e-3:
            return _DOMAIN_FLANK
        if not pseudo and bden < 1e-3:
            return _DOMAIN_B.replace("fell below margin", f"= {float(bden):.2g}")
        return None

    def phase_portrait(self, psi0, theta0, t_span, v=1.0, *, time="pseudo", n_eval=400,
                       workers=None, **kwargs):
        """Many trajectories in one call, run in C on several threads.

        Parameters
        ----------
        psi0, theta0 : array_like
            Initial conditions, broadcast against each other (e.g. a grid or
            a line of points).
        t_span : (float, float)
            Interval of the independent variable (pseudo-time by default).
        v : float
            Speed [m/s] (only scales physical time).
        time : {"pseudo", "physical"}
            Independent variable, as for :meth:`simulate`.
        n_eval : int
            Samples per trajectory, equally spaced in the independent
            variable (``None``: every step, padded).
        workers : int, optional
            Threads (default: the machine's cores).  With ``n_eval`` and no
            events the trajectories are one batch of :meth:`simulate`
            (computed in C without the GIL); otherwise one call per start
            on a thread pool.
        kwargs : keyword arguments
            Passed to :meth:`simulate` (``rtol``, ``atol``, ``events``, ...).

        Returns
        -------
        PhasePortrait
            ``t, psi, theta`` of shape ``(m, n_eval)`` (NaN after each row's
            end), ``lengths``, ``status`` and the rows as ``trajectories``.

        Raises
        ------
        ValueError, TypeError
            As :meth:`simulate`, naming the parameter.

        Examples
        --------
        >>> import numpy as np, wheelset
        >>> f = wheelset.fig5()      # the paper's Fig. 5 set, field (50)-(51)
        >>> pp = f.phase_portrait(np.linspace(0.1, 0.8, 4), 0.0, (0, 20), n_eval=50)
        >>> pp.psi.shape, [int(s) for s in pp.status]
        ((4, 50), [0, 0, 0, 0])
        """
        t_span = time_span(t_span)
        p0, q0 = broadcast_inputs((psi0, theta0), ("psi0", "theta0"))
        p0, q0 = p0.ravel(), q0.ravel()
        t_eval = None if n_eval is None else np.linspace(*t_span, integer(n_eval, "n_eval", 2, 10**7))
        if t_eval is not None and kwargs.get("events") is None and p0.size:
            # one batch in C: the rows are the single runs, bit for bit
            b = self.simulate(p0, q0, t_span, v, time=time, t_eval=t_eval, workers=workers,
                              **kwargs)
            lengths = np.sum(np.isfinite(b.psi), axis=1)
            trajs = [self._batch_row(b, i, int(lengths[i]), time == "pseudo")
                     for i in range(p0.size)]
            return PhasePortrait(t=b.t, psi=b.psi, theta=b.theta, lengths=lengths,
                                 status=b.status, trajectories=trajs)
        workers = workers or os.cpu_count() or 1

        def run(i):
            return self.simulate(p0[i], q0[i], t_span, v, time=time, t_eval=t_eval, **kwargs)

        with ThreadPoolExecutor(max_workers=workers) as ex:
            trajs = list(ex.map(run, range(p0.size)))
        lengths = np.array([len(tr.t) for tr in trajs], dtype=int)
        width = int(lengths.max()) if len(lengths) else 0
        P = np.full((len(trajs), width), np.nan)
        Q, T = P.copy(), P.copy()
        for i, tr in enumerate(trajs):
            P[i, :lengths[i]], Q[i, :lengths[i]], T[i, :lengths[i]] = tr.psi, tr.theta, tr.t
        return PhasePortrait(t=T, psi=P, theta=Q, lengths=lengths,
                             status=np.array([tr.status for tr in trajs]), trajectories=trajs)

    def _batch_row(self, b, i, n, pseudo):
        """Row i of a batched Trajectory as a single Trajectory of its n samples."""
        row = lambda a: a[i, :n].copy()
        return Trajectory(t=row(b.t), psi=row(b.psi), theta=row(b.theta), phi=row(b.phi),
                          x=row(b.x), y=row(b.y), z=row(b.z), tau=row(b.tau) if pseudo else None,
                          t_events=[], state_events=[], y_events=[],
                          tau_events=[] if pseudo else None, event_names=[],
                          status=int(b.status[i]), message=b.message[i], nfev=int(b.nfev[i]),
                          naccept=None, nreject=None, v=b.v, method=b.method[i],
                          period=None if np.isnan(b.period[i]) else np.float64(b.period[i]),
                          sol=None, geometry=self._g)

    def vector_field(self, psi, theta, v=None, time="pseudo"):
        """The field on a grid for quiver/streamplot: ``(dpsi, dtheta)``, NaN outside the domain.

        Unlike :meth:`field`, points outside the model's domain give NaN
        instead of raising, so a rectangular grid may cross the singular lines.

        Parameters
        ----------
        psi, theta : array_like
            Yaw and roll (theta) [rad], broadcast against each other.
        v : float, optional
            Forward speed [m/s], needed for ``time="physical"``.
        time : {"pseudo", "physical"}
            The pseudo-time field (50)-(51) [1], or the rates (44)-(45)
            [rad/s].

        Returns
        -------
        dpsi, dtheta : ndarray
            The field's components, NaN where the state lies outside the
            model's domain.

        Raises
        ------
        ValueError
            An unknown ``time``.
        TypeError
            ``time="physical"`` without ``v``.

        Examples
        --------
        >>> import numpy as np, wheelset
        >>> f = wheelset.fig5()
        >>> dpsi, dtheta = f.vector_field([0.0, 0.5, 2.0], 0.1)
        >>> bool(np.isnan(dpsi[2])), round(float(dpsi[0]), 6)    # psi' = -sin theta, (50)
        (True, -0.099833)
        """
        P, Q = broadcast_inputs((psi, theta), ("psi", "theta"))
        if time == "pseudo":
            f0, f1, st = _core.field_pseudo(*self._p, P, Q)
        elif time == "physical":
            if v is None:
                raise TypeError("vector_field(time='physical') needs the speed v")
            f0, f1, _, st = _core.rates(*self._p, P, Q, as_float_array(v, "v"))
        else:
            raise ValueError(f"time must be 'pseudo' or 'physical', got {time!r}")
        return f0, f1
