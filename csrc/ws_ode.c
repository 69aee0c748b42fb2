/*
 * ws_ode.c - DOP853: explicit Runge-Kutta method of order 8(5,3) due to
 * Dormand & Prince, with the step-size control and 7th order dense output
 * of Hairer & Wanner's dop853.f; event location and sampling on top.
 *
 * See ws_ode.h for the interface and references.
 */
#include <math.h>
#include <float.h>
#include <stddef.h>
#include "ws_ode.h"
#include "ws_roots.h"

/* ------------------------------------------------------------------ */
/* Coefficients (published tableau of dop853; values as in dop853.f).  */
/* Stages 0..11 form the method, stage 12 is f(t+h, y1) (first same   */
/* as last), stages 13..15 exist only for the dense output.            */
/* ------------------------------------------------------------------ */

static const double ws_C[16] = {
    0.0,
    0.526001519587677318785587544488e-01,
    0.789002279381515978178381316732e-01,
    0.118350341907227396726757197510,
    0.281649658092772603273242802490,
    0.333333333333333333333333333333,
    0.25,
    0.307692307692307692307692307692,
    0.651282051282051282051282051282,
    0.6,
    0.857142857142857142857142857142,
    1.0,
    1.0,
    0.1,
    0.2,
    0.777777777777777777777777777778
};

/* Row i: coefficients a[i][j], j < i.  Row 12 holds the weights b. */
static const double ws_A[16][16] = {
    {0},
    {5.26001519587677318785587544488e-2},
    {1.97250569845378994544595329183e-2, 5.91751709536136983633785987549e-2},
    {2.95875854768068491816892993775e-2, 0.0, 8.87627564304205475450678981324e-2},
    {2.41365134159266685502369798665e-1, 0.0, -8.84549479328286085344864962717e-1,
     9.24834003261792003115737966543e-1},
    {3.7037037037037037037037037037e-2, 0.0, 0.0,
     1.70828608729473871279604482173e-1, 1.25467687566822425016691814123e-1},
    {3.7109375e-2, 0.0, 0.0, 1.70252211019544039314978060272e-1,
     6.02165389804559606850219397283e-2, -1.7578125e-2},
    {3.70920001185047927108779319836e-2, 0.0, 0.0,
     1.70383925712239993810214054705e-1, 1.07262030446373284651809199168e-1,
     -1.53194377486244017527936158236e-2, 8.27378916381402288758473766002e-3},
    {6.24110958716075717114429577812e-1, 0.0, 0.0,
     -3.36089262944694129406857109825, -8.68219346841726006818189891453e-1,
     2.75920996994467083049415600797e1, 2.01540675504778934086186788979e1,
     -4.34898841810699588477366255144e1},
    {4.77662536438264365890433908527e-1, 0.0, 0.0,
     -2.48811461997166764192642586468, -5.90290826836842996371446475743e-1,
     2.12300514481811942347288949897e1, 1.52792336328824235832596922938e1,
     -3.32882109689848629194453265587e1, -2.03312017085086261358222928593e-2},
    {-9.3714243008598732571704021658e-1, 0.0, 0.0,
     5.18637242884406370830023853209, 1.09143734899672957818500254654,
     -8.14978701074692612513997267357, -1.85200656599969598641566180701e1,
     2.27394870993505042818970056734e1, 2.49360555267965238987089396762,
     -3.0467644718982195003823669022},
    {2.27331014751653820792359768449, 0.0, 0.0,
     -1.05344954667372501984066689879e1, -2.00087205822486249909675718444,
     -1.79589318631187989172765950534e1, 2.79488845294199600508499808837e1,
     -2.85899827713502369474065508674, -8.87285693353062954433549289258,
     1.23605671757943030647266201528e1, 6.43392746015763530355970484046e-1},
    {5.42937341165687622380535766363e-2, 0.0, 0.0, 0.0, 0.0,
     4.45031289275240888144113950566, 1.89151789931450038304281599044,
     -5.8012039600105847814672114227, 3.1116436695781989440891606237e-1,
     -1.52160949662516078556178806805e-1, 2.01365400804030348374776537501e-1,
     4.47106157277725905176885569043e-2},
    {5.61675022830479523392909219681e-2, 0.0, 0.0, 0.0, 0.0, 0.0,
     2.53500210216624811088794765333e-1, -2.46239037470802489917441475441e-1,
     -1.24191423263816360469010140626e-1, 1.5329179827876569731206322685e-1,
     8.20105229563468988491666602057e-3, 7.56789766054569976138603589584e-3,
     -8.298e-3},
    {3.18346481635021405060768473261e-2, 0.0, 0.0, 0.0, 0.0,
     2.83009096723667755288322961402e-2, 5.35419883074385676223797384372e-2,
     -5.49237485713909884646569340306e-2, 0.0, 0.0,
     -1.08347328697249322858509316994e-4, 3.82571090835658412954920192323e-4,
     -3.40465008687404560802977114492e-4, 1.41312443674632500278074618366e-1},
    {-4.28896301583791923408573538692e-1, 0.0, 0.0, 0.0, 0.0,
     -4.69762141536116384314449447206, 7.68342119606259904184240953878,
     4.06898981839711007970213554331, 3.56727187455281109270669543021e-1,
     0.0, 0.0, 0.0, -1.39902416515901462129418009734e-3,
     2.9475147891527723389556272149, -9.15095847217987001081870187138}
};

