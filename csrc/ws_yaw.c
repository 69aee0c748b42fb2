/* ws_yaw.c - 3D contact with yaw for arbitrary profiles, no-slip rates and
   the kinematic motion (see ws_yaw.h). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "ws_yaw.h"

/* ------------------------------------------------------------ one wheel */

typedef struct {
    const ws_spline *w, *r;
    double y, cp, sp, ct, st;
    int hw, hr;
} yside;

/* The gap of wheel point (Yb, delta) above the rail with the centre at
   height 0, and its derivatives in delta (and, with rho', rho'', in Yb). */
typedef struct {
    double g, gd, gdd;       /* gap and d/d delta                         */
    double gY, gYY, gYd;     /* d/dYb (rho varying), and mixed            */
    double gT, gTY, gTd;     /* d/dtheta (the roll), and its d/dYb, d/ddelta */
    double pX, pY, pZ;       /* point relative to the centre, track frame */
    double dzr;              /* rail slope there                          */
} ypt;

static int eval_pt(yside *S, double Yb, double rho, double drho, double d2rho, double dl,
                   int needY, ypt *o)
{
    double sd = sin(dl), cd = cos(dl), zr, dzr, d2zr;
    double cp = S->cp, sp = S->sp, ct = S->ct, st = S->st;
    double a1 = sp * rho * sd + cp * Yb, a2 = -rho * cd;
    double pY = ct * a1 - st * a2, pZ = st * a1 + ct * a2;
    double b1 = sp * rho * cd, b2 = rho * sd;        /* d a / d delta        */
    double c1 = -sp * rho * sd, c2 = rho * cd;       /* d2 a / d delta2      */
    double Yd = ct * b1 - st * b2, Zd = st * b1 + ct * b2;
    double Ydd = ct * c1 - st * c2, Zdd = st * c1 + ct * c2;
    if (ws_spline_eval(S->r, S->y + pY, &S->hr, &zr, &dzr, &d2zr)) return WS_EDOMAIN;
    o->g = pZ - zr;
    o->gd = Zd - dzr * Yd;
    o->gdd = Zdd - d2zr * Yd * Yd - dzr * Ydd;
    o->pX = cp * rho * sd - sp * Yb;
    o->pY = pY;
    o->pZ = pZ;
    o->dzr = dzr;
    if (needY) {
        double e1 = sp * drho * sd + cp, e2 = -drho * cd;      /* d a / dYb   */
        double f1 = sp * d2rho * sd, f2 = -d2rho * cd;         /* d2 a / dYb2 */
        double m1 = sp * drho * cd, m2 = drho * sd;            /* mixed       */
        double YY = ct * e1 - st * e2, ZY = st * e1 + ct * e2;
        double YYY = ct * f1 - st * f2, ZYY = st * f1 + ct * f2;
        double YYd = ct * m1 - st * m2, ZYd = st * m1 + ct * m2;
        o->gY = ZY - dzr * YY;
        o->gYY = ZYY - d2zr * YY * YY - dzr * YYY;
        o->gYd = ZYd - d2zr * YY * Yd - dzr * YYd;
        /* the roll turns (pY, pZ) by d/dtheta = (-pZ, pY): g_theta =
           pY + zr' pZ, and its derivatives along the surface */
        o->gT = pY + dzr * pZ;
        o->gTY = YY + d2zr * YY * pZ + dzr * ZY;
        o->gTd = Yd + d2zr * Yd * pZ + dzr * Zd;
    }
    return WS_OK;
}

/* The lowest point of the circle Yb over the rail: Newton on d g / d delta
   from *dl.  The bottom of a circle is where the gap is convex in delta;
   a contact more than 1 rad round the circle is not a wheel on a rail. */
static int circle_min(yside *S, double Yb, double rho, double drho, double d2rho, double *dl,
                      int needY, ypt *o)
{
    double d = *dl;
    int it;
    for (it = 0; it < 40; it++) {
        double step;
        if (eval_pt(S, Yb, rho, drho, d2rho, d, 0, o)) return WS_EDOMAIN;
        step = o->gdd > 0.0 ? -o->gd / o->gdd : (o->gd > 0 ? -0.05 : 0.05);
        if (step > 0.2) step = 0.2;
        if (step < -0.2) step = -0.2;
        d += step;
        if (!(fabs(d) < 1.0)) return WS_ECONVERGE;
        /* Newton converges quadratically here: after a step below 1e-8
           the error is below 1e-16 rad */
        if (fabs(step) <= 1e-8) break;
    }
    if (it == 40) return WS_ECONVERGE;
    if (eval_pt(S, Yb, rho, drho, d2rho, d, needY, o)) return WS_EDOMAIN;
    *dl = d;
    return WS_OK;
}

/* The envelope's gap G(Yb) = min over delta, with G' and G'' (the
   envelope theorem: G' is the partial derivative at the minimiser). */
static int env_at(yside *S, double Yb, double *dl, double *G, double *dG, double *d2G, ypt *o)
{
    double rho, drho, d2rho;
    ypt t;
    if (o == NULL) o = &t;
    if (ws_spline_eval(S->w, Yb, &S->hw, &rho, &drho, &d2rho)) return WS_EDOMAIN;
    if (circle_min(S, Yb, rho, drho, d2rho, dl, 1, o)) return WS_EDOMAIN;
    *G = o->g;
    if (dG) *dG = o->gY;
    if (d2G) *d2G = o->gYY - o->gYd * o->gYd / o->gdd;
    return WS_OK;
}

/* A local minimum of G bracketed by a < b with G'(a) < 0 < G'(b):
   safeguarded Newton on G'. */
static int refine_min(yside *S, double a, double b, double x0, double *dl, double *xm,
                      double *gm)
{
    double x = x0, g, dg, d2g;
    int it;
    for (it = 0; it < 60; it++) {
        double xn;
        if (env_at(S, x, dl, &g, &dg, &d2g, NULL)) return WS_EDOMAIN;
        if (dg < 0) a = x; else b = x;
        xn = (d2g > 0) ? x - dg / d2g : 0.5 * (a + b);
        if (!(xn > a && xn < b)) xn = 0.5 * (a + b);
        if (fabs(xn - x) <= 1e-15 * (1.0 + fabs(x)) || b - a <= 4e-16 * (1.0 + fabs(x))) {
            x = xn;
            break;
        }
        x = xn;
    }
    if (env_at(S, x, dl, &g, NULL, NULL, NULL)) return WS_EDOMAIN;
    *xm = x;
    *gm = g;
    return WS_OK;
}

/* The envelope's gap for ws_scan_minima (the scan of ws_profile.c, with the
   circle angle delta as the value kept with each candidate) */
typedef struct {
    yside *S;
    int stride;
    int first;      /* no knot visited yet                      */
    double dl;      /* delta at the last knot above the rail    */
    const double *known;    /* a minimum known already (Yb, g, delta) or NULL */
} yscan;

