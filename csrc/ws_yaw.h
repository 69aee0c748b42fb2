/*
 * ws_yaw.h - 3D contact of a yawed wheelset with arbitrary wheel and rail
 * profiles, its no-slip rates, and the kinematic motion (wavelength,
 * trajectories with contact jumps).
 *
 * Profiles and frames are those of ws_profile.h (rho(Yb) splines in the body
 * frame, rail heights Z(Y) in the track frame, index 0 left).  The body
 * rotation is R = Rx(theta) Rz(psi) Ry(phi) of the paper's (11); the spin phi
 * does not move a surface of revolution and never enters the contact.
 *
 * Pose variables: (y, psi), the lateral displacement and the yaw; the roll
 * theta and the centre height zc are solved so that both wheels touch.  (y,
 * psi) rather than the bicone's (psi, theta) because for real profiles the
 * roll is not a single-valued coordinate of the motion (it jumps with the
 * contact), while y and psi stay continuous through every jump.
 *
 * The rail does not vary along the track, so the gap of a wheel point is its
 * height above the rail profile at its lateral position Y: the X of the
 * point drops out.  The wheel point (Yb, delta) of the circle of radius
 * rho(Yb) sits in the body frame at (rho sin delta, Yb, -rho cos delta), and
 * in the track frame at (0, y, zc) + Rx(theta) Rz(psi) of it; each circle
 * projects onto the (Y, Z) plane as an ellipse.  For each Yb the lowest
 * point of that ellipse over the rail (the minimum of the vertical gap over
 * delta) traces the envelope; the contact is where the envelope's gap has
 * its global minimum, zero.  At that point the gap is stationary in both
 * surface parameters, so the surfaces share their tangent plane: rigid
 * contact, no approximation.  At zero yaw delta = 0 and this is exactly
 * ws_pcontact2d_solve.
 */
#ifndef WS_YAW_H
#define WS_YAW_H

#include "ws_profile.h"
#include "ws_ode.h"

typedef struct {
    double y, psi;             /* the pose given                                   [m], [rad] */
    double roll;               /* theta, rotation about the track axis, left up +  [rad] */
    double zc;                 /* height of the centre in the track frame          [m]   */
    double wheel_axial[2];     /* Yb of each contact point                         [m]   */
    double delta[2];           /* angle of the contact on its wheel circle, 0 at the
                                  circle's lowest point in the body frame          [rad] */
    double p[2][3];            /* contact points in the track frame; X relative to
                                  the centre's X                                   [m]   */
    double normal[2][3];       /* unit normal, from the wheel into the rail        [1]   */
    double rolling_radius[2];  /* rho at the contact, distance from the axle       [m]   */
    double contact_angle[2];   /* tilt of the normal from the vertical in the
                                  cross-section, positive where the rail rises
                                  towards the field side                           [rad] */
    double shift[2];           /* signed distance of the contact ahead (+) of the
                                  vertical plane through the axle                  [m]   */
    double gap2[2];            /* gap of the next-lowest local minimum above the
                                  contact's (+inf if none; NaN if not scanned)     [m]   */
    double wheel_axial2[2];    /* Yb of that minimum (NaN if none)                 [m]   */
    int flange[2];             /* 1 where the contact angle exceeds 45 degrees           */
    int edge[2];               /* 1 where the contact lies at the end of a profile's data */
    int hint[4];               /* spline intervals of the contact (wheels, rails): a
                                  seed for nearby solves, no meaning outside        */
} ws_ycontact;

/*
 * ws_ycontact_solve - the contact of both wheels at pose (y, psi).
 * Given:    pg; y [m]; psi [rad], |psi| < 0.2; near: a contact at a nearby
 *           pose whose branches seed the iteration, or NULL (global search)
 * Returned: c (gap2, wheel_axial2 from a global scan at the solution: the
 *           contact is the global minimum of each wheel's gap)
 * Status:   0; WS_WEDGE if a contact lies at the end of a profile's data;
 *           WS_ENOCONTACT; WS_ECONVERGE; WS_ENONFINITE; WS_EDOMAIN (|psi|)
 */