/* 3rd order estimator: b minus these weights on stages 0, 8, 11. */
static const double ws_BHH1 = 0.244094488188976377952755905512;
static const double ws_BHH2 = 0.733846688281611857341361741547;
static const double ws_BHH3 = 0.220588235294117647058823529412e-1;

/* 5th order error estimator (difference of weights), stages 0..11. */
static const double ws_E5[12] = {
    0.1312004499419488073250102996e-1, 0.0, 0.0, 0.0, 0.0,
    -0.1225156446376204440720569753e1, -0.4957589496572501915214079952,
    0.1664377182454986536961530415e1, -0.3503288487499736816886487290,
    0.3341791187130174790297318841, 0.8192320648511571246570742613e-1,
    -0.2235530786388629525884427845e-1
};

/* Dense output: coefficients 4..7 of the continuous extension. */
static const double ws_D[4][16] = {
    {-0.84289382761090128651353491142e1, 0.0, 0.0, 0.0, 0.0,
     0.56671495351937776962531783590, -0.30689499459498916912797304727e1,
     0.23846676565120698287728149680e1, 0.21170345824450282767155149946e1,
     -0.87139158377797299206789907490, 0.22404374302607882758541771650e1,
     0.63157877876946881815570249290, -0.88990336451333310820698117400e-1,
     0.18148505520854727256656404962e2, -0.91946323924783554000451984436e1,
     -0.44360363875948939664310572000e1},
    {0.10427508642579134603413151009e2, 0.0, 0.0, 0.0, 0.0,
     0.24228349177525818288430175319e3, 0.16520045171727028198505394887e3,
     -0.37454675472269020279518312152e3, -0.22113666853125306036270938578e2,
     0.77334326684722638389603898808e1, -0.30674084731089398182061213626e2,
     -0.93321305264302278729567221706e1, 0.15697238121770843886131091075e2,
     -0.31139403219565177677282850411e2, -0.93529243588444783865713862664e1,
     0.35816841486394083752465898540e2},
    {0.19985053242002433820987653617e2, 0.0, 0.0, 0.0, 0.0,
     -0.38703730874935176555105901742e3, -0.18917813819516756882830838328e3,
     0.52780815920542364900561016686e3, -0.11573902539959630126141871134e2,
     0.68812326946963000169666922661e1, -0.10006050966910838403183860980e1,
     0.77771377980534432092869265740, -0.27782057523535084065932004339e1,
     -0.60196695231264120758267380846e2, 0.84320405506677161018159903784e2,
     0.11992291136182789328035130030e2},
    {-0.25693933462703749003312586129e2, 0.0, 0.0, 0.0, 0.0,
     -0.15418974869023643374053993627e3, -0.23152937917604549567536039109e3,
     0.35763911791061412378285349910e3, 0.93405324183624310003907691704e2,
     -0.37458323136451633156875139351e2, 0.10409964950896230045147246184e3,
     0.29840293426660503123344363579e2, -0.43533456590011143754432175058e2,
     0.96324553959188282948394950600e2, -0.39177261675615439165231486172e2,
     -0.14972683625798562581422125276e3}
};

/* Controller constants of dop853.f (defaults). */
#define WS_SAFE   0.9
#define WS_FAC1   0.333       /* lower bound of hnew/h */
#define WS_FAC2   6.0         /* upper bound of hnew/h */
#define WS_BETA   0.0         /* Lund stabilisation; 0 = plain controller */
#define WS_EXPO1  (1.0/8.0 - WS_BETA*0.2)

/* ------------------------------------------------------------------ */
/* Internal helpers                                                    */
/* ------------------------------------------------------------------ */

/* min and max for the step controller's non-NaN values: fmin and fmax
   are library calls here (their NaN rules), five of them a step */
static inline double ws__min(double a, double b) { return a < b ? a : b; }
static inline double ws__max(double a, double b) { return a > b ? a : b; }

/* Map a user callback's nonzero return onto a ws error code. */
static int ws__cbstat(int rc)
{
    return (rc <= WS_EPARAM && rc >= WS_EINTR) ? rc : WS_ERHS;
}

static int ws__finite(int n, const double *v)
{
    int i;
    for (i = 0; i < n; i++) if (!isfinite(v[i])) return 0;
    return 1;
}

/* One rhs call with the bookkeeping every call needs. */
static int ws__f(ws_ode_state *s, const ws_ode_problem *p,
                 double t, const double *y, double *dy)
{
    int rc = p->rhs(t, y, dy, p->ctx);
    s->nfev++;
    if (rc != 0) return ws__cbstat(rc);
    if (!ws__finite(s->n, dy)) return WS_ENONFINITE;
    return WS_OK;
}

/* A status from the rhs itself (not a non-finite value) with
 * shrink_on_rhs_error set: reject the step and retry with h/4.  Returns 1
 * if the step is to be retried. */
static int ws__shrink(ws_ode_state *s, const ws_ode_problem *p, int rc, double h)
{
    if (!p->shrink_on_rhs_error || rc >= 0 || rc == WS_ENONFINITE) return 0;
    s->h = 0.25 * h;
    s->reject = 1;
    s->nreject++;
    return 1;
}

/* Hairer's initial step guess (hinit of dop853.f, iord = 8): the step for
 * which an explicit Euler step would have local error ~0.01 in the
 * weighted norm, bounded by 100 times the first crude guess.  Uses one
 * rhs evaluation; s->k[1], s->k[2] serve as scratch. */