static int yknot(void *ctx, int j, double *g, double *aux)
{
    yscan *Y = (yscan *)ctx;
    yside *S = Y->S;
    const ws_spline *w = S->w;
    double dlj = Y->dl;
    int st = WS_EDOMAIN;
    ypt o;
    /* one evaluation per knot: delta moves little from knot to knot, and
       the quadratic model's minimum is off by O(step^3), far below the
       scan's refinement margin; candidates are refined properly */
    /* the rail's interval, guessed from the previous knot's: the sweep
       moves several rail intervals per wheel knot visited */
    if (!Y->first && S->hr + 2 * Y->stride < S->r->n - 1) S->hr += Y->stride;
    Y->first = 0;
    if (eval_pt(S, w->x[j], w->f[j], 0.0, 0.0, dlj, 0, &o) == WS_OK) {
        double step = o.gdd > 0.0 ? -o.gd / o.gdd : HUGE_VAL;
        if (fabs(step) < 1e-3) {
            *g = o.g - 0.5 * o.gd * o.gd / o.gdd;
            dlj += step;
            Y->dl = dlj;
            st = WS_OK;
        } else {
            /* the quadratic model is only good near its minimum: Newton
               from the circle's bottom */
            dlj = 0.0;
            if (circle_min(S, w->x[j], w->f[j], 0.0, 0.0, &dlj, 0, &o) == WS_OK) {
                *g = o.g;
                Y->dl = dlj;
                st = WS_OK;
            }
        }
    } else {
        Y->dl = 0.0;    /* off the rail: restart from the bottom */
    }
    *aux = dlj;
    return st;
}

static int yrefine(void *ctx, int lo, int j, int hi, double *Yb, double *g, double *aux)
{
    const double *kn = ((yscan *)ctx)->known;
    yside *S = ((yscan *)ctx)->S;
    const ws_spline *w = S->w;
    double dlo, dhi, gg, d1 = *aux, d2 = *aux, d0 = *aux;
    int st;
    (void)j;
    if (kn && kn[0] > w->x[lo] && kn[0] < w->x[hi]) {
        /* the contact followed to this very pose and roll lies in the
           bracket: it is this minimum, converged already (the refinement
           would find it again, to rounding) */
        *Yb = kn[0];
        *g = kn[1];
        *aux = kn[2];
        return WS_OK;
    }
    if (env_at(S, w->x[lo], &d1, &gg, &dlo, NULL, NULL) != WS_OK ||
        env_at(S, w->x[hi], &d2, &gg, &dhi, NULL, NULL) != WS_OK || !(dlo < 0 && dhi > 0))
        return WS_ECONVERGE;
    if ((st = refine_min(S, w->x[lo], w->x[hi], *Yb, &d0, Yb, g))) return st;
    *aux = d0;
    return WS_OK;
}

/* The lowest and next-lowest minima of the envelope's gap over the whole
   wheel; m->aux is delta at the lowest.  Only the knots whose circles can
   reach over the rail's data are visited: a point of the circle at Yb lies
   at Y = y + cos(theta) cos(psi) Yb + rho (cos(theta) sin(psi) sin(delta) +
   sin(theta) cos(delta)), within rho (|sin psi| + |sin theta|) of
   y + cos(theta) cos(psi) Yb, with rho at most the largest knot value (the
   scan evaluates the knots); the knots further out than that on either
   side of the rail are off it, whatever delta.  (The knots visited keep
   the stride grid from the first knot, so the scan finds what a scan of
   every knot finds.)  known, if not NULL: (Yb, g, delta) of a minimum
   followed to this pose and roll, which the scan then takes as it is. */
static int scan_side(yside *S, int stride, const double *known, ws_minima *m)
{
    const ws_spline *w = S->w, *r = S->r;
    double c = S->ct * S->cp, rmax = 0.0, reach;
    int j0 = 0, j1 = w->n - 1, lo, hi;
    yscan Y;
    ws_scan_ops ops;
    for (lo = 0; lo < w->n; lo++) if (fabs(w->f[lo]) > rmax) rmax = fabs(w->f[lo]);
    reach = rmax * (fabs(S->sp) + fabs(S->st));
    if (c > 0.0 && isfinite(reach)) {
        /* the last knot surely left of the rail, the first surely right */
        lo = 0; hi = w->n - 1;
        if (S->y + c * w->x[0] + reach < r->x[0]) {
            while (hi - lo > 1) {
                int mid = (lo + hi) / 2;
                if (S->y + c * w->x[mid] + reach < r->x[0]) lo = mid; else hi = mid;
            }
            j0 = lo - lo % stride;
        }
        lo = 0; hi = w->n - 1;
        if (S->y + c * w->x[hi] - reach > r->x[r->n - 1]) {
            while (hi - lo > 1) {
                int mid = (lo + hi) / 2;
                if (S->y + c * w->x[mid] - reach > r->x[r->n - 1]) hi = mid; else lo = mid;
            }
            /* the first grid knot at or past it */
            j1 = hi + (stride - (hi - j0) % stride) % stride;
            if (j1 > w->n - 1) j1 = w->n - 1;
        }
    }
    Y.S = S;
    Y.stride = stride;
    Y.first = 1;
    Y.dl = 0.0;
    Y.known = known;
    ops.knot = yknot;
    ops.refine = yrefine;
    ops.ctx = &Y;
    return ws_scan_minima(w, j0, j1, stride, 0, &ops, m);
}

#define BRANCH_LOST 1000

/* The local minimum of G that continues from Yb0, and its roll derivative
   (the partial at the minimiser: the point turns about the centre). */
static int track_side(yside *S, double Yb0, double *dl, double scan, double *Yb, double *G,
                      double *dG)
{
    double g = 0, x = Yb0, width, d = *dl;
    const ws_spline *w = S->w;
    ypt o;
    int st, ok = 0, it;
    /* Newton on G' from the seed: a nearby pose's contact is within its
       quadratic convergence; the bracketed search is the fallback */
    for (it = 0; it < 12; it++) {
        double dG1, d2G1, step;
        if (env_at(S, x, &d, &g, &dG1, &d2G1, &o) || !(d2G1 > 0.0)) break;
        step = -dG1 / d2G1;
        x += step;
        if (!(fabs(x - Yb0) < scan) || x < w->x[0] || x > w->x[w->n - 1]) break;
        /* quadratic convergence: after a step below 1e-9 m the minimiser
           is exact to rounding, and G, flat there, to far below it; the
           last evaluation serves (its roll derivative is off by O(step),
           which only slows the roll iteration negligibly) */
        if (fabs(step) <= 1e-9) { ok = 2; break; }
    }
    if (ok && fabs(x - Yb0) > scan / 16.0) {
        /* far from the seed: make sure no maximum of G lies between them
           (Newton must not hop to a neighbouring minimum of a flat gap) */
        double dm = d, gm, dGm;
        if (env_at(S, 0.5 * (x + Yb0), &dm, &gm, &dGm, NULL, NULL) || dGm * (x - Yb0) > 0.0)
            ok = 0;
    }
    if (!ok) { x = Yb0; d = *dl; }
    for (width = scan / 16.0; width <= 16.0 * scan && !ok; width *= 2.0) {
        double lo = Yb0 - width, hi = Yb0 + width, glo, dlo, ghi, dhi, d1 = d, d2 = d;
        if (lo < w->x[0]) lo = w->x[0];
        if (hi > w->x[w->n - 1]) hi = w->x[w->n - 1];
        if (env_at(S, lo, &d1, &glo, &dlo, NULL, NULL) == WS_OK &&
            env_at(S, hi, &d2, &ghi, &dhi, NULL, NULL) == WS_OK && dlo < 0 && dhi > 0) {
            st = refine_min(S, lo, hi, Yb0, &d, &x, &g);
            if (st) return st;
            ok = 1;
        }
    }
    if (!ok) return BRANCH_LOST;
    if (ok != 2 && env_at(S, x, &d, &g, NULL, NULL, &o)) return WS_EDOMAIN;
    *Yb = x;
    *G = g;
    *dl = d;
    *dG = o.pY + o.dzr * o.pZ;
    return WS_OK;
}

