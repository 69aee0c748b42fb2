"""Linearisation, cubic terms, Lyapunov constant, fixed points, first integral.

Everything is compared with finite differences / least-squares Taylor fits of
the package's field (whose correctness is established from first principles
by the no-slip check in test_rolling.py), with limit cases and with published
values of the paper.
"""
import math

import numpy as np
import pytest

import reference as ref
import wheelset

GEOMS = [wheelset.standard_gauge(0.05), wheelset.standard_gauge(0.2), wheelset.fig5(),
         wheelset.Wheelset(0.5, 0.6, 0.35, 0.45), wheelset.Wheelset(0.02, 0.9, 0.55, 0.1)]


def rates2(g, v):
    return lambda x: np.array(g.rates(x[0], x[1], v)[:2])


def omega_fd(g, v):
    """omega from the eigenvalues of a finite-difference Jacobian at the origin."""
    J = ref.jacobian_fd(rates2(g, v), [0.0, 0.0], h=1e-5)
    ev = np.linalg.eigvals(J)
    assert np.max(np.abs(ev.real)) < 1e-9 * np.max(np.abs(ev))
    assert abs(ev[0].imag + ev[1].imag) < 1e-12 * abs(ev[0].imag)
    return abs(ev[0].imag), J


@pytest.mark.parametrize("g", GEOMS, ids=lambda g: f"h={g.h:.3g}")
def test_omega(g):
    v = 23.0
    om, J = omega_fd(g, v)
    alpha, d0, R0, r = g.params
    h, d = math.tan(alpha), d0 + r * math.sin(alpha)
    paper = v / d0 * math.sqrt(h * d / R0)                       # (56)
    assert abs(om - paper) < 1e-9 * paper, (om, paper)
    assert abs(g.omega(v) - paper) < 1e-13 * paper
    # (55): a01 = -v d/(R0 d0), b10 = h v/d0
    lin = g.linearise(v)
    assert abs(J[0, 1] - (-v * d / (R0 * d0))) < 1e-9 * abs(J[0, 1])
    assert abs(J[1, 0] - h * v / d0) < 1e-9 * abs(J[1, 0])
    assert abs(lin.a01 - J[0, 1]) < 1e-9 * abs(J[0, 1])
    assert abs(lin.b10 - J[1, 0]) < 1e-9 * abs(J[1, 0])
    assert abs(lin.omega - om) < 1e-9 * om
    # linear wavelength 2 pi v / omega
    assert abs(g.wavelength() - 2 * math.pi * v / om) < 1e-9 * g.wavelength()


def test_published_magnitudes():
    """API note: standard gauge h=0.05 has linear wavelength 16.34 m, h=0.2 7.946 m."""
    assert abs(wheelset.standard_gauge(0.05).wavelength() - 16.34) < 0.005
    assert abs(wheelset.standard_gauge(0.2).wavelength() - 7.946) < 0.0005


@pytest.mark.parametrize("l", [1e-2, 1e-4, 1e-6])
def test_klingel_limit(l):
    g = wheelset.Wheelset.from_dimensionless(h=0.2, l=l, k=3.0)
    assert abs(g.l - l) < 1e-14 and abs(g.h - 0.2) < 1e-14 and abs(g.k - 3.0) < 1e-13
    v = 10.0
    om, _ = omega_fd(g, v)
    alpha, d0, R0, r = g.params
    om_k = v * math.sqrt(math.tan(alpha) / (R0 * d0))           # Klingel (7)
    err = 1 - om_k / om
    # 1 - sqrt(1 - l) = l/2 + l^2/8 + ...
    assert abs(err / (l / 2) - 1) < 0.3 * l + 1e-3, (err, l / 2)
    assert abs(om_k / om - math.sqrt(1 - l)) < 2e-10                # (57)
    assert abs(g.klingel_ratio() - math.sqrt(1 - l)) < 1e-14
    assert abs(g.omega_klingel(v) - om_k) < 1e-13 * om_k


