/*
 * t_profile.c - standalone validation of the profile contact code.
 *
 * The references are independent of ws_profile.c: the bicone's closed-form
 * contact (ws_position and ws_contact_eval at zero yaw, themselves proved
 * against a numerical contact solver in the Python tests), exact cubic
 * reproduction by the spline, the linear case of the EN 15302 equation
 * (a harmonic oscillator, lambda = 2 pi sqrt(e0 r0 / tan gamma)), and a
 * synthetic pair built to have a contact jump at a known place.
 */
#include <stdio.h>
#include <math.h>
#include "wheelset.h"
#include "ws_profile.h"

#define PI 3.14159265358979323846

#include "t_check.h"
#include "t_bicone.h"

#define NP 561
static double X[4][NP], F[4][NP], W[4][WS_SPLINE_WORK(NP)];

/* the bicone of g as profiles: cones rho = R - h |Yb| over +-70 mm about
   each nominal contact, circles of radius r about the rail axes (d, -z0) */
static void bicone(const ws_geometry *g, ws_pgeom *pg, double scan)
{
    viv(t_bicone_pair(g, pg, scan, 0.0, NP, X[0], F[0], W[0]), WS_OK, "ws_pgeom_init", "bicone");
}

static void t_spline(void)
{
    double x[12], f[12], w[WS_SPLINE_WORK(12)], v, d, dd, emax = 0;
    int i, hint = 0;
    ws_spline s;
    for (i = 0; i < 12; i++) {
        x[i] = 0.1 * i + 0.03 * sin(3.0 * i);
        f[i] = 2.0 * x[i] * x[i] * x[i] - x[i] + 0.5;
    }
    viv(ws_spline_init(&s, x, f, 12, w), WS_OK, "ws_spline_init", "status");
    for (i = 0; i <= 200; i++) {
        double t = x[0] + (x[11] - x[0]) * i / 200.0;
        ws_spline_eval(&s, t, &hint, &v, &d, &dd);
        if (fabs(v - (2 * t * t * t - t + 0.5)) > emax) emax = fabs(v - (2 * t * t * t - t + 0.5));
        if (fabs(d - (6 * t * t - 1)) > emax) emax = fabs(d - (6 * t * t - 1));
        if (fabs(dd - 12 * t) > emax) emax = fabs(dd - 12 * t);
    }
    vvd(emax, 0, 1e-11, "ws_spline_eval", "not-a-knot reproduces a cubic");
    viv(ws_spline_eval(&s, x[11] + 1e-9, &hint, &v, NULL, NULL), WS_EDOMAIN, "ws_spline_eval",
        "outside the data");
    x[5] = x[4];
    viv(ws_spline_init(&s, x, f, 12, w), WS_EPARAM, "ws_spline_init", "repeated knot");
    x[5] = NAN;
    viv(ws_spline_init(&s, x, f, 12, w), WS_ENONFINITE, "ws_spline_init", "NaN knot");
}

static void t_bicone(void)
{
    ws_geometry g;
    ws_pgeom pg;
    ws_contact cc;
    ws_pcontact2d c;
    double theta, emax = 0, amax = 0;
    int k, j;
    ws_geometry_init(&g, atan(0.2), 0.75, 0.46, 0.3);
    bicone(&g, &pg, 5e-4);
    for (j = -10; j <= 10; j++) {
        double y, z;
        theta = 4e-4 * j;
        ws_position(&g, 0.0, theta, &y, &z);
        viv(ws_pcontact2d_solve(&pg, y, 0.0, &c), WS_OK, "ws_pcontact2d_solve", "bicone");
        ws_contact_eval(&g, 0.0, theta, 0.0, 0.0, &cc);
        emax = fmax(emax, fabs(c.roll - theta) * 1.0);
        emax = fmax(emax, fabs(c.zc - z));
        for (k = 0; k < 2; k++) {
            emax = fmax(emax, fabs(c.rail_lateral[k] - cc.p[k][1]));
            emax = fmax(emax, fabs(c.rail_height[k] - cc.p[k][2]));
            emax = fmax(emax, fabs(c.rolling_radius[k] - cc.rolling_radius[k]));
            amax = fmax(amax, fabs(c.contact_angle[k] - cc.contact_angle[k]));
        }
    }
    /* the spline's approximation of the circle (0.54 mm knots) limits this */
    vvd(emax, 0, 2e-10, "ws_pcontact2d_solve", "bicone: roll, height, points, radii [m]");
    vvd(amax, 0, 1e-11, "ws_pcontact2d_solve", "bicone: contact angles [rad]");
}

