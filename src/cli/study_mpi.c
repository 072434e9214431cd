/* eom study under mpirun: every rank builds the same study from the same
 * arguments; the chunks are dealt round-robin (chunk k to rank k mod K).
 * Rank 0 owns the file: it computes its share on threads while its main
 * thread receives the other ranks' chunks (their bytes, as they complete)
 * and appends them.  Gathering to rank 0 needs only serial HDF5 and keeps
 * one file format for every way of running (docs/scaling.md measures it).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#define _POSIX_C_SOURCE 200809L

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "study_cli.h"

static int launched_size(void)
{
    static const char *const vars[] = {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE", "MPI_LOCALNRANKS"};
    for (size_t i = 0; i < sizeof vars / sizeof *vars; i++) {
        const char *v = getenv(vars[i]);
        if (v && atoi(v) > 1)
            return atoi(v);
    }
    return 1;
}

#ifndef EOM_HAVE_MPI

int eomcli_study_mpi_size(void)
{
    if (launched_size() == 1)
        return 1;
    fputs("eom study: launched by mpirun, but this eom was built without MPI (see "
          "docs/scaling.md); every process would write the same file\n", stderr);
    return 0;
}

int eomcli_study_mpi(const study_options *o, study_maker make)
{
    (void)o;
    (void)make;
    return EOMCLI_FAILED;
}

#else

#include <mpi.h>
#include <pthread.h>

enum { TAG_CHUNK = 1, TAG_DONE = 2 };

int eomcli_study_mpi_size(void)
{
    return launched_size();
}

typedef struct rank0 {
    const study_options *o;
    const eom_study *st;
    eom_study_file *f;
    int size, status;
} rank0;

/* Rank 0's own share, on its threads. */
static void *compute_share(void *arg)
{
    rank0 *r = arg;
    eom_study_run_options ro;
    eom_study_run_options_init(&ro);
    ro.jobs = r->o->jobs;
    ro.stride = r->size;
    ro.offset = 0;
    r->status = eom_study_run(r->st, r->f, &ro);
    return NULL;
}

/* Receives one message if there is one: 1 when a rank said it is done. */
static int receive(rank0 *r, int *failed)
{
    int ready = 0, bytes;
    MPI_Status ms;
    MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &ready, &ms);
    if (!ready) {
        struct timespec pause = {0, 500000}; /* no busy wait beside the computing threads */
        nanosleep(&pause, NULL);
        return 0;
    }
    MPI_Get_count(&ms, MPI_BYTE, &bytes);
    char *buf = malloc(bytes > 0 ? (size_t)bytes : 1);
    if (!buf)
        MPI_Abort(MPI_COMM_WORLD, EOMCLI_FAILED);
    MPI_Recv(buf, bytes, MPI_BYTE, ms.MPI_SOURCE, ms.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    eom_study_chunk *c = NULL;
    if (ms.MPI_TAG == TAG_CHUNK && !*failed) {
        if (eom_study_chunk_from_bytes(r->st, buf, (size_t)bytes, &c) ||
            eom_study_file_append(r->f, c)) {
            fprintf(stderr, "eom: rank %d's chunk: %s\n", ms.MPI_SOURCE,
                    c ? eom_study_file_errmsg(r->f) : "damaged in transit");
            *failed = 1;
        }
    }
    eom_study_chunk_free(c);
    free(buf);
    return ms.MPI_TAG == TAG_DONE;
}

static int run_rank0(rank0 *r, unsigned char *skip)
{
    int rc = eomcli_study_open(r->o, r->st, &r->f);
    MPI_Bcast(&rc, 1, MPI_INT, 0, MPI_COMM_WORLD);
    if (rc)
        return rc;
    int64_t n = eom_study_dimension(r->st, EOM_STUDY_CHUNKS);
    for (int64_t k = 0; k < n; k++)
        skip[k] = (unsigned char)eom_study_file_has(r->f, k);
    MPI_Bcast(skip, (int)n, MPI_UNSIGNED_CHAR, 0, MPI_COMM_WORLD);
    pthread_t thread;
    if (pthread_create(&thread, NULL, compute_share, r) != 0)
        MPI_Abort(MPI_COMM_WORLD, EOMCLI_FAILED);
    int failed = 0;
    for (int done = 1; done < r->size;)
        done += receive(r, &failed);
    pthread_join(thread, NULL);
    if (r->status)
        fprintf(stderr, "eom: %s\n", eom_study_file_errmsg(r->f));
    rc = failed || r->status ? EOMCLI_FAILED : eomcli_study_finish(r->o, r->st, r->f);
    eom_study_file_close(r->f);
    return rc;
}

static int send_chunk(void *user, const eom_study_chunk *c)
{
    (void)user;
    size_t size;
    const void *bytes = eom_study_chunk_bytes(c, &size);
    return MPI_Send(bytes, (int)size, MPI_BYTE, 0, TAG_CHUNK, MPI_COMM_WORLD) == MPI_SUCCESS
               ? EOM_OK : EOM_ERR_IO;
}

static int run_other(const study_options *o, const eom_study *st, int rank, int size,
                     unsigned char *skip)
{
    int rc;
    MPI_Bcast(&rc, 1, MPI_INT, 0, MPI_COMM_WORLD);
    if (rc)
        return rc;
    MPI_Bcast(skip, (int)eom_study_dimension(st, EOM_STUDY_CHUNKS), MPI_UNSIGNED_CHAR, 0,
              MPI_COMM_WORLD);
    eom_study_run_options ro;
    eom_study_run_options_init(&ro);
    ro.jobs = o->jobs;
    ro.stride = size;
    ro.offset = rank;
    ro.skip = skip;
    ro.sink = send_chunk;
    if (eom_study_run(st, NULL, &ro) != EOM_OK)
        MPI_Abort(MPI_COMM_WORLD, EOMCLI_FAILED); /* rank 0 would wait for ever */
    MPI_Send(NULL, 0, MPI_BYTE, 0, TAG_DONE, MPI_COMM_WORLD);
    return EOMCLI_OK;
}

int eomcli_study_mpi(const study_options *o, study_maker make)
{
    int provided, rank, size;
    MPI_Init_thread(NULL, NULL, MPI_THREAD_SERIALIZED, &provided);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    eom_study *st = NULL;
    /* Every rank sets up the same study; only rank 0 reports. */
    if (rank != 0 && !freopen("/dev/null", "w", stderr))
        return EOMCLI_FAILED;
    int rc = make(o, &st), worst;
    MPI_Allreduce(&rc, &worst, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    unsigned char *skip = worst ? NULL : calloc((size_t)eom_study_dimension(st, EOM_STUDY_CHUNKS) + 1, 1);
    if (!worst && (!skip || provided < MPI_THREAD_SERIALIZED)) {
        fputs("eom study: out of memory, or MPI without MPI_THREAD_SERIALIZED\n", stderr);
        MPI_Abort(MPI_COMM_WORLD, EOMCLI_FAILED);
    }
    if (!worst) {
        rank0 r = {.o = o, .st = st, .size = size};
        rc = rank == 0 ? run_rank0(&r, skip) : run_other(o, st, rank, size, skip);
        MPI_Bcast(&rc, 1, MPI_INT, 0, MPI_COMM_WORLD);
    }
    free(skip);
    eom_study_free(st);
    MPI_Finalize();
    return worst ? worst : rc;
}

#endif
