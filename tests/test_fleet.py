"""wheelset.fleet and the synthetic fleet generator: rows against published
dimensions and the left/right mirror symmetry, error rows, resumable and
kill-safe output, threads and a two-process Dask cluster equal to the serial
run, the command line."""
import csv
import math
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

import wheelset
from wheelset import _profile_wheelset as _pw
from wheelset import _cli, fleet, profiles
from wheelset import _fleetgen as gen

N_FLEET = 4      # synthetic wheelsets of the shared fleet (about 0.7 s each)


def records(t):
    """The rows of a result table (DataFrame or structured array) as dicts."""
    names = [c for c, _ in fleet.COLUMNS]
    cols = [list(t[n]) for n in names]
    return [dict(zip(names, vals)) for vals in zip(*cols)]


def rows_equal(a, b, ordered=True):
    """Exact equality of two result tables (NaN equal to NaN), row by row."""
    ra, rb = records(a), records(b)
    if not ordered:
        ra, rb = sorted(ra, key=lambda r: r["id"]), sorted(rb, key=lambda r: r["id"])
    assert [r["id"] for r in ra] == [r["id"] for r in rb]
    for name, typ in fleet.COLUMNS:
        x, y = [r[name] for r in ra], [r[name] for r in rb]
        if typ is float:
            np.testing.assert_array_equal(np.array(x, float), np.array(y, float), err_msg=name)
        else:
            assert x == y, name


def head(t, n):
    return t.iloc[:n] if hasattr(t, "iloc") else t[:n]


@pytest.fixture(scope="module")
def synthetic(tmp_path_factory):
    """A fleet of N_FLEET worn wheelsets plus one with an unreadable file,
    and its serial evaluation."""
    folder = tmp_path_factory.mktemp("fleet")
    manifest = gen.write_fleet(str(folder), N_FLEET + 1, seed=7, bad=1)
    pairs = fleet.read_manifest(manifest)
    serial = fleet.evaluate(pairs, workers=1)
    return folder, manifest, pairs, serial


# ---------------------------------------------------------------- generator
def test_worn_profile_dimensions_follow_the_wear():
    """Flange wear moves the flank at the Sd point by exactly the wear; the
    hollow lowers the taping-line radius by hollow * cos^2(pi/2 * 5/30), by
    which the flange height grows (the tip is outside the hollow band)."""
    nominal = profiles.s1002()
    w = gen.worn_s1002(flange_wear=0.002)
    assert w.flange_thickness() == pytest.approx(nominal.flange_thickness() - 0.002, abs=1e-7)
    assert w.flange_height() == pytest.approx(0.028, abs=1e-9)
    h = gen.worn_s1002(hollow=0.0015)
    drop = 0.0015 * math.cos(0.5 * math.pi * 5 / 30) ** 2
    assert h.flange_height() == pytest.approx(0.028 + drop, abs=1e-7)
    assert float(np.interp(0.0, h.lateral, h.height)) == pytest.approx(0.0, abs=1e-12)


def test_noise_level_and_shape():
    rng = np.random.default_rng(3)
    clean = gen.worn_s1002()
    sd = []
    for _ in range(20):
        noisy = gen.worn_s1002(noise=5e-6, rng=rng)
        np.testing.assert_array_equal(noisy.lateral, clean.lateral)
        sd.append(np.std(noisy.height - clean.height))
    assert np.mean(sd) == pytest.approx(5e-6, rel=0.15)
    with pytest.raises(ValueError, match="rng"):
        gen.worn_s1002(noise=1e-6)
    with pytest.raises(ValueError, match="flange_wear"):
        gen.worn_s1002(flange_wear=-1e-3)


def test_write_fleet_files_and_manifest(tmp_path):
    manifest = gen.write_fleet(str(tmp_path), 3, seed=1, bad=1)
    names = sorted(os.listdir(tmp_path))
    assert names == ["manifest.csv", "ws00000_L.prw", "ws00000_R.prw", "ws00001_L.csv",
                     "ws00001_R.csv", "ws00002_L.prw", "ws00002_R.prw"]
    with open(manifest, newline="") as fh:
        rows = list(csv.reader(fh))
    assert rows[0] == ["id", "left", "right"] and rows[2] == ["ws00001", "ws00001_L.csv",
                                                              "ws00001_R.csv"]
    w = profiles.read_wheel(tmp_path / "ws00001_R.csv")
    assert 0.0295 < w.flange_thickness() < 0.0326
    with pytest.raises(ValueError):
        profiles.read_wheel(tmp_path / "ws00002_L.prw")


