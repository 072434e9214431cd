/* eom-bench --peers: the benchmark chain in MuJoCo, timed through
 * mjd_transitionFD (docs/performance.md, "Peers").
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include "peer_mujoco.h"

#include <stdio.h>

#ifndef EOM_BENCH_MUJOCO

int peer_mujoco_built(void) { return 0; }
int peer_mujoco_version(void) { return 0; }

peer_chain *peer_chain_create(const peer_chain_params *p, char *err, size_t errsz)
{
    snprintf(err, errsz, "MuJoCo was not found at build time");
    return NULL;
}

void peer_chain_free(peer_chain *c) {}
void peer_chain_transition(peer_chain *c, double eps) {}

int peer_chain_eigenvalues(peer_chain *c, double *eig, char *err, size_t errsz)
{
    snprintf(err, errsz, "MuJoCo was not found at build time");
    return -1;
}

int peer_chain_states(const peer_chain *c) { return 0; }
double peer_chain_residual(const peer_chain *c) { return 0; }

#else

#include <lapacke.h>
#include <math.h>
#include <mujoco/mujoco.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

struct peer_chain {
    mjModel *model;
    mjData *data;
    mjtNum *a; /* the last transition matrix, row-major (MuJoCo's layout) */
    int nx;    /* states: 2 nv (hinges have no activation) */
};

int peer_mujoco_built(void) { return 1; }
int peer_mujoco_version(void) { return mj_version(); }

/* A growing text buffer for the MJCF. */
typedef struct text {
    char *s;
    size_t len, cap;
    int failed;
} text;

static void put(text *t, const char *fmt, ...)
{
    for (;;) {
        va_list ap;
        va_start(ap, fmt);
        char *end = t->s ? t->s + t->len : NULL; /* no offset on a null pointer */
        int n = t->failed ? 0 : vsnprintf(end, t->cap - t->len, fmt, ap);
        va_end(ap);
        if (t->failed || n < 0) {
            t->failed = 1;
            return;
        }
        if ((size_t)n < t->cap - t->len) {
            t->len += (size_t)n;
            return;
        }
        size_t cap = 2 * t->cap + (size_t)n + 1;
        char *s = realloc(t->s, cap);
        if (!s) {
            t->failed = 1;
            return;
        }
        t->s = s;
        t->cap = cap;
    }
}

/* Spring reference angle of hinge j: straight (q = 0) and at rest, the
 * spring's torque -k (0 - q_ref) must cancel gravity's on links j ... n-1,
 * and a weight m g at distance d outboard (+x) turns the chain about +y by
 * m g d; so q_ref = -(sum of m g d) / k.  chain_model.h puts link i's mass
 * centre at (i + 1/2) l and hinge j at j l. */
static double spring_reference(const peer_chain_params *p, int j)
{
    double moment = 0;
    for (int i = j; i < p->n; i++)
        moment += p->m * p->g * (i + 0.5 - j) * p->l;
    return -moment / p->k;
}

/* Links per MJCF file: tinyxml2 (Debian's, under MuJoCo's parser) refuses
 * elements nested deeper than 100, so a long chain is written as files of
 * SEGMENT nested bodies, each ending in an <include> of the next one,
 * which MuJoCo splices in before it reads the bodies. */
#define SEGMENT 64

/* One file of the MJCF: links first ... first + SEGMENT - 1.  Bodies are
 * nested one per link, each frame at its hinge (link i's at x = i l,
 * relative position (l, 0, 0) to its parent), the mass centre half a link
 * outboard, principal inertia in the body axes, a hinge about y with the
 * torsion spring as joint stiffness.  Radians; semi-implicit Euler (the
 * continuous form is read back from it exactly, peer_chain_eigenvalues).
 * No geometry, so no contacts. */
static void chain_segment(text *t, const peer_chain_params *p, int first)
{
    double l = p->l, m = p->m;
    int end = first + SEGMENT < p->n ? first + SEGMENT : p->n;
    if (first == 0)
        put(t, "<mujoco model=\"chain_%d\">\n<compiler angle=\"radian\"/>\n"
               "<option gravity=\"0 0 %.17g\" integrator=\"Euler\" timestep=\"0.002\"/>\n"
               "<worldbody>\n", p->n, -p->g);
    else
        put(t, "<mujoco>\n");
    for (int i = first; i < end; i++)
        put(t, "<body name=\"link%d\" pos=\"%.17g 0 0\">\n"
               "<inertial pos=\"%.17g 0 0\" mass=\"%.17g\" diaginertia=\"%.17g %.17g %.17g\"/>\n"
               "<joint type=\"hinge\" axis=\"0 1 0\" pos=\"0 0 0\" stiffness=\"%.17g\" "
               "springref=\"%.17g\"/>\n",
            i, i ? l : 0.0, 0.5 * l, m, m * l * l / 100, m * l * l / 12, m * l * l / 12, p->k,
            spring_reference(p, i));
    if (end < p->n)
        put(t, "<include file=\"chain_%d.xml\"/>\n", end / SEGMENT);
    for (int i = first; i < end; i++)
        put(t, "</body>\n");
    put(t, first == 0 ? "</worldbody>\n</mujoco>\n" : "</mujoco>\n");
}

