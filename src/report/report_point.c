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

static void eigen_table(rep *r, const eom_analysis *an)
{
    int n = eom_analysis_eigen_count(an), unstable = 0;
    const double *e = eom_analysis_eigenvalues(an);
    const double *fn = eom_analysis_eigen_property(an, EOM_NATURAL_FREQUENCY_HZ);
    const double *zeta = eom_analysis_eigen_property(an, EOM_DAMPING_RATIO);
    const double *tau = eom_analysis_eigen_property(an, EOM_TIME_CONSTANT);
    const double *lam = eom_analysis_eigen_property(an, EOM_WAVELENGTH);
    int nstruct = eom_analysis_structural_zeros(an), marginal = 0;
    for (int k = 0; k < n; k++) {
        unstable += e[2 * k] > 0.0;
        /* real part 0: within round-off of zero (docs/analysis.md) */
        marginal += k >= nstruct && e[2 * k] == 0.0;
    }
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
        NUM(e[2 * k]);
        T(" & ");
        if (e[2 * k + 1] != 0.0) {
            T("$\\pm$");
            NUM(fabs(e[2 * k + 1]));
        } else {
            T("0");
        }
        T(" & ");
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

/* Eigenvalues in the complex plane, one point per eigenvalue. */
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
    T("\\begin{figure}[htbp]\n\\centering\n\\begin{tikzpicture}\n"
      "\\begin{axis}[eom, width=0.75\\linewidth, height=0.5\\linewidth,\n"
      "  xlabel={Real part (1/s)}, ylabel={Imaginary part (rad/s)},\n"
      "  enlargelimits=0.15, extra x ticks={0}, extra x tick labels={},\n"
      "  extra x tick style={grid=major, grid style={black!60}}]\n"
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

static void bode_section(rep *r, const eom_result *res, const eom_analysis *an)
{
    int ni = eom_result_dimension(res, EOM_DIM_INPUTS), no = eom_result_dimension(res, EOM_DIM_OUTPUTS);
    int nf = eom_analysis_freq_count(an);
    const double *f = eom_analysis_frequencies(an), *G = eom_analysis_freq_response(an);
    if (ni <= 0 || no <= 0 || nf <= 0 || !f || !G)
        return;
    T("\\clearpage\n\\section{Frequency response}\n\n"
      "Bode plots of every output for every input: magnitude $20\\log_{10}|G(j\\omega)|$ "
      "in dB (units of the output per unit of the input) and phase in degrees, against "
      "the frequency in Hz.\n\n");
    size_t pm = (size_t)ni * no;
    int plotted = 0;
    for (int j = 0; j < ni; j++) {
        for (int i = 0; i < no; i++) {
            if (r->o.max_bode > 0 && plotted >= r->o.max_bode)
                goto done;
            size_t q = (size_t)i + (size_t)j * no;
            texbuf d;
            tb_init(&d);
            tb_puts(&d, "f mag phase\n");
            int finite = 0;
            double prev = NAN, offset = 0.0;
            for (int k = 0; k < nf; k++) {
                double re = G[2 * (q + pm * k)], im = G[2 * (q + pm * k) + 1];
                double mag = hypot(re, im), db = mag > 0.0 ? 20.0 * log10(mag) : -INFINITY;
                double ph = mag > 0.0 ? atan2(im, re) * 180.0 / PI : NAN;
                if (isfinite(ph)) {
                    /* unwrap: keep the phase continuous along the grid */
                    if (isfinite(prev)) {
                        while (ph + offset - prev > 180.0)
                            offset -= 360.0;
                        while (ph + offset - prev < -180.0)
                            offset += 360.0;
                    }
                    ph += offset;
                    prev = ph;
                }
                finite += isfinite(db);
                tb_datum(&d, f[k]);
                tb_putc(&d, ' ');
                tb_datum(&d, db);
                tb_putc(&d, ' ');
                tb_datum(&d, ph);
                tb_putc(&d, '\n');
            }
            char name[64];
            snprintf(name, sizeof name, "report_bode_%d_%d.dat", j + 1, i + 1);
            if (finite)
                rep_write_file(r, name, &d);
            tb_free(&d);
            T("\\begin{figure}[htbp]\n\\centering\n");
            if (!finite) {
                T("\\fbox{\\parbox{0.8\\linewidth}{\\centering The output does not respond "
                  "to this input ($G = 0$).}}\n");
            } else {
                tb_printf(&r->tex,
                          "\\begin{tikzpicture}\n"
                          "\\begin{semilogxaxis}[eom, name=mag, width=0.95\\linewidth, height=0.36\\linewidth, enlarge x limits=false,\n"
                          "  xticklabels={}, ylabel={Magnitude (dB)}]\n"
                          "\\addplot[eomline] table[x=f, y=mag] {%s};\n"
                          "\\end{semilogxaxis}\n"
                          "\\begin{semilogxaxis}[eom, at={(mag.below south west)}, "
                          "anchor=above north west,\n  yshift=-4pt, width=0.95\\linewidth, height=0.36\\linewidth, enlarge x limits=false, "
                          "xlabel={Frequency (Hz)}, ylabel={Phase (deg)}]\n"
                          "\\addplot[eomline, eomred] table[x=f, y=phase] {%s};\n"
                          "\\end{semilogxaxis}\n\\end{tikzpicture}\n",
                          name, name);
            }
            T("\\caption{Frequency response of ");
            ESC(eom_result_output_name(res, i));
            if (eom_result_output_units(res, i)[0]) {
                T(" (");
                ESC(eom_result_output_units(res, i));
                T(")");
            }
            T(" to ");
            ESC(eom_result_input_name(res, j));
            if (eom_result_input_units(res, j)[0]) {
                T(" (");
                ESC(eom_result_input_units(res, j));
                T(")");
            }
            T("}\n\\end{figure}\n\n");
            plotted++;
            if (plotted % 2 == 0)
                T("\\clearpage\n");
        }
    }
done:
    if (plotted < (int)pm)
        tb_printf(&r->tex, "Only the first %d of the %d input/output pairs are plotted.\n\n",
                  plotted, (int)pm);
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
    T("The finite invariant zeros of the minimal realisation.\n\n");
    rep_table_begin(r, "@{}r r r r r@{}", "Transmission zeros",
                "\\# & Real (1/s) & Imaginary (rad/s) & $f_n$ (Hz) & $\\zeta$");
    int row = 0;
    for (int k = 0; k < n; k++) {
        if (rep_is_conjugate(z, k))
            continue;
        double m = hypot(z[2 * k], z[2 * k + 1]);
        tb_printf(&r->tex, "%d & ", ++row);
        NUM(z[2 * k]);
        T(" & ");
        if (z[2 * k + 1] != 0.0) {
            T("$\\pm$");
            NUM(fabs(z[2 * k + 1]));
        } else {
            T("0");
        }
        T(" & ");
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
                     const eom_analysis *an, const eom_report_options *opts)
{
    rep r;
    int st = rep_start(&r, dir, sys, opts);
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
    return rep_finish(&r);
}
