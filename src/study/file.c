/* libeom-study: the output file.  While the study runs, its chunks are
 * appended to a journal PATH.part (a header naming the study, then records
 * of size, bytes and checksum), which a kill at any moment leaves readable
 * up to its last whole record.  When every chunk is in, the HDF5 file is
 * written from the journal (h5.c) under a temporary name beside PATH
 * (base/file.h: PATH.part-PID-N) and renamed to PATH.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "base/file.h"
#include "file.h"

#define JOURNAL_MAGIC 0x5944555453454f45ull /* "EOESTUDY" */
#define RECORD_MAGIC 0x44524345524f4545ull  /* "EEORECRD" */

typedef struct journal_header {
    uint64_t magic, version;
    char id[24];
    int64_t npoints, nchunks;
    uint64_t check;
} journal_header;

typedef struct record_header {
    uint64_t magic, size;
} record_header;

#define FILE_FAIL(f, status, ...) study_fail((f)->msg, sizeof (f)->msg, status, __VA_ARGS__)

static int exists(const char *path)
{
    struct stat sb;
    return stat(path, &sb) == 0;
}

static char *with_suffix(const char *path, const char *suffix)
{
    size_t n = strlen(path), m = strlen(suffix);
    char *s = malloc(n + m + 1);
    if (s) {
        memcpy(s, path, n);
        memcpy(s + n, suffix, m + 1);
    }
    return s;
}

static journal_header make_header(const eom_study *st)
{
    journal_header h;
    memset(&h, 0, sizeof h);
    h.magic = JOURNAL_MAGIC;
    h.version = 1;
    snprintf(h.id, sizeof h.id, "%s", st->id);
    h.npoints = st->npoints;
    h.nchunks = st->nchunks;
    h.check = study_hash(STUDY_FNV_START, &h, offsetof(journal_header, check));
    return h;
}

/* pwrite or pread all of n bytes at `at`; 0 or -1. */
static int transfer(int fd, void *p, size_t n, off_t at, int writing)
{
    char *b = p;
    while (n) {
        ssize_t done = writing ? pwrite(fd, b, n, at) : pread(fd, b, n, at);
        if (done < 0 && errno == EINTR)
            continue;
        if (done <= 0)
            return -1;
        b += done;
        n -= (size_t)done;
        at += done;
    }
    return 0;
}

static int write_all(int fd, const void *p, size_t n, off_t at)
{
    return transfer(fd, (void *)p, n, at, 1);
}

static int read_all(int fd, void *p, size_t n, off_t at)
{
    return transfer(fd, p, n, at, 0);
}

/* Reads the record at `at`: its payload into *bytes (malloc'ed) and its
 * size; 0, or -1 when torn or damaged. */
static int read_record(int fd, off_t at, void **bytes, size_t *size)
{
    record_header rh;
    uint64_t check;
    *bytes = NULL;
    if (read_all(fd, &rh, sizeof rh, at) || rh.magic != RECORD_MAGIC || rh.size > ((uint64_t)1 << 40))
        return -1;
    void *b = malloc(rh.size ? rh.size : 1);
    if (!b || read_all(fd, b, rh.size, at + (off_t)sizeof rh) ||
        read_all(fd, &check, sizeof check, at + (off_t)(sizeof rh + rh.size)) ||
        check != study_hash(STUDY_FNV_START, b, rh.size)) {
        free(b);
        return -1;
    }
    *bytes = b;
    *size = rh.size;
    return 0;
}