# ----------------------------------------------------------------- pairing
def test_pairing_rule(tmp_path):
    for name in ("a_L.prw", "a_R.prw", "b-left.csv", "b-RIGHT.csv", "c.l.txt", "notes.txt",
                 "lonely_L.csv", "manifest.csv"):
        (tmp_path / name).write_text("x")
    (tmp_path / "odd.csv").write_text("x")
    pairs = {p.id: p for p in fleet.pair_files([tmp_path, tmp_path / "odd.csv"])}
    assert sorted(pairs) == ["a", "b", "c", "lonely", "odd"]
    assert pairs["a"].left.endswith("a_L.prw") and pairs["a"].right.endswith("a_R.prw")
    assert pairs["b"].right.endswith("b-RIGHT.csv") and not pairs["b"].problem
    assert "no right wheel file" in pairs["c"].problem
    assert "no right wheel file" in pairs["lonely"].problem
    assert "pairing rule" in pairs["odd"].problem


def test_manifest_errors(tmp_path):
    m = tmp_path / "m.csv"
    m.write_text("id,left\nx,a\n")
    with pytest.raises(ValueError, match="id,left,right"):
        fleet.read_manifest(m)
    m.write_text("# comment\nid,left,right\nx,a,b\nx,c,d\n")
    with pytest.raises(ValueError, match="row 3: duplicate id"):
        fleet.read_manifest(m)
    m.write_text("id,left,right\ny,sub/a.prw,\n")
    (p,) = fleet.read_manifest(m)
    assert p.left == os.path.join(str(tmp_path), "sub/a.prw") and "no right" in p.problem


# ------------------------------------------------------------------ values
def test_rows_nominal_and_mirror_symmetry(tmp_path):
    """A nominal S1002 beside a worn wheel, then the same two wheels swapped:
    the swapped wheelset is the mirror image (y -> -y), so its conicity is the
    same, its jumps are negated and its dimensions swap sides.  The nominal
    wheel's dimensions are the published EN 13715 ones."""
    nominal = profiles.s1002()
    worn = gen.worn_s1002(hollow=0.0012, flange_wear=0.0015)
    profiles.write_simpack(nominal, tmp_path / "n.prw")
    profiles.write_csv(worn, tmp_path / "w.csv")
    pairs = [("nw", tmp_path / "n.prw", tmp_path / "w.csv"),
             ("wn", worn, tmp_path / "n.prw")]
    t = fleet.evaluate(pairs, workers=1)
    a, b = records(t)
    assert a["error"] == "" and b["error"] == "" and a["note"] == ""
    assert a["left"].endswith("n.prw") and b["left"].startswith("synthetic S1002")
    assert a["flange_height_left"] == pytest.approx(0.028, abs=1e-6)
    assert a["flange_thickness_left"] == pytest.approx(0.0325, abs=1e-6)
    assert a["qr_left"] == pytest.approx(0.01079, abs=2e-5)
    for d in ("flange_height", "flange_thickness", "qr"):
        assert a[f"{d}_left"] == pytest.approx(b[f"{d}_right"], abs=1e-12)
    for c in ("tan_gamma_e_1mm", "tan_gamma_e_2mm", "tan_gamma_e_3mm", "tan_gamma_e_4mm",
              "tan_gamma_e_6mm"):
        assert 0.0 < a[c] < 1.0
        # 1e-14 at 1-3 mm; at 4-6 mm, where the orbit crosses contact jumps, the
        # EN 15302 table's error is first order in its spacing dy: 2.6e-4 at the
        # default dy = 1e-5 m (4.3e-5 at dy = 2e-6 m)
        assert a[c] == pytest.approx(b[c], rel=5e-4), c
    ja = np.array([float(v) for v in a["jumps"].split(";")])
    jb = np.array([float(v) for v in b["jumps"].split(";")])
    assert a["n_jumps"] == b["n_jumps"] == ja.size > 0
    np.testing.assert_allclose(np.sort(-jb), ja, atol=1e-8)      # located to 1e-9 m
    assert a["two_point"] and np.all(np.abs(ja) <= 0.006)
    assert a["e0"] == pytest.approx(b["e0"], abs=1e-8) and 0.70 < a["e0"] < 0.78


