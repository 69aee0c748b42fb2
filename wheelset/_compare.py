"""Checking a multibody (MBS) result against the exact kinematic oscillation.

:func:`compare` reads a time history another code produced (``t``, ``y``,
``psi``, optionally ``x`` and ``theta``) and judges it cycle by cycle against
the exact solution for the same geometry, in four steps that can be run and
tested one by one:

1. :func:`prepare` cleans the samples: non-finite rows, repeated times, a
   first sample inconsistent with the rest (an engine's row of zeros logged
   before its first step), and the end of a run that derails;
2. :func:`segment` cuts the record into cycles at the upward zero crossings
   of ``y`` (found with hysteresis so noise cannot create false crossings;
   measured in ``x`` where the file has it, else ``v t``);
3. :func:`measure` gives each cycle's wavelength and amplitudes and the
   exact nonlinear wavelength ``g.wavelength(y_max=A)`` at *that cycle's*
   lateral amplitude ``A``, so a code whose amplitude drifts is still judged
   fairly;
4. :func:`judge` applies the tolerances: wavelength per cycle, amplitude
   growth/decay per cycle with its standard error (the exact motion is
   neutrally stable), phase drift against the exact trajectory started from
   the same state, and the yaw/lateral (and roll/lateral) amplitude ratios.
"""
import math
import os
import warnings
from dataclasses import dataclass

import numpy as np

from ._reference import theta_from_y
from ._tables import MAX_BYTES, read_table

#: the profile model's range of lateral displacement and yaw (the contact with yaw is
#: solved for |psi| < 0.2 rad; orbits exist up to 20 mm, flange contact comes first)
PROFILE_Y_RANGE = 0.02
PROFILE_PSI_RANGE = 0.2


def _is_profile(g):
    from ._profile_wheelset import ProfileWheelset
    return isinstance(g, ProfileWheelset)


def _geometry_line(g):
    """One line naming the geometry, for the summary."""
    if _is_profile(g):
        return (f"profiles {g.description or 'wheel/rail'}: r0={g.r0:.6g} m, e0={g.e0:.6g} m, "
                f"equilibrium y_eq={1e3 * g.equilibrium().y:.4g} mm")
    return (f"h={g.h:.6g} (alpha={g.alpha:.6g} rad), d0={g.d0:g} m, R0={g.R0:g} m, "
            f"r={g.r:g} m")


def _geometry_dict(g):
    if _is_profile(g):
        return {"profiles": g.description, "R0": list(g.R0), "r0": g.r0, "e0": g.e0,
                "inclination": list(g.inclination), "y_eq": g.equilibrium().y}
    return {"alpha": g.alpha, "d0": g.d0, "R0": g.R0, "r": g.r}

__all__ = ["compare", "prepare", "segment", "measure", "judge", "growth_per_cycle",
           "ComparisonResult", "Criterion", "Record", "Cycles", "Measurement",
           "DEFAULT_TOLERANCES"]

#: default tolerances: relative wavelength error per cycle, amplitude growth per cycle,
#: phase drift over the record [deg], relative error of the amplitude ratios
DEFAULT_TOLERANCES = {"wavelength": 0.01, "growth": 0.002, "phase": 10.0, "amplitude": 0.02}


# ------------------------------------------------------------------ result
@dataclass
class Criterion:
    """One line of the verdict.

    ``passed`` is ``|value| <= tolerance``, or, for a value with a standard
    error ``uncertainty``, ``|value| - 2 uncertainty <= tolerance`` (a FAIL
    is then significant at about 95 %); None: not evaluated.
    """
    name: str
    value: float
    tolerance: float
    unit: str
    passed: object
    detail: str = ""
    uncertainty: float = math.nan


