/* ws_profile.c - zero-yaw contact of arbitrary wheel and rail profiles, and
   the EN 15302 wavelength (see ws_profile.h). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "ws_profile.h"
#include "ws_roots.h"

#define WS_PI 3.14159265358979323846

int ws_pgeom_init(ws_pgeom *pg, const double *const x[4], const double *const f[4],
                  const int n[4], double *const work[4], double scan)
{
    int k, st;
    if (!(scan > 0.0) || !isfinite(scan)) return WS_EPARAM;
    for (k = 0; k < 4; k++) {
        ws_spline *s = k < 2 ? &pg->wheel[k] : &pg->rail[k - 2];
        st = ws_spline_init(s, x[k], f[k], n[k], work[k]);
        if (st) return st;
    }
    pg->scan = scan;
    for (k = 0; k < 2; k++) {
        const ws_spline *w = &pg->wheel[k];
        double mean = (w->x[w->n - 1] - w->x[0]) / (w->n - 1);
        int m = (int)floor(scan / mean + 0.5);
        pg->stride[k] = m < 1 ? 1 : m;
    }
    return WS_OK;
}

/* ------------------------------------------------------------ one wheel */

/* The vertical gap of wheel point Yb above the rail, with the centre at
   height 0, and its first two derivatives along Yb.  Returns WS_EDOMAIN where
   the point is not above the rail's data. */
typedef struct {
    const ws_spline *w, *r;
    double y, ct, st;
    int hw, hr;
} side;

static int gap_at(side *S, double Yb, double *g, double *dg, double *d2g, double *Y)
{
    double rho, drho, d2rho, zr, dzr, d2zr, Yw, dY;
    if (ws_spline_eval(S->w, Yb, &S->hw, &rho, &drho, &d2rho)) return WS_EDOMAIN;
    Yw = S->y + Yb * S->ct + rho * S->st;
    if (ws_spline_eval(S->r, Yw, &S->hr, &zr, &dzr, &d2zr)) return WS_EDOMAIN;
    *g = Yb * S->st - rho * S->ct - zr;
    if (Y) *Y = Yw;
    dY = S->ct + drho * S->st;
    if (dg) *dg = S->st - drho * S->ct - dzr * dY;
    if (d2g) *d2g = -d2rho * S->ct - d2zr * dY * dY - dzr * d2rho * S->st;
    return WS_OK;
}

/* Refine a local minimum of the gap bracketed by a < b with g'(a) < 0 < g'(b):
   safeguarded Newton on g'. */
static int refine_min(side *S, double a, double b, double x0, double *xm, double *gm)
{
    double x = x0, g, dg, d2g;
    int it;
    for (it = 0; it < 60; it++) {
        double xn;
        if (gap_at(S, x, &g, &dg, &d2g, NULL)) return WS_EDOMAIN;
        if (dg < 0) a = x; else b = x;
        xn = (d2g > 0) ? x - dg / d2g : 0.5 * (a + b);
        if (!(xn > a && xn < b)) xn = 0.5 * (a + b);
        if (fabs(xn - x) <= 1e-13 || b - a <= 4e-16 * (1.0 + fabs(x))) {
            x = xn;
            break;
        }
        x = xn;
    }
    if (gap_at(S, x, &g, NULL, NULL, NULL)) return WS_EDOMAIN;
    *xm = x;
    *gm = g;
    return WS_OK;
}

#define GAP_TIE 1e-12

/* ------------------------------------------------------------ the scan */

#define SCAN_MARGIN 2e-5
#define MAXCAND 64

int ws_scan_minima(const ws_spline *w, int j0, int j1, int stride, int stop_past,
                   const ws_scan_ops *ops, ws_minima *m)
{
    int j, jp1 = -1, jp2 = -1, nc = 0, c, found = 0;
    double gp1 = HUGE_VAL, gp2 = HUGE_VAL, best = HUGE_VAL, ap1 = 0.0;
    int cj[MAXCAND], clo[MAXCAND], chi[MAXCAND];
    double cg[MAXCAND], ca[MAXCAND];
    m->g = m->g2 = HUGE_VAL;
    m->Yb = m->Yb2 = NAN;
    m->aux = 0.0;
    m->edge = 0;
    j = j0;
    for (;;) {
        double g = HUGE_VAL, a = 0.0;
        int jj = j;               /* -1: the sentinel after the last knot */
        if (jj >= 0) {
            if (ops->knot(ops->ctx, jj, &g, &a) == WS_OK) found = 1;
            else g = HUGE_VAL;
        }
        if (jp1 >= 0 && gp1 < HUGE_VAL && gp1 <= gp2 && gp1 < g) {
            /* a discrete minimum at the previous sample */
            int slot = nc;
            if (nc == MAXCAND) {      /* keep the lowest MAXCAND */
                int worst = 0;
                for (c = 1; c < nc; c++) if (cg[c] > cg[worst]) worst = c;
                slot = cg[worst] > gp1 ? worst : -1;
            } else {
                nc++;
            }
            if (slot >= 0) {
                cj[slot] = jp1;
                cg[slot] = gp1;
                ca[slot] = ap1;
                clo[slot] = gp2 < HUGE_VAL ? jp2 : -1;
                chi[slot] = g < HUGE_VAL ? jj : -1;
                if (gp1 < best) best = gp1;
            }
        }
        gp2 = gp1; jp2 = jp1;
        gp1 = g; jp1 = jj; ap1 = a;
        if (jj < 0) break;
        if (stop_past && g == HUGE_VAL && found && jp2 >= 0 && gp2 == HUGE_VAL) break;
        if (j >= j1) j = -1;
        else { j += stride; if (j > j1) j = j1; }
    }
    if (!found || nc == 0) return WS_ENOCONTACT;
    for (c = 0; c < nc; c++) {
        double xm = w->x[cj[c]], gm = cg[c], am = ca[c];
        int at_edge = clo[c] < 0 || chi[c] < 0;
        if (!at_edge && cg[c] <= best + SCAN_MARGIN &&
            ops->refine(ops->ctx, clo[c], cj[c], chi[c], &xm, &gm, &am) != WS_OK) {
            /* no bracket or no convergence: the discrete minimum stands */
            xm = w->x[cj[c]];
            gm = cg[c];
            am = ca[c];
        }
        if (gm < m->g) {
            if (m->g < HUGE_VAL && fabs(m->Yb - xm) > WS_SAME_POINT) {
                m->g2 = m->g;
                m->Yb2 = m->Yb;
            }
            m->g = gm; m->Yb = xm; m->aux = am; m->edge = at_edge;
        } else if (gm < m->g2 && fabs(m->Yb - xm) > WS_SAME_POINT) {
            m->g2 = gm; m->Yb2 = xm;
        }
    }
    return WS_OK;
}