static void t_en15302_linear(void)
{
    /* delta_r = 2 h y exactly: y'' + h y / (e0 r0) = 0 */
    static double yt[401], dr[401], work[WS_SPLINE_WORK(401)];
    double h = 0.15, e0r0 = 0.75 * 0.46, lam, y1, y2;
    int i;
    for (i = 0; i < 401; i++) {
        yt[i] = -0.01 + 0.02 * i / 400.0;
        dr[i] = 2.0 * h * yt[i];
    }
    viv(ws_en15302_wavelength(yt, dr, 401, e0r0, 0.003, work, &lam, &y1, &y2), WS_OK,
        "ws_en15302_wavelength", "linear status");
    vvd(lam, 2 * PI * sqrt(e0r0 / h), 1e-10, "ws_en15302_wavelength", "linear: Klingel");
    vvd(y1, -0.003, 1e-14, "ws_en15302_wavelength", "turning point");
    /* a cubic restoring term: delta_r = 2 (h y + c y^3), exact period by the
       complete elliptic integral (Duffing, hardening) */
    {
        double c = 2000.0, A = 0.004, w0 = h / e0r0, eps = c / e0r0, m, K, a0, b0, T;
        for (i = 0; i < 401; i++) dr[i] = 2.0 * (h * yt[i] + c * yt[i] * yt[i] * yt[i]);
        viv(ws_en15302_wavelength(yt, dr, 401, e0r0, A, work, &lam, &y1, &y2), WS_OK,
            "ws_en15302_wavelength", "cubic status");
        /* y'' + w0 y + eps y^3 = 0: T = 4 K(m) / sqrt(w0 + eps A^2),
           m = eps A^2 / (2 (w0 + eps A^2)); K by the AGM */
        m = eps * A * A / (2.0 * (w0 + eps * A * A));
        a0 = 1.0; b0 = sqrt(1.0 - m);
        for (i = 0; i < 30; i++) { double an = 0.5 * (a0 + b0); b0 = sqrt(a0 * b0); a0 = an; }
        K = PI / (2.0 * a0);
        T = 4.0 * K / sqrt(w0 + eps * A * A);
        vvd(lam, T, 1e-8 * T, "ws_en15302_wavelength", "Duffing: elliptic period");
    }
    /* a jump in delta_r: a table with a repeated y */
    {
        /* delta_r = 2 h y for |y| < 1 mm, 2 h y + 2 h 1e-3 sign(y) beyond:
           the oscillator is piecewise linear, its period in closed form */
        static double yj[404], dj[404];
        int n = 0;
        double a = 0.003, yb = 0.001, w = sqrt(h / e0r0), Ttot;
        for (i = 0; i <= 100; i++) { yj[n] = i == 100 ? -0.001 : -0.01 + 0.009 * i / 100.0; dj[n] = 2 * h * yj[n] - 2 * h * 1e-3; n++; }
        yj[n] = -0.001; dj[n] = 2 * h * (-0.001); n++;
        for (i = 1; i <= 100; i++) { yj[n] = i == 100 ? 0.001 : -0.001 + 0.002 * i / 100.0; dj[n] = 2 * h * yj[n]; n++; }
        yj[n] = 0.001; dj[n] = 2 * h * 0.001 + 2 * h * 1e-3; n++;
        for (i = 1; i <= 100; i++) { yj[n] = 0.001 + 0.009 * i / 100.0; dj[n] = 2 * h * yj[n] + 2 * h * 1e-3; n++; }
        viv(ws_en15302_wavelength(yj, dj, n, e0r0, a, work, &lam, &y1, &y2), WS_OK,
            "ws_en15302_wavelength", "jump status");
        {
            /* beyond yb the motion is harmonic about -yb: y'' = -w^2 (y + yb) */
            /* U = w^2 y^2 / 2 inside, w^2 (y^2/2 + yb y - yb^2) beyond yb */
            double Ua = w * w * (0.5 * a * a + yb * (a - yb));
            double Ub = 0.5 * w * w * yb * yb;
            double vb = sqrt(2 * (Ua - Ub));          /* speed at |y| = yb */
            double tin = 2.0 * asin(yb / sqrt(yb * yb + vb * vb / (w * w))) / w;
            /* outer arc: harmonic about -yb with amplitude (a + yb) */
            double tout = 2.0 * acos((2 * yb) / (a + yb)) / w;
            Ttot = 2.0 * (tin + tout);
            vvd(lam, Ttot, 1e-9 * Ttot, "ws_en15302_wavelength", "jump: piecewise oscillator");
        }
    }
}

