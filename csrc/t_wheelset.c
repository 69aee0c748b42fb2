/*
 * t_wheelset.c - standalone validation of the wheelset C core.
 *
 * One line per check in the style of ERFA's t_erfa_c.c: vvd compares a value
 * with an expected one within a tolerance; viv compares status codes.  The
 * expectations are independent of the code under test: geometric properties
 * (points on both surfaces, normals), no slip by finite differences of the
 * rigid motion, conservation along integrated motions, and the alternative
 * forms of the paper's (55)-(56).  Exit status 0 when every check passes.
 */
#include <stdio.h>
#include <math.h>
#include "wheelset.h"
#include "ws_orbit.h"
#include "ws_traj.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

#include "t_check.h"

/* R = Rx(theta) Rz(psi) Ry(phi), eq. (11), applied to b */
static void rot3(double psi, double theta, double phi, const double b[3], double o[3])
{
    double a0 = cos(phi) * b[0] + sin(phi) * b[2], a1 = b[1], a2 = -sin(phi) * b[0] + cos(phi) * b[2];
    double c0 = cos(psi) * a0 - sin(psi) * a1, c1 = sin(psi) * a0 + cos(psi) * a1, c2 = a2;
    o[0] = c0;
    o[1] = cos(theta) * c1 - sin(theta) * c2;
    o[2] = sin(theta) * c1 + cos(theta) * c2;
}
static void rot3t(double psi, double theta, double phi, const double p[3], double o[3])
{
    double c1 = cos(theta) * p[1] + sin(theta) * p[2], c2 = -sin(theta) * p[1] + cos(theta) * p[2];
    double a0 = cos(psi) * p[0] + sin(psi) * c1, a1 = -sin(psi) * p[0] + cos(psi) * c1;
    o[0] = cos(phi) * a0 - sin(phi) * c2;
    o[1] = a1;
    o[2] = sin(phi) * a0 + cos(phi) * c2;
}

static void t_geometry(void)
{
    ws_geometry g, g2;
    viv(ws_geometry_init(&g, 0.05, 0.75, 0.46, 0.3), WS_OK, "ws_geometry_init", "status");
    /* the derived fields are checked through what they must produce: the
       rest contact at lateral d0 and depth R0 on the rail cylinders
       (t_contact), not restated here */
    viv(ws_geometry_init(&g2, 0.0, 0.75, 0.46, 0.3), WS_EPARAM, "ws_geometry_init", "alpha 0");
    viv(ws_geometry_init(&g2, M_PI / 2, 0.75, 0.46, 0.3), WS_EPARAM, "ws_geometry_init", "alpha pi/2");
    viv(ws_geometry_init(&g2, 0.1, -1.0, 0.46, 0.3), WS_EPARAM, "ws_geometry_init", "d0 < 0");
    viv(ws_geometry_init(&g2, 0.1, 0.75, NAN, 0.3), WS_EPARAM, "ws_geometry_init", "R0 NaN");
    viv(ws_geometry_init(&g2, 0.1, 0.75, 0.46, INFINITY), WS_EPARAM, "ws_geometry_init", "r inf");
    viv(ws_geometry_from_hlk(&g2, g.h, g.l, g.k, g.d), WS_OK, "ws_geometry_from_hlk", "status");
    vvd(g2.R0, g.R0, 1e-14, "ws_geometry_from_hlk", "round trip R0");
    vvd(g2.r, g.r, 1e-14, "ws_geometry_from_hlk", "round trip r");
    vvd(g2.d0, g.d0, 1e-14, "ws_geometry_from_hlk", "round trip d0");
    viv(ws_geometry_from_hlk(&g2, 0.5, 0.1, 0.8, 1.0), WS_EPARAM, "ws_geometry_from_hlk", "k < 1 - l");
    viv(ws_geometry_from_hlk(&g2, 0.5, 1.0, 2.0, 1.0), WS_EPARAM, "ws_geometry_from_hlk", "l = 1");
}

static void t_frequencies(void)
{
    ws_geometry g;
    double om, omk, hs;
    ws_geometry_init(&g, atan(0.2), 0.75, 0.46, 0.3);
    ws_omega(&g, 30.0, &om);
    ws_omega_klingel(&g, 30.0, &omk);
    /* the first form of (56) */
    vvd(om, 30.0 / (g.d * (1.0 - g.l) * sqrt(g.k - 1.0 + g.l)), 1e-12, "ws_omega", "(56) first form");
    vvd(omk / om, sqrt(1.0 - g.l), 1e-15, "ws_omega_klingel", "(57)");
    ws_equivalent_conicity(&g, 30.0, omk, &hs);
    vvd(hs, g.h, 1e-15, "ws_equivalent_conicity", "Klingel's omega gives h");
    ws_joly_conicity(&g, INFINITY, &hs);
    vvd(hs, g.h, 0.0, "ws_joly_conicity", "conical wheel");
    viv(ws_joly_conicity(&g, 0.1, &hs), WS_EPARAM, "ws_joly_conicity", "r_w < r");
}

