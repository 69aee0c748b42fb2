"""Contact geometry against an independent numerical contact solver.

The reference (tests/reference.py) finds the centre and the contact points
from "distance from rail axis line to the cone = r" by nested root finding,
with no closed form of the paper.
"""
import math

import numpy as np
import pytest

import reference as ref
from conftest import LARGE_ANGLE_GEOMETRIES, large_angle_states
import wheelset
from conftest import random_cases

TOL = 1e-12          # [m]
N_CASES = 500


@pytest.fixture(scope="module")
def cases():
    """Random geometries/states with the reference solution and the package's contact."""
    out = []
    rng = np.random.default_rng(7)
    for G, g, psi, theta in random_cases(N_CASES, seed=11):
        phi = rng.uniform(-math.pi, math.pi)
        x = rng.uniform(-5, 5)
        out.append((G, g, psi, theta, phi, x, ref.solve_contact(G, psi, theta),
                    g.contact(psi, theta, phi, x)))
    return out


def test_reference_solver_converged(cases):
    worst = max(c[6].residual for c in cases)
    assert worst < 1e-14, f"reference solver residual {worst:.3e}"


def test_position_matches_first_principles(cases):
    worst = 0.0
    for G, g, psi, theta, *_, rc, _c in cases:
        y, z = g.position(psi, theta)
        err = max(abs(y - rc.y), abs(z - rc.z))
        worst = max(worst, err)
        assert err < TOL, (G, psi, theta, (y, z), (rc.y, rc.z))
    print(f"\nworst position error {worst:.3e} m over {len(cases)} cases")


def test_contact_points_match_first_principles(cases):
    worst = 0.0
    for G, g, psi, theta, phi, x, rc, c in cases:
        expected = rc.points + np.array([x, 0.0, 0.0])
        err = np.max(np.abs(c.points - expected))
        worst = max(worst, err)
        assert err < TOL, (G, psi, theta, c.points, expected)
        # contact_points is the same thing
        np.testing.assert_array_equal(g.contact_points(psi, theta, phi, x), c.points)
        assert abs(c.y - rc.y) < TOL and abs(c.z - rc.z) < TOL
    print(f"\nworst contact point error {worst:.3e} m over {len(cases)} cases")


def test_chi_and_rolling_radius(cases):
    worst_chi = worst_rr = 0.0
    for G, g, psi, theta, phi, x, rc, c in cases:
        e_chi = np.max(np.abs(c.chi - rc.chi))
        # rolling radius: distance of the contact from the axle, = R - h|chi|
        e_rr = max(np.max(np.abs(c.rolling_radius - rc.rho)),
                   np.max(np.abs(c.rolling_radius - (G.R - G.h * np.abs(rc.chi)))))
        worst_chi, worst_rr = max(worst_chi, e_chi), max(worst_rr, e_rr)
        assert e_chi < TOL and e_rr < TOL, (G, psi, theta, c.chi, rc.chi)
        assert rc.chi[0] > 0 > rc.chi[1]
        assert np.all(c.status == 0)
    print(f"\nworst chi error {worst_chi:.3e} m, rolling radius {worst_rr:.3e} m")


def test_normals(cases):
    worst = 0.0
    for G, g, psi, theta, phi, x, rc, c in cases:
        n = c.normals
        np.testing.assert_allclose(np.linalg.norm(n, axis=-1), 1.0, rtol=0, atol=1e-14)
        # perpendicular to the rail direction e1
        assert np.max(np.abs(n[:, 0])) < 1e-12
        # the cone's outward normal at the contact (wheel -> rail)
        worst = max(worst, np.max(np.abs(n - rc.normals)))
        assert np.max(np.abs(n - rc.normals)) < 1e-12, (G, psi, theta, n, rc.normals)
        # and it points from the contact to the rail axis (into the rail)
        for i, sign in enumerate((1, -1)):
            to_axis = np.array([0.0, sign * G.d, -G.z0]) - c.points[i]
            to_axis[0] = 0.0
            np.testing.assert_allclose(n[i], to_axis / G.r, atol=1e-12)
            # contact angle: tilt of the normal from the vertical, positive outwards
            ang = math.atan2(sign * n[i, 1], -n[i, 2])
            assert abs(c.contact_angle[i] - ang) < 1e-12
    print(f"\nworst normal error {worst:.3e}")


