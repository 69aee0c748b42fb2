/*
 * _core.c - the only file that knows Python: NumPy ufuncs over the C core.
 *
 * Every pointwise function of the core becomes a NumPy ufunc whose first four
 * inputs are the geometry (alpha, d0, R0, r), so broadcasting, dtype casting,
 * out= and non-contiguous arrays behave as users of NumPy expect, and NumPy
 * releases the GIL around the loops (no object dtypes).  The last output of
 * each ufunc is the core's status code per element; the Python layer turns it
 * into exceptions.  Failed elements get NaN, so nothing is silently valid.
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#define NPY_NO_DEPRECATED_API NPY_1_25_API_VERSION
#include <numpy/arrayobject.h>
#include <numpy/ufuncobject.h>
#include <numpy/arrayscalars.h>
#include <fenv.h>
#include <math.h>
#include <string.h>

#include "wheelset.h"
#include "ws_orbit.h"
#include "ws_traj.h"
#include "ws_periodic.h"
#include "ws_profile.h"
#include "ws_yaw.h"
#include "ws_dims.h"
#include <limits.h>

/* ---------------------------------------------------------------- kernels */

typedef int (*kernel_fn)(const ws_geometry *g, const double *in, double *out);

typedef struct {
    kernel_fn f;
    int nin;       /* inputs after the four geometry parameters */
    int nout;      /* double outputs (the status output is extra) */
    int core;      /* > 0: one output of this fixed core length instead of nout scalars */
} kdesc;

static int k_geometry(const ws_geometry *g, const double *in, double *o)
{
    (void)in;
    o[0] = g->h; o[1] = g->d; o[2] = g->R; o[3] = g->z0; o[4] = g->k; o[5] = g->l;
    return WS_OK;
}
static int k_position(const ws_geometry *g, const double *in, double *o)
{ return ws_position(g, in[0], in[1], &o[0], &o[1]); }
static int k_B(const ws_geometry *g, const double *in, double *o)
{ return ws_B(g, in[0], in[1], in[2], &o[0]); }
static int k_domain(const ws_geometry *g, const double *in, double *o)
{ return ws_domain(g, in[0], in[1], o); }
static int k_rates(const ws_geometry *g, const double *in, double *o)
{ return ws_rates(g, in[0], in[1], in[2], o); }
static int k_field_pseudo(const ws_geometry *g, const double *in, double *o)
{ return ws_field_pseudo(g, in[0], in[1], o); }
static int k_jacobian_pseudo(const ws_geometry *g, const double *in, double *o)
{ return ws_jacobian_pseudo(g, in[0], in[1], o); }
static int k_first_integral(const ws_geometry *g, const double *in, double *o)
{ return ws_first_integral(g, in[0], in[1], &o[0]); }
static int k_frequencies(const ws_geometry *g, const double *in, double *o)
{
    int st = ws_omega(g, in[0], &o[0]);
    if (!st) st = ws_omega_klingel(g, in[0], &o[1]);
    return st;
}
static int k_equivalent_conicity(const ws_geometry *g, const double *in, double *o)
{ return ws_equivalent_conicity(g, in[0], in[1], &o[0]); }
static int k_joly(const ws_geometry *g, const double *in, double *o)
{ return ws_joly_conicity(g, in[0], &o[0]); }
static int k_linearise(const ws_geometry *g, const double *in, double *o)
{
    ws_linear L;
    int st = ws_linearise(g, in[0], &L);
    o[0] = L.a01; o[1] = L.b10; o[2] = L.omega; o[3] = L.a03; o[4] = L.a21;
    o[5] = L.b30; o[6] = L.b12; o[7] = L.lyapunov; o[8] = L.spin_rate;
    return st;
}
static int k_fixed_points(const ws_geometry *g, const double *in, double *o)
{
    ws_fixed_points fp;
    int st = ws_fixed_points_eval(g, &fp);
    (void)in;
    o[0] = fp.nsaddle; o[1] = fp.psi_saddle; o[2] = fp.eig_saddle;
    o[3] = fp.eig_origin; o[4] = fp.psi_singular;
    return st;
}
#define CONTACT_LEN 26
static int k_contact(const ws_geometry *g, const double *in, double *o)
{
    ws_contact c;
    int i, j, st = ws_contact_eval(g, in[0], in[1], in[2], in[3], &c);
    if (st < 0) return st;
    o[0] = c.y; o[1] = c.z;
    for (i = 0; i < 2; i++) {
        o[2 + i] = c.chi[i]; o[4 + i] = c.delta[i]; o[6 + i] = c.xi[i];
        o[8 + i] = c.gamma[i]; o[10 + i] = c.rolling_radius[i];
        o[12 + i] = c.contact_angle[i];
        for (j = 0; j < 3; j++) {
            o[14 + 3 * i + j] = c.p[i][j];
            o[20 + 3 * i + j] = c.normal[i][j];
        }
    }
    return st;
}
static int k_orbit(const ws_geometry *g, const double *in, double *o)
{
    ws_orbit_info info;
    int st;
    /* in[0] is a user double: casting NaN or 1e300 to int is undefined */
    if (!(in[0] >= WS_AMP_PSI && in[0] <= WS_AMP_LEVEL && in[0] == floor(in[0]))) return WS_EPARAM;
    st = ws_orbit_solve(g, (int)in[0], in[1], &info);
    if (st < 0) return st;
    o[0] = info.psi_max; o[1] = info.theta_max; o[2] = info.y_max; o[3] = info.level;
    o[4] = info.tau_period; o[5] = info.wavelength;
    return st;
}
static int k_orbit_point(const ws_geometry *g, const double *in, double *o)
{ return ws_orbit_point(g, in[0], in[1], &o[0], &o[1]); }
static int k_orbit_limits(const ws_geometry *g, const double *in, double *o)
{ (void)in; return ws_orbit_limits(g, &o[0], &o[1]); }

/* --------------------------------------------------------- generic loop */

static double rd(const char *p) { return *(const double *)p; }

static void generic_loop(char **args, npy_intp const *dims, npy_intp const *steps, void *data)
{
    const kdesc *kd = (const kdesc *)data;
    npy_intp n = dims[0], i;
    int j, nout_d = kd->core > 0 ? kd->core : kd->nout;
    int narg = 4 + kd->nin + (kd->core > 0 ? 1 : kd->nout) + 1;
    npy_intp core_step = kd->core > 0 ? steps[narg] : 0;
    double gp[4] = {NAN, NAN, NAN, NAN}, in[16], out[64];
    ws_geometry g;
    int gst = WS_EPARAM;
    char *ptr[32];
    /* elements between two looks at Python's signals: about a millisecond
       of work for the cheap kernels and for the orbit quadrature */
    npy_intp every = kd->f == k_orbit ? 32 : 16384;
    for (j = 0; j < narg; j++) ptr[j] = args[j];
    for (i = 0; i < n; i++) {
        int st, changed = 0;
        if (i > 0 && i % every == 0) {
            /* NumPy runs this loop without the GIL; take it back briefly
               so that Ctrl-C interrupts a long call (the loop stops, NumPy
               sees the KeyboardInterrupt and returns no result) */
            PyGILState_STATE gs = PyGILState_Ensure();
            int r = PyErr_CheckSignals();
            PyGILState_Release(gs);
            if (r < 0) break;
        }
        for (j = 0; j < 4; j++) {
            double v = rd(ptr[j]);
            /* recompute the derived geometry only when it changes: in the
               common case it is one broadcast scalar */
            if (!(v == gp[j])) { changed = 1; gp[j] = v; }
        }
        if (changed) gst = ws_geometry_init(&g, gp[0], gp[1], gp[2], gp[3]);
        for (j = 0; j < kd->nin; j++) in[j] = rd(ptr[4 + j]);
        if (gst < 0) st = gst;
        else st = kd->f(&g, in, out);
        if (st < 0) for (j = 0; j < nout_d; j++) out[j] = NAN;
        if (kd->core > 0) {
            char *o = ptr[4 + kd->nin];
            for (j = 0; j < nout_d; j++) *(double *)(o + j * core_step) = out[j];
            *(int *)ptr[4 + kd->nin + 1] = st;
        } else {
            for (j = 0; j < kd->nout; j++) *(double *)ptr[4 + kd->nin + j] = out[j];
            *(int *)ptr[4 + kd->nin + kd->nout] = st;
        }
        for (j = 0; j < narg; j++) ptr[j] += steps[j];
    }
    /* Failures are reported per element through the status output; the
       floating-point flags they leave (e.g. cos(NaN)) would only make NumPy
       print a second, vaguer warning. */
    feclearexcept(FE_ALL_EXCEPT);
}

typedef struct {
    const char *name;
    kdesc kd;
    const char *signature;   /* NULL for a plain ufunc */
    const char *doc;
} uspec;

