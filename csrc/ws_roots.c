/* ws_roots.c - Brent's bracketing root finder (Brent 1973, ch. 4, "zero"). */
#include <math.h>
#include <float.h>
#include "ws_status.h"
#include "ws_roots.h"

int ws_brent(ws_scalar_fn f, void *ctx, double a, double b, double fa, double fb,
             double xtol, int maxit, double *root)
{
    double c, fc, d, e, tol, m, p, q, r, s;
    int it, st;
    if (fa == 0.0) { *root = a; return 0; }
    if (fb == 0.0) { *root = b; return 0; }
    if (!(isfinite(fa) && isfinite(fb)) || (fa > 0.0) == (fb > 0.0)) return WS_EPARAM;
    c = a; fc = fa; d = e = b - a;
    for (it = 0; it < maxit; it++) {
        if ((fb > 0.0) == (fc > 0.0)) { c = a; fc = fa; d = e = b - a; }
        if (fabs(fc) < fabs(fb)) { a = b; b = c; c = a; fa = fb; fb = fc; fc = fa; }
        tol = 2.0 * DBL_EPSILON * fabs(b) + 0.5 * xtol;
        m = 0.5 * (c - b);
        if (fabs(m) <= tol || fb == 0.0) { *root = b; return 0; }
        if (fabs(e) < tol || fabs(fa) <= fabs(fb)) {
            d = e = m;                       /* bisection */
        } else {
            s = fb / fa;
            if (a == c) { p = 2.0 * m * s; q = 1.0 - s; }            /* secant */
            else {                                                     /* inverse quadratic */
                q = fa / fc; r = fb / fc;
                p = s * (2.0 * m * q * (q - r) - (b - a) * (r - 1.0));
                q = (q - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if (p > 0.0) q = -q; else p = -p;
            if (2.0 * p < 3.0 * m * q - fabs(tol * q) && p < fabs(0.5 * e * q)) { e = d; d = p / q; }
            else { d = e = m; }
        }
        a = b; fa = fb;
        b += fabs(d) > tol ? d : (m > 0.0 ? tol : -tol);
        if ((st = f(b, ctx, &fb)) < 0) return st;
        if (!isfinite(fb)) return WS_ENONFINITE;
    }
    *root = b;
    return WS_ECONVERGE;
}