static int ws__hinit(ws_ode_state *s, const ws_ode_problem *p, double hmax,
                     double *hout)
{
    int i, n = s->n, rc;
    double dnf = 0.0, dny = 0.0, der2 = 0.0, der12, h, h1, sk;
    double *y1 = s->k[1], *f1 = s->k[2];

    for (i = 0; i < n; i++) {
        sk = p->atol[i] + p->rtol[i] * fabs(s->y[i]);
        dnf += (s->f[i] / sk) * (s->f[i] / sk);
        dny += (s->y[i] / sk) * (s->y[i] / sk);
    }
    /* sk may be 0 (atol = 0, y = 0): the ratios are then NaN/inf and the
       fallback below is the only sensible choice */
    if (!(dnf > 1.0e-10) || !(dny > 1.0e-10) || !isfinite(dnf) || !isfinite(dny))
        h = 1.0e-6;
    else
        h = 0.01 * sqrt(dny / dnf);
    h = fmin(h, hmax) * s->dir;

    for (i = 0; i < n; i++) y1[i] = s->y[i] + h * s->f[i];
    rc = ws__f(s, p, s->t + h, y1, f1);
    if (rc) return rc;
    for (i = 0; i < n; i++) {
        sk = p->atol[i] + p->rtol[i] * fabs(s->y[i]);
        der2 += ((f1[i] - s->f[i]) / sk) * ((f1[i] - s->f[i]) / sk);
    }
    der2 = sqrt(der2) / fabs(h);
    der12 = fmax(fabs(der2), sqrt(dnf));
    if (!isfinite(der12)) der12 = 0.0;
    if (der12 <= 1.0e-15)
        h1 = fmax(1.0e-6, fabs(h) * 1.0e-3);
    else
        h1 = pow(0.01 / der12, 1.0 / 8.0);
    h = fmin(fmin(100.0 * fabs(h), h1), hmax);
    *hout = h * s->dir;
    return WS_OK;
}

/* ------------------------------------------------------------------ */

/*
**  w s _ o d e _ c h e c k
**
**  Validate the options of an ODE problem.
**
**  Given:
**     p        ws_ode_problem*  the problem
**
**  Status:  WS_OK, or WS_EPARAM if any option is out of range.
**
**  Notes:
**  1) Checked: 1 <= n <= WS_ODE_NMAX, rhs set, 0 < rtol < inf,
**     0 <= atol < inf, max_step > 0 (inf allowed), 0 <= first_step < inf,
**     max_steps > 0, 0 <= nevents <= WS_ODE_EMAX with events set,
**     direction in {-1,0,1}, terminal >= 0, 0 <= fixed_step < inf.
**  2) Only components 0..n-1 of rtol/atol, 0..nevents-1 of direction and
**     terminal are inspected.
*/
int ws_ode_check(const ws_ode_problem *p)
{
    int i;
    if (p == NULL) return WS_EPARAM;
    if (p->n < 1 || p->n > WS_ODE_NMAX || p->rhs == NULL) return WS_EPARAM;
    for (i = 0; i < p->n; i++) {
        if (!(p->rtol[i] > 0.0) || !isfinite(p->rtol[i])) return WS_EPARAM;
        if (!(p->atol[i] >= 0.0) || !isfinite(p->atol[i])) return WS_EPARAM;
    }
    if (!(p->max_step > 0.0)) return WS_EPARAM;          /* also rejects NaN */
    if (!(p->first_step >= 0.0) || !isfinite(p->first_step)) return WS_EPARAM;
    if (!(p->fixed_step >= 0.0) || !isfinite(p->fixed_step)) return WS_EPARAM;
    if (p->max_steps <= 0) return WS_EPARAM;
    if (p->nevents < 0 || p->nevents > WS_ODE_EMAX) return WS_EPARAM;
    if (p->nevents > 0 && p->events == NULL) return WS_EPARAM;
    for (i = 0; i < p->nevents; i++) {
        if (p->direction[i] < -1 || p->direction[i] > 1) return WS_EPARAM;
        if (p->terminal[i] < 0) return WS_EPARAM;
        if (!(p->probe[i] >= 0.0 && p->probe[i] < HUGE_VAL)) return WS_EPARAM;
    }
    return WS_OK;
}

/*
**  w s _ o d e _ i n i t
**
**  Prepare a stepper state for integration from t0 towards t_end.
**
**  Given:
**     p        ws_ode_problem*  the problem (validated here)
**     t0       double           initial time
**     y0       double[n]        initial state
**     t_end    double           final time (t_end < t0: backward)
**
**  Returned:
**     s        ws_ode_state*    initialised state
**
**  Status:  WS_OK; WS_EPARAM bad options or non-finite t0/t_end/y0;
**           otherwise the status of the first rhs evaluations
**           (WS_ENONFINITE, WS_ERHS or the rhs's own ws code).
**
**  Notes:
**  1) Evaluates f(t0, y0) and, unless first_step or fixed_step is given,
**     one more rhs call for the automatic initial step (dop853's hinit).
**  2) t0 == t_end is accepted; ws_ode_step then has nothing to do.
**  3) The dense output is not available until the first ws_ode_step.
*/
int ws_ode_init(ws_ode_state *s, const ws_ode_problem *p, double t0,
                const double *y0, double t_end)
{
    int i, rc;
    double hmax, h;

    if (s == NULL) return WS_EPARAM;
    s->nfev = s->nstep = s->naccept = s->nreject = 0;
    s->dense_ok = 0;
    if (y0 == NULL) return WS_EPARAM;
    rc = ws_ode_check(p);
    if (rc) return rc;
    if (!isfinite(t0) || !isfinite(t_end) || !ws__finite(p->n, y0))
        return WS_EPARAM;

    s->n = p->n;
    s->t = s->t_old = t0;
    s->t_end = t_end;
    s->dir = (t_end >= t0) ? 1.0 : -1.0;
    for (i = 0; i < p->n; i++) s->y[i] = y0[i];
    s->h = s->h_last = 0.0;
    s->facold = 1.0e-4;
    s->reject = 0;
    s->dense_off = 0;
    s->dense_lazy = 0;
    s->dense_pending = 0;

    if (t0 == t_end) return WS_OK;

    rc = ws__f(s, p, t0, s->y, s->f);
    if (rc) return rc;

    hmax = fmin(p->max_step, fabs(t_end - t0));
    if (p->fixed_step > 0.0) {
        h = p->fixed_step;
    } else if (p->first_step > 0.0) {
        h = fmin(p->first_step, hmax);
    } else {
        rc = ws__hinit(s, p, hmax, &h);
        if (rc) return rc;
        h = fabs(h);
    }
    s->h = h * s->dir;
    return WS_OK;
}

