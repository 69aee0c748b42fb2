/* ws_internal.h - small formulas shared by several files of the core (not public). */
#ifndef WS_INTERNAL_H
#define WS_INTERNAL_H
#include "wheelset.h"

/* C = (cos theta cos psi - l) / cos^2 psi, the bracket of (43)-(46) */
static inline double ws__C(const ws_geometry *g, double cp, double ct)
{
    return (ct * cp - g->l) / (cp * cp);
}

/* The denominator of B in (43): C (k - C) h^2 + sin^2 theta q^2 */
static inline double ws__bden(const ws_geometry *g, double C, double st, double q2)
{
    return C * (g->k - C) * g->h * g->h + st * st * q2;
}

/* ws_rates that also returns the cosines and sines it used,
   cs = (cos psi, sin psi, cos theta, sin theta): the trajectory keeps them
   for the domain check at the same state (ws_field.c) */
int ws__rates_cs(const ws_geometry *g, double psi, double theta, double v, double rates[3],
                 double cs[4]);

/* ws_domain from those cosines and sines (ws_geometry.c) */
int ws__domain_cs(const ws_geometry *g, const double cs[4], double m[3]);

#endif
