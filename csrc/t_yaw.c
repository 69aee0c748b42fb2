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

#include "t_check.h"
#include "t_bicone.h"

#define NP 1201
static double X[4][NP], F[4][NP], W[4][WS_SPLINE_WORK(NP)];

/* the bicone of g as profiles (as t_profile.c builds it, denser rails);
   curv != 0 bends the wheels into rho = R - h |Yb| - curv (|Yb| - d0)^2 */
static void pair(const ws_geometry *g, ws_pgeom *pg, double scan, double curv)
{
    viv(t_bicone_pair(g, pg, scan, curv, NP, X[0], F[0], W[0]), WS_OK, "ws_pgeom_init", "pair");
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
    ws_ymotion_opts o = {1e-11, 1e-14, 10, 100000, 0};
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

/* The contact followed from a neighbouring pose (ws_ycontact_track: the
   joint Newton step) against the global solve at the pose itself (a scan,
   the nested iterations and the verifying scan), on a curved tread with
   yaw. */
static void t_track_is_solve(void)
{
    ws_geometry g;
    ws_pgeom pg;
    ws_ycontact seed, c, ref;
    double emax = 0, dmax = 0;
    int i, j, k, q;
    ws_geometry_init(&g, atan(0.05), 0.75, 0.46, 0.3);
    pair(&g, &pg, 5e-4, 1.5);
    for (i = -6; i <= 6; i++) {
        for (j = -4; j <= 4; j++) {
            double y = 1e-3 * i, psi = 5e-3 * j;
            viv(ws_ycontact_solve(&pg, y - 3e-4, psi - 2e-3, NULL, &seed), WS_OK,
                "ws_ycontact_solve", "seed");
            viv(ws_ycontact_track(&pg, y, psi, &seed, &c), WS_OK, "ws_ycontact_track", "status");
            viv(ws_ycontact_solve(&pg, y, psi, NULL, &ref), WS_OK, "ws_ycontact_solve", "pose");
            emax = fmax(emax, fabs(c.roll - ref.roll));
            emax = fmax(emax, fabs(c.zc - ref.zc));
            for (k = 0; k < 2; k++) {
                emax = fmax(emax, fabs(c.wheel_axial[k] - ref.wheel_axial[k]));
                emax = fmax(emax, fabs(c.rolling_radius[k] - ref.rolling_radius[k]));
                emax = fmax(emax, fabs(c.shift[k] - ref.shift[k]));
                dmax = fmax(dmax, fabs(c.delta[k] - ref.delta[k]));
                for (q = 0; q < 3; q++) {
                    emax = fmax(emax, fabs(c.p[k][q] - ref.p[k][q]));
                    dmax = fmax(dmax, fabs(c.normal[k][q] - ref.normal[k][q]));
                }
            }
        }
    }
    vvd(emax, 0, 1e-12, "ws_ycontact_track", "= ws_ycontact_solve: roll, height, points, radii");
    vvd(dmax, 0, 1e-11, "ws_ycontact_track", "= ws_ycontact_solve: delta, normals");
}

#define NS 301
static double DW[4096 * WS_ODE_DENSE_LEN(2)], UW[3 * NS], XO[2 * NS], XR[2 * NS], SE[NS];
static ws_ysample SW[NS];
static ws_ycontact CO[NS], CR[NS];

/* ws_ysimulate's single integration against its slow path (the half orbit
   integrated twice, the contact by the nested iterations) and the bicone's
   orbit: lambda (its wavelength, to the quadrature's accuracy), the turn at
   -y_max half a wavelength on. */
static void t_ysimulate(void)
{
    ws_geometry g;
    ws_pgeom pg;
    ws_orbit_info oi;
    ws_ymotion_opts o = {1e-11, 1e-14, 10, 100000, 0}, slow = {1e-11, 1e-14, 10, 100000, 1};
    double lam, lamr, lamw, ymin, amp = 3e-3, xmax = 0, cmax = 0;
    int i, k, nj, njr;
    ws_geometry_init(&g, atan(0.2), 0.75, 0.46, 0.3);
    pair(&g, &pg, 5e-4, 0.0);
    viv(ws_orbit_solve(&g, WS_AMP_Y, amp, &oi), WS_OK, "ws_orbit_solve", "bicone");
    /* 2.5 periods, a sample at every 1/120 of one: at each half period the turn */
    for (i = 0; i < NS; i++) SE[i] = oi.wavelength * i / 120.0;
    viv(ws_ysimulate(&pg, amp, 0.0, SE, NS, &o, SW, UW, DW, 4096, XO, CO, &lam, NULL, 0, &nj),
        WS_OK, "ws_ysimulate", "single integration");
    viv(ws_ysimulate(&pg, amp, 0.0, SE, NS, &slow, SW, UW, NULL, 0, XR, CR, &lamr, NULL, 0, &njr),
        WS_OK, "ws_ysimulate", "slow path");
    viv(ws_ywavelength(&pg, amp, &o, DW, 4096, &lamw, &ymin, NULL, 0, &nj), WS_OK,
        "ws_ywavelength", "with the store");
    viv(lam == lamw, 1, "ws_ysimulate", "lambda = ws_ywavelength's, bit for bit");
    vvd(lam / oi.wavelength - 1.0, 0, 3e-9, "ws_ysimulate", "bicone lambda = quadrature");
    vvd(lam / lamr - 1.0, 0, 1e-11, "ws_ysimulate", "lambda = slow path's");
    for (i = 0; i < NS; i++) {
        xmax = fmax(xmax, fabs(XO[2 * i] - XR[2 * i]));
        xmax = fmax(xmax, fabs(XO[2 * i + 1] - XR[2 * i + 1]));
        cmax = fmax(cmax, fabs(CO[i].roll - CR[i].roll));
        for (k = 0; k < 2; k++) cmax = fmax(cmax, fabs(CO[i].p[k][1] - CR[i].p[k][1]));
    }
    vvd(xmax, 0, 1e-11, "ws_ysimulate", "(y, psi) = slow path's");
    vvd(cmax, 0, 1e-11, "ws_ysimulate", "contacts = slow path's");
    for (i = 60; i < NS; i += 120) {
        vvd(XO[2 * i], -amp, 1e-8, "ws_ysimulate", "bicone: y = -y_max at the half period");
        vvd(XO[2 * i + 1], 0.0, 1e-9, "ws_ysimulate", "bicone: psi = 0 at the half period");
    }
    for (i = 0; i < NS; i += 120)
        vvd(XO[2 * i], amp, 1e-8, "ws_ysimulate", "bicone: y = y_max at each period");
}

int main(int argc, char **argv)
{
    (void)argv;
    verbose = argc > 1;
    t_bicone_contact();
    t_zero_yaw();
    t_bicone_wavelength();
    t_track_is_solve();
    t_ysimulate();
    return t_summary("t_yaw");
}