int ws_scan_verdict(ws_minima *m, double Yb, double G, int *edge_hit)
{
    /* gaps that differ by under GAP_TIE are a tie (two-point contact): a
       switch for less would chase rounding in flat, fold-like gaps */
    if (m->g < G - GAP_TIE && fabs(m->Yb - Yb) > WS_SAME_POINT) {
        if (m->edge) {
            /* the wheel is lowest over the end of a profile's data: the
               contact lies beyond what the data describe (no smooth minimum
               to iterate on); report the followed one, flagged */
            *edge_hit = 1;
            m->g2 = m->g;
            m->Yb2 = m->Yb;
            m->g = G;
            m->Yb = Yb;
            return 0;
        }
        return 1;
    }
    if (fabs(m->Yb - Yb) <= WS_SAME_POINT) {
        /* the scan refined the same minimum: keep the followed value */
        m->Yb = Yb;
        m->g = G;
    } else {
        /* the scan's lowest is another point no lower than the followed
           one: the followed one is the contact, that one the second point */
        if (!(m->g2 < m->g) || fabs(m->Yb2 - Yb) <= WS_SAME_POINT) {
            m->g2 = m->g;
            m->Yb2 = m->Yb;
        }
        m->g = G;
        m->Yb = Yb;
    }
    return 0;
}

/* The zero-yaw gap for ws_scan_minima: at the knot itself the radius is a
   stored value, and the rail is evaluated along a monotone sweep */
static int knot_gap(void *ctx, int j, double *g, double *aux)
{
    side *S = (side *)ctx;
    double Yb = S->w->x[j], rho = S->w->f[j], zr;
    double Y = S->y + Yb * S->ct + rho * S->st;
    (void)aux;
    if (ws_spline_fast(S->r, Y, &zr)) return WS_EDOMAIN;
    *g = Yb * S->st - rho * S->ct - zr;
    return WS_OK;
}

static int knot_refine(void *ctx, int lo, int j, int hi, double *Yb, double *g, double *aux)
{
    side *S = (side *)ctx;
    const ws_spline *w = S->w;
    double dlo, dhi, gg;
    (void)j;
    (void)aux;
    if (gap_at(S, w->x[lo], &gg, &dlo, NULL, NULL) != WS_OK ||
        gap_at(S, w->x[hi], &gg, &dhi, NULL, NULL) != WS_OK || !(dlo < 0 && dhi > 0))
        return WS_ECONVERGE;
    return refine_min(S, w->x[lo], w->x[hi], *Yb, Yb, g);
}

/* The lowest and next-lowest local minima of one wheel's gap at zero yaw
   (ws_scan_minima), the scan starting a sample before the first wheel knot
   that can be above the rail. */
static int scan_side(side *S, int stride, ws_minima *m)
{
    const ws_spline *w = S->w, *r = S->r;
    double Ylo = r->x[0];
    int lo = 0, hi = w->n - 1, j0;
    ws_scan_ops ops;
    /* Y = y + Yb cos + rho sin increases along the wheel */
    while (hi - lo > 1) {
        int mid = (lo + hi) / 2;
        if (S->y + w->x[mid] * S->ct + w->f[mid] * S->st < Ylo) lo = mid; else hi = mid;
    }
    j0 = lo - lo % stride - stride;
    if (j0 < 0) j0 = 0;
    ops.knot = knot_gap;
    ops.refine = knot_refine;
    ops.ctx = S;
    return ws_scan_minima(w, j0, w->n - 1, stride, 1, &ops, m);
}

/* The branch followed by the roll iteration is lost: its local minimum
   vanished (a fold of the gap function, where the contact must jump) */
#define BRANCH_LOST 1000

/* The gap at the local minimum that continues from Yb0, and its derivative
   with respect to the roll (envelope theorem: the partial derivative at the
   minimiser).  The bracket widens as needed, since near a fold a minimum
   moves fast with the roll. */