@dataclass
class ComparisonResult:
    """Result of :func:`compare`.

    Attributes
    ----------
    passed : bool
        All evaluated criteria pass.
    criteria : list of Criterion
        The verdict table (wavelength, growth, phase, amplitude ratios).
    cycles : dict of ndarray
        Per analysed cycle: ``cycle``, ``x_start`` [m], ``t_start`` [s],
        ``wavelength`` [m], ``wavelength_exact`` [m] (at the cycle's
        amplitude), ``wavelength_error`` (data/exact - 1), ``y_amplitude`` [m],
        ``psi_amplitude`` [rad], ``psi_ratio_error``, ``theta_amplitude`` and
        ``theta_ratio_error`` (NaN without theta), ``phase_drift_deg`` (lag of
        the data behind the exact trajectory at the cycle's start).
    growth_per_cycle, growth_stderr : float
        Relative amplitude change per cycle (``exp(slope) - 1`` of the fit of
        log amplitude vs cycle) and its standard error.
    wavelength_error : float
        Mean relative wavelength error (data/exact - 1) over the cycles.
    skipped_cycles : int
        Start cycles left out (a transient).
    n_cycles : int
        Cycles analysed.
    geometry : Wheelset or ProfileWheelset
    v : float
        Mean forward speed [m/s].
    initial_state : dict
        The state the exact comparison trajectory started from.
    tolerances : dict
        The tolerances applied.
    notes : list of str
        What was dropped, skipped or suspicious (units), in words.
    source : str
        Name of the data.
    derailment : dict or None
        Where the record left the model's range (``t`` [s], ``x`` [m],
        ``reason``); only the cycles before it are analysed.
    first_sample_skipped : bool
        The first sample disagreed with the following ones (a row logged
        before the other code's first step) and was left out.
    """
    passed: bool
    criteria: list
    cycles: dict
    growth_per_cycle: float
    growth_stderr: float
    wavelength_error: float
    skipped_cycles: int
    n_cycles: int
    geometry: object
    v: float
    initial_state: dict
    tolerances: dict
    notes: list
    source: str = "<data>"
    derailment: object = None
    first_sample_skipped: bool = False

    def criterion(self, name):
        """The :class:`Criterion` whose name starts with ``name``.

        Parameters
        ----------
        name : str
            Start of the criterion's name, e.g. ``"amplitude growth"``.

        Returns
        -------
        Criterion

        Raises
        ------
        KeyError
            No criterion has that name.
        """
        for c in self.criteria:
            if c.name.startswith(name):
                return c
        raise KeyError(name)

    def summary(self):
        """The verdict table as text: geometry, cycles, one line per criterion, notes, verdict.

        Returns
        -------
        str
        """
        g = self.geometry
        lines = [f"wheelset compare: {self.source} against the exact solution",
                 f"  geometry {_geometry_line(g)}; mean speed {self.v:.6g} m/s",
                 f"  {self.n_cycles} cycles analysed ({self.skipped_cycles} skipped at the start); "
                 f"lateral amplitude {1e3 * np.min(self.cycles['y_amplitude']):.4g}.."
                 f"{1e3 * np.max(self.cycles['y_amplitude']):.4g} mm; exact wavelength "
                 f"{np.mean(self.cycles['wavelength_exact']):.6g} m", ""]
        w = max(len(c.name) for c in self.criteria)
        lines.append(f"  {'criterion':<{w}}  {'value':>20}  {'tolerance':>10}  unit       verdict")
        for c in self.criteria:
            verdict = "PASS" if c.passed else ("n/a" if c.passed is None else "FAIL")
            val = "n/a" if c.value is None or not np.isfinite(c.value) else f"{c.value:+.4g}"
            if np.isfinite(c.uncertainty):
                val += f" +-{2 * c.uncertainty:.2g}"
            lines.append(f"  {c.name:<{w}}  {val:>20}  {c.tolerance:>10.4g}  {c.unit:<9}  "
                         f"{verdict}   {c.detail}")
        lines += [""] + [f"  note: {n}" for n in self.notes]
        lines.append(f"  verdict: {'PASS' if self.passed else 'FAIL'}")
        return "\n".join(lines)

    __str__ = summary

    def to_dict(self):
        """The result as a JSON-serialisable dict (non-finite numbers become None).

        Returns
        -------
        dict
        """
        g = self.geometry
        return {"passed": bool(self.passed), "source": self.source,
                "criteria": [{"name": c.name, "value": _num(c.value), "tolerance": c.tolerance,
                              "unit": c.unit, "passed": c.passed, "detail": c.detail,
                              "uncertainty": _num(c.uncertainty)}
                             for c in self.criteria],
                "cycles": {k: [_num(x) for x in np.asarray(v, float)]
                           for k, v in self.cycles.items()},
                "growth_per_cycle": _num(self.growth_per_cycle),
                "growth_stderr": _num(self.growth_stderr),
                "wavelength_error": _num(self.wavelength_error),
                "skipped_cycles": self.skipped_cycles, "n_cycles": self.n_cycles,
                "geometry": _geometry_dict(g),
                "v": self.v, "initial_state": self.initial_state,
                "tolerances": self.tolerances, "notes": self.notes,
                "derailment": self.derailment,
                "first_sample_skipped": self.first_sample_skipped}


def _num(x):
    x = float(x) if x is not None else math.nan
    return x if math.isfinite(x) else None


# ---------------------------------------------------------------- analysis
def _crossings(s, y, band, direction):
    """Interpolated crossings of y = 0 (direction +1 up, -1 down) with hysteresis ``band``."""
    state = np.where(y > band, 1, np.where(y < -band, -1, 0))
    idx = np.flatnonzero(state)
    if len(idx) < 2:
        return np.empty(0)
    st = state[idx]
    flips = np.flatnonzero(st[1:] != st[:-1])
    out = []
    n = len(y)
    for f in flips:
        i_lo, j = idx[f], idx[f + 1]           # last sample beyond one band, first beyond the other
        if st[f + 1] != direction:
            continue
        a, b = i_lo, j
        while a > 0 and abs(y[a - 1]) < 2.5 * band and (b - a) < 40:
            a -= 1
        while b < n - 1 and abs(y[b + 1]) < 2.5 * band and (b - a) < 40:
            b += 1
        ss, yy = s[a:b + 1], y[a:b + 1]
        m = len(ss)
        deg = 1 if m < 5 else (2 if m < 9 else 3)
        c = 0.5 * (s[i_lo] + s[j])
        w = max(0.5 * (ss[-1] - ss[0]), 1e-300)
        u = (ss - c) / w
        coef = np.polyfit(u, yy, deg)
        roots = np.roots(coef)
        roots = roots[np.abs(roots.imag) < 1e-9].real
        ulo, uhi = (s[i_lo] - c) / w - 0.05, (s[j] - c) / w + 0.05
        roots = roots[(roots >= ulo) & (roots <= uhi)]
        if len(roots):
            out.append(c + w * roots[np.argmin(np.abs(roots))])
        else:                                   # fall back: linear interpolation at the sign change
            k = i_lo + int(np.flatnonzero(np.diff(np.sign(y[i_lo:j + 1])) != 0)[0])
            out.append(s[k] - y[k] * (s[k + 1] - s[k]) / (y[k + 1] - y[k]))
    return np.asarray(out)


def _harmonic_basis(phase):
    return np.column_stack([np.ones_like(phase)] + [f(k * phase) for k in (1, 2, 3)
                                                    for f in (np.cos, np.sin)])


_FINE = _harmonic_basis(np.linspace(0, 2 * math.pi, 512, endpoint=False))