int ws_ycontact_solve(const ws_pgeom *pg, double y, double psi, const ws_ycontact *near,
                      ws_ycontact *c);

/*
 * ws_ycontact_track - the contact at (y, psi) on the branches of `from`
 * (the local minima that continue from its contact points), without the
 * global scan: fast, smooth in the pose, and blind to jumps.
 * Returned: c (gap2, wheel_axial2 are NaN)
 * Status:   0; WS_ECONVERGE where a branch ends (a fold of the gap) or the
 *           roll iteration fails; WS_EDOMAIN; WS_ENONFINITE
 * Notes:    Newton's method on the five unknowns together (the roll and the
 *           surface point (Yb, delta) of each wheel: the gap stationary on
 *           both, equal on both), continued through intermediate poses
 *           where from's pose is far; where that leaves its guards (see
 *           ws_yaw.c: joint_track), the nested iterations of
 *           ws_ycontact_solve from the same seed.  Both converge the same
 *           equations to rounding: they agree to about 1e-15 m.
 */
int ws_ycontact_track(const ws_pgeom *pg, double y, double psi, const ws_ycontact *from,
                      ws_ycontact *c);

/*
 * ws_ycontact_other - for each wheel, the lowest local minimum of its gap
 * other than the contact's, minus the contact's gap, at the contact's pose,
 * roll and height (a global scan).  Negative: the contact of `c` is not the
 * global minimum any more (the contact has jumped); the zero is the jump.
 * Returned: dg[2] [m] (+inf if a wheel has no other minimum); Yb2[2] [m]
 * Status:   0; WS_ENOCONTACT
 */
int ws_ycontact_other(const ws_pgeom *pg, const ws_ycontact *c, double dg[2], double Yb2[2]);

/*
 * ws_yrates - rates of rolling without slip at forward speed v.
 * Given:    c (a contact); v [m/s]
 * Returned: r = (dpsi/dt, dtheta/dt, dphi/dt, dy/dt, dz/dt)
 * Status:   0; WS_ESINGULAR if the line through the contact points meets
 *           the centre's track-parallel direction (no finite rate)
 * Notes:    both material contact points are at rest, so the body turns
 *           about the line through them: omega = lambda (P0 - P1), the
 *           centre moves at omega x (C - P0), and e1 . (that) = v fixes
 *           lambda.  omega = theta' e1 + psi' Rx e3 + phi' Rx Rz e2 gives
 *           the Euler rates.  For the bicone this is (44)-(46) corrected.
 */
int ws_yrates(const ws_ycontact *c, double v, double r[5]);

/* ------------------------------------------------------------ motion */

/* Options of the motion.  The state is (y, psi) against the distance s
   travelled along the track (s = v t; the path does not depend on v). */
typedef struct {
    double rtol, atol;    /* DOP853 tolerances on (y, psi) [1], [m or rad]      */
    int max_jumps;        /* a motion with more contact jumps stops (WS_EMAXSTEPS) */
    long max_steps;       /* per smooth piece                                   */
    int nested;           /* 1: follow the contact by the nested iterations alone
                             (roll around Yb around delta: slower, the reference
                             of the joint Newton step); 0: joint Newton first   */
} ws_ymotion_opts;

/* One contact jump found on a motion */
typedef struct {
    double s;             /* distance along the track at the jump             [m]   */
    double y, psi;        /* pose at the jump (continuous)                    [m], [rad] */
    int wheel;            /* 0 left, 1 right                                        */
    double from, to;      /* Yb of the contact just before / after            [m]   */
} ws_yjump;

