"""Fleet throughput: wheelsets per second on 1 thread, 2 threads and a
2-worker Dask LocalCluster, with the time per wheelset by stage (read, fit,
contact table, EN 15302 conicity, exact 3D wavelength at 3 mm, dimensions)
and the share of the CPU time spent holding the GIL.

    python benchmarks/bench_fleet.py [--n 2000] [--folder DIR] [--no-dask] [--probe 200]

Writes a synthetic fleet (wheelset._fleetgen: S1002 with hollow wear, flange
wear and measurement noise, SIMPACK and CSV files) once, then evaluates all of
it three times, each into a fresh CSV, and prints the rates and their ratios
from this one run, the wall and CPU time of each stage, and how many cores
the threads kept busy (on a shared machine the ratio of the rates is bounded
by the idle cores, not the code).  The stage times are summed over the
wheelsets of the 1-thread run (in the threaded runs they overlap).

GIL probe (load-independent): a serial run over the first ``--probe``
wheelsets with every GIL-releasing function of the C core timed (CPU time
of the calling thread inside it), and each stage's CPU time counted over the
whole process (the threads a stage starts itself included).  The CPU time
outside those calls is Python holding the GIL: with two threads, at most
one can run it at a time: a share near 50 % caps 2 threads at 2x / 1 thread
= 1 / held, and well below that the cost is the hand-overs (a thread that
wants the GIL waits for the holder's next release or its 5 ms switch
interval).
"""
import argparse
import os
import shutil
import sys
import tempfile
import threading
import time

from wheelset import _core, _fleetgen, fleet

STAGES = ("read", "fit", "contact table", "conicity", "exact", "dimensions")
#: the C core's functions that run without the GIL (Py_BEGIN_ALLOW_THREADS in _core.c)
GIL_FREE = ("simulate", "simulate_many", "dense_eval", "profile_table", "en15302",
            "ycontact", "ywavelength", "ysimulate", "wheel_dims")


def run(pairs, folder, label, **kw):
    out = os.path.join(folder, f"results-{label.replace(' ', '-')}.csv")
    if os.path.exists(out):
        os.remove(out)
    st = {}
    t0, c0 = time.perf_counter(), time.process_time()
    tab = fleet.evaluate(pairs, out=out, progress=False, stats=st, **kw)
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    n_err = sum(1 for e in tab["error"] if e)
    # CPU seconds of this process per wall second: how many cores the threads
    # kept busy (the cluster's work is in its worker processes, not counted)
    busy = "" if "client" in kw else f", {cpu / wall:.2f} cores busy"
    print(f"{label:<22} {len(pairs) / wall:8.2f} wheelsets/s   ({wall:7.1f} s, "
          f"{n_err} error rows{busy})", flush=True)
    return len(pairs) / wall, st, tab


