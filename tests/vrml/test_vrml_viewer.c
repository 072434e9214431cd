/* libeom-vrml in real VRML software.
 *   vrml_viewer (no argument): every file written for the test models is
 *     read by tovrmlx3d (view3dscene's converter) with exit status 0 and
 *     nothing at all on stderr;
 *   vrml_viewer screenshot: view3dscene draws system.wrl and one mode file
 *     of each model under xvfb-run; the pictures (kept as PNG beside the
 *     files, for people to look at) must show the system: enough pixels
 *     differ from the scene's background colour.
 * Exit status 77 (skipped) where those programs are missing.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#define _POSIX_C_SOURCE 200809L

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "dir_files.h"
#include "test_util.h"
#include "vrml_models.h"

#define SKIP 77

static int have(const char *program)
{
    char cmd[256];
    snprintf(cmd, sizeof cmd, "command -v %s >/dev/null 2>&1", program);
    return system(cmd) == 0;
}

static long file_size(const char *path)
{
    struct stat sb;
    return stat(path, &sb) == 0 ? (long)sb.st_size : -1;
}

static void parse_file(const char *path)
{
    char cmd[6000], errpath[2400];
    snprintf(errpath, sizeof errpath, "%s.stderr", path);
    snprintf(cmd, sizeof cmd, "tovrmlx3d '%s' >/dev/null 2>'%s'", path, errpath);
    int rc = system(cmd);
    size_t n = 0;
    char *err = test_read_file(errpath, &n);
    CHECK_MSG(rc == 0 && err && n == 0, "tovrmlx3d %s: status %d, stderr: %s", path, rc,
              err ? err : "(none)");
    free(err);
    remove(errpath);
}

/* Pixels of a 24-bit BMP that differ from bg (0..255) by more than 12 in a
 * channel, and (*coloured) those of them that are not grey (the grid and
 * the text are grey; bodies, connectors and points are coloured); -1 if
 * the file is not such a BMP. */
static long count_drawn(const char *bmp, const int bg[3], long *total, long *coloured)
{
    size_t n;
    unsigned char *s = (unsigned char *)test_read_file(bmp, &n);
    if (!s || n < 54 || s[0] != 'B' || s[1] != 'M') {
        free(s);
        return -1;
    }
    long off = s[10] | s[11] << 8 | (long)s[12] << 16;
    long w = s[18] | s[19] << 8 | (long)s[20] << 16;
    long h = s[22] | s[23] << 8 | (long)s[24] << 16;
    int bpp = s[28];
    if ((bpp != 24 && bpp != 32) || w <= 0 || h <= 0) {
        free(s);
        return -1;
    }
    long stride = ((w * (bpp / 8)) + 3) / 4 * 4, count = 0;
    if (off + stride * h > (long)n) {
        free(s);
        return -1;
    }
    for (long y = 0; y < h; y++)
        for (long x = 0; x < w; x++) {
            const unsigned char *p = s + off + y * stride + x * (bpp / 8);
            int b = p[0], g = p[1], r = p[2];
            if (abs(r - bg[0]) > 12 || abs(g - bg[1]) > 12 || abs(b - bg[2]) > 12) {
                int hi = r > g ? (r > b ? r : b) : (g > b ? g : b);
                int lo = r < g ? (r < b ? r : b) : (g < b ? g : b);
                count++;
                *coloured += hi - lo > 40;
            }
        }
    *total = w * h;
    free(s);
    return count;
}

