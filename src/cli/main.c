/* eom: the command line of libeom.  A dispatcher: each subcommand lives in
 * its own file (cmd_*.c) and gets argv from its own name on.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <locale.h>
#include <stdio.h>
#include <string.h>

#include "cli.h"

typedef struct command {
    const char *name;
    int (*run)(int argc, char **argv);
    const char *summary; /* NULL: an alias, not listed */
} command;

static const command commands[] = {
    {"linearise", eomcli_cmd_linearise, "print the linear equations of motion of a model as JSON"},
    {"linearize", eomcli_cmd_linearise, NULL},
    {"run", eomcli_cmd_run, "analyse a model (eigenvalues, modes, responses; sweeps), write the results"},
#ifdef EOM_HAVE_STUDY
    {"study", eomcli_cmd_study, "a design study over many points into one HDF5 file (MPI too)"},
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