# -------------------------------------------------------- Taylor coefficients
def taylor_fit(fun, s, n=13, deg=7, s2=None):
    """Least-squares fit of fun(psi, theta) on an n x n grid in [-s, s] x [-s2, s2]
    by a full polynomial of total degree deg; returns {(i, j): coefficient of
    psi^i theta^j}."""
    s2 = s if s2 is None else s2
    u = np.linspace(-1.0, 1.0, n)
    P, T = np.meshgrid(u, u, indexing="ij")
    P, T = P.ravel(), T.ravel()
    terms = [(i, j) for i in range(deg + 1) for j in range(deg + 1 - i)]
    A = np.stack([P ** i * T ** j for i, j in terms], axis=1)
    b = np.array([fun(s * p, s2 * t) for p, t in zip(P, T)])
    c, *_ = np.linalg.lstsq(A, b, rcond=None)
    return {ij: ci / (s ** ij[0] * s2 ** ij[1]) for ij, ci in zip(terms, c)}


@pytest.mark.parametrize("g", GEOMS, ids=lambda g: f"h={g.h:.3g}")
def test_cubic_coefficients(g):
    v = 7.0
    lin = g.linearise(v)
    lim = min(0.05, 0.2 * g.psi_singular)
    ratio = g.h * math.sqrt(g.k - 1 + g.l)       # theta/psi on small orbits
    fits = []
    for s in (lim, lim / 2):
        fp = taylor_fit(lambda p, t: g.rates(p, t, v)[0], s, s2=s * ratio)
        ft = taylor_fit(lambda p, t: g.rates(p, t, v)[1], s, s2=s * ratio)
        fits.append({"a01": fp[0, 1], "a03": fp[0, 3], "a21": fp[2, 1],
                     "b10": ft[1, 0], "b30": ft[3, 0], "b12": ft[1, 2],
                     "even": max(abs(fp[0, 0]), abs(fp[1, 0]), abs(fp[2, 0]), abs(fp[1, 1]),
                                 abs(ft[0, 0]), abs(ft[0, 1]), abs(ft[1, 1]), abs(ft[0, 2]))})
    worst = 0.0
    for name in ("a01", "a03", "a21", "b10", "b30", "b12"):
        got = getattr(lin, name)
        a, b = fits[0][name], fits[1][name]
        scale = max(abs(a), abs(lin.omega) * 1e-3)
        assert abs(a - b) < 1e-6 * scale, (name, a, b)     # fits agree between step sizes
        rel = abs(got - b) / scale
        worst = max(worst, rel)
        assert rel < 1e-6, (name, got, b)
    # no constant/quadratic terms (and no psi^1 in psi', theta^1 in theta')
    assert fits[1]["even"] < 1e-8 * lin.omega
    print(f"\ncubic coefficients: worst relative error {worst:.2e}")


# ------------------------------------------------- Poincare-Lyapunov constant
def gh_lyapunov(F, omega, s=0.02):
    """Guckenheimer-Holmes (3.4.11) for x' = -omega y + f, y' = omega x + g,
    from a Taylor fit of F = (x', y')."""
    cf = taylor_fit(lambda x, y: F(x, y)[0] + omega * y, s, deg=5)
    cg = taylor_fit(lambda x, y: F(x, y)[1] - omega * x, s, deg=5)
    f_xx, f_xy, f_yy = 2 * cf[2, 0], cf[1, 1], 2 * cf[0, 2]
    g_xx, g_xy, g_yy = 2 * cg[2, 0], cg[1, 1], 2 * cg[0, 2]
    f_xxx, f_xyy = 6 * cf[3, 0], 2 * cf[1, 2]
    g_xxy, g_yyy = 2 * cg[2, 1], 6 * cg[0, 3]
    return ((f_xxx + f_xyy + g_xxy + g_yyy) / 16
            + (f_xy * (f_xx + f_yy) - g_xy * (g_xx + g_yy) - f_xx * g_xx + f_yy * g_yy)
            / (16 * omega))


