/* eom run's formatting in threads (src/cli/point_text.c): for any number
 * of threads and points, and when memory streams cannot be had (every
 * third open_memstream refused, through the linker's --wrap), the file
 * holds the bytes that one thread writes.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#define _POSIX_C_SOURCE 200809L
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli/cli.h"
#include "test_util.h"

FILE *__real_open_memstream(char **buf, size_t *len);
FILE *__wrap_open_memstream(char **buf, size_t *len);

static int refuse_every; /* 0: none refused; k: every k-th call */
static int opened;
static int refused; /* calls refused: the fallback ran */
static pthread_mutex_t count_lock = PTHREAD_MUTEX_INITIALIZER;

FILE *__wrap_open_memstream(char **buf, size_t *len)
{
    pthread_mutex_lock(&count_lock);
    int refuse = refuse_every > 0 && ++opened % refuse_every == 0;
    refused += refuse;
    pthread_mutex_unlock(&count_lock);
    return refuse ? NULL : __real_open_memstream(buf, len);
}

/* Point i's text: its number, then a line whose length varies from point
 * to point (a longer text before a shorter one in the same place of the
 * window), sometimes none at all. */
static void point(FILE *fp, int i, const void *ctx)
{
    (void)ctx;
    if (i % 7 == 3)
        return;
    fprintf(fp, "point %d:", i);
    for (int k = 0; k < (i * 37) % 301; k++)
        fputc('a' + (i + k) % 26, fp);
    fputc('\n', fp);
}

/* The bytes eomcli_write_points writes for n points in jobs threads
 * (*size of them), or NULL. */
static char *written(int n, int jobs, long *size)
{
    FILE *fp = tmpfile();
    if (!fp)
        return NULL;
    eomcli_write_points(fp, n, jobs, point, NULL);
    *size = ftell(fp);
    char *b = malloc((size_t)*size + 1);
    rewind(fp);
    if (b && fread(b, 1, (size_t)*size, fp) != (size_t)*size) {
        free(b);
        b = NULL;
    }
    fclose(fp);
    return b;
}

int main(void)
{
    static const int counts[] = {0, 1, 2, 5, 33, 200, 1001};
    static const int jobs[] = {2, 3, 8, 64};
    for (int refuse = 0; refuse <= 3; refuse += 3) {
        refuse_every = refuse;
        for (size_t c = 0; c < sizeof counts / sizeof counts[0]; c++) {
            long one_size = 0;
            char *one = written(counts[c], 1, &one_size);
            CHECK(one != NULL);
            for (size_t j = 0; one && j < sizeof jobs / sizeof jobs[0]; j++) {
                long size = -1;
                char *many = written(counts[c], jobs[j], &size);
                CHECK_MSG(many && size == one_size && memcmp(one, many, (size_t)size) == 0,
                          "%d points, %d threads, open_memstream refused every %d calls (0: "
                          "never): not one thread's bytes", counts[c], jobs[j], refuse);
                free(many);
            }
            free(one);
        }
    }
    CHECK(refused > 0); /* the refusals happened: the direct fallback ran */
    return test_summary("cli_point_text");
}