/* A pair built to jump at a known place: both wheels carry two equal bumps
   10 mm either side of the nominal contact, on rails that are symmetric
   about it.  Centred (y = 0, and roll 0 by the left-right symmetry) the two
   bumps of each wheel touch equally: the contact of each wheel jumps from
   one bump to the other there, 20 mm along the wheel. */
static void t_jump(void)
{
    int i, nj;
    const double *xp[4] = {X[0], X[1], X[2], X[3]}, *fp[4] = {F[0], F[1], F[2], F[3]};
    double *wp[4] = {W[0], W[1], W[2], W[3]};
    int n[4] = {NP, NP, NP, NP};
    ws_pgeom pg;
    static ws_pcontact2d c[101];
    int st[101], side[4];
    double y[101], jy[4], jf[4], jt[4];
    for (i = 0; i < NP; i++) {
        double s = -0.07 + 0.14 * i / (NP - 1), u = 1.2 * s;
        double e1 = (s + 0.01) / 0.004, e2 = (s - 0.01) / 0.004;
        double bump = 0.46 + 1e-4 * (exp(-e1 * e1) + exp(-e2 * e2));
        X[0][i] = 0.75 + s;  F[0][i] = bump;
        X[1][i] = -0.75 + s; F[1][i] = bump;
        X[2][i] = 0.75 + u;  F[2][i] = -0.46 - 0.2 * u * u;
        X[3][i] = -0.75 + u; F[3][i] = -0.46 - 0.2 * u * u;
    }
    viv(ws_pgeom_init(&pg, xp, fp, n, wp, 5e-4), WS_OK, "ws_pgeom_init", "two bumps");
    for (i = 0; i < 101; i++) y[i] = -0.002 + 0.004 * i / 100.0 + 1e-6;
    viv(ws_pcontact2d_table(&pg, y, 101, c, st, 1e-10, 4, jy, side, jf, jt, &nj), WS_OK,
        "ws_pcontact2d_table", "two bumps");
    viv(nj, 2, "ws_pcontact2d_table", "a jump on each wheel");
    {
        /* each bump's minimum sits where the bump's slope balances the rail's
           0.4 u (the other bump's tail, exp(-25), is negligible): bisection */
        double lo = 0.0, hi = 0.01, sm;
        for (i = 0; i < 200; i++) {
            double m = 0.5 * (lo + hi), e = (m - 0.01) / 0.004;
            double d = 2e-4 * (m - 0.01) / 1.6e-5 * exp(-e * e) + 0.4 * m;
            if (d > 0) hi = m; else lo = m;
        }
        sm = 0.5 * (lo + hi);
        for (i = 0; i < 2 && i < nj; i++) {
            vvd(jy[i], 0.0, 2e-10, "ws_pcontact2d_table", "jump at y = 0");
            /* the spline through 0.25 mm samples of the 4 mm bumps has slope
               errors of ~3e-6, which move each minimum by ~2e-7 m */
            vvd(fabs(jt[i] - jf[i]), 2.0 * sm, 5e-7, "ws_pcontact2d_table", "jump from bump to bump");
        }
    }
    if (nj == 2) viv(side[0] + side[1], 1, "ws_pcontact2d_table", "one jump per wheel");
}

/* ws_scan_minima on a gap of known minima: the double well
   g = A ((x/a)^2 - 1)^2 + B x/a, "above the rail" for x < 0.05 only.  Its
   minima are the roots of 4 A u^3 - 4 A u + B = 0 (u = x/a) near -1 (the
   lower, B > 0) and +1, found here by bisection. */
typedef struct { double A, B, a, xoff; int calls; } well;

static double well_g(const well *W, double x)
{
    double u = x / W->a;
    return W->A * (u * u - 1) * (u * u - 1) + W->B * u;
}

static double well_dg(const well *W, double x)
{
    double u = x / W->a;
    return (4 * W->A * u * (u * u - 1) + W->B) / W->a;
}

static int well_knot(void *ctx, int j, double *g, double *aux)
{
    well *W = (well *)ctx;
    double x = -0.06 + 0.12 * j / (NP - 1);
    W->calls++;
    *aux = -1.0;
    if (x > W->xoff) return WS_EDOMAIN;
    *g = well_g(W, x);
    return WS_OK;
}