static int track_side(side *S, double Yb0, double scan, double *Yb, double *G, double *dG)
{
    double g = 0, x = Yb0, rho, zr, dzr, Y, width, dg, d2g;
    const ws_spline *w = S->w;
    int st, ok = 0, it;
    /* fast path: plain Newton on g' from the last position, which the roll
       iteration has moved only slightly; it must stay close and converge */
    for (it = 0; it < 6; it++) {
        double step;
        if (gap_at(S, x, &g, &dg, &d2g, NULL) || !(d2g > 0)) break;
        step = -dg / d2g;
        if (fabs(x + step - Yb0) > scan / 16.0) break;
        x += step;
        if (fabs(step) <= 1e-13) {
            ok = gap_at(S, x, &g, NULL, NULL, NULL) == WS_OK;
            break;
        }
    }
    /* otherwise from a narrow bracket: close minima of flat gaps must not
       capture the iteration from the one it follows */
    for (width = scan / 16.0; width <= 16.0 * scan && !ok; width *= 2.0) {
        double lo = Yb0 - width, hi = Yb0 + width, glo, dlo, ghi, dhi;
        if (lo < w->x[0]) lo = w->x[0];
        if (hi > w->x[w->n - 1]) hi = w->x[w->n - 1];
        if (gap_at(S, lo, &glo, &dlo, NULL, NULL) == WS_OK &&
            gap_at(S, hi, &ghi, &dhi, NULL, NULL) == WS_OK && dlo < 0 && dhi > 0) {
            st = refine_min(S, lo, hi, Yb0, &x, &g);
            if (st) return st;
            ok = 1;
        }
    }
    if (!ok) return BRANCH_LOST;
    if (ws_spline_eval(S->w, x, &S->hw, &rho, NULL, NULL)) return WS_EDOMAIN;
    Y = S->y + x * S->ct + rho * S->st;
    if (ws_spline_eval(S->r, Y, &S->hr, &zr, &dzr, NULL)) return WS_EDOMAIN;
    *Yb = x;
    *G = g;
    *dG = (Y - S->y) - dzr * (rho * S->ct - x * S->st);
    return WS_OK;
}

static void side_setup(side *S, const ws_pgeom *pg, int k, double y, double theta)
{
    S->w = &pg->wheel[k];
    S->r = &pg->rail[k];
    S->y = y;
    S->ct = cos(theta);
    S->st = sin(theta);
}

int ws_roll_solve(ws_roll_side_fn side, void *ctx, double bracket, double *theta)
{
    double th = *theta, lo = -bracket, hi = bracket, F, dF, G[2], dG[2];
    int it, k, st;
    for (it = 0; it < 100; it++) {
        double thn;
        for (k = 0; k < 2; k++) {
            st = side(ctx, k, th, &G[k], &dG[k]);
            if (st) { *theta = th; return st; }
        }
        F = G[0] - G[1];
        dF = dG[0] - dG[1];
        if (F < 0) lo = th; else hi = th;   /* F increases with the roll */
        if (fabs(F) <= 2e-16) break;   /* the gaps are ~0.5 m: a few ulps */
        thn = (dF > 0) ? th - F / dF : 0.5 * (lo + hi);
        if (!(thn > lo && thn < hi)) thn = 0.5 * (lo + hi);
        if (fabs(thn - th) <= 1e-16 || hi - lo <= 1e-16) { th = thn; break; }
        th = thn;
    }
    if (it == 100) return WS_ECONVERGE;
    /* final evaluation at the converged roll */
    for (k = 0; k < 2; k++) {
        st = side(ctx, k, th, &G[k], &dG[k]);
        if (st) return st;
    }
    *theta = th;
    return WS_OK;
}

/* The zero-yaw roll iteration's wheels: the minimum followed from Yb[k] */
typedef struct {
    const ws_pgeom *pg;
    double y, *Yb, *G;
    side S[2];
} rside;

static int roll_side(void *ctx, int k, double theta, double *G, double *dG)
{
    rside *R = (rside *)ctx;
    int st;
    side_setup(&R->S[k], R->pg, k, R->y, theta);
    st = track_side(&R->S[k], R->Yb[k], R->pg->scan, &R->Yb[k], &R->G[k], dG);
    if (st == WS_OK) *G = R->G[k];
    return st;
}

/* Solve G_L(theta) = G_R(theta) on the branches starting at Yb[0..1]. */
static int roll_iterate(const ws_pgeom *pg, double y, double *theta, double Yb[2], double G[2])
{
    rside R;
    R.pg = pg;
    R.y = y;
    R.Yb = Yb;
    R.G = G;
    R.S[0].hw = R.S[0].hr = R.S[1].hw = R.S[1].hr = 0;
    /* rolls beyond 50 mrad put a wheelset off its rails: the bracket */
    return ws_roll_solve(roll_side, &R, 0.05, theta);
}

static int fill_contact(const ws_pgeom *pg, double y, double th, const double Yb[2],
                        const double G[2], const ws_minima m[2], ws_pcontact2d *c)
{
    int k;
    double ct = cos(th), st = sin(th);
    c->y = y;
    c->roll = th;
    c->zc = -0.5 * (G[0] + G[1]);
    for (k = 0; k < 2; k++) {
        int hw = 0, hr = 0;
        double rho, drho, zr, dzr;
        if (ws_spline_eval(&pg->wheel[k], Yb[k], &hw, &rho, &drho, NULL)) return WS_EDOMAIN;
        c->wheel_axial[k] = Yb[k];
        c->rolling_radius[k] = rho;
        c->rail_lateral[k] = y + Yb[k] * ct + rho * st;
        if (ws_spline_eval(&pg->rail[k], c->rail_lateral[k], &hr, &zr, &dzr, NULL)) return WS_EDOMAIN;
        c->rail_height[k] = zr;
        /* the field side is +Y for the left rail and -Y for the right one */
        c->contact_angle[k] = atan(k == 0 ? dzr : -dzr);
        c->gap2[k] = m[k].g2 < HUGE_VAL ? m[k].g2 - m[k].g : HUGE_VAL;
        c->wheel_axial2[k] = m[k].g2 < HUGE_VAL ? m[k].Yb2 : NAN;
        c->edge[k] = m[k].edge;
    }
    return WS_OK;
}

