/*
 * ws_traj.h - the wheelset's equations of motion as an ODE problem for
 * ws_ode, in physical time t or in the pseudo-time tau of (48), with the
 * events users need and the end of the model's domain as terminal events.
 */
#ifndef WS_TRAJ_H
#define WS_TRAJ_H
#include "wheelset.h"
#include "ws_ode.h"

/* event kinds: g(t) whose sign changes are located */
#define WS_EV_PSI      0   /* psi - value           (value 0: yaw zero crossing)      */
#define WS_EV_THETA    1   /* theta - value                                            */
#define WS_EV_Y        2   /* y - value             (value 0: lateral zero crossing)  */
#define WS_EV_YAW_EXT  3   /* sin theta  (= -dpsi/dt / B): yaw extrema                 */
#define WS_EV_Y_EXT    4   /* dy/dt: lateral extrema                                   */
#define WS_EV_PITCH_EXT 5  /* theta' of (51): pitch extrema                            */
#define WS_EV_X        6   /* x - value: passing a track position                      */
#define WS_TRAJ_NUSER (WS_ODE_EMAX - 3)

typedef struct {
    int kind;        /* WS_EV_*            */
    double value;    /* level, in SI units */
    int direction;   /* 0, +1, -1          */
    int terminal;    /* 0 or stop after N  */
} ws_event_spec;

/* Context of one trajectory; the caller owns it (one per thread). */
typedef struct {
    ws_geometry g;
    double v;        /* forward speed [m/s], non-zero             */
    double x0;       /* track position at t = 0 [m]                */
    int pseudo;      /* 0: state (psi, theta, phi), independent t;
                        1: state (psi, theta, phi, t), independent tau */
    double margin;   /* domain events fire at q^2 = margin, at a
                        normalised B denominator = margin and at a
                        flank margin = margin (ws_domain)           */
    int nuser;
    ws_event_spec ev[WS_TRAJ_NUSER];
    /* (psi, theta, cos psi, sin psi, cos theta, sin theta) of the last
       physical-time rates: the integrator's last stage of a step is at the
       state its domain events are checked at, so they reuse the sines.
       Reset by ws_traj_problem; written only by this trajectory's thread. */
    double cache[6];
} ws_traj;

/* Index of the three built-in domain events in the event vector. */
#define WS_TRAJ_EV_SINGULAR(tr) ((tr)->nuser)      /* |h tan psi| -> 1               */
#define WS_TRAJ_EV_BSING(tr)    ((tr)->nuser + 1)  /* B -> infinity                  */
#define WS_TRAJ_EV_FLANK(tr)    ((tr)->nuser + 2)  /* a contact leaves its cone flank */

int ws_traj_problem(ws_traj *tr, ws_ode_problem *p, const double *rtol, const double *atol,
                    double max_step, long max_steps);

#endif
