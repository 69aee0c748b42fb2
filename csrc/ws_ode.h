/*
 * ws_ode.h - adaptive DOP853 integrator (Hairer's explicit Runge-Kutta pair
 * of order 8 with 5th/3rd order error estimators), 7th order dense output,
 * event location and sampling at requested times.
 *
 * Reference: E. Hairer, S.P. Norsett, G. Wanner, "Solving Ordinary
 * Differential Equations I", 2nd ed., Springer 1993, sec. II.5 and II.10,
 * and the Fortran code dop853.f of Hairer & Wanner.
 *
 * Pure C99, no allocation, no global mutable state: all the working storage
 * lives in caller-owned structs, so distinct structs may be used from
 * distinct threads concurrently.
 */
#ifndef WS_ODE_H
#define WS_ODE_H

#include "ws_status.h"

#define WS_ODE_NMAX 16   /* maximum state dimension */
#define WS_ODE_EMAX 8    /* maximum number of event functions */

/* Right-hand side: fills dydt[0..n-1].  Returns 0 on success; any nonzero
 * value stops the integration.  A ws error code (WS_EPARAM..WS_EBUFFER) is
 * passed through as the status, anything else becomes WS_ERHS. */
typedef int (*ws_rhs_fn)(double t, const double *y, double *dydt, void *ctx);

/* Event functions: fills g[0..nevents-1]; event i occurs where g[i] changes
 * sign.  Same return convention as ws_rhs_fn. */
typedef int (*ws_event_fn)(double t, const double *y, double *g, void *ctx);

typedef struct {
    int n;                       /* state dimension, 1..WS_ODE_NMAX */
    ws_rhs_fn rhs; void *ctx;    /* ctx is passed to rhs and events */
    double rtol[WS_ODE_NMAX];    /* per component, > 0 */
    double atol[WS_ODE_NMAX];    /* per component, >= 0 */
    double max_step;             /* > 0, may be INFINITY */
    double first_step;           /* 0 = automatic initial step (Hairer's hinit) */
    long   max_steps;            /* > 0: limit on accepted+rejected steps */
    /* events (nevents may be 0) */
    int nevents; ws_event_fn events;
    int direction[WS_ODE_EMAX];  /* 0 any, +1 only rising (g goes - to +), -1 only falling */
    int terminal[WS_ODE_EMAX];   /* 0 = not terminal, N>0: stop after the N-th occurrence */
    /* testing / special use: >0 = take steps of exactly this size (the last
     * one shortened to hit t_end) with no error control; 0 = adaptive.
     * MUST be set (to 0 normally): zero-initialise the struct. */
    double fixed_step;
    /* 1: a negative status from rhs at a trial point (the rhs left its
     * domain) rejects the step and retries with a quarter of it, so the
     * solution can approach the edge of the domain until an event inside
     * it stops the integration (or the step size underflows); 0: such a
     * status ends the integration at once. */
    int shrink_on_rhs_error;
    /* > 0 for a falling event (direction -1): where the event function is
     * positive and at most probe[i] at both ends of a step, it is also
     * evaluated at WS_ODE_PROBES interior points of the step's dense output,
     * so that a dip below zero between two step ends (a path tangent to the
     * event's zero set) is not missed; 0: step ends only.  MUST be set (to 0
     * normally): zero-initialise the struct. */
    double probe[WS_ODE_EMAX];
} ws_ode_problem;

#define WS_ODE_PROBES 3

/* Caller-owned stepper state.  Treat as opaque except for the fields marked
 * "public" which may be read. */
