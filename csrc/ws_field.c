/*
 * ws_field.c - the no-slip vector field, its linearisation at steady
 * rolling, the fixed points and the first integral.
 *
 * Rates in physical time are B(psi, theta) times the pseudo-time field:
 *   psi'   = -sin theta                                            (50)
 *   theta' = h^2 sin psi (k - C) / (cos^2 psi - h^2 sin^2 psi)     (51) corrected
 *   phi'   = C,  C = (cos theta cos psi - l) / cos^2 psi           (46)
 * The paper prints (51) (and with it (45) and (52)) with the denominator
 * 1 - h^2 tan^2 psi, a factor cos^2 psi too large; the finite-difference
 * no-slip test in tests/ finds that error.
 */
#include <math.h>
#include "wheelset.h"
#include "ws_internal.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* WS_OK if all n results are finite, else WS_ENONFINITE: with finite inputs
   a non-finite result is an overflow (e.g. v = 1e308 times B), which the
   caller must learn of instead of receiving inf or inf * 0 = NaN. */
static int finite_n(const double *x, int n)
{
    int i;
    for (i = 0; i < n; i++)
        if (!isfinite(x[i])) return WS_ENONFINITE;
    return WS_OK;
}

/* Shared trigonometry of one (psi, theta), with the domain checks that every
   field function needs. */
typedef struct {
    double cp, sp, ct, st, q, s2, C, icp;
} ws_trig;

/* inline: with the integrator calling the rates 12 times a step, the call
   and the reload of w cost as much as the arithmetic.  The latency chain of
   a stage is the point: 1 / cos psi and the square root of
   s2 = cos^2 psi (1 - h^2 tan^2 psi) both start from the sine and cosine
   and run side by side, instead of one division feeding the root. */
static inline int trig(const ws_geometry *g, double psi, double theta, ws_trig *w)
{
    if (!isfinite(psi) || !isfinite(theta)) return WS_ENONFINITE;
    if (!(fabs(psi) < 0.5 * M_PI)) return WS_EDOMAIN;
    w->cp = cos(psi); w->sp = sin(psi); w->ct = cos(theta); w->st = sin(theta);
    if (!(w->cp > 0.0)) return WS_EDOMAIN;
    /* written as a product so it keeps its digits near the singular line;
       with cos psi > 0 it is positive exactly where |h tan psi| < 1 */
    w->s2 = (w->cp - g->h * w->sp) * (w->cp + g->h * w->sp);
    if (!(w->s2 > 0.0)) return WS_EDOMAIN;
    w->icp = 1.0 / w->cp;
    w->q = sqrt(w->s2) * w->icp;          /* sqrt(1 - h^2 tan^2 psi) */
    w->C = (w->ct * w->cp - g->l) * (w->icp * w->icp);
    return WS_OK;
}

/* B without the factor v: B(psi, theta) / v of (43), with the erratum's
   factor sqrt(1 - h^2 tan^2 psi) / cos psi.  [1/m] */
static inline int b_unit(const ws_geometry *g, const ws_trig *w, double *b)
{
    double den = ws__bden(g, w->C, w->st, w->q * w->q);
    /* Beyond den = 0 the contact conditions have no solution with rolling
       (B changes sign through infinity): the model ends there. */
    if (!(den > 0.0)) return WS_ESINGULAR;
    *b = g->h / g->d * (w->q * w->icp) / den;
    if (!isfinite(*b)) return WS_ESINGULAR;
    return WS_OK;
}

static double theta_pseudo(const ws_geometry *g, const ws_trig *w)
{
    return g->h * g->h * w->sp * (g->k - w->C) / w->s2;
}

/* B of (43) at speed v [1/s], with the trigonometry of (psi, theta) in w */
static inline int b_speed(const ws_geometry *g, double psi, double theta, double v, ws_trig *w,
                          double *B)
{
    double b;
    int st = trig(g, psi, theta, w);
    if (st) return st;
    if (!isfinite(v)) return WS_ENONFINITE;
    if ((st = b_unit(g, w, &b))) return st;
    *B = v * b;
    return isfinite(*B) ? WS_OK : WS_ENONFINITE;
}

/*
 * ws_B - the time scale B(psi, theta) of (43) with the erratum; dtau/dt = B (48).
 * Given:   g, psi, theta [rad], v forward speed [m/s]
 * Returned: B [1/s]
 * Status:  WS_OK, WS_EDOMAIN, WS_ESINGULAR, WS_ENONFINITE.
 */
int ws_B(const ws_geometry *g, double psi, double theta, double v, double *B)
{
    ws_trig w;
    return b_speed(g, psi, theta, v, &w, B);
}

/*
 * ws_rates - (dpsi/dt, dtheta/dt, dphi/dt) of rolling without slip at speed v,
 * eqs. (44), (45) corrected, (46).  dx/dt = v (47).
 * Status:  WS_OK, WS_EDOMAIN, WS_ESINGULAR, WS_ENONFINITE.
 */
