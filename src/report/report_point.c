/* libeom-report: the report of one point (eigenvalues, modes, input-output
 * properties, frequency response).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#define _POSIX_C_SOURCE 200809L

#include "report_internal.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The cells "re & +-im & " of root k of a list (a real root: 0). */
static void root_cells(rep *r, const double *e, int k)
{
    NUM(e[2 * k]);
    T(" & ");
    if (e[2 * k + 1] != 0.0) {
        T("$\\pm$");
        NUM(fabs(e[2 * k + 1]));
    } else {
        T("0");
    }
    T(" & ");
}

static void eigen_table(rep *r, const eom_analysis *an)
{
    int n = eom_analysis_eigen_count(an), unstable, marginal;
    const double *e = eom_analysis_eigenvalues(an);
    const double *fn = eom_analysis_eigen_property(an, EOM_NATURAL_FREQUENCY_HZ);
    const double *zeta = eom_analysis_eigen_property(an, EOM_DAMPING_RATIO);
    const double *tau = eom_analysis_eigen_property(an, EOM_TIME_CONSTANT);
    const double *lam = eom_analysis_eigen_property(an, EOM_WAVELENGTH);
    eom_analysis_root_counts(an, &unstable, &marginal, NULL);
    tb_printf(&r->tex, "The system has %d finite eigenvalues", n);
    if (eom_analysis_structural_zeros(an))
        tb_printf(&r->tex, ", of which %d are structural zeros (free rigid-body motions, "
                  "removed exactly)", eom_analysis_structural_zeros(an));
    if (unstable)
        tb_printf(&r->tex, "; %d %s a positive real part: the system is \\textbf{unstable}.\n\n",
                  unstable, unstable == 1 ? "has" : "have");
    else if (marginal)
        tb_printf(&r->tex, "; none has a positive real part, %d %s a zero real part "
                  "(undamped, within round-off): the system is marginally stable.\n\n",
                  marginal, marginal == 1 ? "has" : "have");
    else
        T("; none has a positive real part.\n\n");
    T("Complex pairs are listed once, as $\\sigma \\pm \\omega i$. Natural frequency "
      "$f_n = |\\lambda|/2\\pi$, damping ratio $\\zeta = -\\sigma/|\\lambda|$, time "
      "constant $\\tau = -1/\\sigma$ (negative when unstable) and wavelength (period) "
      "$2\\pi/\\omega$.\n\n");
    if (n == 0)
        return;
    rep_table_begin(r, "@{}r r r r r r r@{}", "Eigenvalues",
                "\\# & Real (1/s) & Imaginary (rad/s) & $f_n$ (Hz) & $\\zeta$ & $\\tau$ (s) & "
                "Wavelength (s)");
    for (int k = 0; k < n; k++) {
        if (rep_is_conjugate(e, k))
            continue;
        rep_mode_label(r, e, n, k);
        T(" & ");
        root_cells(r, e, k);
        if (e[2 * k + 1] != 0.0)
            NUM(fn[k]);
        else
            T("--"); /* a real root has no frequency */
        T(" & ");
        NUM(zeta[k]);
        T(" & ");
        NUM(tau[k]);
        T(" & ");
        NUM(lam[k]);
        T("\\\\\n");
    }
    rep_table_end(r);
}

/* A plot axis that holds 0 and every value: [lo, hi] padded by 8 % of its
 * width, ticks every step (1, 2 or 5 times a power of ten, four to eight
 * of them: multiples of the step, so 0 is one and the labels are short), shown
 * with decimals digits after the point. */
typedef struct axis_range {
    double lo, hi, step;
    int decimals;
} axis_range;

/* The range of v[0], v[stride], ... (n values) and 0.  fallback is the
 * width to use when every value is 0 (the other axis's, so that the plot
 * keeps the units' scale). */
