/* libeom analysis: parameter sweeps (optionally threaded) and stability
 * boundaries refined by root finding.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <float.h>
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "analysis/internal.h"
#include "base/struct_size.h"
#include "base/text.h" /* numbers in messages: locale-proof */
#include "base/threads.h"

struct eom_sweep {
    eomi_allocator alloc;
    int n;
    double *values;
    eom_result **res;
    eom_analysis **an;
    int nb;
    eom_boundary *b;
    char errmsg[512]; /* why the call that made it failed; "" after success */
};

static void eom_sweep_options_defaults(eom_sweep_options *o)
{
    memset(o, 0, sizeof *o);
    o->struct_size = sizeof *o;
    o->jobs = 1;
    o->boundaries = 1;
    o->boundary_tol = 1e-10;
}

EOMI_DEFINE_OPTIONS_INIT(eom_sweep_options, eom_sweep_options, jobs, reserved_size)

/* What one evaluation needs. */
typedef struct sweep_ctx {
    eom_build_fn build;
    eom_build_ss_fn build_ss;
    void *user;
    eom_analysis_options aopts;
} sweep_ctx;

/* Build, linearise and analyse at value v.  *res is kept only if keep. */
static int evaluate(const sweep_ctx *cx, double v, const eom_analysis_options *ao, int keep,
                    eom_result **res_out, eom_analysis **an, char *msg, size_t msgsize)
{
    *an = NULL;
    if (res_out)
        *res_out = NULL;
    eom_ss *ss = NULL;
    int st;
    if (cx->build_ss) {
        st = cx->build_ss(cx->user, v, &ss);
        if (st) {
            eomb_snprintf(msg, msgsize, "building the model at %.17g: %s", v, eom_strerror(st));
            return st;
        }
    } else {
        eom_system *sys = NULL;
        eom_result *res = NULL;
        st = cx->build(cx->user, v, &sys);
        if (st) {
            eomb_snprintf(msg, msgsize, "building the model at %.17g: %s%s%s", v, eom_strerror(st),
                     sys ? ": " : "", sys ? eom_errmsg(sys) : "");
            eom_system_free(sys);
            return st;
        }
        st = eom_linearise(sys, &res);
        if (st) {
            eomb_snprintf(msg, msgsize, "linearising at %.17g: %s", v, eom_errmsg(sys));
            eom_system_free(sys);
            return st;
        }
        eom_system_free(sys);
        st = eom_ss_from_result(res, &ss);
        if (st || !keep || !res_out)
            eom_result_free(res);
        else
            *res_out = res;
        if (st) {
            if (res_out && *res_out) {
                eom_result_free(*res_out);
                *res_out = NULL;
            }
            eomb_snprintf(msg, msgsize, "at %.17g: %s", v, eom_strerror(st));
            return st;
        }
    }
    st = eom_analyse(ss, ao, an);
    eom_ss_free(ss);
    if (st) {
        eomb_snprintf(msg, msgsize, "analysing at %.17g: %s", v,
                      *an ? eom_analysis_errmsg(*an) : eom_strerror(st));
        eom_analysis_free(*an);
        *an = NULL;
        if (res_out && *res_out) {
            eom_result_free(*res_out);
            *res_out = NULL;
        }
    }
    return st;
}

/* ---- the threaded pass ---------------------------------------------------- */

typedef struct pass {
    const sweep_ctx *cx;
    eom_sweep *sw;
    const eom_sweep_options *so;
    int *status;
    char (*msg)[256];
    pthread_mutex_t lock;
    int next, done, stop;
} pass;

static void *worker(void *arg)
{
    pass *ps = arg;
    for (;;) {
        pthread_mutex_lock(&ps->lock);
        int i = ps->stop ? ps->sw->n : ps->next++;
        pthread_mutex_unlock(&ps->lock);
        if (i >= ps->sw->n)
            break;
        int st = evaluate(ps->cx, ps->sw->values[i], &ps->cx->aopts, 1, &ps->sw->res[i],
                          &ps->sw->an[i], ps->msg[i], sizeof ps->msg[i]);
        pthread_mutex_lock(&ps->lock);
        ps->status[i] = st;
        if (st)
            ps->stop = 1;
        ps->done++;
        if (ps->so->progress)
            ps->so->progress(ps->so->progress_user, ps->done, ps->sw->n);
        pthread_mutex_unlock(&ps->lock);
    }
    return NULL;
}

