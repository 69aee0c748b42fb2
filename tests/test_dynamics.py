"""Trajectories of wheelset.simulate against independent references.

References used here (none of them is the package restated):
- the exact first integral must stay constant along integrated motions;
- periods from event-located crossings must equal periods from the package's
  quadrature (two unrelated computations);
- the linear frequency (56) and Klingel's (7), written out here from the
  geometry (alpha, d0, R0, r);
- SciPy's DOP853 on the corrected rates (44)-(46), written out here from first
  principles (parameters derived here from alpha, d0, R0, r).
"""
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import wheelset
import reference as ref

V = 1.0
RTOL = 5e-14   # 1e-13 gives a drift of 1.1e-11 on the large fig5 orbit over 100 periods
ATOL = 1e-18   # the first integral is O(amplitude^2): absolute errors must be tiny


# --------------------------------------------------------------- references
derived = ref.derived
my_rates = ref.corrected_rates


def scipy_traj(g, y0, t_span, v, t_eval, rtol=1e-12, atol=1e-16):
    sol = solve_ivp(lambda t, y: my_rates(g, y[0], y[1], v), t_span, y0, method="DOP853",
                    rtol=rtol, atol=atol, t_eval=t_eval, dense_output=False)
    assert sol.status == 0
    return sol


def omega56(g, v):
    h, d, R, k, l = derived(g)
    return abs(v) / (d * (1 - l) * math.sqrt(k - 1 + l))


def omega_klingel(g, v):
    return abs(v) * math.sqrt(math.tan(g.alpha) / (g.R0 * g.d0))


GEOMS = {
    "sg0.05": lambda: wheelset.standard_gauge(0.05),
    "sg0.2": lambda: wheelset.standard_gauge(0.2),
    "sg0.5": lambda: wheelset.standard_gauge(0.5),
    "fig5": wheelset.fig5,
}


def large_psi(name, g):
    # a good fraction of the largest physical closed orbit: beyond psi_max ~ 0.3,
    # 0.55, 0.7, 0.75 a contact leaves its cone flank (ModelDomainWarning), and
    # a physical-time motion ends there
    return {"sg0.05": 0.2, "sg0.2": 0.4, "sg0.5": 0.55, "fig5": 0.7}[name]


def amplitude(name, g, kind):
    if kind == "small":
        return float(g.orbit_info(y_max=1e-3).psi_max)
    return large_psi(name, g)


CASES = [(n, k) for n in GEOMS for k in ("small", "large")]


# ------------------------------------------------------- first integral
@pytest.mark.parametrize("name,kind", CASES)
def test_first_integral_conserved_100_periods(name, kind):
    g = GEOMS[name]()
    psi0 = amplitude(name, g, kind)
    T = g.period(V, psi_max=psi0)
    tr = g.simulate(psi0, 0.0, (0.0, 100 * T), V, rtol=RTOL, atol=ATOL)
    assert tr.status == 0, tr.message
    phi = g.first_integral(tr.psi, tr.theta)
    phi0 = g.first_integral(psi0, 0.0)
    drift = np.max(np.abs(phi - phi0)) / phi0
    print(f"{name} {kind} psi0={psi0:.4g}: first-integral drift over 100 periods {drift:.2e}"
          f" ({len(tr.t)} steps, nfev {tr.nfev})")
    assert drift < 1e-11


@pytest.mark.parametrize("name,kind", CASES)
def test_event_periods_equal_quadrature(name, kind):
    g = GEOMS[name]()
    psi0 = amplitude(name, g, kind)
    T = g.period(V, psi_max=psi0)
    for ev in ("yaw_zero", "lateral_zero"):
        tr = g.simulate(psi0, 0.0, (0.0, 20.5 * T), V, rtol=RTOL, atol=ATOL,
                        events={"name": ev, "direction": 1})
        assert tr.status == 0, tr.message
        te = tr.t_events[0]
        assert len(te) == 20
        err = np.max(np.abs(np.diff(te) / T - 1))
        print(f"{name} {kind} {ev}: event period vs quadrature {err:.2e}")
        assert err < 1e-10
        # from (psi_max, 0) psi first crosses zero upwards after 3/4 of a period
        if ev == "yaw_zero":
            assert te[0] == pytest.approx(0.75 * T, rel=1e-10)


