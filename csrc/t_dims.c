/*
 * t_dims.c - standalone validation of ws_dims.c (EN 15313 Sh, Sd, qR).
 *
 * The reference is a closed form: a Gaussian flange f(x) = A exp(-((x - c)/w)^2)
 * has its tip at x = c, height A, and crosses a level L on its tread side at
 * x = c + w sqrt(ln(A / L)); the natural spline through 0.1 mm samples of it
 * follows the curve to ~1e-9 m.  Plus the refusals: no taping line, no flange,
 * a flange too low for qR.
 */
#include <stdio.h>
#include <math.h>
#include "ws_dims.h"
#include "ws_status.h"

static int verbose = 0, nfail = 0, ncheck = 0;

static void vvd(double val, double valok, double dval, const char *test)
{
    ncheck++;
    if (!(fabs(val - valok) <= dval)) {
        nfail++;
        printf("ws_wheel_dims failed: %s want %.17g got %.17g (|diff| %.3g > %.3g)\n", test,
               valok, val, fabs(val - valok), dval);
    } else if (verbose) {
        printf("ws_wheel_dims passed: %s want %.17g got %.17g\n", test, valok, val);
    }
}

static void viv(int ival, int ivalok, const char *test)
{
    ncheck++;
    if (ival != ivalok) {
        nfail++;
        printf("ws_wheel_dims failed: %s want %d got %d\n", test, ivalok, ival);
    } else if (verbose) {
        printf("ws_wheel_dims passed: %s want %d\n", test, ivalok);
    }
}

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
    viv(ws_wheel_dims(X, F, NP, W, &d), WS_OK, "status");
    viv(d.fail, WS_DIMS_ALL, "all three measured");
    x_sd = crossing(a, f0 + 0.010);
    x_qr = crossing(a, a - 0.002);
    vvd(d.h0, f0, 1e-12, "height at the taping line");
    vvd(d.tip_lateral, -0.055, 1e-7, "flange tip lateral");
    vvd(d.sh, a - f0, 1e-9, "Sh");
    vvd(d.sd, x_sd + 0.07, 1e-9, "Sd");
    vvd(d.qr, x_sd - x_qr, 1e-9, "qR");

    flange(0.011, -0.07);           /* Sh 11 mm: no flank point 2 mm below the tip past Sd */
    viv(ws_wheel_dims(X, F, NP, W, &d), WS_OK, "status, low flange");
    viv(d.fail, WS_DIMS_NOQR, "low flange: no qR");
    vvd(d.sd, crossing(0.011, 0.010 + d.h0) + 0.07, 1e-9, "low flange: Sd");
    if (!isnan(d.qr)) { nfail++; printf("ws_wheel_dims failed: qR not NaN\n"); }

    flange(0.005, -0.07);
    ws_wheel_dims(X, F, NP, W, &d);
    viv(d.fail, WS_DIMS_NOFLANGE, "5 mm bump: no flange");

    flange(a, 0.001);               /* all of the profile at positive lateral */
    ws_wheel_dims(X, F, NP, W, &d);
    viv(d.fail, WS_DIMS_NOTAPING, "no taping line");

    flange(a, -0.07);
    X[10] = X[9];
    viv(ws_wheel_dims(X, F, NP, W, &d), WS_EPARAM, "repeated lateral");
    flange(a, -0.07);
    F[3] = NAN;
    viv(ws_wheel_dims(X, F, NP, W, &d), WS_ENONFINITE, "NaN height");

    if (nfail) {
        printf("t_dims validation failed: %d of %d checks\n", nfail, ncheck);
        return 1;
    }
    printf("t_dims validation successful (%d checks)\n", ncheck);
    return 0;
}
