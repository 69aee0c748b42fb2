/*
 * t_dims.c - standalone validation of ws_dims.c (EN 15313 Sh, Sd, qR).
 *
 * The reference is a closed form: a Gaussian flange f(x) = A exp(-((x - c)/w)^2)
 * has its tip at x = c, height A, and crosses a level L on its tread side at
 * x = c + w sqrt(ln(A / L)); the natural spline through 0.1 mm samples of it
 * follows the curve to ~1e-9 m.  Plus the refusals: no taping line, no flange,
 * a flange too low for qR.
 */
#include <math.h>
#include "ws_dims.h"
#include "ws_status.h"
#include "t_check.h"

#define F_NAME "ws_wheel_dims"

#define NP 1301
static double X[NP], F[NP], W[WS_DIMS_WORK(NP)];

/* the Gaussian flange of height a [m] at c = -55 mm, width w = 8 mm, sampled
   every 0.1 mm over [x0, x0 + 130 mm] */
static void flange(double a, double x0)
{
    int i;
    for (i = 0; i < NP; i++) {
        double e = ((X[i] = x0 + 1e-4 * i) + 0.055) / 0.008;
        F[i] = a * exp(-e * e);
    }
}

static double crossing(double a, double level)
{
    return -0.055 + 0.008 * sqrt(log(a / level));
}

int main(int argc, char **argv)
{
    ws_dims d;
    double a = 0.028, f0, x_sd, x_qr;
    (void)argv;
    verbose = argc > 1;

    flange(a, -0.07);
    f0 = a * exp(-(0.055 / 0.008) * (0.055 / 0.008));
    viv(ws_wheel_dims(X, F, NP, W, &d), WS_OK, F_NAME, "status");
    viv(d.fail, WS_DIMS_ALL, F_NAME, "all three measured");
    x_sd = crossing(a, f0 + 0.010);
    x_qr = crossing(a, a - 0.002);
    vvd(d.h0, f0, 1e-12, F_NAME, "height at the taping line");
    vvd(d.tip_lateral, -0.055, 1e-7, F_NAME, "flange tip lateral");
    vvd(d.sh, a - f0, 1e-9, F_NAME, "Sh");
    vvd(d.sd, x_sd + 0.07, 1e-9, F_NAME, "Sd");
    vvd(d.qr, x_sd - x_qr, 1e-9, F_NAME, "qR");

    flange(0.011, -0.07);           /* Sh 11 mm: no flank point 2 mm below the tip past Sd */
    viv(ws_wheel_dims(X, F, NP, W, &d), WS_OK, F_NAME, "status, low flange");
    viv(d.fail, WS_DIMS_NOQR, F_NAME, "low flange: no qR");
    vvd(d.sd, crossing(0.011, 0.010 + d.h0) + 0.07, 1e-9, F_NAME, "low flange: Sd");
    viv(isnan(d.qr) != 0, 1, F_NAME, "low flange: qR is NaN");

    flange(0.005, -0.07);
    ws_wheel_dims(X, F, NP, W, &d);
    viv(d.fail, WS_DIMS_NOFLANGE, F_NAME, "5 mm bump: no flange");

    flange(a, 0.001);               /* all of the profile at positive lateral */
    ws_wheel_dims(X, F, NP, W, &d);
    viv(d.fail, WS_DIMS_NOTAPING, F_NAME, "no taping line");

    flange(a, -0.07);
    X[10] = X[9];
    viv(ws_wheel_dims(X, F, NP, W, &d), WS_EPARAM, F_NAME, "repeated lateral");
    flange(a, -0.07);
    F[3] = NAN;
    viv(ws_wheel_dims(X, F, NP, W, &d), WS_ENONFINITE, F_NAME, "NaN height");

    return t_summary("t_dims");
}