def test_bad_files_get_error_rows_and_the_run_goes_on(synthetic):
    folder, manifest, pairs, serial = synthetic
    err = list(serial["error"])
    assert all(e == "" for e in err[:N_FLEET]), err
    assert err[N_FLEET].startswith("read: ValueError:") and "ws00004_L.prw" in err[N_FLEET]
    assert math.isnan(serial["tan_gamma_e_3mm"][N_FLEET])
    # missing files and unpaired wheels too, with Wheel objects and paths mixed
    t = fleet.evaluate([("gone", folder / "nope_L.prw", folder / "nope_R.prw"),
                        fleet.Pair("half", None, folder / "ws00000_R.prw", "no left file")],
                       workers=2)
    assert "No such file" in t["error"][0] or "nope_L" in t["error"][0]
    assert t["error"][1] == "no left file"


def test_threads_equal_serial(synthetic):
    folder, manifest, pairs, serial = synthetic
    rows_equal(fleet.evaluate(pairs, workers=2), serial)


# ------------------------------------------------------------------ output
def test_resume_skips_done_ids(synthetic, tmp_path):
    folder, manifest, pairs, serial = synthetic
    out = tmp_path / "r.csv"
    st = {}
    first = fleet.evaluate(pairs[:2], out=out, workers=1, stats=st)
    assert st["evaluated"] == 2
    rows_equal(fleet.read_results(out), first)
    st = {}
    again = fleet.evaluate(pairs[:3], out=out, workers=1, stats=st)
    assert st["evaluated"] == 1 and st["skipped"] == 2
    rows_equal(again, head(serial, 3))
    back = fleet.read_results(out)
    assert sorted(back["id"]) == [p.id for p in pairs[:3]]


def test_torn_last_line_is_cut_and_foreign_files_refused(tmp_path):
    out = tmp_path / "r.csv"
    fleet.evaluate([fleet.Pair("a", None, None, "x")], out=out)
    with open(out, "a") as fh:
        fh.write("b,,,0.1,0.2")                 # a power loss mid-row
    t = fleet.evaluate([fleet.Pair("a", None, None, "x"), fleet.Pair("b", None, None, "y")],
                       out=out)
    assert list(t["error"]) == ["x", "y"]
    lines = out.read_text().splitlines()
    assert len(lines) == 3 and lines[2].startswith("b,") and lines[2].endswith(",y")
    other = tmp_path / "other.csv"
    other.write_text("id,value\n1,2\n")
    with pytest.raises(ValueError, match="not a wheelset fleet result"):
        fleet.evaluate([("a", "x", "y")], out=other)
    with pytest.raises(ValueError, match=".csv or .parquet"):
        fleet.evaluate([("a", "x", "y")], out=tmp_path / "r.xlsx")


def test_killed_run_leaves_a_valid_file_and_rerun_completes(tmp_path):
    folder = tmp_path / "f"
    manifest = gen.write_fleet(str(folder), 5, seed=11)
    out = tmp_path / "r.csv"
    cmd = [sys.executable, "-m", "wheelset", "fleet", "--manifest", manifest, "--out",
           str(out), "--workers", "1"]
    # outside the source tree, which would shadow the installed package
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                            cwd=tmp_path)
    deadline = time.monotonic() + 60
    try:
        while time.monotonic() < deadline:
            if out.exists() and out.read_text().count("\n") >= 3:   # header + 2 rows
                break
            time.sleep(0.02)
        proc.send_signal(signal.SIGKILL)
    finally:
        proc.wait()
    assert proc.returncode == -signal.SIGKILL
    text = out.read_text()
    assert text.endswith("\n")
    done = fleet.read_results(out)
    assert 2 <= len(done["id"]) < 5 and all(e == "" for e in done["error"])
    rc = subprocess.run(cmd, capture_output=True, text=True, cwd=tmp_path)
    assert rc.returncode == 0, rc.stderr
    assert f"{len(done['id'])} already done" in rc.stderr
    final = fleet.read_results(out)
    assert sorted(final["id"]) == [f"ws{i:05d}" for i in range(5)]
    ref = {i: t for i, t in zip(done["id"], done["tan_gamma_e_3mm"])}
    for i, t in zip(final["id"], final["tan_gamma_e_3mm"]):
        if i in ref:
            assert t == ref[i]


