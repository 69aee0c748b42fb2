"""Every measured wheelset of a fleet: conicity, contact jumps and dimensions.

``evaluate(pairs, rail=...)`` turns pairs of wheel profile files (one per
wheel of a wheelset, as a profile-measuring device writes them) into one
table row per wheelset: the EN 15302 equivalent conicity at 1, 2, 3, 4 and
6 mm, the contact jumps and flags within that amplitude range, and the
wheels' EN 15313 dimensions.  ``python -m wheelset fleet`` is the same from
the command line.

Scale: threads on all cores by default (the C core releases the GIL in the
contact tables, the conicity, the exact wavelength and the wheel dimensions;
what holds it, mostly the parsing of the files' numbers, is about a tenth of
a wheelset's CPU time: ``benchmarks/bench_fleet.py``), or a Dask cluster (``client=`` / ``--scheduler``), in
tasks of up to :data:`DASK_BATCH` wheelsets.  Every wheelset is computed by
the same function on the same inputs whatever runs it, so the results do not
depend on the scheduler.

Files: results are appended to ``out`` as they come, one complete CSV line per
``write``, ``fsync``-ed at least twice a second and at the end, so a killed run
leaves a valid file of complete rows (a torn last line, possible only after a
power loss, is cut off when the file is next opened); a rerun with the same
``out`` skips the ids already in it, so it must use the same rail and track
options (the file does not record them; an error row counts as done: remove
its line to retry it).  ``.parquet`` output keeps the same CSV
journal beside it (``.<name>.journal.csv``) and replaces the Parquet file
atomically every minute and at the end, when the journal is removed.

Pairing (:func:`pair_files`): a file ``<id><sep><side>.<ext>`` with ``sep``
one of ``_ - .`` and ``side`` one of ``L R left right`` (any case) is the
left or right wheel of wheelset ``<id>``; e.g. ``4711_L.prw`` and
``4711_R.prw``.  Or a manifest (:func:`read_manifest`), a CSV with the
columns ``id,left,right``, paths relative to the manifest.

Columns (SI units; :data:`COLUMNS` holds them with their types):

==============================  =============================================
``id``, ``left``, ``right``     wheelset id and its two files
``tan_gamma_e_1mm`` .. ``6mm``  EN 15302 equivalent conicity at amplitudes
                                1, 2, 3, 4, 6 mm
                                (:meth:`ProfileWheelset.equivalent_conicity`)
``wavelength_exact_3mm``,       the exact 3D kinematic wavelength [m] and
``tan_gamma_e_exact_3mm``       conicity ``(2 pi / lambda)^2 e0 r0`` at 3 mm
                                (:meth:`ProfileWheelset.wavelength`,
                                ``equivalent_conicity(method="exact")``)
``e0``, ``r0``                  half the contact-point distance and the mean
                                rolling radius of the centred wheelset [m]
``n_jumps``, ``jumps``          contact-point jumps for ``|y| <= 6 mm``: their
                                number and their ``y`` [m], ``;``-separated
``two_point``                   a second contact point within 0.01 mm of
                                touching somewhere in ``|y| <= 6 mm`` (true
                                at every jump)
``flange_contact``              a contact angle above 45 degrees somewhere in
                                ``|y| <= 6 mm``
``flange_height_left`` ...      Sh, Sd, qR of each wheel (EN 15313) [m]
``qr_right``
``note``                        why a dimension or an exact column is NaN
                                in a row that succeeded (the profile does not
                                allow the measurement, the kinematic orbit
                                does not close), ``;``-separated
``error``                       empty when the row succeeded, else why not
                                (then every computed column is NaN)
==============================  =============================================

Synthetic fleets for tests, examples and benchmarks: :func:`write_fleet` and
:func:`worn_s1002` (from :mod:`wheelset._fleetgen`).
"""
import csv
import functools
import io
import math
import os
import re
import sys
import tempfile
import time
from dataclasses import dataclass

import numpy as np

from . import profiles
from ._fleetgen import worn_s1002, write_fleet

__all__ = ["evaluate", "pair_files", "read_manifest", "read_results", "Pair", "COLUMNS",
           "AMPLITUDES", "worn_s1002", "write_fleet"]

#: EN 15302 amplitudes of the conicity columns [m]
AMPLITUDES = (0.001, 0.002, 0.003, 0.004, 0.006)
#: lateral spacing of the contact table over which jumps and flags are found [m]
TABLE_DY = 2.5e-5
#: extensions looked at when a directory is given
PROFILE_EXTENSIONS = (".prw", ".csv", ".txt", ".dat")
#: how often appended rows are fsync-ed [s]
FSYNC_INTERVAL = 0.5
#: how often a Parquet output is rewritten from its journal [s]
PARQUET_INTERVAL = 60.0

_DIMS = (("flange_height", "flange_height"), ("flange_thickness", "flange_thickness"),
         ("qr", "qr"))

