"""The bicone's API on profile wheelsets (issue 8): position, equilibrium,
orbit, phase_portrait, linearise, and amplitudes of asymmetric pairs.

References, none of them the code under test:
- the bicone's closed forms (position (34)-(35), orbit_info / first
  integral, linearise (54)-(56)) through Wheelset.as_profiles();
- SciPy's solve_ivp of the public ``rates`` (each call a global contact
  search, so a jump is simply where the right-hand side is discontinuous:
  brute force, no event location);
- a root of the zero-yaw delta_r of contact_geometry (the previous issue's
  table solver, not the yawed contact) found by SciPy's brentq;
- the small-amplitude limit of the exact wavelength, and the symmetric pair
  as the limit of vanishing asymmetry.
"""
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

import wheelset
from wheelset import profiles as P

# the bicone (h = 0.2, standard gauge), it through the profile machinery, and
# S1002/60E1 at 1:40: the fixtures of the yawed-contact tests
from test_profile_yaw import bicone, pbicone, s1002  # noqa: F401,E402


def _asym(dR):
    return wheelset.Wheelset.from_profiles(P.s1002(), P.rail_60e1(), inclination=1 / 40,
                                           R0=(0.46, 0.46 + dR))


def _other_wheel(eps):
    """The right wheel a little more hollow: height + eps * lateral^2 [eps in 1/m]."""
    w = P.s1002()
    wr = P.Wheel(w.lateral, w.height + eps * np.asarray(w.lateral) ** 2, name="hollowed")
    return wheelset.Wheelset.from_profiles(w, P.rail_60e1(), inclination=1 / 40, wheel_right=wr)


# ------------------------------------------------------------------ position
def test_position_inverts_bicone_closed_form(bicone, pbicone):
    psi, theta = np.meshgrid(np.linspace(-0.03, 0.03, 7), np.linspace(-2e-3, 2e-3, 7))
    y, z = bicone.position(psi, theta)           # (34), (35) corrected
    roll, zp = pbicone.position(y, psi)
    assert roll.shape == psi.shape and zp.shape == psi.shape
    assert np.max(np.abs(roll - theta)) < 1e-11
    assert np.max(np.abs(zp - z)) < 1e-11
    r0, z0 = pbicone.position(0.0, 0.0)
    assert np.ndim(r0) == 0 and abs(r0) < 1e-15 and abs(z0) < 1e-15


def test_position_broadcasts_and_rejects(s1002):
    roll, z = s1002.position(np.array([[1e-3], [2e-3]]), np.array([0.0, 1e-3, -1e-3]))
    assert roll.shape == (2, 3)
    # zero yaw: the table solver of contact_geometry, an independent route
    cg = s1002.contact_geometry(np.array([1e-3, 2e-3]))
    assert np.max(np.abs(roll[:, 0] - cg.roll)) < 1e-12
    assert np.max(np.abs(z[:, 0] - cg.z)) < 1e-12
    with pytest.raises(ValueError, match="psi"):
        s1002.position(0.0, 0.3)
    with pytest.raises(ValueError, match="finite"):
        s1002.position(np.nan, 0.0)


# --------------------------------------------------------------------- orbit
def test_bicone_orbit_is_the_closed_form_level_set(bicone, pbicone):
    oi = bicone.orbit_info(y_max=3e-3)
    o = pbicone.orbit(64, y_max=3e-3)
    assert o.y.shape == o.psi.shape == o.roll.shape == (64,)
    assert abs(o.psi_max / float(oi.psi_max) - 1) < 1e-8
    assert abs(o.psi_min / float(oi.psi_max) + 1) < 1e-8
    assert abs(o.wavelength / float(oi.wavelength) - 1) < 1e-9
    # every sample on the level set of the bicone's first integral
    fi = bicone.first_integral(o.psi, o.roll)
    assert np.max(np.abs(fi / float(oi.level) - 1)) < 1e-8
    # and at the closed-form lateral position of its (psi, roll)
    y, _ = bicone.position(o.psi, o.roll)
    assert np.max(np.abs(y - o.y)) < 1e-11
    assert o.jump_s.size == 0 and o.y_eq == 0.0


def _brute_orbit(pw, y0, s_end):
    """solve_ivp of the public rates from (y0, 0); d/ds = d/dt at v = 1."""
    def rhs(s, x):
        r = pw.rates(x[0], x[1], 1.0)
        return [float(r[3]), float(r[0])]

    def back(s, x):
        return x[1]
    return solve_ivp(rhs, (0.0, s_end), [y0, 0.0], method="DOP853", rtol=1e-11, atol=1e-14,
                     events=back, dense_output=True)