static void t_contact(void)
{
    ws_geometry g;
    ws_contact c;
    double worst_rail = 0.0, worst_cone = 0.0, worst_perp = 0.0;
    int i, j, k;
    ws_geometry_init(&g, 0.2, 0.75, 0.46, 0.3);
    viv(ws_contact_eval(&g, 0.0, 0.0, 0.3, 1.0, &c), WS_OK, "ws_contact_eval", "rest status");
    vvd(c.y, 0.0, 1e-15, "ws_contact_eval", "rest y");
    vvd(c.z, 0.0, 1e-15, "ws_contact_eval", "rest z");
    vvd(c.p[0][1], g.d0, 1e-15, "ws_contact_eval", "rest left lateral d0");
    vvd(c.p[1][1], -g.d0, 1e-15, "ws_contact_eval", "rest right lateral -d0");
    vvd(c.p[0][2], -g.R0, 4e-15, "ws_contact_eval", "rest depth R0");
    vvd(c.rolling_radius[0], g.R0, 1e-15, "ws_contact_eval", "rest rolling radius");
    vvd(c.contact_angle[1], g.alpha, 1e-15, "ws_contact_eval", "rest contact angle");
    for (i = -3; i <= 3; i++)
        for (j = -3; j <= 3; j++) {
            double psi = 0.1 * i, theta = 0.02 * j, X[3], a[3], e2[3] = {0, 1, 0};
            ws_contact_eval(&g, psi, theta, 0.7, 0.2, &c);
            X[0] = 0.2; X[1] = c.y; X[2] = c.z;
            rot3(psi, theta, 0.0, e2, a);
            for (k = 0; k < 2; k++) {
                double s = k == 0 ? 1.0 : -1.0, w[3], sax, rho, dr;
                /* on the rail cylinder: distance r from the line (., +-d, -z0) */
                dr = hypot(c.p[k][1] - s * g.d, c.p[k][2] + g.z0) - g.r;
                if (fabs(dr) > worst_rail) worst_rail = fabs(dr);
                /* on the cone: radial distance R - h|s| from the axle */
                w[0] = c.p[k][0] - X[0]; w[1] = c.p[k][1] - X[1]; w[2] = c.p[k][2] - X[2];
                sax = w[0] * a[0] + w[1] * a[1] + w[2] * a[2];
                rho = sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2] - sax * sax);
                if (fabs(rho - (g.R - g.h * fabs(sax))) > worst_cone) worst_cone = fabs(rho - (g.R - g.h * fabs(sax)));
                /* the common normal is perpendicular to the rail direction */
                if (fabs(c.normal[k][0]) > worst_perp) worst_perp = fabs(c.normal[k][0]);
            }
        }
    vvd(worst_rail, 0.0, 1e-14, "ws_contact_eval", "points on the rails");
    vvd(worst_cone, 0.0, 1e-14, "ws_contact_eval", "points on the cones");
    vvd(worst_perp, 0.0, 1e-15, "ws_contact_eval", "normal perpendicular to rail");
    viv(ws_contact_eval(&g, 1.4, 0.0, 0.0, 0.0, &c), WS_EDOMAIN, "ws_contact_eval", "beyond singular line");
    viv(ws_contact_eval(&g, NAN, 0.0, 0.0, 0.0, &c), WS_ENONFINITE, "ws_contact_eval", "NaN");
}

/* position of the material point b (body frame) at time e along the rates */
static void material_point(const ws_geometry *g, double psi, double theta, double phi, double x,
                           const double r[3], double v, const double b[3], double e, double out[3])
{
    double y, z;
    ws_position(g, psi + e * r[0], theta + e * r[1], &y, &z);
    rot3(psi + e * r[0], theta + e * r[1], phi + e * r[2], b, out);
    out[0] += x + v * e; out[1] += y; out[2] += z;
}