def _harmonic_amplitudes(phase, values):
    """Half peak-to-peak of a 3-harmonic least-squares fit over one cycle, and the fit
    at phase 0, for each column of ``values``.

    The normal equations (7 x 7) are well conditioned here, the harmonics being
    nearly orthogonal over a full cycle, and cost a fraction of an SVD per cycle.
    """
    A = _harmonic_basis(phase)
    coef = np.linalg.solve(A.T @ A, A.T @ values)
    fit = _FINE @ coef
    return 0.5 * (fit.max(axis=0) - fit.min(axis=0)), fit[0]


def _check_tol(name, value):
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"tol_{name} must be a number, got {value!r}") from None
    if not (math.isfinite(v) and v > 0):
        raise ValueError(f"tol_{name} must be a finite number > 0, got {value!r}")
    return v


# ------------------------------------------------------------------- steps
@dataclass
class Record:
    """The samples of one run, cleaned: the output of :func:`prepare`.

    Attributes
    ----------
    t : ndarray
        Strictly increasing times [s].
    s : ndarray
        Track coordinate from the first sample [m], increasing (the file's
        ``x``, or ``v t``).
    y, psi : ndarray
        Lateral displacement [m] and yaw [rad].
    theta : ndarray or None
        Roll [rad] if the data has it.
    x0 : float
        Track coordinate of the first sample [m].
    v_mean : float
        Mean forward speed [m/s].
    notes : list of str
    derailment : dict or None
        ``t``, ``x``, ``reason`` where the run left the model's range; the
        record ends just before.
    first_sample_skipped : bool
    """
    t: np.ndarray
    s: np.ndarray
    y: np.ndarray
    psi: np.ndarray
    theta: object
    x0: float
    v_mean: float
    notes: list
    derailment: object = None
    first_sample_skipped: bool = False
    has_x: bool = False


def _first_sample_inconsistent(t, cols):
    """True if sample 0 is far off the quadratic through samples 1-6 (a row logged
    before the other code's first step, typically all zeros)."""
    if len(t) < 40 or np.ptp(t[1:7]) == 0:
        return False
    tt = t[1:7] - t[1]
    for name in ("y", "psi"):
        a = cols[name]
        step = float(np.median(np.abs(np.diff(a))))
        if step == 0:
            continue
        pred = float(np.polyval(np.polyfit(tt, a[1:7], 2), t[0] - t[1]))
        if abs(a[0] - pred) > 10 * step:
            return True
    return False


def _beyond_model(g, y, psi, theta):
    """Per sample: the reason it is outside the model's range ("" if inside)."""
    why = np.full(len(y), "", dtype=object)
    if _is_profile(g):
        why[np.abs(y) > PROFILE_Y_RANGE] = f"|y| > {1e3 * PROFILE_Y_RANGE:g} mm"
        why[np.abs(psi) >= PROFILE_PSI_RANGE] = f"|psi| >= {PROFILE_PSI_RANGE:g} rad"
        if theta is not None:
            why[np.abs(theta) > 0.1] = "|theta| > 0.1 rad"
        return why
    why[np.abs(y) > 0.5 * g.d0] = f"|y| > d0/2 = {0.5 * g.d0:g} m"
    why[np.abs(psi) >= g.psi_singular] = f"|psi| beyond the singular lines {g.psi_singular:.4g} rad"
    if theta is not None:
        why[np.abs(theta) > 0.5 * math.pi] = "|theta| > pi/2"
    return why


def prepare(table, g, v=None):
    """Step 1: clean a :class:`Table` into a :class:`Record`.

    Drops rows with non-finite values, sorts by time, leaves out a first
    sample inconsistent with the following ones (an engine's row of zeros
    logged before its first step) and repeated times, ends the record where
    the run leaves the model's range (a derailment: ``|y| > d0/2``, yaw
    beyond the singular lines, ``|theta| > pi/2``), and sets the track
    coordinate ``s``.

    Parameters
    ----------
    table : Table
    g : Wheelset or ProfileWheelset
    v : float, optional
        Forward speed [m/s], used when the table has no ``x`` column.

    Returns
    -------
    Record

    Raises
    ------
    ValueError
        Fewer than 30 valid samples, ``y`` identically zero, values out of
        range from the start (wrong units), a non-monotonic ``x``, no ``x``
        and no ``v``.
    """
    notes = []
    cols = {k: np.asarray(a, float) for k, a in table.columns.items()}
    need = ["t", "y", "psi"] + [c for c in ("x", "theta") if c in cols]
    ok = np.all([np.isfinite(cols[c]) for c in need], axis=0)
    n_ok = int(ok.sum())
    if n_ok < 30:
        raise ValueError(f"only {n_ok} valid samples (rows with finite t, y, psi"
                         f"{', x' * ('x' in cols)}{', theta' * ('theta' in cols)}; of "
                         f"{len(ok)}); need at least 30")
    if n_ok < len(ok):
        notes.append(f"{len(ok) - n_ok} rows with missing or non-finite values dropped")
    order = np.argsort(cols["t"][ok], kind="stable")
    cols = {k: cols[k][ok][order] for k in need}
    skipped_first = _first_sample_inconsistent(cols["t"], cols)
    if skipped_first:
        notes.append(f"first sample (t = {cols['t'][0]:.6g} s: y = {cols['y'][0]:.4g} m, psi = "
                     f"{cols['psi'][0]:.4g} rad) left out: inconsistent with the following "
                     f"samples (a row logged before the first step?)")
        cols = {k: a[1:] for k, a in cols.items()}
    keep = np.r_[True, np.diff(cols["t"]) > 0]
    if not keep.all():
        notes.append(f"{int((~keep).sum())} samples with repeated times dropped")
        cols = {k: a[keep] for k, a in cols.items()}
    t, y, psi = cols["t"], cols["y"], cols["psi"]
    theta = cols.get("theta")
    if len(t) < 30:
        raise ValueError(f"only {len(t)} valid samples; need at least 30")
    if float(np.max(np.abs(y))) == 0:
        raise ValueError("y is identically zero: no oscillation to compare")

    why = _beyond_model(g, y, psi, theta)
    bad = np.flatnonzero(why != "")
    derail = None
    if len(bad):
        i0 = int(bad[0])
        if i0 < 30:
            raise _units_error(g, y[:30], psi[:30], None if theta is None else theta[:30])
        xs = cols["x"][i0] if "x" in cols else None
        derail = {"t": float(t[i0]), "x": None if xs is None else float(xs),
                  "reason": why[i0], "index": i0}
        notes.append(f"the run leaves the model's range at t = {t[i0]:.6g} s"
                     + (f", x = {xs:.6g} m" if xs is not None else "")
                     + f" ({why[i0]}: derailed?): the cycles before it are analysed")
        cols = {k: a[:i0] for k, a in cols.items()}
        t, y, psi = cols["t"], cols["y"], cols["psi"]
        theta = cols.get("theta")

    if "x" in cols:
        s = cols["x"] - cols["x"][0]
        ds = np.diff(s)
        if not np.all(ds > 0):
            if np.all(ds < 0):
                s = -s
            else:
                raise ValueError("x must increase (or decrease) monotonically with t")
        v_mean = float(abs(cols["x"][-1] - cols["x"][0]) / (t[-1] - t[0]))
        x0 = float(cols["x"][0])
        if v is not None:
            notes.append("wavelengths measured in the file's x (the speed option is not used)")
    else:
        if v is None:
            raise ValueError("the data has no x column: give the speed v (x = v t)")
        v = float(v)
        if not (math.isfinite(v) and v != 0):
            raise ValueError(f"v must be finite and non-zero, got {v}")
        v_mean = abs(v)
        s = v_mean * (t - t[0])
        x0 = 0.0
    return Record(t=t, s=s, y=y, psi=psi, theta=theta, x0=x0, v_mean=v_mean, notes=notes,
                  derailment=derail, first_sample_skipped=skipped_first, has_x="x" in cols)