/* The fallback: the roll at which the two global minima of the gap are
   equal, by Brent's method on F(theta) = G_L(theta) - G_R(theta) with a
   global scan per evaluation.  F is continuous and increasing (a minimum of
   increasing functions minus a minimum of decreasing ones), so this always
   converges; it costs some twenty scans where the branch iteration needs
   one, and serves where the branch iteration cycles: noisy measured
   profiles whose gap has many near-equal minima. */
typedef struct { const ws_pgeom *pg; double y; ws_minima m[2]; } gctx;

static int global_F(double th, void *ctx, double *F)
{
    gctx *c = (gctx *)ctx;
    side S[2];
    int k, st;
    memset(S, 0, sizeof S);
    for (k = 0; k < 2; k++) {
        side_setup(&S[k], c->pg, k, c->y, th);
        st = scan_side(&S[k], c->pg->stride[k], &c->m[k]);
        if (st) return st;
    }
    *F = c->m[0].g - c->m[1].g;
    return WS_OK;
}

static int solve_global(const ws_pgeom *pg, double y, double th0, double *th, double Yb[2],
                        double G[2], ws_minima m[2])
{
    gctx c;
    double a = th0 - 1e-3, b = th0 + 1e-3, fa, fb, root;
    int st, it;
    c.pg = pg;
    c.y = y;
    st = global_F(a, &c, &fa);
    if (st) return st;
    st = global_F(b, &c, &fb);
    if (st) return st;
    for (it = 0; it < 40 && fa * fb > 0; it++) {
        /* widen towards the sign change (F increases with the roll), within
           rolls a wheelset on its rails can have */
        double w = 2.0 * (b - a);
        if (fa > 0) { b = a; fb = fa; a -= w; }
        else { a = b; fa = fb; b += w; }
        if (a < -0.05 || b > 0.05) return WS_ECONVERGE;
        st = fa > 0 ? global_F(a, &c, &fa) : global_F(b, &c, &fb);
        if (st) return WS_ECONVERGE;
    }
    if (fa * fb > 0) return WS_ECONVERGE;
    st = ws_brent(global_F, &c, a, b, fa, fb, 1e-15, 200, &root);
    if (st) return st;
    st = global_F(root, &c, &fa);
    if (st) return st;
    *th = root;
    for (st = 0; st < 2; st++) {
        m[st] = c.m[st];
        Yb[st] = c.m[st].Yb;
        G[st] = c.m[st].g;
    }
    return WS_OK;
}

/* The solve, from a neighbour's contact (near) when there is one: its
   branches seed the roll iteration, which saves a global scan. */
static int solve_from(const ws_pgeom *pg, double y, double th, const ws_pcontact2d *near,
                      ws_pcontact2d *c)
{
    double Yb[2], G[2], th0;
    ws_minima m[2];
    side S[2];
    int k, st, outer, edge_hit[2] = {0, 0};
    if (!isfinite(y)) return WS_ENONFINITE;
    memset(S, 0, sizeof S);
    if (near) th = near->roll;
    th0 = th;
    if (near) {
        Yb[0] = near->wheel_axial[0];
        Yb[1] = near->wheel_axial[1];
    } else {
        for (k = 0; k < 2; k++) {
            side_setup(&S[k], pg, k, y, th);
            st = scan_side(&S[k], pg->stride[k], &m[k]);
            if (st) return st;
            Yb[k] = m[k].Yb;
        }
    }
    /* Branches are tracked through the roll iteration and then checked by a
       global scan at the solution; a lower minimum elsewhere means the
       contact is on another branch: iterate again from it.  A switch on one
       wheel alone moves the roll monotonically, but switches on both wheels
       can alternate (noisy measured profiles have many near-equal minima):
       after 8 rounds, or if the iteration leaves the rails, the global
       solution by bracketing (solve_global) decides. */
    for (outer = 0; outer < 8; outer++) {
        int same = 1;
        st = roll_iterate(pg, y, &th, Yb, G);
        if (st == BRANCH_LOST || st == WS_ECONVERGE) {
            /* restart from the global minima at the current roll */
            for (k = 0; k < 2 && !st; k++) {
                side_setup(&S[k], pg, k, y, th);
                st = scan_side(&S[k], pg->stride[k], &m[k]);
                Yb[k] = m[k].Yb;
            }
            if (st) break;
            continue;
        }
        if (st) break;
        for (k = 0; k < 2; k++) {
            side_setup(&S[k], pg, k, y, th);
            st = scan_side(&S[k], pg->stride[k], &m[k]);
            if (st) break;
            if (ws_scan_verdict(&m[k], Yb[k], G[k], &edge_hit[k])) {
                Yb[k] = m[k].Yb;
                same = 0;
            }
        }
        if (st || same) break;
    }
    if (outer == 8 || st) {
        /* the branch iteration cycled or ran off the rails: the global
           solution from the starting roll */
        st = solve_global(pg, y, th0, &th, Yb, G, m);
        if (st) return st;
        edge_hit[0] = m[0].edge;
        edge_hit[1] = m[1].edge;
    }
    st = fill_contact(pg, y, th, Yb, G, m, c);
    if (st) return st;
    for (k = 0; k < 2; k++) if (edge_hit[k]) c->edge[k] = 1;
    return (c->edge[0] || c->edge[1]) ? WS_WEDGE : WS_OK;
}