/* ---- stability boundaries ------------------------------------------------- */

/* The root of an nearest to the prediction pr (complex). */
static int nearest_root(const eom_analysis *an, const double *pr, double *out)
{
    double best = INFINITY;
    int found = 0;
    for (int i = 0; i < an->ntrack; i++) {
        double re = an->track[2 * i], im = an->track[2 * i + 1];
        if (im < 0.0)
            continue;
        double d = hypot(re - pr[0], im - pr[1]);
        if (d < best) {
            best = d;
            out[0] = re;
            out[1] = im;
            found = 1;
        }
    }
    return found;
}

typedef struct tracked {
    const sweep_ctx *cx;
    eom_analysis_options ao;
    double va, vb, la[2], lb[2]; /* current bracket and its roots */
    int status;
    char msg[256];
} tracked;

/* Re of the tracked root at v; the root itself in lam. */
static double track_eval(tracked *t, double v, double *lam)
{
    double s = (v - t->va) / (t->vb - t->va), pr[2];
    pr[0] = t->la[0] + s * (t->lb[0] - t->la[0]);
    pr[1] = t->la[1] + s * (t->lb[1] - t->la[1]);
    eom_analysis *an = NULL;
    int st = evaluate(t->cx, v, &t->ao, 0, NULL, &an, t->msg, sizeof t->msg);
    if (st) {
        t->status = st;
        return NAN;
    }
    if (!nearest_root(an, pr, lam)) {
        lam[0] = lam[1] = NAN;
    }
    eom_analysis_free(an);
    return lam[0];
}

