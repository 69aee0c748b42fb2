"""wheelset.compare, reference and the CLI with profile wheelsets (issue 8).

The passing record is integrated independently of the core's motion: SciPy's
solve_ivp on the public ``rates`` (a global contact search per call, so the
contact jumps are just discontinuities of the right-hand side), sampled
unevenly and with noise.  The failing records are the same motion with a
wavelength 3 % too long, or with an amplitude growing 1 % per cycle: each
must fail its own criterion.
"""
import json
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import wheelset
from wheelset import mbs
from wheelset import profiles as P
from wheelset._cli import main

V = 30.0

from test_profile_yaw import s1002  # noqa: F401,E402  (S1002/60E1 1:40, shared fixture)


@pytest.fixture(scope="module")
def brute_record(s1002):
    """(s, y, psi) of 6 periods from (3 mm, 0) by solve_ivp of the rates (v = 1: d/ds)."""
    def rhs(s, x):
        r = s1002.rates(x[0], x[1], 1.0)
        return [float(r[3]), float(r[0])]
    span = 6 * 8.8833
    sol = solve_ivp(rhs, (0.0, span), [3e-3, 0.0], method="DOP853", rtol=1e-9, atol=1e-12,
                    dense_output=True)
    assert sol.success
    rng = np.random.default_rng(8)
    s = np.sort(rng.uniform(0.0, span, 1500))
    s[0] = 0.0
    y, psi = sol.sol(s)
    return s, y, psi


def _table(s, y, psi, noise=0.0, seed=1):
    rng = np.random.default_rng(seed)
    return {"t": s / V, "x": s, "y": y + noise * 3e-3 * rng.standard_normal(s.size),
            "psi": psi + noise * 2.4e-3 * rng.standard_normal(s.size)}


def test_independent_record_passes(s1002, brute_record):
    s, y, psi = brute_record
    res = wheelset.compare(_table(s, y, psi, noise=1e-3), s1002)
    assert res.passed, res.summary()
    assert abs(res.wavelength_error) < 1e-3
    assert res.n_cycles >= 4
    assert abs(res.criterion("phase").value) < 1.0
    assert "profiles" in res.summary() and res.to_dict()["geometry"]["e0"] == s1002.e0


def test_wavelength_3_percent_off_fails_wavelength(s1002, brute_record):
    s, y, psi = brute_record
    res = wheelset.compare(_table(1.03 * s, y, psi), s1002)
    assert not res.passed
    w = res.criterion("wavelength")
    assert w.passed is False and abs(w.value - 0.03) < 2e-3
    assert res.criterion("amplitude growth").passed is True


def test_growing_amplitude_fails_growth(s1002, brute_record):
    s, y, psi = brute_record
    grow = 1.01 ** (s / 8.8833)
    res = wheelset.compare(_table(s, y * grow, psi * grow), s1002)
    assert not res.passed
    g = res.criterion("amplitude growth")
    assert g.passed is False and abs(g.value - 0.01) < 2e-3
    assert res.criterion("yaw/lateral").passed is True


def test_wrong_profiles_fail(brute_record):
    s, y, psi = brute_record
    other = wheelset.Wheelset.from_profiles(P.s1002(), P.rail_60e1(), inclination=1 / 20)
    res = wheelset.compare(_table(s, y, psi), other)
    assert not res.passed and res.criterion("wavelength").passed is False


