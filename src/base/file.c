/* libeom base layer: output files written atomically (see file.h).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#define _POSIX_C_SOURCE 200809L

#include "base/file.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static void afile_clear(eomb_afile *f)
{
    free(f->path);
    free(f->tmp);
    f->fp = NULL;
    f->path = f->tmp = NULL;
}

/* Creates a temporary name that did not exist (O_EXCL): NAME.part-PID-N.
 * The number only makes the name unique among this process's open files,
 * so it is taken from the attempt count, not from shared state. */
static int open_tmp(eomb_afile *f, size_t len)
{
    for (int attempt = 0; attempt < 1000; attempt++) {
        snprintf(f->tmp, len, "%s.part-%ld-%d", f->path, (long)getpid(), attempt);
        int fd = open(f->tmp, O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
        if (fd >= 0) {
            f->fp = fdopen(fd, "w");
            if (f->fp)
                return 0;
            int e = errno;
            close(fd);
            unlink(f->tmp);
            return e;
        }
        if (errno != EEXIST)
            return errno;
    }
    return EEXIST;
}

int eomb_afile_open(eomb_afile *f, const char *path)
{
    f->fp = NULL;
    f->tmp = NULL;
    f->path = NULL;
    /* The rename would replace whatever stands at path: never a device, a
     * FIFO, a folder or a link such as /dev/stdout (a caller that means to
     * write into a device opens it itself, as the VRML writer does). */
    struct stat sb;
    if (lstat(path, &sb) == 0 && !S_ISREG(sb.st_mode))
        return S_ISDIR(sb.st_mode) ? EISDIR : EEXIST;
    size_t n = strlen(path);
    size_t len = n + 48;
    f->path = malloc(n + 1);
    f->tmp = malloc(len);
    if (!f->path || !f->tmp) {
        afile_clear(f);
        return ENOMEM;
    }
    memcpy(f->path, path, n + 1);
    int e = open_tmp(f, len);
    if (e)
        afile_clear(f);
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
    if (!e && rename(f->tmp, f->path) != 0)
        e = errno ? errno : EIO;
    if (e)
        unlink(f->tmp);
    afile_clear(f);
    return e;
}

void eomb_afile_abort(eomb_afile *f)
{
    if (f->fp) {
        fclose(f->fp);
        unlink(f->tmp);
    }
    afile_clear(f);
}

const char *eomb_afile_tmpname(const eomb_afile *f)
{
    return f->fp ? f->tmp : NULL;
}