def _units_error(g, y, psi, theta):
    ymax = float(np.max(np.abs(y)))
    if _is_profile(g):
        pmax = float(np.max(np.abs(psi)))
        if ymax > PROFILE_Y_RANGE:
            return ValueError(f"lateral displacement up to |y| = {ymax:.4g} m is implausible for "
                              f"a wheelset on real profiles (flange contact within a few mm; "
                              f"the model covers |y| <= {1e3 * PROFILE_Y_RANGE:g} mm): wrong "
                              "units? state them as y[mm] or '# units: y=mm'")
        if pmax >= PROFILE_PSI_RANGE:
            return ValueError(f"yaw up to |psi| = {pmax:.4g} rad is beyond the profile contact's "
                              f"range ({PROFILE_PSI_RANGE:g} rad): wrong units? (psi[deg])")
        return ValueError(f"roll up to |theta| = {float(np.max(np.abs(theta))):.4g} rad is "
                          "implausible: wrong units? (theta[deg])")
    if ymax > 0.5 * g.d0:
        return ValueError(f"lateral displacement up to |y| = {ymax:.4g} m is implausible for "
                          f"this wheelset (semi-gauge d0 = {g.d0:g} m): wrong units? state "
                          f"them as y[mm] or '# units: y=mm'")
    pmax = float(np.max(np.abs(psi)))
    if pmax >= g.psi_singular:
        return ValueError(f"yaw up to |psi| = {pmax:.4g} rad is beyond the model's singular "
                          f"lines ({g.psi_singular:.4g} rad): wrong units? (psi[deg])")
    tmax = float(np.max(np.abs(theta)))
    return ValueError(f"roll up to |theta| = {tmax:.4g} rad is implausible: wrong units? "
                      f"(theta[deg])")


@dataclass
class Cycles:
    """Step 2's output: the upward zero crossings of ``y`` that bound the cycles.

    Attributes
    ----------
    up : ndarray
        Track coordinates ``s`` [m] of the crossings; cycle ``k`` runs from
        ``up[k]`` to ``up[k + 1]``.
    start, stop : ndarray of int
        Sample index range ``[start[k], stop[k])`` of cycle ``k``.
    band : float
        Hysteresis band [m] used against noise.
    """
    up: np.ndarray
    start: np.ndarray
    stop: np.ndarray
    band: float

    @property
    def n(self):
        """Number of full cycles."""
        return len(self.up) - 1


def segment(rec):
    """Step 2: cut a :class:`Record` into cycles between upward zero crossings of ``y``.

    Crossings are found with a hysteresis band (4 robust standard deviations
    of the sample-to-sample noise, at least 3 % and at most 30 % of the
    amplitude, from the 90th percentile of ``|y|``) and located by a local polynomial fit.  Linear in the number
    of samples.

    Parameters
    ----------
    rec : Record

    Returns
    -------
    Cycles

    Raises
    ------
    ValueError
        Fewer than 2 crossings, or a cycle with fewer than 12 samples.
    """
    s, y = rec.s, rec.y
    dy = np.diff(y)
    sigma = 1.4826 * float(np.median(np.abs(dy - np.median(dy)))) / math.sqrt(2)
    # amplitude from the 90th percentile of |y| (0.988 A for a sine): robust to an
    # excursion at the end of a run that derails
    A = float(np.percentile(np.abs(y), 90)) / math.sin(0.45 * math.pi)
    band = min(max(4 * sigma, 0.03 * A), 0.3 * A)
    up = _crossings(s, y, band, +1)
    if len(up) < 2:
        raise ValueError(f"found {len(up)} upward zero crossings of y: need a record of at "
                         f"least 3 full cycles")
    idx = np.searchsorted(s, up, side="left")
    start, stop = idx[:-1], idx[1:]
    few = np.flatnonzero(stop - start < 12)
    if len(few):
        k = int(few[0])
        raise ValueError(f"cycle {k} has only {int(stop[k] - start[k])} samples; need at least "
                         f"12 per cycle")
    return Cycles(up=up, start=start, stop=stop, band=band)


