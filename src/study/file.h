/* libeom-study: the output file, shared by file.c (journal) and h5.c (HDF5).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#ifndef EOM_STUDY_FILE_H
#define EOM_STUDY_FILE_H

#include <pthread.h>
#include <sys/types.h>

#include "internal.h"

struct eom_study_file {
    const eom_study *st;
    char *path, *part, *command;
    int fd;             /* the journal */
    pthread_mutex_t lock; /* appends from several threads */
    off_t end;          /* where the next record goes */
    int64_t *offset;    /* of each chunk's record, -1: missing */
    int64_t missing;
    int complete;       /* PATH is written */
    eom_study_summary summary;
    signed char *map;   /* 2-D grids */
    int map_rows, map_cols;
    char msg[STUDY_MSG];
};

/* Chunk k read back from the journal (checked). */
int study_file_chunk(eom_study_file *f, int64_t k, eom_study_chunk **out);
/* Writes the HDF5 file at tmp (a name the caller reserved, renames and
 * removes) from the journal, fills the summary and map. */
int study_h5_write(eom_study_file *f, const char *tmp);
/* The study_id attribute of an HDF5 file; 0 or -1. */
int study_h5_read_id(const char *path, char *id, size_t size);
/* The summary of a finished f->path, from its attributes. */
int study_h5_read_summary(eom_study_file *f);

#endif
