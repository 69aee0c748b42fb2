/*
 * ws_geometry.c - geometry of the bicone wheelset on cylindrical rails:
 * parameters, frequencies, and the contact configuration for a given pose.
 *
 * The contact formulas are derived in README ("Derivation") from the tangency
 * of the rail axis line to the bicone offset by r; they agree with the
 * paper's (24), (26), (29)-(31), (33), (34), and correct its (35) and the
 * Fig. 3 caption.  tests/ proves them against a numerical contact solver.
 */
#include <math.h>
#include <float.h>
#include "wheelset.h"
#include "ws_internal.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static int finite_positive(double x) { return isfinite(x) && x > 0.0; }

/* Fill the derived fields from (alpha, d0, R0, r), all already validated. */
static void derive(ws_geometry *g)
{
    double sa = sin(g->alpha), ca = cos(g->alpha);
    g->h = tan(g->alpha);
    g->d = g->d0 + g->r * sa;
    /* The Fig. 3 caption prints R0 - d0 tan(alpha); the base circle is the
       largest circle of the bicone, so the radius grows towards the centre. */
    g->R = g->R0 + g->d0 * g->h;
    g->z0 = g->R0 + g->r * ca;
    g->k = g->R / (g->d * g->h);
    g->l = g->r * sa / g->d;
}

/*
 * ws_geometry_init
 * Given:   alpha  half cone angle, 0 < alpha < pi/2                 [rad]
 *          d0, R0, r  nominal semi-gauge, rolling radius, rail radius [m], > 0
 * Returned: g     all fields
 * Status:  WS_OK, or WS_EPARAM (g untouched) if any parameter is out of range.
 */
int ws_geometry_init(ws_geometry *g, double alpha, double d0, double R0, double r)
{
    ws_geometry t;
    if (!(isfinite(alpha) && alpha > 0.0 && alpha < 0.5 * M_PI)) return WS_EPARAM;
    if (!finite_positive(d0) || !finite_positive(R0) || !finite_positive(r)) return WS_EPARAM;
    t.alpha = alpha; t.d0 = d0; t.R0 = R0; t.r = r;
    derive(&t);
    if (!(isfinite(t.k) && isfinite(t.l) && isfinite(t.h))) return WS_EPARAM;
    *g = t;
    return WS_OK;
}

/*
 * ws_geometry_from_hlk
 * Given:   h  conicity > 0;  l  in (0, 1);  k > 1 - l  (eq. (27))   [1]
 *          d  semi-distance of the rail axes, the length scale     [m]
 * Returned: g  all fields
 * Status:  WS_OK or WS_EPARAM.
 * Notes:   inverts (27) and the Fig. 3 caption: alpha = atan h,
 *          r = l d sqrt(1+h^2)/h, d0 = d (1-l), R0 = d h (k-1+l).
 */
int ws_geometry_from_hlk(ws_geometry *g, double h, double l, double k, double d)
{
    double alpha, r, d0, R0;
    if (!finite_positive(h) || !finite_positive(d) || !isfinite(k)) return WS_EPARAM;
    if (!(isfinite(l) && l > 0.0 && l < 1.0)) return WS_EPARAM;
    /* R0 = d h (k - 1 + l) must be positive, and not merely by rounding:
       k = 0.9, l = 0.1 gives k - 1 + l = 2.8e-17 */
    if (!(k + l - 1.0 > 8.0 * DBL_EPSILON * (1.0 + fabs(k)))) return WS_EPARAM;
    alpha = atan(h);
    r = l * d * sqrt(1.0 + h * h) / h;
    d0 = d * (1.0 - l);
    R0 = d * h * (k - 1.0 + l);
    return ws_geometry_init(g, alpha, d0, R0, r);
}

/* Exact linear frequency (56): omega = (v/d0) sqrt(h d / R0). */
int ws_omega(const ws_geometry *g, double v, double *omega)
{
    if (!isfinite(v)) return WS_ENONFINITE;
    *omega = fabs(v) / g->d0 * sqrt(g->h * g->d / g->R0);
    /* finite v can still overflow the result: say so rather than return inf */
    return isfinite(*omega) ? WS_OK : WS_ENONFINITE;
}