static void screenshot(const char *wrl)
{
    char *text = test_read_text(wrl);
    double c[3] = {-1, -1, -1};
    const char *b = text ? strstr(text, "Background { skyColor [ ") : NULL;
    CHECK_MSG(b && sscanf(b, "Background { skyColor [ %lf %lf %lf", &c[0], &c[1], &c[2]) == 3,
              "%s: no background colour", wrl);
    free(text);
    int bg[3];
    for (int i = 0; i < 3; i++)
        bg[i] = (int)(255 * c[i] + 0.5);

    char base[1100], cmd[4000];
    snprintf(base, sizeof base, "%.*s", (int)(strlen(wrl) - 4), wrl);
    for (int f = 0; f < 2; f++) {
        const char *ext = f ? "bmp" : "png";
        snprintf(cmd, sizeof cmd,
                 "xvfb-run -a -s '-screen 0 640x480x24' view3dscene '%s' --screenshot 0 "
                 "'%s.%s' >'%s.%s.log' 2>&1",
                 wrl, base, ext, base, ext);
        int rc = system(cmd);
        char out[1200];
        snprintf(out, sizeof out, "%s.%s", base, ext);
        CHECK_MSG(rc == 0 && file_size(out) > 0, "view3dscene %s: status %d (see %s.%s.log)", wrl,
                  rc, base, ext);
    }
    char bmp[1200];
    snprintf(bmp, sizeof bmp, "%s.bmp", base);
    long total = 0, coloured = 0, drawn = count_drawn(bmp, bg, &total, &coloured);
    CHECK_MSG(drawn >= 0, "%s: not a 24-bit BMP", bmp);
    /* The system, not a blank background nor the grid alone: at least 1 %
     * of the picture drawn, and 0.5 % in colour. */
    CHECK_MSG(drawn > 0 && drawn >= total / 100 && coloured >= total / 200,
              "%s: only %ld of %ld pixels drawn, %ld in colour", bmp, drawn, total, coloured);
    printf("%s.png: %ld of %ld pixels differ from the background, %ld in colour\n", base, drawn,
           total, coloured);
    remove(bmp);
}

int main(int argc, char **argv)
{
    int shots = argc > 1 && strcmp(argv[1], "screenshot") == 0;
    const char *need[3] = {"tovrmlx3d", "view3dscene", "xvfb-run"};
    for (int i = 0; i < (shots ? 3 : 1); i++)
        if (!have(need[i])) {
            printf("vrml_viewer: %s not found (Debian: view3dscene, xvfb); skipped\n", need[i]);
            return SKIP;
        }
    /* Separate folders: the two tests may run at the same time. */
    char outdir[1024];
    mkdir(VRML_OUT, 0777);
    snprintf(outdir, sizeof outdir, "%s/%s", VRML_OUT, shots ? "screenshot" : "parse");
    mkdir(outdir, 0777);
    for (int i = 0; i < VM_COUNT; i++) {
        vm_model m;
        int st = vm_get(&m, i);
        CHECK_MSG(st == 0, "model %d did not load", i);
        if (st)
            continue;
        char dir[1100], path[2200];
        snprintf(dir, sizeof dir, "%s/%s", outdir, m.tag);
        int written = 0;
        CHECK_STATUS(eom_vrml_write_all(m.sys, m.res, m.an, dir, NULL, &written, NULL, 0), EOM_OK);
        char *files[512]; /* a model's views and modes (at most 512: more fail the count) */
        int nf = test_dir_files(dir, ".wrl", files, 512);
        CHECK_MSG(nf == written, "%s: %d files listed, %d written", dir, nf, written);
        if (!shots) {
            for (int f = 0; f < nf; f++) {
                snprintf(path, sizeof path, "%s/%s", dir, files[f]);
                parse_file(path);
            }
            printf("%s: %d files read by tovrmlx3d\n", m.tag, nf);
        } else {
            /* The system, and the first oscillatory mode (else the first). */
            snprintf(path, sizeof path, "%s/system.wrl", dir);
            screenshot(path);
            int pick = -1;
            const double *ev = eom_analysis_eigenvalues(m.an);
            for (int k = 0; k < eom_analysis_eigen_count(m.an) && pick < 0; k++)
                if (eom_vrml_mode_is_drawn(m.an, k) && ev[2 * k + 1] > 0)
                    pick = k;
            for (int k = 0; k < eom_analysis_eigen_count(m.an) && pick < 0; k++)
                if (eom_vrml_mode_is_drawn(m.an, k))
                    pick = k;
            if (pick >= 0) {
                snprintf(path, sizeof path, "%s/mode_%02d.wrl", dir, pick + 1);
                screenshot(path);
            }
        }
        test_dir_files_free(files, nf);
        vm_free(&m);
    }
    return test_summary(shots ? "vrml_screenshot" : "vrml_viewer");
}