def test_s1002_orbit_against_brute_force_solve_ivp(s1002):
    a = 3e-3
    o = s1002.orbit(128, y_max=a)
    sol = _brute_orbit(s1002, a, 1.2 * o.wavelength)
    # psi = 0 after half a period and after one
    zeros = sol.t_events[0][sol.t_events[0] > 1e-6]
    assert abs(zeros[0] / (0.5 * o.wavelength) - 1) < 1e-7
    lam_ref = float(zeros[1])
    assert abs(o.wavelength / lam_ref - 1) < 1e-7
    # closed: the brute-force motion returns to its start after one wavelength
    end = sol.sol(lam_ref)
    assert abs(end[0] - a) < 1e-9 and abs(end[1]) < 1e-12
    # the same curve, sample for sample, and the same extreme yaw
    ref = sol.sol(o.s)
    assert np.max(np.abs(ref[0] - o.y)) < 1e-9
    assert np.max(np.abs(ref[1] - o.psi)) < 1e-9
    dense = sol.sol(np.linspace(0, lam_ref, 20001))[1]
    assert abs(o.psi_max - dense.max()) < 1e-8 and abs(o.psi_min - dense.min()) < 1e-8
    # symmetric pair: psi extreme at the centre, turning points +-a
    assert abs(o.y_min + a) < 1e-9
    # the orbit crosses the central branch's jumps: 4 located, pose continuous there
    assert o.jump_s.size == 4
    assert np.all(np.abs(np.abs(o.jump_y) - 2.28e-4) < 2e-6)
    assert np.all(np.diff(o.jump_s) > 0) and np.all(o.jump_s < o.wavelength)
    # with 3 samples too: every jump once round, up to the end of the cycle
    o3 = s1002.orbit(3, y_max=a)
    assert np.array_equal(o3.jump_s, o.jump_s) and o3.psi_max == o.psi_max


def test_orbit_bad_input(s1002):
    with pytest.raises(TypeError, match="one amplitude"):
        s1002.orbit(8, y_max=[1e-3, 2e-3])
    with pytest.raises(ValueError, match="y_max"):
        s1002.orbit(8, y_max=-1e-3)
    with pytest.raises(ValueError, match="n"):
        s1002.orbit(0, y_max=1e-3)
    with pytest.raises(ValueError, match="flange"):
        s1002.orbit(8, y_max=0.015)


# ------------------------------------------------------------ phase portrait
def test_phase_portrait_rows_are_orbits(s1002):
    amps = np.array([1e-3, 2e-3, 4e-3])
    pp = s1002.phase_portrait(amps, 32, workers=2)
    seq = s1002.phase_portrait(amps, 32, workers=1)
    assert pp.y.shape == pp.psi.shape == (3, 32)
    assert np.array_equal(pp.y, seq.y) and np.array_equal(pp.psi, seq.psi)
    lam = s1002.wavelength(amps)
    assert np.array_equal(pp.wavelength, lam)
    assert np.allclose(pp.y[:, 0], amps, rtol=0, atol=1e-15)
    assert np.all(np.diff(pp.psi_max) > 0)


# -------------------------------------------------------------- linearise
def test_bicone_linearise_matches_54_56(bicone, pbicone):
    for v in (30.0, 5.0):
        ref = bicone.linearise(v)
        lin = pbicone.linearise(v)
        # the profile route's theta form uses its own roll slope; convert the
        # (y, psi) coefficients with the closed-form slope of (34) instead
        e = 1e-7
        dy_dth = float(bicone.position(0.0, e)[0] - bicone.position(0.0, -e)[0]) / (2 * e)
        assert abs(lin.b * dy_dth / ref.a01 - 1) < 1e-7
        assert abs(lin.a / dy_dth / ref.b10 - 1) < 1e-7
        assert abs(lin.a01 / ref.a01 - 1) < 1e-7 and abs(lin.b10 / ref.b10 - 1) < 1e-7
        assert abs(lin.omega / ref.omega - 1) < 1e-7
        assert abs(lin.wavelength / float(bicone.wavelength()) - 1) < 1e-7
    assert lin.error < 1e-7