#: (name, type) of every result column, in order; type is str, float, int or bool
COLUMNS = (
    [("id", str), ("left", str), ("right", str)]
    + [(f"tan_gamma_e_{round(a * 1e3)}mm", float) for a in AMPLITUDES]
    + [("wavelength_exact_3mm", float), ("tan_gamma_e_exact_3mm", float)]
    + [("e0", float), ("r0", float), ("n_jumps", int), ("jumps", str), ("two_point", bool),
       ("flange_contact", bool)]
    + [(f"{d}_{side}", float) for side in ("left", "right") for d, _ in _DIMS]
    + [("note", str), ("error", str)])
_NAMES = [c for c, _ in COLUMNS]
_TYPES = dict(COLUMNS)


@dataclass(frozen=True)
class Pair:
    """One wheelset: its id and its left and right wheel (a path or a
    :class:`~wheelset.profiles.Wheel`); ``None`` for a wheel that is missing,
    with ``problem`` saying why (the row then holds that error)."""
    id: str
    left: object
    right: object
    problem: str = ""


# ------------------------------------------------------------------ pairing
_SIDE_RE = re.compile(r"^(?P<id>.+?)[_\-.](?P<side>l|r|left|right)$", re.IGNORECASE)


def pair_files(paths):
    """Pair wheel profile files by the naming rule ``<id><sep><side>.<ext>``.

    Parameters
    ----------
    paths : iterable of str or os.PathLike
        Files and directories.  A directory contributes its files (not
        recursively) with the extensions :data:`PROFILE_EXTENSIONS` whose name
        follows the rule; others in it (a manifest, a readme) are ignored.  A
        file given by name that does not follow the rule gets an error row.

    Returns
    -------
    list of Pair
        Sorted by id.  An id with only one side, or with two files for one
        side, is a Pair with ``problem`` set.
    """
    sides = {}
    problems = {}
    for p in paths:
        p = os.fspath(p)
        if os.path.isdir(p):
            entries = sorted(os.listdir(p))
            files = [os.path.join(p, e) for e in entries
                     if os.path.splitext(e)[1].lower() in PROFILE_EXTENSIONS
                     and _SIDE_RE.match(os.path.splitext(e)[0])
                     and os.path.isfile(os.path.join(p, e))]
        else:
            files = [p]
        for f in files:
            stem = os.path.splitext(os.path.basename(f))[0]
            m = _SIDE_RE.match(stem)
            if m is None:
                problems[stem] = (f"{f}: the file name does not follow the pairing rule "
                                  "<id>_L / <id>_R (or -L, .left, _right, ...); use --manifest")
                continue
            side = 0 if m.group("side")[0].lower() == "l" else 1
            slot = sides.setdefault(m.group("id"), [[], []])
            slot[side].append(f)
    out = []
    for wid, (lefts, rights) in sides.items():
        problem = ""
        for name, files in (("left", lefts), ("right", rights)):
            if len(files) > 1:
                problem = f"{len(files)} {name} wheel files for id {wid}: {', '.join(files)}"
            elif not files:
                other = (lefts or rights)[0]
                problem = f"no {name} wheel file for id {wid} (found {other})"
        out.append(Pair(wid, lefts[0] if len(lefts) == 1 else None,
                        rights[0] if len(rights) == 1 else None, problem))
    for wid, why in problems.items():
        if wid not in sides:
            out.append(Pair(wid, None, None, why))
    return sorted(out, key=lambda q: q.id)


def read_manifest(path):
    """Read a manifest: a CSV with the columns ``id,left,right``.

    Relative paths are relative to the manifest's folder.  Lines starting
    with ``#`` are comments.  Raises ``ValueError`` for missing columns, an
    empty id or a duplicate id (with the line number).
    """
    path = os.fspath(path)
    base = os.path.dirname(os.path.abspath(path))
    with open(path, newline="", encoding="utf-8-sig") as fh:
        lines = [ln for ln in fh if not ln.lstrip().startswith("#")]
    rd = csv.DictReader(lines)
    if rd.fieldnames is None or not {"id", "left", "right"} <= {f.strip() for f in
                                                               rd.fieldnames}:
        raise ValueError(f"{path}: a manifest needs the columns id,left,right, got "
                         f"{rd.fieldnames}")
    out, seen = [], set()
    for k, row in enumerate(rd, start=2):
        row = {(a or "").strip(): (b or "").strip() for a, b in row.items() if a is not None}
        wid = row["id"]
        if not wid:
            raise ValueError(f"{path}, row {k}: empty id")
        if wid in seen:
            raise ValueError(f"{path}, row {k}: duplicate id {wid!r}")
        seen.add(wid)
        sides = []
        for name in ("left", "right"):
            f = row[name]
            sides.append(os.path.join(base, f) if f else None)
        missing = [n for n, f in zip(("left", "right"), sides) if f is None]
        out.append(Pair(wid, sides[0], sides[1],
                        f"{path}, row {k}: no {' and no '.join(missing)} file" if missing
                        else ""))
    return out


