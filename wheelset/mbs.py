"""Checking a multibody (MBS) result against the exact kinematic oscillation.

:func:`compare` reads a time history another code produced (``t``, ``y``,
``psi``, optionally ``x`` and ``theta``) and judges it cycle by cycle against
the exact solution for the same geometry:

- **wavelength** per cycle (from interpolated upward zero crossings of ``y``,
  found with hysteresis so noise cannot create false crossings; measured in
  ``x`` where the file has it, else ``v t``), against the exact nonlinear
  wavelength ``g.wavelength(y_max=A)`` at *that cycle's* lateral amplitude
  ``A``, so a code whose amplitude drifts is still judged fairly;
- **amplitude growth/decay** per cycle (slope of log amplitude against the
  cycle index): the exact motion is neutrally stable, so any growth or decay
  belongs to the other code;
- **phase drift** against the exact trajectory started from the same state
  (the file's first sample, or the first analysed zero crossing when start
  cycles are skipped);
- **yaw/lateral (and pitch/lateral) amplitude ratio** per cycle against the
  exact closed orbit with the same lateral amplitude.

:func:`reference_trajectory` and :func:`write_table` produce exact reference
files (``python -m wheelset reference``); :func:`read_table` reads CSV, NPZ
and JSON files with units (``# units: y=mm, psi=deg`` or column names like
``y[mm]``).
"""
import json
import math
import os
import re
import warnings
from dataclasses import dataclass, field

import numpy as np

__all__ = ["compare", "ComparisonResult", "Criterion", "Table", "read_table", "write_table",
           "reference_trajectory", "geometry_from_metadata", "theta_from_y", "DEFAULT_TOLERANCES"]

#: default tolerances: relative wavelength error per cycle, amplitude growth per cycle,
#: phase drift over the record [deg], relative error of the amplitude ratios
DEFAULT_TOLERANCES = {"wavelength": 0.01, "growth": 0.002, "phase": 10.0, "amplitude": 0.02}

COLUMNS = ("t", "x", "y", "z", "psi", "theta", "phi")
_ALIASES = {"t": "t", "time": "t", "x": "x", "s": "x", "distance": "x", "y": "y",
            "lateral": "y", "z": "z", "vertical": "z", "psi": "psi", "yaw": "psi",
            "theta": "theta", "pitch": "theta", "phi": "phi", "spin": "phi"}
_KIND = {"t": "time", "x": "length", "y": "length", "z": "length", "psi": "angle",
         "theta": "angle", "phi": "angle"}
_UNITS = {
    "length": {"m": 1.0, "mm": 1e-3, "cm": 1e-2, "um": 1e-6, "µm": 1e-6, "km": 1e3},
    "angle": {"rad": 1.0, "mrad": 1e-3, "urad": 1e-6, "µrad": 1e-6, "deg": math.pi / 180,
              "degree": math.pi / 180, "degrees": math.pi / 180},
    "time": {"s": 1.0, "ms": 1e-3, "min": 60.0},
}
SI_UNITS = {"t": "s", "x": "m", "y": "m", "z": "m", "psi": "rad", "theta": "rad", "phi": "rad"}


# ------------------------------------------------------------------ tables
@dataclass
class Table:
    """Columns in SI units (``t`` [s], ``x, y, z`` [m], ``psi, theta, phi`` [rad]) and metadata."""
    columns: dict
    metadata: dict = field(default_factory=dict)
    source: str = "<data>"

    def __contains__(self, name):
        return name in self.columns

    def __getitem__(self, name):
        return self.columns[name]


