/*
 * ws_traj.c - right-hand sides and events of the wheelset trajectory.
 *
 * Only (psi, theta, phi) are integrated: x = x0 + v t (47) is exact, and
 * y, z and the contact follow from the pose (ws_contact_eval), so they are
 * computed afterwards from the samples instead of being integrated with
 * their own truncation error.
 */
#include <math.h>
#include "ws_traj.h"
#include "ws_internal.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static int rhs_physical(double t, const double *y, double *f, void *ctx)
{
    ws_traj *tr = (ws_traj *)ctx;
    int st = ws__rates_cs(&tr->g, y[0], y[1], tr->v, f, tr->cache + 2);
    (void)t;
    tr->cache[0] = st == WS_OK ? y[0] : NAN;
    tr->cache[1] = y[1];
    return st;
}

static int rhs_pseudo(double tau, const double *y, double *f, void *ctx)
{
    const ws_traj *tr = (const ws_traj *)ctx;
    (void)tau;
    return ws_pseudo_rates(&tr->g, y[0], y[1], tr->v, f);
}

static int events(double t, const double *y, double *gv, void *ctx)
{
    const ws_traj *tr = (const ws_traj *)ctx;
    double psi = y[0], theta = y[1], time = tr->pseudo ? y[3] : t, m[3], yy, zz, f[2];
    int i, st;
    /* the sines of the step's last stage, computed at this very state */
    st = psi == tr->cache[0] && theta == tr->cache[1] ? ws__domain_cs(&tr->g, tr->cache + 2, m)
                                                      : ws_domain(&tr->g, psi, theta, m);
    if (st) return st;
    gv[WS_TRAJ_EV_SINGULAR(tr)] = m[0] - tr->margin;
    gv[WS_TRAJ_EV_BSING(tr)] = m[1] - tr->margin;
    gv[WS_TRAJ_EV_FLANK(tr)] = m[2] - tr->margin;
    for (i = 0; i < tr->nuser; i++) {
        const ws_event_spec *e = &tr->ev[i];
        switch (e->kind) {
        case WS_EV_PSI: gv[i] = psi - e->value; break;
        case WS_EV_THETA: gv[i] = theta - e->value; break;
        case WS_EV_Y:
            if ((st = ws_position(&tr->g, psi, theta, &yy, &zz))) return st;
            gv[i] = yy - e->value;
            break;
        case WS_EV_YAW_EXT: gv[i] = sin(theta); break;
        case WS_EV_Y_EXT:
            /* the sign of dy/dt must not depend on the sign of v */
            if ((st = ws_position_rate(&tr->g, psi, theta, tr->v > 0 ? 1.0 : -1.0, &yy, &zz)))
                return st;
            gv[i] = yy;
            break;
        case WS_EV_PITCH_EXT:
            if ((st = ws_field_pseudo(&tr->g, psi, theta, f))) return st;
            gv[i] = f[1];
            break;
        case WS_EV_X: gv[i] = tr->x0 + tr->v * time - e->value; break;
        default: return WS_EPARAM;
        }
    }
    return WS_OK;
}

/*
 * ws_traj_problem - fill an ODE problem for the trajectory described by tr.
 * Given:   tr (geometry, v != 0, x0, pseudo, margin in (0, 1), user events);
 *          rtol[n] > 0, atol[n] >= 0 per component (psi, theta, phi, and t
 *          in pseudo-time: n = 3 or 4), max_step > 0, max_steps > 0
 * Returned: p
 * Status:  WS_OK or WS_EPARAM.
 * Notes:   three domain events are always appended: the approach to the
 *          singular lines, and (terminal in physical time only) to a
 *          singular B and to the edge of a cone flank; the trajectory ends
 *          there with the samples before intact.
 */
int ws_traj_problem(ws_traj *tr, ws_ode_problem *p, const double *rtol, const double *atol,
                    double max_step, long max_steps)
{
    int i, n;
    if (!(isfinite(tr->v) && tr->v != 0.0) || !isfinite(tr->x0)) return WS_EPARAM;
    if (!(tr->margin > 0.0 && tr->margin < 1.0)) return WS_EPARAM;
    if (tr->nuser < 0 || tr->nuser > WS_TRAJ_NUSER) return WS_EPARAM;
    for (i = 0; i < tr->nuser; i++) {
        if (tr->ev[i].kind < WS_EV_PSI || tr->ev[i].kind > WS_EV_X) return WS_EPARAM;
        if (!isfinite(tr->ev[i].value)) return WS_EPARAM;
    }
    tr->cache[0] = tr->cache[1] = NAN;
    n = tr->pseudo ? 4 : 3;
    p->n = n;
    p->rhs = tr->pseudo ? rhs_pseudo : rhs_physical;
    p->ctx = tr;
    for (i = 0; i < n; i++) { p->rtol[i] = rtol[i]; p->atol[i] = atol[i]; }
    p->max_step = max_step;
    p->first_step = 0.0;
    p->fixed_step = 0.0;
    /* trial stages may land beyond a singular B or a singular line; shrink
       the step so that the domain events, which lie inside, can fire */
    p->shrink_on_rhs_error = 1;
    for (i = 0; i < WS_ODE_EMAX; i++) p->probe[i] = 0.0;
    p->max_steps = max_steps;
    p->nevents = tr->nuser + 3;
    p->events = events;
    for (i = 0; i < tr->nuser; i++) {
        p->direction[i] = tr->ev[i].direction;
        p->terminal[i] = tr->ev[i].terminal;
    }
    p->direction[WS_TRAJ_EV_SINGULAR(tr)] = -1;
    p->terminal[WS_TRAJ_EV_SINGULAR(tr)] = 1;
    /* the pseudo-time flow is defined across a singular B (ws_pseudo_rates) */
    p->direction[WS_TRAJ_EV_BSING(tr)] = -1;
    p->terminal[WS_TRAJ_EV_BSING(tr)] = tr->pseudo ? 0 : 1;
    /* likewise the flank edges: the paper's Fig. 5 draws the pseudo-time
       field beyond them, but a physical motion ends there */
    p->direction[WS_TRAJ_EV_FLANK(tr)] = -1;
    p->terminal[WS_TRAJ_EV_FLANK(tr)] = tr->pseudo ? 0 : 1;
    return ws_ode_check(p);
}