static void t_no_slip(void)
{
    ws_geometry g;
    double worst = 0.0, v = 25.0;
    int i, k, m, nused = 0;
    for (i = 0; i < 40; i++) {
        double alpha = 0.02 + 0.5 * (i % 7) / 7.0, psi = 0.25 * sin(1.3 * i), theta = 0.04 * cos(2.1 * i);
        double phi = 0.3 * i, r[3];
        ws_contact c;
        ws_geometry_init(&g, alpha, 0.7 + 0.01 * i, 0.4 + 0.005 * i, 0.1 + 0.01 * i);
        if (fabs(g.h * tan(psi)) > 0.9) continue;
        if (ws_rates(&g, psi, theta, v, r)) continue;
        /* off the flanks the closed forms describe the wrong half-cone */
        if (ws_contact_eval(&g, psi, theta, phi, 0.0, &c) != WS_OK) continue;
        nused++;
        for (k = 0; k < 2; k++) {
            double p[3], b[3], pp[3], pm[3], pp2[3], pm2[3], vel[3], X[3] = {0.0, c.y, c.z}, e = 1e-4;
            for (m = 0; m < 3; m++) p[m] = c.p[k][m] - X[m];
            rot3t(psi, theta, phi, p, b);
            material_point(&g, psi, theta, phi, 0.0, r, v, b, e, pp);
            material_point(&g, psi, theta, phi, 0.0, r, v, b, -e, pm);
            material_point(&g, psi, theta, phi, 0.0, r, v, b, 2 * e, pp2);
            material_point(&g, psi, theta, phi, 0.0, r, v, b, -2 * e, pm2);
            for (m = 0; m < 3; m++) {
                /* fourth-order central difference */
                vel[m] = (8.0 * (pp[m] - pm[m]) - (pp2[m] - pm2[m])) / (12.0 * e);
                if (fabs(vel[m]) / v > worst) worst = fabs(vel[m]) / v;
            }
        }
    }
    vvd(worst, 0.0, 1e-9, "ws_rates", "no slip at both contacts (|velocity|/v)");
    viv(nused > 25, 1, "ws_rates", "enough states on the flanks were checked");
}

static void t_field(void)
{
    ws_geometry g;
    double J[4], fp_[2], fm[2], B, e = 1e-6, om;
    ws_linear L;
    ws_fixed_points fp;
    ws_geometry_init(&g, 0.3, 0.75, 0.46, 0.3);
    ws_jacobian_pseudo(&g, 0.2, 0.1, J);
    ws_field_pseudo(&g, 0.2 + e, 0.1, fp_);
    ws_field_pseudo(&g, 0.2 - e, 0.1, fm);
    vvd(J[2], (fp_[1] - fm[1]) / (2 * e), 1e-8, "ws_jacobian_pseudo", "dtheta'/dpsi");
    ws_field_pseudo(&g, 0.2, 0.1 + e, fp_);
    ws_field_pseudo(&g, 0.2, 0.1 - e, fm);
    vvd(J[3], (fp_[1] - fm[1]) / (2 * e), 1e-8, "ws_jacobian_pseudo", "dtheta'/dtheta");
    vvd(J[1], (fp_[0] - fm[0]) / (2 * e), 1e-8, "ws_jacobian_pseudo", "dpsi'/dtheta");
    ws_linearise(&g, 10.0, &L);
    /* the second forms of (55) */
    vvd(L.a01, -10.0 * g.d / (g.R0 * g.d0), 1e-12, "ws_linearise", "a01 (55)");
    vvd(L.b10, g.h * 10.0 / g.d0, 1e-12, "ws_linearise", "b10 (55)");
    ws_omega(&g, 10.0, &om);
    vvd(L.omega, om, 1e-12, "ws_linearise", "omega (56)");
    vvd(L.spin_rate, 10.0 / g.R0, 1e-12, "ws_linearise", "spin v/R0 (53)");
    ws_B(&g, 0.0, 0.0, 10.0, &B);
    vvd(B * g.h * sqrt(g.k - 1.0 + g.l), om, 1e-12, "ws_B", "B(0,0) times pseudo eigenvalue");
    ws_geometry_from_hlk(&g, 0.5, 0.1, 1.36, 1.0);
    ws_fixed_points_eval(&g, &fp);
    viv(fp.nsaddle, 2, "ws_fixed_points_eval", "Fig. 5 has two saddles");
    vvd(cos(fp.psi_saddle), (1.0 + sqrt(1.0 - 4.0 * 1.36 * 0.1)) / (2.0 * 1.36), 1e-14,
        "ws_fixed_points_eval", "saddle: k cos^2 - cos + l = 0");
    vvd(fp.psi_singular, atan(2.0), 1e-15, "ws_fixed_points_eval", "singular line");
    viv(ws_B(&g, 1.0, 0.0, 1.0, &B), WS_ESINGULAR, "ws_B", "beyond the saddle on the psi axis");
    viv(ws_rates(&g, 1.2, 0.0, 1.0, J), WS_EDOMAIN, "ws_rates", "beyond the singular line");
}