/* Klingel's formula (7): omega_K = v sqrt(h / (R0 d0)). */
int ws_omega_klingel(const ws_geometry *g, double v, double *omega_k)
{
    if (!isfinite(v)) return WS_ENONFINITE;
    *omega_k = fabs(v) * sqrt(g->h / (g->R0 * g->d0));
    return isfinite(*omega_k) ? WS_OK : WS_ENONFINITE;
}

/*
 * Equivalent conicity, eq. (8) corrected: h* = omega^2 R0 d0 / v^2, the
 * conicity that makes Klingel's formula (7) give omega.  The paper prints the
 * reciprocal, v^2 R0 d0 / omega^2, which is not even dimensionless.
 */
int ws_equivalent_conicity(const ws_geometry *g, double v, double omega, double *hstar)
{
    if (!isfinite(v) || !isfinite(omega)) return WS_ENONFINITE;
    if (v == 0.0) return WS_EPARAM;
    /* (omega / v)^2 rather than omega^2 / v^2: no overflow of the squares
       when the ratio itself is representable */
    *hstar = (omega / v) * (omega / v) * g->R0 * g->d0;
    return isfinite(*hstar) ? WS_OK : WS_ENONFINITE;
}

/* Joly's correction (9): h* = r_w h / (r_w - r) for a wheel profile of
   curvature radius r_w > r; r_w = +inf gives h (the conical wheel). */
int ws_joly_conicity(const ws_geometry *g, double r_w, double *hstar)
{
    if (isnan(r_w) || !(r_w > g->r)) return WS_EPARAM;
    *hstar = isinf(r_w) ? g->h : r_w / (r_w - g->r) * g->h;
    return isfinite(*hstar) ? WS_OK : WS_ENONFINITE;
}

/* sqrt(1 - h^2 tan^2 psi), the factor of the erratum; WS_EDOMAIN where the
   contact normal cannot be perpendicular to the rail (the singular lines). */
static int qfactor(const ws_geometry *g, double psi, double *q)
{
    double ht, c = cos(psi);
    if (!isfinite(psi)) return WS_ENONFINITE;
    if (!(fabs(psi) < 0.5 * M_PI) || c <= 0.0) return WS_EDOMAIN;
    ht = g->h * tan(psi);
    if (!(fabs(ht) < 1.0)) return WS_EDOMAIN;
    *q = sqrt((1.0 - ht) * (1.0 + ht));
    return WS_OK;
}

/*
 * ws_position - centre of the wheelset, eq. (34) and eq. (35) corrected.
 * Given:   g; psi yaw with |h tan psi| < 1; theta pitch (any finite) [rad]
 * Returned: y lateral, z vertical position of the centre; z = 0 in steady
 *          rolling                                                    [m]
 * Status:  WS_OK, WS_EDOMAIN, WS_ENONFINITE.
 * Notes:   (35) as printed lacks the term -z0: it measures z from the rail
 *          axes' level rather than the frame of (14) that (34) uses.
 */
int ws_position(const ws_geometry *g, double psi, double theta, double *y, double *z)
{
    double q, W, h = g->h, H2 = 1.0 + g->h * g->h;
    int st = qfactor(g, psi, &q);
    if (st) return st;
    if (!isfinite(theta)) return WS_ENONFINITE;
    W = (cos(theta) * cos(psi) - g->l) * H2 - g->k * h * h;
    *y = g->d * sin(theta) * W / (h * q);
    *z = g->d * (cos(psi) * q - cos(theta) * W / q) / h - g->z0;
    return isfinite(*y) && isfinite(*z) ? WS_OK : WS_ENONFINITE;
}

static double wrap_pi(double a)
{
    a = fmod(a + M_PI, 2.0 * M_PI);
    if (a < 0.0) a += 2.0 * M_PI;
    return a - M_PI;
}