def test_rtol_is_honoured():
    """With a negligible atol, rtol alone must control the error (as in SciPy)."""
    g = wheelset.fig5()
    psi0, tend = 0.6, 10.0
    t_eval = np.linspace(0, tend, 51)
    ref = scipy_traj(g, [psi0, 0.0, 0.0], (0, tend), V, t_eval, rtol=1e-13, atol=1e-20)
    nfev, err = {}, {}
    for rtol in (1e-5, 1e-12):
        tr = g.simulate(psi0, 0.0, (0, tend), V, rtol=rtol, atol=1e-20, t_eval=t_eval,
                        method="DOP853")
        assert tr.status == 0, (rtol, tr.message)
        nfev[rtol] = tr.nfev
        err[rtol] = np.max(np.abs(tr.psi - ref.y[0]))
    print("nfev", nfev, "err", err)
    assert nfev[1e-5] < nfev[1e-12] / 3
    assert err[1e-12] < 1e-9
    assert 1e-12 < err[1e-5] < 1e-3


def test_pure_relative_tolerance_atol_zero():
    """atol = 0 is documented as allowed: a pure relative error control."""
    g = wheelset.fig5()
    tr = g.simulate(0.5, 0.0, (0, 5.0), V, rtol=1e-10, atol=0.0)
    assert tr.status == 0, tr.message


# ------------------------------------------------------- small amplitude
@pytest.mark.parametrize("name", list(GEOMS))
def test_small_amplitude_limit_is_56(name):
    g = GEOMS[name]()
    w = omega56(g, V)
    assert g.omega(V) == pytest.approx(w, rel=1e-13)
    T0 = 2 * math.pi / w
    A = np.array([4e-2, 2e-2, 1e-2, 5e-3]) * min(1.0, 0.2 / g.h)
    dev = np.array([g.period(V, psi_max=a) / T0 - 1 for a in A])
    ratios = dev[:-1] / dev[1:]
    print(f"{name}: T(A)/T0-1 = {dev}, successive ratios {ratios}")
    # O(A^2): halving the amplitude divides the deviation by 4
    assert np.all(np.abs(ratios - 4) < 0.02)
    assert np.all(np.diff(np.abs(ratios - 4)) < 0)   # and the next term is smaller again
    # and the simulated period at a small amplitude agrees
    a = A[-1]
    tr = g.simulate(a, 0.0, (0, 3.1 * T0), V, rtol=RTOL, atol=ATOL,
                    events={"name": "yaw_zero", "direction": 1})
    Ts = np.diff(tr.t_events[0])
    assert np.all(np.abs(Ts / T0 - 1 - dev[-1]) < 1e-10)


def test_klingel_limit_l_to_zero():
    for h, k in ((0.2, 3.0), (0.05, 13.0)):
        for l in (1e-3, 1e-6, 1e-9):
            g = wheelset.Wheelset.from_dimensionless(h=h, l=l, k=k, d=0.8)
            TK = 2 * math.pi / omega_klingel(g, V)
            T = g.period(V, psi_max=1e-5)
            # linear theory (57): T = TK sqrt(1 - l); the amplitude term is ~1e-10
            assert T / TK == pytest.approx(math.sqrt(1 - l), rel=1e-8)
            if l <= 1e-6:
                assert abs(T / TK - 1) < 1e-6
            assert g.omega_klingel(V) == pytest.approx(omega_klingel(g, V), rel=1e-13)


# --------------------------------------------------------- against SciPy
@pytest.mark.parametrize("name,psi0,theta0", [("fig5", 0.6, 0.0), ("fig5", 0.2, 0.1),
                                              ("sg0.2", 3e-3, 0.0), ("sg0.05", 0.2, 0.01)])