def _parse_units(spec, where):
    """``'y=mm, psi=deg'`` or a dict -> {column: unit}."""
    if spec is None:
        return {}
    if isinstance(spec, dict):
        items = spec.items()
    else:
        spec = str(spec).strip()
        if spec.startswith("{"):
            try:
                return _parse_units(json.loads(spec), where)
            except json.JSONDecodeError:
                raise ValueError(f"{where}: malformed units {spec!r}") from None
        items = []
        for tok in re.split(r"[,;\s]+", spec):
            if not tok or tok.lower() == "si":
                continue
            if "=" not in tok and ":" not in tok:
                raise ValueError(f"{where}: units must look like 'y=mm, psi=deg', got {tok!r}")
            k, u = re.split(r"[=:]", tok, maxsplit=1)
            items.append((k, u))
    out = {}
    for k, u in items:
        name = _ALIASES.get(str(k).strip().lower())
        if name is None:
            continue   # units of columns we do not use
        out[name] = str(u).strip()
    return out


def _factor(name, unit, where):
    kind = _KIND[name]
    u = unit.strip().lower().replace("radians", "rad").replace("metres", "m").replace("meters", "m")
    if u not in _UNITS[kind]:
        raise ValueError(f"{where}: unknown unit {unit!r} for {name} (a {kind}; use one of "
                         f"{', '.join(_UNITS[kind])})")
    return _UNITS[kind][u]


def _split_name(raw):
    """``'y[mm]'``, ``'y (mm)'``, ``'y/mm'`` or ``'y'`` -> (canonical name or None, unit or None)."""
    s = raw.strip().strip('"').strip("'")
    m = re.fullmatch(r"\s*([A-Za-z_]+)\s*(?:\[([^\]]*)\]|\(([^)]*)\)|/\s*(\S+))?\s*", s)
    if not m:
        return None, None
    unit = m.group(2) or m.group(3) or m.group(4)
    return _ALIASES.get(m.group(1).lower()), unit


def _to_table(cols, metadata, units_override, source):
    """Raw columns {header name: array} -> SI Table (units from names, metadata, override)."""
    meta_units = _parse_units(metadata.get("units"), f"{source}: '# units:' line")
    over = _parse_units(units_override, "units option")
    out = {}
    for raw, arr in cols.items():
        name, unit = _split_name(str(raw))
        if name is None:
            continue
        if name in out:
            raise ValueError(f"{source}: column {name!r} appears twice")
        unit = over.get(name) or unit or meta_units.get(name) or SI_UNITS[name]
        a = np.asarray(arr, dtype=float).ravel() * _factor(name, unit, source)
        out[name] = a
    missing = [c for c in ("t", "y", "psi") if c not in out]
    if missing:
        raise ValueError(f"{source}: missing column(s) {', '.join(missing)} (found "
                         f"{', '.join(map(str, cols)) or 'none'}; need t, y, psi and "
                         f"optionally x, theta)")
    n = {len(a) for a in out.values()}
    if len(n) != 1:
        raise ValueError(f"{source}: columns have different lengths {sorted(n)}")
    return Table(out, dict(metadata), source)


def _meta_value(v):
    v = v.strip()
    try:
        return json.loads(v)
    except (json.JSONDecodeError, ValueError):
        return v


def _read_csv(path):
    meta, header, rows = {}, None, []
    with open(path, "r", encoding="utf-8-sig") as f:
        lines = f.read().splitlines()
    delim = None
    for lineno, line in enumerate(lines, 1):
        s = line.strip()
        if not s:
            continue
        if s.startswith("#"):
            body = s.lstrip("#").strip()
            if ":" in body:
                k, v = body.split(":", 1)
                meta[k.strip().lower()] = _meta_value(v)
            continue
        if header is None:
            delim = "," if "," in s else ";" if ";" in s else "\t" if "\t" in s else None
            header = [h.strip() for h in (s.split(delim) if delim else s.split())]
            continue
        parts = s.split(delim) if delim else s.split()
        if len(parts) != len(header):
            raise ValueError(f"line {lineno}: {len(parts)} fields, but the header has "
                             f"{len(header)}")
        try:
            rows.append([float(p) if p.strip() else math.nan for p in parts])
        except ValueError:
            bad = next(p for p in parts if not _isfloat(p))
            raise ValueError(f"line {lineno}: {bad.strip()!r} is not a number") from None
    if header is None:
        raise ValueError("no header line (expected e.g. 't,y,psi')")
    if not rows:
        raise ValueError("no data rows after the header")
    arr = np.array(rows, dtype=float)
    return {h: arr[:, i] for i, h in enumerate(header)}, meta


