/* libeom-study: computing the missing chunks of a file on threads.  Each
 * thread has its own worker (its own model); a thread takes the next
 * wanted chunk, computes it and delivers it under the lock, so at most one
 * chunk per thread is held in memory.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <pthread.h>
#include <stdio.h>
#include <string.h>

#include "base/threads.h"
#include "file.h"

void eom_study_run_options_init(eom_study_run_options *o)
{
    if (!o)
        return;
    memset(o, 0, sizeof *o);
    o->struct_size = sizeof *o;
    o->jobs = 1;
    o->stride = 1;
}

typedef struct pool {
    const eom_study *st;
    eom_study_file *f;
    eom_study_run_options o;
    pthread_mutex_t lock;
    int64_t next, done, total;
    int status;
    char msg[STUDY_MSG];
} pool;

static int wanted(const pool *p, int64_t k)
{
    return k % p->o.stride == p->o.offset && !(p->f && eom_study_file_has(p->f, k)) &&
           !(p->o.skip && p->o.skip[k]);
}

/* The next wanted chunk, or -1 (under the lock). */
static int64_t take(pool *p)
{
    while (p->next < p->st->nchunks && !wanted(p, p->next))
        p->next++;
    return !p->status && p->next < p->st->nchunks ? p->next++ : -1;
}

static int deliver(pool *p, const eom_study_chunk *c)
{
    if (p->o.sink)
        return p->o.sink(p->o.sink_user, c);
    int status = eom_study_file_append(p->f, c);
    if (status)
        snprintf(p->msg, sizeof p->msg, "%s", eom_study_file_errmsg(p->f));
    return status;
}

static void *work(void *arg)
{
    pool *p = arg;
    eom_study_worker *w = NULL;
    int status = eom_study_worker_create(p->st, &w);
    pthread_mutex_lock(&p->lock);
    if (status && !p->status) {
        p->status = status;
        snprintf(p->msg, sizeof p->msg, "%s: a worker could not load the model: %s",
                 p->st->source, eom_strerror(status));
    }
    for (int64_t k = status ? -1 : take(p); k >= 0; k = take(p)) {
        pthread_mutex_unlock(&p->lock);
        eom_study_chunk *c = NULL;
        status = eom_study_compute(w, k, &c);
        pthread_mutex_lock(&p->lock);
        if (!status)
            status = deliver(p, c);
        else
            snprintf(p->msg, sizeof p->msg, "chunk %lld: %s", (long long)k, eom_strerror(status));
        if (status && !p->status)
            p->status = status;
        eom_study_chunk_free(c);
        if (!status && p->o.progress)
            p->o.progress(p->o.progress_user, ++p->done, p->total);
    }
    pthread_mutex_unlock(&p->lock);
    eom_study_worker_free(w);
    return NULL;
}

int eom_study_run(const eom_study *st, eom_study_file *f, const eom_study_run_options *o)
{
    pool p = {.st = st, .f = f};
    eom_study_run_options_init(&p.o);
    if (o && o->struct_size >= sizeof p.o)
        p.o = *o;
    if (!st || !st->prepared || (!f && !p.o.sink) || (f && f->st != st) || p.o.stride < 1 ||
        p.o.offset < 0 || p.o.offset >= p.o.stride)
        return EOM_ERR_ARGUMENT;
    for (int64_t k = 0; k < st->nchunks; k++)
        p.total += wanted(&p, k);
    if (p.total == 0)
        return EOM_OK;
    pthread_mutex_init(&p.lock, NULL);
    eomb_threads_run(p.o.jobs, work, &p);
    pthread_mutex_destroy(&p.lock);
    if (p.status && f && p.msg[0])
        snprintf(f->msg, sizeof f->msg, "%s", p.msg);
    return p.status;
}
