"""wheelset.compare against synthetic MBS-like data with known defects."""
import math

import numpy as np
import pytest

import wheelset
from wheelset.mbs import ComparisonResult, compare, read_table, reference_trajectory, theta_from_y

V = 30.0
G = wheelset.standard_gauge(0.2)
Y_AMP = 3e-3
OI = G.orbit_info(y_max=Y_AMP)
T = float(G.period(V, y_max=Y_AMP))
N_CYC = 12


def exact_data(rng, n=3000, noise=0.01, uneven=True):
    t = np.sort(rng.uniform(0, N_CYC * T, n)) if uneven else np.linspace(0, N_CYC * T, n)
    t[0] = 0.0
    tr = G.simulate(0.0, float(OI.theta_max), (0, N_CYC * T), V, t_eval=t)
    return dict(t=t, y=tr.y + noise * Y_AMP * rng.standard_normal(n),
                psi=tr.psi + noise * float(OI.psi_max) * rng.standard_normal(n))


def stepped(steps_per_period=60, implicit=False):
    """Explicit Euler (grows) or backward Euler by fixed-point iteration (decays) on the rates."""
    dt = T / steps_per_period
    n = int(round(N_CYC * T / dt))
    p, q = 0.0, float(OI.theta_max)
    P, Q = [p], [q]
    for _ in range(n):
        if implicit:
            pn, qn = p, q
            for _ in range(5):
                a, b, _ = G.rates(pn, qn, V)
                pn, qn = p + dt * a, q + dt * b
            p, q = pn, qn
        else:
            a, b, _ = G.rates(p, q, V)
            p, q = p + dt * a, q + dt * b
        P.append(p)
        Q.append(q)
    P, Q = np.array(P), np.array(Q)
    y, _ = G.position(P, Q)
    return dict(t=np.arange(n + 1) * dt, y=y, psi=P, theta=Q)


def test_exact_noisy_uneven_passes():
    rng = np.random.default_rng(0)
    r = compare(exact_data(rng), G, v=V)
    assert isinstance(r, ComparisonResult)
    assert r.passed, r.summary()
    assert r.n_cycles >= 10
    assert abs(r.wavelength_error) < 1e-3
    assert abs(r.growth_per_cycle) < 5e-4
    assert np.allclose(r.cycles["y_amplitude"], Y_AMP, rtol=5e-3)
    assert np.allclose(r.cycles["wavelength_exact"], float(OI.wavelength), rtol=1e-7)


def test_exact_clean_is_exact():
    rng = np.random.default_rng(1)
    r = compare(exact_data(rng, noise=0.0, uneven=False), G, v=V)
    assert r.passed
    assert abs(r.wavelength_error) < 1e-8
    assert abs(r.growth_per_cycle) < 1e-8
    assert np.nanmax(np.abs(r.cycles["phase_drift_deg"])) < 0.05


def test_explicit_euler_growth_detected():
    r = compare(stepped(60), G, v=V)
    assert not r.passed
    c = r.criterion("amplitude growth")
    assert c.passed is False and c.value > 10 * r.tolerances["growth"]
    # explicit Euler on an oscillator grows by about exp(2 pi^2 / N) per cycle
    assert r.growth_per_cycle == pytest.approx(math.expm1(2 * math.pi ** 2 / 60), rel=0.2)


def test_damped_scheme_decay_detected():
    r = compare(stepped(60, implicit=True), G, v=V)
    c = r.criterion("amplitude growth")
    assert c.passed is False and c.value < -10 * r.tolerances["growth"]
    assert r.growth_per_cycle == pytest.approx(-(1 - math.exp(-2 * math.pi ** 2 / 60)), rel=0.2)


def test_klingel_model_wavelength_error():
    wk = float(G.omega_klingel(V))
    t = np.linspace(0, N_CYC * T, 3000)
    y = Y_AMP * np.cos(wk * t)
    psi = -Y_AMP * wk * np.sin(wk * t) / V     # psi = y' / v
    r = compare(dict(t=t, y=y, psi=psi), G, v=V)
    assert not r.passed
    expected = 1 / G.klingel_ratio() - 1       # lambda_K / lambda - 1 = 1/sqrt(1-l) - 1 ~ l/2
    assert expected == pytest.approx(G.l / 2, rel=0.1)
    assert r.wavelength_error > 0
    assert r.wavelength_error == pytest.approx(expected, rel=0.1)
    assert r.criterion("wavelength").passed is False
    assert r.criterion("phase").value > 0       # Klingel lags the exact motion