static void side_setup(yside *S, const ws_pgeom *pg, int k, double y, double psi, double theta)
{
    S->w = &pg->wheel[k];
    S->r = &pg->rail[k];
    S->y = y;
    S->cp = cos(psi);
    S->sp = sin(psi);
    S->ct = cos(theta);
    S->st = sin(theta);
}

/* The yawed roll iteration's wheels: the minimum followed from Yb[k] */
typedef struct {
    const ws_pgeom *pg;
    double y, psi, *Yb, *dl, *G;
    yside S[2];
} rside;

static int roll_side(void *ctx, int k, double theta, double *G, double *dG)
{
    rside *R = (rside *)ctx;
    int st;
    side_setup(&R->S[k], R->pg, k, R->y, R->psi, theta);
    st = track_side(&R->S[k], R->Yb[k], &R->dl[k], R->pg->scan, &R->Yb[k], &R->G[k], dG);
    if (st == WS_OK) *G = R->G[k];
    return st;
}

/* Solve G_L(theta) = G_R(theta) on the branches starting at Yb[0..1] (by
   ws_profile.c's iteration) */
static int roll_iterate(const ws_pgeom *pg, double y, double psi, double *theta, double Yb[2],
                        double dl[2], double G[2], int hint[4])
{
    rside R;
    int k, st;
    memset(&R, 0, sizeof R);
    R.pg = pg;
    R.y = y;
    R.psi = psi;
    R.Yb = Yb;
    R.dl = dl;
    R.G = G;
    /* the spline intervals of the seed: nearby evaluations are O(1) */
    for (k = 0; k < 2; k++) { R.S[k].hw = hint[k]; R.S[k].hr = hint[2 + k]; }
    if ((st = ws_roll_solve(roll_side, &R, 0.5, theta))) return st;
    for (k = 0; k < 2; k++) { hint[k] = R.S[k].hw; hint[2 + k] = R.S[k].hr; }
    return WS_OK;
}

/*
 * The contact at (y, psi) continued from `from` by Newton's method on all
 * five unknowns at once: the roll theta and, on each wheel, the surface
 * point (Yb, delta) where the gap is stationary (dg/dYb = dg/ddelta = 0),
 * with equal gaps on both wheels.  These are the equations roll_iterate
 * solves by nested iterations (a roll iteration around a minimisation over
 * Yb around one over delta); solved together they converge quadratically
 * from a nearby pose in two or three steps of two point evaluations each,
 * where the nested iterations take some seventy.  It must stay on from's
 * branches, with track_side's guards: a step that leaves a convex minimum
 * (the Hessian of the gap in (Yb, delta) not positive definite), moves a
 * contact point by scan or more from its seed or turns the roll by more
 * than 10 mrad, and a contact point more than scan/16 from its seed with a
 * maximum of the envelope's gap between them (Newton hopped to a
 * neighbouring minimum of a flat gap), return BRANCH_LOST, and the caller
 * falls back on roll_iterate from the same seed.
 */
static int joint_track(const ws_pgeom *pg, double y, double psi, double *theta, double Yb[2],
                       double dl[2], double G[2], int hint[4])
{
    double th = *theta, x[2], d[2], lim = pg->scan;
    yside S[2];
    ypt o[2];
    int it, k;
    memset(S, 0, sizeof S);
    for (k = 0; k < 2; k++) {
        S[k].hw = hint[k];
        S[k].hr = hint[2 + k];
        x[k] = Yb[k];
        d[k] = dl[k];
    }
    for (it = 0; it < 8; it++) {
        double a[2][2], b[2][2], F, dF, dth, small = 1;
        for (k = 0; k < 2; k++) {
            double rho, drho, d2rho, det;
            const ypt *q = &o[k];
            side_setup(&S[k], pg, k, y, psi, th);
            if (ws_spline_eval(S[k].w, x[k], &S[k].hw, &rho, &drho, &d2rho) ||
                eval_pt(&S[k], x[k], rho, drho, d2rho, d[k], 1, &o[k]))
                return BRANCH_LOST;
            det = q->gYY * q->gdd - q->gYd * q->gYd;
            if (!(q->gdd > 0.0 && det > 0.0)) return BRANCH_LOST;
            /* (dYb, ddelta) = a + b dtheta solves the wheel's two
               stationarity equations linearised */
            a[k][0] = -(q->gdd * q->gY - q->gYd * q->gd) / det;
            a[k][1] = -(q->gYY * q->gd - q->gYd * q->gY) / det;
            b[k][0] = -(q->gdd * q->gTY - q->gYd * q->gTd) / det;
            b[k][1] = -(q->gYY * q->gTd - q->gYd * q->gTY) / det;
        }
        /* equal gaps, linearised in dtheta; G_L - G_R increases with the roll */
        F = o[0].g - o[1].g + o[0].gY * a[0][0] + o[0].gd * a[0][1] - o[1].gY * a[1][0] -
            o[1].gd * a[1][1];
        dF = o[0].gT - o[1].gT + o[0].gY * b[0][0] + o[0].gd * b[0][1] - o[1].gY * b[1][0] -
             o[1].gd * b[1][1];
        if (!(dF > 0.0)) return BRANCH_LOST;
        dth = -F / dF;
        th += dth;
        if (!(fabs(th - *theta) < 0.01)) return BRANCH_LOST;
        for (k = 0; k < 2; k++) {
            double dx = a[k][0] + b[k][0] * dth, dd = a[k][1] + b[k][1] * dth;
            x[k] += dx;
            d[k] += dd;
            if (!(fabs(x[k] - Yb[k]) < lim) || !(fabs(d[k]) < 1.0)) return BRANCH_LOST;
            /* the tolerances of roll_iterate's inner iterations: after
               such steps the quadratic convergence leaves errors far
               below rounding */
            if (!(fabs(dx) <= 1e-9 && fabs(dd) <= 1e-8)) small = 0;
        }
        if (small && fabs(dth) <= 1e-12) break;
    }
    if (it == 8) return BRANCH_LOST;
    for (k = 0; k < 2; k++) {
        double rho;
        ypt q;
        side_setup(&S[k], pg, k, y, psi, th);
        if (ws_spline_eval(S[k].w, x[k], &S[k].hw, &rho, NULL, NULL) ||
            eval_pt(&S[k], x[k], rho, 0.0, 0.0, d[k], 0, &q))
            return BRANCH_LOST;
        if (fabs(x[k] - Yb[k]) > lim / 16.0) {
            /* far from the seed: no maximum of G between them */
            double dm = d[k], gm, dGm;
            if (env_at(&S[k], 0.5 * (x[k] + Yb[k]), &dm, &gm, &dGm, NULL, NULL) ||
                dGm * (x[k] - Yb[k]) > 0.0)
                return BRANCH_LOST;
        }
        G[k] = q.g;
        Yb[k] = x[k];
        dl[k] = d[k];
        hint[k] = S[k].hw;
        hint[2 + k] = S[k].hr;
    }
    *theta = th;
    return WS_OK;
}

