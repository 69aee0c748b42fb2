/*
 * ws_profile.h - contact geometry of a wheelset with arbitrary wheel and rail
 * profiles (S1002 on 60E1, measured and worn pairs), at zero yaw.
 *
 * Frames: the track frame has Y lateral (+ towards the left rail) and Z up;
 * the wheelset's body frame has the axle along Yb.  Each wheel is a surface
 * of revolution given by its radius rho(Yb) against the axial coordinate;
 * each rail is prismatic along the track, given by its surface height Z(Y)
 * in the track frame (already placed: gauge, inclination).  Index 0 is the
 * left wheel and rail, index 1 the right.  The bicone of wheelset.h is the
 * case rho = R - h |Yb| on circular rails.
 *
 * At zero yaw the lower boundary of the wheel's projection along the track
 * is the generator curve (Yb, -rho(Yb)) itself, so contact is a question in
 * the track's cross-section: with the centre at (y, zc) and roll theta (the
 * rotation about the track axis; the paper's "pitch"), the wheel's point Yb
 * sits at
 *     Y = y + Yb cos(theta) + rho sin(theta),  Z = zc + Yb sin(theta) - rho cos(theta),
 * and the wheel touches the rail where the vertical gap Z - Z_rail(Y) has its
 * global minimum, zero.  At a minimum the two curves share their tangent,
 * so this is the rigid contact of the two profiles, not an approximation.
 */
#ifndef WS_PROFILE_H
#define WS_PROFILE_H

#include "ws_spline.h"
#include "ws_status.h"

typedef struct {
    ws_spline wheel[2];   /* rho(Yb): wheel radius against the axial coordinate [m]  */
    ws_spline rail[2];    /* Z(Y): rail surface height in the track frame        [m]  */
    double scan;          /* spacing of the global search along each wheel       [m]  */
    int stride[2];        /* the search visits every stride-th knot of each wheel    */
} ws_pgeom;

/* ------------------------------------------------------------ the scan
 * The global search for the contact of one wheel, shared by the zero-yaw
 * contact (here) and the yawed one (ws_yaw.c): the wheel's gap function
 * differs (the generator curve itself, or the envelope of the projected
 * circles), the search does not.
 */

/* Two minima of a gap closer than this along the wheel are one point [m] */
#define WS_SAME_POINT 1e-9

/* The minima one scan finds */
typedef struct {
    double Yb, g;     /* lowest minimum: axial coordinate [m], gap [m]                */
    double aux;       /* the caller's value with it (the circle angle delta with yaw;
                         0 if the caller keeps none)                                  */
    double Yb2, g2;   /* next-lowest distinct minimum (g2 = +inf, Yb2 NaN if none)    */
    int edge;         /* 1: the lowest lies at the end of the data                    */
} ws_minima;

/* The gap of one wheel as the scan sees it */
typedef struct {
    /* the discrete gap at wheel knot j, in the scan's order: WS_OK with *g
       (and *aux, the caller's value kept with a candidate); nonzero where the
       knot is not above the rail (*aux then not used) */
    int (*knot)(void *ctx, int j, double *g, double *aux);
    /* the local minimum bracketed by knots lo < j < hi, from knot j's
       discrete one in *Yb, *g, *aux: WS_OK with them refined; nonzero (no
       bracket, no convergence) and the scan keeps the discrete values */
    int (*refine)(void *ctx, int lo, int j, int hi, double *Yb, double *g, double *aux);
    void *ctx;
} ws_scan_ops;