def test_s1002_linearise_is_the_small_amplitude_limit(s1002):
    lin = s1002.linearise(30.0)
    lo, hi = lin.y_range
    assert abs(lo + 2.2591e-4) < 1e-8 and abs(hi - 2.2591e-4) < 1e-8
    # inside the central branch the wavelength tends to 2 pi v / omega as
    # y_max^2 (a smooth, reversible, symmetric field)
    a = np.array([5e-6, 1e-5, 2e-5])
    d = lin.wavelength / s1002.wavelength(a) - 1
    assert np.all(np.diff(np.abs(d)) > 0)
    assert abs(d[1] / d[2] - 0.25) < 0.01
    c = (d[1] - d[0]) / (a[1] ** 2 - a[0] ** 2)
    assert abs(d[0] - c * a[0] ** 2) < 1e-6        # extrapolated to y_max = 0
    assert lin.error < 1e-5
    assert abs(lin.conicity / s1002.equivalent_conicity(5e-6, method="exact") - 1) < 3e-5
    with pytest.raises(ValueError, match="v"):
        s1002.linearise(0.0)


# ---------------------------------------------------------- asymmetric pairs
@pytest.mark.parametrize("make, size", [(_asym, 1e-5), (_asym, 1e-6), (_other_wheel, 1e-2)])
def test_asymmetric_equilibrium_is_the_root_of_delta_r(make, size):
    pw = make(size)
    eq = pw.equilibrium()
    assert not eq.symmetric and eq.smooth
    ref = brentq(lambda y: float(pw.contact_geometry(np.array([y])).delta_r[0]), -2e-4, 2e-4,
                 xtol=1e-16)
    assert abs(eq.y - ref) < 1e-12
    assert eq.branch[0] < eq.y < eq.branch[1]
    # the orbit of amplitude a passes through (y_eq + a, 0)
    o = pw.orbit(16, y_max=3e-3)
    assert abs(o.y[0] - (eq.y + 3e-3)) < 1e-15 and o.psi[0] == 0.0
    assert abs(o.y_start - o.y_max - o.y_eq) < 1e-15


@pytest.mark.parametrize("make, sizes", [(_asym, (1e-5, 1e-6, 1e-7)),
                                         (_other_wheel, (1e-2, 1e-3, 1e-4))])
def test_asymmetric_wavelength_tends_to_symmetric(s1002, make, sizes):
    lam0 = float(s1002.wavelength(3e-3))
    diffs = [abs(float(make(a).wavelength(3e-3)) / lam0 - 1) for a in sizes]
    assert diffs[2] < 3e-5
    assert diffs[1] < 0.2 * diffs[0] and diffs[2] < 0.2 * diffs[1]
    assert diffs[0] > 1e-6        # the asymmetry does change the wavelength


def test_asymmetric_equilibrium_at_a_jump():
    # 0.1 mm of radius difference puts the zero of delta_r onto a contact jump
    pw = _asym(1e-4)
    eq = pw.equilibrium()
    cg = pw.contact_geometry(np.array([eq.y - 1e-7, eq.y + 1e-7]))
    assert not eq.smooth
    assert np.sign(cg.delta_r[0]) != np.sign(cg.delta_r[1])
    with pytest.raises(ValueError, match="contact jump"):
        pw.linearise(30.0)
    assert np.isfinite(pw.wavelength(2e-3))


def test_symmetric_pair_equilibrium_is_zero(s1002, pbicone):
    for pw in (s1002, pbicone):
        eq = pw.equilibrium()
        assert eq.y == 0.0 and eq.symmetric and eq.smooth
        assert abs(float(pw.delta_r(0.0))) < 1e-15


def test_bracketed_root_against_brentq_and_a_jump():
    from wheelset._profile_orbits import bracketed_root
    f = lambda x: math.cos(x) - x
    assert abs(bracketed_root(f, 0.0, 1.0) - brentq(f, 0.0, 1.0, xtol=1e-16)) < 1e-15
    # a sign change by a jump, as delta_r at a contact jump: the root is the jump
    assert abs(bracketed_root(lambda x: 1.0 if x > 0.3 else -1.0, 0.0, 1.0, xtol=1e-13)
               - 0.3) < 1e-12
    with pytest.raises(ValueError, match="no sign change"):
        bracketed_root(f, 0.0, 0.5)


def test_pair_without_a_centre():
    # radii 10 mm apart: delta_r keeps its sign up to the flange
    pw = _asym(1e-2)
    with pytest.raises(ValueError, match="no stable centre"):
        pw.equilibrium()
    with pytest.raises(ValueError, match="no stable centre"):
        pw.wavelength(2e-3)
    # 5 mm apart: the centre moves onto the flange root (contact angle 27 degrees)
    eq = _asym(5e-3).equilibrium()
    assert 7e-3 < eq.y < 8e-3