@dataclass
class Measurement:
    """Step 3's output, per cycle (arrays of length ``Cycles.n``).

    Attributes
    ----------
    wavelength, wavelength_exact : ndarray
        Measured wavelength [m] and the exact one at the cycle's lateral
        amplitude.
    wavelength_error : ndarray
        ``wavelength / wavelength_exact - 1``.
    y_amplitude, psi_amplitude, theta_amplitude : ndarray
        Half peak-to-peak of a 3-harmonic fit [m, rad, rad] (theta: NaN
        without a theta column).
    psi_ratio_error, theta_ratio_error : ndarray
        Relative error of ``psi_max / y_max`` and ``theta_max / y_max``
        against the exact orbit with the same ``y_max``.
    psi_start, theta_start : ndarray
        The fits at the cycle's start crossing [rad].
    samples : ndarray of int
    notes : list of str
    """
    wavelength: np.ndarray
    wavelength_exact: np.ndarray
    wavelength_error: np.ndarray
    y_amplitude: np.ndarray
    psi_amplitude: np.ndarray
    theta_amplitude: np.ndarray
    psi_ratio_error: np.ndarray
    theta_ratio_error: np.ndarray
    psi_start: np.ndarray
    theta_start: np.ndarray
    samples: np.ndarray
    notes: list


def measure(rec, cyc, g):
    """Step 3: per-cycle wavelength, amplitudes and their exact counterparts.

    Parameters
    ----------
    rec : Record
    cyc : Cycles
    g : Wheelset or ProfileWheelset

    Returns
    -------
    Measurement

    Raises
    ------
    ValueError
        Amplitudes without a closed exact orbit for this geometry.
    """
    n = cyc.n
    lam = np.diff(cyc.up)
    yamp, pamp, tamp = np.empty(n), np.empty(n), np.full(n, math.nan)
    p0, t0 = np.empty(n), np.zeros(n)
    values = np.column_stack([rec.y, rec.psi] + ([rec.theta] if rec.theta is not None else []))
    for k in range(n):
        sl = slice(int(cyc.start[k]), int(cyc.stop[k]))
        ph = 2 * math.pi * (rec.s[sl] - cyc.up[k]) / lam[k]
        amp, at0 = _harmonic_amplitudes(ph, values[sl])
        yamp[k], pamp[k], p0[k] = amp[0], amp[1], at0[1]
        if rec.theta is not None:
            tamp[k], t0[k] = amp[2], at0[2]
    notes = []
    if _is_profile(g):
        lam_ex, psi_ex, th_ex = _profile_exact(g, yamp)
        return Measurement(
            wavelength=lam, wavelength_exact=lam_ex, wavelength_error=lam / lam_ex - 1.0,
            y_amplitude=yamp, psi_amplitude=pamp, theta_amplitude=tamp,
            psi_ratio_error=pamp / psi_ex - 1.0, theta_ratio_error=tamp / th_ex - 1.0,
            psi_start=p0, theta_start=t0, samples=cyc.stop - cyc.start, notes=notes)
    try:
        with warnings.catch_warnings(record=True) as wl:
            warnings.simplefilter("always")
            oi = g.orbit_info(y_max=yamp)
        for w_ in wl:
            notes.append(f"exact orbits: {w_.message}")
    except ValueError as exc:
        raise ValueError(f"the lateral amplitudes ({1e3 * yamp.min():.4g}..{1e3 * yamp.max():.4g}"
                         f" mm) have no closed exact orbit for this geometry: {exc}") from None
    lam_ex = np.asarray(oi.wavelength, float)
    return Measurement(
        wavelength=lam, wavelength_exact=lam_ex, wavelength_error=lam / lam_ex - 1.0,
        y_amplitude=yamp, psi_amplitude=pamp, theta_amplitude=tamp,
        psi_ratio_error=(pamp / yamp) / (np.asarray(oi.psi_max) / yamp) - 1.0,
        theta_ratio_error=(tamp / yamp) / (np.asarray(oi.theta_max) / yamp) - 1.0,
        psi_start=p0, theta_start=t0, samples=cyc.stop - cyc.start, notes=notes)


def _profile_exact(g, yamp):
    """The exact orbits of a profile wheelset at the cycles' amplitudes: wavelength,
    and the yaw and roll amplitudes as the record's are measured.

    Real profiles give far from sinusoidal cycles (the yaw rate jumps with the
    contact), so the exact orbit goes through the same 3-harmonic fit as the
    record: the orbit whose fitted lateral amplitude is the cycle's (one
    correction of the amplitude from a first orbit), and its fitted yaw and
    roll amplitudes.  Returns (wavelength, psi amplitude, theta amplitude),
    each scaled to the cycle's fitted lateral amplitude.
    """
    from ._profile_orbits import orbit_samples

    def fitted(amps):
        out = []
        for s, y, psi, roll, lam in orbit_samples(g, amps, 256):
            amp, _ = _harmonic_amplitudes(2 * math.pi * s / lam, np.column_stack([y, psi, roll]))
            out.append((lam, *amp))
        return np.array(out)

    try:
        first = fitted(yamp)
        a1 = yamp * yamp / first[:, 1]
        ex = fitted(a1)
    except ValueError as exc:
        raise ValueError(f"the lateral amplitudes ({1e3 * yamp.min():.4g}..{1e3 * yamp.max():.4g}"
                         f" mm) have no exact single-contact orbit for these profiles: {exc}") \
            from None
    scale = yamp / ex[:, 1]
    return ex[:, 0], ex[:, 2] * scale, ex[:, 3] * scale