static int fill(const ws_pgeom *pg, double y, double psi, double th, const double Yb[2],
                const double dl[2], const double G[2], const int hint[4], ws_ycontact *c)
{
    int k;
    double ct = cos(th), cp = cos(psi), sp = sin(psi);
    /* horizontal normal of the vertical plane through the axle
       Rx(theta) Rz(psi) e2 = (-sin psi, cos theta cos psi, .) */
    double nx = ct * cp, ny = sp, nn = sqrt(nx * nx + ny * ny);
    c->y = y;
    c->psi = psi;
    c->roll = th;
    c->zc = -0.5 * (G[0] + G[1]);
    for (k = 0; k < 2; k++) {
        yside S;
        ypt o;
        double rho, drho, d2rho, s;
        S.hw = hint[k];
        S.hr = hint[2 + k];
        side_setup(&S, pg, k, y, psi, th);
        if (ws_spline_eval(S.w, Yb[k], &S.hw, &rho, &drho, &d2rho)) return WS_EDOMAIN;
        if (eval_pt(&S, Yb[k], rho, drho, d2rho, dl[k], 0, &o)) return WS_EDOMAIN;
        c->wheel_axial[k] = Yb[k];
        c->delta[k] = dl[k];
        c->p[k][0] = o.pX;
        c->p[k][1] = y + o.pY;
        c->p[k][2] = c->zc + o.pZ;
        s = sqrt(1.0 + o.dzr * o.dzr);
        c->normal[k][0] = 0.0;
        c->normal[k][1] = o.dzr / s;
        c->normal[k][2] = -1.0 / s;
        c->rolling_radius[k] = rho;
        c->contact_angle[k] = atan(k == 0 ? o.dzr : -o.dzr);
        c->shift[k] = (nx * o.pX + ny * o.pY) / nn;
        c->flange[k] = c->contact_angle[k] > 0.25 * 3.14159265358979323846;
        c->gap2[k] = NAN;
        c->wheel_axial2[k] = NAN;
        c->edge[k] = 0;
        c->hint[k] = S.hw;
        c->hint[2 + k] = S.hr;
    }
    return WS_OK;
}

static int check_pose(double y, double psi)
{
    if (!isfinite(y) || !isfinite(psi)) return WS_ENONFINITE;
    if (!(fabs(psi) < 0.2)) return WS_EDOMAIN;
    return WS_OK;
}

/* joint_track from the pose (y0, psi0) of the seed to (y, psi), by a
   continuation through intermediate poses where one step is too far (the
   contact points move faster than the step's guards admit): depth halvings
   of the path at most. */
static int joint_path(const ws_pgeom *pg, double y0, double psi0, double y, double psi,
                      int depth, double *theta, double Yb[2], double dl[2], double G[2],
                      int hint[4])
{
    double th = *theta, x[2] = {Yb[0], Yb[1]}, d[2] = {dl[0], dl[1]};
    int h[4], st;
    memcpy(h, hint, sizeof h);
    st = joint_track(pg, y, psi, &th, x, d, G, h);
    if (st == BRANCH_LOST && depth > 0) {
        double ym = 0.5 * (y0 + y), pm = 0.5 * (psi0 + psi);
        th = *theta;
        x[0] = Yb[0]; x[1] = Yb[1];
        d[0] = dl[0]; d[1] = dl[1];
        memcpy(h, hint, sizeof h);
        st = joint_path(pg, y0, psi0, ym, pm, depth - 1, &th, x, d, G, h);
        if (!st) st = joint_path(pg, ym, pm, y, psi, depth - 1, &th, x, d, G, h);
    }
    if (st) return st;
    *theta = th;
    Yb[0] = x[0]; Yb[1] = x[1];
    dl[0] = d[0]; dl[1] = d[1];
    memcpy(hint, h, sizeof h);
    return WS_OK;
}

/* ws_ycontact_track, or with nested the nested iterations alone */
static int track(const ws_pgeom *pg, double y, double psi, const ws_ycontact *from,
                 ws_ycontact *c, int nested)
{
    double Yb[2], dl[2], G[2], th;
    int hint[4], st = check_pose(y, psi);
    if (st) return st;
    th = from->roll;
    Yb[0] = from->wheel_axial[0]; Yb[1] = from->wheel_axial[1];
    dl[0] = from->delta[0]; dl[1] = from->delta[1];
    memcpy(hint, from->hint, sizeof hint);
    st = nested ? BRANCH_LOST
                : joint_path(pg, from->y, from->psi, y, psi, 2, &th, Yb, dl, G, hint);
    if (st) {
        /* the nested iterations from the same seed */
        th = from->roll;
        Yb[0] = from->wheel_axial[0]; Yb[1] = from->wheel_axial[1];
        dl[0] = from->delta[0]; dl[1] = from->delta[1];
        memcpy(hint, from->hint, sizeof hint);
        st = roll_iterate(pg, y, psi, &th, Yb, dl, G, hint);
    }
    if (st == BRANCH_LOST) return WS_ECONVERGE;
    if (st) return st;
    return fill(pg, y, psi, th, Yb, dl, G, hint, c);
}

int ws_ycontact_track(const ws_pgeom *pg, double y, double psi, const ws_ycontact *from,
                      ws_ycontact *c)
{
    return track(pg, y, psi, from, c, 0);
}