def test_reference_roundtrip_and_columns(s1002, tmp_path):
    data, meta = mbs.reference_trajectory(s1002, V, periods=5, y_max=2e-3)
    for c in ("t", "x", "y", "psi", "roll", "z", "rolling_radius_left", "shift_right",
              "contact_angle_left", "wheel_lateral_right"):
        assert c in data and data[c].shape == data["t"].shape
    assert meta["orbit"]["jumps_per_period"] == 4
    assert abs(meta["orbit"]["wavelength"] - float(s1002.wavelength(2e-3))) < 1e-7
    # the roll column is the contact's roll at each pose, and no slip at rest
    roll, z = s1002.position(data["y"][::50], data["psi"][::50])
    assert np.max(np.abs(roll - data["roll"][::50])) < 1e-12
    assert abs(data["y"][0] - 2e-3) < 1e-15 and data["psi"][0] == 0.0
    with pytest.raises(ValueError, match="theta0"):
        mbs.reference_trajectory(s1002, V, theta0=1e-3)
    with pytest.raises(ValueError, match="equilibrium"):
        mbs.reference_trajectory(s1002, V, y0=0.0, psi0=0.0)
    with pytest.raises(ValueError, match="flange"):
        mbs.reference_trajectory(s1002, V, y_max=0.015)


def _run(argv, capsys):
    rc = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return rc, out, err


def test_cli_reference_then_compare(tmp_path, capsys):
    ref = tmp_path / "ref.csv"
    rc, out, err = _run(["reference", "--wheel", "S1002", "--rail", "60E1", "--inclination",
                         "1/40", "--periods", "6", "-o", ref], capsys)
    assert rc == 0, err
    # the file's metadata names the profiles: compare needs no options
    rc, out, err = _run(["compare", ref], capsys)
    assert rc == 0, out + err
    assert "verdict: PASS" in out
    rc, out, err = _run(["compare", ref, "--wheel", "S1002", "--rail", "60E1",
                         "--inclination", "1:20", "--json", tmp_path / "r.json"], capsys)
    assert rc == 1 and "verdict: FAIL" in out
    assert json.loads((tmp_path / "r.json").read_text())["passed"] is False


@pytest.mark.parametrize("argv, match", [
    (["compare", "missing.csv", "--wheel", "S1002"], "no such file"),
    (["compare", "REF", "--inclination", "40"], "--inclination must be a slope"),
    (["compare", "REF", "--inclination", "1/0"], "--inclination must be a slope"),
    (["compare", "REF", "--wheel", "S1002", "--conicity", "0.2"], "not both"),
    (["reference", "-o", "x.csv", "--rail", "60E1", "--d0", "0.75"], "not both"),
    (["reference", "-o", "x.csv", "--wheel", "S1003"], "neither a built-in profile"),
    (["reference", "-o", "x.csv", "--wheel", "S1002", "--theta0", "1e-3"], "--theta0"),
    (["reference", "-o", "x.csv", "--wheel", "S1002", "--y-max", "0.015"], "flange"),
])
def test_cli_mistakes_exit_2_with_one_line(argv, match, tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    ref = tmp_path / "REF"
    ref.write_text("t,y,psi\n" + "\n".join(f"{i * 0.01},{1e-3 * math.sin(i / 10)},0" for i in
                                            range(100)))
    rc, out, err = _run(argv, capsys)
    assert rc == 2
    lines = err.strip().splitlines()
    assert len(lines) == 1 and match in lines[0], err
    assert not (tmp_path / "x.csv").exists()


def test_bicone_compare_unchanged():
    g = wheelset.standard_gauge(0.2)
    oi = g.orbit_info(y_max=0.003)
    t = np.linspace(0, 6 * float(g.period(V, y_max=0.003)), 1200)
    tr = g.simulate(0.0, float(oi.theta_max), (t[0], t[-1]), V, t_eval=t)
    res = wheelset.compare(tr, g, v=V)
    assert res.passed and "h=0.2" in res.summary()
    assert set(res.to_dict()["geometry"]) == {"alpha", "d0", "R0", "r"}
    with pytest.raises(TypeError, match="ProfileWheelset"):
        wheelset.compare(tr, "S1002", v=V)


def test_compare_takes_a_profile_trajectory(s1002):
    t = np.linspace(0.0, 6 * float(s1002.period(V, 2e-3)), 1500)
    tr = s1002.simulate(2e-3, 0.0, V, t)
    res = wheelset.compare(tr, s1002)
    assert res.passed, res.summary()
    # the roll came along (the bicone Trajectory's name theta) and was judged
    assert res.criterion("roll").passed is True