def _auto_skip(m, tol):
    """Leading cycles (at most 2) whose wavelength or amplitude ratio stands out."""
    werr, prat, n = m.wavelength_error, m.psi_ratio_error, len(m.wavelength_error)
    skip = 0
    while skip < 2 and n - skip > 3:
        rest_w, rest_p = werr[skip + 1:], prat[skip + 1:]
        dw = abs(werr[skip] - np.median(rest_w))
        dp = abs(prat[skip] - np.median(rest_p))
        sw = 1.4826 * np.median(np.abs(rest_w - np.median(rest_w)))
        sp = 1.4826 * np.median(np.abs(rest_p - np.median(rest_p)))
        if dw > max(6 * sw, 0.25 * tol["wavelength"]) or dp > max(6 * sp, 0.25 * tol["amplitude"]):
            skip += 1
        else:
            break
    return skip


def growth_per_cycle(y_amplitude):
    """Amplitude growth per cycle and its standard error, from log amplitudes.

    Least-squares line through ``log(y_amplitude[k])`` against ``k``; the
    growth is ``exp(slope) - 1`` and its standard error ``exp(slope) se``
    (``se`` of the slope, from the residuals).

    Parameters
    ----------
    y_amplitude : array_like
        Amplitudes of consecutive cycles, at least 3.

    Returns
    -------
    growth, stderr : float

    Examples
    --------
    >>> from wheelset.mbs import growth_per_cycle
    >>> g, se = growth_per_cycle([1.0, 1.01, 1.0201, 1.030301])
    >>> round(g, 12), se < 1e-12
    (0.01, True)
    """
    la = np.log(np.asarray(y_amplitude, float))
    k = np.arange(len(la), dtype=float)
    kc = k - k.mean()
    slope = float(kc @ (la - la.mean()) / (kc @ kc))
    r = la - la.mean() - slope * kc
    dof = max(len(la) - 2, 1)
    se = math.sqrt(float(r @ r) / dof / float(kc @ kc))
    return math.expm1(slope), math.exp(slope) * se


def judge(rec, cyc, m, g, tol, skip_cycles="auto"):
    """Step 4: the verdict against the tolerances.

    Parameters
    ----------
    rec : Record
    cyc : Cycles
    m : Measurement
    g : Wheelset or ProfileWheelset
    tol : dict
        ``wavelength``, ``growth``, ``phase`` [deg], ``amplitude``.
    skip_cycles : int or "auto"

    Returns
    -------
    ComparisonResult

    Raises
    ------
    ValueError
        Fewer than 3 cycles left after the skipped ones.
    """
    notes = list(rec.notes) + list(m.notes)
    ncyc_all = cyc.n
    if skip_cycles == "auto":
        skip = _auto_skip(m, tol)
        if skip:
            notes.append(f"skipped {skip} start cycle(s) that differ from the rest (transient)")
    else:
        skip = int(skip_cycles)
    if ncyc_all - skip < 3:
        raise ValueError(f"only {ncyc_all - skip} full cycles of y to analyse "
                         f"({ncyc_all} found, {skip} skipped): need at least 3")
    sl = slice(skip, ncyc_all)
    kidx = np.arange(ncyc_all)[sl]
    growth, se = growth_per_cycle(m.y_amplitude[sl])
    drift, init = _phase_drift(rec, cyc, m, g, skip, notes)

    def crit(name, vals, tolv, unit, detail):
        vals = np.asarray(vals, float)
        if not np.any(np.isfinite(vals)):
            return Criterion(name, math.nan, tolv, unit, None, "not evaluated")
        i = int(np.nanargmax(np.abs(vals)))
        return Criterion(name, float(vals[i]), tolv, unit, bool(abs(vals[i]) <= tolv), detail)

    werr, prat, trat = m.wavelength_error, m.psi_ratio_error, m.theta_ratio_error
    criteria = [
        crit("wavelength error (worst cycle)", werr[sl], tol["wavelength"], "rel.",
             f"mean {np.mean(werr[sl]):+.3g}, data/exact(y_max of the cycle) - 1"),
        Criterion("amplitude growth per cycle", growth, tol["growth"], "rel./cycle",
                  bool(abs(growth) - 2 * se <= tol["growth"]),
                  f"standard error {se:.2g} (fit of log y amplitude; the exact motion is "
                  f"neutral); FAIL only beyond the tolerance by more than 2 s.e.",
                  uncertainty=se),
        crit("phase drift (largest)", drift, tol["phase"], "deg",
             "lag of the data behind the exact trajectory from the same state"),
        crit("yaw/lateral amplitude ratio", prat[sl], tol["amplitude"], "rel.",
             "psi_max/y_max vs the exact orbit with the same y_max"),
    ]
    if rec.theta is not None:
        criteria.append(crit("roll (theta)/lateral amplitude ratio", trat[sl], tol["amplitude"],
                             "rel.", "theta_max/y_max vs the exact orbit with the same y_max"))
    if abs(abs(growth) - tol["growth"]) <= 2 * se:
        notes.append(f"the growth {growth:+.3g} is within 2 standard errors ({2 * se:.2g}) of "
                     f"its tolerance {tol['growth']:g}: a longer record would decide")
    med_ratio = float(np.median(prat[sl])) + 1.0
    for f, what in ((180 / math.pi, "psi in degrees read as rad, or y in rad-scaled units"),
                    (math.pi / 180, "psi in rad read as degrees"),
                    (1e3, "psi in mrad read as rad, or y in m read as mm"),
                    (1e-3, "y in mm read as m, or psi in rad read as mrad")):
        if abs(med_ratio / f - 1) < 0.1:
            notes.append(f"the yaw/lateral amplitude ratio is {med_ratio:.4g} times the exact "
                         f"one: wrong units? ({what})")
            break
    passed = all(c.passed is not False for c in criteria)
    up = cyc.up
    cycles = {"cycle": kidx, "x_start": up[sl] + rec.x0,
              "t_start": np.interp(up[sl], rec.s, rec.t), "wavelength": m.wavelength[sl],
              "wavelength_exact": m.wavelength_exact[sl], "wavelength_error": werr[sl],
              "y_amplitude": m.y_amplitude[sl], "psi_amplitude": m.psi_amplitude[sl],
              "psi_ratio_error": prat[sl], "theta_amplitude": m.theta_amplitude[sl],
              "theta_ratio_error": trat[sl], "phase_drift_deg": drift,
              "samples": m.samples[sl]}
    return ComparisonResult(passed=passed, criteria=criteria, cycles=cycles,
                            growth_per_cycle=growth, growth_stderr=se,
                            wavelength_error=float(np.mean(werr[sl])), skipped_cycles=skip,
                            n_cycles=len(kidx), geometry=g, v=rec.v_mean, initial_state=init,
                            tolerances=tol, notes=notes, derailment=rec.derailment,
                            first_sample_skipped=rec.first_sample_skipped)


