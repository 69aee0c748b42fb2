"""Independent first-principles machinery for the wheelset tests.

Nothing here imports ``wheelset`` and nothing uses a closed form of the paper
for the contact: the contact is found numerically from the definition
"the distance from a rail's axis line to the cone surface equals r", and
rolling without slip is checked by finite differences of the rigid motion.

Conventions (Antali-Stepan-Hogan 2015): track frame e1 along the track, e2 to
the LEFT rail, e3 up; rails are cylinders of radius r about the lines
(xi, +d, -z0) [left] and (xi, -d, -z0) [right]; the pose is
u(b) = R(theta, psi, phi) b + X with R = Rx(theta) Rz(psi) Ry(phi), eq. (11);
the bicone's axis is the body e2 axis, radius R - h|s| at axial coordinate s.
"""
import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

E1 = np.array([1.0, 0.0, 0.0])
E2 = np.array([0.0, 1.0, 0.0])


# ----------------------------------------------------------------- rotations
def Rx(t):
    c, s = math.cos(t), math.sin(t)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def Ry(t):
    c, s = math.cos(t), math.sin(t)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def Rz(t):
    c, s = math.cos(t), math.sin(t)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def rotation(theta, psi, phi):
    """R(theta, psi, phi) = Rx(theta) Rz(psi) Ry(phi), eq. (11)."""
    return Rx(theta) @ Rz(psi) @ Ry(phi)


# ------------------------------------------------------------------ geometry
@dataclass(frozen=True)
class Geom:
    """A bicone on two cylinders.  ``R`` is the base-circle radius of the bicone.

    Built from the independent parameters with :func:`geom`; ``R`` may be
    overridden to test alternative definitions (Fig. 3 caption).
    """
    alpha: float
    d0: float
    R0: float
    r: float
    R: float

    @property
    def h(self):
        return math.tan(self.alpha)

    @property
    def d(self):
        return self.d0 + self.r * math.sin(self.alpha)

    @property
    def z0(self):
        return self.R0 + self.r * math.cos(self.alpha)

    @property
    def k(self):
        return self.R / (self.d * self.h)

    @property
    def l(self):
        return self.r * math.sin(self.alpha) / self.d


def geom(alpha, d0, R0, r, R=None):
    """Geometry with the bicone radius R = R0 + d0 tan(alpha) unless given."""
    if R is None:
        R = R0 + d0 * math.tan(alpha)
    return Geom(float(alpha), float(d0), float(R0), float(r), float(R))


def derived(g):
    """``h, d, R, k, l`` of a package geometry, recomputed here from its
    independent parameters (Fig. 3 caption corrected, eq. (27))."""
    G = geom(*g.params)
    return G.h, G.d, G.R, G.k, G.l


def corrected_rates(g, psi, theta, v):
    """``(dpsi, dtheta, dphi)/dt`` written out from the paper's (43)-(46), with
    the erratum and our correction of (45); the no-slip tests prove them."""
    h, d, R, k, l = derived(g)
    cp, sp = np.cos(psi), np.sin(psi)
    C = (np.cos(theta) * cp - l) / cp ** 2
    q2 = 1.0 - h ** 2 * np.tan(psi) ** 2
    B = (v * h / d) * (np.sqrt(q2) / cp) / (C * (k - C) * h ** 2 + np.sin(theta) ** 2 * q2)
    return -np.sin(theta) * B, h ** 2 * sp * (k - C) * B / (cp ** 2 - h ** 2 * sp ** 2), C * B


def random_geometry(rng):
    """A random geometry in the ranges of the brief."""
    return geom(rng.uniform(0.01, 0.6), rng.uniform(0.5, 1.0), rng.uniform(0.3, 0.6),
                rng.uniform(0.05, 0.5))


def random_state(rng, G, psi_max=0.3, theta_max=0.05):
    """A random (psi, theta) with |h tan psi| < 0.9."""
    while True:
        psi = rng.uniform(-psi_max, psi_max)
        if abs(G.h * math.tan(psi)) < 0.9:
            return psi, rng.uniform(-theta_max, theta_max)