def _as_pairs(pairs):
    if isinstance(pairs, dict):
        pairs = [(k, *v) for k, v in pairs.items()]
    out, seen = [], set()
    for p in pairs:
        if not isinstance(p, Pair):
            try:
                wid, left, right = p
            except (TypeError, ValueError):
                raise TypeError("pairs must hold Pair objects or (id, left, right) tuples, "
                                f"got {p!r}") from None
            p = Pair(str(wid), left, right)
        if not p.id:
            raise ValueError("pairs: an id is empty")
        if p.id in seen:
            raise ValueError(f"pairs: duplicate id {p.id!r}")
        seen.add(p.id)
        out.append(p)
    return out


# --------------------------------------------------------------- evaluation
@dataclass(frozen=True)
class _Setup:
    """Everything but the wheels, picklable for Dask workers."""
    rail: tuple           # (lateral, height, name, source) of a validated Rail
    inclination: float
    gauge: float
    flange_back: float
    R0: float
    units: object


def _rail_spec(rail):
    if isinstance(rail, profiles.Rail):
        r = rail
    elif isinstance(rail, str) and rail.strip().upper() == "60E1":
        r = profiles.rail_60e1()
    elif isinstance(rail, (str, os.PathLike)):
        r = profiles.read_rail(rail)
    else:
        raise TypeError(f"rail must be '60E1', a path or a profiles.Rail, got {rail!r}")
    return (np.array(r.lateral), np.array(r.height), r.name, r.source)


def _wheel_spec(w, send_files):
    """How a task carries a wheel: a path, the file's bytes, or points."""
    if isinstance(w, profiles.Wheel):
        return ("points", np.array(w.lateral), np.array(w.height), w.name, w.source)
    if isinstance(w, (str, os.PathLike)):
        path = os.fspath(w)
        if send_files:
            try:
                with open(path, "rb") as fh:
                    data = fh.read(profiles.MAX_FILE_BYTES + 1)
            except OSError as exc:
                return ("error", f"{path}: {exc.strerror or exc}", path)
            return ("bytes", path, data)
        return ("path", path)
    raise TypeError(f"a wheel must be a path or a profiles.Wheel, got {type(w).__name__}")


def _spec_label(spec):
    if spec is None:
        return ""
    return spec[3] if spec[0] == "points" else spec[1] if spec[0] != "error" else spec[2]


def _read_wheel(spec, units):
    kind = spec[0]
    if kind == "points":
        return profiles.Wheel._trusted(spec[1], spec[2], spec[3], spec[4])
    if kind == "path":
        return profiles.read_wheel(spec[1], units=units)
    if kind == "error":
        raise ValueError(spec[1])
    # bytes sent to a worker: a file of the same name in a private folder
    path, data = spec[1], spec[2]
    with tempfile.TemporaryDirectory(prefix="wheelset-fleet-") as tmp:
        local = os.path.join(tmp, os.path.basename(path))
        with open(local, "wb") as fh:
            fh.write(data)
        try:
            return profiles.read_wheel(local, units=units)
        except ValueError as exc:
            raise ValueError(str(exc).replace(local, path)) from None


def _empty_row(wid, left, right):
    row = {}
    for name, typ in COLUMNS:
        row[name] = "" if typ is str else (math.nan if typ is float else
                                          (0 if typ is int else False))
    row.update(id=wid, left=left, right=right)
    return row


_STAGES = ("read", "fit", "contact table", "conicity", "exact", "dimensions")
#: amplitude of the exact-wavelength columns [m]
EXACT_AMPLITUDE = 0.003


class _Clock:
    """Wall and CPU (this thread's) seconds per stage: CPU time shows the cost
    of a stage when other work shares the cores.  ``cpu_clock`` can be set to
    ``time.process_time`` for a serial run, to count any threads a stage
    starts itself as well (benchmarks/bench_fleet.py does)."""

    cpu_clock = staticmethod(time.thread_time)

    def __init__(self):
        self.times = {}
        for s in _STAGES:
            self.times[s] = 0.0
            self.times[s + " cpu"] = 0.0
        self.stage = None

    def start(self, stage):
        now, cpu = time.perf_counter(), self.cpu_clock()
        if self.stage is not None:
            self.times[self.stage] += now - self.t
            self.times[self.stage + " cpu"] += cpu - self.c
        self.stage, self.t, self.c = stage, now, cpu