static const uspec USPECS[] = {
    {"geometry", {k_geometry, 0, 6, 0}, NULL, "(alpha,d0,R0,r) -> (h,d,R,z0,k,l,status)"},
    {"position", {k_position, 2, 2, 0}, NULL, "(alpha,d0,R0,r,psi,theta) -> (y,z,status)"},
    {"B", {k_B, 3, 1, 0}, NULL, "(alpha,d0,R0,r,psi,theta,v) -> (B,status)"},
    {"domain", {k_domain, 2, 3, 0}, NULL,
     "(alpha,d0,R0,r,psi,theta) -> (q^2, B denominator/rest, flank margin, status)"},
    {"rates", {k_rates, 3, 3, 0}, NULL, "(alpha,d0,R0,r,psi,theta,v) -> (dpsi,dtheta,dphi,status)"},
    {"field_pseudo", {k_field_pseudo, 2, 2, 0}, NULL, "(alpha,d0,R0,r,psi,theta) -> (psi',theta',status)"},
    {"jacobian_pseudo", {k_jacobian_pseudo, 2, 4, 0}, NULL, "(alpha,d0,R0,r,psi,theta) -> (J00,J01,J10,J11,status)"},
    {"first_integral", {k_first_integral, 2, 1, 0}, NULL, "(alpha,d0,R0,r,psi,theta) -> (Phi,status)"},
    {"frequencies", {k_frequencies, 1, 2, 0}, NULL, "(alpha,d0,R0,r,v) -> (omega,omega_K,status)"},
    {"equivalent_conicity", {k_equivalent_conicity, 2, 1, 0}, NULL, "(alpha,d0,R0,r,v,omega) -> (h*,status)"},
    {"joly_conicity", {k_joly, 1, 1, 0}, NULL, "(alpha,d0,R0,r,r_w) -> (h*,status)"},
    {"linearise", {k_linearise, 1, 9, 0}, NULL, "(alpha,d0,R0,r,v) -> (a01,b10,omega,a03,a21,b30,b12,lyapunov,spin_rate,status)"},
    {"fixed_points", {k_fixed_points, 0, 5, 0}, NULL, "(alpha,d0,R0,r) -> (nsaddle,psi_saddle,eig_saddle,eig_origin,psi_singular,status)"},
    {"contact", {k_contact, 4, 0, CONTACT_LEN}, "(),(),(),(),(),(),(),()->(26),()",
     "(alpha,d0,R0,r,psi,theta,phi,x) -> (packed[26],status)"},
    {"orbit", {k_orbit, 2, 6, 0}, NULL,
     "(alpha,d0,R0,r,kind,amplitude) -> (psi_max,theta_max,y_max,level,tau_period,wavelength,status)"},
    {"orbit_point", {k_orbit_point, 2, 2, 0}, NULL, "(alpha,d0,R0,r,psi_max,u) -> (psi,theta,status)"},
    {"orbit_limits", {k_orbit_limits, 0, 2, 0}, NULL, "(alpha,d0,R0,r) -> (psi_lim,level_lim,status)"},
};
#define NUFUNC ((int)(sizeof USPECS / sizeof USPECS[0]))

static PyUFuncGenericFunction LOOPS[NUFUNC][1];
static void *DATA[NUFUNC][1];
static char TYPES[NUFUNC][48];

/* rotation(psi, theta, phi) -> (R00..R22, status): eq. (11), no geometry */
static void rotation_loop(char **args, npy_intp const *dims, npy_intp const *steps, void *data)
{
    npy_intp i, n = dims[0];
    int j;
    (void)data;
    for (i = 0; i < n; i++) {
        double R[3][3];
        int st = ws_rotation(rd(args[0] + i * steps[0]), rd(args[1] + i * steps[1]),
                             rd(args[2] + i * steps[2]), R);
        for (j = 0; j < 9; j++)
            *(double *)(args[3 + j] + i * steps[3 + j]) = st ? NAN : R[j / 3][j % 3];
        *(int *)(args[12] + i * steps[12]) = st;
    }
}

static PyUFuncGenericFunction ROT_LOOPS[1] = {rotation_loop};
static void *ROT_DATA[1] = {NULL};
static char ROT_TYPES[13] = {NPY_DOUBLE, NPY_DOUBLE, NPY_DOUBLE, NPY_DOUBLE, NPY_DOUBLE,
                             NPY_DOUBLE, NPY_DOUBLE, NPY_DOUBLE, NPY_DOUBLE, NPY_DOUBLE,
                             NPY_DOUBLE, NPY_DOUBLE, NPY_INT};

static int add_rotation(PyObject *m)
{
    PyObject *f = PyUFunc_FromFuncAndData(ROT_LOOPS, ROT_DATA, ROT_TYPES, 1, 3, 10,
                                          PyUFunc_None, "rotation",
                                          "(psi,theta,phi) -> (R00,...,R22,status), eq. (11)", 0);
    if (f == NULL) return -1;
    if (PyModule_AddObject(m, "rotation", f) < 0) { Py_DECREF(f); return -1; }
    return 0;
}

static int add_ufuncs(PyObject *m)
{
    int u, j;
    for (u = 0; u < NUFUNC; u++) {
        const uspec *s = &USPECS[u];
        int nin = 4 + s->kd.nin, nout = (s->kd.core > 0 ? 1 : s->kd.nout) + 1;
        PyObject *f;
        LOOPS[u][0] = generic_loop;
        DATA[u][0] = (void *)&s->kd;
        for (j = 0; j < nin + nout - 1; j++) TYPES[u][j] = NPY_DOUBLE;
        TYPES[u][nin + nout - 1] = NPY_INT;
        if (s->signature)
            f = PyUFunc_FromFuncAndDataAndSignature(LOOPS[u], DATA[u], TYPES[u], 1, nin, nout,
                                                    PyUFunc_None, s->name, s->doc, 0, s->signature);
        else
            f = PyUFunc_FromFuncAndData(LOOPS[u], DATA[u], TYPES[u], 1, nin, nout,
                                        PyUFunc_None, s->name, s->doc, 0);
        if (f == NULL) return -1;
        if (PyModule_AddObject(m, s->name, f) < 0) { Py_DECREF(f); return -1; }
    }
    return 0;
}

/* ------------------------------------------------------------- module */

static PyObject *py_geometry_from_hlk(PyObject *self, PyObject *args)
{
    double h, l, k, d;
    ws_geometry g;
    (void)self;
    if (!PyArg_ParseTuple(args, "dddd", &h, &l, &k, &d)) return NULL;
    if (ws_geometry_from_hlk(&g, h, l, k, d) != WS_OK) {
        PyErr_SetString(PyExc_ValueError,
                        "dimensionless geometry out of range: need h > 0, 0 < l < 1, k > 1 - l, d > 0");
        return NULL;
    }
    return Py_BuildValue("dddd", g.alpha, g.d0, g.R0, g.r);
}


/* ------------------------------------------------------------ simulate */

/* Buffers of one integration: grown with PyMem_Raw* (no GIL needed) while
   the core runs, copied into arrays of exactly their used size at the end. */
typedef struct {
    PyThreadState *save;    /* the released thread state, for the ticks */
    int n;                  /* state dimension */
    int interrupted;        /* a tick found a Python exception (KeyboardInterrupt) */
} sim_hook_ctx;

static int grow(double **buf, long *cap, long need_cap, long width)
{
    long c = *cap;
    double *nb;
    while (c < need_cap) c = c < 64 ? 64 : 2 * c;
    if (c == *cap) return 0;
    nb = (double *)PyMem_RawRealloc(*buf, (size_t)c * (size_t)width * sizeof(double));
    if (nb == NULL) return -1;
    *buf = nb;
    *cap = c;
    return 0;
}

/* WS_HOOK_GROW: double every full buffer of out (n: state dimension) */
static int grow_buffers(ws_ode_output *out, int n)
{
    if (out->t_steps != NULL && out->n_steps >= out->cap_steps) {
        long cap = out->cap_steps, cap2 = cap;
        if (grow(&out->t_steps, &cap, out->n_steps + 1, 1)) return -1;
        if (grow(&out->y_steps, &cap2, out->n_steps + 1, n)) return -1;
        out->cap_steps = cap < cap2 ? cap : cap2;
    }
    if (out->t_ev != NULL && out->n_ev + WS_ODE_EMAX > out->cap_ev) {
        long cap = out->cap_ev, cap2 = cap, cap3 = cap;
        double *w = (double *)out->which_ev;
        if (grow(&out->t_ev, &cap, out->n_ev + WS_ODE_EMAX, 1)) return -1;
        if (grow(&out->y_ev, &cap2, out->n_ev + WS_ODE_EMAX, n)) return -1;
        /* which_ev is an int buffer: grown as doubles, which is larger */
        if (grow(&w, &cap3, out->n_ev + WS_ODE_EMAX, 1)) return -1;
        out->which_ev = (int *)w;
        out->cap_ev = cap < cap2 ? (cap < cap3 ? cap : cap3) : (cap2 < cap3 ? cap2 : cap3);
    }
    if (out->dense != NULL && out->n_dense >= out->cap_dense) {
        long cap = out->cap_dense;
        if (grow(&out->dense, &cap, out->n_dense + 1, WS_ODE_DENSE_LEN(n))) return -1;
        out->cap_dense = cap;
    }
    return 0;
}

static int sim_hook(ws_ode_output *out, int why, void *vctx)
{
    sim_hook_ctx *c = (sim_hook_ctx *)vctx;
    if (why == WS_HOOK_TICK) {
        int r;
        /* take the GIL back briefly: Python runs its signal handlers here,
           so Ctrl-C becomes a KeyboardInterrupt within a few milliseconds */
        PyEval_RestoreThread(c->save);
        r = PyErr_CheckSignals();
        c->save = PyEval_SaveThread();
        if (r < 0) { c->interrupted = 1; return WS_EINTR; }
        return 0;
    }
    return grow_buffers(out, c->n);
}

/* A new array holding a copy of rows x width doubles (ints if is_int). */
static PyObject *copy_rows(const void *src, long rows, int width, int is_int)
{
    npy_intp dims[2];
    PyArrayObject *a;
    dims[0] = rows; dims[1] = width;
    a = (PyArrayObject *)PyArray_EMPTY(width > 0 ? 2 : 1, dims, is_int ? NPY_INT : NPY_DOUBLE, 0);
    if (a == NULL) return NULL;
    if (rows > 0)
        memcpy(PyArray_DATA(a), src, (size_t)rows * (size_t)(width > 0 ? width : 1)
               * (is_int ? sizeof(int) : sizeof(double)));
    return (PyObject *)a;
}

/*
 * simulate(params, y0, t0, t1, v, x0, pseudo, rtol[4], atol[4], max_step, max_steps,
 *          margin, t_eval, events, method, dense_output) -> dict
 * Thin: validates, runs ws_traj_simulate without the GIL (retaking it every
 * few milliseconds to let Python handle signals), and returns arrays of
 * exactly the computed size with the status.  An interrupt discards
 * everything and raises KeyboardInterrupt.
 */