/* v_out = Rx(theta) Rz(psi) v: the rotation (11) without the spin, which
   does not move the axisymmetric surface. */
static void rot(double cp, double sp, double ct, double st, const double v[3], double o[3])
{
    double a0 = cp * v[0] - sp * v[1];
    double a1 = sp * v[0] + cp * v[1];
    o[0] = a0;
    o[1] = ct * a1 - st * v[2];
    o[2] = st * a1 + ct * v[2];
}

/*
 * ws_rotation - the wheelset's rotation R = Rx(theta) Rz(psi) Ry(phi) of
 * eq. (11), body frame to track frame, built from rot() so that the core and
 * the Python API (wheelset.rotation_matrix) share one formula.
 * Given:    psi, theta, phi [rad]
 * Returned: R[i][j], row-major
 * Status:   WS_OK; WS_ENONFINITE for a non-finite angle
 */
int ws_rotation(double psi, double theta, double phi, double R[3][3])
{
    double cp = cos(psi), sp = sin(psi), ct = cos(theta), st = sin(theta);
    double cf = cos(phi), sf = sin(phi), col[3][3] = {{0}}, o[3];
    int i, j;
    if (!isfinite(psi) || !isfinite(theta) || !isfinite(phi)) return WS_ENONFINITE;
    /* the columns of Ry(phi) */
    col[0][0] = cf; col[0][2] = -sf;
    col[1][1] = 1.0;
    col[2][0] = sf; col[2][2] = cf;
    for (j = 0; j < 3; j++) {
        rot(cp, sp, ct, st, col[j], o);
        for (i = 0; i < 3; i++) R[i][j] = o[i];
    }
    return WS_OK;
}

/* Axial wheel coordinates chi+, chi- of the contacts, from (29) in the form
   chi+ - chi- + 2 r sin(alpha) = 2 (d cos theta - h R' sin psi tan psi) / (cos psi q^2),
   R' = R + r sqrt(1 + h^2), and (30). */
static void axial(const ws_geometry *g, double cp, double sp, double ct, double st, double q,
                  double chi[2])
{
    double h = g->h, Rp = g->R + g->r * sqrt(1.0 + h * h);
    double diff = 2.0 * (g->d * ct - h * Rp * sp * (sp / cp)) / (cp * q * q)
                  - 2.0 * g->l * g->d;       /* 2 r sin(alpha), by (27) */
    double sum = -2.0 * g->d * st / (h * q);
    chi[0] = 0.5 * (sum + diff);
    chi[1] = 0.5 * (sum - diff);
}

/*
 * ws_domain - how far a state is from the three ends of the model, from one
 * evaluation of its trigonometry (the integrator checks them every step).
 * Returned: m[0] = q^2 = 1 - h^2 tan^2 psi: 0 on the singular lines;
 *          m[1] = the denominator of B in (43) over its value at rest: 0
 *                 where B is singular;
 *          m[2] = min(rho+/R0, rho-/R0, chi+/d0, -chi-/d0), the flank
 *                 margin: 0 where a contact reaches a cone apex (rolling
 *                 radius 0) or the central ridge chi = 0.
 *          All three are 1 in steady rolling.
 * Status:  WS_OK, WS_EDOMAIN, WS_ENONFINITE.
 */
int ws_domain(const ws_geometry *g, double psi, double theta, double m[3])
{
    double cs[4];
    if (!isfinite(psi) || !isfinite(theta)) return WS_ENONFINITE;
    if (!(fabs(psi) < 0.5 * M_PI)) return WS_EDOMAIN;
    cs[0] = cos(psi); cs[1] = sin(psi); cs[2] = cos(theta); cs[3] = sin(theta);
    return ws__domain_cs(g, cs, m);
}

