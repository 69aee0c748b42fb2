/*
 * t_yaw.c - standalone validation of the 3D contact with yaw, the no-slip
 * rates and the motion of profile wheelsets (ws_yaw.c).
 *
 * References independent of ws_yaw.c: the bicone's closed forms
 * (ws_position, ws_contact_eval, ws_rates, ws_position_rate, and the
 * exact orbit period of ws_orbit), themselves proved against first
 * principles in the Python tests; and at zero yaw the 2D solver of
 * ws_profile.c on a curved (non-conical) wheel.
 */
#include <stdio.h>
#include <math.h>
#include "wheelset.h"
#include "ws_profile.h"
#include "ws_yaw.h"
#include "ws_orbit.h"

static int verbose = 0, nfail = 0, ncheck = 0;

static void vvd(double val, double valok, double dval, const char *func, const char *test)
{
    double a = val - valok;
    ncheck++;
    if (!(fabs(a) <= dval)) {
        nfail++;
        printf("%s failed: %s want %.17g got %.17g (|diff| %.3g > %.3g)\n", func, test, valok, val,
               fabs(a), dval);
    } else if (verbose) {
        printf("%s passed: %s want %.17g got %.17g\n", func, test, valok, val);
    }
}

static void viv(int ival, int ivalok, const char *func, const char *test)
{
    ncheck++;
    if (ival != ivalok) {
        nfail++;
        printf("%s failed: %s want %d got %d\n", func, test, ivalok, ival);
    } else if (verbose) {
        printf("%s passed: %s want %d\n", func, test, ivalok);
    }
}

#define NP 1201
static double X[4][NP], F[4][NP], W[4][WS_SPLINE_WORK(NP)];

/* the bicone of g as profiles (as t_profile.c builds it, denser rails);
   curv != 0 bends the wheels into rho = R - h |Yb| - curv (|Yb| - d0)^2 */
static void pair(const ws_geometry *g, ws_pgeom *pg, double scan, double curv)
{
    int i, k;
    const double *xp[4] = {X[0], X[1], X[2], X[3]}, *fp[4] = {F[0], F[1], F[2], F[3]};
    double *wp[4] = {W[0], W[1], W[2], W[3]};
    int n[4] = {NP, NP, NP, NP};
    for (i = 0; i < NP; i++) {
        double s = -0.07 + 0.14 * i / (NP - 1), u = -0.15 + 0.30 * i / (NP - 1);
        X[0][i] = g->d0 + s;
        F[0][i] = g->R - g->h * X[0][i] - curv * s * s;
        X[1][i] = -g->d0 + s;
        F[1][i] = g->R + g->h * X[1][i] - curv * s * s;
        for (k = 2; k < 4; k++) {
            double c = k == 2 ? g->d : -g->d;
            X[k][i] = c + u;
            F[k][i] = -g->z0 + sqrt(g->r * g->r - u * u);
        }
    }
    viv(ws_pgeom_init(pg, xp, fp, n, wp, scan), WS_OK, "ws_pgeom_init", "pair");
}