static double axis_of(const double *v, int n, int stride, double fallback, axis_range *a)
{
    double lo = 0.0, hi = 0.0;
    for (int k = 0; k < n; k++)
        if (isfinite(v[stride * k])) {
            lo = fmin(lo, v[stride * k]);
            hi = fmax(hi, v[stride * k]);
        }
    double w = hi - lo;
    if (!(w > 0.0))
        w = fallback > 0.0 ? fallback : 1.0;
    double raw = w / 5.0, p = pow(10.0, floor(log10(raw))), m = raw / p;
    a->step = (m < 1.5 ? 1.0 : m < 3.0 ? 2.0 : m < 7.0 ? 5.0 : 10.0) * p;
    a->decimals = a->step < 1.0 ? (int)ceil(-log10(a->step) - 1e-9) : 0;
    a->lo = lo - 0.08 * w;
    a->hi = hi + 0.08 * w;
    return w;
}

/* The pgfplots keys of axis ('x' or 'y') for a. */
static void axis_keys(rep *r, char axis, const axis_range *a)
{
    tb_printf(&r->tex, ",\n  %cmin=", axis);
    tb_datum(&r->tex, a->lo);
    tb_printf(&r->tex, ", %cmax=", axis);
    tb_datum(&r->tex, a->hi);
    tb_printf(&r->tex, ", %ctick distance=", axis);
    tb_datum(&r->tex, a->step);
    /* fixed notation with as many decimals as the step has; sci beyond
     * what reads well */
    if (a->decimals > 4 || a->step >= 1e5)
        tb_printf(&r->tex, ", %c tick label style={/pgf/number format/.cd, sci, precision=1}",
                  axis);
    else
        tb_printf(&r->tex, ", %c tick label style={/pgf/number format/.cd, fixed, "
                  "fixed zerofill, precision=%d, 1000 sep={}}", axis, a->decimals);
}

/* Eigenvalues in the complex plane, one point per eigenvalue; both axes
 * include 0 and the imaginary axis is drawn (the stability boundary). */
static void eigen_plot(rep *r, const eom_analysis *an)
{
    int n = eom_analysis_eigen_count(an);
    const double *e = eom_analysis_eigenvalues(an);
    if (n == 0)
        return;
    texbuf d;
    tb_init(&d);
    tb_puts(&d, "re im\n");
    for (int k = 0; k < n; k++) {
        tb_datum(&d, e[2 * k]);
        tb_putc(&d, ' ');
        tb_datum(&d, e[2 * k + 1]);
        tb_putc(&d, '\n');
    }
    rep_write_file(r, "report_eigenvalues.dat", &d);
    tb_free(&d);
    axis_range ax, ay;
    double wy = axis_of(e + 1, n, 2, 0.0, &ay);
    double wx = axis_of(e, n, 2, wy, &ax);
    axis_of(e + 1, n, 2, wx, &ay); /* all real: the real axis's width */
    T("\\begin{figure}[htbp]\n\\centering\n\\begin{tikzpicture}\n"
      "\\begin{axis}[eom, width=0.75\\linewidth, height=0.5\\linewidth,\n"
      "  xlabel={Real part (1/s)}, ylabel={Imaginary part (rad/s)}");
    axis_keys(r, 'x', &ax);
    axis_keys(r, 'y', &ay);
    T("]\n\\draw[black!70] ({axis cs:0,0}|-{rel axis cs:0,0}) -- ({axis cs:0,0}|-{rel axis cs:0,1});\n"
      "\\draw[black!40] ({rel axis cs:0,0}|-{axis cs:0,0}) -- ({rel axis cs:1,0}|-{axis cs:0,0});\n"
      "\\addplot[only marks, mark=x, mark size=3pt, thick, eomblue] table[x=re, y=im]"
      " {report_eigenvalues.dat};\n"
      "\\end{axis}\n\\end{tikzpicture}\n"
      "\\caption{Eigenvalues in the complex plane}\n\\end{figure}\n\n");
}

static const char *const coord_name[6] = {"$x$", "$y$", "$z$", "$\\theta_x$", "$\\theta_y$",
                                          "$\\theta_z$"};