@pytest.mark.parametrize("seed", range(5))
def test_steady_rolling(seed):
    G = ref.random_geometry(np.random.default_rng(seed))
    g = wheelset.Wheelset(G.alpha, G.d0, G.R0, G.r)
    rc = ref.solve_contact(G, 0.0, 0.0)
    assert abs(rc.y) < 1e-15 and abs(rc.z) < 1e-14
    y, z = g.position(0.0, 0.0)
    assert abs(y) < 1e-15 and abs(z) < 1e-14
    c = g.contact(0.0, 0.0, 0.7, 2.0)
    np.testing.assert_allclose(c.contact_angle, G.alpha, rtol=0, atol=1e-14)
    np.testing.assert_allclose(c.rolling_radius, G.R0, rtol=0, atol=1e-14)
    np.testing.assert_allclose(c.points, [[2.0, G.d0, -G.R0], [2.0, -G.d0, -G.R0]],
                               rtol=0, atol=1e-14)
    np.testing.assert_allclose(rc.points, [[0.0, G.d0, -G.R0], [0.0, -G.d0, -G.R0]],
                               rtol=0, atol=1e-14)


# -------------------------------------------------- the paper's (34), (35)
def paper_34(G, psi, theta):
    h, k, l, d = G.h, G.k, G.l, G.d
    q = math.sqrt(1 - h * h * math.tan(psi) ** 2)
    C = math.cos(theta) * math.cos(psi) - l
    return d * math.sin(theta) * (C * (1 + h * h) - k * h * h) / (h * q)


def paper_35_printed(G, psi, theta):
    h, k, l, d = G.h, G.k, G.l, G.d
    q = math.sqrt(1 - h * h * math.tan(psi) ** 2)
    C = math.cos(theta) * math.cos(psi) - l
    return d * (math.cos(psi) * q / h - math.cos(theta) * (C * (1 + h * h) - k * h * h) / (h * q))


def test_paper_34_35(cases):
    worst_y = worst_z = 0.0
    for G, g, psi, theta, *_, rc, _c in cases:
        worst_y = max(worst_y, abs(paper_34(G, psi, theta) - rc.y))
        # printed (35) is z + z0, not z
        worst_z = max(worst_z, abs(paper_35_printed(G, psi, theta) - rc.z - G.z0))
        assert abs(paper_35_printed(G, psi, theta) - rc.z) > 0.1 * G.z0
    assert worst_y < 1e-12, worst_y
    assert worst_z < 1e-12, worst_z
    print(f"\n(34) vs first principles {worst_y:.3e} m; (35) - z - z0 {worst_z:.3e} m")


@pytest.mark.parametrize("seed", range(5))
def test_fig3_caption_R(seed):
    """Only R = R0 + d0 tan(alpha) puts the rest contact at radius R0, lateral d0."""
    rng = np.random.default_rng(100 + seed)
    G = ref.geom(rng.uniform(0.01, 0.2), rng.uniform(0.5, 1.0), rng.uniform(0.3, 0.6),
                 rng.uniform(0.05, 0.5))        # so that R0 - d0 h > 0 is a bicone
    good = ref.solve_contact(G, 0.0, 0.0)
    np.testing.assert_allclose(good.rho, G.R0, atol=1e-13)
    np.testing.assert_allclose(np.abs(good.points[:, 1]), G.d0, atol=1e-13)
    np.testing.assert_allclose(good.points[:, 2], -G.R0, atol=1e-13)
    printed = ref.geom(G.alpha, G.d0, G.R0, G.r, R=G.R0 - G.d0 * G.h)
    bad = ref.solve_contact(printed, 0.0, 0.0)
    # with the printed R the wheelset sinks by 2 d0 h: radius and centre height are wrong
    assert np.all(np.abs(bad.rho - G.R0) > 1e-3)
    assert abs(bad.z - (-2 * G.d0 * G.h)) < 1e-12
    g = wheelset.Wheelset(G.alpha, G.d0, G.R0, G.r)
    assert abs(g.R - G.R) < 1e-15


