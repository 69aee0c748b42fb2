"""Profiles: the built-in standard shapes against their published dimensions,
the point constructors' refusals, the smoothing spline, and the file readers
and writers (on files the tests write themselves)."""
import math
import os
import re
import stat

import numpy as np
import pytest
from scipy.interpolate import CubicSpline

from wheelset import profiles as P

MM = 1e-3


def _fit_circle(x, y):
    """Least-squares (Kasa) circle through points: centre and radius."""
    A = np.column_stack((x, y, np.ones_like(x)))
    b = x * x + y * y
    c, *_ = np.linalg.lstsq(A, b, rcond=None)
    cx, cy = c[0] / 2, c[1] / 2
    return cx, cy, math.sqrt(c[2] + cx * cx + cy * cy)


def _circumradius(p, q, r):
    a, b, c = np.linalg.norm(q - p), np.linalg.norm(r - q), np.linalg.norm(r - p)
    area2 = abs((q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0]))
    return a * b * c / (2 * area2)


# --------------------------------------------------------------------------
# S1002

@pytest.fixture(scope="module")
def s1002():
    return P.s1002()


def test_s1002_frame_and_extent(s1002):
    assert isinstance(s1002, P.Wheel) and s1002.kind == "wheel"
    # the taping line is 70 mm from the flange back face; the tread ends at +60 mm
    assert s1002.lateral[0] == pytest.approx(-70 * MM, abs=1e-15)
    assert s1002.lateral[-1] == pytest.approx(60 * MM, abs=1e-15)
    sp = CubicSpline(s1002.lateral, s1002.height)
    assert abs(sp(0.0)) < 1e-9                       # height(0) == 0 at the taping line
    # flange tip: the R12 arc's apex, 28 mm up at 55 mm from the taping line
    k = np.argmax(s1002.height)
    assert s1002.lateral[k] == pytest.approx(-55 * MM, abs=0.1 * MM)
    assert s1002.lateral.dtype == np.float64 and s1002.lateral.flags.c_contiguous
    assert np.all(np.diff(s1002.lateral) > 0)


def test_s1002_published_dimensions(s1002):
    # EN 13715 nominal S1002: Sh = 28 mm, Sd = 32.5 mm (EN 15313 definitions)
    assert s1002.flange_height() == pytest.approx(28 * MM, abs=1e-8)
    assert s1002.flange_thickness() == pytest.approx(32.5 * MM, abs=1e-8)
    # qR: published nominal about 10.8 mm.  Independently, from the flank arc
    # R20 centred at (-58.558326413, 8.834924130) mm, the flank is 2 mm below
    # the 28 mm tip (height 26 mm) at s = -58.558... + sqrt(20^2 - (26 - 8.83...)^2),
    # and the Sd point is at -37.5 mm.
    s_qr = -58.558326413 + math.sqrt(20.0 ** 2 - (26.0 - 8.834924130) ** 2)
    assert s1002.qr() == pytest.approx((-37.5 - s_qr) * MM, abs=1e-8)
    assert s1002.qr() == pytest.approx(10.8 * MM, abs=0.05 * MM)


def test_s1002_tread_slope_near_taping_line(s1002):
    # The tread near the taping line: falls towards the field side with a slope
    # between 1:40 and 1:20; the definition's linear term there is 0.033585.
    sel = np.abs(s1002.lateral) <= 2 * MM
    slope = np.polyfit(s1002.lateral[sel], s1002.height[sel], 1)[0]
    assert -1 / 20 < slope < -1 / 40
    assert slope == pytest.approx(-3.358537058e-02, abs=2e-4)
    # the outer tread section A is the straight 1:15 line of the definition
    sel = s1002.lateral >= 33 * MM
    assert np.polyfit(s1002.lateral[sel], s1002.height[sel], 1)[0] == \
        pytest.approx(-0.066666667, abs=1e-9)


def test_s1002_definition_is_c1_at_every_junction():
    secs = P._s1002_sections()
    assert len(secs) == 8
    for left, right in zip(secs[:-1], secs[1:]):
        s = np.array(left[2])
        assert left[2] == right[1]
        # value (mm) and slope agree to the rounding of the published coefficients
        assert abs(left[3](s) - right[3](s)) < 2e-4, (left[0], right[0])
        assert abs(left[4](s) - right[4](s)) < 1e-5, (left[0], right[0])


