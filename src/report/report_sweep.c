/* libeom-report: the report of a sweep.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#define _POSIX_C_SOURCE 200809L

#include "report_internal.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- sweeps --------------------------------------------------------------- */

/* Robust plotting limits: the 2nd to 98th percentile of the finite values,
 * widened; returns 0 when there are none. */
/* At most this many points of a sweep in its plots of eigenvalues, gains
 * and Hankel singular values (every k-th, and the last): 1001 points of
 * marks would take pdflatex minutes and megabytes. */
#define PLOT_POINTS 201

/* The point plotted after point i of n (i = -1: the first): every k-th,
 * and the last, so that at most PLOT_POINTS are. */
static int next_plotted(int i, int n)
{
    int every = (n + PLOT_POINTS - 1) / PLOT_POINTS;
    if (i < 0)
        return 0;
    int next = (i / every + 1) * every;
    return next < n - 1 ? next : (i < n - 1 ? n - 1 : n);
}

/* The marks of the eigenvalue plots: coloured by branch (report_branches.c),
 * eight colours in turn. */
#define BRANCHES "eombranches, point meta={mod(\\thisrow{branch}-1,8)}"

/* A fresh table b with its header "p x1 x2 ... xn" (x the column letter). */
static void column_header(texbuf *b, char x, int n)
{
    tb_init(b);
    tb_puts(b, "p");
    for (int k = 0; k < n; k++)
        tb_printf(b, " %c%d", x, k + 1);
    tb_putc(b, '\n');
}

static int robust_limits(const double *v, int n, double *lo, double *hi)
{
    double *s = malloc((size_t)(n > 0 ? n : 1) * sizeof *s);
    int m = 0;
    if (!s)
        return 0;
    for (int i = 0; i < n; i++)
        if (isfinite(v[i]))
            s[m++] = v[i];
    if (m == 0) {
        free(s);
        return 0;
    }
    for (int i = 1; i < m; i++) { /* insertion sort: sweeps are short */
        double x = s[i];
        int k = i - 1;
        while (k >= 0 && s[k] > x) {
            s[k + 1] = s[k];
            k--;
        }
        s[k + 1] = x;
    }
    double a = s[(int)(0.02 * (m - 1))], b = s[(int)ceil(0.98 * (m - 1))];
    double mn = s[0], mx = s[m - 1];
    free(s);
    double w = b - a;
    if (!(w > 0.0))
        w = fabs(a) > 0.0 ? fabs(a) : 1.0;
    *lo = fmax(mn, a - 0.5 * w);
    *hi = fmin(mx, b + 0.5 * w);
    if (!(*hi > *lo)) {
        *lo -= 0.5 * w;
        *hi += 0.5 * w;
    }
    return 1;
}

static void param_label(rep *r)
{
    ESC(r->o.parameter ? r->o.parameter : "parameter");
    if (r->o.parameter_units && r->o.parameter_units[0]) {
        T(" (");
        ESC(r->o.parameter_units);
        T(")");
    }
}

static void sweep_axis(rep *r, const char *ylabel, const char *extra)
{
    T("\\begin{axis}[eom, eomsweep, xlabel={");
    param_label(r);
    T("}, ylabel={");
    T(ylabel);
    T("}");
    if (extra)
        T(extra);
    T("]\n");
}

