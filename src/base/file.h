/* libeom base layer: output files written atomically.
 * SPDX-License-Identifier: GPL-2.0-or-later
 *
 * A file is written under a temporary name beside its final one
 * ("NAME.part-PID-N") and renamed onto NAME only when every byte has been
 * written and the stream closed without error.  A run that is killed, or a
 * write that fails (full disk), never leaves a file under NAME that looks
 * complete; the temporary name is removed on failure.  A process killed
 * by a signal may leave a ".part-" file behind, never a finished-looking
 * one.
 *
 * The one rule for what stands at NAME already: a regular file is
 * replaced; a symbolic link is refused (ELOOP), never written through nor
 * replaced, whichever writer (report, VRML, CLI, study), since replacing
 * it would silently cut the link and writing through it would put a file
 * where the caller did not name one; a folder is refused (EISDIR); a
 * device or FIFO is refused here (EEXIST) and only the VRML writer opens
 * one by its own name to write into it in place.  eomb_file_strerror says
 * so in words.
 */
#ifndef EOM_BASE_FILE_H
#define EOM_BASE_FILE_H

#include <stdio.h>

/* A temporary name beside a final one, for any writer: one that writes
 * a stream (eomb_afile below), or a library that creates its file by name
 * (libmatio, HDF5: give it `tmp`, let it create or truncate the file
 * there, then commit). */
typedef struct eomb_tmpname {
    char *path; /* the final name */
    char *tmp;  /* the temporary name, "PATH.part-PID-N" */
} eomb_tmpname;

/* What the rule above says of what stands at path: 0 when nothing or a
 * regular file does (it may be written), else the errno value of the
 * refusal: ELOOP a symbolic link, EISDIR a folder, EEXIST another file.
 * For a writer that must refuse before it starts working (a study, which
 * writes its file after hours of points), and the one check
 * eomb_tmpname_reserve makes. */
int eomb_file_refusal(const char *path);

/* Creates the temporary file (empty, O_EXCL, mode 0666 less the umask)
 * and keeps its name in t; *fd receives its open descriptor (fd NULL: it
 * is closed).  Returns 0, or an errno value (t is then empty and needs no
 * abort): ELOOP when path is a symbolic link, EISDIR a folder, EEXIST
 * another file that is not regular (a device or FIFO is never replaced by
 * the rename). */
int eomb_tmpname_reserve(eomb_tmpname *t, const char *path, int *fd);

/* Renames the temporary file onto the final name (0, or the errno value;
 * on failure the temporary file is removed).  Frees t's names. */
int eomb_tmpname_commit(eomb_tmpname *t);

/* Removes the temporary file; the final name is untouched.  Frees t's
 * names; an empty t is fine. */
void eomb_tmpname_abort(eomb_tmpname *t);

typedef struct eomb_afile {
    FILE *fp;          /* write here (eomb_fprintf, fwrite, fputs...) */
    eomb_tmpname name; /* where the stream goes, and where it ends */
} eomb_afile;

/* Opens a temporary file beside path for writing ("w" semantics, mode 0666
 * less the umask).  Returns 0, or an errno value (f is then empty and
 * needs no abort): ELOOP, EISDIR or EEXIST as eomb_tmpname_reserve. */
int eomb_afile_open(eomb_afile *f, const char *path);

/* Flushes and closes the stream and renames the temporary file onto the
 * final name.  Returns 0, or the errno value of the first failure (a
 * write error recorded on the stream counts: EIO when errno is lost); on
 * failure the temporary file is removed and nothing is renamed.  Frees f's
 * names either way. */
int eomb_afile_commit(eomb_afile *f);

/* Closes and removes the temporary file; the final name is untouched. */
void eomb_afile_abort(eomb_afile *f);

/* The temporary name of an open file (for a caller that removes it from a
 * signal handler), or NULL. */
const char *eomb_afile_tmpname(const eomb_afile *f);

/* The text of an errno value returned by these functions, for a message
 * "cannot write PATH: TEXT": the rule above in words for ELOOP, EISDIR
 * and EEXIST, eomb_strerror's text for the others.  NUL-terminated in buf
 * (truncated to size). */
void eomb_file_strerror(int err, char *buf, size_t size);

#endif