typedef struct {
    int n;
    double t;                    /* public: current time (end of last step) */
    double t_old;                /* public: start of the last accepted step */
    double y[WS_ODE_NMAX];       /* public: current state */
    double f[WS_ODE_NMAX];       /* public: rhs at (t, y) */
    double t_end, dir;           /* target time, +1 or -1 */
    double h;                    /* signed size of the next trial step */
    double h_last;               /* signed size of the last accepted step */
    double k[16][WS_ODE_NMAX];   /* stage derivatives (12 + FSAL + 3 dense) */
    double rcont[8][WS_ODE_NMAX];/* dense-output coefficients of last step */
    double ynew[WS_ODE_NMAX], ytmp[WS_ODE_NMAX], inc[WS_ODE_NMAX]; /* scratch */
    double facold;               /* controller memory (Lund stabilisation) */
    int reject;                  /* last attempt was rejected */
    int dense_ok;                /* rcont valid for [t_old, t] */
    int dense_off;               /* 1: skip the 3 extra stages (no dense) */
    int dense_lazy;              /* 1: leave them to ws_ode_dense_prepare, called
                                    only for the steps whose dense output is used */
    int dense_pending;           /* the last step's extra stages are not computed yet */
    double y_old[WS_ODE_NMAX];   /* state at t_old (for the lazy dense output) */
    long nfev, nstep, naccept, nreject;   /* public counters */
} ws_ode_state;

int ws_ode_check(const ws_ode_problem *p);
int ws_ode_init(ws_ode_state *s, const ws_ode_problem *p,
                double t0, const double *y0, double t_end);
int ws_ode_step(ws_ode_state *s, const ws_ode_problem *p);
int ws_ode_dense(const ws_ode_state *s, double t, double *y);
int ws_ode_dense_prepare(ws_ode_state *s, const ws_ode_problem *p);

/* Dense-output store: one record per accepted step, laid out as
 * t_old, h, rcont[8][n] (the step's start, signed size and the coefficients
 * of its continuous extension). */
#define WS_ODE_DENSE_LEN(n) (2 + 8 * (n))

/* Reasons for calling ws_ode_output.hook */
#define WS_HOOK_GROW 1   /* a buffer is full: enlarge it (and its cap_*) and return 0 */
#define WS_HOOK_TICK 2   /* a periodic call during long work: 0 goes on, a negative ws code stops */

/* The driver most callers use. */
typedef struct ws_ode_output ws_ode_output;
struct ws_ode_output {
    /* inputs: caller-owned buffers */
    const double *t_eval; long n_eval;  /* sorted in the direction of integration, within [t0, t_end]; may be NULL/0 */
    double *y_eval;                     /* n_eval*n, row-major, filled by dense output */
    double *t_steps; double *y_steps; long cap_steps;   /* optional (t_steps NULL = off; y_steps may be NULL): t0 and every accepted step end */
    double *t_ev; double *y_ev; int *which_ev; long cap_ev; /* optional (t_ev NULL = off; y_ev, which_ev may be NULL): every located event in order of occurrence */
    double *dense; long cap_dense;      /* optional (NULL = off): the dense output of every accepted step, WS_ODE_DENSE_LEN(n) doubles each */
    /* optional (NULL = none): called with WS_HOOK_GROW when t_steps, t_ev
       or dense is full (it may enlarge them: move the pointers, raise the
       cap_* fields; a nonzero return or a buffer still full ends the run
       with WS_EBUFFER), and with WS_HOOK_TICK about every WS_ODE_TICK
       steps or samples (a negative return, e.g. WS_EINTR, ends the run
       with that status).  It runs on the integrating thread. */
    int (*hook)(ws_ode_output *out, int why, void *hook_ctx);
    void *hook_ctx;
    /* outputs */
    long n_eval_done, n_steps, n_ev, n_dense;    /* how much of each buffer was filled */
    long nfev, naccept, nreject;
    double t_final; double y_final[WS_ODE_NMAX];
    int status;                         /* 0 reached t_end, WS_WTERMINAL stopped by a terminal event, negative on failure */
};

/* work between two WS_HOOK_TICK calls: accepted steps, or samples */
#define WS_ODE_TICK 512

/* The state at t from one dense-output record (as ws_ode_dense; t is not
 * range-checked). */
void ws_ode_dense_record(const double *rec, int n, double t, double *y);

int ws_ode_solve(const ws_ode_problem *p, double t0, const double *y0,
                 double t_end, ws_ode_output *out);

#endif /* WS_ODE_H */