/*
 * ws_scan_minima - the lowest and next-lowest local minima of a wheel's gap
 * over the whole wheel.
 * Given:    w, the wheel's spline (its knots are visited); j0 <= j1, the
 *           first and the last knot visited (0 and n - 1: all of them; the
 *           knots outside must not be above the rail); stride >= 1 (every
 *           stride-th knot from j0, then j1);
 *           stop_past: 1 stops after two knots off the rail once the wheel
 *           has been above it (the wheel has left the rail for good: the
 *           rail's Y increases along the wheel), 0 visits every knot; ops
 * Returned: m
 * Status:   0; WS_ENOCONTACT if no knot is above the rail or no discrete
 *           minimum exists
 * Notes:    The discrete minima of the visited knots are candidates (the
 *           lowest 64 kept); a discrete minimum lies above its true one by
 *           at most g'' (spacing/2)^2 / 2, a few micrometres for rail-head
 *           curvatures, so only candidates within 2e-5 m of the lowest are
 *           refined (ops->refine), and a candidate at the end of the data is
 *           kept as it is and flagged (edge).  ops->knot is called in the
 *           order of the sweep, so it may carry state from knot to knot.
 */
int ws_scan_minima(const ws_spline *w, int j0, int j1, int stride, int stop_past,
                   const ws_scan_ops *ops, ws_minima *m);

/*
 * ws_scan_verdict - the minimum followed on a wheel, at Yb with gap G,
 * against a global scan of that wheel at the same pose (m).
 * Returned: 1: the scan's lowest (m->Yb, m->aux) is lower by more than
 *           1e-12 m elsewhere: the contact is there (m unchanged); 0: the
 *           followed minimum is the contact, and m says so (m->Yb = Yb,
 *           m->g = G, m->Yb2 and m->g2 the next-lowest other point); also
 *           0, with *edge_hit = 1, where the scan's lowest lies at the end
 *           of the data (no smooth minimum there: the followed one stays,
 *           the scan's becomes the second point)
 */
int ws_scan_verdict(ws_minima *m, double Yb, double G, int *edge_hit);

/* One wheel's part of the roll iteration (ws_roll_solve): with the roll at
   theta, the gap G of the minimum followed on wheel k (0 left, 1 right) and
   its derivative dG = dG/dtheta.  Returns WS_OK or a status that ends the
   iteration. */
typedef int (*ws_roll_side_fn)(void *ctx, int k, double theta, double *G, double *dG);

/*
 * ws_roll_solve - the roll at which the minima followed on both wheels have
 * equal gaps, G_0(theta) = G_1(theta) (the centre's height is then the one
 * at which both touch).
 * Given:    side, ctx; bracket > 0, the rolls admitted, (-bracket, bracket)
 *           [rad]; *theta, the start [rad]
 * Returned: *theta [rad] (also where side fails: the roll it failed at); the
 *           last call of side for each wheel is at the returned roll
 * Status:   0; WS_ECONVERGE after 100 iterations; side's status
 * Notes:    safeguarded Newton on F = G_0 - G_1, which increases with the
 *           roll (the left wheel rises); to |F| <= 2e-16 (the gaps are
 *           about 0.5 m: a few ulps) or a step below 1e-16 rad.
 */
int ws_roll_solve(ws_roll_side_fn side, void *ctx, double bracket, double *theta);

/* The contact of both wheels at lateral displacement y, zero yaw */
typedef struct {
    double y;                  /* lateral displacement of the centre               [m]   */
    double roll;               /* theta, rotation about the track axis, left up +  [rad] */
    double zc;                 /* height of the centre in the track frame          [m]   */
    double wheel_axial[2];     /* Yb of each contact point                         [m]   */
    double rail_lateral[2];    /* Y of each contact point                          [m]   */
    double rail_height[2];     /* Z of each contact point                          [m]   */
    double rolling_radius[2];  /* rho at the contact                               [m]   */
    double contact_angle[2];   /* tilt of the normal from the vertical, positive
                                  where the rail rises towards the field side     [rad] */
    double gap2[2];            /* vertical gap at the next-lowest local minimum
                                  (a second contact point); +inf if none           [m]   */
    double wheel_axial2[2];    /* Yb of that second point (NaN if none)            [m]   */
    int edge[2];               /* 1 where the contact lies at the end of a profile's data */
} ws_pcontact2d;