def test_against_scipy_dop853(name, psi0, theta0):
    g = GEOMS[name]()
    T = 2 * math.pi / omega56(g, V) * 1.2
    tend = 3 * T
    t_eval = np.linspace(0, tend, 301)
    ref = scipy_traj(g, [psi0, theta0, 0.3], (0, tend), V, t_eval,
                     rtol=1e-12, atol=1e-14 * max(abs(psi0), abs(theta0)))
    tr = g.simulate(psi0, theta0, (0, tend), V, phi0=0.3, x0=1.5, rtol=1e-12,
                    atol=1e-16, t_eval=t_eval)
    assert tr.status == 0, tr.message
    np.testing.assert_array_equal(tr.t, t_eval)
    amp_psi = np.max(np.abs(ref.y[0]))
    amp_th = np.max(np.abs(ref.y[1]))
    e_psi = np.max(np.abs(tr.psi - ref.y[0])) / amp_psi
    e_th = np.max(np.abs(tr.theta - ref.y[1])) / amp_th
    e_phi = np.max(np.abs(tr.phi - ref.y[2])) / np.max(np.abs(ref.y[2]))
    print(f"{name} ({psi0}, {theta0}): vs SciPy psi {e_psi:.1e} theta {e_th:.1e} phi {e_phi:.1e}")
    assert e_psi < 1e-9 and e_th < 1e-9 and e_phi < 1e-9
    # x = x0 + v t (42) and y, z from the pose
    np.testing.assert_array_equal(tr.x, 1.5 + V * tr.t)
    y, z = g.position(tr.psi, tr.theta)
    np.testing.assert_allclose(tr.y, y, rtol=0, atol=1e-15)


def test_scipy_rates_match_package_rates():
    """Sanity of the reference itself: the two rate formulas agree pointwise."""
    rng = np.random.default_rng(1)
    for name in GEOMS:
        g = GEOMS[name]()
        psi = rng.uniform(-0.3, 0.3, 50)
        th = rng.uniform(-0.1, 0.1, 50)
        mine = my_rates(g, psi, th, 2.5)
        got = g.rates(psi, th, 2.5)
        for a, b in zip(mine, got):
            np.testing.assert_allclose(b, a, rtol=1e-12, atol=1e-15)


# ----------------------------------------------- sampling, direction, phi, x
def test_t_eval_sampling_and_steps():
    g = wheelset.fig5()
    t_eval = np.linspace(0.0, 7.0, 97)
    tr = g.simulate(0.4, 0.0, (0, 7.0), V, t_eval=t_eval, rtol=RTOL, atol=ATOL)
    np.testing.assert_array_equal(tr.t, t_eval)
    steps = g.simulate(0.4, 0.0, (0, 7.0), V, rtol=RTOL, atol=ATOL)
    assert steps.t[0] == 0.0 and steps.t[-1] == 7.0
    assert np.all(np.diff(steps.t) > 0)
    # the dense output at t_eval agrees with SciPy
    ref = scipy_traj(g, [0.4, 0.0, 0.0], (0, 7.0), V, t_eval, rtol=1e-13, atol=1e-18)
    np.testing.assert_allclose(tr.psi, ref.y[0], rtol=0, atol=1e-10)
    np.testing.assert_allclose(tr.theta, ref.y[1], rtol=0, atol=1e-10)
    # empty t_eval: no samples, no crash
    tr0 = g.simulate(0.4, 0.0, (0, 1.0), V, t_eval=[])
    assert len(tr0.t) == 0 and tr0.status == 0


def test_backward_integration_returns_to_start():
    g = wheelset.fig5()
    psi0, th0 = 0.35, 0.12
    fwd = g.simulate(psi0, th0, (0, 9.0), V, phi0=0.2, rtol=RTOL, atol=ATOL)
    assert fwd.status == 0
    back = g.simulate(fwd.psi[-1], fwd.theta[-1], (9.0, 0.0), V, phi0=fwd.phi[-1],
                      x0=fwd.x[-1] - V * 9.0, rtol=RTOL, atol=ATOL)
    assert back.status == 0
    assert back.t[0] == 9.0 and back.t[-1] == 0.0 and np.all(np.diff(back.t) < 0)
    assert abs(back.psi[-1] - psi0) < 1e-11
    assert abs(back.theta[-1] - th0) < 1e-11
    assert abs(back.phi[-1] - 0.2) < 1e-10
    assert back.x[-1] == pytest.approx(0.0, abs=1e-13)
    # t1 < t0 from the start state agrees with SciPy backwards
    t_eval = np.linspace(0, -5.0, 41)
    tb = g.simulate(psi0, th0, (0, -5.0), V, t_eval=t_eval, rtol=RTOL, atol=ATOL)
    ref = scipy_traj(g, [psi0, th0, 0.0], (0, -5.0), V, t_eval, rtol=1e-13, atol=1e-18)
    np.testing.assert_allclose(tb.psi, ref.y[0], atol=1e-10, rtol=0)
    np.testing.assert_allclose(tb.phi, ref.y[2], atol=1e-9, rtol=0)