def test_s1002_samples_carry_the_definition(s1002):
    x, y = s1002.lateral / MM, s1002.height / MM
    # every junction of the definition is a sample
    for b in P._S1002_BOUNDS:
        assert np.min(np.abs(x - b)) < 1e-12
    # spacing: at most 0.1 mm
    assert np.max(np.hypot(np.diff(x), np.diff(y))) <= 0.1 + 1e-9
    # a C2 spline through the samples reproduces the definition to well under
    # 1e-6 m everywhere the contact can reach (beyond 0.01 mm from the back
    # face, where the R20.5 arc turns vertical)
    cs = CubicSpline(x, y, bc_type="natural")
    mid = 0.5 * (x[1:] + x[:-1])
    err = np.abs(cs(mid) - P._s1002_exact(mid))
    assert np.max(err[mid > -69.99]) * MM < 1e-7
    # the samples lie on the exact definition (at a junction, on one of its
    # two sides: the published coefficients leave jumps of up to 1.2e-4 mm)
    junction = np.isin(x, P._S1002_BOUNDS)
    assert np.max(np.abs(y - P._s1002_exact(x))[~junction]) < 1e-9
    assert np.max(np.abs(y - P._s1002_exact(x))[junction]) < 2e-4


def test_s1002_other_flange_thickness_not_built():
    with pytest.raises(ValueError, match="flange_thickness"):
        P.s1002(flange_thickness=0.0305)
    with pytest.raises(TypeError, match="flange_thickness"):
        P.s1002(flange_thickness="thin")


# --------------------------------------------------------------------------
# 60E1

@pytest.fixture(scope="module")
def rail():
    return P.rail_60e1()


def test_60e1_frame(rail):
    assert isinstance(rail, P.Rail) and rail.kind == "rail"
    assert rail.height.max() == pytest.approx(0.0, abs=1e-15)
    assert rail.lateral[np.argmax(rail.height)] == pytest.approx(0.0, abs=1e-12)
    np.testing.assert_allclose(rail.lateral, -rail.lateral[::-1], atol=1e-15)
    np.testing.assert_allclose(rail.height, rail.height[::-1], atol=1e-15)


def test_60e1_head_width_and_flanks(rail):
    x, y = rail.lateral / MM, rail.height / MM
    slope = np.diff(y) / np.diff(x)
    # the 1:20 flanks: height falls 20 mm per mm of lateral on the field side
    field = slope[-20:]
    np.testing.assert_allclose(field, -20.0, rtol=1e-9)
    np.testing.assert_allclose(slope[:20], 20.0, rtol=1e-9)
    # head width 72 mm between the tangent points of the R13 arcs with the
    # flanks: where the straight 1:20 runs at each end begin
    straight = np.abs(np.abs(slope) - 20.0) <= 20.0 * 1e-10
    k_right = np.nonzero(~straight & (x[1:] > 0))[0][-1] + 1
    k_left = np.nonzero(~straight & (x[:-1] < 0))[0][0]
    assert x[k_right] - x[k_left] == pytest.approx(72.0, abs=1e-3)
    # kept: 20 mm of flank below its start (34.3 mm below the crown, past the
    # reach of a 28 mm flange)
    assert y[k_right] - y[-1] == pytest.approx(20.0, abs=1e-9)
    assert y[k_left] - y[0] == pytest.approx(20.0, abs=1e-9)


def test_60e1_arcs_radii_and_tangency(rail):
    x, y = rail.lateral / MM, rail.height / MM
    x1, x2 = 20.456 / 2, 52.053 / 2            # published junction widths (mm)
    slope = np.diff(y) / np.diff(x)
    x3 = x[np.nonzero((np.abs(slope + 20.0) > 20.0 * 1e-10) & (x[1:] > 0))[0][-1] + 1]
    pieces = {300.0: (x >= 0) & (x <= x1), 80.0: (x >= x1) & (x <= x2),
              13.0: (x >= x2) & (x <= x3)}
    centres = {}
    for radius, sel in pieces.items():
        cx, cy, r = _fit_circle(x[sel], y[sel])
        assert r == pytest.approx(radius, rel=1e-6), radius
        centres[radius] = np.array([cx, cy])
    # the crown arc is centred on the centre line, 300 mm below the crown
    np.testing.assert_allclose(centres[300.0], [0.0, -300.0], atol=1e-6)
    # internal tangency: the centres are R1 - R2 apart, so value and slope are
    # continuous at each junction
    assert np.linalg.norm(centres[300.0] - centres[80.0]) == pytest.approx(220.0, abs=1e-6)
    assert np.linalg.norm(centres[80.0] - centres[13.0]) == pytest.approx(67.0, abs=1e-6)
    # slope continuity measured on the samples: chords either side of a junction
    for xj in (x1, x2, x3):
        k = np.argmin(np.abs(x - xj))
        assert abs(x[k] - xj) < 1e-9
        s_left = (y[k] - y[k - 1]) / (x[k] - x[k - 1])
        s_right = (y[k + 1] - y[k]) / (x[k + 1] - x[k])
        h = max(x[k] - x[k - 1], x[k + 1] - x[k])
        curv = (1 + s_left ** 2) ** 1.5 / 13.0          # the largest curvature there
        assert abs(s_left - s_right) <= 2 * curv * h


