/*
 * ws_dims.h - EN 15313 flange dimensions of a wheel profile: flange height
 * Sh, flange thickness Sd and the flange slope dimension qR, in one pass.
 *
 * The profile is a wheel's (profiles.Wheel's frame): lateral x from the
 * taping line, positive towards the field side (the flange at negative x),
 * f the radius increase over the taping-line radius.  The dimensions are
 * measured on the natural cubic spline through the points (not the core's
 * not-a-knot ws_spline: the Python API has always measured on the natural
 * one, and results must not move):
 *
 *   h0       the spline at the taping line, x = 0
 *   tip      the spline's maximum on [x[0], 0]: the flange tip
 *   Sh       tip height - h0
 *   x_sd     first crossing of h0 + 10 mm on [tip, 0]: the flank point of Sd
 *   Sd       x_sd - x[0] (x[0] is the back face)
 *   x_qr     first crossing of tip height - 2 mm on [tip, x_sd]
 *   qR       x_sd - x_qr
 *
 * Storage is the caller's: WS_DIMS_WORK(n) doubles; the function touches
 * nothing else, so it is thread-safe and runs without the GIL.
 */
#ifndef WS_DIMS_H
#define WS_DIMS_H

#define WS_DIMS_WORK(n) (3 * (n))

/* which measurement stopped the pass (ws_dims.fail); the ones before it hold */
#define WS_DIMS_ALL        0   /* Sh, Sd and qR measured                              */
#define WS_DIMS_NOTAPING   1   /* lateral 0 is not inside the data: nothing measured   */
#define WS_DIMS_NOFLANGE   2   /* no rise above 10 mm at negative lateral: nothing     */
#define WS_DIMS_NOSD       3   /* the flank never reaches h0 + 10 mm: Sh only          */
#define WS_DIMS_NOQR       4   /* the flank never reaches tip - 2 mm: Sh and Sd only   */

typedef struct {
    int fail;          /* WS_DIMS_ALL or the first measurement that failed      */
    double h0;         /* spline height at the taping line                  [m] */
    double tip_lateral, tip_height;   /* flange tip                          [m] */
    double x_sd;       /* flank point 10 mm above the taping line           [m] */
    double x_qr;       /* flank point 2 mm below the flange tip             [m] */
    double sh, sd, qr; /* the dimensions (NaN when not measured)            [m] */
} ws_dims;

/*
 * ws_wheel_dims - Sh, Sd and qR of a wheel profile.
 * Given:    x, f (n points, x strictly increasing, all finite), n >= 3;
 *           work: WS_DIMS_WORK(n) doubles of scratch (caller-owned)
 * Returned: d (fail says which dimensions are valid)
 * Status:   WS_OK (check d->fail); WS_EPARAM (n < 3 or x not strictly
 *           increasing); WS_ENONFINITE (a NaN or infinity in the data)
 */
int ws_wheel_dims(const double *x, const double *f, int n, double *work, ws_dims *d);

#endif
