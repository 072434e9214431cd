/* eom run writes the VRML animations of its first point into the run's
 * vrml/ folder, and none with --noanimate or --quiet.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#define _POSIX_C_SOURCE 200809L

#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "test_util.h"

/* Runs eom run on model with extra arguments into a fresh out folder;
 * returns the number of .wrl files in the run's vrml/ folder (-1: none). */
static int run(const char *tag, const char *model, const char *extra)
{
    char out[1024], cmd[4096];
    snprintf(out, sizeof out, "%s/%s", VRML_OUT, tag);
    snprintf(cmd, sizeof cmd, "rm -rf '%s' && '%s' run '%s/%s' --out '%s' --noreport %s >/dev/null",
             out, EOM_CLI, EOM_TEST_DATA, model, out, extra);
    int rc = system(cmd);
    CHECK_MSG(rc == 0, "%s: status %d", cmd, rc);
    /* out/DATE/TIME/vrml */
    snprintf(cmd, sizeof cmd, "ls -d '%s'/*/*/vrml 2>/dev/null", out);
    FILE *p = popen(cmd, "r");
    char dir[2048] = "";
    if (p) {
        if (!fgets(dir, sizeof dir, p))
            dir[0] = 0;
        pclose(p);
    }
    dir[strcspn(dir, "\n")] = 0;
    if (!dir[0])
        return -1;
    DIR *d = opendir(dir);
    int n = 0;
    struct dirent *e;
    while (d && (e = readdir(d))) {
        size_t l = strlen(e->d_name);
        n += l > 4 && strcmp(e->d_name + l - 4, ".wrl") == 0;
    }
    if (d)
        closedir(d);
    char f[2200];
    snprintf(f, sizeof f, "%s/system.wrl", dir);
    struct stat sb;
    CHECK_MSG(stat(f, &sb) == 0 && sb.st_size > 0, "%s missing", f);
    return n;
}

int main(void)
{
    mkdir(VRML_OUT, 0777);
    CHECK(run("smd", "smd.json", "") == 2);                 /* system and the one pair */
    CHECK(run("bicycle", "bicycle.json", "--set v=5") >= 2);
    CHECK(run("sweep", "bicycle.json", "--sweep v=1:1:3") >= 2); /* the first point only */
    CHECK(run("noanimate", "smd.json", "--noanimate") == -1);
    CHECK(run("quiet", "smd.json", "--quiet") == -1);
    return test_summary("vrml_cli");
}