/*
**  w s _ o d e _ s t e p
**
**  Advance by one accepted DOP853 step.
**
**  Given:
**     p        ws_ode_problem*  the problem passed to ws_ode_init
**
**  Given and returned:
**     s        ws_ode_state*    stepper state; on success t_old is the
**                               start, t the end of the new step, y the
**                               state at t, and the dense output covers
**                               [t_old, t]
**
**  Status:  WS_OK; WS_EPARAM if t already equals t_end (nothing to do);
**           WS_EMAXSTEPS (accepted+rejected attempts reached max_steps),
**           WS_ESTEPSIZE (|h| < 10 eps |t|), WS_ENONFINITE (a stage or the
**           new state is not finite), WS_ERHS or the rhs's own code.
**
**  Notes:
**  1) Rejected attempts are retried internally with a smaller step.  The
**     step never passes t_end; the last one lands on t_end exactly
**     (a step within 1.01 h of t_end is stretched to it, as dop853.f).
**  2) Error norm of dop853.f: err = |h| err5^2 / sqrt(n (err5^2 +
**     0.01 err3^2)) with scale atol + rtol max(|y0|,|y1|); new step
**     h / max(1/6, min(1/0.333, err^(1/8)/0.9 / facold^beta)), beta = 0.
**  3) On any error the state is left at the last accepted step, so the
**     dense output of that step is still valid.
**  4) 15 rhs calls per accepted step (12 + 3 for the dense output, the
**     latter skipped when s->dense_off is set), 11 per rejected one.
**  5) nreject counts every rejected attempt, including those before the
**     first acceptance (dop853.f does not count these), so that
**     nstep = naccept + nreject.
**  6) With p->fixed_step > 0 there is no error control: every step is
**     fixed_step long except a shortened (or up to 1% stretched) last one.
*/
int ws_ode_step(ws_ode_state *s, const ws_ode_problem *p)
{
    int i, j, st, rc, n = s->n, last, fixed = (p->fixed_step > 0.0);
    double h, hnew, *ynew, *yt, err, err5, err3, sk, e5, e3, deno, fac11, fac;
    double hmax = p->max_step;

    if (s->t == s->t_end) return WS_EPARAM;
    /* the stages of the last step are about to be overwritten */
    s->dense_pending = 0;
    /* scratch lives outside rcont so that a failed attempt leaves the
       dense output of the previous step intact */
    ynew = s->ynew;
    yt = s->ytmp;

    for (;;) {
        if (s->nstep >= p->max_steps) return WS_EMAXSTEPS;
        h = s->h;
        if (!(fabs(h) >= 10.0 * DBL_EPSILON * fabs(s->t)) || h == 0.0)
            return WS_ESTEPSIZE;
        last = 0;
        if ((s->t + 1.01 * h - s->t_end) * s->dir > 0.0) {
            h = s->t_end - s->t;
            last = 1;
        }
        s->nstep++;

        for (i = 0; i < n; i++) s->k[0][i] = s->f[i];
        /* the stages skip the tableau's zeros (a[i][1], a[i][2] vanish from
           stage 5 on, b[1..4] too): a third of the step's arithmetic, with
           the remaining terms summed in the order of the full sums, so the
           results are those of the dense loops bit for bit */
        rc = WS_OK;
        for (st = 1; st < 12 && rc == WS_OK; st++) {
            const double *a = ws_A[st];
            for (i = 0; i < n; i++) {
                double acc = a[0] * s->k[0][i];
                if (st < 5) {
                    for (j = 1; j < st; j++) acc += a[j] * s->k[j][i];
                } else {
                    for (j = 3; j < st; j++) acc += a[j] * s->k[j][i];
                }
                yt[i] = s->y[i] + h * acc;
            }
            rc = ws__f(s, p, s->t + ws_C[st] * h, yt, s->k[st]);
        }
        if (rc) {
            if (ws__shrink(s, p, rc, h)) continue;
            return rc;
        }
        /* the increment sum b_j k_j (dop853's k4) is needed again by the
           3rd order estimator */
        for (i = 0; i < n; i++) {
            double acc = ws_A[12][0] * s->k[0][i];
            for (j = 5; j < 12; j++) acc += ws_A[12][j] * s->k[j][i];
            s->inc[i] = acc;
            ynew[i] = s->y[i] + h * acc;
        }
        if (!ws__finite(n, ynew)) return WS_ENONFINITE;

        if (fixed) {
            hnew = s->h;
        } else {
            err5 = err3 = 0.0;
            for (i = 0; i < n; i++) {
                sk = p->atol[i] + p->rtol[i] * ws__max(fabs(s->y[i]), fabs(ynew[i]));
                e3 = s->inc[i] - ws_BHH1 * s->k[0][i]
                     - ws_BHH2 * s->k[8][i] - ws_BHH3 * s->k[11][i];
                e5 = ws_E5[0] * s->k[0][i];
                for (j = 5; j < 12; j++) e5 += ws_E5[j] * s->k[j][i];
                err3 += (e3 / sk) * (e3 / sk);
                err5 += (e5 / sk) * (e5 / sk);
            }
            deno = err5 + 0.01 * err3;
            if (deno <= 0.0) deno = 1.0;
            err = fabs(h) * err5 * sqrt(1.0 / (n * deno));
            /* atol = 0 and y = 0 give sk = 0; an exact zero error then
               becomes 0/0: treat it as a perfect step */
            if (isnan(err) && err5 == 0.0) err = 0.0;
            if (isnan(err)) return WS_ENONFINITE;

            /* err^(1/8) by three square roots: a pow() call is a
               noticeable part of a step of this small system */
            fac11 = WS_BETA == 0.0 ? sqrt(sqrt(sqrt(err))) : pow(err, WS_EXPO1);
            fac = WS_BETA == 0.0 ? fac11 : fac11 / pow(s->facold, WS_BETA);
            fac = ws__max(1.0 / WS_FAC2, ws__min(1.0 / WS_FAC1, fac / WS_SAFE));
            hnew = h / fac;
            if (err > 1.0) {
                s->h = h / ws__min(1.0 / WS_FAC1, fac11 / WS_SAFE);
                s->reject = 1;
                s->nreject++;
                continue;
            }
            s->facold = ws__max(err, 1.0e-4);
        }

        /* accepted */
        rc = ws__f(s, p, s->t + h, ynew, s->k[12]);   /* FSAL: f(t+h, y1) */
        if (rc) {
            if (ws__shrink(s, p, rc, h)) continue;
            return rc;
        }

        s->dense_ok = 0;
        s->dense_pending = 0;
        s->t_old = s->t;
        s->t = last ? s->t_end : s->t + h;
        s->h_last = h;
        for (i = 0; i < n; i++) {
            s->y_old[i] = s->y[i];
            s->y[i] = ynew[i];
            s->f[i] = s->k[12][i];
        }
        s->naccept++;
        if (!s->dense_off) {
            s->dense_pending = 1;
            if (!s->dense_lazy && (rc = ws_ode_dense_prepare(s, p))) return rc;
        }

        if (!fixed) {
            if (fabs(hnew) > hmax) hnew = s->dir * hmax;
            if (s->reject) hnew = s->dir * ws__min(fabs(hnew), fabs(h));
            s->reject = 0;
        }
        s->h = hnew;
        return WS_OK;
    }
}

