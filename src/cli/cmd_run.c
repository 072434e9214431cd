/* eom run: placeholder until the analysis front end replaces this file.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <stdio.h>

#include "cli.h"

int eomcli_cmd_run(int argc, char **argv)
{
    (void)argc;
    (void)argv;
    fputs("eom run: not implemented yet\n", stderr);
    return EOMCLI_USAGE;
}