def test_60e1_crown_radius_from_curvature(rail):
    x, y = rail.lateral, rail.height
    k = np.argmin(np.abs(x))
    pts = np.column_stack((x, y))
    assert _circumradius(pts[k - 5], pts[k], pts[k + 5]) == pytest.approx(0.300, rel=1e-9)


def test_60e1_spline_reproduces_arcs(rail):
    x, y = rail.lateral / MM, rail.height / MM
    g = P._60e1_geometry()
    cs = CubicSpline(x, y, bc_type="natural")
    mid = 0.5 * (x[1:] + x[:-1])
    a = np.abs(mid)
    exact = np.where(a <= g["p1"][0], g["c300"][1] + np.sqrt(300.0 ** 2 - a ** 2), np.nan)
    exact = np.where((a > g["p1"][0]) & (a <= g["p2"][0]),
                     g["c80"][1] + np.sqrt(80.0 ** 2 - (a - g["c80"][0]) ** 2), exact)
    exact = np.where((a > g["p2"][0]) & (a <= g["p3"][0]),
                     g["c13"][1] + np.sqrt(np.maximum(13.0 ** 2 - (a - g["c13"][0]) ** 2, 0)),
                     exact)
    exact = np.where(a > g["p3"][0], g["p3"][1] - 20.0 * (a - g["p3"][0]), exact)
    assert np.max(np.abs(cs(mid) - exact)) * MM < 5e-8


# --------------------------------------------------------------------------
# the paper's shapes, mirroring, immutability

def test_cone_and_circle_equal_their_formulas():
    alpha = 0.05
    c = P.cone(alpha, half_width=0.07)
    np.testing.assert_allclose(c.height, -math.tan(alpha) * c.lateral, rtol=0, atol=1e-18)
    assert c.lateral[0] == -0.07 and c.lateral[-1] == 0.07
    r = P.circle(0.3, half_width=0.03)
    np.testing.assert_allclose(r.height, np.sqrt(0.09 - r.lateral ** 2) - 0.3, atol=1e-17)
    assert r.lateral[0] == -0.03 and r.lateral[-1] == 0.03
    assert np.max(np.hypot(np.diff(r.lateral), np.diff(r.height))) <= 0.1e-3 + 1e-12
    small = P.circle(0.01)                         # default cut keeps the slope finite
    assert small.lateral[-1] < 0.01
    for bad in (dict(r=-1.0), dict(r=0.3, half_width=0.4), dict(r=float("nan"))):
        with pytest.raises(ValueError):
            P.circle(**bad)
    for bad in (dict(alpha=-0.1), dict(alpha=2.0), dict(alpha=0.1, half_width=0.0)):
        with pytest.raises(ValueError):
            P.cone(**bad)


def test_mirrored_twice_is_identity(s1002, rail):
    for p in (s1002, rail, P.cone(0.1), P.circle(0.3)):
        m = p.mirrored()
        assert type(m) is type(p)
        assert np.all(np.diff(m.lateral) > 0)
        np.testing.assert_array_equal(m.lateral, -p.lateral[::-1])
        mm = m.mirrored()
        np.testing.assert_array_equal(mm.lateral, p.lateral)
        np.testing.assert_array_equal(mm.height, p.height)
        assert mm.name == p.name
    # the mirrored wheel has its flange on the positive side: no flange to measure
    with pytest.raises(ValueError, match="flange"):
        s1002.mirrored().flange_height()


def test_profiles_are_immutable(s1002):
    with pytest.raises(AttributeError):
        s1002.lateral = np.zeros(5)
    with pytest.raises(ValueError):
        s1002.height[0] = 1.0


def test_dimensions_refuse_profiles_without_a_flange():
    with pytest.raises(ValueError, match="flange"):
        P.cone(0.05).flange_thickness()
    w = P.Wheel(np.linspace(0.01, 0.05, 10), np.zeros(10))
    with pytest.raises(ValueError, match="taping line"):
        w.flange_height()


def _measured(w):
    """Each dimension of ``w`` as the package measures it, or the ValueError."""
    out = {}
    for name in ("flange_height", "flange_thickness", "qr"):
        try:
            out[name] = getattr(w, name)()
        except ValueError as exc:
            out[name] = exc
    return out