static void modes_section(rep *r, const eom_result *res, const eom_analysis *an)
{
    int n = eom_analysis_eigen_count(an);
    int nb = res ? eom_result_dimension(res, EOM_DIM_BODIES) : 0;
    if (!n || !nb || !eom_analysis_mode(an, 0))
        return;
    const double *e = eom_analysis_eigenvalues(an);
    const double *fn = eom_analysis_eigen_property(an, EOM_NATURAL_FREQUENCY_HZ);
    const double *zeta = eom_analysis_eigen_property(an, EOM_DAMPING_RATIO);
    T("\\subsection{Modes}\n\n"
      "For each mode: the largest body motions of its shape (normalised so that the "
      "largest entry is 1; translations in m, rotations in rad, with their phase), and "
      "the instantaneous centre of rotation of the body that rotates most: the point "
      "of the screw axis nearest to its mass centre, and the direction of the axis.\n\n"
      "\\begin{description}\\setlength{\\itemsep}{2pt}\n");
    /* structural zeros are free rigid-body motions, not modes: no paragraph */
    for (int k = eom_analysis_structural_zeros(an); k < n; k++) {
        if (rep_is_conjugate(e, k))
            continue;
        const double *md = eom_analysis_mode(an, k);
        if (!md)
            continue;
        T("\\item[Mode ");
        rep_mode_label(r, e, n, k);
        T("] $\\lambda = $ ");
        rep_eigen_number(r, e, k);
        if (e[2 * k] == 0.0 && e[2 * k + 1] == 0.0) {
            T(" (zero root)");
        } else if (e[2 * k + 1] != 0.0) {
            T(" (");
            NUM(fn[k]);
            T("~Hz, $\\zeta = $ ");
            NUM(zeta[k]);
            T(")");
        } else { /* a real root has no frequency */
            T(e[2 * k] > 0 ? " (real, divergent)" : " (real, decaying)");
        }
        T(".\\\\\nLargest motions: ");
        /* the four largest entries of at least 5 % of the largest */
        int used[4] = {-1, -1, -1, -1};
        for (int q = 0; q < 4; q++) {
            double best = 0.05;
            for (int c = 0; c < 6 * nb; c++) {
                int taken = 0;
                for (int u = 0; u < q; u++)
                    taken |= used[u] == c;
                double m = hypot(md[2 * c], md[2 * c + 1]);
                if (!taken && m > best) {
                    best = m;
                    used[q] = c;
                }
            }
            if (used[q] < 0)
                break;
            int c = used[q];
            if (q)
                T("; ");
            ESC(eom_result_body_name(res, c / 6));
            T(" ");
            T(coord_name[c % 6]);
            T(" ");
            tb_number(&r->tex, hypot(md[2 * c], md[2 * c + 1]), 3);
            if (e[2 * k + 1] != 0.0) {
                double ph = atan2(md[2 * c + 1], md[2 * c]) * 180.0 / PI;
                T(" $\\angle$ ");
                tb_number(&r->tex, fabs(ph) < 0.05 ? 0.0 : ph, 3);
                T("\\textdegree");
            }
        }
        if (used[0] < 0)
            T("none");
        T(".");
        /* the body with the largest rotation */
        int bmax = -1;
        double rmax = 0.0;
        for (int b = 0; b < nb; b++) {
            double rot = 0.0;
            for (int c = 3; c < 6; c++)
                rot += md[12 * b + 2 * c] * md[12 * b + 2 * c] +
                       md[12 * b + 2 * c + 1] * md[12 * b + 2 * c + 1];
            if (rot > rmax) {
                rmax = rot;
                bmax = b;
            }
        }
        const double *cn = bmax >= 0 ? eom_analysis_centre(an, k, bmax) : NULL;
        if (cn && !isnan(cn[0])) {
            T("\\\\\nCentre of rotation of ");
            ESC(eom_result_body_name(res, bmax));
            const eom_body_desc *bd = NULL;
            int type, count = 0;
            for (int i = 0; r->sys && i < eom_system_item_count(r->sys); i++) {
                const void *d = eom_system_item(r->sys, i, &type);
                if (d && type == EOM_ITEM_BODY && count++ == bmax)
                    bd = d;
            }
            double pnt[3];
            for (int c = 0; c < 3; c++)
                pnt[c] = (bd ? bd->location[c] : 0.0) + cn[c];
            T(bd ? ": point " : ": offset from its mass centre ");
            rep_tuple(r, pnt, 3, 4);
            T("~m, axis ");
            rep_tuple(r, cn + 3, 3, 3);
            T(".");
        } else if (nb > 0) {
            T(" No body rotates: a pure translation.");
        }
        T("\n");
    }
    T("\\end{description}\n\n");
}