/*
 * The samples Y[m][n] of a trajectory that lie inside the model (its first
 * m_in of them: the domain events watch the step ends, a sample of the
 * dense output between them may be outside), with the centre's y, z at
 * those (NaN beyond).  No Python: runs without the GIL.
 */
static long samples_inside(const ws_geometry *g, int pseudo, int n, const double *Y, long m,
                           double *py, double *pz)
{
    long j, m_in = m;
    for (j = 0; j < m; j++) {
        double dm[3];
        int ds = ws_domain(g, Y[j * n], Y[j * n + 1], dm);
        if (ds < 0 || !(dm[0] > 0.0) || (!pseudo && (!(dm[1] > 0.0) || !(dm[2] > 0.0)))) {
            m_in = j;
            break;
        }
        if (ws_position(g, Y[j * n], Y[j * n + 1], &py[j], &pz[j]) < 0)
            py[j] = pz[j] = NAN;
    }
    for (j = m_in; j < m; j++) py[j] = pz[j] = NAN;
    return m_in;
}

static PyObject *py_simulate(PyObject *self, PyObject *args)
{
    double alpha, d0, R0, r, y0[4] = {0, 0, 0, 0}, t0, t1, rtol[4], atol[4], max_step, margin;
    double T = 0.0, shift[WS_ODE_NMAX];
    long max_steps;
    int pseudo, i, n, method, dense_output, used = WS_METHOD_DOP853;
    PyObject *t_eval_obj, *events_obj, *result = NULL;
    PyObject *o_yeval = NULL, *o_ts = NULL, *o_ys = NULL, *o_te = NULL, *o_ye = NULL;
    PyObject *o_we = NULL, *o_dense = NULL, *o_py = NULL, *o_pz = NULL, *o_pe = NULL;
    long n_inside = 0;
    PyArrayObject *t_eval = NULL, *y_eval = NULL;
    ws_traj tr;
    ws_ode_output out;
    sim_hook_ctx hc;
    (void)self;
    memset(&tr, 0, sizeof tr);
    memset(&out, 0, sizeof out);
    if (!PyArg_ParseTuple(args, "(dddd)(ddd)ddddp(dddd)(dddd)dldOOip", &alpha, &d0, &R0, &r,
                          &y0[0], &y0[1], &y0[2], &t0, &t1, &tr.v, &tr.x0, &pseudo,
                          &rtol[0], &rtol[1], &rtol[2], &rtol[3], &atol[0], &atol[1],
                          &atol[2], &atol[3], &max_step, &max_steps, &margin,
                          &t_eval_obj, &events_obj, &method, &dense_output))
        return NULL;
    if (ws_geometry_init(&tr.g, alpha, d0, R0, r) != WS_OK) {
        PyErr_SetString(PyExc_ValueError, "geometry out of range");
        return NULL;
    }
    tr.pseudo = pseudo;
    tr.margin = margin;
    n = pseudo ? 4 : 3;
    events_obj = PySequence_Fast(events_obj, "events must be a sequence");
    if (events_obj == NULL) return NULL;
    tr.nuser = (int)PySequence_Fast_GET_SIZE(events_obj);
    if (tr.nuser > WS_TRAJ_NUSER) {
        PyErr_Format(PyExc_ValueError, "at most %d events", WS_TRAJ_NUSER);
        goto fail;
    }
    for (i = 0; i < tr.nuser; i++) {
        PyObject *e = PySequence_Fast_GET_ITEM(events_obj, i);
        ws_event_spec *es = &tr.ev[i];
        if (!PyArg_ParseTuple(e, "idii", &es->kind, &es->value, &es->direction, &es->terminal))
            goto fail;
    }
    if (t_eval_obj != Py_None) {
        npy_intp dims[2];
        t_eval = (PyArrayObject *)PyArray_FROMANY(t_eval_obj, NPY_DOUBLE, 1, 1, NPY_ARRAY_IN_ARRAY);
        if (t_eval == NULL) goto fail;
        dims[0] = PyArray_DIM(t_eval, 0); dims[1] = n;
        y_eval = (PyArrayObject *)PyArray_EMPTY(2, dims, NPY_DOUBLE, 0);
        if (y_eval == NULL) goto fail;
        out.t_eval = (const double *)PyArray_DATA(t_eval);
        out.n_eval = (long)dims[0];
        out.y_eval = (double *)PyArray_DATA(y_eval);
    }
    /* start small and grow: a result costs what it holds, not max_steps */
    out.cap_steps = out.cap_ev = out.cap_dense = 64;
    out.t_ev = PyMem_RawMalloc(64 * sizeof(double));
    out.y_ev = PyMem_RawMalloc(64 * (size_t)n * sizeof(double));
    out.which_ev = PyMem_RawMalloc(64 * sizeof(double));
    if (t_eval == NULL) {
        out.t_steps = PyMem_RawMalloc(64 * sizeof(double));
        out.y_steps = PyMem_RawMalloc(64 * (size_t)n * sizeof(double));
    }
    if (dense_output || method == WS_METHOD_AUTO)
        out.dense = PyMem_RawMalloc(64 * WS_ODE_DENSE_LEN(n) * sizeof(double));
    if (out.t_ev == NULL || out.y_ev == NULL || out.which_ev == NULL
        || (t_eval == NULL && (out.t_steps == NULL || out.y_steps == NULL))
        || ((dense_output || method == WS_METHOD_AUTO) && out.dense == NULL)) {
        PyErr_NoMemory();
        goto fail;
    }
    hc.n = n;
    hc.interrupted = 0;
    out.hook = sim_hook;
    out.hook_ctx = &hc;

    {
        /* a start outside the model: nothing to run; the caller names why */
        double m[3];
        int ds = ws_domain(&tr.g, y0[0], y0[1], m);
        if (ds < 0 || !(m[0] > 0.0) || (!pseudo && (!(m[1] > 0.0) || !(m[2] > 0.0)))) {
            result = Py_BuildValue("{s:(dddi)}", "start_outside", m[0], m[1], m[2], ds);
            goto fail;     /* frees the buffers; result is returned */
        }
    }

    hc.save = PyEval_SaveThread();
    ws_traj_simulate(&tr, method, rtol, atol, max_step, max_steps, t0, y0, t1, &out,
                     &used, &T, shift);
    PyEval_RestoreThread(hc.save);

    if (hc.interrupted) goto fail;          /* KeyboardInterrupt is set */
    if (out.status == WS_EPARAM && out.n_steps == 0 && out.n_eval_done == 0) {
        PyErr_SetString(PyExc_ValueError, "invalid integration options");
        goto fail;
    }
    if (y_eval != NULL) {
        if (out.n_eval_done < out.n_eval) {
            o_yeval = copy_rows(out.y_eval, out.n_eval_done, n, 0);
            Py_CLEAR(y_eval);
        } else {
            o_yeval = (PyObject *)y_eval;
            y_eval = NULL;
        }
    } else {
        o_yeval = Py_NewRef(Py_None);
    }
    if (o_yeval == NULL) goto fail;
    if (out.t_steps != NULL) {
        o_ts = copy_rows(out.t_steps, out.n_steps, 0, 0);
        o_ys = copy_rows(out.y_steps, out.n_steps, n, 0);
    } else {
        o_ts = Py_NewRef(Py_None);
        o_ys = Py_NewRef(Py_None);
    }
    o_te = copy_rows(out.t_ev, out.n_ev, 0, 0);
    o_ye = copy_rows(out.y_ev, out.n_ev, n, 0);
    o_we = copy_rows(out.which_ev, out.n_ev, 0, 1);
    {
        /* lateral and vertical position of every sample and event, and the
           first sample outside the model's domain (the domain events watch
           step ends only; a sample of the dense output between them must
           be inside too) */
        PyObject *rows = o_ys != Py_None && o_ys ? o_ys : o_yeval;
        long m = rows != Py_None ? (long)PyArray_DIM((PyArrayObject *)rows, 0) : 0, j;
        npy_intp d1[1];
        const double *Y = m ? (const double *)PyArray_DATA((PyArrayObject *)rows) : NULL;
        const double *YE = o_ye ? (const double *)PyArray_DATA((PyArrayObject *)o_ye) : NULL;
        double *py, *pz, *pe;
        d1[0] = m;
        o_py = PyArray_EMPTY(1, d1, NPY_DOUBLE, 0);
        o_pz = PyArray_EMPTY(1, d1, NPY_DOUBLE, 0);
        d1[0] = out.n_ev;
        o_pe = PyArray_EMPTY(1, d1, NPY_DOUBLE, 0);
        if (!o_py || !o_pz || !o_pe || !YE) goto fail;
        py = (double *)PyArray_DATA((PyArrayObject *)o_py);
        pz = (double *)PyArray_DATA((PyArrayObject *)o_pz);
        pe = (double *)PyArray_DATA((PyArrayObject *)o_pe);
        Py_BEGIN_ALLOW_THREADS
        n_inside = samples_inside(&tr.g, pseudo, n, Y, m, py, pz);
        for (j = 0; j < out.n_ev; j++) {
            double zz;
            if (ws_position(&tr.g, YE[j * n], YE[j * n + 1], &pe[j], &zz) < 0) pe[j] = NAN;
        }
        Py_END_ALLOW_THREADS
    }
    /* the dense output is kept when asked for, and always for the periodic
       representation (one period: small) */
    if (out.dense != NULL && (dense_output || used == WS_METHOD_PERIODIC))
        o_dense = copy_rows(out.dense, out.n_dense, WS_ODE_DENSE_LEN(n), 0);
    else
        o_dense = Py_NewRef(Py_None);
    if (!o_ts || !o_ys || !o_te || !o_ye || !o_we || !o_dense) goto fail;
    result = Py_BuildValue(
        "{s:N,s:N,s:N,s:N,s:N,s:N,s:N,s:N,s:N,s:N,s:N,s:l,s:i,s:l,s:l,s:l,s:l,s:l,s:l,s:d,s:s,s:d,s:(dddd)}",
        "t_eval", t_eval ? (PyObject *)t_eval : Py_NewRef(Py_None),
        "y_eval", o_yeval, "t_steps", o_ts, "y_steps", o_ys,
        "t_ev", o_te, "y_ev", o_ye, "which_ev", o_we, "dense", o_dense,
        "y", o_py, "z", o_pz, "ev_y", o_pe, "n_inside", n_inside,
        "status", out.status, "n_eval_done", out.n_eval_done, "n_steps", out.n_steps,
        "n_ev", out.n_ev, "nfev", out.nfev, "naccept", out.naccept, "nreject", out.nreject,
        "t_final", out.t_final, "method", used == WS_METHOD_PERIODIC ? "periodic" : "DOP853",
        "period", T, "shift", shift[0], shift[1], shift[2], n > 3 ? shift[3] : 0.0);
    o_yeval = o_ts = o_ys = o_te = o_ye = o_we = o_dense = o_py = o_pz = o_pe = NULL;  /* stolen by N */
    t_eval = NULL;
fail:
    Py_DECREF(events_obj);
    Py_XDECREF(t_eval); Py_XDECREF(y_eval);
    Py_XDECREF(o_yeval); Py_XDECREF(o_ts); Py_XDECREF(o_ys); Py_XDECREF(o_te);
    Py_XDECREF(o_ye); Py_XDECREF(o_we); Py_XDECREF(o_dense);
    Py_XDECREF(o_py); Py_XDECREF(o_pz); Py_XDECREF(o_pe);
    PyMem_RawFree(out.t_steps); PyMem_RawFree(out.y_steps); PyMem_RawFree(out.t_ev);
    PyMem_RawFree(out.y_ev); PyMem_RawFree(out.which_ev); PyMem_RawFree(out.dense);
    return result;
}