def _worn_wheels():
    from wheelset import fleet
    rng = np.random.default_rng(20261216)
    wheels = [fleet.worn_s1002(h, f, n, rng) for h, f, n in
              [(0.0, 0.0, 0.0), (0.004, 0.0, 0.0), (0.0, 0.004, 0.0), (0.004, 0.004, 1e-4)]]
    wheels += [fleet.worn_s1002(rng.uniform(0, 0.004), rng.uniform(0, 0.004),
                                rng.uniform(0, 1e-4), rng) for _ in range(24)]
    return wheels


@pytest.mark.parametrize("scipy_spline", [False, True], ids=["LDLt spline", "SciPy spline"])
def test_dimensions_equal_the_slow_python_reference(s1002, scipy_spline):
    # The C core's one-pass Sh, Sd, qR (ws_dims.c) against the pure-Python
    # algorithm it replaced (tests/slow_dims.py), on S1002 and worn wheels
    # (hollow and flange wear, measurement noise up to 0.1 mm); with the
    # reference on SciPy's natural spline too, an independent solve.
    import slow_dims
    for w in [s1002, s1002.mirrored().mirrored()] + _worn_wheels():
        ref = slow_dims.dimensions(w, scipy=scipy_spline)
        got = _measured(w)
        for name in ref:
            assert isinstance(ref[name], float), (w.name, name, ref[name])
            assert abs(got[name] - ref[name]) <= 1e-12, (w.name, name, got[name], ref[name])


def test_dimensions_refusals_equal_the_slow_python_reference(s1002):
    # the same refusals as the reference: no taping line, no flange, and a
    # flange 11 mm high (Sh and Sd exist, but the flank never passes 2 mm
    # below the tip on the tread side of the Sd point, so no qR)
    import slow_dims
    x = np.linspace(-0.07, 0.06, 1301)
    low = P.Wheel(x, 0.011 * np.exp(-((x + 0.055) / 0.008) ** 2))
    cases = [(P.cone(0.05), "no flange"), (s1002.mirrored(), "no flange"),
             (P.Wheel(np.linspace(0.01, 0.05, 10), np.zeros(10)), "taping line"),
             (low, "qR")]
    for w, why in cases:
        ref = slow_dims.dimensions(w)
        got = _measured(w)
        for name in ref:
            if isinstance(ref[name], float):
                assert abs(got[name] - ref[name]) <= 1e-12
            else:
                assert isinstance(got[name], ValueError), (why, name)
                assert ref[name] in str(got[name]) or ref[name] == why
    assert isinstance(_measured(low)["flange_thickness"], float)
    with pytest.raises(ValueError, match="qR: the flank does not pass 2 mm below"):
        low.qr()


# --------------------------------------------------------------------------
# points constructors

def _pts(n=12):
    x = np.linspace(-0.03, 0.03, n)
    return x, 0.01 * x ** 2


def test_points_orders_units_and_duplicates():
    x, y = _pts()
    a = P.Rail(x, y)
    b = P.Rail(x[::-1], y[::-1])                    # decreasing order is reversed
    np.testing.assert_array_equal(a.lateral, b.lateral)
    np.testing.assert_array_equal(a.height, b.height)
    c = P.Rail(x / MM, y / MM, units="mm")
    np.testing.assert_allclose(c.lateral, a.lateral, rtol=1e-15)
    xd, yd = np.insert(x, 3, x[3]), np.insert(y, 3, y[3])   # an exact duplicate point
    d = P.Rail(xd, yd, name="dup")
    assert len(d) == len(x) and d.name == "dup"


@pytest.mark.parametrize("case, match", [
    ("few", "at least 5"),
    ("nan", r"height\[4\] is nan"),
    ("inf", r"lateral\[2\] is inf"),
    ("back", "goes back at index 6"),
    ("same", "points 5 and 6 have the same lateral"),
    ("loop", "self-intersects"),
    ("units", "units must be 'm' or 'mm'"),
    ("length", "same length"),
])
def test_points_refusals_name_the_cause(case, match):
    x, y = _pts()
    kw = {}
    if case == "few":
        x, y = x[:4], y[:4]
    elif case == "nan":
        y = y.copy()
        y[4] = np.nan
    elif case == "inf":
        x = x.copy()
        x[2] = np.inf
    elif case == "back":                          # a zigzag that does not cross itself
        x = np.array([0, 1, 2, 3, 4, 5, 4.5, 6, 7, 8.0]) * MM
        y = np.array([0, 0, 0, 0, 0, 0, 1, 2, 2, 2.0]) * MM
    elif case == "same":
        x = x.copy()
        x[6] = x[5]
    elif case == "loop":                          # goes right, back over itself, right again
        x = np.array([0, 1, 2, 3, 1.5, 1.5, 4, 5, 6.0]) * MM
        y = np.array([0, 0, 0, 1, 1, -1, -1, 0, 0.0]) * MM
    elif case == "units":
        kw = dict(units="cm")
    elif case == "length":
        y = y[:-1]
    with pytest.raises(ValueError, match=match):
        P.Wheel(x, y, **kw)


