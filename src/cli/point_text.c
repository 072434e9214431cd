/* eom run: the text of many points, formatted in threads and written in
 * order (cli.h, eomcli_write_points).
 * SPDX-License-Identifier: GPL-2.0-or-later
 *
 * Formatting the numbers was most of the serial part of a long sweep, so
 * `--jobs N` gained little (docs/performance.md).  Here N threads (the
 * caller's among them) format a chunk of points each into its own memory
 * stream; the caller's thread then writes the chunk's texts in point
 * order.  Every point's text is what text() writes to the file itself, so
 * the file is byte for byte the one a single thread writes; a point whose
 * memory stream cannot be had (out of memory) is formatted straight into
 * the file when its turn comes.  One chunk at a time: memory stays
 * bounded by the chunk, not the sweep.
 */
#define _POSIX_C_SOURCE 200809L /* open_memstream */

#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>

#include "base/threads.h"
#include "cli.h"

#define POINTS_PER_JOB 16 /* a chunk: enough to share, small in memory */

typedef struct chunk {
    eomcli_point_text text;
    const void *ctx;
    int first, count;
    char **buf; /* a point's text, or NULL: format it when written */
    size_t *len;
    pthread_mutex_t lock;
    int next;
} chunk;

static void format_one(chunk *c, int i)
{
    c->buf[i] = NULL;
    FILE *m = open_memstream(&c->buf[i], &c->len[i]);
    if (!m) {
        c->buf[i] = NULL;
        return;
    }
    c->text(m, c->first + i, c->ctx);
    if (fclose(m) != 0) {
        free(c->buf[i]);
        c->buf[i] = NULL;
    }
}

static void *format_points(void *arg)
{
    chunk *c = arg;
    for (;;) {
        pthread_mutex_lock(&c->lock);
        int i = c->next++;
        pthread_mutex_unlock(&c->lock);
        if (i >= c->count)
            return NULL;
        format_one(c, i);
    }
}

/* Formats c's points in jobs threads (this one among them), then writes
 * them to fp in order. */
static void write_chunk(FILE *fp, chunk *c, int jobs)
{
    c->next = 0;
    eomb_threads_run(jobs < c->count ? jobs : c->count, format_points, c);
    for (int i = 0; i < c->count; i++) {
        if (c->buf[i])
            fwrite(c->buf[i], 1, c->len[i], fp);
        else
            c->text(fp, c->first + i, c->ctx);
        free(c->buf[i]);
    }
}

void eomcli_write_points(FILE *fp, int n, int jobs, eomcli_point_text text, const void *ctx)
{
    int size = jobs * POINTS_PER_JOB;
    chunk c = {.text = text, .ctx = ctx};
    if (jobs > 1 && n > 1) {
        c.buf = malloc((size_t)size * sizeof *c.buf);
        c.len = malloc((size_t)size * sizeof *c.len);
    }
    if (!c.buf || !c.len) { /* one thread, or no memory for the chunk */
        free(c.buf);
        free(c.len);
        for (int i = 0; i < n; i++)
            text(fp, i, ctx);
        return;
    }
    pthread_mutex_init(&c.lock, NULL);
    for (c.first = 0; c.first < n; c.first += size) {
        c.count = n - c.first < size ? n - c.first : size;
        write_chunk(fp, &c, jobs);
    }
    pthread_mutex_destroy(&c.lock);
    free(c.buf);
    free(c.len);
}