/*
 * dense_eval(dense, n, t0, dir, T, shift, t) -> (y (m, n), status (m,))
 * The dense-output solution of a trajectory at the times t (ws_dense_sol_eval).
 */
static PyObject *py_dense_eval(PyObject *self, PyObject *args)
{
    PyObject *dense_obj, *t_obj, *res = NULL;
    PyArrayObject *dense = NULL, *t = NULL, *y = NULL, *stat = NULL;
    ws_dense_sol S;
    double sh[4];
    npy_intp dims[2], m, k;
    (void)self;
    memset(&S, 0, sizeof S);
    if (!PyArg_ParseTuple(args, "Oiddd(dddd)O", &dense_obj, &S.n, &S.t0, &S.dir, &S.T,
                          &sh[0], &sh[1], &sh[2], &sh[3], &t_obj))
        return NULL;
    if (S.n < 1 || S.n > 4) { PyErr_SetString(PyExc_ValueError, "n must be 1..4"); return NULL; }
    memcpy(S.shift, sh, sizeof sh);
    dense = (PyArrayObject *)PyArray_FROMANY(dense_obj, NPY_DOUBLE, 2, 2, NPY_ARRAY_IN_ARRAY);
    t = (PyArrayObject *)PyArray_FROMANY(t_obj, NPY_DOUBLE, 1, 1, NPY_ARRAY_IN_ARRAY);
    if (dense == NULL || t == NULL) goto done;
    if (PyArray_DIM(dense, 1) != WS_ODE_DENSE_LEN(S.n)) {
        PyErr_SetString(PyExc_ValueError, "dense records of the wrong width");
        goto done;
    }
    S.dense = (const double *)PyArray_DATA(dense);
    S.n_dense = (long)PyArray_DIM(dense, 0);
    m = PyArray_DIM(t, 0);
    dims[0] = m; dims[1] = S.n;
    y = (PyArrayObject *)PyArray_EMPTY(2, dims, NPY_DOUBLE, 0);
    stat = (PyArrayObject *)PyArray_EMPTY(1, dims, NPY_INT, 0);
    if (y == NULL || stat == NULL) goto done;
    {
        const double *tt = (const double *)PyArray_DATA(t);
        double *yy = (double *)PyArray_DATA(y);
        int *ss = (int *)PyArray_DATA(stat), j;
        Py_BEGIN_ALLOW_THREADS
        for (k = 0; k < m; k++) {
            ss[k] = ws_dense_sol_eval(&S, tt[k], yy + k * S.n);
            if (ss[k]) for (j = 0; j < S.n; j++) yy[k * S.n + j] = NAN;
        }
        Py_END_ALLOW_THREADS
    }
    res = Py_BuildValue("OO", y, stat);
done:
    Py_XDECREF(dense); Py_XDECREF(t); Py_XDECREF(y); Py_XDECREF(stat);
    return res;
}

/*
 * simulate_many(params, y0s (m, 3), t0, t1, v, x0, pseudo, rtol[4], atol[4], max_step,
 *               max_steps, margin, t_eval (k,), method, first, step, planes (n + 2, m, k),
 *               info (m, 7), cancel (1,) int64) -> None
 * The rows first, first + step, ... of a batch of trajectories from the
 * starts y0s, all sampled at t_eval, run one after the other by
 * ws_traj_simulate without the GIL (the same path as simulate, so each row
 * equals the single run bit for bit).  Several threads may call this on
 * disjoint rows of the same arrays.  info[i] = (samples filled, status,
 * nfev, period or 0, 1 if periodic, index of the last event or -1, samples
 * inside the model); planes[c, i] the state component c (psi, theta, phi
 * and, in pseudo-time, t) at the samples inside the model, planes[n, i] and
 * planes[n + 1, i] the centre's y and z there, NaN beyond: each row is laid
 * out on its own thread, so the caller gets its arrays without a copy.  The thread that holds the main
 * interpreter's signal handling sets cancel[0] on an interrupt; every
 * thread stops at its next tick once cancel[0] is set.
 */
typedef struct {
    PyThreadState *save;
    int n;
    volatile npy_int64 *cancel;
    int interrupted;
} many_ctx;

static int many_hook(ws_ode_output *out, int why, void *vctx)
{
    many_ctx *c = (many_ctx *)vctx;
    if (why == WS_HOOK_TICK) {
        int r;
        if (*c->cancel) return WS_EINTR;
        PyEval_RestoreThread(c->save);
        r = PyErr_CheckSignals();       /* a no-op outside the main thread */
        c->save = PyEval_SaveThread();
        if (r < 0) { c->interrupted = 1; *c->cancel = 1; return WS_EINTR; }
        return 0;
    }
    return grow_buffers(out, c->n);
}