/* Brent's method on the real part of the tracked root in [t->va, t->vb]. */
static int refine(tracked *t, double fa, double fb, double xtol, eom_boundary *out)
{
    double a = t->va, b = t->vb, c = a, fc = fa, d = b - a, e = d;
    double lam_a[2] = {t->la[0], t->la[1]}, lam_b[2] = {t->lb[0], t->lb[1]}, lam_c[2];
    lam_c[0] = lam_a[0];
    lam_c[1] = lam_a[1];
    for (int it = 0; it < 200; it++) {
        if ((fb > 0.0) == (fc > 0.0)) {
            c = a;
            fc = fa;
            lam_c[0] = lam_a[0];
            lam_c[1] = lam_a[1];
            d = e = b - a;
        }
        if (fabs(fc) < fabs(fb)) {
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
            double t0 = lam_b[0], t1 = lam_b[1];
            lam_a[0] = lam_b[0];
            lam_a[1] = lam_b[1];
            lam_b[0] = lam_c[0];
            lam_b[1] = lam_c[1];
            lam_c[0] = t0;
            lam_c[1] = t1;
        }
        double tol1 = 2.0 * DBL_EPSILON * fabs(b) + 0.5 * xtol, xm = 0.5 * (c - b);
        if (fabs(xm) <= tol1 || fb == 0.0) {
            out->value = b;
            out->re = lam_b[0];
            out->im = lam_b[1];
            return EOM_OK;
        }
        if (fabs(e) >= tol1 && fabs(fa) > fabs(fb)) {
            double s = fb / fa, p, q, r;
            if (a == c) {
                p = 2.0 * xm * s;
                q = 1.0 - s;
            } else {
                q = fa / fc;
                r = fb / fc;
                p = s * (2.0 * xm * q * (q - r) - (b - a) * (r - 1.0));
                q = (q - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if (p > 0.0)
                q = -q;
            p = fabs(p);
            double m1 = 3.0 * xm * q - fabs(tol1 * q), m2 = fabs(e * q);
            if (2.0 * p < (m1 < m2 ? m1 : m2)) {
                e = d;
                d = p / q;
            } else {
                d = xm;
                e = d;
            }
        } else {
            d = xm;
            e = d;
        }
        a = b;
        fa = fb;
        lam_a[0] = lam_b[0];
        lam_a[1] = lam_b[1];
        b += fabs(d) > tol1 ? d : (xm > 0.0 ? tol1 : -tol1);
        /* predict from the current bracket [b, c] */
        t->va = a;
        t->la[0] = lam_a[0];
        t->la[1] = lam_a[1];
        t->vb = c;
        t->lb[0] = lam_c[0];
        t->lb[1] = lam_c[1];
        if (t->va == t->vb)
            t->vb = t->va + 1e-300;
        fb = track_eval(t, b, lam_b);
        if (t->status)
            return t->status;
        if (isnan(fb))
            return EOM_ERR_NUMERICAL;
    }
    return EOM_ERR_NUMERICAL;
}

static int cmp_boundary(const void *x, const void *y)
{
    const eom_boundary *a = x, *b = y;
    if (a->value != b->value)
        return a->value < b->value ? -1 : 1;
    if (a->im != b->im)
        return a->im < b->im ? -1 : 1;
    return 0;
}

static int find_boundaries(eom_sweep *sw, const sweep_ctx *cx, const eom_sweep_options *so,
                           int kmin, char *msg, size_t msgsize)
{
    const eomi_allocator *al = &sw->alloc;
    int maxr = 0;
    for (int i = 0; i < sw->n; i++)
        maxr = sw->an[i]->ntrack > maxr ? sw->an[i]->ntrack : maxr;
    double *za = eomi_dalloc(al, 2 * (size_t)maxr + 2), *zb = eomi_dalloc(al, 2 * (size_t)maxr + 2);
    char *used = eomi_alloc(al, 2 * (size_t)maxr + 2), *useda = used ? used + maxr + 1 : NULL;
    int cap = 8;
    sw->b = eomi_alloc(al, cap * sizeof *sw->b);
    if (!za || !zb || !used || !sw->b) {
        eomi_free(al, za);
        eomi_free(al, zb);
        eomi_free(al, used);
        return EOM_ERR_NOMEM;
    }
    int status = EOM_OK;
    tracked t;
    memset(&t, 0, sizeof t);
    t.cx = cx;
    t.ao = cx->aopts;
    t.ao.flags = 0;
    t.ao.max_structural = kmin;
    double xtol = so->boundary_tol > 0.0 ? so->boundary_tol : 1e-10;
    for (int i = 0; i + 1 < sw->n && !status; i++) {
        const eom_analysis *A0 = sw->an[i], *A1 = sw->an[i + 1];
        int na = A0->ntrack, nb = A1->ntrack;
        memcpy(za, A0->track, 2 * (size_t)na * sizeof *za);
        memcpy(zb, A1->track, 2 * (size_t)nb * sizeof *zb);
        memset(used, 0, (size_t)maxr + 1);
        memset(useda, 0, (size_t)maxr + 1);
        /* greedy matching over all roots (conjugates too, so that two real
         * roots merging into a pair stay matched): the closest free pair
         * first */
        for (int round = 0; round < na && round < nb; round++) {
            int ba = -1, bb = -1;
            double bd = INFINITY;
            for (int a = 0; a < na; a++) {
                if (useda[a])
                    continue;
                for (int b = 0; b < nb; b++) {
                    if (used[b])
                        continue;
                    double dd = hypot(za[2 * a] - zb[2 * b], za[2 * a + 1] - zb[2 * b + 1]);
                    if (dd < bd) {
                        bd = dd;
                        ba = a;
                        bb = b;
                    }
                }
            }
            if (ba < 0)
                break;
            useda[ba] = used[bb] = 1;
            int a = ba, best = bb;
            /* one member of each pair */
            if (za[2 * a + 1] < 0.0 || zb[2 * best + 1] < 0.0)
                continue;
            double ra = za[2 * a], rb = zb[2 * best];
            if ((ra < 0.0) == (rb < 0.0) || (ra == 0.0 && rb == 0.0))
                continue;
            /* real parts within round-off of zero at both ends: no crossing
             * that the numbers can show (an undamped root flickers) */
            if (A0->track_marginal[a] && A1->track_marginal[best])
                continue;
            t.va = sw->values[i];
            t.vb = sw->values[i + 1];
            t.la[0] = ra;
            t.la[1] = za[2 * a + 1];
            t.lb[0] = rb;
            t.lb[1] = zb[2 * best + 1];
            eom_boundary bd_;
            memset(&bd_, 0, sizeof bd_);
            status = refine(&t, ra, rb, xtol, &bd_);
            if (status) {
                eomb_snprintf(msg, msgsize, "stability boundary between %.17g and %.17g: %s",
                         sw->values[i], sw->values[i + 1],
                         t.status ? t.msg : eom_strerror(status));
                break;
            }
            /* a jump of the matching, not a crossing */
            if (!(fabs(bd_.re) <= 1e-6 * (1.0 + hypot(bd_.re, bd_.im))))
                continue;
            bd_.kind = bd_.im > 0.0 ? EOM_BOUNDARY_COMPLEX : EOM_BOUNDARY_REAL;
            if (bd_.im < 0.0)
                bd_.im = -bd_.im;
            double dv = sw->values[i + 1] - sw->values[i];
            bd_.direction = ((rb - ra) * dv > 0.0) ? 1 : -1;
            if (sw->nb == cap) {
                cap *= 2;
                eom_boundary *nbp = eomi_realloc(al, sw->b, cap * sizeof *sw->b);
                if (!nbp) {
                    status = EOM_ERR_NOMEM;
                    break;
                }
                sw->b = nbp;
            }
            sw->b[sw->nb++] = bd_;
        }
    }
    if (!status && sw->nb > 1)
        qsort(sw->b, sw->nb, sizeof *sw->b, cmp_boundary);
    eomi_free(al, za);
    eomi_free(al, zb);
    eomi_free(al, used);
    return status;
}

/* ---- driver ------------------------------------------------------------------ */

void eom_sweep_free(eom_sweep *sw)
{
    if (!sw)
        return;
    eomi_allocator al = sw->alloc;
    for (int i = 0; i < sw->n; i++) {
        if (sw->res)
            eom_result_free(sw->res[i]);
        if (sw->an)
            eom_analysis_free(sw->an[i]);
    }
    eomi_free(&al, sw->res);
    eomi_free(&al, sw->an);
    eomi_free(&al, sw->values);
    eomi_free(&al, sw->b);
    eomi_free(&al, sw);
}

/* A sweep holding nothing but its message: what a failed run hands back
 * (NULL when even that cannot be allocated). */
static eom_sweep *failed_sweep(const eomi_allocator *al, const char *msg)
{
    eom_sweep *sw = eomi_alloc(al, sizeof *sw);
    if (!sw)
        return NULL;
    memset(sw, 0, sizeof *sw);
    sw->alloc = *al;
    eomb_snprintf(sw->errmsg, sizeof sw->errmsg, "%s", msg);
    return sw;
}

static int sweep_run(sweep_ctx *cx, int nvalues, const double *values,
                     const eom_sweep_options *opts, eom_sweep **out)
{
    if (!out)
        return EOM_ERR_ARGUMENT;
    *out = NULL;
    if (nvalues < 0 || (nvalues > 0 && !values))
        return EOM_ERR_ARGUMENT;
    eom_sweep_options so;
    eom_sweep_options_defaults(&so);
    char why[256];
    int st = opts ? eomi_struct_read(&so, sizeof so, opts,
                                     EOMI_SIZE_THROUGH(eom_sweep_options, jobs),
                                     "eom_sweep_options", why, sizeof why)
                  : EOM_OK;
    if (st == EOM_OK)
        st = eoma_read_options(so.analysis, &cx->aopts, why, sizeof why);
    const eomi_allocator *al = eomi_default_allocator();
    if (st) {
        *out = failed_sweep(al, why);
        return st;
    }
    eom_sweep *sw = failed_sweep(al, "");
    if (!sw)
        return EOM_ERR_NOMEM;
    sw->n = nvalues;
    sw->values = eomi_dalloc(al, (size_t)nvalues);
    sw->res = eomi_alloc(al, ((size_t)nvalues + 1) * sizeof *sw->res);
    sw->an = eomi_alloc(al, ((size_t)nvalues + 1) * sizeof *sw->an);
    pass ps;
    memset(&ps, 0, sizeof ps);
    ps.status = eomi_alloc(al, ((size_t)nvalues + 1) * sizeof *ps.status);
    ps.msg = eomi_alloc(al, ((size_t)nvalues + 1) * sizeof *ps.msg);
    char bmsg[sizeof sw->errmsg] = "eom_sweep: out of memory";
    int status = EOM_ERR_NOMEM;
    if (!sw->values || !sw->res || !sw->an || !ps.status || !ps.msg)
        goto fail;
    memcpy(sw->values, values, (size_t)nvalues * sizeof(double));
    ps.cx = cx;
    ps.sw = sw;
    ps.so = &so;
    pthread_mutex_init(&ps.lock, NULL);
    eomb_threads_run(so.jobs < nvalues ? so.jobs : nvalues, worker, &ps);
    pthread_mutex_destroy(&ps.lock);
    status = EOM_OK;
    for (int i = 0; i < nvalues; i++)
        if (ps.status[i] || !sw->an[i]) {
            status = ps.status[i] ? ps.status[i] : EOM_ERR_NUMERICAL;
            eomb_snprintf(bmsg, sizeof bmsg, "%s", ps.msg[i]);
            break;
        }
    if (status)
        goto fail;
    /* The same structural zeros at every point: where a genuine root came so
     * close to zero that it was taken for structural, analyse again. */
    int kmin = -1;
    for (int i = 0; i < nvalues; i++)
        if (kmin < 0 || sw->an[i]->nstruct < kmin)
            kmin = sw->an[i]->nstruct;
    if (cx->aopts.max_structural >= 0 && kmin > cx->aopts.max_structural)
        kmin = cx->aopts.max_structural;
    eom_analysis_options capped = cx->aopts;
    capped.max_structural = kmin;
    for (int i = 0; i < nvalues; i++) {
        if (sw->an[i]->nstruct <= kmin)
            continue;
        eom_analysis *an = NULL;
        eom_result *res = NULL;
        status = evaluate(cx, values[i], &capped, 1, &res, &an, bmsg, sizeof bmsg);
        if (status)
            goto fail;
        eom_analysis_free(sw->an[i]);
        eom_result_free(sw->res[i]);
        sw->an[i] = an;
        sw->res[i] = res;
    }
    if (so.boundaries && nvalues > 1) {
        status = find_boundaries(sw, cx, &so, kmin, bmsg, sizeof bmsg);
        if (status)
            goto fail;
    }
    eomi_free(al, ps.status);
    eomi_free(al, ps.msg);
    *out = sw;
    return EOM_OK;
fail:
    /* the points computed are dropped: a failed run hands out no data */
    eomi_free(al, ps.status);
    eomi_free(al, ps.msg);
    eom_sweep_free(sw);
    *out = failed_sweep(al, bmsg);
    return status;
}

/* Both entry points: exactly one of build and build_ss is given. */
static int start_sweep(eom_build_fn build, eom_build_ss_fn build_ss, void *user, int nvalues,
                       const double *values, const eom_sweep_options *opts, eom_sweep **out)
{
    if (!build && !build_ss) {
        if (out)
            *out = failed_sweep(eomi_default_allocator(), "eom_sweep_run: no build function given");
        return EOM_ERR_ARGUMENT;
    }
    sweep_ctx cx;
    memset(&cx, 0, sizeof cx);
    cx.build = build;
    cx.build_ss = build_ss;
    cx.user = user;
    return sweep_run(&cx, nvalues, values, opts, out);
}

int eom_sweep_run(eom_build_fn build, void *user, int nvalues, const double *values,
                  const eom_sweep_options *opts, eom_sweep **out)
{
    return start_sweep(build, NULL, user, nvalues, values, opts, out);
}

int eom_sweep_run_ss(eom_build_ss_fn build, void *user, int nvalues, const double *values,
                     const eom_sweep_options *opts, eom_sweep **out)
{
    return start_sweep(NULL, build, user, nvalues, values, opts, out);
}

int eom_sweep_count(const eom_sweep *sw) { return sw ? sw->n : 0; }
const char *eom_sweep_errmsg(const eom_sweep *sw) { return sw ? sw->errmsg : ""; }
double eom_sweep_value(const eom_sweep *sw, int i)
{
    return sw && i >= 0 && i < sw->n ? sw->values[i] : NAN;
}
const eom_analysis *eom_sweep_analysis(const eom_sweep *sw, int i)
{
    return sw && i >= 0 && i < sw->n ? sw->an[i] : NULL;
}
const eom_result *eom_sweep_result(const eom_sweep *sw, int i)
{
    return sw && i >= 0 && i < sw->n ? sw->res[i] : NULL;
}
int eom_sweep_boundary_count(const eom_sweep *sw) { return sw ? sw->nb : 0; }
const eom_boundary *eom_sweep_boundary(const eom_sweep *sw, int i)
{
    return sw && i >= 0 && i < sw->nb ? &sw->b[i] : NULL;
}