# ------------------------------------------------------------------- contact
def _side(sign):
    """+1 for the left rail/cone (s > 0), -1 for the right (s < 0)."""
    return 0 if sign > 0 else 1


def _line_to_cone(G, a, X, sign, xi):
    """Signed distance from the rail-axis point q(xi) to the cone, and pieces.

    Returns (f, q, s, rho, e_r) where f = (rho + h |s| - R) cos(alpha) is the
    distance of q from the generatrix rho = R - h|s| (outwards positive).
    """
    q = np.array([xi, sign * G.d, -G.z0])
    w = q - X
    s = float(w @ a)
    perp = w - s * a
    rho = math.sqrt(float(perp @ perp))
    f = (rho + sign * G.h * s - G.R) * math.cos(G.alpha)
    return f, q, s, rho, perp / rho


def _dfdxi(G, a, X, sign, xi):
    """d f / d xi for the distance function above (derivative of our own f)."""
    q = np.array([xi, sign * G.d, -G.z0])
    w = q - X
    s = float(w @ a)
    perp = w - s * a
    rho = math.sqrt(float(perp @ perp))
    # d rho / d xi = perp . (e1 - a_x a) / rho = perp_x / rho ; d s / d xi = a_x
    return (perp[0] / rho + sign * G.h * a[0]) * math.cos(G.alpha)


def _closest_xi(G, a, X, sign):
    """The xi minimising the distance from the rail axis line to the cone."""
    fun = lambda xi: _dfdxi(G, a, X, sign, xi)
    lo, hi = -0.5 * G.d, 0.5 * G.d
    while fun(lo) > 0:
        lo *= 2
    while fun(hi) < 0:
        hi *= 2
    return brentq(fun, lo, hi, xtol=1e-16, rtol=1e-15, maxiter=500)


@dataclass
class RefContact:
    y: float
    z: float
    points: np.ndarray      # (2, 3) left, right
    chi: np.ndarray         # (2,) axial coordinates of the contact points
    normals: np.ndarray     # (2, 3) outward cone normals = from wheel into rail
    rho: np.ndarray         # (2,) distance of the contacts from the axle
    rail_xi: np.ndarray     # (2,) minimisers (x of the nearest rail-axis point)
    residual: float         # max |distance - r| at the solution
    iterations: int


def axis(theta, psi):
    """The wheelset axis a = Rx(theta) Rz(psi) e2."""
    return Rx(theta) @ Rz(psi) @ E2


def solve_contact(G, psi, theta, y0=0.0, z0=0.0, tol=1e-15, maxit=60):
    """Centre (y, z) and both contact points from the touching conditions only.

    Newton's method on F(y, z) = [min_xi f+ - r, min_xi f- - r] from y = z = 0;
    the Jacobian is exact by the envelope theorem (d/dX of min f = partial
    derivative at the minimiser): dF/dX = -cos(alpha) (e_r + sign h a).
    """
    a = axis(theta, psi)

    def residual(y, z):
        X = np.array([0.0, y, z])
        F = np.empty(2)
        J = np.empty((2, 2))
        for i, sign in enumerate((1, -1)):
            xi = _closest_xi(G, a, X, sign)
            f, q, s, rho, er = _line_to_cone(G, a, X, sign, xi)
            F[i] = f - G.r
            J[i] = (-math.cos(G.alpha) * (er + sign * G.h * a))[1:]
        return F, J

    y, z = float(y0), float(z0)
    F, J = residual(y, z)
    it, prev, Fmax = 0, math.inf, float(np.max(np.abs(F)))
    for it in range(1, maxit + 1):
        try:
            step = np.linalg.solve(J, -F)
        except np.linalg.LinAlgError:
            raise RuntimeError(f"reference contact solver: singular Jacobian at {G}, "
                               f"psi={psi}, theta={theta}") from None
        size = float(np.max(np.abs(step)))
        if size > 0.5 * prev and Fmax < 1e-14 * max(1.0, G.z0):
            break                      # at the rounding floor: stop before the noisy step
        lam = 1.0                      # damped Newton: backtrack until |F| decreases
        while True:
            Fn, Jn = residual(y + lam * step[0], z + lam * step[1])
            if np.max(np.abs(Fn)) < Fmax or lam < 1e-6 or Fmax < 1e-13:
                break
            lam *= 0.5
        y += lam * step[0]
        z += lam * step[1]
        F, J, Fmax = Fn, Jn, float(np.max(np.abs(Fn)))
        prev = lam * size
        if lam * size < tol * max(1.0, G.d):
            break
    else:
        raise RuntimeError(f"reference contact solver did not converge: {G}, psi={psi}, "
                           f"theta={theta}, residual {Fmax}")
    # final evaluation at the converged centre
    X = np.array([0.0, y, z])
    pts, chi, nrm, rhos, xis, res = [], [], [], [], [], 0.0
    for sign in (1, -1):
        xi = _closest_xi(G, a, X, sign)
        f, q, s, rho, er = _line_to_cone(G, a, X, sign, xi)
        n = math.cos(G.alpha) * (er + sign * G.h * a)     # unit outward cone normal
        p = q - G.r * n                                    # foot point at distance r
        res = max(res, abs(f - G.r))
        pts.append(p)
        chi.append(float((p - X) @ a))
        nrm.append(n)
        w = p - X
        perp = w - float(w @ a) * a
        rhos.append(math.sqrt(float(perp @ perp)))
        xis.append(xi)
    return RefContact(y, z, np.array(pts), np.array(chi), np.array(nrm), np.array(rhos),
                      np.array(xis), res, it)