def test_parquet_output(synthetic, tmp_path):
    pytest.importorskip("pyarrow")
    folder, manifest, pairs, serial = synthetic
    out = tmp_path / "r.parquet"
    sub = [pairs[0], pairs[N_FLEET]]
    t = fleet.evaluate(sub, out=out, workers=2)
    assert os.listdir(tmp_path) == ["r.parquet"]          # the journal is gone
    rows_equal(fleet.read_results(out), t, ordered=False)
    st = {}
    fleet.evaluate(sub, out=out, stats=st)
    assert st["evaluated"] == 0


def test_numpy_table_without_pandas(monkeypatch):
    monkeypatch.setitem(sys.modules, "pandas", None)
    t = fleet.evaluate([fleet.Pair("a", None, None, "no files"),
                        fleet.Pair("bb", None, None, "none either")])
    assert isinstance(t, np.ndarray) and t.dtype.names == tuple(c for c, _ in fleet.COLUMNS)
    assert list(t["id"]) == ["a", "bb"] and t["error"][1] == "none either"
    assert np.isnan(t["tan_gamma_e_1mm"]).all() and t["n_jumps"].dtype == np.int64


def test_progress_bar_only_when_asked_or_on_a_terminal(capsys):
    pairs = [fleet.Pair(f"p{i}", None, None, "x") for i in range(3)]
    fleet.evaluate(pairs)
    assert capsys.readouterr().err == ""                  # stderr is not a terminal
    fleet.evaluate(pairs, progress=True)
    err = capsys.readouterr().err
    assert "3/3" in err and "wheelsets/s" in err and "ETA" in err


def test_bad_options():
    with pytest.raises(ValueError, match="inclination"):
        fleet.evaluate([], inclination=0.5)
    with pytest.raises(ValueError, match="workers"):
        fleet.evaluate([], workers=0)
    with pytest.raises(ValueError, match="duplicate id"):
        fleet.evaluate([("a", "x", "y"), ("a", "z", "w")])
    with pytest.raises(TypeError, match="rail"):
        fleet.evaluate([], rail=3)


# --------------------------------------------------------------------- CLI
def test_cli_paths_and_manifest(synthetic, tmp_path, capsys):
    folder, manifest, pairs, serial = synthetic
    out = tmp_path / "a.csv"
    rc = _cli.main(["fleet", str(folder), "--rail", "60E1", "--inclination", "1/40",
                    "--out", str(out)])
    err = capsys.readouterr().err
    assert rc == 0 and f"{N_FLEET + 1} wheelsets" in err and "1 with an error" in err
    rows_equal(fleet.read_results(out), serial, ordered=False)


@pytest.mark.parametrize("args, words", [
    (["fleet", "--out", "x.csv"], ["no wheel files"]),
    (["fleet", "nowhere_L.prw", "--out", "x.csv"], ["no such file"]),
    (["fleet", ".", "--out", "x.csv", "--inclination", "one in forty"], ["--inclination"]),
    (["fleet", ".", "--out", "x.csv", "--gauge", "-1"], ["--gauge"]),
])
def test_cli_bad_input(args, words, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "a_L.csv").write_text("x")
    (tmp_path / "a_R.csv").write_text("x")
    assert _cli.main(args) == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and "Traceback" not in err
    for w in words:
        assert w in err


# -------------------------------------------------------------------- Dask
def test_dask_local_cluster_equals_serial(synthetic, monkeypatch):
    distributed = pytest.importorskip("distributed")
    folder, manifest, pairs, serial = synthetic
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None, silence_logs=40) as cluster, \
            distributed.Client(cluster) as client:
        assert len(client.scheduler_info()["workers"]) == 2
        rows_equal(fleet.evaluate(pairs, client=client), serial)
        # several wheelsets per task (a fleet this small gets one each by default)
        assert fleet._dask_batch_size(len(pairs), 2) == 1
        assert fleet._dask_batch_size(10 ** 4, 2) == fleet.DASK_BATCH
        monkeypatch.setattr(fleet, "_dask_batch_size", lambda n, w: 3)
        rows_equal(fleet.evaluate(pairs, client=client), serial)
        monkeypatch.undo()
        # the files' bytes travel with the tasks, and a scheduler address works too
        rows_equal(fleet.evaluate(pairs[:2], scheduler=cluster.scheduler_address,
                                  send_files=True),
                   head(serial, 2))



def _batch_failing_on_the_second(tasks, setup):
    """A Dask task that fails (as on a lost worker) for the batch holding the
    fleet's second wheelset, and evaluates the others."""
    if any(t[0].endswith("1") for t in tasks):
        raise RuntimeError("worker lost")
    return [fleet._evaluate_task(t, setup) for t in tasks]