/*
**  w s _ o d e _ d e n s e _ p r e p a r e
**
**  Compute the three extra stages and the coefficients of the continuous
**  extension of the last accepted step (ws_ode_step does this itself
**  unless s->dense_lazy is set; with it, only the steps whose dense output
**  is needed pay for it).
**
**  Status:  WS_OK (also when already done); WS_EPARAM if no step was
**           taken or dense_off is set; the rhs's status otherwise.
*/
int ws_ode_dense_prepare(ws_ode_state *s, const ws_ode_problem *p)
{
    int i, j, st, rc, n = s->n;
    double h = s->h_last, *yd = s->ytmp;
    if (s->dense_ok) return WS_OK;
    if (!s->dense_pending || s->dense_off) return WS_EPARAM;
    for (st = 13; st < 16; st++) {
        for (i = 0; i < n; i++) {
            double acc = 0.0;
            for (j = 0; j < st; j++) acc += ws_A[st][j] * s->k[j][i];
            yd[i] = s->y_old[i] + h * acc;
        }
        rc = ws__f(s, p, s->t_old + ws_C[st] * h, yd, s->k[st]);
        if (rc) return rc;
    }
    for (i = 0; i < n; i++) {
        double ydiff = s->y[i] - s->y_old[i];
        double bspl = h * s->k[0][i] - ydiff;
        s->rcont[0][i] = s->y_old[i];
        s->rcont[1][i] = ydiff;
        s->rcont[2][i] = bspl;
        s->rcont[3][i] = ydiff - h * s->k[12][i] - bspl;
        for (st = 0; st < 4; st++) {
            double acc = 0.0;
            for (j = 0; j < 16; j++) acc += ws_D[st][j] * s->k[j][i];
            s->rcont[4 + st][i] = h * acc;
        }
    }
    s->dense_pending = 0;
    s->dense_ok = 1;
    return WS_OK;
}

/* The continuous extension at th = (t - t_old) / h from coefficients laid
   out as rc[j * stride + i]: one formula for the live step and the store. */