def distance_to_rail_axis(G, p, sign):
    """Distance of a point from the rail-axis line (xi, sign d, -z0)."""
    return math.hypot(p[1] - sign * G.d, p[2] + G.z0)


def distance_to_cone(G, p, X, a, sign):
    """Signed distance of a point p from the cone flank (sign = +1 left, -1 right)."""
    w = np.asarray(p) - X
    s = float(w @ a)
    perp = w - s * a
    rho = math.sqrt(float(perp @ perp))
    return (rho + sign * G.h * s - G.R) * math.cos(G.alpha)


# ------------------------------------------------------------------- rolling
def contact_velocity(G, psi, theta, phi, rates, v, eps=None, x0=0.0):
    """Velocity of the wheelset's material points at the two contacts, (2, 3).

    The material point b = R^T (p - X) of each contact at t = 0 is followed
    along u(t) = R(theta(t), psi(t), phi(t)) b + X(t) with the angles advanced
    linearly along ``rates`` = (dpsi, dtheta, dphi), x = x0 + v t and y, z from
    :func:`solve_contact` at the advanced angles.  Central differences with one
    Richardson step (error O(eps^4)).
    """
    dpsi, dtheta, dphi = (float(q) for q in rates)
    c0 = solve_contact(G, psi, theta)
    X0 = np.array([x0, c0.y, c0.z])
    Rm = rotation(theta, psi, phi)
    b = (c0.points - X0) @ Rm        # rows: R^T (p - X)
    if eps is None:
        scale = max(abs(dpsi), abs(dtheta), abs(dphi), abs(v) / G.d, 1e-300)
        eps = 2e-3 / scale

    def u(t):
        ps, th, ph = psi + t * dpsi, theta + t * dtheta, phi + t * dphi
        c = solve_contact(G, ps, th, c0.y, c0.z)
        X = np.array([x0 + v * t, c.y, c.z])
        return b @ rotation(th, ps, ph).T + X

    def D(e):
        return (u(e) - u(-e)) / (2 * e)

    return (4 * D(eps / 2) - D(eps)) / 3


# ------------------------------------------------------- numerical calculus
def jacobian_fd(fun, x, h=1e-5):
    """Central-difference Jacobian (4th order) of fun: R^n -> R^m at x."""
    x = np.asarray(x, float)
    f0 = np.asarray(fun(x), float)
    J = np.empty((f0.size, x.size))
    for j in range(x.size):
        e = np.zeros_like(x)
        e[j] = h
        d1 = (np.asarray(fun(x + e)) - np.asarray(fun(x - e))) / (2 * h)
        d2 = (np.asarray(fun(x + 2 * e)) - np.asarray(fun(x - 2 * e))) / (4 * h)
        J[:, j] = (4 * d1 - d2) / 3
    return J
