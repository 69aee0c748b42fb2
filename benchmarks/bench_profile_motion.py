"""Speed of the exact kinematic motion with real profiles (issue 8).

Run:  python benchmarks/bench_profile_motion.py
Prints the best wall time of several repeats, measured in this one run (the
machine is shared and noisy: only same-run ratios mean anything), for

- one exact wavelength at one amplitude (3 mm) for S1002 on 60E1 at 1:40
  (target <= 5 ms), beside the bicone's closed-form quadrature and the
  same bicone through the profile machinery;
- a 20-period trajectory sampled at 2001 times with the contact at every
  sample (target <= 10 ms), beside the bicone's own simulate().

Beside each S1002 figure, the same computation by the previous algorithm
(kept in the core as the reference of the fast path, with the same
results to the last bit as before it: the half orbit integrated a second
time for the samples, the contact followed by the nested roll / Yb / delta
iterations alone), timed in the same run.  It shares the global scan, made
cheaper meanwhile, so the ratio understates the gain over the old code.

It also prints the table of wavelength and tan gamma_e against amplitude:
exact 3D, EN 15302 and Klingel's formula with the nominal conicity 1:40.
"""
import math
import time

import numpy as np

import wheelset
from wheelset import _core, profiles


def best(f, repeat=7):
    t = math.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        f()
        t = min(t, time.perf_counter() - t0)
    return t


def main():
    ws = wheelset.Wheelset.from_profiles(profiles.s1002(), profiles.rail_60e1(),
                                         inclination=1 / 40)
    b = wheelset.Wheelset(alpha=math.atan(1 / 40), d0=ws.e0, R0=ws.r0, r=0.3)
    pb = b.as_profiles()
    ym, v = 3e-3, 30.0

    t_s = best(lambda: ws.wavelength(ym))
    t_slow = best(lambda: _core.ywavelength(ws._pair, np.array([ym]), 1e-10, 1e-13, 1000, 0, 1))
    t_bq = best(lambda: b.wavelength(y_max=ym))
    t_bp = best(lambda: pb.wavelength(ym))
    print("one exact wavelength at y_max = 3 mm (best of 7)")
    print(f"  S1002/60E1 1:40, 3D with jumps     {1e3 * t_s:8.3f} ms   (target <= 5 ms)")
    print(f"  the same, previous algorithm       {1e3 * t_slow:8.3f} ms   "
          f"(previous / now = {t_slow / t_s:.2f})")
    print(f"  bicone 1:40 through as_profiles()  {1e3 * t_bp:8.3f} ms")
    print(f"  bicone 1:40 closed-form quadrature {1e3 * t_bq:8.3f} ms   "
          f"(S1002 / quadrature = {t_s / t_bq:.1f})")

    lam = ws.wavelength(ym)
    t = np.linspace(0, 20 * lam / v, 2001)
    t_tr = best(lambda: ws.simulate(ym, 0.0, v, t))
    t_core = best(lambda: _core.ysimulate(ws._pair, ym, 0.0, v * t, 1e-10, 1e-13, 100000))
    t_trs = best(lambda: _core.ysimulate(ws._pair, ym, 0.0, v * t, 1e-10, 1e-13, 100000, 0, 1))
    # the same span over 20.37 periods: no two samples at one place on the orbit
    t2 = np.linspace(0, 20.37 * lam / v, 2001)
    t_tr2 = best(lambda: ws.simulate(ym, 0.0, v, t2))
    t_trs2 = best(lambda: _core.ysimulate(ws._pair, ym, 0.0, v * t2, 1e-10, 1e-13, 100000, 0, 1))
    lamb = b.wavelength(y_max=ym)
    psi_b = b.orbit_info(y_max=ym).psi_max
    tb = np.linspace(0, 20 * lamb / v, 2001)
    t_btr = best(lambda: b.simulate(psi_b, 0.0, (0, tb[-1]), v, t_eval=tb))
    t_bptr = best(lambda: pb.simulate(ym, 0.0, v, tb))
    tr = ws.simulate(ym, 0.0, v, t)
    print("20-period trajectory, 2001 samples with the contact at each (best of 7)")
    print(f"  S1002/60E1 1:40 ({tr.jump_t.size} contact jumps)  {1e3 * t_tr:8.3f} ms   "
          "(target <= 10 ms)")
    print(f"    of which the core                  {1e3 * t_core:8.3f} ms")
    print(f"    the core, previous algorithm       {1e3 * t_trs:8.3f} ms   "
          f"(previous / now = {t_trs / t_core:.2f})")
    print(f"  over 20.37 periods (2001 distinct)   {1e3 * t_tr2:8.3f} ms")
    print(f"    the core, previous algorithm       {1e3 * t_trs2:8.3f} ms")
    print(f"  bicone through as_profiles()         {1e3 * t_bptr:8.3f} ms")
    print(f"  bicone Wheelset.simulate (DOP853)    {1e3 * t_btr:8.3f} ms   "
          f"(S1002 / bicone = {t_tr / t_btr:.1f})")

    amps = np.array([1e-3, 2e-3, 3e-3, 4e-3])
    lam_x = np.array([ws.wavelength(a) for a in amps])
    tg_x = ws.equivalent_conicity(amps, method="exact")
    tg_en = ws.equivalent_conicity(amps)
    lam_en = ws.wavelength_en15302(amps)
    h = 1 / 40
    lam_k = 2 * math.pi * math.sqrt(ws.r0 * ws.e0 / h)
    print("\nS1002/60E1 at 1:40: wavelength [m] and tan gamma_e against amplitude")
    print("  y_max   lambda exact  lambda EN15302  lambda Klingel  tan_ge exact  tan_ge EN15302"
          "  exact/EN")
    for a, lx, le, tx, te in zip(amps, lam_x, lam_en, tg_x, tg_en):
        print(f"  {1e3 * a:3.0f} mm  {lx:12.4f}  {le:14.4f}  {lam_k:14.4f}  {tx:12.4f}  "
              f"{te:14.4f}  {tx / te:8.4f}")


if __name__ == "__main__":
    main()