def _evaluate_task(task, setup):
    """One wheelset: ``(row, seconds per stage)``.  Never raises for bad data."""
    from ._model import Wheelset
    wid, lspec, rspec, problem = task
    row = _empty_row(wid, _spec_label(lspec), _spec_label(rspec))
    clock = _Clock()
    if problem:
        row["error"] = problem
        return row, clock.times
    try:
        clock.start("read")
        wheels = [_read_wheel(s, setup.units) for s in (lspec, rspec)]
        lat, hgt, name, source = setup.rail
        rail = profiles.Rail._trusted(lat, hgt, name, source)
        clock.start("fit")
        ws = Wheelset.from_profiles(wheels[0], rail, R0=setup.R0,
                                    flange_back=setup.flange_back, gauge=setup.gauge,
                                    inclination=setup.inclination, wheel_right=wheels[1])
        # each wheelset is one task of the fleet's pool, which already keeps
        # the cores busy: the pieces of its long contact tables (the
        # conicity's) run one after the other on the task's thread instead of
        # on a pool of their own, whose start-up holds the GIL (the pieces,
        # and so the results, are the same either way)
        ws._table = functools.partial(type(ws)._table, ws, workers=1)
        clock.start("contact table")
        ymax = max(AMPLITUDES)
        n = int(round(2 * ymax / TABLE_DY)) + 1
        cg = ws.contact_geometry(np.linspace(-ymax, ymax, n))
        clock.start("conicity")
        tg = np.atleast_1d(ws.equivalent_conicity(np.array(AMPLITUDES)))
    except Exception as exc:     # a bad wheelset is a row with its error, not a stop
        row["error"] = f"{clock.stage}: {type(exc).__name__}: {exc}".replace("\n", " ")
        clock.start(None)
        return row, clock.times
    notes = []
    clock.start("exact")
    try:
        lam = np.asarray(ws.wavelength(EXACT_AMPLITUDE))
        row["wavelength_exact_3mm"] = float(lam)
        # equivalent_conicity(method="exact")'s (2 pi / lambda)^2 r0 e0 on this
        # wavelength, the same operations: calling it would integrate the orbit
        # a second time (a fifth of a wheelset's CPU); test_fleet checks equality
        row["tan_gamma_e_exact_3mm"] = float((2 * math.pi / lam) ** 2 * ws.r0 * ws.e0)
    except ValueError as exc:
        notes.append(f"exact 3 mm: {exc}")
    clock.start("dimensions")
    for a, v in zip(AMPLITUDES, tg.tolist()):
        row[f"tan_gamma_e_{round(a * 1e3)}mm"] = float(v)
    jumps = np.sort(np.asarray(cg.jumps, dtype=float))
    row.update(e0=float(ws.e0), r0=float(ws.r0), n_jumps=int(jumps.size),
               jumps=";".join(repr(float(j)) for j in jumps),
               two_point=bool(np.any(cg.two_point) or jumps.size > 0),
               flange_contact=bool(np.any(cg.flange)))
    for side, w in zip(("left", "right"), wheels):
        for col, meth in _DIMS:
            try:
                row[f"{col}_{side}"] = float(getattr(w, meth)())
            except ValueError as exc:    # the profile does not allow this measurement
                notes.append(f"{col}_{side}: {exc}")
    row["note"] = "; ".join(notes).replace("\n", " ")
    clock.start(None)
    return row, clock.times


# ------------------------------------------------------------------- output
def _format_value(v, typ):
    if typ is float:
        return repr(float(v))
    if typ is bool:
        return "True" if v else "False"
    return str(v)


def _parse_value(s, typ, where):
    if typ is str:
        return s
    try:
        if typ is float:
            return float(s)
        if typ is int:
            return int(s)
        if s in ("True", "False"):
            return s == "True"
        raise ValueError
    except ValueError:
        raise ValueError(f"{where}: {s!r} is not a {typ.__name__}") from None


def _read_csv_rows(path, repair):
    """The complete rows of a results CSV; with ``repair``, a torn last line
    (no newline: a power loss mid-write) is cut off the file."""
    with open(path, "rb") as fh:
        data = fh.read()
    if data and not data.endswith(b"\n"):
        cut = data.rfind(b"\n") + 1
        data = data[:cut]
        if repair:
            with open(path, "r+b") as fh:
                fh.truncate(cut)
                fh.flush()
                os.fsync(fh.fileno())
    text = data.decode("utf-8")
    if not text:
        return [], False
    rd = csv.reader(io.StringIO(text, newline=""))
    header = next(rd)
    if header != _NAMES:
        raise ValueError(f"{path} exists and is not a wheelset fleet result file (its "
                         "columns differ): choose another output file or remove it")
    rows = []
    for k, rec in enumerate(rd, start=2):
        if len(rec) != len(_NAMES):
            raise ValueError(f"{path}, line {k}: {len(rec)} fields, expected {len(_NAMES)}")
        rows.append({n: _parse_value(v, _TYPES[n], f"{path}, line {k}, {n}")
                     for n, v in zip(_NAMES, rec)})
    return rows, True


