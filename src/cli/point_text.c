/* eom run: the text of many points, formatted in threads and written in
 * order (cli.h, eomcli_write_points).
 * SPDX-License-Identifier: GPL-2.0-or-later
 *
 * Formatting the numbers was most of the serial part of a long sweep, so
 * `--jobs N` gained little (docs/performance.md).  Here N threads (the
 * caller's among them) run one loop for the whole file: a thread writes
 * the next point in order when its text is ready and no other thread is
 * writing, and otherwise formats the next point not yet taken into a
 * memory stream.  So the writing overlaps the formatting, no thread
 * waits for a batch to finish, and the threads are started once per file.
 * Every point's text is what text() writes to the file itself, so the file
 * is byte for byte the one a single thread writes; a point whose memory
 * stream cannot be had (out of memory) is formatted straight into the
 * file when its turn comes.  At most a window of points is formatted
 * ahead of the writing: memory stays bounded by the window, not the
 * sweep.  Each place of the window keeps its memory stream for the whole
 * file, rewound for every point it holds, so its buffer is allocated and
 * grown once, not once a point (a stream a point cost 2.5% more
 * instructions than formatting straight into the file).
 */
#define _POSIX_C_SOURCE 200809L /* open_memstream */

#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>

#include "base/threads.h"
#include "cli.h"

#define POINTS_AHEAD 16 /* per thread: enough to share, small in memory */

typedef struct slot {
    FILE *m;   /* a memory stream over buf, or NULL */
    char *buf; /* the point's text (the first end bytes) */
    size_t len; /* the stream's own size, which a rewind need not update */
    off_t end;
    int direct; /* no text in buf: format the point when it is written */
    int ready;
} slot;

typedef struct queue {
    FILE *fp;
    eomcli_point_text text;
    const void *ctx;
    int n, window;
    slot *slots; /* point i in slots[i % window] */
    pthread_mutex_t lock;
    pthread_cond_t changed; /* a point written, or the next one to write ready */
    int next;               /* the first point no thread has taken */
    int written;            /* points written */
    int writing;            /* a thread is writing point `written` */
} queue;

static void format_one(queue *q, int i)
{
    slot *s = &q->slots[i % q->window];
    s->direct = 1;
    if (!s->m && !(s->m = open_memstream(&s->buf, &s->len)))
        return;
    rewind(s->m);
    q->text(s->m, i, q->ctx);
    /* the position, not len: POSIX leaves len after a rewind to the
     * library (glibc updates it at every flush, musl need not) */
    if (fflush(s->m) == 0 && !ferror(s->m) && (s->end = ftello(s->m)) >= 0) {
        s->direct = 0;
    } else { /* a failed stream is not reused */
        fclose(s->m);
        free(s->buf);
        s->m = NULL;
        s->buf = NULL;
    }
}

static void write_one(queue *q, int i)
{
    const slot *s = &q->slots[i % q->window];
    if (ferror(q->fp)) /* the file is lost already: its commit reports it */
        return;
    if (s->direct)
        q->text(q->fp, i, q->ctx);
    else
        fwrite(s->buf, 1, (size_t)s->end, q->fp);
}

/* The loop of every thread (under the lock but while formatting or
 * writing).  Writing comes first: it is the one serial part, and it makes
 * room in the window. */
static void *write_points_in_turn(void *arg)
{
    queue *q = arg;
    pthread_mutex_lock(&q->lock);
    while (q->written < q->n) {
        int i;
        if (!q->writing && q->slots[q->written % q->window].ready) {
            i = q->written;
            q->writing = 1;
            pthread_mutex_unlock(&q->lock);
            write_one(q, i);
            pthread_mutex_lock(&q->lock);
            q->slots[i % q->window].ready = 0;
            q->written++;
            q->writing = 0;
            pthread_cond_broadcast(&q->changed);
        } else if (q->next < q->n && q->next < q->written + q->window) {
            i = q->next++; /* its slot held point i - window, written */
            pthread_mutex_unlock(&q->lock);
            format_one(q, i);
            pthread_mutex_lock(&q->lock);
            q->slots[i % q->window].ready = 1;
            if (i == q->written)
                pthread_cond_broadcast(&q->changed);
        } else {
            pthread_cond_wait(&q->changed, &q->lock);
        }
    }
    pthread_mutex_unlock(&q->lock);
    return NULL;
}

void eomcli_write_points(FILE *fp, int n, int jobs, eomcli_point_text text, const void *ctx)
{
    if (jobs > n)
        jobs = n;
    if (jobs > EOMB_THREADS_MAX)
        jobs = EOMB_THREADS_MAX;
    queue q = {.fp = fp, .text = text, .ctx = ctx, .n = n, .window = jobs * POINTS_AHEAD};
    if (jobs > 1)
        q.slots = calloc((size_t)q.window, sizeof *q.slots);
    if (!q.slots) { /* one thread, or no memory for the window */
        for (int i = 0; i < n; i++)
            text(fp, i, ctx);
        return;
    }
    pthread_mutex_init(&q.lock, NULL);
    pthread_cond_init(&q.changed, NULL);
    eomb_threads_run(jobs, write_points_in_turn, &q);
    pthread_cond_destroy(&q.changed);
    pthread_mutex_destroy(&q.lock);
    for (int k = 0; k < q.window; k++)
        if (q.slots[k].m) {
            fclose(q.slots[k].m);
            free(q.slots[k].buf);
        }
    free(q.slots);
}
