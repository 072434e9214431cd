/* eom command line: files written atomically, and what SIGINT/SIGTERM
 * clean up (see cli.h and docs/cli.md).
 * SPDX-License-Identifier: GPL-2.0-or-later
 *
 * The signal handler may only make async-signal-safe calls, so everything
 * it needs is prepared here in fixed storage: the temporary names of the
 * files being written (a slot is filled, then marked used; it is unmarked
 * once the file is renamed or removed) and the process group of a child
 * to kill.
 */
#define _POSIX_C_SOURCE 200809L

#include <errno.h>
#include <signal.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"

#define NSLOTS 4
#define SLOT_PATH 4200

static char slot_path[NSLOTS][SLOT_PATH];
static atomic_int slot_used[NSLOTS];
static volatile sig_atomic_t group_to_kill; /* 0: none */
static volatile sig_atomic_t handler_owner; /* the pid that installed the handler */
/* The signal being died of (0: none), and whether the main thread is
 * between creating a temporary file and registering it (or renaming one
 * and unregistering it).  A process-directed signal may be handled by any
 * thread (OpenBLAS keeps threads of its own), so masking the main thread
 * is not enough: the handler defers to the main thread instead, which
 * checks on leaving the section.  Both sides store first and load second
 * (sequentially consistent), so at least one of them sees the other. */
static atomic_int dying_of, in_section;

/* Removes the temporary files, kills the registered group, and dies of
 * sig.  Async-signal-safe. */
static void clean_up_and_die(int sig)
{
    pid_t group = (pid_t)group_to_kill;
    if (group > 0)
        kill(-group, SIGKILL);
    for (int i = 0; i < NSLOTS; i++)
        if (atomic_load(&slot_used[i]))
            unlink(slot_path[i]);
    /* The default action, raised again: the process ends of sig (at once,
     * or when the handler returns, sig being blocked in it), and its exit
     * status says which signal it was. */
    struct sigaction dfl;
    memset(&dfl, 0, sizeof dfl);
    dfl.sa_handler = SIG_DFL;
    sigemptyset(&dfl.sa_mask);
    sigaction(sig, &dfl, NULL);
    raise(sig);
}

static void on_signal(int sig)
{
    int saved = errno;
    if (getpid() != (pid_t)handler_owner) {
        /* a child between fork and exec: not its parent's files */
        signal(sig, SIG_DFL);
        raise(sig);
    } else {
        atomic_store(&dying_of, sig);
        if (!atomic_load(&in_section))
            clean_up_and_die(sig);
    }
    errno = saved;
}

void eomcli_signals_install(void)
{
    handler_owner = (sig_atomic_t)getpid();
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sigaddset(&sa.sa_mask, SIGINT);
    sigaddset(&sa.sa_mask, SIGTERM);
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
}

void eomcli_on_signal_kill_group(pid_t pgid)
{
    group_to_kill = (sig_atomic_t)(pgid > 0 ? pgid : 0);
}

static void enter_section(void)
{
    atomic_store(&in_section, 1);
    int sig = atomic_load(&dying_of);
    if (sig)
        clean_up_and_die(sig);
}

static void leave_section(void)
{
    atomic_store(&in_section, 0);
    int sig = atomic_load(&dying_of);
    if (sig)
        clean_up_and_die(sig);
}

static int slot_take(const char *tmp)
{
    if (strlen(tmp) >= SLOT_PATH)
        return -1;
    for (int i = 0; i < NSLOTS; i++)
        if (!atomic_load(&slot_used[i])) {
            memcpy(slot_path[i], tmp, strlen(tmp) + 1);
            atomic_store(&slot_used[i], 1);
            return i;
        }
    return -1; /* more files open at once than slots: written, not cleaned up */
}

static void slot_release(int slot)
{
    if (slot >= 0)
        atomic_store(&slot_used[slot], 0);
}

FILE *eomcli_file_open(eomcli_file *f, const char *path)
{
    enter_section();
    int err = eomb_afile_open(&f->af, path);
    f->slot = err ? -1 : slot_take(eomb_afile_tmpname(&f->af));
    leave_section();
    f->buf = NULL;
    if (err) {
        errno = err;
        return NULL;
    }
    /* no buffer of its own (out of memory): the default one, the same bytes */
    f->buf = malloc(EOMCLI_FILE_BUFFER);
    if (f->buf && setvbuf(f->af.fp, f->buf, _IOFBF, EOMCLI_FILE_BUFFER) != 0) {
        free(f->buf);
        f->buf = NULL;
    }
    return f->af.fp;
}

const char *eomcli_file_reserve(eomcli_file *f, const char *path)
{
    enter_section();
    f->af.fp = NULL;
    f->buf = NULL;
    int err = eomb_tmpname_reserve(&f->af.name, path, NULL);
    f->slot = err ? -1 : slot_take(f->af.name.tmp);
    leave_section();
    if (err) {
        errno = err;
        return NULL;
    }
    return f->af.name.tmp;
}

int eomcli_file_commit(eomcli_file *f)
{
    enter_section();
    /* a stream to close first, or a file a library wrote by name */
    int err = f->af.fp ? eomb_afile_commit(&f->af) : eomb_tmpname_commit(&f->af.name);
    slot_release(f->slot);
    f->slot = -1;
    leave_section();
    free(f->buf); /* after the stream is closed */
    f->buf = NULL;
    return err;
}

void eomcli_file_abort(eomcli_file *f)
{
    enter_section();
    eomb_afile_abort(&f->af);
    slot_release(f->slot);
    f->slot = -1;
    leave_section();
    free(f->buf);
    f->buf = NULL;
}

int eomcli_write_file(const char *command, const char *path, eomcli_writer w, const void *ctx)
{
    eomcli_file f;
    FILE *fp = eomcli_file_open(&f, path);
    int err = fp ? 0 : errno;
    if (fp && w(fp, ctx) != 0) {
        eomcli_file_abort(&f);
        return -1; /* w said why */
    }
    if (fp)
        err = eomcli_file_commit(&f);
    if (err) {
        char msg[256];
        eomb_file_strerror(err, msg, sizeof msg);
        fprintf(stderr, "eom %s: cannot write %s: %s\n", command, path, msg);
        return -1;
    }
    return 0;
}

int eomcli_stdout_flush(void)
{
    errno = 0;
    if (fflush(stdout) == 0 && !ferror(stdout))
        return EOMCLI_OK;
    char msg[256];
    eomb_strerror(errno ? errno : EIO, msg, sizeof msg);
    fprintf(stderr, "eom: cannot write to standard output: %s\n", msg);
    return EOMCLI_FAILED;
}