/* Indexes the journal's whole records; a torn tail is cut off. */
static int scan_journal(eom_study_file *f)
{
    off_t at = sizeof(journal_header);
    for (;;) {
        void *bytes;
        size_t size;
        eom_study_chunk *c = NULL;
        if (read_record(f->fd, at, &bytes, &size))
            break;
        int ok = eom_study_chunk_from_bytes(f->st, bytes, size, &c) == EOM_OK;
        free(bytes);
        if (!ok)
            break;
        int64_t k = eom_study_chunk_index(c);
        eom_study_chunk_free(c);
        if (f->offset[k] < 0) {
            f->offset[k] = at;
            f->missing--;
        }
        at += (off_t)(sizeof(record_header) + size + sizeof(uint64_t));
    }
    f->end = at;
    if (ftruncate(f->fd, at) != 0)
        return FILE_FAIL(f, EOM_ERR_IO, "%s: cannot cut its torn last record: %s", f->part,
                         EOMB_ERRNO_TEXT(errno));
    return EOM_OK;
}

/* "cannot write NAME: TEXT" as the other writers say it, with the rule
 * of base/file.h in words (a symbolic link, a folder or another file at
 * NAME is refused). */
static int cannot_write(eom_study_file *f, const char *name, int err)
{
    char why[128];
    eomb_file_strerror(err, why, sizeof why);
    return FILE_FAIL(f, EOM_ERR_IO, "cannot write %s: %s", name, why);
}

static int new_journal(eom_study_file *f, int replace);

/* 1 when the file is shorter than a header and is the start of want. */
static int torn_header(int fd, const journal_header *want)
{
    unsigned char got[sizeof *want];
    ssize_t n = pread(fd, got, sizeof got, 0);
    return n >= 0 && (size_t)n < sizeof got && memcmp(got, want, (size_t)n) == 0;
}

static int continue_journal(eom_study_file *f)
{
    journal_header want = make_header(f->st), got;
    /* never through a link (one planted since refuse_targets looked) */
    if ((f->fd = open(f->part, O_RDWR | O_NOFOLLOW | O_CLOEXEC)) < 0)
        return errno == ELOOP ? cannot_write(f, f->part, ELOOP)
                              : FILE_FAIL(f, EOM_ERR_IO, "%s: cannot open: %s", f->part,
                                          EOMB_ERRNO_TEXT(errno));
    /* nor into a FIFO or device planted there since: refused in the rule's words */
    struct stat sb;
    if (fstat(f->fd, &sb) != 0)
        return FILE_FAIL(f, EOM_ERR_IO, "%s: cannot open: %s", f->part, EOMB_ERRNO_TEXT(errno));
    if (!S_ISREG(sb.st_mode))
        return cannot_write(f, f->part, S_ISDIR(sb.st_mode) ? EISDIR : EEXIST);
    if (torn_header(f->fd, &want)) { /* killed while writing the header: start again */
        close(f->fd);
        return new_journal(f, 1);
    }
    if (read_all(f->fd, &got, sizeof got, 0) || got.magic != JOURNAL_MAGIC ||
        got.check != study_hash(STUDY_FNV_START, &got, offsetof(journal_header, check)))
        return FILE_FAIL(f, EOM_ERR_INVALID_VALUE, "%s: not the partial file of a study; "
                         "nothing was changed", f->part);
    if (memcmp(&got, &want, sizeof got) != 0)
        return FILE_FAIL(f, EOM_ERR_INVALID_VALUE, "%s was made by another study (id %.16s, this "
                         "study is %s): not resumed, nothing was changed", f->part, got.id,
                         f->st->id);
    return scan_journal(f);
}

