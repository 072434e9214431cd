/* libeom base layer: one piece of work shared by a few threads.
 * SPDX-License-Identifier: GPL-2.0-or-later
 *
 * The sweep (src/analysis/sweep.c), the design study (src/study/run.c) and
 * eom run's formatting (src/cli/point_text.c) all run one function in N
 * threads, the calling thread among them, each thread taking its next item
 * of work from a queue that fn's argument holds.  Compiled into every
 * library and program that runs threads (never exported).
 */
#ifndef EOM_BASE_THREADS_H
#define EOM_BASE_THREADS_H

/* The most threads eomb_threads_run starts, the caller's among them. */
#define EOMB_THREADS_MAX 64

/* Runs fn(arg) in jobs threads at once (at least 1, at most
 * EOMB_THREADS_MAX), the calling thread one of them, and returns when
 * every one has returned.  A thread that cannot be created is not an
 * error: fn runs in fewer threads (it takes its work from a shared queue,
 * so what it computes is the same).  Returns the number of threads that
 * ran fn. */
int eomb_threads_run(int jobs, void *(*fn)(void *), void *arg);

#endif