static PyObject *py_simulate_many(PyObject *self, PyObject *args)
{
    double alpha, d0, R0, r, t0, t1, v, x0, rtol[4], atol[4], max_step, margin;
    long max_steps;
    Py_ssize_t first, step, m, k, i;
    int pseudo, method, n;
    PyObject *y0_obj, *te_obj, *pl_obj, *info_obj, *cancel_obj;
    PyArrayObject *y0s = NULL, *te = NULL, *pl = NULL, *info = NULL, *cancel = NULL;
    PyObject *res = NULL;
    ws_traj tr;
    ws_ode_output out;
    double *dbuf = NULL, *tev = NULL, *yev = NULL, *rowbuf = NULL;
    int *wev = NULL;
    long dcap = 64, ecap = 64;
    many_ctx mc;
    (void)self;
    memset(&tr, 0, sizeof tr);
    memset(&out, 0, sizeof out);
    if (!PyArg_ParseTuple(args, "(dddd)Oddddp(dddd)(dddd)dldOinnOOO", &alpha, &d0, &R0, &r,
                          &y0_obj, &t0, &t1, &v, &x0, &pseudo, &rtol[0], &rtol[1], &rtol[2],
                          &rtol[3], &atol[0], &atol[1], &atol[2], &atol[3], &max_step,
                          &max_steps, &margin, &te_obj, &method, &first, &step, &pl_obj,
                          &info_obj, &cancel_obj))
        return NULL;
    if (ws_geometry_init(&tr.g, alpha, d0, R0, r) != WS_OK) {
        PyErr_SetString(PyExc_ValueError, "geometry out of range");
        return NULL;
    }
    n = pseudo ? 4 : 3;
    tr.v = v; tr.x0 = x0; tr.pseudo = pseudo; tr.margin = margin; tr.nuser = 0;
    y0s = (PyArrayObject *)PyArray_FROMANY(y0_obj, NPY_DOUBLE, 2, 2, NPY_ARRAY_IN_ARRAY);
    te = (PyArrayObject *)PyArray_FROMANY(te_obj, NPY_DOUBLE, 1, 1, NPY_ARRAY_IN_ARRAY);
    if (y0s == NULL || te == NULL) goto done;
    if (!PyArray_Check(pl_obj) || !PyArray_Check(info_obj) || !PyArray_Check(cancel_obj)) {
        PyErr_SetString(PyExc_TypeError, "planes, info and cancel must be arrays");
        goto done;
    }
    pl = (PyArrayObject *)pl_obj; info = (PyArrayObject *)info_obj;
    cancel = (PyArrayObject *)cancel_obj;
    m = PyArray_DIM(y0s, 0);
    k = PyArray_DIM(te, 0);
    if (PyArray_DIM(y0s, 1) != 3 || PyArray_TYPE(pl) != NPY_DOUBLE || PyArray_NDIM(pl) != 3
        || !PyArray_IS_C_CONTIGUOUS(pl) || PyArray_DIM(pl, 0) != n + 2 || PyArray_DIM(pl, 1) != m
        || PyArray_DIM(pl, 2) != k || PyArray_TYPE(info) != NPY_DOUBLE || PyArray_NDIM(info) != 2
        || !PyArray_IS_C_CONTIGUOUS(info) || PyArray_DIM(info, 0) != m || PyArray_DIM(info, 1) != 7
        || PyArray_TYPE(cancel) != NPY_INT64 || PyArray_SIZE(cancel) < 1
        || !PyArray_ISWRITEABLE(pl) || !PyArray_ISWRITEABLE(info) || first < 0 || step < 1) {
        PyErr_SetString(PyExc_ValueError, "simulate_many: arrays of the wrong shape or type");
        goto done;
    }
    /* the buffers only grow, and serve every row of this call */
    dbuf = PyMem_RawMalloc(64 * WS_ODE_DENSE_LEN(n) * sizeof(double));
    tev = PyMem_RawMalloc(64 * sizeof(double));
    yev = PyMem_RawMalloc(64 * (size_t)n * sizeof(double));
    wev = (int *)PyMem_RawMalloc(64 * sizeof(double));
    rowbuf = PyMem_RawMalloc(((size_t)k * n + 1) * sizeof(double));
    if (!dbuf || !tev || !yev || !wev || !rowbuf) { PyErr_NoMemory(); goto done; }
    mc.n = n;
    mc.cancel = (volatile npy_int64 *)PyArray_DATA(cancel);
    mc.interrupted = 0;
    {
        const double *Y0 = (const double *)PyArray_DATA(y0s), *T = (const double *)PyArray_DATA(te);
        double *PL = (double *)PyArray_DATA(pl), *INF = (double *)PyArray_DATA(info);
        const size_t plane = (size_t)m * k;
        mc.save = PyEval_SaveThread();
        for (i = first; i < m && !*mc.cancel; i += step) {
            double y0[4], per = 0.0, shift[WS_ODE_NMAX];
            int used = WS_METHOD_DOP853;
            memset(&out, 0, sizeof out);
            /* as simulate: a dense store only where the periodic path may use it */
            out.dense = method == WS_METHOD_AUTO ? dbuf : NULL;
            out.cap_dense = dcap;
            out.t_ev = tev; out.y_ev = yev; out.which_ev = wev; out.cap_ev = ecap;
            out.hook = many_hook; out.hook_ctx = &mc;
            out.t_eval = T; out.n_eval = (long)k; out.y_eval = rowbuf;
            y0[0] = Y0[3 * i]; y0[1] = Y0[3 * i + 1]; y0[2] = Y0[3 * i + 2]; y0[3] = 0.0;
            ws_traj_simulate(&tr, method, rtol, atol, max_step, max_steps, t0, y0, t1, &out,
                             &used, &per, shift);
            if (out.dense != NULL) { dbuf = out.dense; dcap = out.cap_dense; }
            tev = out.t_ev; yev = out.y_ev; wev = out.which_ev; ecap = out.cap_ev;
            INF[7 * i] = (double)out.n_eval_done;
            INF[7 * i + 1] = (double)out.status;
            INF[7 * i + 2] = (double)out.nfev;
            INF[7 * i + 3] = per;
            INF[7 * i + 4] = used == WS_METHOD_PERIODIC;
            INF[7 * i + 5] = out.n_ev > 0 ? (double)out.which_ev[out.n_ev - 1] : -1.0;
            {
                double *py = PL + n * plane + i * k, *pz = PL + (n + 1) * plane + i * k;
                long j, m_in = samples_inside(&tr.g, pseudo, n, rowbuf, out.n_eval_done, py, pz);
                int c;
                INF[7 * i + 6] = (double)m_in;
                for (j = out.n_eval_done; j < k; j++) py[j] = pz[j] = NAN;
                for (c = 0; c < n; c++) {
                    double *dst = PL + c * plane + i * k;
                    for (j = 0; j < m_in; j++) dst[j] = rowbuf[j * n + c];
                    for (; j < k; j++) dst[j] = NAN;
                }
            }
        }
        PyEval_RestoreThread(mc.save);
    }
    /* an interrupt seen by another thread ends this one quietly: the
       caller raises in the thread that caught it */
    if (!mc.interrupted) res = Py_NewRef(Py_None);
done:
    PyMem_RawFree(dbuf); PyMem_RawFree(tev); PyMem_RawFree(yev); PyMem_RawFree(wev);
    PyMem_RawFree(rowbuf);
    Py_XDECREF(y0s); Py_XDECREF(te);
    return res;
}

/*
 * scalar(index, params, *inputs) -> (out..., status) for Python floats: the
 * ufunc USPECS[index] on one element without NumPy's per-call machinery
 * (the same kernel, so the same numbers), outputs as numpy.float64 like a
 * ufunc's scalar result.  The caller falls back to the ufunc for errors.
 */
static PyObject *py_scalar(PyObject *self, PyObject *const *args, Py_ssize_t nargs)
{
    long u;
    int j, st;
    double gp[4], in[16], out[64];
    ws_geometry g;
    const kdesc *kd;
    PyObject *res;
    (void)self;
    if (nargs < 2 || (u = PyLong_AsLong(args[0])) < 0 || u >= NUFUNC || !PyTuple_Check(args[1])
        || PyTuple_GET_SIZE(args[1]) != 4) {
        if (!PyErr_Occurred()) PyErr_SetString(PyExc_TypeError, "scalar(index, params, *inputs)");
        return NULL;
    }
    kd = &USPECS[u].kd;
    if (kd->core > 0 || nargs != 2 + kd->nin) {
        PyErr_SetString(PyExc_TypeError, "scalar: wrong kernel or number of inputs");
        return NULL;
    }
    for (j = 0; j < 4; j++) {
        gp[j] = PyFloat_AsDouble(PyTuple_GET_ITEM(args[1], j));
        if (gp[j] == -1.0 && PyErr_Occurred()) return NULL;
    }
    for (j = 0; j < kd->nin; j++) {
        in[j] = PyFloat_AsDouble(args[2 + j]);
        if (in[j] == -1.0 && PyErr_Occurred()) return NULL;
    }
    st = ws_geometry_init(&g, gp[0], gp[1], gp[2], gp[3]);
    if (st >= 0) st = kd->f(&g, in, out);
    feclearexcept(FE_ALL_EXCEPT);
    res = PyTuple_New(kd->nout + 1);
    if (res == NULL) return NULL;
    for (j = 0; j < kd->nout; j++) {
        PyObject *x = PyArrayScalar_New(Double);
        if (x == NULL) { Py_DECREF(res); return NULL; }
        PyArrayScalar_ASSIGN(x, Double, st < 0 ? NAN : out[j]);
        PyTuple_SET_ITEM(res, j, x);
    }
    PyTuple_SET_ITEM(res, kd->nout, PyLong_FromLong(st));
    if (PyTuple_GET_ITEM(res, kd->nout) == NULL) { Py_DECREF(res); return NULL; }
    return res;
}

/* ------------------------------------------------------------ profiles */

/*
 * A profile pair lives in one malloc'd block owned by a capsule: the
 * ws_pgeom and the spline storage it points into.  It is read-only after
 * construction, so any number of threads may use it at once.
 */
#define PAIR_CAPSULE "wheelset._core.profile_pair"

static void pair_free(PyObject *cap)
{
    PyMem_RawFree(PyCapsule_GetPointer(cap, PAIR_CAPSULE));
}

static ws_pgeom *pair_get(PyObject *cap)
{
    return (ws_pgeom *)PyCapsule_GetPointer(cap, PAIR_CAPSULE);
}

/* profile_pair(xwl, rwl, xwr, rwr, xrl, zrl, xrr, zrr, scan) -> capsule */
static PyObject *py_profile_pair(PyObject *self, PyObject *args)
{
    PyObject *obj[8], *cap = NULL;
    PyArrayObject *arr[8] = {NULL};
    double scan, *work[4];
    const double *x[4], *f[4];
    int n[4], k, st;
    size_t total = 0;
    char *block = NULL;
    (void)self;
    if (!PyArg_ParseTuple(args, "OOOOOOOOd", &obj[0], &obj[1], &obj[2], &obj[3], &obj[4],
                          &obj[5], &obj[6], &obj[7], &scan))
        return NULL;
    for (k = 0; k < 8; k++) {
        arr[k] = (PyArrayObject *)PyArray_FROMANY(obj[k], NPY_DOUBLE, 1, 1, NPY_ARRAY_IN_ARRAY);
        if (arr[k] == NULL) goto fail;
    }
    for (k = 0; k < 4; k++) {
        npy_intp m = PyArray_DIM(arr[2 * k], 0);
        if (m != PyArray_DIM(arr[2 * k + 1], 0) || m < 4 || m > 10000000) {
            PyErr_SetString(PyExc_ValueError, "each profile needs 4 to 1e7 points, x and f alike");
            goto fail;
        }
        n[k] = (int)m;
        x[k] = (const double *)PyArray_DATA(arr[2 * k]);
        f[k] = (const double *)PyArray_DATA(arr[2 * k + 1]);
        total += WS_SPLINE_WORK((size_t)m);
    }
    block = PyMem_RawMalloc(sizeof(ws_pgeom) + total * sizeof(double));
    if (block == NULL) { PyErr_NoMemory(); goto fail; }
    {
        double *w = (double *)(block + sizeof(ws_pgeom));
        for (k = 0; k < 4; k++) { work[k] = w; w += WS_SPLINE_WORK((size_t)n[k]); }
    }
    /* the arrays are held by arr[] and the block is ours: a fleet builds
       a pair per wheelset on every thread, so the splines go without the GIL */
    Py_BEGIN_ALLOW_THREADS
    st = ws_pgeom_init((ws_pgeom *)block, x, f, n, work, scan);
    Py_END_ALLOW_THREADS
    if (st != WS_OK) {
        PyErr_Format(PyExc_ValueError, "profile splines: status %d (need increasing, finite "
                     "points and scan > 0)", st);
        goto fail;
    }
    cap = PyCapsule_New(block, PAIR_CAPSULE, pair_free);
    if (cap == NULL) goto fail;
    block = NULL;
fail:
    PyMem_RawFree(block);
    for (k = 0; k < 8; k++) Py_XDECREF(arr[k]);
    return cap;
}

#define PC2_LEN 21   /* doubles per point in the table */