class _CsvSink:
    """Append-only CSV: one ``os.write`` per row, fsync at most every
    FSYNC_INTERVAL seconds and on close."""

    def __init__(self, path):
        self.path = path
        self.done = {}
        has_header = False
        if os.path.exists(path):
            rows, has_header = _read_csv_rows(path, repair=True)
            self.done = {r["id"]: r for r in rows}
        self.fd = os.open(path, os.O_WRONLY | os.O_APPEND | os.O_CREAT, 0o644)
        self.last_sync = time.monotonic()
        if not has_header:
            self._write_line(_NAMES)
            self.sync()

    def _write_line(self, fields):
        buf = io.StringIO()
        csv.writer(buf, lineterminator="\n").writerow(fields)
        data = buf.getvalue().encode("utf-8")
        while data:
            data = data[os.write(self.fd, data):]

    def write(self, row):
        self._write_line([_format_value(row[n], _TYPES[n]) for n in _NAMES])
        if time.monotonic() - self.last_sync >= FSYNC_INTERVAL:
            self.sync()

    def sync(self):
        os.fsync(self.fd)
        self.last_sync = time.monotonic()

    def close(self):
        if self.fd is not None:
            self.sync()
            os.close(self.fd)
            self.fd = None


def _arrow_table(rows):
    import pyarrow as pa
    types = {str: pa.string(), float: pa.float64(), int: pa.int64(), bool: pa.bool_()}
    return pa.table({n: pa.array([r[n] for r in rows], type=types[t]) for n, t in COLUMNS})


class _ParquetSink:
    """A CSV journal beside the Parquet file, which is replaced atomically
    from the journal every PARQUET_INTERVAL seconds and on close."""

    def __init__(self, path):
        import pyarrow.parquet as pq
        self.path = path
        folder, name = os.path.split(os.path.abspath(path))
        self.journal = os.path.join(folder, f".{name}.journal.csv")
        old = []
        if os.path.exists(path):
            tab = pq.read_table(path)
            if tab.column_names != _NAMES:
                raise ValueError(f"{path} exists and is not a wheelset fleet result file "
                                 "(its columns differ): choose another output file")
            old = tab.to_pylist()
        self.csv = _CsvSink(self.journal)
        self.rows = {r["id"]: r for r in old}
        self.rows.update(self.csv.done)
        self.done = dict(self.rows)
        self.last = time.monotonic()

    def write(self, row):
        self.csv.write(row)
        self.rows[row["id"]] = row
        if time.monotonic() - self.last >= PARQUET_INTERVAL:
            self.snapshot()

    def snapshot(self):
        import pyarrow.parquet as pq
        self.csv.sync()
        folder = os.path.dirname(os.path.abspath(self.path))
        fd, tmp = tempfile.mkstemp(prefix=".fleet-", suffix=".parquet.tmp", dir=folder)
        os.close(fd)
        try:
            pq.write_table(_arrow_table(list(self.rows.values())), tmp)
            with open(tmp, "rb+") as fh:
                os.fsync(fh.fileno())
            os.replace(tmp, self.path)
        finally:
            if os.path.exists(tmp):
                os.remove(tmp)
        self.last = time.monotonic()

    def close(self, complete=True):
        if self.csv.fd is None:
            return
        self.snapshot()
        self.csv.close()
        if complete:
            os.remove(self.journal)


def _open_sink(out):
    out = os.fspath(out)
    folder = os.path.dirname(os.path.abspath(out))
    if not os.path.isdir(folder):
        raise ValueError(f"out: the directory {folder} does not exist")
    if os.path.isdir(out):
        raise ValueError(f"out: {out} is a directory")
    ext = os.path.splitext(out)[1].lower()
    if ext == ".csv":
        return _CsvSink(out)
    if ext == ".parquet":
        try:
            import pyarrow  # noqa: F401
        except ImportError:
            raise ValueError("out: .parquet needs pyarrow (pip install pyarrow); or write "
                             ".csv") from None
        return _ParquetSink(out)
    raise ValueError(f"out: the extension must be .csv or .parquet, got {out!r}")


def read_results(path):
    """Read a results file written by :func:`evaluate` (``.csv`` or
    ``.parquet``) as :func:`evaluate` returns it."""
    path = os.fspath(path)
    if path.lower().endswith(".parquet"):
        import pyarrow.parquet as pq
        rows = pq.read_table(path).to_pylist()
    else:
        rows, _ = _read_csv_rows(path, repair=False)
    return _table(rows)


def _table(rows):
    try:
        import pandas as pd
    except ImportError:
        pd = None
    if pd is not None:
        data = {}
        for n, t in COLUMNS:
            col = [r[n] for r in rows]
            data[n] = pd.Series(col, dtype={str: object, float: "float64", int: "int64",
                                            bool: "bool"}[t])
        return pd.DataFrame(data, columns=_NAMES)
    dt = []
    for n, t in COLUMNS:
        if t is str:
            width = max([len(r[n]) for r in rows] + [1])
            dt.append((n, f"U{width}"))
        else:
            dt.append((n, {float: "f8", int: "i8", bool: "?"}[t]))
    return np.array([tuple(r[n] for n in _NAMES) for r in rows], dtype=dt)