def test_points_type_errors():
    with pytest.raises(TypeError, match="lateral"):
        P.Rail("abc", [1, 2, 3, 4, 5])
    with pytest.raises(ValueError, match="1-D"):
        P.Rail(np.zeros((2, 5)), np.zeros((2, 5)))


# --------------------------------------------------------------------------
# smoothing

def test_smoothing_reduces_known_noise_to_within_tol(rng):
    r, sigma = 0.3, 20e-6
    x = np.sort(rng.uniform(-0.03, 0.03, 800))          # uneven spacing
    clean = np.sqrt(r * r - x * x) - r
    noisy = clean + rng.normal(0.0, sigma, x.size)
    tol = sigma
    p = P.Rail(x, noisy, smooth=tol)
    resid = np.sqrt(np.mean((p.height - noisy) ** 2))
    assert resid <= tol * (1 + 1e-12)
    err = p.height - clean
    assert np.sqrt(np.mean(err ** 2)) < 0.25 * sigma      # the noise mostly removed
    assert np.max(np.abs(err[50:-50])) < tol              # within tol of the clean curve
    # unsmoothed, the points are kept as given
    np.testing.assert_array_equal(P.Rail(x, noisy).height, noisy)


def test_smoothing_large_tolerance_gives_the_straight_line():
    x = np.linspace(0, 0.01, 50)
    y = 0.1 * x + 1e-6 * np.sin(900 * x)
    p = P.Rail(x, y, smooth=1e-3)
    fit = np.polyval(np.polyfit(x, y, 1), x)
    np.testing.assert_allclose(p.height, fit, atol=1e-12)


@pytest.mark.parametrize("tol", [-1e-6, 0.0, float("nan")])
def test_smoothing_bad_tolerance(tol):
    x, y = _pts()
    with pytest.raises(ValueError, match="smooth"):
        P.Rail(x, y, smooth=tol)


# --------------------------------------------------------------------------
# files

def _simpack(path, ptype, points, settings=""):
    body = "\n".join(points)
    path.write_text(f"""! handmade SIMPACK profile
  header.begin
    version = 1
    type    = {ptype}   ! 0=rail profile, 1=wheel profile
  header.end
  spline.begin
{settings}
    point.begin
    ! y  z  weight
{body}
    point.end
  spline.end
""")
    return path


def test_simpack_round_trip(tmp_path, s1002, rail):
    f = tmp_path / "s1002.prw"
    P.write_simpack(s1002, f)
    back = P.read_wheel(f)
    np.testing.assert_allclose(back.lateral, s1002.lateral, rtol=1e-15, atol=1e-19)
    np.testing.assert_allclose(back.height, s1002.height, rtol=1e-15, atol=1e-19)
    assert back.name == s1002.name and back.source == str(f)
    g = tmp_path / "rail.prr"
    P.write_simpack(rail, g)
    back = P.read_rail(g)
    np.testing.assert_allclose(back.height, rail.height, rtol=1e-15, atol=1e-19)
    assert [p.name for p in tmp_path.iterdir() if p.name.startswith(".")] == []


def test_simpack_axes_wheel_in_simpack_convention(tmp_path, s1002):
    # SIMPACK's frame as a measuring device writes it: y mirrored (flange at +y
    # in the raw data), points from the back face outwards reversed, z the
    # radius increase (downwards), mm; mirror.y and inversion bring it back.
    raw = [f"{-a / MM!r}\t{b / MM!r}" for a, b in zip(s1002.lateral[::-1].tolist(),
                                                      s1002.height[::-1].tolist())]
    f = _simpack(tmp_path / "w.prw", 1, raw,
                 "    mirror.y = 1\n    inversion = 1\n    units.len.f = 1000.0")
    w = P.read_wheel(f)
    np.testing.assert_allclose(w.lateral, s1002.lateral, atol=1e-15)
    np.testing.assert_allclose(w.height, s1002.height, atol=1e-15)
    assert w.flange_thickness() == pytest.approx(0.0325, abs=1e-8)