# ---------------------------------------------- surface parameters (14)-(26)
def test_surface_parameters(cases):
    worst = 0.0
    for G, g, psi, theta, phi, x, rc, c in cases:
        Rm = ref.rotation(theta, psi, phi)
        X = np.array([x, c.y, c.z])
        a = ref.axis(theta, psi)
        for i, sign in enumerate((1, -1)):
            p = c.points[i]
            # on the rail cylinder and on the cone
            assert abs(ref.distance_to_rail_axis(G, p, sign) - G.r) < 1e-12
            assert abs(ref.distance_to_cone(G, p, X, a, sign)) < 1e-12
            # xi is the x-coordinate, gamma by (14) reproduces the point
            assert abs(c.xi[i] - p[0]) < 1e-12
            gm = c.gamma[i]
            rho = np.array([c.xi[i], G.r * math.sin(gm) + sign * G.d, G.r * math.cos(gm) - G.z0])
            worst = max(worst, np.max(np.abs(rho - p)))
            # chi, delta by (15)-(16) with R(theta, psi, phi) reproduce the point
            ch, dl = c.chi[i], c.delta[i]
            cc = -(G.R - G.h * abs(ch))
            kappa = np.array([cc * math.sin(dl), ch, cc * math.cos(dl)])
            worst = max(worst, np.max(np.abs(Rm @ kappa + X - p)))
            # (24) and (26)
            assert abs(math.sin(phi + dl) - (-sign) * G.h * math.tan(psi)) < 1e-12
            assert abs(math.sin(theta + gm)
                       - (-sign) * G.h / (math.cos(psi) * math.sqrt(1 + G.h ** 2))) < 1e-12
    assert worst < 1e-12, worst
    print(f"\nworst surface-parameter reproduction error {worst:.3e} m")


# -------------------------------------------------------------- broadcasting
def test_broadcasting():
    g = wheelset.standard_gauge(0.2)
    psi = np.array([[0.0], [0.05], [-0.1]])
    theta = np.array([0.0, 0.01, -0.02, 0.005])
    y, z = g.position(psi, theta)
    assert y.shape == z.shape == (3, 4)
    c = g.contact(psi, theta)
    assert c.points.shape == (3, 4, 2, 3) and c.normals.shape == (3, 4, 2, 3)
    assert c.chi.shape == c.rolling_radius.shape == c.xi.shape == (3, 4, 2)
    assert g.contact_points(psi, theta).shape == (3, 4, 2, 3)
    for r in g.rates(psi, theta, 30.0):
        assert r.shape == (3, 4)
    assert g.first_integral(psi, theta).shape == (3, 4)
    assert g.jacobian(psi, theta).shape == (3, 4, 2, 2)
    # elementwise equal to scalar calls
    for i in range(3):
        for j in range(4):
            ys, zs = g.position(float(psi[i, 0]), float(theta[j]))
            assert ys == y[i, j] and zs == z[i, j]
            np.testing.assert_array_equal(g.contact_points(float(psi[i, 0]), float(theta[j])),
                                          c.points[i, j])
    ys, zs = g.position(0.05, 0.01)
    assert np.ndim(ys) == 0 and np.ndim(zs) == 0
    assert isinstance(float(ys), float)
    assert g.contact_points(0.05, 0.01).shape == (2, 3)
    assert np.ndim(g.rates(0.05, 0.01, 1.0)[0]) == 0
    assert np.ndim(g.first_integral(0.05, 0.01)) == 0


def test_off_flank_flagged():
    """States where a contact would cross to the other cone get status WS_WCONE (1)."""
    rng = np.random.default_rng(3)
    found = 0
    while found < 10:
        G = ref.random_geometry(rng)
        psi, theta = ref.random_state(rng, G)
        rc = ref.solve_contact(G, psi, theta)
        if rc.chi[0] > 0 > rc.chi[1]:
            continue
        found += 1
        g = wheelset.Wheelset(G.alpha, G.d0, G.R0, G.r)
        c = g.contact(psi, theta)
        assert np.all(c.status == 1), (G, psi, theta, rc.chi, c.status)


@pytest.mark.parametrize("params", LARGE_ANGLE_GEOMETRIES)
def test_large_angles(params):
    """Up to 0.98 of the singular yaw and |theta| up to 0.3 (where the contacts stay on
    their flanks): contact points and position still agree to 1e-12 m."""
    G = ref.geom(*params)
    g = wheelset.Wheelset(*params)
    worst = 0.0
    for n, (psi, theta) in zip(range(40), large_angle_states(G, 17)):
        rc = ref.solve_contact(G, psi, theta)
        c = g.contact(psi, theta)
        err = max(np.max(np.abs(c.points - rc.points)), abs(c.y - rc.y), abs(c.z - rc.z))
        worst = max(worst, err)
        assert err < TOL, (params, psi, theta, c.points, rc.points)
        assert np.all(c.status == 0)
    print(f"\nlarge angles {params}: worst error {worst:.3e} m")


def test_rotation_matrix_is_eq_11():
    rng = np.random.default_rng(5)
    psi, theta, phi = rng.uniform(-1, 1, (3, 20))
    got = wheelset.rotation_matrix(psi, theta, phi)
    assert got.shape == (20, 3, 3)
    for i in range(20):
        np.testing.assert_allclose(got[i], ref.rotation(theta[i], psi[i], phi[i]), atol=1e-15)
