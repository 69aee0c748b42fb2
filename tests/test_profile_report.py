"""The report's real-profile section and its command-line options."""
import math

import numpy as np
import pytest

pytest.importorskip("matplotlib")

import wheelset
from wheelset import _cli, profiles
from wheelset._profile_report import conicity_table


def one_line_error(err, *words):
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert "Traceback" not in err
    for w in words:
        assert w in err, (w, err)


def test_conicity_table_matches_the_method():
    ws = wheelset.Wheelset.from_profiles(profiles.s1002(), profiles.rail_60e1())
    rows = conicity_table(ws, (1, 3))
    assert [r[0] for r in rows] == [1, 3]
    assert rows[1][1] == pytest.approx(float(ws.equivalent_conicity(3e-3)), rel=1e-12)
    # a bicone: EN 15302's linear 2D value h d / (d - h z0) at small amplitude
    g = wheelset.Wheelset(alpha=math.atan(0.1), d0=0.75, R0=0.46, r=0.3)
    (a, t, note), = conicity_table(g.as_profiles(), (0.1,))
    assert t == pytest.approx(g.h * g.d / (g.d - g.h * g.z0), rel=1e-6) and note == ""


def test_report_with_profile_files(tmp_path, capsys):
    """--wheel FILE --rail FILE --inclination: the section follows the files."""
    wf, rf = tmp_path / "w.prw", tmp_path / "r.prr"
    profiles.write_simpack(profiles.s1002(), wf)
    profiles.write_simpack(profiles.rail_60e1(), rf)
    out = tmp_path / "rep"
    rc = _cli.main(["report", "--out", str(out), "--quiet", "--wheel", str(wf), "--rail",
                    str(rf), "--inclination", "1:20"])
    assert rc == 0, capsys.readouterr().err
    md = (out / "report.md").read_text()
    assert "w.prw / r.prr 1:20" in md
    ws = wheelset.Wheelset.from_profiles(profiles.read_wheel(wf), profiles.read_rail(rf),
                                         inclination=1 / 20)
    t3 = float(ws.equivalent_conicity(3e-3))
    assert f"| 3 | {t3:.4f} |" in md
    for f in ("profile_contact_points_0.png", "profile_functions_0.png", "profile_conicity.png"):
        assert (out / f).read_bytes()[:4] == b"\x89PNG"


@pytest.mark.parametrize("args, words", [
    (["--wheel", "no-such-file.prw"], ["profile file not found", "no-such-file.prw"]),
    (["--inclination", "1/0"], ["--inclination", "slope"]),
    (["--inclination", "40"], ["--inclination", "[0, 0.2]"]),
    (["--gauge", "1.2"], ["cannot place the profiles", "flange_back"]),
    (["--rail", "S1002"], ["--rail S1002", "built-in profile (60E1)"]),
    (["--wheel", "{junk}"], ["cannot read the profile"]),
])
def test_report_profile_bad_input(tmp_path, capsys, args, words):
    junk = tmp_path / "junk.csv"
    junk.write_text("# units: mm\nthis is, not a profile\n")
    args = [a.replace("{junk}", str(junk)) for a in args]
    rc = _cli.main(["report", "--out", str(tmp_path / "rep"), "--quiet"] + args)
    assert rc == 2
    one_line_error(capsys.readouterr().err, *words)
    assert not (tmp_path / "rep").exists()


def test_amplitude_sweep_ends_where_the_flange_takes_over():
    # The report's exact curves run up to the largest amplitude with an exact
    # orbit.  Independently of the 3D motion, the zero-yaw contact geometry
    # says where the orbit would have to run on a flange (contact angle above
    # 45 degrees): the sweep must stop at the last step before that.
    from wheelset._profile_report import _amplitude_sweep
    ws = wheelset.Wheelset.from_profiles(profiles.s1002(), profiles.rail_60e1(),
                                         inclination=1 / 40)
    rows, why = _amplitude_sweep(ws, step_mm=0.25, start_mm=5.5, stop_mm=8.0)
    a_last = rows[-1]["a"]
    y = np.linspace(-a_last, a_last, 2001) * 1e-3
    assert not ws.contact_geometry(y).flange.any()
    y_next = np.linspace(0, a_last + 0.25, 2001) * 1e-3
    assert ws.contact_geometry(y_next).flange.any()
    assert "flange" in why
    # every row carries the exact and the EN 15302 values
    assert all(r["lam"] > 0 and r["t_en"] > 0 for r in rows)
