/*
 * ws_dims.c - EN 15313 flange dimensions (Sh, Sd, qR) on the natural cubic
 * spline through a wheel profile's points; see ws_dims.h.
 *
 * Every step repeats, operation for operation, what the Python API did
 * before this file existed (a natural spline by LDL^T, the flange tip by 60
 * golden-section steps, each crossing by 48 bisections on a grid of quarter
 * knot intervals), so that the dimensions stay the same to rounding: fleets
 * measured before and after agree.
 */
#include <math.h>

#include "ws_dims.h"
#include "ws_status.h"

/* 10 mm above the taping line (Sd), 2 mm below the flange tip (qR) [m] */
#define SD_LEVEL 0.010
#define QR_DEPTH 0.002
/* iteration counts of the golden section and the bisections: with brackets
   of at most two knot intervals these reach rounding */
#define GOLDEN_STEPS 60
#define BISECT_STEPS 48

typedef struct {
    const double *x, *f, *m;
    int n;
} nspline;

/*
 * Second derivatives m of the natural cubic spline (m[0] = m[n-1] = 0):
 * the tridiagonal system R m = Q^T f of Reinsch's formulation, solved by
 * LDL^T without pivoting (R is symmetric positive definite).
 */
static void natural_m(const double *x, const double *f, int n, double *m, double *dl,
                      double *l1)
{
    int k = n - 2, i;     /* unknowns m[1..n-2] */
    m[0] = m[n - 1] = 0.0;
    if (k <= 0) return;
    for (i = 0; i < k; i++) {
        double h0 = x[i + 1] - x[i], h1 = x[i + 2] - x[i + 1];
        double qa = 1.0 / h0, qc = 1.0 / h1, qb = -qa - qc;
        double v = (h0 + h1) / 3.0;
        if (i >= 1) v -= l1[i - 1] * l1[i - 1] * dl[i - 1];
        dl[i] = v;
        if (i + 1 < k) l1[i] = ((x[i + 2] - x[i + 1]) / 6.0) / v;
        m[i + 1] = qa * f[i] + qb * f[i + 1] + qc * f[i + 2];
    }
    /* forward (unit lower), diagonal, backward */
    for (i = 1; i < k; i++) m[i + 1] -= l1[i - 1] * m[i];
    for (i = 0; i < k; i++) m[i + 1] /= dl[i];
    for (i = k - 2; i >= 0; i--) m[i + 1] -= l1[i] * m[i + 2];
}

static double seval(const nspline *s, double t)
{
    /* interval: the last knot <= t, clamped to [0, n-2] */
    int lo = 0, hi = s->n;            /* count of knots <= t lies in [lo, hi] */
    int i;
    double h, a, b;
    while (lo < hi) {
        int mid = lo + (hi - lo) / 2;
        if (s->x[mid] <= t) lo = mid + 1; else hi = mid;
    }
    i = lo - 1;
    if (i < 0) i = 0;
    if (i > s->n - 2) i = s->n - 2;
    h = s->x[i + 1] - s->x[i];
    a = (s->x[i + 1] - t) / h;
    b = (t - s->x[i]) / h;
    return a * s->f[i] + b * s->f[i + 1]
        + ((pow(a, 3.0) - a) * s->m[i] + (pow(b, 3.0) - b) * s->m[i + 1]) * h * h / 6.0;
}

static double sgn(double v) { return v > 0.0 ? 1.0 : (v < 0.0 ? -1.0 : 0.0); }

/* the root in a sign-change bracket [a, b] (fa = spline(a) - level), to the
   bracket's width / 2^BISECT_STEPS */
static double bisect(const nspline *s, double level, double a, double b, double fa)
{
    int it;
    for (it = 0; it < BISECT_STEPS; it++) {
        double c = 0.5 * (a + b), fc = seval(s, c) - level;
        if (sgn(fc) == sgn(fa)) { a = c; fa = fc; } else b = c;
    }
    return 0.5 * (a + b);
}

/*
 * The first lateral in [lo, hi] where the spline equals level: the interval
 * is cut at the knots and each piece into quarters (so that a cubic's up to
 * three roots separate), then the first sign change is bisected.  Returns 0
 * and *root, or 1 if there is none.
 */