int ws_ycontact_solve(const ws_pgeom *pg, double y, double psi, const ws_ycontact *near,
                      ws_ycontact *c)
{
    double Yb[2], dl[2], G[2], th = 0.0;
    ws_minima m[2];
    yside S[2];
    int k, st, outer, edge_hit[2] = {0, 0}, hint[4] = {0, 0, 0, 0};
    if ((st = check_pose(y, psi))) return st;
    memset(S, 0, sizeof S);
    if (near) {
        th = near->roll;
        for (k = 0; k < 2; k++) { Yb[k] = near->wheel_axial[k]; dl[k] = near->delta[k]; }
    } else {
        for (k = 0; k < 2; k++) {
            side_setup(&S[k], pg, k, y, psi, th);
            if ((st = scan_side(&S[k], pg->stride[k], NULL, &m[k]))) return st;
            Yb[k] = m[k].Yb;
            dl[k] = m[k].aux;
        }
    }
    /* the branch logic of ws_profile.c's solve: iterate the roll on tracked
       branches, then check by a global scan that each is the lowest */
    for (outer = 0; outer < 20; outer++) {
        int same = 1;
        st = roll_iterate(pg, y, psi, &th, Yb, dl, G, hint);
        if (st == BRANCH_LOST || st == WS_ECONVERGE) {
            for (k = 0; k < 2; k++) {
                side_setup(&S[k], pg, k, y, psi, th);
                if ((st = scan_side(&S[k], pg->stride[k], NULL, &m[k]))) return st;
                Yb[k] = m[k].Yb;
                dl[k] = m[k].aux;
            }
            continue;
        }
        if (st) return st;
        for (k = 0; k < 2; k++) {
            double kn[3];
            kn[0] = Yb[k]; kn[1] = G[k]; kn[2] = dl[k];
            side_setup(&S[k], pg, k, y, psi, th);
            if ((st = scan_side(&S[k], pg->stride[k], kn, &m[k]))) return st;
            if (ws_scan_verdict(&m[k], Yb[k], G[k], &edge_hit[k])) {
                Yb[k] = m[k].Yb;
                dl[k] = m[k].aux;
                same = 0;
            }
        }
        if (same) break;
    }
    if (outer == 20) return WS_ECONVERGE;
    if ((st = fill(pg, y, psi, th, Yb, dl, G, hint, c))) return st;
    for (k = 0; k < 2; k++) {
        c->gap2[k] = m[k].g2 < HUGE_VAL ? m[k].g2 - m[k].g : HUGE_VAL;
        c->wheel_axial2[k] = m[k].g2 < HUGE_VAL ? m[k].Yb2 : NAN;
        c->edge[k] = m[k].edge || edge_hit[k];
    }
    return (c->edge[0] || c->edge[1]) ? WS_WEDGE : WS_OK;
}

static int scan_other(const ws_pgeom *pg, const ws_ycontact *c, double dg[2], double Yb2[2],
                      double dl2[2])
{
    int k, st;
    for (k = 0; k < 2; k++) {
        yside S;
        ws_minima m;
        double gc = -c->zc, kn[3];   /* the contact's own gap, centre at height 0 */
        kn[0] = c->wheel_axial[k]; kn[1] = gc; kn[2] = c->delta[k];
        memset(&S, 0, sizeof S);
        side_setup(&S, pg, k, c->y, c->psi, c->roll);
        if ((st = scan_side(&S, pg->stride[k], kn, &m))) return st;
        if (fabs(m.Yb - c->wheel_axial[k]) > WS_SAME_POINT) {
            dg[k] = m.g - gc;
            Yb2[k] = m.Yb;
            dl2[k] = m.aux;
        } else {
            dg[k] = m.g2 < HUGE_VAL ? m.g2 - gc : HUGE_VAL;
            Yb2[k] = m.g2 < HUGE_VAL ? m.Yb2 : NAN;
            dl2[k] = c->delta[k];
        }
    }
    return WS_OK;
}

int ws_ycontact_other(const ws_pgeom *pg, const ws_ycontact *c, double dg[2], double Yb2[2])
{
    double dl2[2];
    return scan_other(pg, c, dg, Yb2, dl2);
}

/* ------------------------------------------------------------ rates */

int ws_yrates(const ws_ycontact *c, double v, double r[5])
{
    double u[3], w[3], vc[3], om[3], lam, D, ct = cos(c->roll), st = sin(c->roll),
           cp = cos(c->psi), sp = sin(c->psi), phid;
    int i;
    if (!isfinite(v)) return WS_ENONFINITE;
    for (i = 0; i < 3; i++) u[i] = c->p[0][i] - c->p[1][i];
    w[0] = -c->p[0][0];
    w[1] = c->y - c->p[0][1];
    w[2] = c->zc - c->p[0][2];
    /* e1 . (u x w) */
    D = u[1] * w[2] - u[2] * w[1];
    if (!(fabs(D) > 1e-12 * (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]))) return WS_ESINGULAR;
    lam = v / D;
    for (i = 0; i < 3; i++) om[i] = lam * u[i];
    vc[0] = v;
    vc[1] = lam * (u[2] * w[0] - u[0] * w[2]);
    vc[2] = lam * (u[0] * w[1] - u[1] * w[0]);
    /* omega = theta' e1 + psi' (0, -st, ct) + phi' (-sp, ct cp, st cp) */
    phid = (om[1] * ct + om[2] * st) / cp;
    r[0] = om[2] * ct - om[1] * st;
    r[1] = om[0] + phid * sp;
    r[2] = phid;
    r[3] = vc[1];
    r[4] = vc[2];
    return WS_OK;
}

/* ------------------------------------------------------------ motion */

/* The integrator's context: the contact tracked along the motion seeds the
   next evaluation, so every right-hand side stays on one branch. */
typedef struct {
    const ws_pgeom *pg;
    int nested;             /* ws_ymotion_opts.nested                   */
    ws_ycontact cur;
    /* the event function scans globally only where the integration has
       not been before (each accepted step's end); inside a step (the root
       finder's iterates) it follows the other minimum found there */
    double s_scan;          /* largest s of a global scan               */
    double Yb2[2], dl2[2];  /* the other minimum of each wheel (NaN: none) */
    /* 1: every event evaluation scans globally.  A wheel can have several
       other minima; the one followed inside a step is the lowest at its
       start, and another may overtake it and reach the contact's gap
       first within the same step (S1002 on 1:20 near 6 mm).  The jump
       found on the followed one then comes too late: ym_run runs that
       piece again with global events, which find the first one. */
    int global_events;
    /* where the last jump was (s, wheel): there the branch just left has
       the contact's gap, and the wheel's event function starts at zero,
       which would hide another minimum reaching the contact right after
       (S1002 on 1:20 jumps twice within 4 cm): its start is set just
       above zero so that the next crossing is seen */
    double s_jump;
    int k_jump;
} ymctx;

/* The other minimum of wheel k at c's pose, followed from m->Yb2[k]. */
static int other_track(ymctx *m, const ws_ycontact *c, int k, double *dg)
{
    yside S;
    double Yb, G, dG, d = m->dl2[k];
    int st;
    memset(&S, 0, sizeof S);
    side_setup(&S, m->pg, k, c->y, c->psi, c->roll);
    st = track_side(&S, m->Yb2[k], &d, m->pg->scan, &Yb, &G, &dG);
    if (st) return st;
    m->Yb2[k] = Yb;
    m->dl2[k] = d;
    *dg = G + c->zc;
    return WS_OK;
}

static int ym_contact(ymctx *m, const double *x, ws_ycontact *c)
{
    int st = track(m->pg, x[0], x[1], &m->cur, c, m->nested);
    if (st < 0) return st;
    m->cur = *c;
    return WS_OK;
}

/* (dy/ds, dpsi/ds) on the tracked branch */
static int ym_rhs(double s, const double *x, double *f, void *ctx)
{
    ymctx *m = (ymctx *)ctx;
    ws_ycontact c;
    double r[5];
    int st;
    (void)s;
    if ((st = ym_contact(m, x, &c))) return st;
    if ((st = ws_yrates(&c, 1.0, r))) return st;
    f[0] = r[3];
    f[1] = r[0];
    return WS_OK;
}

/* how far below the contact's gap the other minimum may lie at a located
   jump: the root finder's tolerance on the gap, with room [m] */
#define YM_JUMP_GAP 1e-9
/* the other minimum's gap [m] at both ends of a step below which the step is
   probed for a jump inside it (ws_ode_problem.probe) */