# ----------------------------------------------------------------- progress
class _Progress:
    """A one-line progress bar on a terminal: done/total, rate, ETA."""

    def __init__(self, total, enabled, stream=None):
        self.stream = stream or sys.stderr
        self.total = total
        self.enabled = enabled and total > 0
        self.t0 = time.monotonic()
        self.last = 0.0
        self.n = 0

    def update(self, n=1):
        self.n += n
        now = time.monotonic()
        if not self.enabled or (now - self.last < 0.1 and self.n < self.total):
            return
        self.last = now
        dt = now - self.t0
        rate = self.n / dt if dt > 0 else 0.0
        eta = (self.total - self.n) / rate if rate > 0 else math.inf
        width = 30
        fill = int(width * self.n / self.total)
        eta_s = "--:--" if not math.isfinite(eta) else \
            f"{int(eta // 3600):d}:{int(eta % 3600 // 60):02d}:{int(eta % 60):02d}"
        self.stream.write(f"\rfleet [{'#' * fill}{'.' * (width - fill)}] {self.n}/{self.total}"
                          f" {rate:.2f} wheelsets/s ETA {eta_s} ")
        self.stream.flush()

    def close(self):
        if self.enabled:
            self.stream.write("\n")
            self.stream.flush()


# ------------------------------------------------------------------ drivers
def _run_serial(tasks, setup, handle):
    for task in tasks:
        handle(task, *_evaluate_task(task, setup))


def _run_threads(tasks, setup, handle, workers):
    from concurrent.futures import FIRST_COMPLETED, ThreadPoolExecutor, wait
    window = 4 * workers
    it = iter(tasks)
    with ThreadPoolExecutor(max_workers=workers, thread_name_prefix="wheelset-fleet") as ex:
        running = {}
        for task in it:
            running[ex.submit(_evaluate_task, task, setup)] = task
            if len(running) >= window:
                break
        while running:
            finished, _ = wait(running, return_when=FIRST_COMPLETED)
            for fut in finished:
                task = running.pop(fut)
                handle(task, *fut.result())
                nxt = next(it, None)
                if nxt is not None:
                    running[ex.submit(_evaluate_task, nxt, setup)] = nxt


#: most wheelsets in one Dask task: a task costs the scheduler and the
#: transport a few milliseconds, a wheelset 40 to 80 ms of work, so batches of
#: this size keep the overhead near 1 %; a batch is written when it returns, and
#: a worker lost mid-batch loses only its batch (the rerun retries it)
DASK_BATCH = 8


def _evaluate_batch(tasks, setup):
    """Several wheelsets in one Dask task: their ``(row, times)`` in order."""
    return [_evaluate_task(task, setup) for task in tasks]


