/* eom study: what cmd_study.c and study_mpi.c share.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#ifndef EOM_STUDY_CLI_H
#define EOM_STUDY_CLI_H

#include <stdint.h>

#include "cli.h"
#include "eom/eom_study.h"

typedef struct study_options {
    eomcli_args base; /* model, --set, --strict */
    const char **grids, **randoms;
    int ngrids, nrandoms;
    const char *samples, *freq, *out;
    long long count;
    uint64_t seed;
    int jobs, chunk, resume, force, quiet;
    char *command;
} study_options;

typedef int (*study_maker)(const study_options *o, eom_study **out);

/* Opens o->out for st (reported on failure: EOMCLI_FAILED). */
int eomcli_study_open(const study_options *o, const eom_study *st, eom_study_file **f);
/* Finishes f and prints the summary (unless --quiet). */
int eomcli_study_finish(const study_options *o, const eom_study *st, eom_study_file *f);

/* The number of MPI processes this one was launched among (1 without a
 * launcher); when above 1 without MPI support, a message says so and 0. */
int eomcli_study_mpi_size(void);
/* The study over the MPI ranks (study_mpi.c). */
int eomcli_study_mpi(const study_options *o, study_maker make);

#endif
