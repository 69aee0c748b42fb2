"""python -m wheelset reference / compare: formats, exit codes, one-line errors, atomic writes."""
import json
import os
import subprocess
import sys

import numpy as np
import pytest

import wheelset
from wheelset import _cli
from wheelset.mbs import read_table


def run(args, capsys):
    rc = _cli.main(args)
    out, err = capsys.readouterr()
    return rc, out, err


def one_line_error(err, *words):
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert "Traceback" not in err
    for w in words:
        assert w in err, (w, err)


@pytest.mark.parametrize("ext", ["csv", "npz", "json"])
def test_reference_formats_and_compare(tmp_path, capsys, ext):
    p = tmp_path / f"ref.{ext}"
    rc, out, err = run(["reference", "--out", str(p), "--conicity", "0.1", "--periods", "6",
                        "--speed", "40"], capsys)
    assert rc == 0 and out.strip() == str(p)
    tab = read_table(p)
    for c in ("t", "x", "y", "z", "psi", "theta", "phi"):
        assert c in tab.columns
    m = tab.metadata
    assert m["wheelset_version"] == wheelset.__version__
    assert m["v"] == 40.0 and m["geometry"]["h"] == pytest.approx(0.1)
    assert m["units"]["y"] == "m" and m["columns"][0] == "t"
    g = wheelset.standard_gauge(0.1)
    assert tab["t"][-1] == pytest.approx(6 * g.wavelength(y_max=3e-3) / 40, rel=1e-12)
    assert [n for n in os.listdir(tmp_path)] == [p.name]
    # compare: geometry from the metadata, all pass
    rc, out, err = run(["compare", str(p)], capsys)
    assert rc == 0, out + err
    assert "verdict: PASS" in out and "wavelength error" in out


def test_reference_csv_header(tmp_path, capsys):
    p = tmp_path / "r.csv"
    assert run(["reference", "--out", str(p), "--psi0", "0.002", "--periods", "3"], capsys)[0] == 0
    lines = p.read_text().splitlines()
    comments = [s for s in lines if s.startswith("#")]
    assert all(": " in s for s in comments)
    header = lines[len(comments)]
    assert header == "t,x,y,z,psi,theta,phi"
    assert float(lines[len(comments) + 1].split(",")[4]) == 0.002


def test_reference_y0(tmp_path, capsys):
    p = tmp_path / "r.json"
    assert run(["reference", "--out", str(p), "--y0", "0.002", "--periods", "2"], capsys)[0] == 0
    d = json.loads(p.read_text())
    assert d["columns"]["y"][0] == pytest.approx(0.002, rel=1e-12)
    assert d["metadata"]["initial_state"]["psi0"] == 0.0


def _bad_euler_file(path):
    g = wheelset.standard_gauge(0.2)
    v, T = 30.0, float(g.period(30.0))
    dt = T / 80
    p, q = 0.0, float(g.orbit_info(y_max=2e-3).theta_max)
    rows = []
    for i in range(int(10 * T / dt)):
        y, _ = g.position(p, q)
        rows.append((i * dt, 1e3 * float(y), p))
        a, b, _ = g.rates(p, q, v)
        p, q = p + dt * a, q + dt * b
    with open(path, "w") as f:
        f.write("# produced by: explicit Euler\n# units: psi=rad\nt,y[mm],psi\n")
        for r in rows:
            f.write("%.12g,%.12g,%.12g\n" % r)


def test_compare_fails_with_exit_1(tmp_path, capsys):
    p = tmp_path / "euler.csv"
    _bad_euler_file(p)
    js, png = tmp_path / "res.json", tmp_path / "res.png"
    rc, out, err = run(["compare", str(p), "--conicity", "0.2", "--speed", "30",
                        "--json", str(js), "--plot", str(png)], capsys)
    assert rc == 1, err
    assert "FAIL" in out and "amplitude growth" in out
    res = json.loads(js.read_text())
    assert res["passed"] is False and res["growth_per_cycle"] > 0.05
    pytest.importorskip("matplotlib")
    assert png.read_bytes()[:4] == b"\x89PNG"
    # a loose tolerance makes it pass
    rc, out, err = run(["compare", str(p), "--conicity", "0.2", "--speed", "30",
                        "--tol-growth", "0.5", "--tol-phase", "90", "--tol-amplitude", "0.2"],
                       capsys)
    assert rc == 0, out