def test_phi_and_x():
    g = wheelset.standard_gauge(0.2)
    info = g.orbit_info(y_max=1e-3)
    v, x0 = 30.0, -4.0
    T = float(g.period(v, y_max=1e-3))
    tr = g.simulate(info.psi_max, 0.0, (0, 50 * T), v, x0=x0, rtol=RTOL, atol=ATOL,
                    t_eval=np.linspace(0, 50 * T, 1001))
    np.testing.assert_array_equal(tr.x, x0 + v * tr.t)
    mean_rate = (tr.phi[-1] - tr.phi[0]) / (tr.t[-1] - tr.t[0])
    # steady spin (53): v / (d h (k - 1 + l)) = v / R0; O(A^2) ~ 1e-6 correction here
    assert mean_rate == pytest.approx(v / g.R0, rel=1e-5)
    assert np.all(np.diff(tr.phi) > 0)
    # negative speed: everything runs backwards in x, the same orbit
    trn = g.simulate(info.psi_max, 0.0, (0, 5 * T), -v, x0=x0, rtol=RTOL, atol=ATOL)
    np.testing.assert_array_equal(trn.x, x0 - v * trn.t)
    assert trn.phi[-1] < 0


# ------------------------------------------------------------ pseudo-time
@pytest.mark.parametrize("name,psi0", [("fig5", 0.7), ("fig5", 0.05), ("sg0.2", 0.3)])
def test_pseudo_time(name, psi0):
    g = GEOMS[name]()
    info = g.orbit_info(psi_max=psi0)
    T = float(g.period(V, psi_max=psi0))
    tp = float(info.tau_period)
    tr = g.simulate(psi0, 0.0, (0.0, 3 * tp), V, time="pseudo", rtol=RTOL, atol=ATOL,
                    events={"name": "yaw_zero", "direction": 1})
    assert tr.status == 0, tr.message
    assert tr.tau is not None and tr.tau[0] == 0.0 and tr.tau[-1] == 3 * tp
    assert np.all(np.diff(tr.t) > 0), "t(tau) must be monotone on a physical orbit"
    # after three pseudo periods: back at the start, and t = 3 T
    assert abs(tr.psi[-1] - psi0) < 1e-10 * psi0
    assert abs(tr.theta[-1]) < 1e-10 * psi0
    assert tr.t[-1] == pytest.approx(3 * T, rel=1e-10)
    # event times in pseudo-time runs are physical times
    assert np.max(np.abs(np.diff(tr.t_events[0]) / T - 1)) < 1e-10
    # the tau period: psi(tau) along one period returns; half period at psi = -psi0
    half = g.simulate(psi0, 0.0, (0.0, 0.5 * tp), V, time="pseudo", rtol=RTOL, atol=ATOL)
    assert half.psi[-1] == pytest.approx(-psi0, rel=1e-10)
    assert abs(half.theta[-1]) < 1e-10 * psi0
    # the physical run at the sampled t(tau) is the same motion
    ph = g.simulate(psi0, 0.0, (0.0, tr.t[-1]), V, t_eval=tr.t, rtol=RTOL, atol=ATOL)
    np.testing.assert_allclose(ph.psi, tr.psi, rtol=0, atol=1e-9 * psi0)
    np.testing.assert_allclose(ph.theta, tr.theta, rtol=0, atol=1e-9 * psi0)
    np.testing.assert_allclose(ph.phi, tr.phi, rtol=1e-9, atol=1e-9)
    assert np.max(np.abs(ph.psi)) == pytest.approx(psi0, rel=1e-9)
    # dt/dtau = 1/B against the physical B
    dtdtau = np.gradient(tr.t, tr.tau)
    mid = slice(5, -5)
    np.testing.assert_allclose(dtdtau[mid], 1 / g.B(tr.psi, tr.theta, V)[mid], rtol=1e-2)