static void t_bicone_contact(void)
{
    ws_geometry g;
    ws_pgeom pg;
    ws_contact cc;
    ws_ycontact c;
    double emax = 0, amax = 0, rmax = 0;
    int i, j, k;
    ws_geometry_init(&g, atan(0.2), 0.75, 0.46, 0.3);
    pair(&g, &pg, 5e-4, 0.0);
    for (i = -4; i <= 4; i++) {
        for (j = -4; j <= 4; j++) {
            double psi = 0.006 * i, theta = 5e-4 * j, y, z, r[5], rr[3], yd, zd;
            ws_position(&g, psi, theta, &y, &z);
            viv(ws_ycontact_solve(&pg, y, psi, NULL, &c), WS_OK, "ws_ycontact_solve", "bicone");
            ws_contact_eval(&g, psi, theta, 0.0, 0.0, &cc);
            emax = fmax(emax, fabs(c.roll - theta));
            emax = fmax(emax, fabs(c.zc - z));
            for (k = 0; k < 2; k++) {
                int q;
                for (q = 0; q < 3; q++) {
                    emax = fmax(emax, fabs(c.p[k][q] - cc.p[k][q]));
                    amax = fmax(amax, fabs(c.normal[k][q] - cc.normal[k][q]));
                }
                emax = fmax(emax, fabs(c.rolling_radius[k] - cc.rolling_radius[k]));
                amax = fmax(amax, fabs(c.contact_angle[k] - cc.contact_angle[k]));
            }
            ws_yrates(&c, 30.0, r);
            ws_rates(&g, psi, theta, 30.0, rr);
            ws_position_rate(&g, psi, theta, 30.0, &yd, &zd);
            /* relative to the scale of each rate at this amplitude */
            rmax = fmax(rmax, fabs(r[0] - rr[0]) / 1.0);
            rmax = fmax(rmax, fabs(r[1] - rr[1]) / 1.0);
            rmax = fmax(rmax, fabs(r[2] - rr[2]) / rr[2]);
            rmax = fmax(rmax, fabs(r[3] - yd) / 30.0);
            rmax = fmax(rmax, fabs(r[4] - zd) / 30.0);
        }
    }
    /* the spline's approximation of the circle (0.25 mm knots) limits this */
    vvd(emax, 0, 1e-10, "ws_ycontact_solve", "bicone with yaw: roll, height, points, radii");
    vvd(amax, 0, 1e-10, "ws_ycontact_solve", "bicone with yaw: normals, contact angles");
    vvd(rmax, 0, 1e-8, "ws_yrates", "bicone: (44)-(46) corrected and (dy, dz)/dt");
}

static void t_zero_yaw(void)
{
    ws_geometry g;
    ws_pgeom pg;
    ws_pcontact2d c2;
    ws_ycontact c;
    double emax = 0;
    int j, k;
    ws_geometry_init(&g, atan(0.05), 0.75, 0.46, 0.3);
    pair(&g, &pg, 5e-4, 1.5);     /* a worn, hollow-free curved tread */
    for (j = -8; j <= 8; j++) {
        double y = 1e-3 * j;
        viv(ws_pcontact2d_solve(&pg, y, 0.0, &c2), WS_OK, "ws_pcontact2d_solve", "curved");
        viv(ws_ycontact_solve(&pg, y, 0.0, NULL, &c), WS_OK, "ws_ycontact_solve", "zero yaw");
        emax = fmax(emax, fabs(c.roll - c2.roll));
        emax = fmax(emax, fabs(c.zc - c2.zc));
        for (k = 0; k < 2; k++) {
            emax = fmax(emax, fabs(c.wheel_axial[k] - c2.wheel_axial[k]));
            emax = fmax(emax, fabs(c.p[k][1] - c2.rail_lateral[k]));
            emax = fmax(emax, fabs(c.p[k][2] - c2.rail_height[k]));
            emax = fmax(emax, fabs(c.p[k][0]));
            emax = fmax(emax, fabs(c.contact_angle[k] - c2.contact_angle[k]));
        }
    }
    vvd(emax, 0, 1e-13, "ws_ycontact_solve", "zero yaw = ws_pcontact2d_solve");
}

static void t_bicone_wavelength(void)
{
    ws_geometry g;
    ws_pgeom pg;
    ws_orbit_info oi;
    ws_ymotion_opts o = {1e-11, 1e-14, 10, 100000};
    double lam, ymin, amp[3] = {1e-3, 3e-3, 6e-3};
    int i, nj;
    ws_geometry_init(&g, atan(0.2), 0.75, 0.46, 0.3);
    pair(&g, &pg, 5e-4, 0.0);
    for (i = 0; i < 3; i++) {
        viv(ws_orbit_solve(&g, WS_AMP_Y, amp[i], &oi), WS_OK, "ws_orbit_solve", "bicone");
        viv(ws_ywavelength(&pg, amp[i], &o, NULL, 0, &lam, &ymin, NULL, 0, &nj), WS_OK,
            "ws_ywavelength", "bicone status");
        vvd(lam / oi.wavelength - 1.0, 0, 3e-9, "ws_ywavelength", "bicone = quadrature");
        vvd(ymin, -amp[i], 1e-10, "ws_ywavelength", "bicone: symmetric turn");
        viv(nj, 0, "ws_ywavelength", "bicone: no jumps");
    }
}

int main(int argc, char **argv)
{
    (void)argv;
    verbose = argc > 1;
    t_bicone_contact();
    t_zero_yaw();
    t_bicone_wavelength();
    printf("t_yaw: %d checks, %d failed\n", ncheck, nfail);
    return nfail != 0;
}