static int first_crossing(const nspline *s, double level, double lo, double hi, double *root)
{
    static const double frac[4] = {0.0, 0.25, 0.5, 0.75};
    int j = 0, q, have_prev = 0;
    double g0 = lo, prev_t = 0.0, prev_f = 0.0;
    while (j < s->n && !(s->x[j] > lo)) j++;
    for (;;) {
        /* the next grid point after g0: a knot strictly inside (lo, hi), or hi;
           after the last piece, hi itself is the grid's last point */
        int last = !(j < s->n && s->x[j] < hi);
        double g1 = last ? hi : s->x[j], dg = g1 - g0;
        for (q = 0; q < (last ? 5 : 4); q++) {
            double t = q < 4 ? g0 + dg * frac[q] : hi, ft = seval(s, t) - level;
            if (ft == 0.0) { *root = t; return 0; }
            if (have_prev && prev_f * ft < 0.0) {
                *root = bisect(s, level, prev_t, t, prev_f);
                return 0;
            }
            prev_t = t; prev_f = ft; have_prev = 1;
        }
        if (last) return 1;
        g0 = g1;
        j++;
    }
}

/* (lateral, value) of the spline's largest value on [lo, hi] (lo <= x[k] for
   some knot k in it): the largest sample, then a golden section on the two
   knot intervals around it */
static void maximum(const nspline *s, double lo, double hi, double *tx, double *tv)
{
    const double g = (sqrt(5.0) - 1.0) / 2.0;
    int k = -1, i, it;
    double a, b, c, d, fc, fd, t, v;
    for (i = 0; i < s->n; i++)
        if (s->x[i] >= lo && s->x[i] <= hi && (k < 0 || s->f[i] > s->f[k])) k = i;
    a = s->x[k > 0 ? k - 1 : 0];
    b = s->x[k + 1 < s->n ? k + 1 : s->n - 1];
    if (a < lo) a = lo;
    if (b > hi) b = hi;
    c = b - g * (b - a);
    d = a + g * (b - a);
    fc = seval(s, c);
    fd = seval(s, d);
    for (it = 0; it < GOLDEN_STEPS; it++) {
        if (fc > fd) {
            b = d; d = c; fd = fc;
            c = b - g * (b - a);
            fc = seval(s, c);
        } else {
            a = c; c = d; fc = fd;
            d = a + g * (b - a);
            fd = seval(s, d);
        }
    }
    t = 0.5 * (a + b);
    v = seval(s, t);
    if (s->f[k] > v) { *tx = s->x[k]; *tv = s->f[k]; }
    else { *tx = t; *tv = v; }
}

int ws_wheel_dims(const double *x, const double *f, int n, double *work, ws_dims *d)
{
    nspline s;
    int i;
    d->fail = WS_DIMS_NOTAPING;
    d->h0 = d->tip_lateral = d->tip_height = d->x_sd = d->x_qr = NAN;
    d->sh = d->sd = d->qr = NAN;
    if (n < 3) return WS_EPARAM;
    for (i = 0; i < n; i++)
        if (!isfinite(x[i]) || !isfinite(f[i])) return WS_ENONFINITE;
    for (i = 1; i < n; i++)
        if (!(x[i] > x[i - 1])) return WS_EPARAM;
    if (!(x[0] < 0.0 && 0.0 < x[n - 1])) return WS_OK;
    natural_m(x, f, n, work, work + n, work + 2 * n);
    s.x = x; s.f = f; s.m = work; s.n = n;
    d->h0 = seval(&s, 0.0);
    maximum(&s, x[0], 0.0, &d->tip_lateral, &d->tip_height);
    if (!(d->tip_lateral < 0.0) || d->tip_height - d->h0 <= SD_LEVEL) {
        d->fail = WS_DIMS_NOFLANGE;
        return WS_OK;
    }
    d->sh = d->tip_height - d->h0;
    if (first_crossing(&s, d->h0 + SD_LEVEL, d->tip_lateral, 0.0, &d->x_sd)) {
        d->fail = WS_DIMS_NOSD;
        return WS_OK;
    }
    d->sd = d->x_sd - x[0];
    if (first_crossing(&s, d->tip_height - QR_DEPTH, d->tip_lateral, d->x_sd, &d->x_qr)) {
        d->fail = WS_DIMS_NOQR;
        return WS_OK;
    }
    d->qr = d->x_sd - d->x_qr;
    d->fail = WS_DIMS_ALL;
    return WS_OK;
}