def _drift(ex, lam_e, xs):
    """Phase lag [deg] of the data's upward crossings ``xs`` behind the exact ones
    ``ex`` (wavelength ``lam_e``): the exact phase in cycles at each data
    crossing, extrapolated linearly beyond the exact crossings."""
    j = np.arange(len(ex), dtype=float)
    ph_e = np.interp(xs, ex, j)
    lo, hi = xs < ex[0], xs > ex[-1]
    ph_e[lo] = (xs[lo] - ex[0]) / lam_e
    ph_e[hi] = j[-1] + (xs[hi] - ex[-1]) / lam_e
    n0 = round(float(ph_e[0]))
    return 360.0 * (ph_e - n0 - np.arange(len(xs)))


def _phase_drift(rec, cyc, m, g, skip, notes):
    """Phase lag [deg] of each analysed cycle's start behind the exact trajectory."""
    s, y, psi, theta = rec.s, rec.y, rec.psi, rec.theta
    lam = m.wavelength
    if skip == 0:
        s0 = float(s[0])
        near = s - s0 < lam[0] / 40
        if int(near.sum()) >= 5:
            def at0(a):
                return float(np.polyval(np.polyfit(s[near] - s0, a[near], 2), 0.0))
            psi0, y0 = at0(psi), at0(y)
            th0 = at0(theta) if theta is not None else None
        else:
            psi0, y0 = float(psi[0]), float(y[0])
            th0 = float(theta[0]) if theta is not None else None
        how = "the file's first sample"
        if rec.first_sample_skipped:
            how = "the file's second sample (the first is inconsistent)"
        if th0 is None and _is_profile(g):
            th0 = math.nan      # the profile state is (y, psi): the roll is solved
        elif th0 is None:
            try:
                th0 = theta_from_y(g, psi0, y0)
                how += " (theta0 from y0 by inverting g.position)"
            except ValueError:
                th0 = 0.0
    else:
        s0 = float(cyc.up[skip])
        psi0, y0 = float(m.psi_start[skip]), 0.0
        th0 = float(m.theta_start[skip]) if theta is not None else 0.0
        how = f"the upward zero crossing of y starting cycle {skip} (y = 0, so theta0 = 0)" \
            if theta is None else f"the upward zero crossing of y starting cycle {skip}"
    init = {"x": s0 + rec.x0, "psi0": psi0, "theta0": th0, "from": how}
    if _is_profile(g):
        init["y0_data"] = y0
    n = cyc.n - skip
    drift = np.full(n, math.nan)
    if _is_profile(g):
        return _profile_phase_drift(rec, cyc, m, g, skip, notes, s0, init)
    try:
        span = float(s[-1] - s0) + 2 * float(np.max(lam))
        tr = g.simulate(psi0, th0, (0.0, span), 1.0, rtol=1e-10, atol=1e-13,
                        events={"name": "y", "value": 0.0, "direction": 1},
                        t_eval=np.array([0.0, span]), max_steps=2_000_000)
        ex = np.asarray(tr.t_events[0], float) + s0
        if len(ex) >= 2:
            drift = _drift(ex, float(np.mean(np.diff(ex))), cyc.up[skip:skip + n])
        else:
            notes.append(f"phase drift not evaluated: the exact trajectory from the start state "
                         f"did not oscillate ({tr.message})")
    except ValueError as exc:
        notes.append(f"phase drift not evaluated: {exc}")
    init["y0"] = float(g.position(psi0, th0)[0]) if abs(psi0) < g.psi_singular else math.nan
    return drift, init


