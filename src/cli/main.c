/* eom: the command line of libeom.  A dispatcher: each subcommand lives in
 * its own file (cmd_*.c) and gets argv from its own name on.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#define _DEFAULT_SOURCE /* readlink */

#include <errno.h>
#include <limits.h>
#include <locale.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"

#ifdef EOM_HDF5_HELPER
/* eom study and eom linearise --format mat run in the program eom-hdf5
 * (src/cli/CMakeLists.txt says why), which replaces this process: the
 * same pid, arguments, standard streams and exit status, so mpirun and
 * the caller see no difference.  It is looked for at EOM_HDF5_HELPER
 * relative to this program (the installed layout), then beside it (the
 * build tree).  argv: from the command's name on. */
int eomcli_run_in_helper(int argc, char **argv)
{
    char path[PATH_MAX + sizeof EOM_HDF5_HELPER + 1];
    ssize_t n = readlink("/proc/self/exe", path, PATH_MAX);
    if (n > 0 && n < PATH_MAX)
        path[n] = '\0';
    char *slash = n > 0 && n < PATH_MAX ? strrchr(path, '/') : NULL;
    char **args = malloc(((size_t)argc + 2) * sizeof *args);
    int err = !slash ? (n < 0 ? errno : ENAMETOOLONG) : ENOMEM;
    if (slash && args) {
        args[0] = "eom";
        memcpy(args + 1, argv, (size_t)argc * sizeof *args);
        args[argc + 1] = NULL;
        strcpy(slash + 1, EOM_HDF5_HELPER);
        execv(path, args);
        err = errno; /* the installed one's reason, unless it is not there */
        strcpy(slash + 1, "eom-hdf5");
        execv(path, args);
        if (err == ENOENT)
            err = errno;
    }
    char msg[256];
    eomb_strerror(err, msg, sizeof msg);
    fprintf(stderr, "eom %s: cannot run %s: %s\n", argv[0],
            slash ? EOM_HDF5_HELPER " or eom-hdf5 beside eom" : "eom-hdf5", msg);
    free(args);
    return EOMCLI_FAILED;
}

#endif

typedef struct command {
    const char *name;
    int (*run)(int argc, char **argv);
    const char *summary; /* NULL: an alias, not listed */
} command;

static const command commands[] = {
    {"linearise", eomcli_cmd_linearise, "print the linear equations of motion of a model as JSON"},
    {"linearize", eomcli_cmd_linearise, NULL},
    {"run", eomcli_cmd_run, "analyse a model (eigenvalues, modes, responses; sweeps), write the results"},
#define STUDY_SUMMARY "a design study over many points into one HDF5 file (MPI too)"
#if defined(EOM_HELPER_STUDY)
    {"study", eomcli_run_in_helper, STUDY_SUMMARY},
#elif defined(EOM_HAVE_STUDY)
    {"study", eomcli_cmd_study, STUDY_SUMMARY},
#endif
};
#define NCOMMANDS ((int)(sizeof commands / sizeof commands[0]))

static void usage(FILE *fp)
{
    fputs("usage: eom COMMAND [ARGUMENTS]\n"
          "       eom help [COMMAND] | --help | --version\n"
          "\n"
          "commands:\n",
          fp);
    for (int i = 0; i < NCOMMANDS; i++)
        if (commands[i].summary)
            fprintf(fp, "  %-10s %s\n", commands[i].name, commands[i].summary);
    fputs("\nRun 'eom help COMMAND' (or 'eom COMMAND --help') for the arguments of a "
          "command.\n", fp);
}

static const command *find_command(const char *name)
{
    for (int i = 0; i < NCOMMANDS; i++)
        if (strcmp(name, commands[i].name) == 0)
            return &commands[i];
    return NULL;
}

static int unknown_command(const char *name)
{
    fprintf(stderr, "eom: unknown command '%s'\n", name);
    usage(stderr);
    return EOMCLI_USAGE;
}

/* eom help [COMMAND]: the list of commands, or COMMAND --help. */
static int help(int argc, char **argv)
{
    if (argc == 0) {
        usage(stdout);
        return EOMCLI_OK;
    }
    if (argc > 1) {
        fputs("eom help: one command at most\n", stderr);
        usage(stderr);
        return EOMCLI_USAGE;
    }
    const command *c = find_command(argv[0]);
    if (!c)
        return unknown_command(argv[0]);
    char *args[] = {argv[0], "--help", NULL};
    return c->run(2, args);
}

static int dispatch(int argc, char **argv)
{
    if (argc < 2) {
        usage(stderr);
        return EOMCLI_USAGE;
    }
    const char *name = argv[1];
    if (strcmp(name, "--help") == 0 || strcmp(name, "-h") == 0) {
        usage(stdout);
        return EOMCLI_OK;
    }
    if (strcmp(name, "--version") == 0) {
        /* The library actually linked, which may differ from the header. */
        eomcli_print_versions(stdout);
        return EOMCLI_OK;
    }
    if (strcmp(name, "help") == 0)
        return help(argc - 2, argv + 2);
    const command *c = find_command(name);
    return c ? c->run(argc - 1, argv + 1) : unknown_command(name);
}

int main(int argc, char **argv)
{
    /* The user's locale, for the system's messages (strerror); every number
     * eom reads or writes goes through base/text.h and keeps its '.'. */
    setlocale(LC_ALL, "");
    eomcli_signals_install();
    int status = dispatch(argc, argv);
    /* Output that did not reach standard output is a failure, whatever the
     * command thought of it. */
    int flushed = eomcli_stdout_flush();
    return status ? status : flushed;
}