def gil_probe(pairs):
    """Serial run with the GIL-free C calls timed: (stats, seconds inside
    them per function, process CPU seconds)."""
    inside = {}
    lock = threading.Lock()
    saved = {}

    def timed(name, f):
        def g(*a, **k):
            c0 = time.thread_time()
            try:
                return f(*a, **k)
            finally:
                dt = time.thread_time() - c0
                with lock:
                    inside[name] = inside.get(name, 0.0) + dt
        return g

    for name in GIL_FREE:
        if hasattr(_core, name):
            saved[name] = getattr(_core, name)
            setattr(_core, name, timed(name, saved[name]))
    fleet._Clock.cpu_clock = staticmethod(time.process_time)
    st = {}
    try:
        c0 = time.process_time()
        fleet.evaluate(pairs, workers=1, progress=False, stats=st)
        cpu = time.process_time() - c0
    finally:
        fleet._Clock.cpu_clock = staticmethod(time.thread_time)
        for name, f in saved.items():
            setattr(_core, name, f)
    return st, inside, cpu


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=2000, help="wheelsets (default 2000)")
    ap.add_argument("--folder", default=None, help="where to write the fleet (default: temp)")
    ap.add_argument("--no-dask", action="store_true", help="skip the LocalCluster run")
    ap.add_argument("--probe", type=int, default=200,
                    help="wheelsets of the serial GIL probe (default 200; 0: none)")
    args = ap.parse_args(argv)
    folder = args.folder or tempfile.mkdtemp(prefix="wheelset-bench-fleet-")
    os.makedirs(folder, exist_ok=True)
    t0 = time.perf_counter()
    manifest = _fleetgen.write_fleet(os.path.join(folder, "fleet"), args.n, seed=1)
    print(f"{args.n} synthetic wheelsets written in {time.perf_counter() - t0:.1f} s "
          f"({folder}); {os.cpu_count()} cores, load average "
          f"{', '.join(f'{x:.2f}' for x in os.getloadavg())}", flush=True)
    pairs = fleet.read_manifest(manifest)
    try:
        r1, st1, t1 = run(pairs, folder, "1 thread", workers=1)
        r2, _, t2 = run(pairs, folder, "2 threads", workers=2)
        rates = {"1 thread": r1, "2 threads": r2}
        if not args.no_dask:
            try:
                from distributed import Client, LocalCluster
            except ImportError:
                print("dask.distributed not installed: no LocalCluster run")
            else:
                with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=":0", silence_logs=40) as cluster, \
                        Client(cluster) as client:
                    # a standing cluster has the package imported: not part of the job
                    client.run(__import__, "wheelset.fleet")
                    rd, _, td = run(pairs, folder, "LocalCluster 2x1", client=client)
                rates["LocalCluster 2x1"] = rd
                same = all((a == b) or (a != a and b != b) for c, _ in fleet.COLUMNS
                           for a, b in zip(t1[c], td[c]))
                print(f"cluster results identical to the 1-thread run: {same}")
        same2 = all((a == b) or (a != a and b != b) for c, _ in fleet.COLUMNS
                    for a, b in zip(t1[c], t2[c]))
        print(f"2-thread results identical to the 1-thread run: {same2}")
        print(f"2 threads / 1 thread: {r2 / r1:.2f}x")
        if "LocalCluster 2x1" in rates:
            print(f"LocalCluster / 2 threads: {rates['LocalCluster 2x1'] / r2:.2f}")
        print(f"load average after the runs: "
              f"{', '.join(f'{x:.2f}' for x in os.getloadavg())}")
        n_ok = max(1, st1["evaluated"])
        total = sum(st1[s] for s in STAGES)
        total_cpu = sum(st1[s + " cpu"] for s in STAGES)
        print(f"time per wheelset (1 thread, mean over {n_ok}), wall and CPU of the "
              "evaluating thread:")
        for s in STAGES:
            print(f"  {s:<14} {1e3 * st1[s] / n_ok:8.1f} ms {1e3 * st1[s + ' cpu'] / n_ok:8.1f}"
                  f" ms CPU ({100 * st1[s + ' cpu'] / total_cpu:4.1f} % of the CPU)")
        print(f"  {'total':<14} {1e3 * total / n_ok:8.1f} ms {1e3 * total_cpu / n_ok:8.1f} ms "
              f"CPU; wall per wheelset {1e3 * st1['wall'] / n_ok:.1f} ms (rest: writing)")
        if args.probe > 0:
            sub = pairs[:args.probe]
            st, inside, cpu = gil_probe(sub)
            m = max(1, st["evaluated"])
            free = sum(inside.values())
            print(f"GIL probe (serial, {m} wheelsets; CPU of the whole process per wheelset):")
            for s in STAGES:
                print(f"  {s:<14} {1e3 * st[s + ' cpu'] / m:8.2f} ms CPU")
            print(f"  {'all':<14} {1e3 * cpu / m:8.2f} ms CPU, of which "
                  f"{1e3 * free / m:.2f} ms in GIL-free C calls ("
                  + ", ".join(f"{k} {1e3 * v / m:.2f}" for k, v in sorted(inside.items()))
                  + ")")
            held = (cpu - free) / cpu
            print(f"  GIL held: {1e3 * (cpu - free) / m:.2f} ms per wheelset = {100 * held:.1f} %"
                  " of the CPU")
    finally:
        if args.folder is None:
            shutil.rmtree(folder, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