# ------------------------------------------------------------------ events
@pytest.mark.parametrize("name,amp", [("fig5", dict(psi_max=0.6)), ("sg0.2", dict(y_max=3e-3)),
                                      ("sg0.05", dict(y_max=1e-3))])
def test_lateral_extremum_is_y_max(name, amp):
    g = GEOMS[name]()
    info = g.orbit_info(**amp)
    T = float(g.period(V, **amp))
    tr = g.simulate(float(info.psi_max), 0.0, (0, 4 * T), V, rtol=RTOL, atol=ATOL,
                    events=["lateral_extremum", "yaw_extremum"])
    assert tr.status == 0
    ye = tr.state_events[0]
    assert len(ye) >= 7
    y, _ = g.position(ye[:, 0], ye[:, 1])
    np.testing.assert_array_equal(tr.y_events[0], y)
    np.testing.assert_allclose(np.abs(y), info.y_max, rtol=1e-9)
    # lateral extrema alternate in sign, half a period apart
    assert np.all(np.sign(y[1:]) == -np.sign(y[:-1]))
    np.testing.assert_allclose(np.diff(tr.t_events[0]), T / 2, rtol=1e-9)
    # yaw extrema at +-psi_max
    np.testing.assert_allclose(np.abs(tr.state_events[1][:, 0]), info.psi_max, rtol=1e-10)
    # the trajectory never exceeds y_max
    assert np.max(np.abs(tr.y)) <= info.y_max * (1 + 1e-12)


def test_terminal_event_and_level_events():
    g = wheelset.fig5()
    T = float(g.period(V, psi_max=0.5))
    t_eval = np.linspace(0, 10 * T, 2001)
    full = g.simulate(0.5, 0.0, (0, 10 * T), V, t_eval=t_eval, rtol=RTOL, atol=ATOL)
    tr = g.simulate(0.5, 0.0, (0, 10 * T), V, t_eval=t_eval, rtol=RTOL, atol=ATOL,
                    events={"name": "yaw_zero", "direction": 1, "terminal": 3})
    assert tr.status == 1 and tr.success     # SciPy's code for a terminal event
    te = tr.t_events[0]
    assert len(te) == 3
    assert te[-1] == pytest.approx(2.75 * T, rel=1e-10)
    n = len(tr.t)
    assert n > 1 and tr.t[-1] <= te[-1]
    np.testing.assert_array_equal(tr.t, t_eval[:n])
    assert t_eval[n] > te[-1] or n == len(t_eval)
    np.testing.assert_allclose(tr.psi, full.psi[:n], rtol=0, atol=1e-13)
    assert abs(tr.state_events[0][-1, 0]) < 1e-12
    # level event on x: fires at t = (10 - x0) / v
    for v, x0 in ((1.0, 0.0), (3.0, 2.0), (-2.0, 30.0)):
        r = g.simulate(0.5, 0.0, (0, 20.0), v, x0=x0, rtol=RTOL, atol=ATOL,
                       events={"name": "x", "value": 10.0})
        assert len(r.t_events[0]) == 1
        assert r.t_events[0][0] == pytest.approx((10.0 - x0) / v, rel=1e-12, abs=1e-12)
    # level event on psi with a direction
    r = g.simulate(0.5, 0.0, (0, 2 * T), V, rtol=RTOL, atol=ATOL,
                   events=[{"name": "psi", "value": 0.25, "direction": -1},
                           {"name": "psi", "value": 0.25, "direction": 1}])
    np.testing.assert_allclose(r.state_events[0][:, 0], 0.25, atol=1e-13)
    np.testing.assert_allclose(r.state_events[1][:, 0], 0.25, atol=1e-13)
    assert np.all(r.state_events[0][:, 1] > 0) and np.all(r.state_events[1][:, 1] < 0)
    assert len(r.t_events[0]) == 2 and len(r.t_events[1]) == 2