int ws_rates(const ws_geometry *g, double psi, double theta, double v, double rates[3])
{
    double cs[4];
    return ws__rates_cs(g, psi, theta, v, rates, cs);
}

int ws__rates_cs(const ws_geometry *g, double psi, double theta, double v, double rates[3],
                 double cs[4])
{
    ws_trig w;
    double b;
    int st = b_speed(g, psi, theta, v, &w, &b);
    if (st) return st;
    rates[0] = -w.st * b;
    rates[1] = theta_pseudo(g, &w) * b;
    rates[2] = w.C * b;
    cs[0] = w.cp; cs[1] = w.sp; cs[2] = w.ct; cs[3] = w.st;
    return finite_n(rates, 3);
}

/* ws_field_pseudo - (psi', theta') in the pseudo-time tau of (48): (50), (51) corrected. */
int ws_field_pseudo(const ws_geometry *g, double psi, double theta, double f[2])
{
    ws_trig w;
    int st = trig(g, psi, theta, &w);
    if (st) return st;
    f[0] = -w.st;
    f[1] = theta_pseudo(g, &w);
    return finite_n(f, 2);
}

/*
 * ws_pseudo_rates - (psi', theta', phi', t') with respect to tau, (48)-(51):
 * the pseudo-time field with phi' = C and t' = 1/B.  1/B is finite on the
 * whole strip between the singular lines, also where B itself blows up
 * (the saddles lie there), so the pseudo-time flow crosses those curves;
 * beyond them t' < 0 and the motion is not a physical rolling motion.
 */
int ws_pseudo_rates(const ws_geometry *g, double psi, double theta, double v, double f[4])
{
    ws_trig w;
    double den;
    int st = trig(g, psi, theta, &w);
    if (st) return st;
    if (!isfinite(v) || v == 0.0) return WS_EPARAM;
    den = ws__bden(g, w.C, w.st, w.q * w.q);
    f[0] = -w.st;
    f[1] = theta_pseudo(g, &w);
    f[2] = w.C;
    f[3] = den * w.cp * g->d / (v * g->h * w.q);
    return finite_n(f, 4);
}

/*
 * ws_jacobian_pseudo - Jacobian of the pseudo-time field, row-major
 * J = [d psi'/d psi, d psi'/d theta, d theta'/d psi, d theta'/d theta].
 */
int ws_jacobian_pseudo(const ws_geometry *g, double psi, double theta, double J[4])
{
    ws_trig w;
    double h2 = g->h * g->h, kC, dC, ds2;
    int st = trig(g, psi, theta, &w);
    if (st) return st;
    kC = g->k - w.C;
    dC = w.ct * w.sp / (w.cp * w.cp) - 2.0 * g->l * w.sp / (w.cp * w.cp * w.cp);
    ds2 = -2.0 * w.sp * w.cp * (1.0 + h2);
    J[0] = 0.0;
    J[1] = -w.ct;
    J[2] = h2 * ((w.cp * kC - w.sp * dC) / w.s2 - w.sp * kC * ds2 / (w.s2 * w.s2));
    J[3] = h2 * w.sp * (w.st / w.cp) / w.s2;
    return finite_n(J, 4);
}

/*
 * ws_position_rate - (dy/dt, dz/dt) of the centre along the motion at speed v:
 * the chain rule on (34) and (35) corrected with the rates of ws_rates.
 */
int ws_position_rate(const ws_geometry *g, double psi, double theta, double v,
                     double *ydot, double *zdot)
{
    ws_trig w;
    double r[3], h = g->h, H2 = 1.0 + h * h, W, Wp, Wt, qp, yp, yt, zp, zt;
    int st = ws_rates(g, psi, theta, v, r);
    if (st) return st;
    if ((st = trig(g, psi, theta, &w))) return st;
    W = (w.ct * w.cp - g->l) * H2 - g->k * h * h;
    Wp = -w.ct * w.sp * H2;
    Wt = -w.st * w.cp * H2;
    qp = -h * h * (w.sp / w.cp) / (w.cp * w.cp * w.q);
    yt = g->d / (h * w.q) * (w.ct * W + w.st * Wt);
    yp = g->d * w.st / h * (Wp / w.q - W * qp / (w.q * w.q));
    zt = g->d / h * (w.st * W / w.q - w.ct * Wt / w.q);
    zp = g->d / h * (-w.sp * w.q + w.cp * qp - w.ct * (Wp / w.q - W * qp / (w.q * w.q)));
    *ydot = yp * r[0] + yt * r[1];
    *zdot = zp * r[0] + zt * r[1];
    return isfinite(*ydot) && isfinite(*zdot) ? WS_OK : WS_ENONFINITE;
}

/*
 * ws_linearise - coefficients of (54), (55), (56), (58) and (60) at speed v.
 * Notes:   the cubic coefficients are the Taylor coefficients of the
 *          corrected field (series worked out by computer algebra, proved
 *          against finite differences in tests/).  psi-dot is odd in theta and
 *          theta-dot odd in psi (the reversibility (61)-(62)), so every term
 *          that enters (60) vanishes and the Poincare-Lyapunov constant is 0.
 *          (55): a01 = -v d/(R0 d0), b10 = h v / d0.
 */