/* integrate with the core's DOP853 and check the first integral and the period */
static void t_dynamics(void)
{
    ws_geometry g;
    ws_traj tr = {0};
    ws_ode_problem p = {0};
    ws_ode_output out = {0};
    ws_orbit_info oi;
    double y0[3] = {0.02, 0.0, 0.0}, tev[64], yev[64 * 3], E0, E1, T;
    const double rtol[3] = {1e-13, 1e-13, 1e-13}, atol[3] = {1e-15, 1e-15, 1e-15};
    int which[64];
    ws_geometry_init(&g, atan(0.2), 0.75, 0.46, 0.3);
    tr.g = g; tr.v = 30.0; tr.margin = 1e-9; tr.nuser = 1;
    tr.ev[0].kind = WS_EV_PSI; tr.ev[0].value = 0.0; tr.ev[0].direction = 1; tr.ev[0].terminal = 0;
    viv(ws_traj_problem(&tr, &p, rtol, atol, INFINITY, 1000000), WS_OK, "ws_traj_problem", "status");
    out.t_ev = tev; out.y_ev = yev; out.which_ev = which; out.cap_ev = 64;
    ws_orbit_solve(&g, WS_AMP_PSI, 0.02, &oi);
    T = oi.wavelength / 30.0;
    viv(ws_ode_solve(&p, 0.0, y0, 20.5 * T, &out), WS_OK, "ws_ode_solve", "20 periods");
    ws_first_integral(&g, y0[0], y0[1], &E0);
    ws_first_integral(&g, out.y_final[0], out.y_final[1], &E1);
    vvd((E1 - E0) / E0, 0.0, 1e-11, "ws_first_integral", "conserved over 20 periods");
    viv((int)out.n_ev, 20, "ws_ode_solve", "20 rising yaw zero crossings");
    vvd((tev[19] - tev[0]) / 19.0, T, 1e-10 * T, "ws_orbit_solve", "event period = quadrature period");
    viv(ws_orbit_solve(&g, WS_AMP_PSI, 2.0, &oi), WS_ENOORBIT, "ws_orbit_solve", "beyond the singular line");
    ws_geometry_from_hlk(&g, 0.5, 0.1, 1.36, 1.0);
    viv(ws_orbit_solve(&g, WS_AMP_PSI, 0.95, &oi), WS_ENOORBIT, "ws_orbit_solve", "beyond the saddle");
}

/* finite inputs whose results overflow get WS_ENONFINITE, never inf or NaN */
static void t_overflow(void)
{
    ws_geometry g;
    ws_linear L;
    double x, r3[3], f4[4];
    ws_geometry_init(&g, atan(0.2), 0.75, 0.46, 0.3);
    viv(ws_rates(&g, 0.0, 0.0, 1e308, r3), WS_ENONFINITE, "ws_rates", "v = 1e308 overflows B");
    viv(ws_B(&g, 0.0, 0.0, 1e308, &x), WS_ENONFINITE, "ws_B", "v = 1e308");
    ws_geometry_from_hlk(&g, 0.5, 0.1, 1.36, 1.0);   /* Fig. 5: sqrt(h/(R0 d0)) > 1 */
    viv(ws_omega_klingel(&g, 1.7976931348623157e308, &x), WS_ENONFINITE, "ws_omega_klingel",
        "v = DBL_MAX");
    ws_geometry_init(&g, atan(0.2), 0.75, 0.46, 0.3);
    viv(ws_omega(&g, 1.7976931348623157e308, &x), WS_ENONFINITE, "ws_omega", "v = DBL_MAX");
    viv(ws_linearise(&g, 1.7976931348623157e308, &L), WS_ENONFINITE, "ws_linearise",
        "v = DBL_MAX");
    viv(ws_pseudo_rates(&g, 0.0, 0.0, 5e-324, f4), WS_ENONFINITE, "ws_pseudo_rates",
        "subnormal v: dt/dtau overflows");
    viv(ws_equivalent_conicity(&g, 1e-300, 1e10, &x), WS_ENONFINITE, "ws_equivalent_conicity",
        "(omega/v)^2 overflows");
    viv(ws_equivalent_conicity(&g, 1e200, 1e200, &x), WS_OK, "ws_equivalent_conicity",
        "large omega and v with a representable ratio");
    vvd(x, 0.46 * 0.75, 1e-15, "ws_equivalent_conicity", "omega = v gives R0 d0");
    viv(ws_rates(&g, 0.0, 0.0, 1e300, r3), WS_OK, "ws_rates", "v = 1e300 still representable");
}

int main(int argc, char **argv)
{
    (void)argv;
    verbose = argc > 1;
    t_geometry();
    t_frequencies();
    t_contact();
    t_no_slip();
    t_field();
    t_dynamics();
    t_overflow();
    return t_summary("t_wheelset");
}