static void boundary_lines(rep *r, const eom_sweep *sw)
{
    for (int b = 0; b < eom_sweep_boundary_count(sw); b++) {
        T("\\draw[eomred, dashed, thin] ({axis cs:");
        tb_datum(&r->tex, eom_sweep_boundary(sw, b)->value);
        T(",0}|-{rel axis cs:0,0}) -- ({axis cs:");
        tb_datum(&r->tex, eom_sweep_boundary(sw, b)->value);
        T(",0}|-{rel axis cs:0,1});\n");
    }
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* The number of roots of point i with a positive real part (structural
 * zeros left out). */
static int unstable_roots(const eom_sweep *sw, int i)
{
    int u;
    eom_analysis_root_counts(eom_sweep_analysis(sw, i), &u, NULL, NULL);
    return u;
}

/* One window "lo < p < hi" of the sentence; an end of the sweep is
 * included (<=), a boundary is not. */
static void window_text(rep *r, double lo, int lo_end, double hi, int hi_end)
{
    NUM(lo);
    T(lo_end ? " $\\le$ " : " $<$ ");
    ESC(r->o.parameter ? r->o.parameter : "the parameter");
    T(hi_end ? " $\\le$ " : " $<$ ");
    NUM(hi);
    if (r->o.parameter_units && r->o.parameter_units[0]) {
        T("~");
        ESC(r->o.parameter_units);
    }
}

/* The stable windows in words ("stable for 4.29238 < v < 6.02426 m/s"):
 * the count of unstable roots at the lowest value, changed by each
 * boundary's direction (two roots for a pair) in the order of the values. */
static void stable_windows(rep *r, const eom_sweep *sw)
{
    int n = eom_sweep_count(sw), nb = eom_sweep_boundary_count(sw), lowest = 0;
    for (int i = 1; i < n; i++)
        if (eom_sweep_value(sw, i) < eom_sweep_value(sw, lowest))
            lowest = i;
    double lo = eom_sweep_value(sw, lowest), hi = lo;
    for (int i = 0; i < n; i++)
        hi = fmax(hi, eom_sweep_value(sw, i));
    int u = unstable_roots(sw, lowest), windows = 0, lo_end = 1;
    double start = lo, prev = -INFINITY;
    T("The system is ");
    for (int b = 0; b <= nb; b++) {
        /* the next boundary above prev (the list need not be sorted) */
        const eom_boundary *next = NULL;
        for (int q = 0; q < nb; q++) {
            const eom_boundary *c = eom_sweep_boundary(sw, q);
            if (c->value > prev && (!next || c->value < next->value))
                next = c;
        }
        double end = next ? next->value : hi;
        if (u == 0 && end > start) {
            T(windows++ ? " and for " : "stable for ");
            window_text(r, start, lo_end, end, !next);
        }
        if (!next)
            break;
        /* a pair crosses with both its roots */
        u += (next->direction > 0 ? 1 : -1) * (next->kind == EOM_BOUNDARY_COMPLEX ? 2 : 1);
        start = prev = next->value;
        lo_end = 0;
    }
    if (!windows)
        T("unstable over the whole range");
    T(".\n\n");
}

/* The real parts again, zoomed on the band around zero where the
 * stability is decided: ymin/ymax at twice the median |Re| of the plotted
 * roots (fast decaying roots, a castering -25, would squash it). */
static void zoomed_real_parts(rep *r, const eom_sweep *sw)
{
    size_t cnt = 0, cap = 0;
    double *a = NULL;
    for (int i = 0; i < eom_sweep_count(sw); i++) {
        const eom_analysis *an = eom_sweep_analysis(sw, i);
        const double *e = eom_analysis_eigenvalues(an);
        for (int k = eom_analysis_structural_zeros(an); k < eom_analysis_eigen_count(an); k++) {
            if (cnt == cap) {
                double *g = realloc(a, (cap = 2 * cap + 16) * sizeof *a);
                if (!g) {
                    free(a);
                    return; /* the zoom is a convenience: left out */
                }
                a = g;
            }
            a[cnt++] = fabs(e[2 * k]);
        }
    }
    qsort(a, cnt, sizeof *a, cmp_double);
    double band = cnt ? 2.0 * a[cnt / 2] : 0.0;
    free(a);
    if (!(band > 0) || !isfinite(band))
        return;
    T("\\begin{figure}[htbp]\n\\centering\n\\begin{tikzpicture}\n");
    texbuf x;
    tb_init(&x);
    tb_puts(&x, ", ymin=");
    tb_datum(&x, -band);
    tb_puts(&x, ", ymax=");
    tb_datum(&x, band);
    tb_puts(&x, ", restrict y to domain=");
    tb_datum(&x, -4 * band);
    tb_puts(&x, ":");
    tb_datum(&x, 4 * band);
    sweep_axis(r, "Real part (1/s)", x.p && !x.oom ? x.p : NULL);
    tb_free(&x);
    T("\\addplot[" BRANCHES "] table[x=p, y=re] {report_sweep_eigenvalues.dat};\n"
      "\\draw[black!60] ({rel axis cs:0,0}|-{axis cs:0,0}) -- ({rel axis cs:1,0}|-{axis cs:0,0});\n");
    boundary_lines(r, sw);
    T("\\end{axis}\n\\end{tikzpicture}\n\\caption{Real parts near zero, where the "
      "stability is decided}\n\\end{figure}\n\n");
}

/* The steady-state gain of every pair against the parameter. */
static void sweep_gains(rep *r, const eom_sweep *sw)
{
    int n = eom_sweep_count(sw);
    const eom_analysis *a0 = eom_sweep_analysis(sw, 0);
    int gr = 0, gc = 0;
    eom_analysis_gain(a0, &gr, &gc);
    const eom_result *res0 = eom_sweep_result(sw, 0);
    if (!(r->o.sections & EOM_REPORT_GAINS) || gr <= 0 || gc <= 0)
        return;
    size_t pm = (size_t)gr * gc;
    double *col = malloc((size_t)n * sizeof *col);
    if (!col) {
        rep_fail(r, EOM_ERR_NOMEM, "out of memory%s%s", NULL, NULL);
        return;
    }
    texbuf g;
    column_header(&g, 'g', (int)pm);
    for (int i = 0, next; i < n; i = next) {
        next = next_plotted(i, n);
        int rr = 0, cc = 0;
        const double *gi = eom_analysis_gain(eom_sweep_analysis(sw, i), &rr, &cc);
        tb_datum(&g, eom_sweep_value(sw, i));
        for (size_t q = 0; q < pm; q++) {
            tb_putc(&g, ' ');
            tb_datum(&g, gi && (size_t)rr * cc == pm ? gi[q] : NAN);
        }
        tb_putc(&g, '\n');
        /* a real root crossing zero is a pole of the gain: no line across it */
        for (int b = 0; next < n && b < eom_sweep_boundary_count(sw); b++) {
            const eom_boundary *bd = eom_sweep_boundary(sw, b);
            double a = eom_sweep_value(sw, i), c = eom_sweep_value(sw, next);
            if (bd->kind == EOM_BOUNDARY_REAL && bd->value > fmin(a, c) && bd->value < fmax(a, c)) {
                tb_puts(&g, "nan");
                for (size_t q = 0; q < pm; q++)
                    tb_puts(&g, " nan");
                tb_putc(&g, '\n');
                break;
            }
        }
    }
    rep_write_file(r, "report_sweep_gains.dat", &g);
    tb_free(&g);
    T("\\subsection{Steady-state gains}\n\n"
      "The steady-state gain of every output for every input against the parameter. "
      "Points where the gain is infinite (a root at the origin) are left out; the "
      "vertical range is chosen to show the typical values.\n\n");
    for (size_t q = 0; q < pm; q++) {
        int i = (int)(q % gr), j = (int)(q / gr);
        for (int p = 0; p < n; p++) {
            int rr = 0, cc = 0;
            const double *gi = eom_analysis_gain(eom_sweep_analysis(sw, p), &rr, &cc);
            col[p] = gi && (size_t)rr * cc == pm ? gi[q] : NAN;
        }
        double lo, hi;
        if (!robust_limits(col, n, &lo, &hi))
            continue;
        T("\\begin{figure}[htbp]\n\\centering\n\\begin{tikzpicture}\n");
        T("\\begin{axis}[eom, eomsweep, xlabel={");
        param_label(r);
        T("}, ylabel={Gain");
        if (res0 && (eom_result_output_units(res0, i)[0] || eom_result_input_units(res0, j)[0])) {
            T(" (");
            rep_ratio_units(r, eom_result_output_units(res0, i), eom_result_input_units(res0, j));
            T(")");
        }
        T("}, ymin=");
        tb_datum(&r->tex, lo);
        T(", ymax=");
        tb_datum(&r->tex, hi);
        T(", restrict y to domain=");
        tb_datum(&r->tex, lo - 10.0 * (hi - lo));
        T(":");
        tb_datum(&r->tex, hi + 10.0 * (hi - lo));
        T(", y tick label style={/pgf/number format/.cd, fixed, precision=3}]\n");
        tb_printf(&r->tex, "\\addplot[eomline, mark=*, mark size=1pt] table[x=p, y=g%zu] "
                  "{report_sweep_gains.dat};\n", q + 1);
        boundary_lines(r, sw);
        T("\\end{axis}\n\\end{tikzpicture}\n\\caption{Steady-state gain");
        if (res0) {
            T(" of ");
            ESC(eom_result_output_name(res0, i));
            T(" for ");
            ESC(eom_result_input_name(res0, j));
        }
        T("}\n\\end{figure}\n\n");
    }
    free(col);
}


/* The gain maps are one picture (report_sweep_maps.png, the maps stacked
 * top to bottom): MAP_FREQS rows log-spaced over the band every point's
 * grid covers, one column per point up to MAP_POINTS (the point nearest
 * the column's centre).  pgfplots places the picture; drawn as cells it
 * took seconds per map. */
#define MAP_FREQS 96
#define MAP_POINTS 201

/* The range of frequencies that every point's grid covers; 0 when none. */
static int common_band(const eom_sweep *sw, double *lo, double *hi)
{
    *lo = 0.0;
    *hi = INFINITY;
    for (int i = 0; i < eom_sweep_count(sw); i++) {
        const eom_analysis *an = eom_sweep_analysis(sw, i);
        int nf = eom_analysis_freq_count(an);
        const double *f = eom_analysis_frequencies(an);
        if (nf < 2 || !f || !eom_analysis_freq_response(an))
            return 0;
        *lo = fmax(*lo, f[0]);
        *hi = fmin(*hi, f[nf - 1]);
    }
    return *lo > 0.0 && *hi > *lo && isfinite(*hi);
}

/* Frequency of row k of the maps (row 0 at the top: the highest). */
static double map_freq(double lo, double hi, int k)
{
    return hi * pow(lo / hi, (double)k / (MAP_FREQS - 1));
}

/* The point of column c of w columns over the sweep's range. */
static int map_point(const eom_sweep *sw, int c, int w)
{
    int n = eom_sweep_count(sw), best = 0;
    double v0 = eom_sweep_value(sw, 0), v1 = eom_sweep_value(sw, n - 1);
    double x = v0 + (c + 0.5) * (v1 - v0) / w;
    for (int i = 1; i < n; i++)
        if (fabs(eom_sweep_value(sw, i) - x) < fabs(eom_sweep_value(sw, best) - x))
            best = i;
    return best;
}

/* The maps' palette: MAP_COLOURS steps of the colour scale "eommap" of the
 * preamble (its control points, equally spaced, linear between them). */
#define MAP_COLOURS 256

static void map_palette(unsigned char *pal)
{
    static const unsigned char cp[5][3] = {
        {68, 1, 84}, {59, 82, 139}, {33, 145, 140}, {94, 201, 98}, {253, 231, 37}};
    for (int i = 0; i < MAP_COLOURS; i++) {
        double t = 4.0 * i / (MAP_COLOURS - 1);
        int k = t >= 4.0 ? 3 : (int)t;
        double u = t - k;
        for (int c = 0; c < 3; c++)
            pal[3 * i + c] = (unsigned char)lround(cp[k][c] + u * (cp[k + 1][c] - cp[k][c]));
    }
}

/* The palette index of t in [0, 1] (NaN: the bottom). */
static unsigned char map_index(double t)
{
    t = isnan(t) ? 0.0 : fmin(1.0, fmax(0.0, t));
    return (unsigned char)lround(t * (MAP_COLOURS - 1));
}

/* |G| in dB of pair q of an at frequency x, linear in log f between the
 * grid's frequencies; -inf where G = 0. */
static double gain_db_at(const eom_analysis *an, size_t q, size_t pm, double x)
{
    int nf = eom_analysis_freq_count(an), k = 0;
    const double *f = eom_analysis_frequencies(an), *G = eom_analysis_freq_response(an);
    while (k + 2 < nf && f[k + 1] < x)
        k++;
    double db[2];
    for (int c = 0; c < 2; c++) {
        size_t at = 2 * (q + pm * (size_t)(k + c));
        double m = hypot(G[at], G[at + 1]);
        db[c] = m > 0.0 ? 20.0 * log10(m) : -INFINITY;
    }
    double t = (log(x) - log(f[k])) / (log(f[k + 1]) - log(f[k]));
    t = fmin(1.0, fmax(0.0, t));
    return isfinite(db[0]) && isfinite(db[1]) ? db[0] + t * (db[1] - db[0]) : db[t >= 0.5];
}

/* |G| in dB of every pair over the map's cells: all[q * cells + k * w + c]
 * for row k, column c.  NULL when out of memory. */
static double *map_values(const eom_sweep *sw, size_t pm, int w, double flo, double fhi)
{
    size_t cells = (size_t)w * MAP_FREQS;
    double *all = malloc(cells * pm * sizeof *all);
    for (int c = 0; all && c < w; c++) {
        const eom_analysis *an = eom_sweep_analysis(sw, map_point(sw, c, w));
        for (int k = 0; k < MAP_FREQS; k++)
            for (size_t q = 0; q < pm; q++)
                all[q * cells + (size_t)k * w + c] = gain_db_at(an, q, pm, map_freq(flo, fhi, k));
    }
    return all;
}

/* The figure of map q (of pm, stacked in the picture). */
static void map_figure(rep *r, const eom_sweep *sw, size_t q, size_t pm, double flo, double fhi,
                       const double *lim)
{
    const eom_result *res0 = eom_sweep_result(sw, 0);
    int no = eom_result_dimension(res0, EOM_DIM_OUTPUTS);
    int n = eom_sweep_count(sw);
    T("\\begin{figure}[htbp]\n\\centering\n\\begin{tikzpicture}\n"
      "\\begin{axis}[eom, eomsweep, ymode=log, height=0.45\\linewidth, enlargelimits=false, "
      "axis on top, xlabel={");
    param_label(r);
    T("}, ylabel={Frequency (Hz)},\n  colorbar, colormap name=eommap, point meta min=");
    tb_datum(&r->tex, lim[0]);
    T(", point meta max=");
    tb_datum(&r->tex, lim[1]);
    T(", colorbar style={ylabel={$|G|$ (dB)}}]\n\\addplot graphics[xmin=");
    tb_datum(&r->tex, eom_sweep_value(sw, 0));
    T(", xmax=");
    tb_datum(&r->tex, eom_sweep_value(sw, n - 1));
    T(", ymin=");
    tb_datum(&r->tex, flo);
    T(", ymax=");
    tb_datum(&r->tex, fhi);
    /* this map's strip of the picture (1 pixel = 1 bp) */
    tb_printf(&r->tex, ", includegraphics={trim=0 %zu %d %zu, clip}] {report_sweep_maps.png};\n",
              (pm - 1 - q) * MAP_FREQS, 0, q * MAP_FREQS);
    T("\\end{axis}\n\\end{tikzpicture}\n\\caption{Gain map of ");
    ESC(eom_result_output_name(res0, (int)(q % no)));
    T(" for ");
    ESC(eom_result_input_name(res0, (int)(q / no)));
    T("}\n\\end{figure}\n\n");
}

/* Gain maps: |G| in dB over the parameter and the frequency, one per
 * input/output pair, the colour scale from the 2nd to the 98th
 * percentile of its values (beyond: the ends; G = 0 is -inf dB). */
static void sweep_freq_maps(rep *r, const eom_sweep *sw)
{
    const eom_result *res0 = eom_sweep_result(sw, 0);
    int ni = res0 ? eom_result_dimension(res0, EOM_DIM_INPUTS) : 0;
    int no = res0 ? eom_result_dimension(res0, EOM_DIM_OUTPUTS) : 0;
    size_t pm = (size_t)ni * no;
    double flo, fhi;
    if (!pm || !common_band(sw, &flo, &fhi))
        return;
    int n = eom_sweep_count(sw), w = n < MAP_POINTS ? n : MAP_POINTS;
    size_t cells = (size_t)w * MAP_FREQS;
    double *all = map_values(sw, pm, w, flo, fhi);
    double *lim = malloc(2 * pm * sizeof *lim);
    unsigned char *pixels = malloc(cells * pm), pal[3 * MAP_COLOURS];
    if (!all || !lim || !pixels) {
        free(all);
        free(lim);
        free(pixels);
        rep_fail(r, EOM_ERR_NOMEM, "out of memory%s%s", NULL, NULL);
        return;
    }
    int maps = 0;
    for (size_t q = 0; q < pm; q++) {
        if (!robust_limits(all + q * cells, (int)cells, &lim[2 * q], &lim[2 * q + 1]))
            lim[2 * q] = lim[2 * q + 1] = NAN;
        maps += !isnan(lim[2 * q]);
        for (size_t c = 0; c < cells; c++) {
            double x = all[q * cells + c];
            pixels[q * cells + c] = map_index(isnan(lim[2 * q]) ? NAN : (x - lim[2 * q]) /
                                                                   (lim[2 * q + 1] - lim[2 * q]));
        }
    }
    free(all);
    if (maps) {
        map_palette(pal);
        rep_write_png(r, "report_sweep_maps.png", w, (int)(MAP_FREQS * pm), pixels, pal,
                      MAP_COLOURS);
    }
    free(pixels);
    if (maps) {
        T("\\subsection{Frequency response across the sweep}\n\n"
          "The magnitude $|G|$ in dB of every output for every input over the parameter and "
          "the frequency (the band that the frequency grids of all points cover), one map "
          "per pair; the colour scale runs from the 2nd to the 98th percentile of the map.\n\n");
        for (size_t q = 0; q < pm; q++)
            if (!isnan(lim[2 * q]))
                map_figure(r, sw, q, pm, flo, fhi, lim + 2 * q);
    }
    free(lim);
}

/* Hankel singular values against the parameter: the largest HSV_SHOWN of
 * every point (report_sweep_hsv.dat: p h1 h2 ...; nan where a point has
 * fewer, or none computed). */
#define HSV_SHOWN 8

static void sweep_hsv(rep *r, const eom_sweep *sw)
{
    int n = eom_sweep_count(sw), most = 0;
    for (int i = 0; i < n; i++) {
        const eom_analysis *an = eom_sweep_analysis(sw, i);
        if (eom_analysis_status(an, EOM_ANALYSE_HSV) == EOM_OK && eom_analysis_hsv(an)) {
            int h = eom_analysis_hsv_count(an);
            most = h > most ? h : most;
        }
    }
    most = most < HSV_SHOWN ? most : HSV_SHOWN;
    if (most == 0)
        return;
    texbuf d;
    column_header(&d, 'h', most);
    for (int i = 0; i < n; i = next_plotted(i, n)) {
        const eom_analysis *an = eom_sweep_analysis(sw, i);
        int ok = eom_analysis_status(an, EOM_ANALYSE_HSV) == EOM_OK && eom_analysis_hsv(an);
        int h = ok ? eom_analysis_hsv_count(an) : 0;
        tb_datum(&d, eom_sweep_value(sw, i));
        for (int k = 0; k < most; k++) {
            tb_putc(&d, ' ');
            tb_datum(&d, k < h && eom_analysis_hsv(an)[k] > 0.0 ? eom_analysis_hsv(an)[k] : NAN);
        }
        tb_putc(&d, '\n');
    }
    rep_write_file(r, "report_sweep_hsv.dat", &d);
    tb_free(&d);
    T("\\subsection{Hankel singular values across the sweep}\n\n");
    tb_printf(&r->tex, "The %d largest Hankel singular values of the stable part of the "
              "minimal realisation at every point (a point whose stable part could not be "
              "separated has none).\n\n", most);
    T("\\begin{figure}[htbp]\n\\centering\n\\begin{tikzpicture}\n");
    sweep_axis(r, "Hankel singular value", ", ymode=log, cycle list name=eomcurves, "
               "legend columns=8, legend style={at={(0.5,1.03)}, anchor=south, draw=none}");
    for (int k = 0; k < most; k++)
        tb_printf(&r->tex, "\\addplot+[mark=none] table[x=p, y=h%d] "
                  "{report_sweep_hsv.dat};\n\\addlegendentry{$\\sigma_{%d}$}\n", k + 1, k + 1);
    boundary_lines(r, sw);
    T("\\end{axis}\n\\end{tikzpicture}\n\\caption{Hankel singular values against the "
      "parameter}\n\\end{figure}\n\n");
}

static void sweep_section(rep *r, const eom_sweep *sw)
{
    int n = eom_sweep_count(sw);
    double v0 = eom_sweep_value(sw, 0), v1 = eom_sweep_value(sw, n - 1);
    T("\\section{Parameter sweep}\n\n");
    tb_printf(&r->tex, "The model was linearised and analysed at %d values of ", n);
    ESC(r->o.parameter ? r->o.parameter : "the parameter");
    T(", from ");
    NUM(v0);
    T(" to ");
    NUM(v1);
    if (r->o.parameter_units && r->o.parameter_units[0]) {
        T("~");
        ESC(r->o.parameter_units);
    }
    T(". Structural zero eigenvalues (free rigid-body motions) are left out of the "
      "plots.");
    if (r->o.animated && r->o.animated[0]) {
        T(" The VRML animations (vrml/mode\\_NN.wrl) show the point ");
        ESC(r->o.animated);
        T(".");
    }
    T("\n\n");

    /* the data: one row per eigenvalue per point, with its branch */
    int nbranch = 0, *branch = rep_track_branches(sw, &nbranch);
    if (!branch) {
        rep_fail(r, EOM_ERR_NOMEM, "out of memory%s%s", NULL, NULL);
        return;
    }
    texbuf d;
    tb_init(&d);
    tb_puts(&d, "p re im fn zeta branch\n");
    int rows = 0;
    for (int i = 0, off = 0; i < n; off += eom_analysis_eigen_count(eom_sweep_analysis(sw, i)), i++) {
        if (next_plotted(i - 1, n) != i)
            continue; /* a dense sweep: every k-th point plotted, the tracking saw all */
        const eom_analysis *an = eom_sweep_analysis(sw, i);
        int ne = eom_analysis_eigen_count(an), nz = eom_analysis_structural_zeros(an);
        const double *e = eom_analysis_eigenvalues(an);
        const double *fn = eom_analysis_eigen_property(an, EOM_NATURAL_FREQUENCY_HZ);
        const double *zeta = eom_analysis_eigen_property(an, EOM_DAMPING_RATIO);
        /* the structural zeros are exact zeros, first in the order */
        for (int k = nz < ne ? nz : ne; k < ne; k++) {
            tb_datum(&d, eom_sweep_value(sw, i));
            tb_putc(&d, ' ');
            tb_datum(&d, e[2 * k]);
            tb_putc(&d, ' ');
            tb_datum(&d, e[2 * k + 1]);
            tb_putc(&d, ' ');
            /* a real root has no frequency: nan leaves it off those plots */
            tb_datum(&d, e[2 * k + 1] != 0.0 ? fn[k] : NAN);
            tb_putc(&d, ' ');
            tb_datum(&d, e[2 * k + 1] != 0.0 ? zeta[k] : NAN);
            tb_printf(&d, " %d\n", branch[off + k] + 1);
            rows++;
        }
    }
    free(branch);
    if (rows)
        rep_write_file(r, "report_sweep_eigenvalues.dat", &d);
    tb_free(&d);

    /* stability boundaries */
    int nb = eom_sweep_boundary_count(sw);
    T("\\subsection{Stability boundaries}\n\n");
    if (nb == 0) {
        T("No eigenvalue crosses the imaginary axis in this range: no stability "
          "boundaries.\n\n");
    } else {
        tb_printf(&r->tex, "%d eigenvalue%s cross%s the imaginary axis in this range. "
                  "Each crossing was refined to the parameter tolerance.\n\n",
                  nb, nb == 1 ? "" : "s", nb == 1 ? "es" : "");
        texbuf h;
        tb_init(&h);
        tb_puts(&h, "\\# & ");
        tb_escape(&h, r->o.parameter ? r->o.parameter : "Value");
        if (r->o.parameter_units && r->o.parameter_units[0]) {
            tb_puts(&h, " (");
            tb_escape(&h, r->o.parameter_units);
            tb_puts(&h, ")");
        }
        tb_puts(&h, " & Kind & Direction & Eigenvalue there");
        rep_table_begin(r, "@{}r r l l l@{}", "Stability boundaries", h.p && !h.oom ? h.p : "");
        tb_free(&h);
        for (int b = 0; b < nb; b++) {
            const eom_boundary *bd = eom_sweep_boundary(sw, b);
            tb_printf(&r->tex, "%d & ", b + 1);
            NUM(bd->value);
            T(bd->kind == EOM_BOUNDARY_COMPLEX ? " & complex pair (oscillatory)" :
                                                 " & real root (divergent)");
            T(bd->direction > 0 ? " & becomes unstable" : " & becomes stable");
            T(" & ");
            double ev[2] = {bd->re, bd->im};
            double re0 = fabs(ev[0]) < 1e-9 * (1.0 + fabs(ev[1])) ? 0.0 : ev[0];
            ev[0] = re0;
            T("$\\lambda = $ ");
            rep_eigen_number(r, ev, 0);
            T("\\\\\n");
        }
        rep_table_end(r);
    }
    stable_windows(r, sw);
    if (!rows) {
        T("No eigenvalues to plot.\n\n");
        return;
    }

    T("\\pgfplotsset{eomsweep/.style={xmin=");
    tb_datum(&r->tex, fmin(v0, v1));
    T(", xmax=");
    tb_datum(&r->tex, fmax(v0, v1) > fmin(v0, v1) ? fmax(v0, v1) : fmin(v0, v1) + 1.0);
    T("}}\n");
    T("\\subsection{Eigenvalues}\n\n"
      "The real parts (growth rates) and imaginary parts (angular frequencies) of the "
      "eigenvalues against the parameter. Dashed lines mark the stability "
      "boundaries.\n\n");
    T("\\begin{figure}[htbp]\n\\centering\n\\begin{tikzpicture}\n");
    sweep_axis(r, "Real part (1/s)", NULL);
    T("\\addplot[" BRANCHES "] table[x=p, y=re] {report_sweep_eigenvalues.dat};\n"
      "\\draw[black!60] ({rel axis cs:0,0}|-{axis cs:0,0}) -- ({rel axis cs:1,0}|-{axis cs:0,0});\n");
    boundary_lines(r, sw);
    T("\\end{axis}\n\\end{tikzpicture}\n\\caption{Real parts of the eigenvalues}\n"
      "\\end{figure}\n\n");
    zoomed_real_parts(r, sw);
    T("\\begin{figure}[htbp]\n\\centering\n\\begin{tikzpicture}\n");
    sweep_axis(r, "Imaginary part (rad/s)", NULL);
    T("\\addplot[" BRANCHES "] table[x=p, y=im] {report_sweep_eigenvalues.dat};\n");
    boundary_lines(r, sw);
    T("\\end{axis}\n\\end{tikzpicture}\n\\caption{Imaginary parts of the eigenvalues}\n"
      "\\end{figure}\n\n\\clearpage\n");
    T("\\begin{figure}[htbp]\n\\centering\n\\begin{tikzpicture}\n");
    sweep_axis(r, "Natural frequency (Hz)", NULL);
    T("\\addplot[" BRANCHES "] table[x=p, y=fn] {report_sweep_eigenvalues.dat};\n");
    boundary_lines(r, sw);
    T("\\end{axis}\n\\end{tikzpicture}\n\\caption{Natural frequencies of the oscillatory roots}\n\\end{figure}\n\n");
    T("\\begin{figure}[htbp]\n\\centering\n\\begin{tikzpicture}\n");
    sweep_axis(r, "Damping ratio", ", ymin=-1.05, ymax=1.05");
    T("\\addplot[" BRANCHES "] table[x=p, y=zeta] {report_sweep_eigenvalues.dat};\n");
    boundary_lines(r, sw);
    T("\\end{axis}\n\\end{tikzpicture}\n\\caption{Damping ratios of the oscillatory "
      "roots}\n\\end{figure}\n\n\\clearpage\n");
    T("\\subsection{Root locus}\n\n"
      "The eigenvalues in the complex plane, coloured by the parameter value.\n\n"
      "\\begin{figure}[htbp]\n\\centering\n\\begin{tikzpicture}\n"
      "\\begin{axis}[eom, width=0.82\\linewidth, height=0.7\\linewidth, xlabel={Real part (1/s)}, "
      "ylabel={Imaginary part (rad/s)},\n  colorbar, colormap/viridis, "
      "colorbar style={ylabel={");
    param_label(r);
    T("}, ylabel style={font=\\small}}]\n"
      "\\addplot[scatter, only marks, mark=*, mark size=1.2pt, point meta=\\thisrow{p}]"
      " table[x=re, y=im] {report_sweep_eigenvalues.dat};\n"
      "\\draw[black!60] ({axis cs:0,0}|-{rel axis cs:0,0}) -- ({axis cs:0,0}|-{rel axis cs:0,1});\n"
      "\\end{axis}\n\\end{tikzpicture}\n\\caption{Root locus}\n\\end{figure}\n\n");

    sweep_gains(r, sw);
    if (r->o.sections & EOM_REPORT_FREQUENCY)
        sweep_freq_maps(r, sw);
    if (r->o.sections & EOM_REPORT_HSV)
        sweep_hsv(r, sw);
}

int eom_report_write_sweep(const char *dir, const eom_system *sys, const eom_sweep *sw,
                           const eom_report_options *opts, char *errbuf, size_t errsize)
{
    rep r;
    int st = rep_start(&r, dir, sys, opts, errbuf, errsize);
    if (st) {
        tb_free(&r.tex);
        return st;
    }
    if (!sw || eom_sweep_count(sw) < 1) {
        rep_fail(&r, EOM_ERR_ARGUMENT, "no sweep given%s%s", NULL, NULL);
        tb_free(&r.tex);
        return r.status;
    }
    const eom_result *res0 = eom_sweep_result(sw, 0);
    const char *name = res0 ? eom_result_name(res0) : sys ? eom_system_name(sys) : "Sweep";
    texbuf sub;
    tb_init(&sub);
    tb_puts(&sub, "Parameter sweep of ");
    tb_escape(&sub, r.o.parameter ? r.o.parameter : "a parameter");
    tb_puts(&sub, " from ");
    tb_number(&sub, eom_sweep_value(sw, 0), r.o.digits);
    tb_puts(&sub, " to ");
    tb_number(&sub, eom_sweep_value(sw, eom_sweep_count(sw) - 1), r.o.digits);
    if (r.o.parameter_units && r.o.parameter_units[0]) {
        tb_puts(&sub, "~");
        tb_escape(&sub, r.o.parameter_units);
    }
    if (sub.oom) {
        tb_free(&sub);
        rep_fail(&r, EOM_ERR_NOMEM, "out of memory%s%s", NULL, NULL);
        tb_free(&r.tex);
        return r.status;
    }
    rep_preamble(&r, name, sub.p);
    tb_free(&sub);
    unsigned s = r.o.sections;
    if (s & EOM_REPORT_SYSTEM)
        rep_system_section(&r, res0);
    if (res0 && (s & EOM_REPORT_PRELOADS)) {
        tb_puts(&r.tex, "\\emph{The preloads and deflections below are those of the first "
                        "value of the sweep.}\n\n");
        rep_preload_section(&r, res0);
    }
    if (s & EOM_REPORT_EIGEN) {
        tb_puts(&r.tex, "\\section{Equations of motion}\n\n"
                        "The size of the equations at the first value of the sweep.\n\n");
        rep_size_table(&r, res0, eom_sweep_analysis(sw, 0));
    }
    if (s & EOM_REPORT_SWEEP)
        sweep_section(&r, sw);
    if (res0)
        rep_warnings_section(&r, res0);
    return rep_finish(&r);
}