# ------------------------------------------------------------------ domain
def test_fig5_orbit_leaving_the_flanks_ends_with_a_domain_message():
    """A physical motion ends, with a status naming why, where a contact
    leaves its cone flank; the samples before are intact.

    (For the Fig. 5 set every state on the flanks lies inside the separatrix,
    so this is how a physical trajectory reaches the end of the model.)
    """
    g = wheelset.fig5()
    psi0, th0 = 0.85, 0.0
    assert g.contact(psi0, th0).status.max() == 0          # starts on the flanks
    tr = g.simulate(psi0, th0, (0, 100.0), V)
    assert tr.status < 0 and not tr.success
    assert len(tr.t) > 1
    assert np.all(np.isfinite(tr.psi)) and np.all(np.isfinite(tr.theta))
    assert np.all(np.isfinite(tr.phi))
    assert tr.t[-1] < 100.0
    # the samples before the end are the motion (SciPy agrees on the first part)
    m = tr.t < 0.8 * tr.t[-1]
    ref = scipy_traj(g, [psi0, th0, 0.0], (0, tr.t[m][-1]), V, tr.t[m], rtol=1e-12)
    np.testing.assert_allclose(tr.psi[m], ref.y[0], atol=1e-8, rtol=0)
    print("message:", tr.message)
    assert "flank" in tr.message, tr.message
    # where it ended, a contact is at the edge of its flank (first principles:
    # the rolling radius or the axial coordinate of a contact reaches 0)
    c = g.contact(tr.psi[-1], tr.theta[-1])
    edge = min(np.min(c.rolling_radius) / g.R0, c.chi[0] / g.d0, -c.chi[1] / g.d0)
    assert abs(edge) < 1e-5, edge


def test_physical_start_off_the_flanks_is_refused():
    g = wheelset.fig5()
    assert g.contact(0.5, 0.6).status.max() > 0
    with pytest.raises(ValueError, match="flank"):
        g.simulate(0.5, 0.6, (0, 1.0), V)


def test_pseudo_time_reaches_singular_line():
    g = wheelset.fig5()
    tr = g.simulate(0.5, 0.6, (0, 100.0), V, time="pseudo")
    assert tr.status < 0
    assert "singular line" in tr.message
    assert len(tr.t) > 1 and np.all(np.isfinite(tr.psi)) and np.all(np.isfinite(tr.t))
    # the run ends at the margin (1e-6) of the singular line, located to the
    # root finder's tolerance on either side of it
    assert abs(1 - (g.h * math.tan(tr.psi[-1])) ** 2 - 1e-6) < 1e-12
    assert abs(tr.psi[-1]) < g.psi_singular
    # backward as well
    tb = g.simulate(0.5, 0.6, (0, -100.0), V, time="pseudo")
    assert tb.status < 0 and "singular line" in tb.message
    assert tb.psi[-1] > 0


# -------------------------------------------------------------- bad input
BAD = [
    (dict(rtol=0.0), ValueError, "rtol"),
    (dict(rtol=-1e-8), ValueError, "rtol"),
    (dict(rtol=1.0), ValueError, "rtol"),
    (dict(rtol=2.0), ValueError, "rtol"),
    (dict(rtol=float("nan")), ValueError, "rtol"),
    (dict(atol=-1.0), ValueError, "atol"),
    (dict(t_span=(0.0, math.inf)), ValueError, "t_span"),
    (dict(t_span=(float("nan"), 1.0)), ValueError, "t_span"),
    (dict(t_span=(0.0, 1.0, 2.0)), (TypeError, ValueError), "t_span"),
    (dict(t_span=(1.0,)), (TypeError, ValueError), "t_span"),
    (dict(t_span=5.0), (TypeError, ValueError), "t_span"),
    (dict(psi0=1.2), ValueError, "psi0"),
    (dict(psi0=-1.2), ValueError, "psi0"),
    (dict(psi0=float("nan")), ValueError, "psi0"),
    (dict(theta0=math.inf), ValueError, "theta0"),
    (dict(v=0.0), ValueError, "v"),
    (dict(v=float("nan")), ValueError, "v"),
    (dict(t_eval=[0.0, 2.0]), ValueError, "t_eval"),
    (dict(t_eval=[-0.1, 0.5]), ValueError, "t_eval"),
    (dict(t_eval=[0.5, 0.2]), ValueError, "t_eval"),
    (dict(t_eval=[0.1, float("nan")]), ValueError, "t_eval"),
    (dict(max_steps=0), ValueError, "max_steps"),
    (dict(max_steps=-3), ValueError, "max_steps"),
    (dict(max_steps=10 ** 12), ValueError, "max_steps"),
    (dict(max_steps=2.5), TypeError, "max_steps"),
    (dict(max_step=0.0), ValueError, "max_step"),
    (dict(max_step=-1.0), ValueError, "max_step"),
    (dict(events="bogus"), ValueError, "bogus"),
    (dict(events={"name": "yaw_zero", "direction": 2}), ValueError, "direction"),
    (dict(events={"name": "yaw_zero", "direction": "up"}), (TypeError, ValueError), "direction"),
    (dict(time="imaginary"), ValueError, "time"),
]