int ws_linearise(const ws_geometry *g, double v, ws_linear *lin)
{
    double h = g->h, k = g->k, l = g->l, h2 = h * h;
    double V = v / g->d, m = 1.0 - l, n = k - 1.0 + l;
    if (!isfinite(v)) return WS_ENONFINITE;
    lin->a01 = -V / (h * m * n);
    lin->b10 = V * h / m;
    lin->omega = fabs(V) / (m * sqrt(n));
    lin->a03 = -V * (h2 * k * l + 2.0 * h2 * k + h2 * l * l + 4.0 * h2 * l - 5.0 * h2 - 6.0)
               / (6.0 * h2 * h * m * m * n * n);
    lin->a21 = -V * (h2 * k * l - h2 * k + h2 * l * l - 2.0 * h2 * l + h2 + k * l + 3.0 * l * l
                     - 4.0 * l + 1.0) / (2.0 * h * m * m * n * n);
    lin->b30 = -V * h * (3.0 * h2 * l - 3.0 * h2 + 2.0 * l - 5.0) / (6.0 * m * m);
    lin->b12 = V * (h2 * k + h2 * l - h2 - 2.0) / (2.0 * h * m * m * n);
    lin->lyapunov = 0.0;
    lin->spin_rate = v / g->R0;
    {
        double all[9] = {lin->a01, lin->b10, lin->omega, lin->a03, lin->a21, lin->b30,
                         lin->b12, lin->lyapunov, lin->spin_rate};
        return finite_n(all, 9);
    }
}

/*
 * ws_fixed_points_eval - the origin, the saddles on the psi axis and the
 * singular lines of the pseudo-time field.
 * Notes:   on theta = 0, theta' = 0 where k cos^2 psi - cos psi + l = 0; the
 *          saddle is the root with the larger cos psi, if it is real, below
 *          1 and inside the singular lines.  For most railway geometries
 *          4 k l > 1 and there are none.
 */
int ws_fixed_points_eval(const ws_geometry *g, ws_fixed_points *fp)
{
    double disc = 1.0 - 4.0 * g->k * g->l, J[4];
    fp->psi_singular = atan(1.0 / g->h);
    fp->eig_origin = g->h * sqrt(g->k - 1.0 + g->l);
    fp->nsaddle = 0;
    fp->psi_saddle = NAN;
    fp->eig_saddle = NAN;
    if (disc >= 0.0) {
        double u = (1.0 + sqrt(disc)) / (2.0 * g->k);
        if (u < 1.0 && u > cos(fp->psi_singular)) {
            fp->nsaddle = 2;
            fp->psi_saddle = acos(u);
            ws_jacobian_pseudo(g, fp->psi_saddle, 0.0, J);
            /* J = [[0, -1], [J2, 0]]: eigenvalues +-sqrt(-J2), real at a saddle */
            fp->eig_saddle = sqrt(-J[2]);
        }
    }
    return WS_OK;
}

/*
 * ws_first_integral - Phi(psi, theta), constant along every motion.
 * Returned: E = Phi >= 0 near the origin, 0 in steady rolling           [1]
 * Notes:   along an orbit c = cos theta obeys the linear equation
 *          dc/dpsi = theta'/psi' * (-sin theta) = h^2 sin psi (k cos^2 psi + l
 *          - c cos psi) / (cos^2 psi s^2), s = cos psi q.  The integrating factor
 *          1/q gives  cos theta / q - A / s - (l/h) atan(s/h) = const, with
 *          A = h^2 k/(1+h^2) + l.  Phi is that constant at the origin minus
 *          its value here, each difference written without cancellation
 *          so small amplitudes keep full relative precision.
 */
int ws_first_integral(const ws_geometry *g, double psi, double theta, double *E)
{
    ws_trig w;
    double h = g->h, h2 = h * h, H2 = 1.0 + h2, A, s, ht2, term1, term2, term3;
    int st = trig(g, psi, theta, &w);
    if (st) return st;
    A = h2 * g->k / H2 + g->l;
    s = w.cp * w.q;
    ht2 = h2 * (w.sp / w.cp) * (w.sp / w.cp);
    /* 1 - cos theta / q = (sin^2 theta - h^2 tan^2 psi) / (q (q + cos theta)) */
    if (w.ct > 0.0)
        term1 = (w.st * w.st - ht2) / (w.q * (w.q + w.ct));
    else
        term1 = 1.0 - w.ct / w.q;
    /* A (1/s - 1), with 1 - s^2 = (1+h^2) sin^2 psi */
    term2 = A * H2 * w.sp * w.sp / (s * (1.0 + s));
    /* (l/h) (atan(1/h) - atan(s/h)) */
    term3 = g->l / h * atan(h * H2 * w.sp * w.sp / ((1.0 + s) * (h2 + s)));
    *E = term1 + term2 - term3;
    return finite_n(E, 1);
}