/* ---- frequency response, gains, zeros, HSV ------------------------------- */

/* "name (units)", escaped. */
static void io_label(rep *r, const char *name, const char *units)
{
    ESC(name);
    if (units && units[0]) {
        T(" (");
        ESC(units);
        T(")");
    }
}

/* Magnitude (dB) and unwrapped phase (deg) of pair q along the grid, into
 * db[k], ph[k]; returns the number of finite magnitudes. */
static int bode_curve(const double *G, size_t q, size_t pm, int nf, double *db, double *ph)
{
    int finite = 0;
    double prev = NAN, offset = 0.0;
    for (int k = 0; k < nf; k++) {
        double re = G[2 * (q + pm * k)], im = G[2 * (q + pm * k) + 1];
        double mag = hypot(re, im);
        db[k] = mag > 0.0 ? 20.0 * log10(mag) : -INFINITY;
        ph[k] = mag > 0.0 ? atan2(im, re) * 180.0 / PI : NAN;
        if (isfinite(ph[k])) {
            /* unwrap: keep the phase continuous along the grid */
            if (isfinite(prev)) {
                while (ph[k] + offset - prev > 180.0)
                    offset -= 360.0;
                while (ph[k] + offset - prev < -180.0)
                    offset += 360.0;
            }
            ph[k] += offset;
            prev = ph[k];
        }
        finite += isfinite(db[k]);
    }
    return finite;
}

/* Does the line from row a to row b (in log f) pass within tol[c] of
 * every row between them, for every curve c (curve c at y + c * nf)? */
static int line_fits(const double *f, const double *y, int nf, int ncurves, const double *tol,
                     int a, int b)
{
    for (int c = 0; c < ncurves; c++) {
        const double *v = y + (size_t)c * nf;
        for (int k = a + 1; k < b; k++) {
            double t = log(f[k] / f[a]) / log(f[b] / f[a]);
            double at = v[a] + t * (v[b] - v[a]);
            if (!isfinite(at) || !isfinite(v[k]) || fabs(v[k] - at) > tol[c])
                return 0;
        }
    }
    return 1;
}

/* The rows of the Bode table that the plot needs, into keep[]: a row is
 * left out when the straight line between its neighbours that are kept
 * passes within 1/1000 of each curve's range of every row it replaces
 * (0.05 mm on a plot 50 mm high).  The analysis's grid has 100 points per
 * decade for the sharpest resonance; the flat stretches need few.  Halves
 * pgfplots' work on a single-point report (docs/report.md). */
static void thin_rows(const double *f, const double *y, int nf, int ncurves,
                      unsigned char *keep)
{
    double tol[2 * 64];
    int nc = ncurves < 2 * 64 ? ncurves : 0; /* more curves: every row kept */
    for (int c = 0; c < nc; c++) {
        double lo = INFINITY, hi = -INFINITY;
        for (int k = 0; k < nf; k++)
            if (isfinite(y[(size_t)c * nf + k])) {
                lo = fmin(lo, y[(size_t)c * nf + k]);
                hi = fmax(hi, y[(size_t)c * nf + k]);
            }
        tol[c] = hi > lo ? 1e-3 * (hi - lo) : 0.0;
    }
    for (int k = 0; k < nf; k++)
        keep[k] = 1;
    if (!nc)
        return;
    for (int a = 0, k = 1; k + 1 < nf; k++) {
        if (line_fits(f, y, nf, nc, tol, a, k + 1))
            keep[k] = 0;
        else
            a = k;
    }
}

