/* src/base/threads.c: eomb_threads_run runs fn in the number of threads
 * asked for, 1 for fewer than 1, at most EOMB_THREADS_MAX, and when a
 * thread cannot be created (pthread_create refused through the linker's
 * --wrap) in the threads it has, the caller's among them.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <errno.h>
#include <pthread.h>
#include <stdio.h>

#include "base/threads.h"
#include "test_util.h"

int __real_pthread_create(pthread_t *t, const pthread_attr_t *a, void *(*fn)(void *), void *arg);
int __wrap_pthread_create(pthread_t *t, const pthread_attr_t *a, void *(*fn)(void *), void *arg);

static int allowed = -1; /* threads pthread_create may still create; -1: any */

int __wrap_pthread_create(pthread_t *t, const pthread_attr_t *a, void *(*fn)(void *), void *arg)
{
    if (allowed == 0)
        return EAGAIN;
    if (allowed > 0)
        allowed--;
    return __real_pthread_create(t, a, fn, arg);
}

typedef struct count {
    pthread_mutex_t lock;
    pthread_t caller;
    int runs, caller_runs;
} count;

static void *run(void *arg)
{
    count *c = arg;
    pthread_mutex_lock(&c->lock);
    c->runs++;
    c->caller_runs += pthread_equal(pthread_self(), c->caller) != 0;
    pthread_mutex_unlock(&c->lock);
    return NULL;
}

/* fn's runs with jobs asked for and `create` threads creatable (-1: any):
 * as many as eomb_threads_run says, want of them, one on the caller. */
static void check_runs(int jobs, int create, int want)
{
    count c = {.lock = PTHREAD_MUTEX_INITIALIZER, .caller = pthread_self()};
    allowed = create;
    int ran = eomb_threads_run(jobs, run, &c);
    CHECK_MSG(ran == want && c.runs == want && c.caller_runs == 1,
              "%d jobs, %d creatable: %d threads said, %d runs (%d on the caller), %d wanted", jobs,
              create, ran, c.runs, c.caller_runs, want);
}

int main(void)
{
    check_runs(1, -1, 1);
    check_runs(0, -1, 1);
    check_runs(-5, -1, 1);
    check_runs(2, -1, 2);
    check_runs(EOMB_THREADS_MAX, -1, EOMB_THREADS_MAX);
    check_runs(1000, -1, EOMB_THREADS_MAX);
    check_runs(8, 0, 1); /* no thread can be created: the caller alone */
    check_runs(8, 3, 4);
    return test_summary("base_threads");
}