static int new_journal(eom_study_file *f, int replace)
{
    journal_header h = make_header(f->st);
    /* A journal replaced is removed first and the new one created O_EXCL:
     * a link planted at PATH.part since refuse_targets looked makes the
     * open fail instead of redirecting the write (O_TRUNC would follow
     * it and truncate its target); unlink removes the name, never what a
     * link names. */
    if (replace && unlink(f->part) != 0 && errno != ENOENT)
        return FILE_FAIL(f, EOM_ERR_IO, "%s: cannot replace: %s", f->part, EOMB_ERRNO_TEXT(errno));
    f->fd = open(f->part, O_RDWR | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
    if (f->fd < 0)
        return FILE_FAIL(f, EOM_ERR_IO, "%s: cannot create: %s", f->part, EOMB_ERRNO_TEXT(errno));
    if (write_all(f->fd, &h, sizeof h, 0))
        return FILE_FAIL(f, EOM_ERR_IO, "%s: cannot write: %s", f->part, EOMB_ERRNO_TEXT(errno));
    f->end = sizeof h;
    return EOM_OK;
}

/* The rule of base/file.h for PATH and PATH.part, applied when the file
 * is opened, before any point is computed: a symbolic link, a folder or
 * another file that is not regular at either is refused now, whatever the
 * flags, in the words the HDF5 file's rename would use hours later. */
static int refuse_targets(eom_study_file *f)
{
    const char *const names[] = {f->path, f->part};
    for (size_t i = 0; i < sizeof names / sizeof *names; i++) {
        int e = eomb_file_refusal(names[i]);
        if (e)
            return cannot_write(f, names[i], e);
    }
    return EOM_OK;
}

/* What may be done with the paths there already. */
static int check_existing(eom_study_file *f, int flags)
{
    int resume = flags & EOM_STUDY_RESUME, force = flags & EOM_STUDY_FORCE;
    if (exists(f->path) && !force) {
        if (!resume)
            return FILE_FAIL(f, EOM_ERR_IO, "%s exists (--force replaces it); nothing was "
                             "written", f->path);
        char id[32];
        if (study_h5_read_id(f->path, id, sizeof id) != 0)
            return FILE_FAIL(f, EOM_ERR_INVALID_VALUE, "%s exists and is not a study's file; "
                             "nothing was written", f->path);
        if (strcmp(id, f->st->id) != 0)
            return FILE_FAIL(f, EOM_ERR_INVALID_VALUE, "%s was made by another study (id %s, "
                             "this study is %s): not resumed, nothing was written", f->path, id,
                             f->st->id);
        if (!exists(f->part))
            f->complete = 1;
    }
    if (exists(f->part) && !resume && !force)
        return FILE_FAIL(f, EOM_ERR_IO, "%s: a partial study is there (--resume continues it, "
                         "--force starts again); nothing was written", f->part);
    return EOM_OK;
}

int eom_study_file_open(const eom_study *st, const char *path, int flags, const char *command,
                        eom_study_file **out, char *errbuf, size_t errsize)
{
    if (!out)
        return EOM_ERR_ARGUMENT;
    *out = NULL;
    if (!st || !st->prepared || !path || !path[0])
        return study_fail(errbuf, errsize, EOM_ERR_ARGUMENT, "no prepared study or no file name");
    eom_study_file *f = calloc(1, sizeof *f);
    if (!f || !(f->path = with_suffix(path, "")) || !(f->part = with_suffix(path, ".part")) ||
        !(f->command = with_suffix(command ? command : "", "")) ||
        !(f->offset = malloc((size_t)st->nchunks * sizeof *f->offset))) {
        eom_study_file_close(f);
        return study_fail(errbuf, errsize, EOM_ERR_NOMEM, "out of memory");
    }
    f->st = st;
    f->fd = -1;
    pthread_mutex_init(&f->lock, NULL);
    f->missing = st->nchunks;
    for (int64_t k = 0; k < st->nchunks; k++)
        f->offset[k] = -1;
    int status = refuse_targets(f);
    if (!status)
        status = check_existing(f, flags);
    if (!status && f->complete)
        status = study_h5_read_summary(f);
    else if (!status)
        status = (flags & EOM_STUDY_RESUME) && exists(f->part) ? continue_journal(f)
                                                               : new_journal(f, flags & EOM_STUDY_FORCE);
    if (status) {
        study_fail(errbuf, errsize, status, "%s", f->msg);
        eom_study_file_close(f);
        return status;
    }
    *out = f;
    return EOM_OK;
}

int eom_study_file_has(const eom_study_file *f, int64_t chunk)
{
    return f && chunk >= 0 && chunk < f->st->nchunks && (f->complete || f->offset[chunk] >= 0);
}

int64_t eom_study_file_missing(const eom_study_file *f)
{
    return f ? (f->complete ? 0 : f->missing) : -1;
}

static int append_locked(eom_study_file *f, const eom_study_chunk *c);

int eom_study_file_append(eom_study_file *f, const eom_study_chunk *c)
{
    if (!f || !c)
        return EOM_ERR_ARGUMENT;
    pthread_mutex_lock(&f->lock);
    int status = append_locked(f, c);
    pthread_mutex_unlock(&f->lock);
    return status;
}

static int append_locked(eom_study_file *f, const eom_study_chunk *c)
{
    int64_t k = eom_study_chunk_index(c);
    if (eom_study_file_has(f, k))
        return EOM_OK;
    size_t size;
    const void *bytes = eom_study_chunk_bytes(c, &size);
    record_header rh = {RECORD_MAGIC, size};
    uint64_t check = study_hash(STUDY_FNV_START, bytes, size);
    off_t at = f->end;
    if (write_all(f->fd, &rh, sizeof rh, at) || write_all(f->fd, bytes, size, at + (off_t)sizeof rh) ||
        write_all(f->fd, &check, sizeof check, at + (off_t)(sizeof rh + size)))
        return FILE_FAIL(f, EOM_ERR_IO, "%s: cannot write: %s", f->part, EOMB_ERRNO_TEXT(errno));
    f->offset[k] = at;
    f->end = at + (off_t)(sizeof rh + size + sizeof check);
    f->missing--;
    return EOM_OK;
}

int study_file_chunk(eom_study_file *f, int64_t k, eom_study_chunk **out)
{
    void *bytes;
    size_t size;
    *out = NULL;
    if (f->offset[k] < 0 || read_record(f->fd, f->offset[k], &bytes, &size))
        return FILE_FAIL(f, EOM_ERR_IO, "%s: chunk %lld cannot be read back", f->part, (long long)k);
    int status = eom_study_chunk_from_bytes(f->st, bytes, size, out);
    free(bytes);
    return status ? FILE_FAIL(f, status, "%s: chunk %lld is damaged", f->part, (long long)k) : EOM_OK;
}

int eom_study_file_finish(eom_study_file *f)
{
    if (!f)
        return EOM_ERR_ARGUMENT;
    if (f->complete)
        return EOM_OK;
    if (f->missing)
        return FILE_FAIL(f, EOM_ERR_ARGUMENT, "%s: %lld chunks are missing", f->part,
                         (long long)f->missing);
    eomb_tmpname out;
    int e = eomb_tmpname_reserve(&out, f->path, NULL);
    if (e)
        return cannot_write(f, f->path, e);
    int status = study_h5_write(f, out.tmp);
    if (status) {
        eomb_tmpname_abort(&out);
        return status;
    }
    if ((e = eomb_tmpname_commit(&out)) != 0)
        return cannot_write(f, f->path, e);
    close(f->fd);
    f->fd = -1;
    unlink(f->part);
    f->complete = 1;
    return EOM_OK;
}

void eom_study_file_close(eom_study_file *f)
{
    if (!f)
        return;
    if (f->fd >= 0)
        close(f->fd);
    if (f->st)
        pthread_mutex_destroy(&f->lock);
    free(f->path);
    free(f->part);
    free(f->command);
    free(f->offset);
    free(f->map);
    free(f);
}

const char *eom_study_file_errmsg(const eom_study_file *f)
{
    return f ? f->msg : "";
}

int eom_study_file_summary(const eom_study_file *f, eom_study_summary *out)
{
    if (!f || !out || !f->complete)
        return EOM_ERR_ARGUMENT;
    *out = f->summary;
    return EOM_OK;
}

const signed char *eom_study_file_map(const eom_study_file *f, int *rows, int *cols)
{
    int ok = f && f->complete && f->map;
    if (rows)
        *rows = ok ? f->map_rows : 0;
    if (cols)
        *cols = ok ? f->map_cols : 0;
    return ok ? f->map : NULL;
}