#define YM_PROBE 1e-5

/* events 0, 1: the other minimum of wheel 0, 1 reaches the contact's gap
   (the jump); event 2: a contact angle reaches 45 degrees (the flange,
   where the single-point model ends); event 3: psi = 0 */
#define YM_EV_FLANGE 2
#define YM_EV_PSI 3
#define YM_FLANGE (0.25 * 3.14159265358979323846)
static int ym_events(double s, const double *x, double *g, void *ctx)
{
    ymctx *m = (ymctx *)ctx;
    ws_ycontact c;
    double dg[2], Yb2[2];
    int st, k;
    (void)s;
    if ((st = ym_contact(m, x, &c))) return st;
    if (s > m->s_scan || m->global_events) {
        if ((st = scan_other(m->pg, &c, dg, Yb2, m->dl2))) return st;
        m->s_scan = s;
        m->Yb2[0] = Yb2[0];
        m->Yb2[1] = Yb2[1];
    } else {
        for (k = 0; k < 2; k++) {
            dg[k] = HUGE_VAL;
            if (isfinite(m->Yb2[k]) && other_track(m, &c, k, &dg[k]) != WS_OK) {
                /* the other minimum vanished inside the step: scan */
                if ((st = scan_other(m->pg, &c, dg, Yb2, m->dl2))) return st;
                m->Yb2[0] = Yb2[0];
                m->Yb2[1] = Yb2[1];
                break;
            }
        }
        if (dg[0] < YM_PROBE || dg[1] < YM_PROBE) {
            /* near a jump another minimum than the one followed may be the
               lowest (an orbit turning just past a jump dips below the
               contact inside a step: ws_ode_problem.probe); the value is the
               global one, the followed minimum stays as it is */
            double dl[2];
            dl[0] = m->dl2[0]; dl[1] = m->dl2[1];
            if ((st = scan_other(m->pg, &c, dg, Yb2, dl))) return st;
        }
    }
    for (k = 0; k < 2; k++) g[k] = dg[k] < 1.0 ? dg[k] : 1.0;
    if (s == m->s_jump && g[m->k_jump] < YM_JUMP_GAP) g[m->k_jump] = YM_JUMP_GAP;
    g[YM_EV_FLANGE] = YM_FLANGE - fmax(c.contact_angle[0], c.contact_angle[1]);
    g[YM_EV_PSI] = x[1];
    return WS_OK;
}

static void ym_problem(ws_ode_problem *p, ymctx *m, const ws_ymotion_opts *o, int with_psi)
{
    memset(p, 0, sizeof *p);
    p->n = 2;
    p->rhs = ym_rhs;
    p->ctx = m;
    p->rtol[0] = p->rtol[1] = o->rtol;
    p->atol[0] = p->atol[1] = o->atol;
    p->max_step = 5.0;
    p->max_steps = o->max_steps;
    p->nevents = with_psi ? 4 : 3;
    p->events = ym_events;
    p->direction[0] = p->direction[1] = -1;
    p->terminal[0] = p->terminal[1] = 1;
    /* an orbit that turns just past a jump crosses its locus almost
       tangentially: the gap difference dips below zero between two step
       ends; steps that end with it this small are probed inside */
    p->probe[0] = p->probe[1] = YM_PROBE;
    p->direction[YM_EV_FLANGE] = -1;
    p->terminal[YM_EV_FLANGE] = 1;
    p->direction[YM_EV_PSI] = 0;
    p->terminal[YM_EV_PSI] = 1;
    p->shrink_on_rhs_error = 1;
}

static int check_opts(const ws_ymotion_opts *o)
{
    if (!(o->rtol > 0.0 && o->rtol < 1.0) || !(o->atol >= 0.0) || o->max_jumps < 0 ||
        o->max_steps <= 0)
        return WS_EPARAM;
    return WS_OK;
}

/* ym_switch's answer when the jump was located on the wrong other minimum */
#define YM_RELOCATE 1

/* At a located jump of wheel k at state x: continue on the other minimum.
   YM_RELOCATE where a global scan finds a minimum of either wheel already
   clearly below the contact's gap (the jump came too late: see
   ymctx.global_events). */
static int ym_switch(ymctx *m, const double *x, double s, int k, ws_yjump *jumps,
                     int cap_jumps, int *njumps)
{
    ws_ycontact c, seed;
    double dg[2], Yb2[2];
    int st;
    if ((st = ym_contact(m, x, &c))) return st;
    if ((st = ws_ycontact_other(m->pg, &c, dg, Yb2))) return st;
    if (!m->global_events && (dg[0] < -YM_JUMP_GAP || dg[1] < -YM_JUMP_GAP)) return YM_RELOCATE;
    if (!isfinite(Yb2[k])) return WS_ECONVERGE;
    seed = c;
    seed.wheel_axial[k] = Yb2[k];
    if ((st = track(m->pg, x[0], x[1], &seed, &m->cur, m->nested)) < 0) return st;
    if (fabs(m->cur.wheel_axial[k] - Yb2[k]) > 1e-6) return WS_ECONVERGE;
    if (*njumps < cap_jumps && jumps) {
        ws_yjump *j = &jumps[*njumps];
        j->s = s; j->y = x[0]; j->psi = x[1]; j->wheel = k;
        j->from = c.wheel_axial[k]; j->to = m->cur.wheel_axial[k];
    }
    (*njumps)++;
    m->s_scan = -HUGE_VAL;      /* the other minimum is now the old branch */
    m->s_jump = s;
    m->k_jump = k;
    return WS_OK;
}

#define YM_MAXDIST 100.0

/* The contact at pose x on the branch of `prev` (a sample of the same
   smooth piece), or by a global solve where the branch is too far. */
static int sample_contact(const ws_pgeom *pg, const double *x, const ws_ycontact *prev,
                          ws_ycontact *c, int nested)
{
    int st = track(pg, x[0], x[1], prev, c, nested);
    if (st >= 0) return WS_OK;
    st = ws_ycontact_solve(pg, x[0], x[1], prev, c);
    return st < 0 ? st : WS_OK;
}

/* The contacts at the samples u[i0..i1) of one smooth piece, whose poses
   are in ux: tracked from the piece's start contact seg, then from sample
   to sample along the branch. */
static int piece_contacts(const ws_pgeom *pg, const ws_ycontact *seg, const double *u, long i0,
                          long i1, double *ux, ws_ycontact *uc, int nested)
{
    long i;
    for (i = i0; i < i1; i++) {
        int sc;
        if (i > i0 && fabs(u[i] - u[i - 1]) <= 1e-12) {
            /* the same place on the orbit (a later period's sample mapped
               onto it): within 1e-12 m of track, the same state and contact */
            ux[2 * i] = ux[2 * i - 2];
            ux[2 * i + 1] = ux[2 * i - 1];
            uc[i] = uc[i - 1];
            continue;
        }
        sc = sample_contact(pg, ux + 2 * i, i == i0 ? seg : &uc[i - 1], &uc[i], nested);
        if (sc) return sc;
    }
    return WS_OK;
}

