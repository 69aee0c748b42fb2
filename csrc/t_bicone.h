/*
 * t_bicone.h - the paper's bicone as profiles for the C validation programs
 * (t_profile.c, t_yaw.c): the closed forms of the bicone are the reference
 * for the profile machinery.
 */
#ifndef T_BICONE_H
#define T_BICONE_H
#include <math.h>
#include "wheelset.h"
#include "ws_profile.h"

/*
 * The bicone of g as a profile pair: wheels rho = R - h |Yb| - curv (|Yb| - d0)^2
 * over +-70 mm about each nominal contact (curv = 0: the cones), rails circles
 * of radius r about the rail axes (d, -z0) over +-150 mm, np points each.
 * x, f: the caller's [4][np] arrays; w: [4][WS_SPLINE_WORK(np)].  Returns
 * ws_pgeom_init's status.
 */
static int t_bicone_pair(const ws_geometry *g, ws_pgeom *pg, double scan, double curv, int np,
                         double *x, double *f, double *w)
{
    int i, k;
    const double *xp[4], *fp[4];
    double *wp[4];
    int n[4];
    for (k = 0; k < 4; k++) {
        xp[k] = x + k * np; fp[k] = f + k * np; wp[k] = w + k * WS_SPLINE_WORK(np); n[k] = np;
    }
    for (i = 0; i < np; i++) {
        double s = -0.07 + 0.14 * i / (np - 1), u = -0.15 + 0.30 * i / (np - 1);
        x[i] = g->d0 + s;
        f[i] = g->R - g->h * x[i] - curv * s * s;
        x[np + i] = -g->d0 + s;
        f[np + i] = g->R + g->h * x[np + i] - curv * s * s;
        for (k = 2; k < 4; k++) {
            x[k * np + i] = (k == 2 ? g->d : -g->d) + u;
            f[k * np + i] = -g->z0 + sqrt(g->r * g->r - u * u);
        }
    }
    return ws_pgeom_init(pg, xp, fp, n, wp, scan);
}

#endif