def test_simpack_settings_handmade(tmp_path):
    # raw points (mm): commented point, a weight column, shift, mirror z, bounds
    raw = ["0 1 1.0", "1 2 1.0", "! 1.5 99", "2 3", "3 4", "4 5", "5 6", "6 7", "50 0"]
    f = _simpack(tmp_path / "r.prr", 0, raw,
                 "    shift.y = 10\n    shift.z = -1\n    mirror.y = 1\n    mirror.z = 0\n"
                 "    inversion = 0\n    bound.y.min = 0\n    bound.y.max = 30\n"
                 "    units.len.f = 1.000000000000000e+03   ! mm")
    r = P.read_rail(f)
    # shift -> y+10, z-1; bound 0..30 drops the point at y = 60; mirror y -> -y;
    # rail height = -z (SIMPACK z points down); sorted by lateral
    y = np.array([0, 1, 2, 3, 4, 5, 6.0]) + 10
    z = np.array([1, 2, 3, 4, 5, 6, 7.0]) - 1
    np.testing.assert_allclose(r.lateral, (-y[::-1]) * MM, atol=1e-15)
    np.testing.assert_allclose(r.height, (-z[::-1]) * MM, atol=1e-15)


def test_simpack_rotation_and_metres(tmp_path):
    raw = [f"{a!r} 0.0" for a in np.linspace(-0.02, 0.02, 9).tolist()]
    f = _simpack(tmp_path / "r.prr", 0, raw,
                 "    rotate = 1.0\n    units.ang.f = 57.29577951308232\n    units.len.f = 1")
    r = P.read_rail(f)
    a = math.radians(1.0)               # 1 degree, +y turned towards +z (down)
    np.testing.assert_allclose(r.lateral, np.linspace(-0.02, 0.02, 9) * math.cos(a),
                               atol=1e-16)
    np.testing.assert_allclose(r.height, -np.linspace(-0.02, 0.02, 9) * math.sin(a),
                               atol=1e-16)


def test_simpack_wrong_kind_and_missing_units(tmp_path, rail):
    g = tmp_path / "rail.prr"
    P.write_simpack(rail, g)
    with pytest.raises(ValueError, match="rail profile"):
        P.read_wheel(g)
    raw = [f"{a} {a * a}" for a in range(6)]
    f = _simpack(tmp_path / "nounits.prw", 1, raw)
    with pytest.raises(ValueError, match="units of .* unknown"):
        P.read_wheel(f)
    assert len(P.read_wheel(f, units="mm")) == 6
    f2 = _simpack(tmp_path / "conflict.prw", 1, raw, "    units.len.f = 1000")
    with pytest.raises(ValueError, match="conflicting units"):
        P.read_wheel(f2, units="m")
    f3 = _simpack(tmp_path / "badline.prw", 1, raw + ["1 2 3 4"], "    units.len.f = 1000")
    with pytest.raises(ValueError, match="line"):
        P.read_wheel(f3)


def test_csv_round_trip(tmp_path, s1002, rail):
    for prof, reader in ((s1002, P.read_wheel), (rail, P.read_rail)):
        for units in ("mm", "m"):
            f = tmp_path / f"{prof.kind}_{units}.csv"
            P.write_csv(prof, f, units=units)
            back = reader(f)
            np.testing.assert_allclose(back.lateral, prof.lateral, rtol=1e-15, atol=1e-19)
            np.testing.assert_allclose(back.height, prof.height, rtol=1e-15, atol=1e-19)
    with pytest.raises(ValueError, match="kind 'rail'"):
        P.read_wheel(tmp_path / "rail_mm.csv")


def test_text_units_from_header_line_or_argument(tmp_path):
    x = np.linspace(-30, 30, 7)
    z = 0.001 * x ** 2
    rows = [f"{a},{b}" for a, b in zip(x, z)]
    expect = x * MM

    (tmp_path / "a.csv").write_text("y_mm,z_mm\n" + "\n".join(rows))
    (tmp_path / "b.txt").write_text("lateral [mm]; height [mm]\n"
                                    + "\n".join(r.replace(",", ";").replace(".", ",")
                                                for r in rows))
    (tmp_path / "c.txt").write_text("# measured\n# units: mm\n"
                                    + "\n".join(r.replace(",", "  ") for r in rows))
    (tmp_path / "d.csv").write_text("\n".join(rows))
    for name in ("a.csv", "b.txt", "c.txt"):
        np.testing.assert_allclose(P.read_rail(tmp_path / name).lateral, expect, rtol=1e-15)
    np.testing.assert_allclose(P.read_rail(tmp_path / "d.csv", units="mm").lateral, expect,
                               rtol=1e-15)
    np.testing.assert_allclose(P.read_rail(tmp_path / "d.csv", units="m").lateral, x)
    with pytest.raises(ValueError, match=r"units of .*d\.csv unknown: add a '# units: mm' "
                                         r"line or pass units="):
        P.read_rail(tmp_path / "d.csv")
    (tmp_path / "e.csv").write_text("# units: m\ny_mm,z_mm\n" + "\n".join(rows))
    with pytest.raises(ValueError, match="conflicting units"):
        P.read_rail(tmp_path / "e.csv")
    (tmp_path / "f.csv").write_text("y_mm,z_m\n" + "\n".join(rows))
    with pytest.raises(ValueError, match="conflicting units"):
        P.read_rail(tmp_path / "f.csv")
    with pytest.raises(ValueError, match="conflicting units"):
        P.read_rail(tmp_path / "a.csv", units="m")
    (tmp_path / "g.csv").write_text("y_mm,z_mm\n" + "\n".join(rows) + "\n1,2,3\n")
    with pytest.raises(ValueError, match="line 9"):
        P.read_rail(tmp_path / "g.csv")
    (tmp_path / "h.csv").write_text("y_mm,z_mm\n" + "\n".join(rows[:3] + ["-15,5"]
                                                              + rows[3:]))
    with pytest.raises(ValueError, match="h.csv.*not a function"):
        P.read_rail(tmp_path / "h.csv")