int ws__domain_cs(const ws_geometry *g, const double cs[4], double m[3])
{
    double q, chi[2], cp = cs[0], sp = cs[1], ct = cs[2], st = cs[3], r0, r1, den0, s2;
    /* qfactor's checks from the sine and cosine (no tangent) */
    s2 = (cp - g->h * sp) * (cp + g->h * sp);
    if (!(cp > 0.0) || !(s2 > 0.0)) return WS_EDOMAIN;
    q = sqrt(s2) / cp;
    axial(g, cp, sp, ct, st, q, chi);
    den0 = ws__bden(g, 1.0 - g->l, 0.0, 1.0);
    m[0] = q * q;
    m[1] = ws__bden(g, ws__C(g, cp, ct), st, q * q) / den0;
    r0 = (g->R - g->h * chi[0]) / g->R0;
    r1 = (g->R + g->h * chi[1]) / g->R0;
    m[2] = fmin(fmin(r0, r1), fmin(chi[0], -chi[1]) / g->d0);
    return WS_OK;
}

/*
 * ws_contact_eval - the full contact configuration for a pose.
 * Given:   g; psi, theta as for ws_position; phi spin [rad]; x along track [m]
 * Returned: c  (see ws_contact in wheelset.h)
 * Status:  WS_OK; WS_WCONE if a contact point is off the flank of its cone
 *          (chi+ not in (0, R/h) or chi- not in (-R/h, 0)): the values are
 *          those of the infinite cones and the model does not apply;
 *          WS_EDOMAIN, WS_ENONFINITE.
 * Notes:   in the frame turned by Rx(theta) Rz(psi) the contact normal must
 *          be perpendicular to the rail direction (cos psi, -sin psi, 0);
 *          that fixes its radial part to (+-h tan psi, 0, -q), (24).  The
 *          rail axis lies at distance r along the normal, which gives the two
 *          linear conditions for chi+ and chi- in (29)-(30).
 */
int ws_contact_eval(const ws_geometry *g, double psi, double theta, double phi,
                    double x, ws_contact *c)
{
    double q, y, z, h = g->h, H = sqrt(1.0 + g->h * g->h), cp, sp, ct, st, t, chi[2];
    int i, st_ = ws_position(g, psi, theta, &y, &z), status = WS_OK;
    if (st_) return st_;
    if (!isfinite(phi) || !isfinite(x)) return WS_ENONFINITE;
    qfactor(g, psi, &q);
    cp = cos(psi); sp = sin(psi); ct = cos(theta); st = sin(theta); t = tan(psi);
    axial(g, cp, sp, ct, st, q, chi);
    c->y = y; c->z = z;
    for (i = 0; i < 2; i++) {
        double s = i == 0 ? 1.0 : -1.0;       /* +1 left, -1 right */
        double rho = g->R - h * fabs(chi[i]);
        double pa[3], na[3], pw[3], nw[3];
        pa[0] = s * rho * h * t; pa[1] = chi[i]; pa[2] = -rho * q;
        na[0] = s * h * t / H;   na[1] = s * h / H; na[2] = -q / H;
        rot(cp, sp, ct, st, pa, pw);
        rot(cp, sp, ct, st, na, nw);
        c->chi[i] = chi[i];
        c->p[i][0] = x + pw[0]; c->p[i][1] = y + pw[1]; c->p[i][2] = z + pw[2];
        c->normal[i][0] = nw[0]; c->normal[i][1] = nw[1]; c->normal[i][2] = nw[2];
        /* kappa(chi, delta) = c(chi) (sin delta, ., cos delta) with c < 0, turned
           by Ry(phi): sin(phi + delta) = -(radial x-part), (24). */
        c->delta[i] = wrap_pi(atan2(-s * h * t, q) - phi);
        c->xi[i] = c->p[i][0];
        /* rho(xi, gamma) - rail axis = r (0, sin gamma, cos gamma) = -r n */
        c->gamma[i] = atan2(-nw[1], -nw[2]);
        c->rolling_radius[i] = rho;
        c->contact_angle[i] = atan2(s * nw[1], -nw[2]);
        if (!(s * chi[i] > 0.0 && s * chi[i] < g->R / h)) status = WS_WCONE;
    }
    return status;
}