/*
 * profile_table(pair, y, jump_ytol, maxjumps) -> dict
 * Everything is allocated with the GIL held; the C loop runs without it.
 */
static PyObject *py_profile_table(PyObject *self, PyObject *args)
{
    PyObject *cap, *yobj, *result = NULL;
    PyArrayObject *y = NULL, *tab = NULL, *stat = NULL, *jy = NULL, *js = NULL, *jf = NULL,
                  *jt = NULL;
    ws_pcontact2d *c = NULL;
    ws_pgeom *pg;
    double ytol;
    int maxjumps, nj = 0, rc;
    npy_intp n, i, dims[2];
    (void)self;
    if (!PyArg_ParseTuple(args, "OOdi", &cap, &yobj, &ytol, &maxjumps)) return NULL;
    pg = pair_get(cap);
    if (pg == NULL) return NULL;
    if (maxjumps < 0 || maxjumps > 1000000) {
        PyErr_SetString(PyExc_ValueError, "maxjumps must be in [0, 1e6]");
        return NULL;
    }
    y = (PyArrayObject *)PyArray_FROMANY(yobj, NPY_DOUBLE, 1, 1, NPY_ARRAY_IN_ARRAY);
    if (y == NULL) return NULL;
    n = PyArray_DIM(y, 0);
    if (n > INT_MAX / 2) { PyErr_SetString(PyExc_ValueError, "too many points"); goto fail; }
    dims[0] = n; dims[1] = PC2_LEN;
    tab = (PyArrayObject *)PyArray_EMPTY(2, dims, NPY_DOUBLE, 0);
    stat = (PyArrayObject *)PyArray_EMPTY(1, dims, NPY_INT, 0);
    dims[0] = maxjumps;
    jy = (PyArrayObject *)PyArray_EMPTY(1, dims, NPY_DOUBLE, 0);
    js = (PyArrayObject *)PyArray_EMPTY(1, dims, NPY_INT, 0);
    jf = (PyArrayObject *)PyArray_EMPTY(1, dims, NPY_DOUBLE, 0);
    jt = (PyArrayObject *)PyArray_EMPTY(1, dims, NPY_DOUBLE, 0);
    c = PyMem_RawMalloc((size_t)(n > 0 ? n : 1) * sizeof *c);
    if (!tab || !stat || !jy || !js || !jf || !jt) goto fail;
    if (c == NULL) { PyErr_NoMemory(); goto fail; }
    Py_BEGIN_ALLOW_THREADS
    rc = ws_pcontact2d_table(pg, (const double *)PyArray_DATA(y), (int)n, c,
                             (int *)PyArray_DATA(stat), ytol, maxjumps,
                             (double *)PyArray_DATA(jy), (int *)PyArray_DATA(js),
                             (double *)PyArray_DATA(jf), (double *)PyArray_DATA(jt), &nj);
    for (i = 0; i < n; i++) {
        double *o = (double *)PyArray_DATA(tab) + i * PC2_LEN;
        const ws_pcontact2d *p = &c[i];
        int k;
        if (((int *)PyArray_DATA(stat))[i] < 0) {
            for (k = 0; k < PC2_LEN; k++) o[k] = NAN;
            continue;
        }
        o[0] = p->roll; o[1] = p->zc;
        for (k = 0; k < 2; k++) {
            o[2 + k] = p->wheel_axial[k]; o[4 + k] = p->rail_lateral[k];
            o[6 + k] = p->rail_height[k]; o[8 + k] = p->rolling_radius[k];
            o[10 + k] = p->contact_angle[k]; o[12 + k] = p->gap2[k];
            o[14 + k] = p->wheel_axial2[k]; o[16 + k] = p->edge[k];
        }
        o[18] = o[19] = o[20] = 0.0;
    }
    Py_END_ALLOW_THREADS
    if (rc != WS_OK) { PyErr_SetString(PyExc_ValueError, "profile_table: bad options"); goto fail; }
    result = Py_BuildValue("{s:O,s:O,s:O,s:O,s:O,s:O,s:i}", "table", tab, "status", stat,
                           "jump_y", jy, "jump_side", js, "jump_from", jf, "jump_to", jt,
                           "njumps", nj);
fail:
    PyMem_RawFree(c);
    Py_XDECREF(y); Py_XDECREF(tab); Py_XDECREF(stat); Py_XDECREF(jy); Py_XDECREF(js);
    Py_XDECREF(jf); Py_XDECREF(jt);
    return result;
}

/* en15302(yt, dr, e0r0, yhat) -> (lambda, y1, y2, status), arrays over yhat */
static PyObject *py_en15302(PyObject *self, PyObject *args)
{
    PyObject *o1, *o2, *o3, *result = NULL;
    PyArrayObject *yt = NULL, *dr = NULL, *yh = NULL, *lam = NULL, *y1 = NULL, *y2 = NULL,
                  *stat = NULL;
    double e0r0, *work = NULL;
    npy_intp n, m, i, dims[1];
    (void)self;
    if (!PyArg_ParseTuple(args, "OOdO", &o1, &o2, &e0r0, &o3)) return NULL;
    yt = (PyArrayObject *)PyArray_FROMANY(o1, NPY_DOUBLE, 1, 1, NPY_ARRAY_IN_ARRAY);
    dr = (PyArrayObject *)PyArray_FROMANY(o2, NPY_DOUBLE, 1, 1, NPY_ARRAY_IN_ARRAY);
    yh = (PyArrayObject *)PyArray_FROMANY(o3, NPY_DOUBLE, 1, 1, NPY_ARRAY_IN_ARRAY);
    if (!yt || !dr || !yh) goto fail;
    n = PyArray_DIM(yt, 0);
    m = PyArray_DIM(yh, 0);
    if (PyArray_DIM(dr, 0) != n || n < 4 || n > INT_MAX / 8) {
        PyErr_SetString(PyExc_ValueError, "en15302: yt and dr need equal lengths >= 4");
        goto fail;
    }
    dims[0] = m;
    lam = (PyArrayObject *)PyArray_EMPTY(1, dims, NPY_DOUBLE, 0);
    y1 = (PyArrayObject *)PyArray_EMPTY(1, dims, NPY_DOUBLE, 0);
    y2 = (PyArrayObject *)PyArray_EMPTY(1, dims, NPY_DOUBLE, 0);
    stat = (PyArrayObject *)PyArray_EMPTY(1, dims, NPY_INT, 0);
    work = PyMem_RawMalloc(WS_SPLINE_WORK((size_t)n) * sizeof *work);
    if (!lam || !y1 || !y2 || !stat) goto fail;
    if (work == NULL) { PyErr_NoMemory(); goto fail; }
    Py_BEGIN_ALLOW_THREADS
    for (i = 0; i < m; i++) {
        double *L = (double *)PyArray_DATA(lam) + i, *a = (double *)PyArray_DATA(y1) + i,
               *b = (double *)PyArray_DATA(y2) + i;
        int st = ws_en15302_wavelength((const double *)PyArray_DATA(yt),
                                       (const double *)PyArray_DATA(dr), (int)n, e0r0,
                                       ((const double *)PyArray_DATA(yh))[i], work, L, a, b);
        ((int *)PyArray_DATA(stat))[i] = st;
        if (st < 0) *L = *a = *b = NAN;
    }
    Py_END_ALLOW_THREADS
    result = Py_BuildValue("(OOOO)", lam, y1, y2, stat);
fail:
    PyMem_RawFree(work);
    Py_XDECREF(yt); Py_XDECREF(dr); Py_XDECREF(yh); Py_XDECREF(lam); Py_XDECREF(y1);
    Py_XDECREF(y2); Py_XDECREF(stat);
    return result;
}

/* ------------------------------------------------------------ contact with yaw */

#define YC_LEN 32   /* doubles per contact in the yawed-contact table */

static void yc_pack(const ws_ycontact *c, int st, double *o)
{
    int k, q;
    if (st < 0) {
        for (k = 0; k < YC_LEN; k++) o[k] = NAN;
        return;
    }
    o[0] = c->roll; o[1] = c->zc;
    for (k = 0; k < 2; k++) {
        o[2 + k] = c->wheel_axial[k]; o[4 + k] = c->delta[k];
        for (q = 0; q < 3; q++) { o[6 + 3 * k + q] = c->p[k][q]; o[12 + 3 * k + q] = c->normal[k][q]; }
        o[18 + k] = c->rolling_radius[k]; o[20 + k] = c->contact_angle[k];
        o[22 + k] = c->shift[k]; o[24 + k] = c->gap2[k]; o[26 + k] = c->wheel_axial2[k];
        o[28 + k] = c->flange[k]; o[30 + k] = c->edge[k];
    }
}

/* Contacts at n poses, each seeded by the previous one when it is close
   (the global scan still checks every branch). */
static void yc_loop(const ws_pgeom *pg, const double *y, const double *psi, npy_intp n,
                    ws_ycontact *c, int *stat)
{
    npy_intp i;
    for (i = 0; i < n; i++) {
        const ws_ycontact *near = (i > 0 && stat[i - 1] >= 0 && fabs(y[i] - y[i - 1]) < 1e-3 &&
                                   fabs(psi[i] - psi[i - 1]) < 1e-3) ? &c[i - 1] : NULL;
        stat[i] = ws_ycontact_solve(pg, y[i], psi[i], near, &c[i]);
    }
}

