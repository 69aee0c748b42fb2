"""Speed of the bicone's API on profile wheelsets (orbit, phase_portrait,
linearise, equilibrium, compare) for S1002 on 60E1 at 1:40.

Run:  python benchmarks/bench_profile_api.py
Prints the best wall time of several repeats, measured in this one run (the
machine is shared and noisy: only same-run ratios mean anything), each beside
the bicone's closed-form counterpart, and the speed-up of the phase portrait
on threads over one thread (the core releases the GIL in its wavelength and
motion).
"""
import math
import timeit

import numpy as np

import wheelset
from wheelset import mbs, profiles


def best(f, repeat=5):
    """Best wall time of ``repeat`` single calls [s]."""
    return min(timeit.repeat(f, number=1, repeat=repeat))


def main():
    ws = wheelset.Wheelset.from_profiles(profiles.s1002(), profiles.rail_60e1(),
                                         inclination=1 / 40)
    g = wheelset.Wheelset(alpha=math.atan(0.2), d0=0.75, R0=0.46, r=0.3)
    amps = np.linspace(1e-3, 4e-3, 8)

    def fresh_equilibrium():
        ws._equilibrium_cache = None
        ws.equilibrium()

    rows = [
        ("equilibrium (uncached)", best(fresh_equilibrium), None),
        ("orbit(256, y_max=3 mm)", best(lambda: ws.orbit(256, y_max=3e-3)),
         best(lambda: g.orbit(256, y_max=3e-3))),
        ("linearise(30)", best(lambda: ws.linearise(30.0)), best(lambda: g.linearise(30.0))),
    ]
    seq = best(lambda: ws.phase_portrait(amps, 256, workers=1), 3)
    thr = best(lambda: ws.phase_portrait(amps, 256, workers=2), 3)
    rows.append(("phase_portrait(8 amplitudes, 1 thread)", seq, None))
    rows.append(("phase_portrait(8 amplitudes, 2 threads)", thr, None))
    data, _ = mbs.reference_trajectory(ws, 30.0, periods=10)
    rows.append(("compare(10-period reference)", best(lambda: wheelset.compare(data, ws), 3),
                 None))
    print(f"{'S1002/60E1 1:40':<42} {'profiles':>12} {'bicone':>12}")
    for name, tp, tb in rows:
        print(f"{name:<42} {1e3 * tp:>10.2f} ms {'' if tb is None else f'{1e3 * tb:10.3f} ms':>12}")
    print(f"phase portrait on 2 threads: {seq / thr:.2f}x faster than on 1")


if __name__ == "__main__":
    main()
