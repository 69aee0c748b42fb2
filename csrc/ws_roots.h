/* ws_roots.h - bracketing root finder shared by the orbit code and the
   integrator's event location (one implementation, used twice). */
#ifndef WS_ROOTS_H
#define WS_ROOTS_H

typedef int (*ws_scalar_fn)(double x, void *ctx, double *fx);

/*
 * ws_brent - Brent's method on [a, b] with f(a), f(b) of opposite sign
 * (or one of them zero).
 * Given:   f, ctx; a, b; fa = f(a), fb = f(b); xtol absolute tolerance on x
 *          (0 means "to machine precision"); maxit iteration limit
 * Returned: root
 * Status:  0 ok; WS_EPARAM if not bracketed; WS_ECONVERGE after maxit;
 *          any negative status that f returns.
 */
int ws_brent(ws_scalar_fn f, void *ctx, double a, double b, double fa, double fb,
             double xtol, int maxit, double *root);

#endif