def test_varying_speed_with_x_passes():
    rng = np.random.default_rng(2)
    S = N_CYC * float(OI.wavelength)
    s = np.linspace(0, S, 5000)
    tr = G.simulate(0.0, float(OI.theta_max), (0, S), 1.0, t_eval=s)   # v = 1: t is distance
    a = 0.02                                   # speed rises from 30 to ~36 m/s
    t = (-1 + np.sqrt(1 + 2 * a * s / V)) / a
    idx = np.sort(rng.choice(len(s), 3000, replace=False))
    idx[0] = 0
    d = dict(t=t[idx], x=s[idx], y=tr.y[idx] + 0.01 * Y_AMP * rng.standard_normal(len(idx)),
             psi=tr.psi[idx] + 0.01 * float(OI.psi_max) * rng.standard_normal(len(idx)))
    r = compare(d, G)
    assert r.passed, r.summary()
    # without x, v*t would be wrong
    d.pop("x")
    assert not compare(d, G, v=V).passed


def test_start_transient_skipped():
    rng = np.random.default_rng(3)
    d = exact_data(rng, noise=0.002)
    # a start transient: the first 1.3 periods run 8 % slow in the other code
    m = d["t"] < 1.3 * T
    tt = d["t"].copy()
    tt[m] = tt[m] * 1.08
    tt[~m] = tt[~m] + 0.08 * 1.3 * T
    d["t"] = tt
    r = compare(d, G, v=V)
    assert r.skipped_cycles >= 1
    assert r.criterion("wavelength").passed
    r0 = compare(d, G, v=V, skip_cycles=0)
    assert not r0.criterion("wavelength").passed


def test_units_in_names_and_metadata(tmp_path):
    rng = np.random.default_rng(4)
    d = exact_data(rng, noise=0.0)
    p = tmp_path / "mm.csv"
    with open(p, "w") as f:
        f.write("# code: somebody's MBS\n")
        f.write("time,y[mm],yaw (deg)\n")
        for a, b, c in zip(d["t"], 1e3 * d["y"], np.degrees(d["psi"])):
            f.write(f"{a:.10g},{b:.10g},{c:.10g}\n")
    assert compare(p, G, v=V).passed
    p2 = tmp_path / "units.csv"
    with open(p2, "w") as f:
        f.write("# units: y=mm, psi=mrad\n")
        f.write("t y psi\n")
        for a, b, c in zip(d["t"], 1e3 * d["y"], 1e3 * d["psi"]):
            f.write(f"{a:.10g} {b:.10g} {c:.10g}\n")
    assert compare(p2, G, v=V).passed
    tab = read_table(p2)
    assert np.allclose(tab["y"], d["y"], rtol=1e-8, atol=1e-14)


def test_reference_roundtrip(tmp_path):
    data, meta = reference_trajectory(G, v=V, periods=5)
    from wheelset.mbs import write_table
    for ext in ("csv", "npz", "json"):
        p = tmp_path / f"ref.{ext}"
        write_table(str(p), data, meta)
        tab = read_table(p)
        assert tab.metadata["geometry"]["alpha"] == G.alpha
        assert np.allclose(tab["y"], data["y"], rtol=0, atol=1e-15)
        assert compare(tab, G).passed


def test_theta_from_y():
    th = 3e-4
    y, _ = G.position(1e-3, th)
    assert theta_from_y(G, 1e-3, float(y)) == pytest.approx(th, rel=1e-10)


@pytest.mark.parametrize("mutate, word", [
    (lambda d: d.pop("psi"), "psi"),
    (lambda d: d.update(y=d["y"] * 1e3), "units"),      # y in mm read as m: 3 m amplitude
    (lambda d: d.update(psi=np.degrees(d["psi"]) * 1e3), "psi"),
    (lambda d: d.update(t=d["t"][:20], y=d["y"][:20], psi=d["psi"][:20]), "samples"),
    (lambda d: d.update(y=np.zeros_like(d["y"])), "zero"),
])
def test_bad_input(mutate, word):
    d = exact_data(np.random.default_rng(5), noise=0.0)
    mutate(d)
    with pytest.raises(ValueError, match=word):
        compare(d, G, v=V)


def test_needs_speed_without_x():
    d = exact_data(np.random.default_rng(6))
    with pytest.raises(ValueError, match="speed"):
        compare(d, G)