static void ws__dense_poly(const double *rc, int stride, int n, double th, double *y)
{
    int i;
    double th1 = 1.0 - th, conpar;
    for (i = 0; i < n; i++) {
        conpar = rc[4 * stride + i] + th * (rc[5 * stride + i] + th1 * (rc[6 * stride + i]
                 + th * rc[7 * stride + i]));
        y[i] = rc[i] + th * (rc[stride + i] + th1 * (rc[2 * stride + i]
               + th * (rc[3 * stride + i] + th1 * conpar)));
    }
}

void ws_ode_dense_record(const double *rec, int n, double t, double *y)
{
    ws__dense_poly(rec + 2, n, n, (t - rec[0]) / rec[1], y);
}

/*
**  w s _ o d e _ d e n s e
**
**  Evaluate the 7th order continuous extension of the last accepted step.
**
**  Given:
**     s        ws_ode_state*    state after a successful ws_ode_step
**     t        double           time in [t_old, t] of that step
**
**  Returned:
**     y        double[n]        interpolated state
**
**  Status:  WS_OK; WS_EPARAM if no dense output is available (no step
**           taken yet, or dense_off) or t lies outside the step.
**
**  Notes:
**  1) At t_old the result is the step's initial state exactly; at t it
**     equals the step's y up to rounding.
*/
int ws_ode_dense(const ws_ode_state *s, double t, double *y)
{
    if (s == NULL || y == NULL || !s->dense_ok) return WS_EPARAM;
    if (!((t - s->t_old) * s->dir >= 0.0 && (t - s->t) * s->dir <= 0.0))
        return WS_EPARAM;
    ws__dense_poly(&s->rcont[0][0], WS_ODE_NMAX, s->n, (t - s->t_old) / s->h_last, y);
    return WS_OK;
}

/* ------------------------------------------------------------------ */
/* Event location                                                      */
/* ------------------------------------------------------------------ */

/* g_which(t) on the dense output of the current step. */
static int ws__gdense(const ws_ode_state *s, const ws_ode_problem *p,
                      int which, double t, double *gv)
{
    double y[WS_ODE_NMAX], g[WS_ODE_EMAX];
    int rc;
    if (t == s->t) {
        rc = p->events(t, s->y, g, p->ctx);
    } else {
        rc = ws_ode_dense(s, t, y);
        if (rc) return rc;
        rc = p->events(t, y, g, p->ctx);
    }
    if (rc) return ws__cbstat(rc);
    if (!isfinite(g[which])) return WS_ENONFINITE;
    *gv = g[which];
    return WS_OK;
}

/* Event function i on the dense output, in the form ws_brent wants. */
typedef struct { const ws_ode_state *s; const ws_ode_problem *p; int which; } ws__gctx;
static int ws__gfn(double t, void *ctx, double *gv)
{
    const ws__gctx *c = (const ws__gctx *)ctx;
    return ws__gdense(c->s, c->p, c->which, t, gv);
}

/* Root of g_which on [a, b] (opposite signs) to about 4 eps |t|; the floor
 * 1e-3 eps |b - a| serves events near t = 0, where eps |t| alone vanishes. */
static int ws__brent(const ws_ode_state *s, const ws_ode_problem *p,
                     int which, double a, double fa, double b, double fb,
                     double *root)
{
    ws__gctx c;
    c.s = s; c.p = p; c.which = which;
    return ws_brent(ws__gfn, &c, a, b, fa, fb, 1.0e-3 * DBL_EPSILON * fabs(b - a), 2000, root);
}

/* ------------------------------------------------------------------ */

/*
**  w s _ o d e _ s o l v e
**
**  Integrate from t0 to t_end with DOP853, sampling, recording the steps
**  and locating events.
**
**  Given:
**     p        ws_ode_problem*  the problem
**     t0       double           initial time
**     y0       double[n]        initial state
**     t_end    double           final time (< t0 integrates backward)
**
**  Given and returned:
**     out      ws_ode_output*   input fields: the caller's buffers;
**                               output fields: see ws_ode.h
**
**  Status (also in out->status):
**     WS_OK         reached t_end
**     WS_WTERMINAL  stopped at a terminal event (t_final = event time)
**     WS_EPARAM     bad options, non-finite t0/t_end/y0, t_eval unsorted
**                   or outside [t0, t_end], missing buffers (no work done)
**     WS_EMAXSTEPS, WS_ESTEPSIZE, WS_ENONFINITE, WS_ERHS, rhs/event codes:
**                   integration failed; the outputs hold what was
**                   computed up to t_final (the last accepted step end)
**     WS_EBUFFER    t_steps, t_ev or dense full (and the hook, if any,
**                   did not grow it); outputs complete up to t_final
**                   (the start of the step that could not be stored)
**     the hook's negative WS_HOOK_TICK return (e.g. WS_EINTR): stopped
**                   on request; outputs complete up to t_final
**     WS_ECONVERGE  event root finder failed (practically impossible)
**
**  Notes:
**  1) Events: after each accepted step g is evaluated at the step end; g[i]
**     from <0 to >=0 is a rising, from >0 to <=0 a falling event.  The
**     root is then found on the dense output by Brent's method, to about
**     4 eps |t|.  A zero of g at t0 is not an event.  Steps are never
**     shortened for events, so two roots of one g inside one step go
**     unseen.  Within a step events are reported in time order.
**  2) A terminal event stops the integration at its time: t_final,
**     y_final, the last t_steps entry are the event point; t_eval samples
**     after it are not filled.
**  3) n_ev counts the events located even when t_ev is NULL.
**  4) t_eval samples come from the dense output of the step covering
**     them; samples equal to t0 get y0 exactly.  The 3 extra dense-output
**     stages are computed only for steps with a sample inside, a sign
**     change of an event function, or when out->dense stores them: the
**     domain events of a trajectory cost one event evaluation per step.
**  6) out->dense, if set, receives the continuous extension of every
**     stored step (ws_ode_dense_record evaluates it), for a dense-output
**     solution over the whole span.
**  5) t0 == t_end returns at once with status 0 and the initial state.
*/
/* Room for one more step's outputs, asking the hook to grow full buffers. */
static int ws__room(ws_ode_output *out, long nfound)
{
    int tries;
    for (tries = 0; tries < 2; tries++) {
        int full = (out->t_steps != NULL && out->n_steps >= out->cap_steps)
                   || (out->t_ev != NULL && out->n_ev + nfound > out->cap_ev)
                   || (out->dense != NULL && out->n_dense >= out->cap_dense);
        if (!full) return 1;
        if (out->hook == NULL || tries > 0) return 0;
        if (out->hook(out, WS_HOOK_GROW, out->hook_ctx) != 0) return 0;
    }
    return 0;
}