@pytest.mark.parametrize("g", GEOMS[:3], ids=lambda g: f"h={g.h:.3g}")
def test_lyapunov_constant(g):
    v = 5.0
    lin = g.linearise(v)
    om = lin.omega
    sp, st = math.sqrt(-om / lin.a01), math.sqrt(om / lin.b10)

    def scaled(x, y):
        dp, dt, _ = g.rates(x / sp, y / st, v)
        return sp * dp, st * dt

    lam = gh_lyapunov(scaled, om)
    cubic = max(abs(lin.a03), abs(lin.a21), abs(lin.b30), abs(lin.b12))
    assert abs(lam) < 1e-7 * max(cubic, om), lam
    assert lin.lyapunov == 0.0
    # the formula has teeth: a dissipative cubic term f = -eps x^3 gives -6 eps/16
    eps = 0.3 * om
    lam2 = gh_lyapunov(lambda x, y: (scaled(x, y)[0] - eps * x ** 3, scaled(x, y)[1]), om)
    assert abs(lam2 - (-6 * eps / 16)) < 1e-6 * eps


# ------------------------------------------------------------ Fig. 5 set
def test_fig5_saddles():
    g = wheelset.fig5()
    h, l, k = 0.5, 0.1, 1.36
    assert abs(g.h - h) < 1e-14 and abs(g.l - l) < 1e-14 and abs(g.k - k) < 1e-13
    # theta' = 0 on theta = 0 away from psi = 0: k cos^2 psi - cos psi + l = 0
    c = np.roots([k, -1.0, l])
    psi_sing = math.atan(1 / h)
    psis = sorted(math.acos(ci) for ci in c.real if 0 < ci < 1 and math.acos(ci) < psi_sing)
    assert len(psis) == 1
    psi_s = psis[0]
    assert abs(psi_s - 0.9073) < 1e-4
    fp = g.fixed_points()
    np.testing.assert_allclose(fp.saddles, [[-psi_s, 0.0], [psi_s, 0.0]], atol=1e-12)
    assert abs(fp.psi_singular - psi_sing) < 1e-14 and abs(g.psi_singular - psi_sing) < 1e-14
    for sgn in (1, -1):
        f = g.field(sgn * psi_s, 0.0)
        assert abs(f[0]) < 1e-14 and abs(f[1]) < 1e-12
        J = ref.jacobian_fd(lambda x: np.array(g.field(x[0], x[1])), [sgn * psi_s, 0.0])
        ev = np.sort(np.linalg.eigvals(J).real)
        np.testing.assert_allclose(ev, [-fp.eig_saddle, fp.eig_saddle], rtol=1e-9)
    # origin: pseudo-time eigenvalues +-i eig_origin
    J0 = ref.jacobian_fd(lambda x: np.array(g.field(x[0], x[1])), [0.0, 0.0])
    ev0 = np.linalg.eigvals(J0)
    assert abs(abs(ev0[0].imag) - fp.eig_origin) < 1e-9 * fp.eig_origin
    # field finite inside, NaN grid outside the singular lines
    P, T = np.meshgrid([-1.2, -0.5, 0.0, 0.5, 1.2], [-0.1, 0.0, 0.1], indexing="ij")
    dp, dt = g.vector_field(P, T)
    inside = np.abs(P) < psi_sing
    assert np.all(np.isfinite(dp[inside])) and np.all(np.isnan(dp[~inside]))
    # standard gauge: no saddles
    assert len(wheelset.standard_gauge(0.2).fixed_points().saddles) == 0