def _exact_up_crossings(g, y0, psi0, span):
    """Upward zero crossings of y on the exact profile motion from (y0, psi0), in
    [0, span] of track: the motion is periodic (reversible, closed orbit), so one
    crossing located by Brent's method and the wavelength give them all."""
    from ._profile_orbits import bracketed_root
    tr = g.simulate(y0, psi0, 1.0, np.array([0.0]))
    lam = float(tr.wavelength)
    s = np.linspace(0.0, lam, 257)
    y = g.simulate(y0, psi0, 1.0, s).y
    up = np.flatnonzero((y[:-1] < 0) & (y[1:] >= 0))
    if up.size == 0:
        return np.empty(0), lam
    k = int(up[0])

    def yat(x):
        return float(g.simulate(y0, psi0, 1.0, np.array([x])).y[0])
    sc = bracketed_root(yat, s[k], s[k + 1], y[k], y[k + 1], xtol=1e-12 * lam)
    return sc + lam * np.arange(int(span // lam) + 2), lam


def _profile_phase_drift(rec, cyc, m, g, skip, notes, s0, init):
    """:func:`_phase_drift` for a profile wheelset: the exact motion from the same
    (y, psi), whose roll the contact fixes."""
    n = cyc.n - skip
    drift = np.full(n, math.nan)
    y0 = init.pop("y0_data")
    init["theta0"] = None
    init["from"] = init["from"].replace(" (y = 0, so theta0 = 0)", " (y = 0)")
    try:
        span = float(rec.s[-1] - s0) + 2 * float(np.max(m.wavelength))
        ex, lam_e = _exact_up_crossings(g, y0, init["psi0"], span)
        if ex.size >= 2:
            drift = _drift(ex + s0, lam_e, cyc.up[skip:skip + n])
        else:
            notes.append("phase drift not evaluated: the exact motion from the start state does "
                         "not cross y = 0")
    except ValueError as exc:
        notes.append(f"phase drift not evaluated: {exc}")
    init["y0"] = float(y0)
    return drift, init


def compare(data_or_path, geometry, v=None, *, tol_wavelength=None, tol_growth=None,
            tol_phase=None, tol_amplitude=None, skip_cycles="auto", units=None,
            max_bytes=MAX_BYTES):
    """Compare a time history from another code with the exact solution.

    The four steps, each callable on its own: :func:`read_table`,
    :func:`prepare` (clean), :func:`segment` (cycles), :func:`measure`
    (per-cycle quantities against the exact orbits) and :func:`judge`.

    Parameters
    ----------
    data_or_path : path, dict, Table or Trajectory
        Columns ``t`` [s], ``y`` [m], ``psi`` [rad], optionally ``x`` [m]
        (preferred for wavelengths: copes with a varying speed) and
        ``theta`` [rad]; see :func:`read_table` for files and units.
        Samples may be unevenly spaced and noisy.
    geometry : Wheelset or ProfileWheelset
        The wheelset the other code simulated: a bicone, or real profiles
        (:meth:`Wheelset.from_profiles`).  For profiles the exact orbit of
        each cycle is the one through ``(y_eq + A, 0)``, ``A`` the cycle's
        half peak-to-peak lateral amplitude and ``y_eq`` the equilibrium
        (0 for a symmetric pair), its yaw and roll amplitudes half their
        peak-to-peak, and the phase reference the exact motion from the
        record's ``(y, psi)`` (the roll is solved by the contact).
    v : float, optional
        Forward speed [m/s]; needed only if there is no ``x`` column
        (then ``x = v t``).
    tol_wavelength : float, optional
        Largest relative wavelength error of any cycle (default 0.01).
    tol_growth : float, optional
        Largest amplitude growth or decay per cycle (default 0.002); a
        growth fails only if it exceeds this by more than two standard
        errors.
    tol_phase : float, optional
        Largest phase drift against the exact trajectory [deg] (default 10).
    tol_amplitude : float, optional
        Largest relative error of the yaw/lateral (and roll/lateral)
        amplitude ratio (default 0.02).
    skip_cycles : int or "auto"
        Cycles to ignore at the start (a start transient); "auto" drops up
        to two leading cycles whose wavelength or amplitude ratio stands out
        from the rest.
    units : str or dict, optional
        Units of the columns, e.g. ``"y=mm, psi=deg"`` (overrides the file).
    max_bytes : int, optional
        Largest file read (default :data:`MAX_BYTES`, 1 GiB).

    Returns
    -------
    ComparisonResult

    Raises
    ------
    ValueError
        Bad input: missing columns, too few cycles or samples, implausible
        units, amplitudes without a closed exact orbit, ...
    TypeError
        ``geometry`` is not a Wheelset or a ProfileWheelset.

    Examples
    --------
    >>> import numpy as np, wheelset
    >>> g = wheelset.standard_gauge(0.2)
    >>> oi = g.orbit_info(y_max=0.003)
    >>> t = np.linspace(0, 6 * float(g.period(30.0, y_max=0.003)), 1200)
    >>> tr = g.simulate(0.0, float(oi.theta_max), (t[0], t[-1]), 30.0, t_eval=t)
    >>> wheelset.compare(tr, g, v=30.0).passed
    True
    """
    from . import Wheelset
    if not (isinstance(geometry, Wheelset) or _is_profile(geometry)):
        raise TypeError("geometry must be a wheelset.Wheelset or a ProfileWheelset "
                        "(Wheelset.from_profiles)")
    g = geometry
    tol = dict(DEFAULT_TOLERANCES)
    for k, val in (("wavelength", tol_wavelength), ("growth", tol_growth), ("phase", tol_phase),
                   ("amplitude", tol_amplitude)):
        if val is not None:
            tol[k] = _check_tol(k, val)
    if not (skip_cycles == "auto" or (isinstance(skip_cycles, (int, np.integer))
                                      and not isinstance(skip_cycles, bool) and skip_cycles >= 0)):
        raise ValueError(f"skip_cycles must be 'auto' or an integer >= 0, got {skip_cycles!r}")
    table = read_table(data_or_path, units=units, max_bytes=max_bytes)
    src = table.source if not isinstance(data_or_path, (str, os.PathLike)) \
        else os.path.basename(os.fspath(data_or_path))
    rec = prepare(table, g, v)
    try:
        cyc = segment(rec)
    except ValueError as exc:
        if rec.derailment is None:
            raise
        raise ValueError(f"{exc}; the record leaves the model's range at t = "
                         f"{rec.derailment['t']:.6g} s ({rec.derailment['reason']}) before "
                         f"that: wrong units, or a run that derails at once?") from None
    m = measure(rec, cyc, g)
    res = judge(rec, cyc, m, g, tol, skip_cycles)
    res.source = src
    return res
