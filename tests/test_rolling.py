"""Rolling without slip: the material contact points of the wheelset are at rest.

The velocity of the body's material point at each contact is computed by
finite differences of the rigid motion u(t) = R(t) b + X(t), with y, z from
the independent reference contact solver (tests/reference.py).  No slip
means it is zero; this is checked for the package's rates and shown to fail
for the paper's printed (45).
"""
import math

import numpy as np
import pytest

import reference as ref
from conftest import LARGE_ANGLE_GEOMETRIES, large_angle_states
import wheelset
from conftest import random_cases

N_CASES = 200
TOL_SLIP = 1e-8      # relative to |v|


@pytest.fixture(scope="module")
def cases():
    rng = np.random.default_rng(5)
    out = []
    for G, g, psi, theta in random_cases(N_CASES, seed=21):
        phi = rng.uniform(-math.pi, math.pi)
        v = rng.choice([-1.0, 1.0]) * rng.uniform(0.5, 60.0)
        out.append((G, g, psi, theta, phi, v))
    return out


def slip(G, psi, theta, phi, rates, v):
    """max |velocity of the material contact points| / |v|."""
    vel = ref.contact_velocity(G, psi, theta, phi, rates, v)
    return float(np.max(np.abs(vel))) / abs(v)


def test_no_slip_package_rates(cases):
    worst = 0.0
    for G, g, psi, theta, phi, v in cases:
        rates = g.rates(psi, theta, v)
        s = slip(G, psi, theta, phi, rates, v)
        worst = max(worst, s)
        assert s < TOL_SLIP, (G, psi, theta, phi, v, rates, s)
    print(f"\nworst no-slip contact velocity {worst:.3e} |v| over {len(cases)} cases")


def test_no_slip_detects_wrong_rates(cases):
    """The check has teeth: perturbing any one rate by 1e-4 relative is detected."""
    G, g, psi, theta, phi, v = cases[0]
    rates = np.array(g.rates(psi, theta, v), dtype=float)
    for i in range(3):
        bad = rates.copy()
        bad[i] += 1e-4 * max(abs(rates[i]), abs(v) / G.d)
        assert slip(G, psi, theta, phi, bad, v) > 1e3 * TOL_SLIP


# ------------------------------------------------------- the paper's (43)-(46)
def paper_rates(G, psi, theta, v):
    """(44), printed (45), (46) with B of (43) including the erratum factor."""
    h, k, l, d = G.h, G.k, G.l, G.d
    q2 = 1 - h * h * math.tan(psi) ** 2
    C = (math.cos(theta) * math.cos(psi) - l) / math.cos(psi) ** 2
    B = (v * h / d) * (math.sqrt(q2) / math.cos(psi)) / (
        C * (k - C) * h * h + math.sin(theta) ** 2 * q2)
    dpsi = -math.sin(theta) * B                                   # (44)
    dtheta = h * h * math.sin(psi) / q2 * (k - C) * B             # (45) as printed
    dphi = C * B                                                  # (46)
    return dpsi, dtheta, dphi, B


def test_paper_44_46_agree_45_printed_slips(cases):
    worst_slip_printed = math.inf
    for G, g, psi, theta, phi, v in cases:
        dpsi, dtheta, dphi, B = paper_rates(G, psi, theta, v)
        rp, rt, rf = g.rates(psi, theta, v)
        scale = abs(v) / G.d
        assert abs(rp - dpsi) < 1e-12 * scale, (G, psi, theta)
        assert abs(rf - dphi) < 1e-12 * scale, (G, psi, theta)
        assert abs(g.B(psi, theta, v) - B) < 1e-12 * abs(B)
        if abs(psi) > 0.1:
            s = slip(G, psi, theta, phi, (dpsi, dtheta, dphi), v)
            worst_slip_printed = min(worst_slip_printed, s)
            assert s > 1e3 * TOL_SLIP, (
                f"printed (45) does not slip at psi={psi}: {s:.3e}")
    print(f"\nprinted (45): smallest contact velocity at |psi|>0.1: "
          f"{worst_slip_printed:.3e} |v|")


def test_paper_45_printed_slips_at_one_state():
    g = wheelset.standard_gauge(0.3)
    G = ref.geom(*g.params)
    psi, theta, phi, v = 0.2, 0.01, 0.4, 30.0
    good = slip(G, psi, theta, phi, g.rates(psi, theta, v), v)
    bad = slip(G, psi, theta, phi, paper_rates(G, psi, theta, v)[:3], v)
    assert good < TOL_SLIP
    assert bad > 1e-4, bad


# ---------------------------------------------------------------- spin rate
@pytest.mark.parametrize("seed", range(5))
def test_steady_spin_rate(seed):
    G = ref.random_geometry(np.random.default_rng(50 + seed))
    g = wheelset.Wheelset(G.alpha, G.d0, G.R0, G.r)
    v = 17.0
    rc = ref.solve_contact(G, 0.0, 0.0)
    np.testing.assert_allclose(rc.rho, G.R0, rtol=1e-14)     # rolling radius R0 at rest
    expected = v / G.R0
    assert abs(g.rates(0.0, 0.0, v)[2] - expected) < 1e-13 * expected
    assert abs(g.linearise(v).spin_rate - expected) < 1e-13 * expected
    # (53)'s v / (d h (k - 1 + l)) is the same number
    assert abs(v / (G.d * G.h * (G.k - 1 + G.l)) - expected) < 1e-12 * expected
    # no slip at v / R0 and slip at v / R
    assert slip(G, 0.0, 0.0, 0.3, (0.0, 0.0, expected), v) < TOL_SLIP
    assert slip(G, 0.0, 0.0, 0.3, (0.0, 0.0, v / G.R), v) > 1e-3
    assert g.rates(0.0, 0.0, v)[0] == 0.0 and g.rates(0.0, 0.0, v)[1] == 0.0


# ----------------------------------------------------------------- jacobian
def test_jacobian_matches_finite_differences(cases):
    worst = 0.0
    for G, g, psi, theta, phi, v in cases[:30]:
        J = g.jacobian(psi, theta)
        Jfd = ref.jacobian_fd(lambda x: np.array(g.field(x[0], x[1])), [psi, theta], h=1e-4)
        err = np.max(np.abs(J - Jfd)) / max(1.0, np.max(np.abs(Jfd)))
        worst = max(worst, err)
        assert err < 1e-9, (G, psi, theta, J, Jfd)
    print(f"\nworst jacobian vs finite differences {worst:.3e}")


def test_physical_field_is_rates(cases):
    G, g, psi, theta, phi, v = cases[1]
    fp = g.field(psi, theta, v, time="physical")
    r = g.rates(psi, theta, v)
    assert fp[0] == r[0] and fp[1] == r[1]


@pytest.mark.parametrize("params", LARGE_ANGLE_GEOMETRIES)
def test_no_slip_large_angles(params):
    """Up to 0.98 of the singular yaw and |theta| up to 0.3."""
    G = ref.geom(*params)
    g = wheelset.Wheelset(*params)
    worst, n = 0.0, 0
    for psi, theta in large_angle_states(G, 23):
        if n == 25:
            break
        try:
            rates = g.rates(psi, theta, 1.0)
        except ValueError as exc:          # B singular (fig5 beyond its saddles)
            assert "B" in str(exc)
            continue
        n += 1
        s = slip(G, psi, theta, 0.3, rates, 1.0)
        worst = max(worst, s)
        assert s < TOL_SLIP, (params, psi, theta, rates, s)
    print(f"\nno slip at large angles {params}: worst {worst:.3e} |v|")