int ws_pcontact2d_solve(const ws_pgeom *pg, double y, double theta_guess, ws_pcontact2d *c)
{
    /* a scan at the guessed roll seeds the branches */
    return solve_from(pg, y, isfinite(theta_guess) ? theta_guess : 0.0, NULL, c);
}

/* ------------------------------------------------------------ the table */

static int solve_near(const ws_pgeom *pg, double y, const ws_pcontact2d *near, ws_pcontact2d *c)
{
    return solve_from(pg, y, near ? near->roll : 0.0, near, c);
}

/* Continuous motion of a contact point along the wheel is bounded by the
   ratio of the curvatures; a change larger than this over a step in y, or
   one that lands on the other local minimum, makes the step suspect. */
static int suspect(const ws_pcontact2d *a, const ws_pcontact2d *b, int k)
{
    double dY = fabs(b->wheel_axial[k] - a->wheel_axial[k]);
    double dy = fabs(b->y - a->y);
    if (dY > 1e-4 + 20.0 * dy) return 1;
    if (isfinite(a->wheel_axial2[k]) &&
        fabs(b->wheel_axial[k] - a->wheel_axial2[k]) < fabs(b->wheel_axial[k] - a->wheel_axial[k]))
        return 1;
    return 0;
}

static int locate_jump(const ws_pgeom *pg, ws_pcontact2d a, ws_pcontact2d b, int k,
                       double ytol, double *yj, double *from, double *to, int *is_jump)
{
    ws_pcontact2d m;
    int it, st;
    *is_jump = 0;
    for (it = 0; it < 200 && fabs(b.y - a.y) > ytol; it++) {
        double ym = 0.5 * (a.y + b.y);
        st = solve_near(pg, ym, &a, &m);
        if (st < 0) return st;
        /* keep the half that still holds the larger share of the motion */
        if (fabs(m.wheel_axial[k] - a.wheel_axial[k]) >= fabs(b.wheel_axial[k] - m.wheel_axial[k]))
            b = m;
        else
            a = m;
    }
    /* a jump keeps its size as the interval shrinks; a continuous motion
       shrinks with it, to about ytol times a bounded slope */
    if (fabs(b.wheel_axial[k] - a.wheel_axial[k]) > 1e-6 + 1e3 * fabs(b.y - a.y)) {
        *is_jump = 1;
        *yj = 0.5 * (a.y + b.y);
        *from = a.wheel_axial[k];
        *to = b.wheel_axial[k];
    }
    return WS_OK;
}

int ws_pcontact2d_table(const ws_pgeom *pg, const double *y, int n, ws_pcontact2d *c,
                        int *status, double jump_ytol, int maxjumps, double *jump_y,
                        int *jump_side, double *jump_from, double *jump_to, int *njumps)
{
    int i, k, prev = -1;
    *njumps = 0;
    if (n < 0 || !(jump_ytol > 0.0) || maxjumps < 0) return WS_EPARAM;
    for (i = 0; i < n; i++) {
        const ws_pcontact2d *near = (prev >= 0 && fabs(y[i] - y[prev]) < 1e-3) ? &c[prev] : NULL;
        status[i] = solve_near(pg, y[i], near, &c[i]);
        if (status[i] < 0) continue;
        if (prev >= 0 && y[i] > y[prev]) {
            for (k = 0; k < 2; k++) {
                if (suspect(&c[prev], &c[i], k)) {
                    double yj = 0, from = 0, to = 0;
                    int is_jump, st = locate_jump(pg, c[prev], c[i], k, jump_ytol, &yj, &from,
                                                  &to, &is_jump);
                    if (st == WS_OK && is_jump) {
                        if (*njumps < maxjumps) {
                            jump_y[*njumps] = yj;
                            jump_side[*njumps] = k;
                            jump_from[*njumps] = from;
                            jump_to[*njumps] = to;
                        }
                        (*njumps)++;
                    }
                }
            }
        }
        prev = i;
    }
    return WS_OK;
}

/* ------------------------------------------------------------ EN 15302 */

/* U(y) = integral of delta_r from the first table point, piecewise over the
   smooth pieces of the table (the integral of each cubic spline is exact). */
typedef struct {
    int npiece;
    int start[WS_EN_MAXPIECE], len[WS_EN_MAXPIECE];
    ws_spline s[WS_EN_MAXPIECE];
    double U0[WS_EN_MAXPIECE];          /* U at the start of each piece */
    const double *yt;
    int n;
} dr_table;

static double spline_int(const ws_spline *s, int i, double t)
{
    /* integral of the spline from knot i to t, t in [x_i, x_{i+1}] */
    double h = s->x[i + 1] - s->x[i], B = (t - s->x[i]) / h, A1 = 1.0 - B;
    double Ia = -A1 * A1 * A1 * A1 / 4.0 + A1 * A1 / 2.0 - 0.25;
    double Ib = B * B * B * B / 4.0 - B * B / 2.0;
    return h * (s->f[i] * (B - B * B / 2.0) + s->f[i + 1] * B * B / 2.0 +
                h * h / 6.0 * (s->m[i] * Ia + s->m[i + 1] * Ib));
}

