/* libeom base layer: output files written atomically (see file.h).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#define _POSIX_C_SOURCE 200809L

#include "base/file.h"
#include "base/text.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static void tmpname_clear(eomb_tmpname *t)
{
    free(t->path);
    free(t->tmp);
    t->path = t->tmp = NULL;
}

/* Creates a temporary name that did not exist (O_EXCL): NAME.part-PID-N.
 * The number only makes the name unique among this process's open files,
 * so it is taken from the attempt count, not from shared state.  Returns
 * the descriptor, or -1 with errno set. */
static int open_tmp(eomb_tmpname *t, size_t len)
{
    for (int attempt = 0; attempt < 1000; attempt++) {
        snprintf(t->tmp, len, "%s.part-%ld-%d", t->path, (long)getpid(), attempt);
        int fd = open(t->tmp, O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
        if (fd >= 0 || errno != EEXIST)
            return fd;
    }
    /* not EEXIST: that one says the target itself is refused
     * (eomb_file_strerror) */
    errno = EAGAIN;
    return -1;
}

int eomb_file_refusal(const char *path)
{
    struct stat sb;
    if (lstat(path, &sb) != 0 || S_ISREG(sb.st_mode))
        return 0;
    return S_ISLNK(sb.st_mode) ? ELOOP : S_ISDIR(sb.st_mode) ? EISDIR : EEXIST;
}

int eomb_tmpname_reserve(eomb_tmpname *t, const char *path, int *fd)
{
    t->path = t->tmp = NULL;
    /* The rename would replace whatever stands at path: never a link, a
     * folder, a device or a FIFO (file.h: the rule). */
    int refused = eomb_file_refusal(path);
    if (refused)
        return refused;
    size_t n = strlen(path), len = n + 48;
    t->path = malloc(n + 1);
    t->tmp = malloc(len);
    if (!t->path || !t->tmp) {
        tmpname_clear(t);
        return ENOMEM;
    }
    memcpy(t->path, path, n + 1);
    int d = open_tmp(t, len);
    if (d < 0) {
        int e = errno;
        tmpname_clear(t);
        return e;
    }
    if (fd)
        *fd = d;
    else
        close(d);
    return 0;
}

int eomb_tmpname_commit(eomb_tmpname *t)
{
    int e = rename(t->tmp, t->path) == 0 ? 0 : errno ? errno : EIO;
    if (e)
        unlink(t->tmp);
    tmpname_clear(t);
    return e;
}

void eomb_tmpname_abort(eomb_tmpname *t)
{
    if (t->tmp)
        unlink(t->tmp);
    tmpname_clear(t);
}

int eomb_afile_open(eomb_afile *f, const char *path)
{
    int fd;
    f->fp = NULL;
    int e = eomb_tmpname_reserve(&f->name, path, &fd);
    if (e)
        return e;
    f->fp = fdopen(fd, "w");
    if (f->fp)
        return 0;
    e = errno;
    close(fd);
    eomb_tmpname_abort(&f->name);
    return e;
}

int eomb_afile_commit(eomb_afile *f)
{
    if (!f->fp)
        return EINVAL;
    errno = 0;
    int e = 0;
    if (fflush(f->fp) != 0 || ferror(f->fp))
        e = errno ? errno : EIO;
    if (fclose(f->fp) != 0 && !e)
        e = errno ? errno : EIO;
    f->fp = NULL;
    if (e) {
        eomb_tmpname_abort(&f->name);
        return e;
    }
    return eomb_tmpname_commit(&f->name);
}

void eomb_afile_abort(eomb_afile *f)
{
    if (f->fp)
        fclose(f->fp);
    f->fp = NULL;
    eomb_tmpname_abort(&f->name);
}

const char *eomb_afile_tmpname(const eomb_afile *f)
{
    return f->fp ? f->name.tmp : NULL;
}

void eomb_file_strerror(int err, char *buf, size_t size)
{
    const char *rule = err == ELOOP    ? "it is a symbolic link (libeom never writes through a "
                                         "link nor replaces one: name the file itself)"
                       : err == EISDIR ? "it is a folder"
                       : err == EEXIST ? "it exists and is not a regular file (never replaced)"
                                       : NULL;
    if (!rule)
        eomb_strerror(err, buf, size);
    else if (buf && size)
        snprintf(buf, size, "%s", rule);
}