/* ycontact(pair, y, psi[, v]) -> (table (n, 32), rates (n, 5) or None, status (n,)) */
static PyObject *py_ycontact(PyObject *self, PyObject *args)
{
    PyObject *cap, *yo, *po, *vo = Py_None, *result = NULL;
    PyArrayObject *y = NULL, *psi = NULL, *v = NULL, *tab = NULL, *rat = NULL, *stat = NULL;
    ws_ycontact *c = NULL;
    ws_pgeom *pg;
    npy_intp n, i, dims[2];
    (void)self;
    if (!PyArg_ParseTuple(args, "OOO|O", &cap, &yo, &po, &vo)) return NULL;
    if ((pg = pair_get(cap)) == NULL) return NULL;
    y = (PyArrayObject *)PyArray_FROMANY(yo, NPY_DOUBLE, 1, 1, NPY_ARRAY_IN_ARRAY);
    psi = (PyArrayObject *)PyArray_FROMANY(po, NPY_DOUBLE, 1, 1, NPY_ARRAY_IN_ARRAY);
    if (!y || !psi) goto fail;
    n = PyArray_DIM(y, 0);
    if (PyArray_DIM(psi, 0) != n) {
        PyErr_SetString(PyExc_ValueError, "ycontact: y and psi need equal lengths");
        goto fail;
    }
    if (vo != Py_None) {
        v = (PyArrayObject *)PyArray_FROMANY(vo, NPY_DOUBLE, 1, 1, NPY_ARRAY_IN_ARRAY);
        if (!v) goto fail;
        if (PyArray_DIM(v, 0) != n) {
            PyErr_SetString(PyExc_ValueError, "ycontact: v needs the length of y");
            goto fail;
        }
    }
    dims[0] = n; dims[1] = YC_LEN;
    tab = (PyArrayObject *)PyArray_EMPTY(2, dims, NPY_DOUBLE, 0);
    dims[1] = 5;
    if (v) rat = (PyArrayObject *)PyArray_EMPTY(2, dims, NPY_DOUBLE, 0);
    stat = (PyArrayObject *)PyArray_EMPTY(1, dims, NPY_INT, 0);
    if (!tab || !stat || (v && !rat)) goto fail;
    c = PyMem_RawMalloc((size_t)(n > 0 ? n : 1) * sizeof *c);
    if (c == NULL) { PyErr_NoMemory(); goto fail; }
    Py_BEGIN_ALLOW_THREADS
    {
        int *st = (int *)PyArray_DATA(stat);
        yc_loop(pg, (const double *)PyArray_DATA(y), (const double *)PyArray_DATA(psi), n, c, st);
        for (i = 0; i < n; i++) {
            yc_pack(&c[i], st[i], (double *)PyArray_DATA(tab) + i * YC_LEN);
            if (v) {
                double *r = (double *)PyArray_DATA(rat) + 5 * i;
                int s2 = st[i] < 0 ? st[i]
                         : ws_yrates(&c[i], ((const double *)PyArray_DATA(v))[i], r);
                if (s2 < 0) {
                    int q;
                    for (q = 0; q < 5; q++) r[q] = NAN;
                    st[i] = s2;
                }
            }
        }
    }
    Py_END_ALLOW_THREADS
    result = Py_BuildValue("(OOO)", tab, rat ? (PyObject *)rat : Py_None, stat);
fail:
    PyMem_RawFree(c);
    Py_XDECREF(y); Py_XDECREF(psi); Py_XDECREF(v); Py_XDECREF(tab); Py_XDECREF(rat);
    Py_XDECREF(stat);
    return result;
}

static int ym_opts(double rtol, double atol, int max_jumps, int nested, ws_ymotion_opts *o)
{
    if (!(rtol >= 1e-14 && rtol < 1e-2) || !(atol >= 0.0 && isfinite(atol)) ||
        max_jumps < 0 || max_jumps > 1000000) {
        PyErr_SetString(PyExc_ValueError, "rtol must be in [1e-14, 1e-2), atol >= 0 finite, "
                        "max_jumps in [0, 1e6]");
        return -1;
    }
    o->rtol = rtol; o->atol = atol; o->max_jumps = max_jumps; o->max_steps = 200000;
    o->nested = nested != 0;
    return 0;
}

/* steps of the half orbit whose dense output ywavelength and ysimulate keep
   (a few tens at the default tolerances; with more, ysimulate integrates
   the half orbit twice) */
#define YD_CAP 4096

static int dense_cap_ok(long cap_d)
{
    if (cap_d < 0 || cap_d > 1000000) {
        PyErr_SetString(PyExc_ValueError, "dense_cap must be in [0, 1e6]");
        return -1;
    }
    return 0;
}

/* ywavelength(pair, y_max, rtol, atol, max_jumps[, dense_cap[, nested]])
   -> (lambda, y_min, njumps, status); dense_cap (default YD_CAP) and nested
   (default 0) as for ysimulate */
static PyObject *py_ywavelength(PyObject *self, PyObject *args)
{
    PyObject *cap, *ao, *result = NULL;
    PyArrayObject *a = NULL, *lam = NULL, *ymin = NULL, *nj = NULL, *stat = NULL;
    ws_pgeom *pg;
    ws_ymotion_opts o;
    double rtol, atol, *dwork = NULL;
    int maxj, nested = 0;
    long cap_d = YD_CAP;
    npy_intp n, i, dims[1];
    (void)self;
    if (!PyArg_ParseTuple(args, "OOddi|li", &cap, &ao, &rtol, &atol, &maxj, &cap_d, &nested))
        return NULL;
    if ((pg = pair_get(cap)) == NULL) return NULL;
    if (ym_opts(rtol, atol, maxj, nested, &o) || dense_cap_ok(cap_d)) return NULL;
    a = (PyArrayObject *)PyArray_FROMANY(ao, NPY_DOUBLE, 1, 1, NPY_ARRAY_IN_ARRAY);
    if (!a) return NULL;
    n = dims[0] = PyArray_DIM(a, 0);
    lam = (PyArrayObject *)PyArray_EMPTY(1, dims, NPY_DOUBLE, 0);
    ymin = (PyArrayObject *)PyArray_EMPTY(1, dims, NPY_DOUBLE, 0);
    nj = (PyArrayObject *)PyArray_EMPTY(1, dims, NPY_INT, 0);
    stat = (PyArrayObject *)PyArray_EMPTY(1, dims, NPY_INT, 0);
    if (!lam || !ymin || !nj || !stat) goto fail;
    /* the dense store of ysimulate, so that both take the same steps */
    if (cap_d > 0) {
        dwork = PyMem_RawMalloc((size_t)cap_d * WS_ODE_DENSE_LEN(2) * sizeof *dwork);
        if (!dwork) { PyErr_NoMemory(); goto fail; }
    }
    Py_BEGIN_ALLOW_THREADS
    for (i = 0; i < n; i++) {
        double *L = (double *)PyArray_DATA(lam) + i, *m = (double *)PyArray_DATA(ymin) + i;
        int *k = (int *)PyArray_DATA(nj) + i;
        int st = ws_ywavelength(pg, ((const double *)PyArray_DATA(a))[i], &o, dwork, cap_d, L,
                                m, NULL, 0, k);
        ((int *)PyArray_DATA(stat))[i] = st;
        if (st < 0) *L = *m = NAN;
    }
    Py_END_ALLOW_THREADS
    result = Py_BuildValue("(OOOO)", lam, ymin, nj, stat);
fail:
    PyMem_RawFree(dwork);
    Py_XDECREF(a); Py_XDECREF(lam); Py_XDECREF(ymin); Py_XDECREF(nj); Py_XDECREF(stat);
    return result;
}

#define YJ_CAP 100000

/* ysimulate(pair, y0, psi0, s_eval, rtol, atol, max_jumps[, dense_cap[, nested]])
   -> (x (n, 2), table (n, 32), lambda, jumps (nj, 6), status);
   dense_cap = 0 integrates the half orbit twice, nested = 1 follows the
   contact by the nested iterations alone: both together are the slow path
   that the single integration and the joint Newton step replace */
static PyObject *py_ysimulate(PyObject *self, PyObject *args)
{
    PyObject *cap, *so, *result = NULL;
    PyArrayObject *s = NULL, *x = NULL, *tab = NULL, *jar = NULL;
    ws_pgeom *pg;
    ws_ymotion_opts o;
    ws_ycontact *c = NULL;
    ws_yjump *jumps = NULL;
    ws_ysample *work = NULL;
    double y0, psi0, rtol, atol, lam = NAN, *uwork = NULL, *dwork = NULL;
    int maxj, nj = 0, st = 0, cap_j, nested = 0;
    long cap_d = YD_CAP;
    npy_intp n, i, dims[2];
    (void)self;
    if (!PyArg_ParseTuple(args, "OddOddi|li", &cap, &y0, &psi0, &so, &rtol, &atol, &maxj, &cap_d,
                          &nested))
        return NULL;
    if ((pg = pair_get(cap)) == NULL) return NULL;
    if (ym_opts(rtol, atol, maxj, nested, &o) || dense_cap_ok(cap_d)) return NULL;
    s = (PyArrayObject *)PyArray_FROMANY(so, NPY_DOUBLE, 1, 1, NPY_ARRAY_IN_ARRAY);
    if (!s) return NULL;
    n = PyArray_DIM(s, 0);
    if (n < 1 || n > 100000000) {
        PyErr_SetString(PyExc_ValueError, "s_eval needs 1 to 1e8 points");
        goto fail;
    }
    cap_j = maxj < YJ_CAP ? maxj + 1 : YJ_CAP;
    dims[0] = n; dims[1] = 2;
    x = (PyArrayObject *)PyArray_ZEROS(2, dims, NPY_DOUBLE, 0);
    dims[1] = YC_LEN;
    tab = (PyArrayObject *)PyArray_EMPTY(2, dims, NPY_DOUBLE, 0);
    if (!x || !tab) goto fail;
    c = PyMem_RawMalloc((size_t)n * sizeof *c);
    work = PyMem_RawMalloc((size_t)n * sizeof *work);
    uwork = PyMem_RawMalloc(3 * (size_t)n * sizeof *uwork);
    jumps = PyMem_RawMalloc((size_t)cap_j * sizeof *jumps);
    if (cap_d > 0) dwork = PyMem_RawMalloc((size_t)cap_d * WS_ODE_DENSE_LEN(2) * sizeof *dwork);
    if (!c || !jumps || !work || !uwork || (cap_d > 0 && !dwork)) { PyErr_NoMemory(); goto fail; }
    Py_BEGIN_ALLOW_THREADS
    st = ws_ysimulate(pg, y0, psi0, (const double *)PyArray_DATA(s), (long)n, &o, work, uwork,
                      dwork, cap_d, (double *)PyArray_DATA(x), c, &lam, jumps, cap_j, &nj);
    for (i = 0; i < n; i++) yc_pack(&c[i], st < 0 ? -1 : 0, (double *)PyArray_DATA(tab) + i * YC_LEN);
    Py_END_ALLOW_THREADS
    if (st == WS_EPARAM) {
        PyErr_SetString(PyExc_ValueError, "s_eval must be finite and non-decreasing");
        goto fail;
    }
    dims[0] = st < 0 ? 0 : (nj < cap_j ? nj : cap_j); dims[1] = 6;
    jar = (PyArrayObject *)PyArray_EMPTY(2, dims, NPY_DOUBLE, 0);
    if (!jar) goto fail;
    for (i = 0; i < dims[0]; i++) {
        double *r = (double *)PyArray_DATA(jar) + 6 * i;
        r[0] = jumps[i].s; r[1] = jumps[i].y; r[2] = jumps[i].psi; r[3] = jumps[i].wheel;
        r[4] = jumps[i].from; r[5] = jumps[i].to;
    }
    result = Py_BuildValue("(OOdOi)", x, tab, lam, jar, st);
fail:
    PyMem_RawFree(c);
    PyMem_RawFree(jumps);
    PyMem_RawFree(work);
    PyMem_RawFree(uwork);
    PyMem_RawFree(dwork);
    Py_XDECREF(s); Py_XDECREF(x); Py_XDECREF(tab); Py_XDECREF(jar);
    return result;
}