/* locate y: piece p and knot interval i */
static int dr_locate(const dr_table *T, double y, int *p, int *i)
{
    int q, lo, hi;
    const ws_spline *s;
    for (q = 0; q < T->npiece; q++) {
        s = &T->s[q];
        if (y <= s->x[s->n - 1] || q == T->npiece - 1) break;
    }
    s = &T->s[q];
    if (!(y >= s->x[0] && y <= s->x[s->n - 1])) return WS_ENOORBIT;
    lo = 0;
    hi = s->n - 1;
    while (hi - lo > 1) {
        int mid = (lo + hi) / 2;
        if (s->x[mid] <= y) lo = mid; else hi = mid;
    }
    *p = q;
    *i = lo;
    return WS_OK;
}

static int dr_eval(const dr_table *T, double y, double *dr, double *U)
{
    int p, lo, st = dr_locate(T, y, &p, &lo);
    const ws_spline *s;
    if (st) return st;
    s = &T->s[p];
    if (dr) { int hint = lo; ws_spline_eval(s, y, &hint, dr, NULL, NULL); }
    if (U) {
        /* cumulative integrals at the knots are kept in the spline's scratch */
        *U = T->U0[p] + s->aux[lo] + spline_int(s, lo, y);
    }
    return WS_OK;
}

/* U(yend) - U(y) without the cancellation of two large potentials when y is
   near yend: within one knot interval, the two integrals from its knot. */
static int dr_dU(const dr_table *T, double y, double yend, double *d)
{
    int p, i, pe, ie, st;
    double U, Ue;
    st = dr_locate(T, y, &p, &i);
    if (st) return st;
    st = dr_locate(T, yend, &pe, &ie);
    if (st) return st;
    if (p == pe && abs(ie - i) <= 8) {
        /* a few knot intervals apart: sum the small pieces themselves */
        const ws_spline *s = &T->s[p];
        double sum = 0.0, sign = 1.0, a = y, b = yend;
        int ia = i, ib = ie, j;
        if (ia > ib || (ia == ib && a > b)) {
            double t = a; a = b; b = t;
            j = ia; ia = ib; ib = j;
            sign = -1.0;
        }
        if (ia == ib) {
            sum = spline_int(s, ia, b) - spline_int(s, ia, a);
        } else {
            sum = spline_int(s, ia, s->x[ia + 1]) - spline_int(s, ia, a);
            for (j = ia + 1; j < ib; j++) sum += spline_int(s, j, s->x[j + 1]);
            sum += spline_int(s, ib, b);
        }
        *d = sign * sum;
        return WS_OK;
    }
    st = dr_eval(T, y, NULL, &U);
    if (st) return st;
    st = dr_eval(T, yend, NULL, &Ue);
    if (st) return st;
    *d = Ue - U;
    return WS_OK;
}

/* delta_r and its slope at y */
static int dr_slope(const dr_table *T, double y, double g[2])
{
    int p, i, st = dr_locate(T, y, &p, &i);
    if (st) return st;
    return ws_spline_eval(&T->s[p], y, &i, &g[0], &g[1], NULL);
}

typedef struct { const dr_table *T; double target; } uctx;

static int u_minus(double y, void *ctx, double *fy)
{
    uctx *c = (uctx *)ctx;
    double U;
    int st = dr_eval(c->T, y, NULL, &U);
    if (st) return st;
    *fy = U - c->target;
    return WS_OK;
}

static int dr_only(double y, void *ctx, double *fy)
{
    return dr_eval((const dr_table *)ctx, y, fy, NULL);
}

/* the ends of the table */
static double t_lo(const dr_table *T) { return T->s[0].x[0]; }
static double t_hi(const dr_table *T)
{
    const ws_spline *s = &T->s[T->npiece - 1];
    return s->x[s->n - 1];
}

/* turning point on the other side of the equilibrium for a given one: the
   bracket starts at the mirror image and widens up to the table's end */
static int other_turning(const dr_table *T, double yeq, double y2, double *y1)
{
    uctx c;
    double U2, a, b, fa, fb, step, end = y2 > yeq ? t_lo(T) : t_hi(T);
    int st = dr_eval(T, y2, NULL, &U2), it;
    if (st) return st;
    c.T = T;
    c.target = U2;
    b = yeq;
    st = u_minus(b, &c, &fb);
    if (st) return st;
    step = fabs(y2 - yeq);
    a = y2 > yeq ? yeq - step : yeq + step;
    for (it = 0; it < 60; it++) {
        if ((y2 > yeq && a < end) || (y2 < yeq && a > end)) a = end;
        if (u_minus(a, &c, &fa)) return WS_ENOORBIT;
        if (fa * fb <= 0) break;
        if (a == end) return WS_ENOORBIT;   /* the table does not reach it */
        a = y2 > yeq ? a - 0.25 * step : a + 0.25 * step;
    }
    if (it == 60) return WS_ENOORBIT;
    return ws_brent(u_minus, &c, a, b, fa, fb, 0.0, 200, y1);
}

typedef struct { const dr_table *T; double yeq, yhat; } actx;

static int amp_residual(double y2, void *ctx, double *f)
{
    actx *c = (actx *)ctx;
    double y1;
    int st = other_turning(c->T, c->yeq, y2, &y1);
    if (st) return st;
    *f = 0.5 * (y2 - y1) - c->yhat;
    return WS_OK;
}