def _isfloat(p):
    try:
        float(p)
        return True
    except ValueError:
        return not p.strip()


def read_table(source, units=None):
    """Read a time history: a path (.csv/.txt, .npz, .json), a dict of arrays, a
    :class:`wheelset.Trajectory` or a :class:`Table`; returns a :class:`Table` in SI units.

    Units: per column name (``y[mm]``, ``psi (deg)``), a ``# units: y=mm, psi=deg``
    metadata line (CSV) / ``units`` metadata entry, or ``units=`` here (wins).
    Lengths: m, mm, cm, um; angles: rad, mrad, deg; time: s, ms.
    """
    if isinstance(source, Table):
        if units is None:
            return source
        source = source.columns
    if hasattr(source, "t") and hasattr(source, "psi") and hasattr(source, "y") \
            and not isinstance(source, dict):
        cols = {k: getattr(source, k) for k in COLUMNS if getattr(source, k, None) is not None}
        return _to_table(cols, {}, units, "trajectory")
    if isinstance(source, dict):
        meta = source.get("metadata", {}) if isinstance(source.get("metadata"), dict) else {}
        cols = {k: v for k, v in source.items() if k != "metadata"}
        return _to_table(cols, meta, units, "data")
    path = os.fspath(source)
    if not os.path.exists(path):
        raise ValueError(f"no such file: {path}")
    if os.path.isdir(path):
        raise ValueError(f"{path} is a directory, not a data file")
    ext = os.path.splitext(path)[1].lower()
    try:
        if ext == ".npz":
            with np.load(path, allow_pickle=False) as z:
                meta = {}
                if "metadata" in z.files:
                    meta = json.loads(str(z["metadata"]))
                cols = {k: z[k] for k in z.files if k != "metadata"}
        elif ext == ".json":
            with open(path, encoding="utf-8") as f:
                obj = json.load(f)
            if not isinstance(obj, dict):
                raise ValueError("expected a JSON object with columns")
            meta = obj.get("metadata", {}) or {}
            cols = obj.get("columns", obj.get("data", {k: v for k, v in obj.items()
                                                       if k != "metadata"}))
            if not isinstance(cols, dict):
                raise ValueError("'columns' must be an object {name: [values]}")
        else:
            cols, meta = _read_csv(path)
    except (ValueError, KeyError, OSError, json.JSONDecodeError) as exc:
        msg = getattr(exc, "strerror", None) or str(exc)
        raise ValueError(f"malformed {ext.lstrip('.') or 'text'} file: {msg}") from None
    except Exception as exc:   # e.g. a corrupt zip
        raise ValueError(f"cannot read the file: {exc}") from None
    try:
        return _to_table(cols, meta, units, os.path.basename(path))
    except (TypeError, ValueError) as exc:
        raise ValueError(str(exc)) from None


def write_table(path, data, metadata, fmt=None):
    """Write columns ``data`` with ``metadata`` as CSV (``# key: value`` lines, header),
    NPZ (arrays + a JSON ``metadata`` entry) or JSON (``{"metadata", "columns"}``)."""
    fmt = (fmt or os.path.splitext(path)[1].lstrip(".")).lower()
    names = list(data)
    if fmt == "csv":
        with open(path, "w", encoding="utf-8") as f:
            for k, v in metadata.items():
                f.write(f"# {k}: {v if isinstance(v, str) else json.dumps(v)}\n")
            f.write(",".join(names) + "\n")
            M = np.column_stack([np.asarray(data[n], float) for n in names])
            np.savetxt(f, M, delimiter=",", fmt="%.17g")
    elif fmt == "npz":
        with open(path, "wb") as f:
            np.savez(f, metadata=json.dumps(metadata), **{n: np.asarray(data[n]) for n in names})
    elif fmt == "json":
        with open(path, "w", encoding="utf-8") as f:
            json.dump({"metadata": metadata,
                       "columns": {n: np.asarray(data[n], float).tolist() for n in names}}, f)
    else:
        raise ValueError(f"unknown format {fmt!r} (csv, npz or json)")