@pytest.mark.parametrize("content, words", [
    (None, ["no such file"]),
    ("", ["header"]),
    ("t,y,psi\n0,1,abc\n", ["line 2", "abc"]),
    ("t,y\n0,0\n1,1\n", ["missing column", "psi"]),
    ("t,y,psi\n0,1\n", ["line 2", "fields"]),
    ("# units: y=furlong\nt,y,psi\n0,0,0\n", ["unit", "furlong"]),
])
def test_compare_bad_files(tmp_path, capsys, content, words):
    p = tmp_path / "data.csv"
    if content is not None:
        p.write_text(content)
    rc, out, err = run(["compare", str(p), "--conicity", "0.2", "--speed", "30"], capsys)
    assert rc == 2
    one_line_error(err, *words)


def test_compare_units_misfit(tmp_path, capsys):
    p = tmp_path / "ref.csv"
    assert run(["reference", "--out", str(p), "--periods", "4"], capsys)[0] == 0
    rc, out, err = run(["compare", str(p), "--units", "y=km"], capsys)   # 3 m amplitude
    assert rc == 2
    one_line_error(err, "implausible", "units")


def test_compare_needs_geometry(tmp_path, capsys):
    p = tmp_path / "d.csv"
    t = np.linspace(0, 2, 400)
    np.savetxt(p, np.column_stack([t, 1e-3 * np.sin(20 * t), 1e-3 * np.cos(20 * t)]),
               delimiter=",", header="t,y,psi", comments="")
    rc, out, err = run(["compare", str(p), "--speed", "30"], capsys)
    assert rc == 2
    one_line_error(err, "geometry")


@pytest.mark.parametrize("args, words", [
    (["reference", "--out", "X/ref.csv", "--conicity", "0"], ["conicity"]),
    (["reference", "--out", "X/ref.csv", "--alpha", "1.6"], ["alpha"]),
    (["reference", "--out", "X/ref.txt"], [".csv, .npz or .json"]),
    (["reference", "--out", "X/no/dir/ref.csv"], ["does not exist"]),
    (["reference", "--out", "X/ref.csv", "--psi0", "2"], ["psi0"]),
    (["reference", "--out", "X/ref.csv", "--samples", "3"], ["samples"]),
    (["compare", "X/none.csv", "--conicity", "0.2", "--skip-cycles", "-1"], []),
    (["frobnicate"], ["invalid choice"]),
])
def test_cli_bad_input(tmp_path, capsys, args, words):
    args = [a.replace("X", str(tmp_path)) for a in args]
    rc, out, err = run(args, capsys)
    assert rc == 2
    one_line_error(err, *words)
    assert os.listdir(tmp_path) == []


def test_reference_output_is_directory(tmp_path, capsys):
    d = tmp_path / "d.csv"
    d.mkdir()
    rc, out, err = run(["reference", "--out", str(d)], capsys)
    assert rc == 2
    one_line_error(err, "directory")


def test_help_and_module_entry_point(capsys, tmp_path):
    assert _cli.main(["--help"]) == 0
    assert "report" in capsys.readouterr().out
    # run away from the source tree, so that the installed package is the one imported
    r = subprocess.run([sys.executable, "-m", "wheelset", "reference", "--out", "/nonexistent/x.csv"],
                       capture_output=True, text=True, timeout=60, cwd=tmp_path)
    assert r.returncode == 2
    assert len(r.stderr.strip().splitlines()) == 1 and "Traceback" not in r.stderr


def test_import_without_matplotlib(tmp_path):
    code = ("import sys; sys.modules['matplotlib'] = None\n"
            "import wheelset, wheelset.plot, wheelset.mbs, wheelset.report, wheelset._cli\n"
            "rc = wheelset._cli.main(['report', '--out', sys.argv[1], '--quiet'])\n"
            "sys.exit(10 + rc)\n")
    r = subprocess.run([sys.executable, "-c", code, str(tmp_path / "rep")], capture_output=True,
                       text=True, timeout=60, cwd=tmp_path)
    assert r.returncode == 12, r.stderr
    assert "matplotlib" in r.stderr and len(r.stderr.strip().splitlines()) == 1
    assert os.listdir(tmp_path) == []