/* Gauss-Legendre nodes and weights on [-1, 1] (Newton on P_n) */
static void gauss_legendre(int n, double *x, double *w)
{
    int i, j, it;
    for (i = 0; i < (n + 1) / 2; i++) {
        double z = cos(WS_PI * (i + 0.75) / (n + 0.5)), p0, p1, dp = 1;
        for (it = 0; it < 100; it++) {
            double z1 = z;
            p0 = 1.0; p1 = 0.0;
            for (j = 0; j < n; j++) {
                double p2 = p1;
                p1 = p0;
                p0 = ((2.0 * j + 1.0) * z * p1 - j * p2) / (j + 1.0);
            }
            dp = n * (z * p0 - p1) / (z * z - 1.0);
            z = z1 - p0 / dp;
            if (fabs(z - z1) < 1e-16) break;
        }
        x[i] = -z; x[n - 1 - i] = z;
        w[i] = w[n - 1 - i] = 2.0 / ((1.0 - z * z) * dp * dp);
    }
}

#define GL_N 16
#define MAX_SEG 4096

typedef struct {
    const dr_table *T;
    double ym, A, U2, e0r0, dU21;   /* dU21 = U(y2) - U(y1), ~0 by construction */
    double g1[2], g2[2];            /* delta_r and its slope at the turning points */
    double x1[GL_N], w1[GL_N], x2[2 * GL_N], w2[2 * GL_N];
} lam_ctx;

/* integral over [a, b] of A cos u / sqrt(2 (U2 - U(ym + A sin u)) / (2 e0 r0))
   with n Gauss-Legendre nodes */
static int gl_seg(const lam_ctx *L, double a, double b, int n, const double *x,
                  const double *w, double *I)
{
    double s = 0.0;
    int j, st;
    for (j = 0; j < n; j++) {
        double u = 0.5 * (a + b) + 0.5 * (b - a) * x[j], dU, den, y, yend, hs;
        /* y = ym + A sin u, written from the nearer turning point so that
           the distance to it, A (1 - |sin u|), keeps its digits */
        if (u >= 0) {
            hs = sin(0.5 * (0.5 * WS_PI - u));
            yend = L->ym + L->A;
            y = yend - 2.0 * L->A * hs * hs;
        } else {
            hs = sin(0.5 * (0.5 * WS_PI + u));
            yend = L->ym - L->A;
            y = yend + 2.0 * L->A * hs * hs;
        }
        if (hs * hs < 1e-9) {
            /* within 2e-9 A of a turning point the potential difference is
               its Taylor expansion, |dr| d + dr' d^2 / 2 with d = 2 A hs^2,
               and hs cancels against cos u = 2 hs cos(theta/2): no 0/0 */
            const double *ge = u >= 0 ? L->g2 : L->g1;
            double d = 2.0 * L->A * hs * hs, c2 = sqrt(1.0 - hs * hs);
            double k = u >= 0 ? ge[0] - 0.5 * ge[1] * d : -ge[0] - 0.5 * ge[1] * d;
            den = k * 2.0 * L->A / L->e0r0;
            if (!(den > 0)) return WS_ENOORBIT;
            s += w[j] * L->A * 2.0 * c2 / sqrt(den);
            continue;
        }
        st = dr_dU(L->T, y, yend, &dU);
        if (st) return st;
        /* the turning points have equal potential: U(y2) - U(y) either way */
        if (u < 0) dU += L->dU21;
        den = dU / L->e0r0;
        if (!(den > 0)) return WS_ENOORBIT;
        s += w[j] * L->A * cos(u) / sqrt(den);
    }
    *I = 0.5 * (b - a) * s;
    return WS_OK;
}

/* Half the wavelength: the integral from one turning point to the other,
   split at the jumps of delta_r (kinks of the potential) and subdivided
   adaptively until n and 2n nodes agree on every piece. */
static int half_lambda(const dr_table *T, double y1, double y2, const double *brk, int nbrk,
                       double e0r0, double *Lout)
{
    lam_ctx L;
    double cuts[WS_EN_MAXPIECE + 2], stack_a[64], stack_b[64], total = 0.0, tol = 1e-10;
    int nc = 0, i, st, nseg = 0;
    L.T = T;
    L.ym = 0.5 * (y1 + y2);
    L.A = 0.5 * (y2 - y1);
    L.e0r0 = e0r0;
    st = dr_eval(T, y2, NULL, &L.U2);
    if (st) return st;
    st = dr_dU(T, y1, y2, &L.dU21);
    if (st) return st;
    st = dr_slope(T, y1, L.g1);
    if (st) return st;
    st = dr_slope(T, y2, L.g2);
    if (st) return st;
    gauss_legendre(GL_N, L.x1, L.w1);
    gauss_legendre(2 * GL_N, L.x2, L.w2);
    cuts[nc++] = -WS_PI / 2;
    for (i = 0; i < nbrk && nc < WS_EN_MAXPIECE; i++)
        if (brk[i] > y1 && brk[i] < y2) cuts[nc++] = asin((brk[i] - L.ym) / L.A);
    cuts[nc++] = WS_PI / 2;
    /* a first estimate fixes the absolute tolerance: the integrand divides
       by the root of a potential difference, so near the turning points the
       table's own rounding sets a floor that a relative test would chase */
    {
        double est = 0.0, I;
        for (i = 0; i + 1 < nc; i++) {
            st = gl_seg(&L, cuts[i], cuts[i + 1], 2 * GL_N, L.x2, L.w2, &I);
            if (st) return st;
            est += I;
        }
        tol *= fabs(est);
    }
    for (i = 0; i + 1 < nc; i++) {
        int top = 0;
        stack_a[top] = cuts[i];
        stack_b[top] = cuts[i + 1];
        top++;
        while (top > 0) {
            double a, b, I1, I2;
            top--;
            a = stack_a[top];
            b = stack_b[top];
            st = gl_seg(&L, a, b, GL_N, L.x1, L.w1, &I1);
            if (st) return st;
            st = gl_seg(&L, a, b, 2 * GL_N, L.x2, L.w2, &I2);
            if (st) return st;
            if (++nseg > MAX_SEG) return WS_ECONVERGE;
            if (fabs(I2 - I1) <= tol * (b - a) / WS_PI || b - a < 1e-6) {
                total += I2;
            } else if (top + 2 <= 64) {
                double m = 0.5 * (a + b);
                stack_a[top] = m; stack_b[top] = b; top++;
                stack_a[top] = a; stack_b[top] = m; top++;
            } else {
                return WS_ECONVERGE;
            }
        }
    }
    *Lout = total;
    return WS_OK;
}