def geometry_from_metadata(meta):
    """The :class:`wheelset.Wheelset` of a reference file's ``geometry`` metadata, or None."""
    from . import Wheelset
    geo = meta.get("geometry") if isinstance(meta, dict) else None
    if not isinstance(geo, dict):
        return None
    try:
        return Wheelset(geo["alpha"], geo["d0"], geo["R0"], geo["r"])
    except (KeyError, TypeError, ValueError):
        return None


# ------------------------------------------------------------------ exact
def theta_from_y(g, psi, y):
    """The pitch ``theta`` with ``g.position(psi, theta)[0] == y`` (Newton from the linear guess)."""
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
        raise ValueError(f"no pitch angle gives y = {y:g} m at psi = {psi:g} rad")
    return th


def reference_trajectory(g, v=30.0, *, psi0=None, theta0=None, y0=None, y_max=3e-3,
                         periods=None, duration=None, samples=None, rtol=1e-11, atol=1e-14):
    """An exact reference trajectory and its metadata: ``(columns dict, metadata dict)``.

    Initial state: ``psi0``/``theta0`` if given; ``y0`` sets ``theta0`` from
    ``psi0`` (default 0) by inverting ``g.position``; with neither, the
    lateral extremum of the orbit with amplitude ``y_max`` (``psi0 = 0``).
    Length ``periods`` (default 10) or ``duration`` [s]; ``samples`` equally
    spaced samples (default 200 per period).
    """
    from . import __version__
    from ._errors import real_scalar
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
    if duration is None:
        duration = (10.0 if periods is None else float(periods)) * T
    n = int(samples) if samples is not None else max(10, int(round(200 * duration / T)) + 1)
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


# ----------------------------------------------------------------- result
@dataclass
class Criterion:
    """One line of the verdict: ``passed`` is ``|value| <= tolerance`` (None: not evaluated)."""
    name: str
    value: float
    tolerance: float
    unit: str
    passed: object
    detail: str = ""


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
    initial_state : dict
        The state the exact comparison trajectory started from.
    notes : list of str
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

    def criterion(self, name):
        """The :class:`Criterion` whose name starts with ``name``."""
        for c in self.criteria:
            if c.name.startswith(name):
                return c
        raise KeyError(name)

    def summary(self):
        """The verdict table as text."""
        g = self.geometry
        lines = [f"wheelset compare: {self.source} against the exact solution",
                 f"  geometry h={g.h:.6g} (alpha={g.alpha:.6g} rad), d0={g.d0:g} m, R0={g.R0:g} m, "
                 f"r={g.r:g} m; mean speed {self.v:.6g} m/s",
                 f"  {self.n_cycles} cycles analysed ({self.skipped_cycles} skipped at the start); "
                 f"lateral amplitude {1e3 * np.min(self.cycles['y_amplitude']):.4g}.."
                 f"{1e3 * np.max(self.cycles['y_amplitude']):.4g} mm; exact wavelength "
                 f"{np.mean(self.cycles['wavelength_exact']):.6g} m", ""]
        w = max(len(c.name) for c in self.criteria)
        lines.append(f"  {'criterion':<{w}}  {'value':>12}  {'tolerance':>10}  unit       verdict")
        for c in self.criteria:
            verdict = "PASS" if c.passed else ("n/a" if c.passed is None else "FAIL")
            val = "n/a" if c.value is None or not np.isfinite(c.value) else f"{c.value:+.4g}"
            lines.append(f"  {c.name:<{w}}  {val:>12}  {c.tolerance:>10.4g}  {c.unit:<9}  "
                         f"{verdict}   {c.detail}")
        lines += [""] + [f"  note: {n}" for n in self.notes]
        lines.append(f"  verdict: {'PASS' if self.passed else 'FAIL'}")
        return "\n".join(lines)

    __str__ = summary

    def to_dict(self):
        """A JSON-serialisable dict."""
        g = self.geometry
        return {"passed": bool(self.passed), "source": self.source,
                "criteria": [{"name": c.name, "value": _num(c.value), "tolerance": c.tolerance,
                              "unit": c.unit, "passed": c.passed, "detail": c.detail}
                             for c in self.criteria],
                "cycles": {k: [_num(x) for x in np.asarray(v, float)]
                           for k, v in self.cycles.items()},
                "growth_per_cycle": _num(self.growth_per_cycle),
                "growth_stderr": _num(self.growth_stderr),
                "wavelength_error": _num(self.wavelength_error),
                "skipped_cycles": self.skipped_cycles, "n_cycles": self.n_cycles,
                "geometry": {"alpha": g.alpha, "d0": g.d0, "R0": g.R0, "r": g.r},
                "v": self.v, "initial_state": self.initial_state,
                "tolerances": self.tolerances, "notes": self.notes}