def _dask_batch_size(ntasks, nworkers):
    """DASK_BATCH, or less for a fleet too small to give every worker
    four batches (so that no worker waits while another works a long batch)."""
    return max(1, min(DASK_BATCH, ntasks // (4 * nworkers)))


def _run_dask(tasks, setup, handle, client, lost, ntasks):
    from distributed import as_completed
    nworkers = max(1, sum(w.get("nthreads", 1) for w in
                          client.scheduler_info().get("workers", {}).values()))
    size = _dask_batch_size(ntasks, nworkers)
    # two batches per worker thread in flight: one running, one queued behind it
    window = 2 * nworkers
    it = iter(tasks)
    # the rail and the options go to every worker once, not with each task;
    # under a key of its own (hash=False): with the data's hash as its key, a
    # second run on the same client right after the first scatters to the key
    # the first run is releasing, and its tasks can be cancelled
    setup_f = client.scatter(setup, broadcast=True, hash=False)
    running = {}

    def submit():
        batch = [t for _, t in zip(range(size), it)]
        if not batch:
            return None
        fut = client.submit(_evaluate_batch, batch, setup_f, pure=False)
        running[fut.key] = batch
        return fut

    first = [f for f in (submit() for _ in range(window)) if f is not None]
    ac = as_completed(first)
    for fut in ac:
        batch = running.pop(fut.key)
        try:
            results = fut.result()
        except Exception as exc:     # a lost worker: not written, so a rerun retries it
            lost.extend((task, f"not evaluated: {type(exc).__name__}: {exc}")
                        for task in batch)
        else:
            for task, (row, times) in zip(batch, results):
                handle(task, row, times)
        fut.release()
        nxt = submit()
        if nxt is not None:
            ac.add(nxt)


def evaluate(pairs, rail="60E1", *, inclination=1 / 40, gauge=1.435, flange_back=1.360,
             R0=0.46, units=None, out=None, workers=None, client=None, scheduler=None,
             send_files=False, progress=None, stats=None):
    """Evaluate every wheelset of a fleet: conicity, contact jumps, dimensions.

    Parameters
    ----------
    pairs : iterable of Pair or (id, left, right), or dict id -> (left, right)
        The wheelsets; ``left`` and ``right`` are wheel profile files
        (:func:`wheelset.profiles.read_wheel` formats) or
        :class:`~wheelset.profiles.Wheel` objects, each in its own profile
        frame.  :func:`pair_files` and :func:`read_manifest` make them.
    rail : "60E1", path or profiles.Rail
        The rail profile (not inclined), the same for every wheelset.
    inclination, gauge, flange_back, R0 : float
        As :meth:`wheelset.Wheelset.from_profiles` (slope, m, m, m).
    units : {"m", "mm"}, optional
        Units of wheel files that do not declare theirs.
    out : str or os.PathLike, optional
        ``.csv`` or ``.parquet`` results file, written as rows come (see
        the module docstring); ids already in it are not evaluated again.
    workers : int, optional
        Threads (default: all cores, ``os.cpu_count()``); 1 runs serially in
        the calling thread.
    client : distributed.Client, optional
        Run on this Dask cluster instead of threads.
    scheduler : str, optional
        Address of a Dask scheduler (``tcp://host:8786``) to connect to.
    send_files : bool
        With Dask: read the files here and send their bytes with each task
        (for workers that do not see the same file system); by default the
        workers open the paths themselves.
    progress : bool, optional
        A progress bar on stderr; default: only if stderr is a terminal.
    stats : dict, optional
        Filled with the total seconds per stage (``read``, ``fit``,
        ``contact table``, ``conicity``, ``exact``, ``dimensions``; wall time, and the
        evaluating thread's CPU time under ``"<stage> cpu"``), the
        ``evaluated``, ``skipped`` and ``lost`` counts and the ``wall`` time.

    Returns
    -------
    pandas.DataFrame or numpy structured array
        One row per pair, in the order given, with the columns
        :data:`COLUMNS` (a DataFrame if pandas is installed).

    Raises
    ------
    ValueError, TypeError
        Bad options or ``out`` (a bad wheelset is a row with its error).
    """
    from ._errors import real_scalar
    pairs = _as_pairs(pairs)
    inc = real_scalar(inclination, "inclination")
    if not 0.0 <= inc <= 0.2:
        raise ValueError(f"inclination must be a slope in [0, 0.2] (1/40 = 0.025), got {inc}")
    setup = _Setup(_rail_spec(rail), inc, real_scalar(gauge, "gauge", positive=True),
                   real_scalar(flange_back, "flange_back", positive=True),
                   real_scalar(R0, "R0", positive=True), units)
    if units is not None and units not in ("m", "mm"):
        raise ValueError(f"units must be 'm', 'mm' or None, got {units!r}")
    if workers is None:
        workers = os.cpu_count() or 1
    if not (isinstance(workers, int) and workers >= 1):
        raise ValueError(f"workers must be an integer >= 1, got {workers!r}")
    if client is not None and scheduler is not None:
        raise ValueError("give client or scheduler, not both")
    own_client = None
    if scheduler is not None:
        try:
            from distributed import Client
        except ImportError:
            raise ValueError("scheduler needs Dask: pip install 'wheelset[dask]'") from None
        own_client = client = Client(scheduler, timeout="30s")
    try:
        return _evaluate(pairs, setup, out, workers, client, send_files, progress, stats)
    finally:
        if own_client is not None:
            own_client.close()


def _evaluate(pairs, setup, out, workers, client, send_files, progress, stats):
    t_wall = time.perf_counter()
    sink = _open_sink(out) if out is not None else None
    results = {}
    lost = []
    totals = dict(_Clock().times)
    complete = False
    try:
        done = sink.done if sink is not None else {}
        todo = [p for p in pairs if p.id not in done]
        for p in pairs:
            if p.id in done:
                results[p.id] = done[p.id]
        ship = send_files and client is not None

        def tasks():
            for p in todo:
                yield (p.id, None if p.left is None else _wheel_spec(p.left, ship),
                       None if p.right is None else _wheel_spec(p.right, ship), p.problem)

        if progress is None:
            progress = sys.stderr.isatty()
        bar = _Progress(len(todo), bool(progress))

        def handle(task, row, times):
            results[row["id"]] = row
            for k, v in times.items():
                totals[k] += v
            if sink is not None:
                sink.write(row)
            bar.update()

        try:
            if client is not None:
                _run_dask(tasks(), setup, handle, client, lost, len(todo))
            elif workers == 1:
                _run_serial(tasks(), setup, handle)
            else:
                _run_threads(tasks(), setup, handle, workers)
        finally:
            bar.close()
        complete = not lost
    finally:
        if sink is not None:
            if isinstance(sink, _ParquetSink):
                sink.close(complete=complete)
            else:
                sink.close()
    for task, why in lost:
        row = _empty_row(task[0], _spec_label(task[1]), _spec_label(task[2]))
        row["error"] = why
        results[row["id"]] = row
    if stats is not None:
        stats.update(totals)
        stats.update(evaluated=len(todo), skipped=len(pairs) - len(todo),
                     lost=len(lost), wall=time.perf_counter() - t_wall)
    return _table([results[p.id] for p in pairs])


# ---------------------------------------------------------------------- CLI
def _slope(s):
    s = str(s).strip()
    try:
        if "/" in s:
            a, b = s.split("/", 1)
            v = float(a) / float(b)
        else:
            v = float(s)
    except (ValueError, ZeroDivisionError):
        raise ValueError(f"--inclination must be a slope such as 1/40, 0.025 or 0, got "
                         f"{s!r}") from None
    if not (math.isfinite(v) and 0.0 <= v <= 0.2):
        raise ValueError(f"--inclination must be a slope in [0, 0.2] (1/40 = 0.025), got {s!r}")
    return v


def add_cli_arguments(p):
    """The options of ``python -m wheelset fleet`` on the argparse parser ``p``."""
    p.add_argument("paths", nargs="*", metavar="PATHS",
                   help="wheel profile files or folders, paired by name: <id>_L.<ext> and "
                        "<id>_R.<ext> (also -L/-R, _left/_right, any case)")
    p.add_argument("--manifest", default=None,
                   help="CSV with columns id,left,right (paths relative to it) instead of "
                        "the naming rule")
    p.add_argument("--rail", default="60E1", help="rail profile: 60E1 or a file (default 60E1)")
    p.add_argument("--inclination", default="1/40",
                   help="rail inclination as a slope: 1/40, 1/20, 0 (default 1/40)")
    p.add_argument("--gauge", type=float, default=1.435, help="track gauge [m] (1.435)")
    p.add_argument("--flange-back", type=float, default=1.360,
                   help="flange-back spacing [m] (1.360)")
    p.add_argument("--R0", type=float, default=0.46,
                   help="rolling radius at the taping line [m] (0.46)")
    p.add_argument("--units", choices=("m", "mm"), default=None,
                   help="units of wheel files that do not declare theirs")
    p.add_argument("--out", "-o", required=True,
                   help="results .csv (or .parquet with pyarrow); a rerun skips done ids")
    p.add_argument("--workers", "-j", type=int, default=None,
                   help="threads (default: all cores)")
    p.add_argument("--scheduler", default=None,
                   help="Dask scheduler address (tcp://host:8786): run on that cluster")
    p.add_argument("--send-files", action="store_true",
                   help="with --scheduler: send the files' contents to the workers")
    bar = p.add_mutually_exclusive_group()
    bar.add_argument("--progress", dest="progress", action="store_true", default=None,
                     help="progress bar even when stderr is not a terminal")
    bar.add_argument("--no-progress", dest="progress", action="store_false",
                     help="no progress bar")


def run_cli(args):
    """``python -m wheelset fleet``: the exit code; ``ValueError`` for bad input."""
    if args.manifest is not None and args.paths:
        raise ValueError("give PATHS or --manifest, not both")
    if args.manifest is None and not args.paths:
        raise ValueError("no wheel files: give PATHS or --manifest")
    if args.manifest is not None:
        try:
            pairs = read_manifest(args.manifest)
        except OSError as exc:
            raise ValueError(f"cannot read --manifest {args.manifest}: "
                             f"{exc.strerror or exc}") from None
    else:
        missing = [p for p in args.paths if not os.path.exists(p)]
        if missing:
            raise ValueError(f"no such file or folder: {', '.join(missing)}")
        pairs = pair_files(args.paths)
    if not pairs:
        raise ValueError("no wheel profile files found (see the naming rule in --help)")
    if args.workers is not None and args.workers < 1:
        raise ValueError(f"--workers must be >= 1, got {args.workers}")
    for name in ("gauge", "flange_back", "R0"):
        v = getattr(args, name)
        if not (math.isfinite(v) and v > 0):
            raise ValueError(f"--{name.replace('_', '-')} must be a finite number > 0 [m], "
                             f"got {v}")
    if args.send_files and args.scheduler is None:
        raise ValueError("--send-files needs --scheduler")
    try:
        rail = args.rail if args.rail.strip().upper() == "60E1" else profiles.read_rail(
            args.rail, units=args.units)
    except OSError as exc:
        raise ValueError(f"cannot read --rail {args.rail}: {exc.strerror or exc}") from None
    stats = {}
    tab = evaluate(pairs, rail, inclination=_slope(args.inclination), gauge=args.gauge,
                   flange_back=args.flange_back, R0=args.R0, units=args.units, out=args.out,
                   workers=args.workers, scheduler=args.scheduler,
                   send_files=args.send_files, progress=args.progress, stats=stats)
    errors = tab["error"]
    n_err = int(sum(1 for e in errors if e))
    print(f"{os.path.abspath(args.out)}: {len(pairs)} wheelsets ({stats['evaluated']} "
          f"evaluated, {stats['skipped']} already done), {n_err} with an error, "
          f"{stats['wall']:.1f} s", file=sys.stderr)
    return 0 if not stats["lost"] else 1