int ws_en15302_wavelength(const double *yt, const double *dr, int n, double e0r0,
                          double yhat, double *work, double *lambda, double *y1, double *y2)
{
    dr_table T;
    double brk[WS_EN_MAXPIECE], yeq, fa, fb, a, b, L1;
    int i, p, st, nbrk = 0;
    if (n < 4 || !(e0r0 > 0) || !(yhat > 0) || !isfinite(yhat)) return WS_EPARAM;
    /* split the table into its smooth pieces at repeated y */
    T.npiece = 0;
    T.yt = yt;
    T.n = n;
    p = 0;
    for (i = 1; i <= n; i++) {
        if (i == n || yt[i] == yt[i - 1]) {
            if (T.npiece >= WS_EN_MAXPIECE || i - p < 4) return WS_EPARAM;
            T.start[T.npiece] = p;
            T.len[T.npiece] = i - p;
            st = ws_spline_init(&T.s[T.npiece], yt + p, dr + p, i - p, work + WS_SPLINE_WORK(p));
            if (st) return st;
            T.npiece++;
            if (i < n) { if (nbrk < WS_EN_MAXPIECE) brk[nbrk++] = yt[i]; }
            p = i;
        } else if (yt[i] < yt[i - 1]) {
            return WS_EPARAM;
        }
    }
    for (p = 0; p < T.npiece; p++) {
        ws_spline *s = &T.s[p];
        double *cum = s->aux;    /* the spline's scratch */
        cum[0] = 0.0;
        for (i = 1; i < s->n; i++) cum[i] = cum[i - 1] + spline_int(s, i - 1, s->x[i]);
        /* U is continuous across a jump of delta_r */
        T.U0[p] = p == 0 ? 0.0 : T.U0[p - 1] + T.s[p - 1].aux[T.s[p - 1].n - 1];
    }
    /* equilibrium: delta_r = 0 nearest to y = 0, by a sign change */
    a = b = 0.0;
    if (dr_only(0.0, &T, &fa)) return WS_ENOORBIT;
    if (fa == 0.0) {
        yeq = 0.0;
    } else {
        double step = 1e-5;
        int it;
        for (it = 0; it < 80; it++) {
            b = (fa > 0) ? -step : step;
            if (dr_only(b, &T, &fb)) return WS_ENOORBIT;
            if (fa * fb <= 0) break;
            step *= 1.5;
        }
        if (it == 80) return WS_ENOORBIT;
        st = ws_brent(dr_only, &T, a, b, fa, fb, 0.0, 200, &yeq);
        if (st) return st;
    }
    {
        /* delta_r must restore on both sides: it increases through yeq */
        double dl, dh;
        if (dr_only(yeq - 0.1 * yhat, &T, &dl) || dr_only(yeq + 0.1 * yhat, &T, &dh))
            return WS_ENOORBIT;
        if (!(dh > 0 && dl < 0)) return WS_ENOORBIT;
    }
    {
        /* the upper turning point y2 such that (y2 - y1)/2 = yhat: bracket
           from just above the equilibrium to a point whose half-swing
           exceeds yhat, widening towards the table's end */
        actx c;
        double lo = yeq + 1e-3 * yhat, hi = yeq + yhat, top = t_hi(&T);
        int it;
        c.T = &T; c.yeq = yeq; c.yhat = yhat;
        st = amp_residual(lo, &c, &fa);
        if (st) return st;
        for (it = 0; it < 60; it++) {
            if (hi > top) hi = top;
            st = amp_residual(hi, &c, &fb);
            if (st == WS_OK && fb >= 0) break;
            if (hi == top) return WS_ENOORBIT;
            hi = yeq + (hi - yeq) * 1.25;
        }
        if (it == 60) return WS_ENOORBIT;
        st = ws_brent(amp_residual, &c, lo, hi, fa, fb, 0.0, 200, y2);
        if (st) return st;
        st = other_turning(&T, yeq, *y2, y1);
        if (st) return st;
    }
    /* lambda = 2 * the integral over the half cycle */
    st = half_lambda(&T, *y1, *y2, brk, nbrk, e0r0, &L1);
    if (st) return st;
    *lambda = 2.0 * L1;
    return WS_OK;
}