def test_bounded_reading(tmp_path, monkeypatch):
    f = tmp_path / "big.csv"
    f.write_text("# units: mm\n" + "\n".join(f"{i},{i}" for i in range(100)))
    monkeypatch.setattr(P, "MAX_FILE_BYTES", 100)
    with pytest.raises(ValueError, match="larger than"):
        P.read_rail(f)
    monkeypatch.undo()
    with pytest.raises(ValueError, match="directory"):
        P.read_rail(tmp_path)
    if hasattr(os, "mkfifo"):
        fifo = tmp_path / "pipe.csv"
        os.mkfifo(fifo)
        assert stat.S_ISFIFO(os.stat(fifo).st_mode)
        with pytest.raises(ValueError, match="not a regular file"):
            P.read_rail(fifo)               # refused at once, never blocks


def test_writers_are_atomic(tmp_path, monkeypatch, s1002):
    f = tmp_path / "w.csv"
    f.write_text("previous content")

    def fail(src, dst):
        raise OSError("disk full")
    monkeypatch.setattr(os, "replace", fail)
    with pytest.raises(OSError, match="disk full"):
        P.write_csv(s1002, f)
    assert f.read_text() == "previous content"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["w.csv"]
    monkeypatch.undo()
    with pytest.raises(TypeError, match="Wheel or a Rail"):
        P.write_csv(np.zeros(5), f)
    with pytest.raises(ValueError, match="units"):
        P.write_csv(s1002, f, units="inch")


# --------------------------------------------------------------------------
# the fast block readers against the line-by-line loop (issue 10)

def _read_both(monkeypatch, path, reader):
    """(fast, slow) result of ``reader(path)``: arrays or the error message;
    slow with the fast path switched off (every file then goes through the
    line loop that reads odd files and words every error)."""
    out = []
    for plain in (None, lambda text: False):
        if plain is not None:
            monkeypatch.setattr(P, "_plain_lines", plain)
        try:
            p = reader(path)
            out.append((p.lateral.copy(), p.height.copy(), p.name))
        except ValueError as exc:
            out.append(str(exc))
    monkeypatch.undo()
    return out