/* Adds the MJCF's files to vfs (chain_0.xml the model); 0 when done. */
static int chain_mjcf(const peer_chain_params *p, mjVFS *vfs, char *err, size_t errsz)
{
    for (int first = 0; first < p->n || first == 0; first += SEGMENT) {
        text t = {NULL, 0, 0, 0};
        chain_segment(&t, p, first);
        char name[64];
        snprintf(name, sizeof name, "chain_%d.xml", first / SEGMENT);
        int added = !t.failed && mj_makeEmptyFileVFS(vfs, name, (int)t.len) == 0;
        if (added)
            memcpy(vfs->filedata[mj_findFileVFS(vfs, name)], t.s, t.len);
        free(t.s);
        if (!added) {
            snprintf(err, errsz, t.failed ? "out of memory"
                                          : "MuJoCo: no room for %s in the virtual file system",
                     name);
            return 1;
        }
    }
    return 0;
}

/* Compiles the MJCF from memory through a virtual file system. */
static mjModel *load_chain(const peer_chain_params *p, char *err, size_t errsz)
{
    mjVFS *vfs = malloc(sizeof *vfs); /* megabytes: not on the stack */
    if (!vfs) {
        snprintf(err, errsz, "out of memory");
        return NULL;
    }
    mj_defaultVFS(vfs);
    mjModel *model = NULL;
    if (!chain_mjcf(p, vfs, err, errsz)) {
        char msg[1000] = "";
        model = mj_loadXML("chain_0.xml", vfs, msg, (int)sizeof msg);
        if (!model)
            snprintf(err, errsz, "MuJoCo: %s", msg);
    }
    mj_deleteVFS(vfs);
    free(vfs);
    return model;
}

peer_chain *peer_chain_create(const peer_chain_params *p, char *err, size_t errsz)
{
    peer_chain *c = calloc(1, sizeof *c);
    if (!c) {
        snprintf(err, errsz, "out of memory");
        return NULL;
    }
    c->model = load_chain(p, err, errsz);
    if (c->model) {
        c->nx = 2 * c->model->nv + c->model->na;
        c->data = mj_makeData(c->model);
        c->a = malloc(sizeof *c->a * (size_t)c->nx * (size_t)c->nx);
    }
    if (!c->model || !c->data || !c->a) {
        if (c->model)
            snprintf(err, errsz, "out of memory");
        peer_chain_free(c);
        return NULL;
    }
    mj_forward(c->model, c->data); /* qpos0 = 0 (straight), qvel = 0 */
    return c;
}

void peer_chain_free(peer_chain *c)
{
    if (!c)
        return;
    free(c->a);
    if (c->data)
        mj_deleteData(c->data);
    if (c->model)
        mj_deleteModel(c->model);
    free(c);
}

void peer_chain_transition(peer_chain *c, double eps)
{
    mjd_transitionFD(c->model, c->data, eps, 1, c->a, NULL, NULL, NULL);
}

int peer_chain_states(const peer_chain *c) { return c->nx; }

double peer_chain_residual(const peer_chain *c)
{
    double net = 0, spring = 0;
    for (int i = 0; i < c->model->nv; i++) {
        net = fmax(net, fabs(c->data->qfrc_smooth[i]));
        spring = fmax(spring, fabs(c->data->qfrc_passive[i]));
    }
    return spring > 0 ? net / spring : net;
}

/* Semi-implicit Euler without damping advances v' = v + h a(q, v), then q
 * with v', so the velocity rows of the discrete A are [h da/dq, I + h
 * da/dv]: the continuous Jacobian [0 I; da/dq da/dv] follows without the
 * O(h^2 w^2) error of log(mu)/h. */
int peer_chain_eigenvalues(peer_chain *c, double *eig, char *err, size_t errsz)
{
    int nv = c->model->nv, n = 2 * nv;
    double h = c->model->opt.timestep;
    double *j = calloc((size_t)n * (size_t)n, sizeof *j); /* column-major */
    double *wr = malloc(sizeof *wr * (size_t)n), *wi = malloc(sizeof *wi * (size_t)n);
    int st = -1;
    if (!j || !wr || !wi || c->model->na) {
        snprintf(err, errsz, c->model->na ? "activations are not expected" : "out of memory");
        goto done;
    }
    for (int i = 0; i < nv; i++) {
        j[i + (size_t)(nv + i) * n] = 1;
        for (int k = 0; k < n; k++) {
            double a = c->a[(size_t)(nv + i) * c->nx + k] - (k == nv + i);
            j[nv + i + (size_t)k * n] = a / h;
        }
    }
    int info = LAPACKE_dgeev(LAPACK_COL_MAJOR, 'N', 'N', n, j, n, wr, wi, NULL, 1, NULL, 1);
    if (info) {
        snprintf(err, errsz, "dgeev of MuJoCo's continuous A failed (info %d)", info);
        goto done;
    }
    for (int i = 0; i < n; i++) {
        eig[2 * i] = wr[i];
        eig[2 * i + 1] = wi[i];
    }
    st = n;
done:
    free(j);
    free(wr);
    free(wi);
    return st;
}

#endif