/* One axis of the Bode figure of input j: a curve per output in shown[]. */
static void bode_axis(rep *r, const char *name, const int *shown, int ns, int phase,
                      const eom_result *res)
{
    if (!phase)
        T("\\begin{semilogxaxis}[eom, name=mag, width=0.95\\linewidth, height=0.3\\linewidth, "
          "enlarge x limits=false,\n  cycle list name=eomcurves, xticklabels={}, "
          "ylabel={Magnitude (dB)}]\n");
    else
        T("\\begin{semilogxaxis}[eom, at={(mag.below south west)}, anchor=above north west,\n"
          "  yshift=-4pt, width=0.95\\linewidth, height=0.3\\linewidth, enlarge x limits=false, "
          "cycle list name=eomcurves,\n  xlabel={Frequency (Hz)}, ylabel={Phase (deg)}, "
          "legend columns=2, legend cell align=left,\n"
          "  legend style={at={(0.5,-0.3)}, anchor=north, draw=none}]\n");
    for (int c = 0; c < ns; c++) {
        tb_printf(&r->tex, "\\addplot+[mark=none] table[x=f, y=%s%d] {%s};\n",
                  phase ? "p" : "m", c + 1, name);
        if (phase) {
            T("\\addlegendentry{");
            io_label(r, eom_result_output_name(res, shown[c]), eom_result_output_units(res, shown[c]));
            T("}\n");
        }
    }
    T("\\end{semilogxaxis}\n");
}

/* The Bode figure of input j: outputs as curves (at most limit of them),
 * those that do not respond named in the caption.  Returns the pairs
 * plotted. */
static int bode_figure(rep *r, const eom_result *res, const eom_analysis *an, int j, int limit)
{
    int no = eom_result_dimension(res, EOM_DIM_OUTPUTS), nf = eom_analysis_freq_count(an);
    size_t pm = (size_t)no * eom_result_dimension(res, EOM_DIM_INPUTS);
    const double *f = eom_analysis_frequencies(an), *G = eom_analysis_freq_response(an);
    double *db = malloc(2 * (size_t)nf * (size_t)no * sizeof *db);
    int *shown = malloc((size_t)no * sizeof *shown), ns = 0, silent = 0, taken = 0;
    if (!db || !shown) {
        free(db);
        free(shown);
        rep_fail(r, EOM_ERR_NOMEM, "out of memory%s%s", NULL, NULL);
        return 0;
    }
    for (int i = 0; i < no && taken < limit; i++, taken++) {
        double *col = db + 2 * (size_t)nf * ns;
        if (bode_curve(G, (size_t)i + (size_t)j * no, pm, nf, col, col + nf))
            shown[ns++] = i;
        else
            silent++;
    }
    char name[64];
    snprintf(name, sizeof name, "report_bode_%d.dat", j + 1);
    texbuf d;
    tb_init(&d);
    tb_puts(&d, "f");
    for (int c = 0; c < ns; c++)
        tb_printf(&d, " m%d p%d", c + 1, c + 1);
    tb_putc(&d, '\n');
    unsigned char *keep = malloc((size_t)nf);
    if (keep)
        thin_rows(f, db, nf, 2 * ns, keep);
    for (int k = 0; ns && k < nf; k++) {
        if (keep && !keep[k])
            continue;
        tb_datum(&d, f[k]);
        for (int c = 0; c < ns; c++) {
            tb_putc(&d, ' ');
            tb_datum(&d, db[2 * (size_t)nf * c + k]);
            tb_putc(&d, ' ');
            tb_datum(&d, db[2 * (size_t)nf * c + nf + k]);
        }
        tb_putc(&d, '\n');
    }
    if (ns)
        rep_write_file(r, name, &d);
    tb_free(&d);
    free(db);
    free(keep);
    T("\\begin{figure}[htbp]\n\\centering\n");
    if (!ns) {
        T("\\fbox{\\parbox{0.8\\linewidth}{\\centering No output responds to this input "
          "($G = 0$).}}\n");
    } else {
        T("\\begin{tikzpicture}\n");
        bode_axis(r, name, shown, ns, 0, res);
        bode_axis(r, name, shown, ns, 1, res);
        T("\\end{tikzpicture}\n");
    }
    T("\\caption{Frequency response to ");
    io_label(r, eom_result_input_name(res, j), eom_result_input_units(res, j));
    if (silent && ns) {
        tb_printf(&r->tex, "; %d output%s not responding (\\(G = 0\\)) left out", silent,
                  silent == 1 ? "" : "s");
    }
    T("}\n\\end{figure}\n\n");
    free(shown);
    return taken;
}