/*
 * The motion from contact c0 at s = 0, to s_end or (stop_psi) to the first
 * psi = 0, in smooth pieces between the jumps.  Samples at u[0..n)
 * (increasing, in [0, s_end]) go to ux (and their contacts to uc, if not
 * NULL, tracked along the piece they lie on).
 */
/* The dense output of a run, piece by piece (a piece lies between two
   jumps, and its steps all use one contact branch). */
typedef struct {
    double *rec;                /* WS_ODE_DENSE_LEN(2) doubles per accepted step */
    long cap, nrec;             /* room and use, in records                       */
    int npiece;
    long first[WS_YHALF_JUMPS + 1];        /* each piece's first record           */
    double s_end[WS_YHALF_JUMPS + 1];      /* where each piece ends               */
    ws_ycontact c0[WS_YHALF_JUMPS + 1];    /* the contact at each piece's start   */
} ymstore;

static int ym_run(const ws_pgeom *pg, const ws_ycontact *c0, const ws_ymotion_opts *o,
                  int stop_psi, double s_end, const double *u, long n, double *ux,
                  ws_ycontact *uc, double *s_fin, double x_fin[2], ws_yjump *jumps,
                  int cap_jumps, int *njumps, ymstore *ds)
{
    ymctx m;
    ws_ode_problem p;
    ws_ode_output out;
    ws_ycontact seg;
    double x[2], s = 0.0, tev[4], yev[8];
    int wev[4], st, st2;
    long done = 0;
    *njumps = 0;
    m.pg = pg;
    m.nested = o->nested;
    m.cur = *c0;
    m.s_scan = -HUGE_VAL;
    m.global_events = 0;
    m.s_jump = NAN;
    m.k_jump = 0;
    x[0] = c0->y; x[1] = c0->psi;
    ym_problem(&p, &m, o, stop_psi);
    for (;;) {
        long before = done;
        double s_piece = s, x_piece[2];
        x_piece[0] = x[0]; x_piece[1] = x[1];
        seg = m.cur;
        /* a piece that starts on a flange (the start, or a jump onto it) */
        if (seg.flange[0] || seg.flange[1]) return WS_EDOMAIN;
        memset(&out, 0, sizeof out);
        out.t_ev = tev; out.y_ev = yev; out.which_ev = wev; out.cap_ev = 4;
        if (n > done) {
            out.t_eval = u + done; out.n_eval = n - done; out.y_eval = ux + 2 * done;
        }
        if (ds) {
            /* more pieces than WS_YHALF_JUMPS jumps make: the caller gives up */
            if (ds->npiece > WS_YHALF_JUMPS) return WS_EMAXSTEPS;
            if (ds->nrec >= ds->cap) return WS_EBUFFER;
            ds->first[ds->npiece] = ds->nrec;
            ds->c0[ds->npiece] = seg;
            out.dense = ds->rec + ds->nrec * WS_ODE_DENSE_LEN(2);
            out.cap_dense = ds->cap - ds->nrec;
        }
        st = ws_ode_solve(&p, s, x, s_end, &out);
        if (ds) {
            if (st == WS_EBUFFER) return st;
            ds->nrec += out.n_dense;
            ds->s_end[ds->npiece++] = out.t_final;
        }
        done += out.n_eval_done;
        if (uc && (st2 = piece_contacts(pg, &seg, u, before, done, ux, uc, o->nested)))
            return st2;
        if (st == WS_OK) {
            if (stop_psi) return WS_ENOORBIT;
            s = s_end;
            x[0] = out.y_final[0]; x[1] = out.y_final[1];
            break;
        }
        /* a branch that cannot be followed further once a trial stage saw
           it beyond 45 degrees (a steep flange, where the contact iteration
           fails before a step over the flange event is accepted): the motion
           has reached the flange, the end of the single-point model */
        if (st < 0 && st != WS_EBUFFER && st != WS_EINTR
            && (m.cur.contact_angle[0] > YM_FLANGE || m.cur.contact_angle[1] > YM_FLANGE))
            return WS_EDOMAIN;
        if (st != WS_WTERMINAL) return st;
        s = out.t_final;
        x[0] = out.y_final[0]; x[1] = out.y_final[1];
        if (wev[out.n_ev - 1] == YM_EV_PSI) break;
        if (wev[out.n_ev - 1] == YM_EV_FLANGE) return WS_EDOMAIN;
        if (*njumps >= o->max_jumps) return WS_EMAXSTEPS;
        st = ym_switch(&m, x, s, wev[out.n_ev - 1], jumps, cap_jumps, njumps);
        if (st == YM_RELOCATE) {
            /* the piece again from its start, every event scanning globally */
            m.global_events = 1;
            m.cur = seg;
            m.s_scan = -HUGE_VAL;
            s = s_piece; x[0] = x_piece[0]; x[1] = x_piece[1];
            done = before;
            if (ds) ds->nrec = ds->first[--ds->npiece];
            continue;
        }
        if (st) return st;
        m.global_events = 0;
        if (s >= s_end) break;
    }
    /* a sample at s_end itself when the last piece ended there by a jump */
    for (; done < n; done++) {
        ux[2 * done] = x[0]; ux[2 * done + 1] = x[1];
        if (uc && (st = sample_contact(pg, x, &m.cur, &uc[done], o->nested))) return st;
    }
    *s_fin = s;
    x_fin[0] = x[0]; x_fin[1] = x[1];
    return WS_OK;
}

static int start_contact(const ws_pgeom *pg, double y, double psi, ws_ycontact *c)
{
    int st = ws_ycontact_solve(pg, y, psi, NULL, c);
    if (st < 0) return st;
    return st == WS_WEDGE ? WS_ENOORBIT : WS_OK;
}

/* The half orbit from c1 (psi = 0) to the next psi = 0, its steps' dense
   output kept in ds when dwork holds them all (*ds NULL otherwise): one
   rule for ws_ywavelength and ws_ysimulate, so that both take the same
   steps and give the same lambda to the last bit. */
static int half_orbit(const ws_pgeom *pg, const ws_ycontact *c1, const ws_ymotion_opts *o,
                      double *dwork, long cap_dense, ymstore *store, ymstore **ds,
                      double *half, double x[2], ws_yjump *jumps, int cap_jumps, int *njumps)
{
    int st;
    *ds = NULL;
    if (dwork && cap_dense > 0) {
        store->rec = dwork;
        store->cap = cap_dense;
        store->nrec = 0;
        store->npiece = 0;
        *ds = store;
    }
    st = ym_run(pg, c1, o, 1, YM_MAXDIST, NULL, 0, NULL, NULL, half, x, jumps, cap_jumps,
                njumps, *ds);
    if (st == WS_EBUFFER && *ds) {
        /* more steps than the store holds: without it (the dense output
           of the steps then comes from a second integration) */
        *ds = NULL;
        st = ym_run(pg, c1, o, 1, YM_MAXDIST, NULL, 0, NULL, NULL, half, x, jumps, cap_jumps,
                    njumps, NULL);
    }
    return st;
}