@pytest.mark.parametrize("kw,exc,word", BAD, ids=[f"{w}-{i}" for i, (_, _, w) in enumerate(BAD)])
def test_bad_input(kw, exc, word):
    g = wheelset.fig5()
    args = dict(psi0=0.1, theta0=0.0, t_span=(0.0, 1.0), v=1.0)
    args.update(kw)
    with pytest.raises(exc) as ei:
        g.simulate(**args)
    assert word in str(ei.value), str(ei.value)


def test_backward_t_eval_must_be_sorted_backwards():
    g = wheelset.fig5()
    with pytest.raises(ValueError, match="t_eval"):
        g.simulate(0.1, 0.0, (1.0, 0.0), 1.0, t_eval=[0.2, 0.5])
    tr = g.simulate(0.1, 0.0, (1.0, 0.0), 1.0, t_eval=[0.5, 0.2])
    assert tr.status == 0 and len(tr.t) == 2


def test_max_steps_partial_result():
    g = wheelset.fig5()
    tr = g.simulate(0.3, 0.0, (0, 1000.0), V, max_steps=5)
    assert tr.status < 0 and not tr.success
    assert "max_steps" in tr.message
    assert 1 < len(tr.t) <= 6 and tr.t[-1] < 1000.0
    full = g.simulate(0.3, 0.0, (0, tr.t[-1]), V, t_eval=tr.t)
    np.testing.assert_allclose(tr.psi, full.psi, atol=1e-9)


def test_per_component_tolerances():
    g = wheelset.standard_gauge(0.2)
    kw = dict(t_span=(0, 2.0), v=30.0, atol=1e-20, method="DOP853")
    same = g.simulate(0.002, 0.0, rtol=(1e-11,) * 3, **kw)
    scalar = g.simulate(0.002, 0.0, rtol=1e-11, **kw)
    np.testing.assert_array_equal(same.psi, scalar.psi)
    # the spin phi grows without bound, so its relative tolerance governs the
    # steps: loosening it alone must let the integrator take fewer steps
    loose_phi = g.simulate(0.002, 0.0, rtol=(1e-11, 1e-11, 1e-4), **kw)
    assert loose_phi.nfev < scalar.nfev, (loose_phi.nfev, scalar.nfev)
    for bad in [(1e-8, 1e-8), np.ones((2, 3)) * 1e-8]:
        with pytest.raises(ValueError, match="rtol"):
            g.simulate(0.002, 0.0, rtol=bad, **kw)
    with pytest.raises(ValueError, match="atol"):
        g.simulate(0.002, 0.0, atol=(1e-8, -1.0, 1e-8), t_span=(0, 1), v=30.0)


def test_pseudo_time_events_carry_both_times():
    f = wheelset.fig5()
    tr = f.simulate(0.3, 0.0, (0, 60), 1.0, time="pseudo",
                    events={"name": "yaw_zero", "direction": 1}, rtol=1e-12, atol=1e-15)
    tau_period = float(f.orbit_info(psi_max=0.3).tau_period)
    T = float(f.period(1.0, psi_max=0.3))
    np.testing.assert_allclose(np.diff(tr.tau_events[0]), tau_period, rtol=1e-9)
    np.testing.assert_allclose(np.diff(tr.t_events[0]), T, rtol=1e-9)