static void bode_section(rep *r, const eom_result *res, const eom_analysis *an)
{
    int ni = eom_result_dimension(res, EOM_DIM_INPUTS), no = eom_result_dimension(res, EOM_DIM_OUTPUTS);
    int nf = eom_analysis_freq_count(an);
    if (ni <= 0 || no <= 0 || nf <= 0 || !eom_analysis_frequencies(an) ||
        !eom_analysis_freq_response(an))
        return;
    T("\\clearpage\n\\section{Frequency response}\n\n"
      "Bode plots of every output for one input per figure: magnitude "
      "$20\\log_{10}|G(j\\omega)|$ in dB (units of the output per unit of the input) and "
      "phase in degrees, against the frequency in Hz.\n\n");
    int pm = ni * no, plotted = 0;
    for (int j = 0; j < ni; j++) {
        int limit = r->o.max_bode > 0 ? r->o.max_bode - plotted : no;
        if (limit <= 0)
            break;
        plotted += bode_figure(r, res, an, j, limit < no ? limit : no);
    }
    if (plotted < pm)
        tb_printf(&r->tex, "Only the first %d of the %d input/output pairs are plotted.\n\n",
                  plotted, pm);
    T("\\clearpage\n");
}

static void gains_section(rep *r, const eom_result *res, const eom_analysis *an)
{
    int rows = 0, ncols = 0;
    const double *g = eom_analysis_gain(an, &rows, &ncols);
    T("\\subsection{Steady-state gains}\n\n");
    if (!g || rows <= 0 || ncols <= 0) {
        T(rows <= 0 || ncols <= 0 ? "The system has no inputs or no outputs.\n\n"
                                  : "The steady-state gains could not be computed for this "
                                    "system.\n\n");
        return;
    }
    T("The response $G(0)$ to a constant input, from the minimal realisation; $\\infty$ "
      "marks an output that grows without bound (an integrator).\n\n");
    rep_table_begin(r, "@{}l l r l@{}", "Steady-state gains",
                "Output & Input & Gain & Units");
    for (int j = 0; j < ncols; j++)
        for (int i = 0; i < rows; i++) {
            ESC(eom_result_output_name(res, i));
            T(" & ");
            ESC(eom_result_input_name(res, j));
            T(" & ");
            NUM(g[i + j * rows]);
            T(" & ");
            rep_ratio_units(r, eom_result_output_units(res, i), eom_result_input_units(res, j));
            T("\\\\\n");
        }
    rep_table_end(r);
}

static void zeros_section(rep *r, const eom_analysis *an)
{
    T("\\subsection{Transmission zeros}\n\n");
    if (eom_analysis_status(an, EOM_ANALYSE_ZEROS) != EOM_OK) {
        T("The transmission zeros were not computed for this system.\n\n");
        return;
    }
    int n = eom_analysis_zero_count(an);
    const double *z = eom_analysis_zeros(an);
    if (n == 0) {
        T("The system has no finite transmission zeros.\n\n");
        return;
    }
    int infinite = 0, dropped = eom_analysis_zeros_dropped(an, &infinite);
    T("The finite invariant zeros of the minimal realisation");
    if (infinite + dropped) /* their sum is what does not depend on round-off */
        tb_printf(&r->tex, "; %d more %s infinite or cannot be told from infinite ones at the "
                  "accuracy of the minimal realisation, and %s left out",
                  infinite + dropped, infinite + dropped == 1 ? "is" : "are",
                  infinite + dropped == 1 ? "is" : "are");
    T(".\n\n");
    rep_table_begin(r, "@{}r r r r r@{}", "Transmission zeros",
                "\\# & Real (1/s) & Imaginary (rad/s) & $f_n$ (Hz) & $\\zeta$");
    int row = 0;
    for (int k = 0; k < n; k++) {
        if (rep_is_conjugate(z, k))
            continue;
        double m = hypot(z[2 * k], z[2 * k + 1]);
        tb_printf(&r->tex, "%d & ", ++row);
        root_cells(r, z, k);
        NUM(m / (2.0 * PI));
        T(" & ");
        NUM(m > 0.0 ? -z[2 * k] / m : NAN);
        T("\\\\\n");
    }
    rep_table_end(r);
}