def _num(x):
    x = float(x) if x is not None else math.nan
    return x if math.isfinite(x) else None


# ----------------------------------------------------------------- analysis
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


def _harmonic_amplitude(phase, values):
    """Half peak-to-peak of a 3-harmonic least-squares fit over one cycle; and the fit at phase 0."""
    cols = [np.ones_like(phase)]
    for k in (1, 2, 3):
        cols += [np.cos(k * phase), np.sin(k * phase)]
    A = np.column_stack(cols)
    coef, *_ = np.linalg.lstsq(A, values, rcond=None)
    u = np.linspace(0, 2 * math.pi, 512, endpoint=False)
    B = np.column_stack([np.ones_like(u)] + [f(k * u) for k in (1, 2, 3) for f in (np.cos, np.sin)])
    fit = B @ coef
    return 0.5 * (fit.max() - fit.min()), float(B[0] @ coef)


def _check_tol(name, value):
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"tol_{name} must be a number, got {value!r}") from None
    if not (math.isfinite(v) and v > 0):
        raise ValueError(f"tol_{name} must be a finite number > 0, got {value!r}")
    return v


def compare(data_or_path, geometry, v=None, *, tol_wavelength=None, tol_growth=None,
            tol_phase=None, tol_amplitude=None, skip_cycles="auto", units=None):
    """Compare a time history from another code with the exact solution.

    Parameters
    ----------
    data_or_path : path, dict, Table or Trajectory
        Columns ``t`` [s], ``y`` [m], ``psi`` [rad], optionally ``x`` [m]
        (preferred for wavelengths: copes with a varying speed) and
        ``theta`` [rad]; see :func:`read_table` for files and units.
        Samples may be unevenly spaced and noisy.
    geometry : Wheelset
        The wheelset the other code simulated.
    v : float, optional
        Forward speed [m/s]; needed only if there is no ``x`` column
        (then ``x = v t``).
    tol_wavelength : float
        Largest relative wavelength error of any cycle (default 0.01).
    tol_growth : float
        Largest amplitude growth or decay per cycle (default 0.002).
    tol_phase : float
        Largest phase drift against the exact trajectory [deg] (default 10).
    tol_amplitude : float
        Largest relative error of the yaw/lateral (and pitch/lateral)
        amplitude ratio (default 0.02).
    skip_cycles : int or "auto"
        Cycles to ignore at the start (a start transient); "auto" drops up
        to two leading cycles whose wavelength or amplitude ratio stands out
        from the rest.
    units : str or dict, optional
        Units of the columns, e.g. ``"y=mm, psi=deg"`` (overrides the file).

    Returns
    -------
    ComparisonResult

    Raises
    ------
    ValueError
        Bad input: missing columns, too few cycles or samples, implausible
        units, amplitudes without a closed exact orbit, ...
    """
    from . import Wheelset
    if not isinstance(geometry, Wheelset):
        raise TypeError("geometry must be a wheelset.Wheelset")
    g = geometry
    tol = dict(DEFAULT_TOLERANCES)
    for k, val in (("wavelength", tol_wavelength), ("growth", tol_growth), ("phase", tol_phase),
                   ("amplitude", tol_amplitude)):
        if val is not None:
            tol[k] = _check_tol(k, val)
    if not (skip_cycles == "auto" or (isinstance(skip_cycles, (int, np.integer))
                                      and not isinstance(skip_cycles, bool) and skip_cycles >= 0)):
        raise ValueError(f"skip_cycles must be 'auto' or an integer >= 0, got {skip_cycles!r}")
    table = read_table(data_or_path, units=units)
    src = table.source if not isinstance(data_or_path, (str, os.PathLike)) \
        else os.path.basename(os.fspath(data_or_path))
    notes = []

    # ---- clean the samples
    cols = {k: np.asarray(a, float) for k, a in table.columns.items()}
    need = ["t", "y", "psi"] + [c for c in ("x", "theta") if c in cols]
    ok = np.all([np.isfinite(cols[c]) for c in need], axis=0)
    if ok.sum() < len(ok):
        notes.append(f"{len(ok) - int(ok.sum())} rows with missing or non-finite values dropped")
    order = np.argsort(cols["t"][ok], kind="stable")
    cols = {k: cols[k][ok][order] for k in need}
    t = cols["t"]
    keep = np.r_[True, np.diff(t) > 0]
    if not keep.all():
        notes.append(f"{int((~keep).sum())} samples with repeated times dropped")
    cols = {k: a[keep] for k, a in cols.items()}
    t, y, psi = cols["t"], cols["y"], cols["psi"]
    theta = cols.get("theta")
    if len(t) < 30:
        raise ValueError(f"only {len(t)} valid samples; need at least 30")

    # ---- plausibility of the units
    ymax = float(np.max(np.abs(y)))
    if ymax == 0:
        raise ValueError("y is identically zero: no oscillation to compare")
    if ymax > 0.5 * g.d0:
        raise ValueError(f"lateral displacement up to |y| = {ymax:.4g} m is implausible for "
                         f"this wheelset (semi-gauge d0 = {g.d0:g} m): wrong units? state them "
                         f"as y[mm] or '# units: y=mm'")
    pmax = float(np.max(np.abs(psi)))
    if pmax >= g.psi_singular:
        raise ValueError(f"yaw up to |psi| = {pmax:.4g} rad is beyond the model's singular "
                         f"lines ({g.psi_singular:.4g} rad): wrong units? (psi[deg])")
    if theta is not None and float(np.max(np.abs(theta))) > 0.5 * math.pi:
        raise ValueError(f"pitch up to |theta| = {float(np.max(np.abs(theta))):.4g} rad is "
                         f"implausible: wrong units? (theta[deg])")

    # ---- the track coordinate s
    if "x" in cols:
        s = cols["x"] - cols["x"][0]
        if not np.all(np.diff(s) > 0):
            if np.all(np.diff(s) < 0):
                s = -s
            else:
                raise ValueError("x must increase (or decrease) monotonically with t")
        v_mean = float(abs(cols["x"][-1] - cols["x"][0]) / (t[-1] - t[0]))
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

    # ---- zero crossings with hysteresis
    dy = np.diff(y)
    sigma = 1.4826 * float(np.median(np.abs(dy - np.median(dy)))) / math.sqrt(2)
    A = float(np.percentile(np.abs(y), 99))
    band = min(max(4 * sigma, 0.03 * A), 0.3 * A)
    up = _crossings(s, y, band, +1)
    if len(up) < 2:
        raise ValueError(f"found {len(up)} upward zero crossings of y: need a record of at "
                         f"least 3 full cycles")
    ncyc_all = len(up) - 1

    # ---- per-cycle quantities
    lam = np.diff(up)
    yamp, pamp, tamp, p_at0, t_at0, nsamp = [], [], [], [], [], []
    for k in range(ncyc_all):
        m = (s >= up[k]) & (s < up[k + 1])
        nsamp.append(int(m.sum()))
        if m.sum() < 12:
            raise ValueError(f"cycle {k} has only {int(m.sum())} samples; need at least 12 per "
                             f"cycle")
        ph = 2 * math.pi * (s[m] - up[k]) / lam[k]
        ya, _ = _harmonic_amplitude(ph, y[m])
        pa, p0 = _harmonic_amplitude(ph, psi[m])
        yamp.append(ya)
        pamp.append(pa)
        p_at0.append(p0)
        if theta is not None:
            ta, t0_ = _harmonic_amplitude(ph, theta[m])
            tamp.append(ta)
            t_at0.append(t0_)
        else:
            tamp.append(math.nan)
            t_at0.append(0.0)
    yamp, pamp, tamp = np.array(yamp), np.array(pamp), np.array(tamp)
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
    werr = lam / lam_ex - 1.0
    prat = (pamp / yamp) / (np.asarray(oi.psi_max) / yamp) - 1.0
    trat = (tamp / yamp) / (np.asarray(oi.theta_max) / yamp) - 1.0

    # ---- skip a start transient
    if skip_cycles == "auto":
        skip = 0
        while skip < 2 and ncyc_all - skip > 3:
            rest_w, rest_p = werr[skip + 1:], prat[skip + 1:]
            dw = abs(werr[skip] - np.median(rest_w))
            dp = abs(prat[skip] - np.median(rest_p))
            sw = 1.4826 * np.median(np.abs(rest_w - np.median(rest_w)))
            sp = 1.4826 * np.median(np.abs(rest_p - np.median(rest_p)))
            if dw > max(6 * sw, 0.25 * tol["wavelength"]) or dp > max(6 * sp, 0.25 * tol["amplitude"]):
                skip += 1
            else:
                break
        if skip:
            notes.append(f"skipped {skip} start cycle(s) that differ from the rest (transient)")
    else:
        skip = int(skip_cycles)
    if ncyc_all - skip < 3:
        raise ValueError(f"only {ncyc_all - skip} full cycles of y to analyse "
                         f"({ncyc_all} found, {skip} skipped): need at least 3")
    sl = slice(skip, ncyc_all)
    kidx = np.arange(ncyc_all)[sl]
    up_k = up[skip:]

    # ---- growth per cycle
    la = np.log(yamp[sl])
    X = np.column_stack([np.ones(len(kidx)), kidx - kidx.mean()])
    coef, res, *_ = np.linalg.lstsq(X, la, rcond=None)
    r = la - X @ coef
    dof = max(len(la) - 2, 1)
    se = math.sqrt(float(r @ r) / dof / float(np.sum((kidx - kidx.mean()) ** 2)))
    growth = math.expm1(coef[1])

    # ---- phase drift against the exact trajectory from the same state
    if skip == 0:
        s0 = float(s[0])
        lam0 = float(lam[0])
        near = s - s0 < lam0 / 40
        nn = int(near.sum())
        if nn >= 5:
            psi0 = float(np.polyval(np.polyfit(s[near] - s0, psi[near], 2), 0.0))
            y0 = float(np.polyval(np.polyfit(s[near] - s0, y[near], 2), 0.0))
            th0 = float(np.polyval(np.polyfit(s[near] - s0, theta[near], 2), 0.0)) \
                if theta is not None else None
        else:
            psi0, y0 = float(psi[0]), float(y[0])
            th0 = float(theta[0]) if theta is not None else None
        how = "the file's first sample"
        if th0 is None:
            try:
                th0 = theta_from_y(g, psi0, y0)
                how += " (theta0 from y0 by inverting g.position)"
            except ValueError:
                th0 = 0.0
    else:
        s0 = float(up_k[0])
        psi0 = float(p_at0[skip])
        th0 = float(t_at0[skip]) if theta is not None else 0.0
        how = f"the upward zero crossing of y starting cycle {skip} (y = 0, so theta0 = 0)" \
            if theta is None else f"the upward zero crossing of y starting cycle {skip}"
    init = {"x": s0 + (cols["x"][0] if "x" in cols else 0.0), "psi0": psi0, "theta0": th0,
            "from": how}
    drift = np.full(len(kidx), math.nan)
    try:
        span = float(s[-1] - s0) + 2 * float(np.max(lam))
        tr = g.simulate(psi0, th0, (0.0, span), 1.0, rtol=1e-10, atol=1e-13,
                        events={"name": "y", "value": 0.0, "direction": 1},
                        t_eval=np.array([0.0, span]), max_steps=2_000_000)
        ex = np.asarray(tr.t_events[0], float) + s0
        if len(ex) >= 2:
            j = np.arange(len(ex), dtype=float)
            lam_e = float(np.mean(np.diff(ex)))
            # exact phase (in cycles) at the data crossings, extrapolated linearly
            xs = up_k[:len(kidx)]
            ph_e = np.interp(xs, ex, j)
            lo, hi = xs < ex[0], xs > ex[-1]
            ph_e[lo] = (xs[lo] - ex[0]) / lam_e
            ph_e[hi] = j[-1] + (xs[hi] - ex[-1]) / lam_e
            n0 = round(float(ph_e[0]))
            drift = 360.0 * (ph_e - n0 - np.arange(len(xs)))
        else:
            notes.append(f"phase drift not evaluated: the exact trajectory from the start state "
                         f"did not oscillate ({tr.message})")
    except ValueError as exc:
        notes.append(f"phase drift not evaluated: {exc}")
    init["y0"] = float(g.position(psi0, th0)[0]) if abs(psi0) < g.psi_singular else math.nan

    # ---- verdict
    def crit(name, vals, tolv, unit, detail):
        vals = np.asarray(vals, float)
        if not np.any(np.isfinite(vals)):
            return Criterion(name, math.nan, tolv, unit, None, "not evaluated")
        i = int(np.nanargmax(np.abs(vals)))
        return Criterion(name, float(vals[i]), tolv, unit, bool(abs(vals[i]) <= tolv), detail)

    criteria = [
        crit("wavelength error (worst cycle)", werr[sl], tol["wavelength"], "rel.",
             f"mean {np.mean(werr[sl]):+.3g}, data/exact(y_max of the cycle) - 1"),
        Criterion("amplitude growth per cycle", growth, tol["growth"], "rel./cycle",
                  abs(growth) <= tol["growth"],
                  f"+-{se:.2g} (fit of log y amplitude; the exact motion is neutral)"),
        crit("phase drift (largest)", drift, tol["phase"], "deg",
             "lag of the data behind the exact trajectory from the same state"),
        crit("yaw/lateral amplitude ratio", prat[sl], tol["amplitude"], "rel.",
             "psi_max/y_max vs the exact orbit with the same y_max"),
    ]
    if theta is not None:
        criteria.append(crit("pitch/lateral amplitude ratio", trat[sl], tol["amplitude"], "rel.",
                             "theta_max/y_max vs the exact orbit with the same y_max"))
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
    cycles = {"cycle": kidx, "x_start": up[sl] + init["x"] - s0,
              "t_start": np.interp(up[sl], s, t), "wavelength": lam[sl],
              "wavelength_exact": lam_ex[sl], "wavelength_error": werr[sl],
              "y_amplitude": yamp[sl], "psi_amplitude": pamp[sl], "psi_ratio_error": prat[sl],
              "theta_amplitude": tamp[sl], "theta_ratio_error": trat[sl],
              "phase_drift_deg": drift, "samples": np.array(nsamp)[sl]}
    return ComparisonResult(passed=passed, criteria=criteria, cycles=cycles,
                            growth_per_cycle=growth, growth_stderr=se,
                            wavelength_error=float(np.mean(werr[sl])), skipped_cycles=skip,
                            n_cycles=len(kidx), geometry=g, v=v_mean, initial_state=init,
                            tolerances=tol, notes=notes, source=src)