def _variants(s1002):
    """(name, text, fast path expected) of SIMPACK and text files: the plain
    ones the fast path reads and the odd ones it must leave to the loop."""
    y = (s1002.lateral * 1e3).tolist()
    z = (s1002.height * 1e3).tolist()
    tab = [f"{a!r}\t{b!r}" for a, b in zip(y, z)]
    head = ("! made by hand\n  header.begin\n    type = 1\n  header.end\n  spline.begin\n"
            "    units.len.f = 1000\n    point.begin\n    ! y z\n")
    tail = "    point.end\n  spline.end\n"
    pr = [("plain.prw", head + "\n".join(tab) + "\n" + tail, True),
          ("weights.prw", head + "\n".join(f"{r} 1.0" for r in tab) + "\n" + tail, True),
          ("commas.prw", head + "\n".join(f"{a!r}, {b!r}" for a, b in zip(y, z)) + "\n" + tail,
           True),
          ("blank-end.prw", head + "\n".join(tab) + "\n\n  \n" + tail, True),
          ("upper.prw", head.replace("point.begin", "POINT.BEGIN") + "\n".join(tab) + "\n"
           + tail.replace("point.end", "Point.End"), False),
          ("mixed-weights.prw", head + "\n".join(r + (" 1" if i % 2 else "")
                                                 for i, r in enumerate(tab)) + "\n" + tail,
           False),
          ("comment-inside.prw", head + "\n".join(tab[:50]) + "\n ! note\n"
           + "\n".join(tab[50:]) + "\n" + tail, False),
          ("trailing-comment.prw", head + "\n".join(tab[:5]) + " ! w\n" + "\n".join(tab[5:])
           + "\n" + tail, False),
          ("crlf.prw", (head + "\n".join(tab) + "\n" + tail).replace("\n", "\r\n"), False),
          ("two-blocks.prw", head + "\n".join(tab[:600]) + "\n" + tail.split("\n")[0]
           + "\n    point.begin\n" + "\n".join(tab[600:]) + "\n" + tail, True),
          ("bad-row.prw", head + "\n".join(tab[:9] + ["1 2 3 4"] + tab[9:]) + "\n" + tail,
           False),
          ("bad-number.prw", head + "\n".join(tab[:9] + ["1 2x"] + tab[9:]) + "\n" + tail,
           False),
          # float() reads 1_0 as 10 in both (the fast path parses with float())
          ("underscore.prw", head + "\n".join(tab[:9] + ["1_0 2"] + tab[9:]) + "\n" + tail,
           True),
          ("no-end.prw", head + "\n".join(tab) + "\n", False),
          ("nonascii.prw", head.replace("by hand", "von Hand, \u00e4") + "\n".join(tab) + "\n"
           + tail, False)]
    chead = "# made by hand\n# units: mm\nlateral_mm,height_mm\n"
    rows = [f"{a!r},{b!r}" for a, b in zip(y, z)]
    tx = [("plain.csv", chead + "\n".join(rows) + "\n", True),
          ("no-newline.csv", chead + "\n".join(rows), True),
          ("spaces.csv", chead + "\n".join(f" {a!r} , {b!r} " for a, b in zip(y, z)) + "\n",
           True),
          ("white.txt", "# units: mm\n" + "\n".join(tab) + "\n\n\n", True),
          ("semicolons.csv", chead.replace(",", ";") + "\n".join(
              f"{a!r};{b!r}".replace(".", ",") for a, b in zip(y, z)) + "\n", False),
          ("late-units.csv", "lateral,height\n" + "\n".join(rows) + "\n# units: mm\n", False),
          ("blank-inside.csv", chead + "\n".join(rows[:20]) + "\n\n" + "\n".join(rows[20:]),
           False),
          ("leading-comma.csv", chead + "\n".join(rows[:20] + [",1 2"] + rows[20:]), False),
          ("empty-field.csv", chead + "\n".join(rows[:20] + ["1,,2"] + rows[20:]), False),
          ("three.csv", chead + "\n".join(rows[:20] + ["1,2,3"] + rows[20:]), False),
          ("mixed-sep.csv", chead + "\n".join(rows[:20] + ["1 2"] + rows[20:]), False),
          ("crlf.csv", (chead + "\n".join(rows) + "\n").replace("\n", "\r\n"), False),
          # read fast, then refused for its header's units as the loop does
          ("units-conflict.csv", chead.replace("# units: mm", "# units: m") + "\n".join(rows),
           True)]
    return pr + tx


def test_fast_readers_equal_the_line_loop(tmp_path, monkeypatch, s1002):
    # Each file read twice: by the fast block reader where it applies and by
    # the line loop alone; the same points (to the bit), names and errors.
    # The plain files must take the fast path (else this compares the loop
    # with itself), the odd ones must not.
    for name, text, fast in _variants(s1002):
        f = tmp_path / name
        f.write_bytes(text.encode("utf-8"))
        if name.endswith(".prw"):
            took = P._simpack_fast_block(P._read_text(f)) is not None
        else:
            first = re.search(r"^[ \t]*-70[.,]0", text, re.M).start()
            took = text.isascii() and "\r" not in text and \
                P._text_rows(text[first:]) is not None
        assert took == fast, name
        a, b = _read_both(monkeypatch, f, P.read_wheel)
        if isinstance(b, str):
            assert a == b, name
        else:
            assert not isinstance(a, str), (name, a)
            for u, v in zip(a, b):
                np.testing.assert_array_equal(u, v, err_msg=name)
    # the plain files hold S1002 itself (the synthetic fleet's files too)
    w = P.read_wheel(tmp_path / "plain.prw")
    np.testing.assert_array_equal(w.lateral, s1002.lateral * 1e3 * 1e-3)


def test_fast_readers_on_a_synthetic_fleet(tmp_path, monkeypatch):
    from wheelset import fleet
    manifest = fleet.write_fleet(tmp_path, 6, seed=3)
    for pair in fleet.read_manifest(manifest):
        for f in (pair.left, pair.right):
            a, b = _read_both(monkeypatch, f, P.read_wheel)
            for u, v in zip(a, b):
                np.testing.assert_array_equal(u, v)