static void hsv_section(rep *r, const eom_analysis *an)
{
    T("\\subsection{Hankel singular values}\n\n");
    int n = eom_analysis_hsv_count(an);
    const double *h = eom_analysis_hsv(an);
    if (eom_analysis_status(an, EOM_ANALYSE_HSV) != EOM_OK || !h) {
        T("The Hankel singular values were not computed for this system (they need a "
          "minimal realisation whose stable part can be separated).\n\n");
        return;
    }
    if (n == 0) {
        T("The minimal realisation has no stable part: no Hankel singular values.\n\n");
        return;
    }
    T("Hankel singular values of the stable part of the minimal realisation, in "
      "decreasing order: the energy each state transfers from the inputs to the "
      "outputs.\n\n");
    rep_table_begin(r, "@{}r r r@{}", "Hankel singular values", "\\# & $\\sigma_i$ & "
                "$\\sigma_i/\\sigma_1$");
    for (int k = 0; k < n; k++) {
        tb_printf(&r->tex, "%d & ", k + 1);
        NUM(h[k]);
        T(" & ");
        NUM(h[0] > 0.0 ? h[k] / h[0] : NAN);
        T("\\\\\n");
    }
    rep_table_end(r);
}

int eom_report_write(const char *dir, const eom_system *sys, const eom_result *res,
                     const eom_analysis *an, const eom_report_options *opts, char *errbuf,
                     size_t errsize)
{
    rep r;
    int st = rep_start(&r, dir, sys, opts, errbuf, errsize);
    if (st) {
        tb_free(&r.tex);
        return st;
    }
    if (!res || !an) {
        rep_fail(&r, EOM_ERR_ARGUMENT, "no %s given%s", !res ? "result" : "analysis", NULL);
        tb_free(&r.tex);
        return r.status;
    }
    if (rep_check_analysis_of(&r, res, an)) {
        tb_free(&r.tex);
        return r.status;
    }
    unsigned s = r.o.sections;
    const char *name = eom_result_name(res);
    rep_preamble(&r, name, "Linearised equations of motion and their analysis");
    if (s & EOM_REPORT_SYSTEM)
        rep_system_section(&r, res);
    if (s & EOM_REPORT_PRELOADS)
        rep_preload_section(&r, res);
    if (s & (EOM_REPORT_EIGEN | EOM_REPORT_MODES)) {
        tb_puts(&r.tex, "\\section{Equations of motion and eigenvalues}\n\n");
        rep_size_table(&r, res, an);
    }
    if (s & EOM_REPORT_EIGEN) {
        eigen_table(&r, an);
        eigen_plot(&r, an);
    }
    if (s & EOM_REPORT_MODES)
        modes_section(&r, res, an);
    if (s & (EOM_REPORT_GAINS | EOM_REPORT_ZEROS | EOM_REPORT_HSV))
        tb_puts(&r.tex, "\\section{Input--output properties}\n\n");
    if (s & EOM_REPORT_GAINS)
        gains_section(&r, res, an);
    if (s & EOM_REPORT_ZEROS)
        zeros_section(&r, an);
    if (s & EOM_REPORT_HSV)
        hsv_section(&r, an);
    if (s & EOM_REPORT_FREQUENCY)
        bode_section(&r, res, an);
    rep_warnings_section(&r, res);
    if (s & EOM_REPORT_EIGEN)
        rep_matrices_appendix(&r, res);
    return rep_finish(&r);
}