/*
 * ws_ywavelength - wavelength of the kinematic oscillation through (y_max, 0).
 * Given:    pg; y_max [m] (the lateral position at which psi = 0: for a
 *           symmetric pair the amplitude); opts; jumps/cap_jumps (may be NULL/0)
 * Returned: lambda [m]; y_min, the lateral position at the next psi = 0 [m];
 *           *njumps (all of them, also beyond cap_jumps), jumps[] on the
 *           half orbit from y_max to y_min
 * Status:   0; WS_ENOORBIT if psi does not return to zero within 100 m of
 *           track; WS_EDOMAIN where a contact reaches the flange (contact
 *           angle 45 degrees: the single-point kinematic model ends there);
 *           integrator and contact statuses (WS_EMAXSTEPS for too many jumps)
 * Notes:    the motion is reversible: (y, psi, s) -> (y, -psi, -s) maps
 *           motions onto motions (the rails are prismatic, the wheels
 *           axisymmetric), so an orbit through psi = 0 at y_max is closed
 *           and its second half mirrors the first: lambda = 2 s_half, with
 *           s_half the distance to the next psi = 0.  Jumps are located as
 *           events on the state (ws_ycontact_other = 0); the integration
 *           stops there and restarts on the new branch, so no step uses a
 *           branch past its jump.
 */
int ws_ywavelength(const ws_pgeom *pg, double y_max, const ws_ymotion_opts *opts,
                   double *dwork, long cap_dense, double *lambda, double *y_min,
                   ws_yjump *jumps, int cap_jumps, int *njumps);

/* the most contact jumps on half an orbit that ws_ysimulate handles */
#define WS_YHALF_JUMPS 64

/* caller-owned work for ws_ysimulate, one per sample */
typedef struct {
    double u;        /* the sample's place on the half orbit [m] */
    long i;          /* its index                                */
    int mirror;      /* 1 on the orbit's second half             */
} ws_ysample;

/*
 * ws_ysimulate - the motion from (y0, psi0), sampled at distances s_eval.
 * Given:    pg; y0 [m], psi0 [rad]; s_eval[n], non-decreasing, any sign [m]
 *           (s = v t); opts; work[n]; uwork[3 n]; dwork[cap_dense *
 *           WS_ODE_DENSE_LEN(2)], room for the dense output of cap_dense
 *           steps (may be NULL/0); jumps/cap_jumps (may be NULL/0)
 * Returned: out_x[n][2] = (y, psi) at each s_eval; cout[n] the contact there
 *           (may be NULL; gap2 is NaN where the contact was followed along
 *           its branch); lambda, the wavelength of the orbit [m]; jumps,
 *           *njumps: every jump in [s_eval[0], s_eval[n-1]], in order
 * Status:   0; WS_EPARAM; WS_ENOORBIT (psi does not reach 0 within 100 m:
 *           not an oscillation); WS_EDOMAIN (a contact reaches the flange,
 *           as ws_ywavelength); WS_EMAXSTEPS (more than WS_YHALF_JUMPS or
 *           max_jumps jumps); integrator and contact statuses
 * Notes:    every motion that crosses psi = 0 is closed (reversibility, see
 *           ws_ywavelength): the motion is integrated forward to the first
 *           psi = 0 at s1 and then over the half orbit to the next, which
 *           gives its length lambda/2; every sample is mapped onto that half
 *           (sigma = (s - s1) mod lambda; the second half is the first run
 *           backwards with psi mirrored) and evaluated on the dense output
 *           of the half orbit's steps, kept in dwork.  So a long span costs
 *           no more integration than half a period, and the phase error
 *           does not grow with the number of periods beyond that of lambda.
 *           Where the half orbit takes more than cap_dense steps, it is
 *           integrated a second time with the samples (the same steps: the
 *           same result to rounding, at twice the cost).  The contact at
 *           each sample is tracked from the previous sample on the same
 *           smooth piece (from the piece's start for its first sample).
 */
int ws_ysimulate(const ws_pgeom *pg, double y0, double psi0, const double *s_eval, long n,
                 const ws_ymotion_opts *opts, ws_ysample *work, double *uwork,
                 double *dwork, long cap_dense, double *out_x, ws_ycontact *cout,
                 double *lambda, ws_yjump *jumps, int cap_jumps, int *njumps);

#endif