# ---------------------------------------------------------- first integral
@pytest.mark.parametrize("g", GEOMS, ids=lambda g: f"h={g.h:.3g}")
def test_first_integral_conserved(g):
    rng = np.random.default_rng(9)
    lim = min(0.3, 0.8 * g.psi_singular)
    worst = 0.0
    for _ in range(50):
        psi, theta = rng.uniform(-lim, lim), rng.uniform(-0.05, 0.05)
        if g.fixed_points().saddles.size and abs(psi) > 0.85:
            continue
        grad = ref.jacobian_fd(lambda x: np.array([g.first_integral(x[0], x[1])]),
                               [psi, theta], h=1e-4)[0]
        F = np.array(g.field(psi, theta))
        c = abs(grad @ F) / (np.linalg.norm(grad) * np.linalg.norm(F))
        worst = max(worst, c)
        assert c < 1e-8, (psi, theta, grad, F)
    print(f"\nfirst integral: worst |cos(grad Phi, field)| {worst:.2e}")
    # near the origin: theta^2/2 + h^2 (k-1+l) psi^2/2
    assert g.first_integral(0.0, 0.0) == 0.0
    for psi, theta in [(1e-3, 0.0), (0.0, 1e-3), (7e-4, -5e-4)]:
        quad = theta ** 2 / 2 + g.h ** 2 * (g.k - 1 + g.l) * psi ** 2 / 2
        assert abs(g.first_integral(psi, theta) / quad - 1) < 1e-4


def test_first_integral_would_catch_a_wrong_field():
    """A field with the printed (45) is not tangent to the level sets of Phi."""
    g = wheelset.standard_gauge(0.3)
    psi, theta = 0.25, 0.02
    grad = ref.jacobian_fd(lambda x: np.array([g.first_integral(x[0], x[1])]), [psi, theta],
                           h=1e-4)[0]
    dp, dt = g.field(psi, theta)
    bad = np.array([dp, dt * math.cos(psi) ** 2])
    assert abs(grad @ bad) / (np.linalg.norm(grad) * np.linalg.norm(bad)) > 1e-4


# ------------------------------------------------------ equivalent conicity
@pytest.mark.parametrize("g", GEOMS[:3], ids=lambda g: f"h={g.h:.3g}")
def test_equivalent_conicity(g):
    v = 12.0
    alpha, d0, R0, r = g.params
    g2 = wheelset.Wheelset(alpha, 2 * d0, 2 * R0, 2 * r)
    om1, _ = omega_fd(g, v)
    om2, _ = omega_fd(g2, v)
    printed1 = v ** 2 * R0 * d0 / om1 ** 2                          # (8) as printed
    printed2 = v ** 2 * (2 * R0) * (2 * d0) / om2 ** 2
    assert abs(printed2 / printed1 - 16.0) < 1e-8                     # dimension length^4
    h1, h2 = g.equivalent_conicity(), g2.equivalent_conicity()
    assert abs(h1 - h2) < 1e-12 * h1                                  # dimensionless
    # Klingel's (7) with h* gives the exact omega
    assert abs(v * math.sqrt(h1 / (R0 * d0)) - om1) < 1e-9 * om1
    assert h1 > g.h                                                  # Klingel underestimates


def test_joly_limit():
    g = wheelset.standard_gauge(0.2)
    assert abs(g.joly_conicity(math.inf) - g.h) < 1e-15
    assert abs(g.joly_conicity(1e12) - g.h) < 1e-12
    assert abs(g.joly_conicity(3 * g.r) - 1.5 * g.h) < 1e-14


def test_fig5_saddle_is_contact_at_apex():
    """Independent meaning of the saddles: the contacts reach the cone apexes
    (rolling radius 0, chi = +-R/h) there, so the spin rate and B diverge."""
    g = wheelset.fig5()
    G = ref.geom(*g.params)
    psi_s = g.fixed_points().saddles[1, 0]
    rc = ref.solve_contact(G, psi_s, 0.0)
    np.testing.assert_allclose(rc.chi, [G.R / G.h, -G.R / G.h], rtol=1e-12)
    assert np.max(rc.rho) < 1e-12
    # just inside: finite rates, spin ~ v / rolling radius grows
    b1, b2 = abs(g.B(psi_s - 1e-2, 0.0, 1.0)), abs(g.B(psi_s - 1e-3, 0.0, 1.0))
    assert b2 > 5 * b1
    # beyond: the contacts are past the apexes (flagged), physical rates refused
    rc = ref.solve_contact(G, 1.0, 0.0)
    assert np.all(np.abs(rc.chi) > G.R / G.h)
    assert np.all(g.contact(1.0, 0.0).status == 1)