int ws_ode_solve(const ws_ode_problem *p, double t0, const double *y0,
                 double t_end, ws_ode_output *out)
{
    ws_ode_state s;
    int n, i, rc, status = WS_OK, ne, nfound, term_hit;
    long ie = 0, k;
    double dir, gold[WS_ODE_EMAX], gnew[WS_ODE_EMAX], t_stop;
    double y_stop[WS_ODE_NMAX];
    long count[WS_ODE_EMAX];
    double te[WS_ODE_EMAX]; int wh[WS_ODE_EMAX];

    if (out == NULL) return WS_EPARAM;
    out->n_eval_done = out->n_steps = out->n_ev = out->n_dense = 0;
    out->nfev = out->naccept = out->nreject = 0;
    out->t_final = t0;

    rc = ws_ode_check(p);
    if (rc == WS_OK && (y0 == NULL || !isfinite(t0) || !isfinite(t_end)
                        || !ws__finite(p->n, y0)))
        rc = WS_EPARAM;
    if (rc == WS_OK) {
        dir = (t_end >= t0) ? 1.0 : -1.0;
        if (out->n_eval < 0 || out->cap_steps < 0 || out->cap_ev < 0 || out->cap_dense < 0)
            rc = WS_EPARAM;
        else if (out->n_eval > 0 && (out->t_eval == NULL || out->y_eval == NULL))
            rc = WS_EPARAM;
        for (k = 0; rc == WS_OK && k < out->n_eval; k++) {
            double tk = out->t_eval[k];
            if (!isfinite(tk) || (tk - t0) * dir < 0.0 || (tk - t_end) * dir > 0.0
                || (k > 0 && (tk - out->t_eval[k - 1]) * dir < 0.0))
                rc = WS_EPARAM;
        }
    }
    if (rc) { out->status = rc; return rc; }

    n = p->n;
    dir = (t_end >= t0) ? 1.0 : -1.0;
    ne = p->nevents;
    for (i = 0; i < n; i++) out->y_final[i] = y0[i];

    while (ie < out->n_eval && out->t_eval[ie] == t0) {
        for (i = 0; i < n; i++) out->y_eval[ie * n + i] = y0[i];
        ie++;
    }
    out->n_eval_done = ie;
    if (out->t_steps != NULL) {
        if (!ws__room(out, 0) && out->n_steps >= out->cap_steps) {
            out->status = WS_EBUFFER; return WS_EBUFFER;
        }
        out->t_steps[0] = t0;
        if (out->y_steps) for (i = 0; i < n; i++) out->y_steps[i] = y0[i];
        out->n_steps = 1;
    }
    if (t0 == t_end) { out->status = WS_OK; return WS_OK; }

    rc = ws_ode_init(&s, p, t0, y0, t_end);
    out->nfev = s.nfev;
    if (rc) { out->status = rc; return rc; }
    /* the extra stages of the dense output are computed only for the steps
       that need them: a sample inside, a sign change of an event function,
       or a stored dense output */
    s.dense_off = (out->n_eval == 0 && ne == 0 && out->dense == NULL);
    s.dense_lazy = 1;

    for (i = 0; i < ne; i++) count[i] = 0;
    if (ne > 0) {
        rc = p->events(t0, y0, gold, p->ctx);
        if (rc) rc = ws__cbstat(rc);
        else if (!ws__finite(ne, gold)) rc = WS_ENONFINITE;
        if (rc) { out->status = rc; return rc; }
    }

    for (;;) {
        if (out->hook != NULL && s.naccept > 0 && s.naccept % WS_ODE_TICK == 0) {
            rc = out->hook(out, WS_HOOK_TICK, out->hook_ctx);
            if (rc < 0) { status = rc; break; }
        }
        rc = ws_ode_step(&s, p);
        out->nfev = s.nfev; out->naccept = s.naccept; out->nreject = s.nreject;
        if (rc) { status = rc; break; }
        if (out->dense != NULL || (ie < out->n_eval && (out->t_eval[ie] - s.t) * dir <= 0.0)) {
            rc = ws_ode_dense_prepare(&s, p);
            out->nfev = s.nfev;
            if (rc) { status = rc; break; }
        }

        t_stop = s.t;
        term_hit = 0;
        nfound = 0;
        if (ne > 0) {
            rc = p->events(s.t, s.y, gnew, p->ctx);
            if (rc) rc = ws__cbstat(rc);
            else if (!ws__finite(ne, gnew)) rc = WS_ENONFINITE;
            if (rc) { status = rc; break; }
            for (i = 0; i < ne && rc == WS_OK; i++) {
                int up = (gold[i] < 0.0 && gnew[i] >= 0.0);
                int down = (gold[i] > 0.0 && gnew[i] <= 0.0);
                int d = p->direction[i];
                double tr;
                if (!((up && d >= 0) || (down && d <= 0))) {
                    /* a dip below zero inside the step, where asked for */
                    double ta = s.t_old, ga = gold[i], tb, gb = 0.0;
                    int q, hit = 0;
                    if (!(d < 0 && p->probe[i] > 0.0 && gold[i] > 0.0 && gnew[i] > 0.0
                          && gold[i] <= p->probe[i] && gnew[i] <= p->probe[i]))
                        continue;
                    rc = ws_ode_dense_prepare(&s, p);
                    out->nfev = s.nfev;
                    for (q = 1; rc == WS_OK && q <= WS_ODE_PROBES; q++) {
                        tb = s.t_old + (s.t - s.t_old) * q / (WS_ODE_PROBES + 1);
                        rc = ws__gdense(&s, p, i, tb, &gb);
                        if (rc == WS_OK && gb <= 0.0) { hit = 1; break; }
                        ta = tb; ga = gb;
                    }
                    if (rc) break;
                    if (!hit) continue;
                    rc = gb == 0.0 ? (tr = tb, WS_OK) : ws__brent(&s, p, i, ta, ga, tb, gb, &tr);
                    if (rc) break;
                } else if (gnew[i] == 0.0) tr = s.t;
                else {
                    rc = ws_ode_dense_prepare(&s, p);
                    out->nfev = s.nfev;
                    if (!rc) rc = ws__brent(&s, p, i, s.t_old, gold[i], s.t, gnew[i], &tr);
                }
                if (rc) break;
                /* insertion keeps the list in time order, ties by index */
                for (k = nfound; k > 0 && (te[k - 1] - tr) * dir > 0.0; k--) {
                    te[k] = te[k - 1]; wh[k] = wh[k - 1];
                }
                te[k] = tr; wh[k] = i;
                nfound++;
            }
            if (rc) { status = rc; break; }
            for (k = 0; k < nfound; k++) {
                if (p->terminal[wh[k]] > 0
                    && count[wh[k]] + 1 >= p->terminal[wh[k]]) {
                    term_hit = 1;
                    nfound = (int)k + 1;
                    t_stop = te[k];
                    break;
                }
                count[wh[k]]++;
            }
        }

        /* all outputs of this step must fit, or none is stored */
        if (!ws__room(out, nfound)) {
            /* t_final, y_final still hold the previous step end */
            status = WS_EBUFFER;
            break;
        }

        for (k = 0; k < nfound; k++) {
            double ye[WS_ODE_NMAX];
            if (te[k] == s.t) {
                for (i = 0; i < n; i++) ye[i] = s.y[i];
            } else {
                rc = ws_ode_dense(&s, te[k], ye);
                if (rc) break;
            }
            if (out->t_ev != NULL) {
                out->t_ev[out->n_ev] = te[k];
                if (out->y_ev) for (i = 0; i < n; i++) out->y_ev[out->n_ev * n + i] = ye[i];
                if (out->which_ev) out->which_ev[out->n_ev] = wh[k];
            }
            out->n_ev++;
            if (term_hit && k == nfound - 1)
                for (i = 0; i < n; i++) y_stop[i] = ye[i];
        }
        if (rc) { status = rc; break; }
        if (term_hit) count[wh[nfound - 1]]++;
        else for (i = 0; i < n; i++) y_stop[i] = s.y[i];

        while (ie < out->n_eval && (out->t_eval[ie] - t_stop) * dir <= 0.0) {
            if (out->t_eval[ie] == t_stop) {
                for (i = 0; i < n; i++) out->y_eval[ie * n + i] = y_stop[i];
            } else {
                rc = ws_ode_dense(&s, out->t_eval[ie], out->y_eval + ie * n);
                if (rc) break;
            }
            ie++;
            if (out->hook != NULL && ie % (64 * WS_ODE_TICK) == 0) {
                rc = out->hook(out, WS_HOOK_TICK, out->hook_ctx);
                if (rc < 0) break;
                rc = 0;
            }
        }
        out->n_eval_done = ie;
        if (rc) { status = rc; break; }

        if (out->dense != NULL) {
            double *rec = out->dense + out->n_dense * WS_ODE_DENSE_LEN(n);
            int j;
            rec[0] = s.t_old; rec[1] = s.h_last;
            for (j = 0; j < 8; j++)
                for (i = 0; i < n; i++) rec[2 + j * n + i] = s.rcont[j][i];
            out->n_dense++;
        }
        if (out->t_steps != NULL) {
            out->t_steps[out->n_steps] = t_stop;
            if (out->y_steps)
                for (i = 0; i < n; i++) out->y_steps[out->n_steps * n + i] = y_stop[i];
            out->n_steps++;
        }
        out->t_final = t_stop;
        for (i = 0; i < n; i++) out->y_final[i] = y_stop[i];

        if (term_hit) { status = WS_WTERMINAL; break; }
        if (s.t == t_end) { status = WS_OK; break; }
        for (i = 0; i < ne; i++) gold[i] = gnew[i];
    }
    out->nfev = s.nfev;
    out->status = status;
    return status;
}