static int well_refine(void *ctx, int lo, int j, int hi, double *Yb, double *g, double *aux)
{
    well *W = (well *)ctx;
    double a = -0.06 + 0.12 * lo / (NP - 1), b = -0.06 + 0.12 * hi / (NP - 1);
    int it;
    (void)j;
    if (!(well_dg(W, a) < 0 && well_dg(W, b) > 0)) return WS_ECONVERGE;
    for (it = 0; it < 200 && b - a > 1e-15; it++) {
        double m = 0.5 * (a + b);
        if (well_dg(W, m) < 0) a = m; else b = m;
    }
    *Yb = 0.5 * (a + b);
    *g = well_g(W, *Yb);
    *aux = 7.0;
    return WS_OK;
}

static double cubic_root(double A, double B, double lo, double hi)
{
    int it;
    for (it = 0; it < 200; it++) {
        double m = 0.5 * (lo + hi), f = 4 * A * m * m * m - 4 * A * m + B;
        double flo = 4 * A * lo * lo * lo - 4 * A * lo + B;
        if ((f > 0) == (flo > 0)) lo = m; else hi = m;
    }
    return 0.5 * (lo + hi);
}

static void t_scan_minima(void)
{
    ws_spline w;
    ws_minima m;
    ws_scan_ops ops;
    well wl = {1e-3, 5e-6, 0.02, 0.05, 0};
    double u1 = cubic_root(1e-3, 5e-6, -1.5, -0.5), u2 = cubic_root(1e-3, 5e-6, 0.5, 1.5);
    int i, all;
    for (i = 0; i < NP; i++) { X[0][i] = -0.06 + 0.12 * i / (NP - 1); F[0][i] = 0.0; }
    viv(ws_spline_init(&w, X[0], F[0], NP, W[0]), WS_OK, "ws_spline_init", "scan wheel");
    ops.knot = well_knot;
    ops.refine = well_refine;
    ops.ctx = &wl;
    viv(ws_scan_minima(&w, 0, NP - 1, 3, 0, &ops, &m), WS_OK, "ws_scan_minima", "double well");
    all = wl.calls;
    vvd(m.Yb, u1 * wl.a, 1e-12, "ws_scan_minima", "lowest minimum");
    vvd(m.g, well_g(&wl, u1 * wl.a), 1e-15, "ws_scan_minima", "its gap");
    vvd(m.Yb2, u2 * wl.a, 1e-12, "ws_scan_minima", "second minimum");
    vvd(m.g2, well_g(&wl, u2 * wl.a), 1e-15, "ws_scan_minima", "its gap");
    vvd(m.aux, 7.0, 0, "ws_scan_minima", "the refined candidate's value");
    viv(m.edge, 0, "ws_scan_minima", "not at an edge");
    /* every stride-th knot and the last one */
    viv(all, (NP - 1) / 3 + 1 + ((NP - 1) % 3 != 0), "ws_scan_minima", "knots visited");
    wl.calls = 0;
    viv(ws_scan_minima(&w, 0, NP - 1, 3, 1, &ops, &m), WS_OK, "ws_scan_minima", "stop past the rail");
    vvd(m.Yb, u1 * wl.a, 1e-12, "ws_scan_minima", "lowest minimum, stopping early");
    /* x <= 0.05 are knots 0..514 (every 3rd: 0..513), then two off the rail */
    viv(wl.calls, 513 / 3 + 1 + 2, "ws_scan_minima", "stops two knots past the rail");
    /* a tilt beyond 2e-5 between the wells: the upper one is not refined */
    wl.B = 2e-4;
    wl.calls = 0;
    u1 = cubic_root(1e-3, 2e-4, -1.5, -0.5);
    viv(ws_scan_minima(&w, 0, NP - 1, 3, 0, &ops, &m), WS_OK, "ws_scan_minima", "tilted well");
    vvd(m.Yb, u1 * wl.a, 1e-12, "ws_scan_minima", "lowest of a tilted well");
    vvd(fmod(fabs(m.Yb2 + 0.06) / (0.36 / (NP - 1)) + 0.5, 1.0), 0.5, 1e-9, "ws_scan_minima",
        "the far one stays at its knot");
    /* nowhere above the rail */
    wl.xoff = -1.0;
    viv(ws_scan_minima(&w, 0, NP - 1, 3, 0, &ops, &m), WS_ENOCONTACT, "ws_scan_minima", "no contact");
}

int main(int argc, char **argv)
{
    (void)argv;
    verbose = argc > 1;
    t_scan_minima();
    t_spline();
    t_bicone();
    t_en15302_linear();
    t_jump();
    return t_summary("t_profile");
}