/* ------------------------------------------------ wheel dimensions (EN 15313) */

/*
 * wheel_dims(x, f) -> (fail, h0, tip_lateral, tip_height, x_sd, x_qr)
 * Sh, Sd and qR of a wheel profile in one pass without the GIL (fleets measure
 * thousands of wheels on threads); fail is a WS_DIMS_* code saying which of
 * the returned points were found.  x strictly increasing, finite.
 */
static PyObject *py_wheel_dims(PyObject *self, PyObject *args)
{
    PyObject *xo, *fo, *result = NULL;
    PyArrayObject *x = NULL, *f = NULL;
    double *work = NULL;
    ws_dims d;
    npy_intp n;
    int st;
    (void)self;
    if (!PyArg_ParseTuple(args, "OO", &xo, &fo)) return NULL;
    x = (PyArrayObject *)PyArray_FROMANY(xo, NPY_DOUBLE, 1, 1, NPY_ARRAY_IN_ARRAY);
    if (x == NULL) return NULL;
    f = (PyArrayObject *)PyArray_FROMANY(fo, NPY_DOUBLE, 1, 1, NPY_ARRAY_IN_ARRAY);
    if (f == NULL) goto fail;
    n = PyArray_DIM(x, 0);
    if (n != PyArray_DIM(f, 0) || n < 3 || n > 10000000) {
        PyErr_SetString(PyExc_ValueError, "wheel_dims: x and f need the same length, 3 to 1e7");
        goto fail;
    }
    work = PyMem_RawMalloc((size_t)WS_DIMS_WORK(n) * sizeof *work);
    if (work == NULL) { PyErr_NoMemory(); goto fail; }
    Py_BEGIN_ALLOW_THREADS
    st = ws_wheel_dims((const double *)PyArray_DATA(x), (const double *)PyArray_DATA(f),
                       (int)n, work, &d);
    Py_END_ALLOW_THREADS
    if (st != WS_OK) {
        PyErr_Format(PyExc_ValueError, "wheel_dims: status %d (need strictly increasing, "
                     "finite points)", st);
        goto fail;
    }
    result = Py_BuildValue("(iddddd)", d.fail, d.h0, d.tip_lateral, d.tip_height, d.x_sd,
                           d.x_qr);
fail:
    PyMem_RawFree(work);
    Py_XDECREF(x); Py_XDECREF(f);
    return result;
}

static PyMethodDef METHODS[] = {
    {"simulate", py_simulate, METH_VARARGS, "Integrate one trajectory (see wheelset.Wheelset.simulate)."},
    {"simulate_many", py_simulate_many, METH_VARARGS,
     "Rows of a batch of trajectories sampled at common times (see wheelset.Wheelset.simulate)."},
    {"scalar", (PyCFunction)(void (*)(void))py_scalar, METH_FASTCALL,
     "scalar(index, params, *inputs): one element of the ufunc SCALAR_INDEX[name] for floats."},
    {"dense_eval", py_dense_eval, METH_VARARGS,
     "dense_eval(dense, n, t0, dir, T, shift, t) -> (y, status): a trajectory's dense output."},
    {"geometry_from_hlk", py_geometry_from_hlk, METH_VARARGS,
     "geometry_from_hlk(h, l, k, d) -> (alpha, d0, R0, r), inverting eq. (27)."},
    {"profile_pair", py_profile_pair, METH_VARARGS,
     "profile_pair(xwl, rwl, xwr, rwr, xrl, zrl, xrr, zrr, scan) -> capsule of the splines."},
    {"profile_table", py_profile_table, METH_VARARGS,
     "profile_table(pair, y, jump_ytol, maxjumps) -> dict: zero-yaw contact table and jumps."},
    {"en15302", py_en15302, METH_VARARGS,
     "en15302(yt, dr, e0r0, yhat) -> (lambda, y1, y2, status): EN 15302 wavelengths."},
    {"ycontact", py_ycontact, METH_VARARGS,
     "ycontact(pair, y, psi[, v]) -> (table, rates or None, status): 3D contact with yaw."},
    {"ywavelength", py_ywavelength, METH_VARARGS,
     "ywavelength(pair, y_max, rtol, atol, max_jumps[, dense_cap[, nested]]) -> (lambda, y_min, njumps, status)."},
    {"ysimulate", py_ysimulate, METH_VARARGS,
     "ysimulate(pair, y0, psi0, s_eval, rtol, atol, max_jumps[, dense_cap[, nested]]) -> (x, table, lambda, jumps, status)."},
    {"wheel_dims", py_wheel_dims, METH_VARARGS,
     "wheel_dims(x, f) -> (fail, h0, tip_lateral, tip_height, x_sd, x_qr): EN 15313 points."},
    {NULL, NULL, 0, NULL}
};

static struct PyModuleDef MODULE = {
    PyModuleDef_HEAD_INIT, "_core",
    "C core of wheelset: NumPy ufuncs over the exact kinematics (see wheelset/__init__.py).",
    -1, METHODS, NULL, NULL, NULL, NULL
};

PyMODINIT_FUNC PyInit__core(void)
{
    PyObject *m;
    import_array();     /* returns NULL with an ImportError set on failure */
    import_umath();
    m = PyModule_Create(&MODULE);
    if (m == NULL) return NULL;
    if (add_ufuncs(m) < 0 || add_rotation(m) < 0) { Py_DECREF(m); return NULL; }
    {
        /* ufunc name -> index for scalar() */
        PyObject *d = PyDict_New();
        int u;
        if (d == NULL) goto fail;
        for (u = 0; u < NUFUNC; u++) {
            PyObject *i = PyLong_FromLong(u);
            if (i == NULL || PyDict_SetItemString(d, USPECS[u].name, i) < 0) {
                Py_XDECREF(i); Py_DECREF(d); goto fail;
            }
            Py_DECREF(i);
        }
        if (PyModule_AddObject(m, "SCALAR_INDEX", d) < 0) { Py_DECREF(d); goto fail; }
    }
#define ADDINT(name) if (PyModule_AddIntConstant(m, #name, name) < 0) goto fail
    ADDINT(WS_OK); ADDINT(WS_EPARAM); ADDINT(WS_EDOMAIN); ADDINT(WS_ESINGULAR);
    ADDINT(WS_ENONFINITE); ADDINT(WS_EMAXSTEPS); ADDINT(WS_ESTEPSIZE); ADDINT(WS_ENOORBIT);
    ADDINT(WS_ECONVERGE); ADDINT(WS_ERHS); ADDINT(WS_EBUFFER); ADDINT(WS_EINTR); ADDINT(WS_WCONE);
    ADDINT(WS_WTERMINAL); ADDINT(WS_ENOCONTACT); ADDINT(WS_WEDGE);
    ADDINT(WS_EV_PSI); ADDINT(WS_EV_THETA); ADDINT(WS_EV_Y); ADDINT(WS_EV_YAW_EXT);
    ADDINT(WS_EV_Y_EXT); ADDINT(WS_EV_PITCH_EXT); ADDINT(WS_EV_X); ADDINT(WS_TRAJ_NUSER);
    {
        /* offsets of the domain events after the user's (ws_traj.h) */
        ws_traj t0;
        t0.nuser = 0;
        if (PyModule_AddIntConstant(m, "WS_TRAJ_EV_SINGULAR", WS_TRAJ_EV_SINGULAR(&t0)) < 0 ||
            PyModule_AddIntConstant(m, "WS_TRAJ_EV_BSING", WS_TRAJ_EV_BSING(&t0)) < 0 ||
            PyModule_AddIntConstant(m, "WS_TRAJ_EV_FLANK", WS_TRAJ_EV_FLANK(&t0)) < 0)
            goto fail;
    }
    ADDINT(WS_AMP_PSI); ADDINT(WS_AMP_THETA); ADDINT(WS_AMP_Y); ADDINT(WS_AMP_LEVEL);
    ADDINT(WS_DIMS_ALL); ADDINT(WS_DIMS_NOTAPING); ADDINT(WS_DIMS_NOFLANGE);
    ADDINT(WS_DIMS_NOSD); ADDINT(WS_DIMS_NOQR);
#undef ADDINT
    return m;
fail:
    Py_DECREF(m);
    return NULL;
}