/*
 * ws_pgeom_init - the profile pair from points.
 * Given:    for k = 0..3 (left wheel, right wheel, left rail, right rail):
 *           x[k], f[k], n[k] points (x strictly increasing), work[k] with
 *           WS_SPLINE_WORK(n[k]) doubles that become the spline storage;
 *           scan > 0
 * Returned: pg
 * Status:   0; WS_EPARAM / WS_ENONFINITE from ws_spline_init
 */
int ws_pgeom_init(ws_pgeom *pg, const double *const x[4], const double *const f[4],
                  const int n[4], double *const work[4], double scan);

/*
 * ws_pcontact2d_solve - contact of both wheels at lateral displacement y.
 * Given:    pg; y [m]; theta_guess [rad] (0 is always fine; a neighbour's
 *           roll saves iterations)
 * Returned: c
 * Status:   0; WS_WEDGE if a contact lies at the end of a profile's data;
 *           WS_ENOCONTACT if a wheel is nowhere above its rail;
 *           WS_ECONVERGE if the roll iteration fails; WS_ENONFINITE for y.
 */
int ws_pcontact2d_solve(const ws_pgeom *pg, double y, double theta_guess, ws_pcontact2d *c);

/*
 * ws_pcontact2d_table - contacts at n lateral displacements, and the jumps.
 * Given:    pg; y[n] (any order; increasing order is fastest); jump_ytol, the
 *           resolution in y to which a jump of a contact point is located [m];
 *           maxjumps, the room in the jump arrays
 * Returned: c[n], status[n] (per point, as ws_pcontact2d_solve);
 *           jump_y[*njumps]: y of each jump; jump_side: 0 left, 1 right wheel;
 *           jump_from/jump_to: Yb of the contact just before / after the jump
 *           (in increasing y); *njumps (may exceed maxjumps: then only the
 *           first maxjumps are stored)
 * Status:   0 (statuses per point in status[]); WS_EPARAM
 *
 * A jump is a discontinuity of the contact point on a wheel as y varies:
 * the global minimum of the gap passes from one local minimum to another.
 * Between neighbouring y a jump is suspected when the contact moves by more
 * than it can move continuously, or lands where the other local minimum
 * was; bisection then locates it to jump_ytol, and confirms it: a jump keeps
 * its size as the interval shrinks, a steep continuous motion does not.
 */
int ws_pcontact2d_table(const ws_pgeom *pg, const double *y, int n, ws_pcontact2d *c,
                        int *status, double jump_ytol, int maxjumps, double *jump_y,
                        int *jump_side, double *jump_from, double *jump_to, int *njumps);

/*
 * ws_en15302_wavelength - wavelength of the EN 15302 nonlinear wheelset
 * equation  y'' + delta_r(y) / (2 e0 r0) = 0  (x along the track), for the
 * solution whose lateral amplitude (half its peak-to-peak) is yhat.
 * Given:    yt[n], dr[n]: delta_r against y, increasing y; a jump of delta_r
 *           is given as two consecutive equal yt (the left and the right
 *           limit); each smooth piece must hold >= 4 points; e0r0 = e0 r0
 *           [m^2]; yhat [m]; work: WS_SPLINE_WORK(n) doubles
 * Returned: lambda [m]; y1, y2: the turning points [m]
 * Status:   0; WS_EPARAM (also: more than WS_EN_MAXPIECE smooth pieces);
 *           WS_ENOORBIT if the table does not reach the turning points or
 *           delta_r does not restore (no closed orbit)
 */
#define WS_EN_MAXPIECE 512   /* smooth pieces of a delta_r table (jumps + 1) */

int ws_en15302_wavelength(const double *yt, const double *dr, int n, double e0r0,
                          double yhat, double *work, double *lambda, double *y1,
                          double *y2);

#endif