int ws_ywavelength(const ws_pgeom *pg, double y_max, const ws_ymotion_opts *opts,
                   double *dwork, long cap_dense, double *lambda, double *y_min,
                   ws_yjump *jumps, int cap_jumps, int *njumps)
{
    ws_ycontact c0;
    ymstore store, *ds;
    double s, x[2];
    int st;
    *njumps = 0;
    if ((st = check_opts(opts))) return st;
    if (!isfinite(y_max)) return WS_ENONFINITE;
    if ((st = start_contact(pg, y_max, 0.0, &c0))) return st;
    st = half_orbit(pg, &c0, opts, dwork, cap_dense, &store, &ds, &s, x, jumps, cap_jumps,
                    njumps);
    if (st) return st;
    *lambda = 2.0 * s;
    *y_min = x[0];
    return WS_OK;
}

static int cmp_sample(const void *a, const void *b)
{
    double u = ((const ws_ysample *)a)->u, v = ((const ws_ysample *)b)->u;
    return (u > v) - (u < v);
}

static void mirror(ws_ycontact *c)
{
    int k;
    c->psi = -c->psi;
    for (k = 0; k < 2; k++) {
        c->delta[k] = -c->delta[k];
        c->p[k][0] = -c->p[k][0];
        c->normal[k][0] = -c->normal[k][0];
        c->shift[k] = -c->shift[k];
    }
}

/* The poses and contacts at the sorted samples u[n] of the half orbit from
   a run's stored dense output: the same steps and the same tracking from
   the same piece start contacts as a second integration would give. */
static int store_samples(const ws_pgeom *pg, const ymstore *ds, const double *u, long n,
                         double *ux, ws_ycontact *uc, int nested)
{
    long i = 0, r, rend;
    int q, st;
    for (q = 0; q < ds->npiece; q++) {
        long i0 = i;
        r = ds->first[q];
        rend = q + 1 < ds->npiece ? ds->first[q + 1] : ds->nrec;
        if (r >= rend) continue;          /* a piece of no step (two jumps at once) */
        /* a sample at a jump belongs to the piece that ends there, as in
           ws_ode_solve's sampling; the last piece takes the rest */
        for (; i < n && (u[i] <= ds->s_end[q] || q == ds->npiece - 1); i++) {
            const double *rec = ds->rec + r * WS_ODE_DENSE_LEN(2);
            while (r + 1 < rend && u[i] > rec[0] + rec[1]) {
                r++;
                rec += WS_ODE_DENSE_LEN(2);
            }
            ws_ode_dense_record(rec, 2, u[i], ux + 2 * i);
        }
        if (uc && (st = piece_contacts(pg, &ds->c0[q], u, i0, i, ux, uc, nested))) return st;
    }
    return i == n ? WS_OK : WS_ECONVERGE;
}

int ws_ysimulate(const ws_pgeom *pg, double y0, double psi0, const double *s_eval, long n,
                 const ws_ymotion_opts *opts, ws_ysample *work, double *uwork,
                 double *dwork, long cap_dense, double *out_x, ws_ycontact *cout,
                 double *lambda, ws_yjump *jumps, int cap_jumps, int *njumps)
{
    ws_ycontact c0, c1;
    ws_yjump hj[WS_YHALF_JUMPS];
    ymstore store, *ds;
    double s1 = 0.0, half, lam, x[2], sfin;
    int st, nh = 0, nj0;
    long i, per, p0, p1;
    *njumps = 0;
    if ((st = check_opts(opts))) return st;
    if (!isfinite(y0) || !isfinite(psi0)) return WS_ENONFINITE;
    if (n < 1) return WS_EPARAM;
    for (i = 0; i < n; i++)
        if (!isfinite(s_eval[i]) || (i > 0 && s_eval[i] < s_eval[i - 1])) return WS_EPARAM;
    if ((st = start_contact(pg, y0, psi0, &c0))) return st;
    /* to the symmetric section psi = 0 (forward), where the orbit's half
       from one crossing to the next starts */
    x[0] = y0;
    if (psi0 != 0.0) {
        st = ym_run(pg, &c0, opts, 1, YM_MAXDIST, NULL, 0, NULL, NULL, &s1, x, NULL, 0, &nj0,
                    NULL);
        if (st) return st;
    }
    if ((st = start_contact(pg, x[0], 0.0, &c1))) return st;
    st = half_orbit(pg, &c1, opts, dwork, cap_dense, &store, &ds, &half, x, hj,
                    WS_YHALF_JUMPS, &nh);
    if (st) return st;
    if (nh > WS_YHALF_JUMPS) return WS_EMAXSTEPS;
    lam = 2.0 * half;
    /* every sample on the half orbit: the second half of each period is
       the first run backwards with psi mirrored (reversibility) */
    for (i = 0; i < n; i++) {
        double sg = fmod(s_eval[i] - s1, lam);
        if (sg < 0.0) sg += lam;
        work[i].i = i;
        work[i].mirror = sg > half;
        work[i].u = sg > half ? lam - sg : sg;
        if (work[i].u > half) work[i].u = half;
        if (work[i].u < 0.0) work[i].u = 0.0;
    }
    qsort(work, (size_t)n, sizeof *work, cmp_sample);
    for (i = 0; i < n; i++) uwork[i] = work[i].u;
    if (ds)
        st = store_samples(pg, ds, uwork, n, uwork + n, cout, opts->nested);
    else
        st = ym_run(pg, &c1, opts, 0, half, uwork, n, uwork + n, cout, &sfin, x, NULL, 0, &nj0,
                    NULL);
    if (st) return st;
    for (i = 0; i < n; i++) {
        long d = work[i].i;
        out_x[2 * d] = uwork[n + 2 * i];
        out_x[2 * d + 1] = work[i].mirror ? -uwork[n + 2 * i + 1] : uwork[n + 2 * i + 1];
    }
    if (cout) {
        /* the contacts into sample order, in place along the cycles of
           the permutation */
        for (i = 0; i < n; i++) {
            while (work[i].i != i) {
                long d = work[i].i;
                ws_ycontact tc = cout[i];
                ws_ysample tw = work[i];
                cout[i] = cout[d]; cout[d] = tc;
                work[i] = work[d]; work[d] = tw;
            }
        }
        for (i = 0; i < n; i++) if (work[i].mirror) mirror(&cout[i]);
    }
    /* the jumps over the span */
    p0 = (long)floor((s_eval[0] - s1) / lam) - 1;
    p1 = (long)floor((s_eval[n - 1] - s1) / lam) + 1;
    for (per = p0; per <= p1; per++) {
        int half_i;
        for (half_i = 0; half_i < 2; half_i++) {
            int jj;
            for (jj = 0; jj < nh; jj++) {
                const ws_yjump *h = &hj[half_i == 0 ? jj : nh - 1 - jj];
                double sj = s1 + per * lam + (half_i == 0 ? h->s : lam - h->s);
                if (sj < s_eval[0] || sj > s_eval[n - 1]) continue;
                if (*njumps >= opts->max_jumps) return WS_EMAXSTEPS;
                if (*njumps < cap_jumps && jumps) {
                    ws_yjump *o = &jumps[*njumps];
                    *o = *h;
                    o->s = sj;
                    if (half_i == 1) { o->psi = -h->psi; o->from = h->to; o->to = h->from; }
                }
                (*njumps)++;
            }
        }
    }
    *lambda = lam;
    return WS_OK;
}