def test_dask_lost_batch_is_not_written_and_rerun_completes(synthetic, monkeypatch,
                                                              tmp_path):
    # every wheelset of a failed batch is reported lost, none of them is
    # written, and a rerun with the same output computes exactly those
    distributed = pytest.importorskip("distributed")
    folder, manifest, pairs, serial = synthetic
    out = tmp_path / "r.csv"
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=False,
                                  dashboard_address=":0", silence_logs=40) as cluster, \
            distributed.Client(cluster) as client:
        monkeypatch.setattr(fleet, "_dask_batch_size", lambda n, w: 2)
        monkeypatch.setattr(fleet, "_evaluate_batch", _batch_failing_on_the_second)
        st = {}
        tab = records(fleet.evaluate(pairs, client=client, out=out, stats=st))
        lost = [r["id"] for r in tab if r["error"].startswith("not evaluated: RuntimeError")]
        assert lost == [pairs[0].id, pairs[1].id] and st["lost"] == 2
        assert sorted(r["id"] for r in records(fleet.read_results(out))) == \
            sorted(p.id for p in pairs[2:])
        monkeypatch.undo()
        st = {}
        rows_equal(fleet.evaluate(pairs, client=client, out=out, stats=st), serial)
        assert st["evaluated"] == 2 and st["skipped"] == len(pairs) - 2

def test_cone_wheels_exact_columns_and_notes():
    """Cones (tan alpha = 0.05) on 60E1: both conicities near 0.05 (the 2D EN 15302
    value and the exact 3D one differ by the yaw effects issue 8 measures, a few
    per cent here), the exact columns are those of the profile wheelset's own
    methods, and the flange dimensions a cone does not have are NaN with the
    reason in ``note``, not an error."""
    cone = profiles.cone(math.atan(0.05))
    (r,) = records(fleet.evaluate([("cone", cone, cone)], workers=1))
    assert r["error"] == ""
    ws = wheelset.Wheelset.from_profiles(cone, profiles.rail_60e1())
    assert r["wavelength_exact_3mm"] == ws.wavelength(0.003)
    assert r["tan_gamma_e_exact_3mm"] == ws.equivalent_conicity(0.003, method="exact")
    assert r["tan_gamma_e_exact_3mm"] == pytest.approx(0.05, rel=0.05)
    assert r["tan_gamma_e_3mm"] == pytest.approx(0.05, rel=0.1)
    assert r["tan_gamma_e_exact_3mm"] != r["tan_gamma_e_3mm"]
    for d in ("flange_height", "flange_thickness", "qr"):
        assert math.isnan(r[f"{d}_left"]) and math.isnan(r[f"{d}_right"])
        assert f"{d}_left: no flange found" in r["note"]


def test_rows_do_not_depend_on_the_core_count(synthetic, monkeypatch):
    """A long contact table is cut into pieces whose contact searches start
    afresh, which moves delta_r near the jumps in the last digits: the cut
    depends on the table's length only, so that the rows of a cluster whose
    machines have other core counts are the same."""
    folder, manifest, pairs, serial = synthetic
    for cores in (1, 3, 8):
        monkeypatch.setattr(os, "cpu_count", lambda: cores)
        rows_equal(fleet.evaluate(pairs, workers=1), serial)
    monkeypatch.undo()
    # a ProfileWheelset on its own: the same numbers whatever the cores and
    # threads, though a different cut of its tables does change them (the
    # test above could fail)
    p = pairs[0]
    ws = wheelset.Wheelset.from_profiles(profiles.read_wheel(p.left), profiles.rail_60e1(),
                                         wheel_right=profiles.read_wheel(p.right))
    tabs = {}
    for cores in (1, 8):
        monkeypatch.setattr(os, "cpu_count", lambda: cores)
        tabs[cores] = ws.equivalent_conicity(np.array(fleet.AMPLITUDES))
    assert np.array_equal(tabs[1], tabs[8])
    monkeypatch.setattr(_pw, "_TABLE_PIECE", 300)
    assert not np.array_equal(ws.equivalent_conicity(np.array(fleet.AMPLITUDES)), tabs[1])
    monkeypatch.undo()
    (r,) = records(head(serial, 1))
    np.testing.assert_array_equal([r[f"tan_gamma_e_{round(a * 1e3)}mm"]
                                   for a in fleet.AMPLITUDES], tabs[1])
