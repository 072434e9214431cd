/* libeom-report: the LaTeX report of one point or of a sweep; shared parts.
 * SPDX-License-Identifier: GPL-2.0-or-later
 *
 * The document is built in memory (texbuf) and written at the end; the data
 * tables that pgfplots reads are written as they are made.  Nothing here
 * runs a program: compiling is the caller's job.  The sections live in
 * report_system.c (item tables, preloads, size), report_point.c (one
 * point: eigenvalues, modes, input-output properties, Bode plots) and
 * report_sweep.c (sweeps); this file holds what they share.
 */
#define _POSIX_C_SOURCE 200809L

#include "report_internal.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- errors and files ---------------------------------------------------- */

void rep_fail(rep *r, int status, const char *fmt, const char *a, const char *b)
{
    if (r->status)
        return;
    r->status = status;
    if (r->errbuf && r->errsize)
        snprintf(r->errbuf, r->errsize, fmt, a ? a : "", b ? b : "");
}

/* EOM_ERR_IO naming path and the system's reason. */
void rep_fail_io(rep *r, const char *path, int err)
{
    char msg[128];
    eomb_file_strerror(err, msg, sizeof msg);
    rep_fail(r, EOM_ERR_IO, "cannot write %s: %s", path, msg);
}

/* Writes b to dir/name atomically (base/file.h): the file appears under
 * its name complete, or not at all. */
int rep_write_file(rep *r, const char *name, const texbuf *b)
{
    if (r->status)
        return r->status;
    if (b->oom) {
        rep_fail(r, EOM_ERR_NOMEM, "out of memory writing %s%s", name, NULL);
        return r->status;
    }
    size_t dn = strlen(r->dir), nn = strlen(name);
    char *path = malloc(dn + nn + 2);
    if (!path) {
        rep_fail(r, EOM_ERR_NOMEM, "out of memory writing %s%s", name, NULL);
        return r->status;
    }
    memcpy(path, r->dir, dn);
    path[dn] = '/';
    memcpy(path + dn + 1, name, nn + 1);
    eomb_afile f;
    int e = eomb_afile_open(&f, path);
    if (!e) {
        errno = 0;
        if (fwrite(b->p ? b->p : "", 1, b->n, f.fp) != b->n)
            e = errno; /* the reason of a short write (commit then fails too) */
        int ec = eomb_afile_commit(&f);
        e = e ? e : ec;
    }
    if (e == ENOMEM)
        rep_fail(r, EOM_ERR_NOMEM, "out of memory writing %s%s", path, NULL);
    else if (e)
        rep_fail_io(r, path, e);
    free(path);
    return r->status;
}

/* ---- small writers ------------------------------------------------------- */

void rep_vec(rep *r, const double *v, int n)
{
    T("(");
    for (int i = 0; i < n; i++) {
        if (i)
            T(", ");
        NUM(v[i]);
    }
    T(")");
}

/* A short tuple for prose: digits significant digits, and entries below
 * 1e-9 of the largest shown as 0 (round-off of a zero). */
void rep_tuple(rep *r, const double *v, int n, int digits)
{
    double big = 0.0;
    for (int i = 0; i < n; i++)
        big = fmax(big, fabs(v[i]));
    T("(");
    for (int i = 0; i < n; i++) {
        if (i)
            T(", ");
        tb_number(&r->tex, fabs(v[i]) <= 1e-9 * big ? 0.0 : v[i], digits);
    }
    T(")");
}

void rep_cols(rep *r, const double *v, int n)
{
    for (int i = 0; i < n; i++) {
        T(" & ");
        NUM(v[i]);
    }
}

/* Table columns whose round-off (at most 1e-9 of scale, the largest
 * magnitude of the table) is shown as 0. */
void rep_cols_snap(rep *r, const double *v, int n, double scale)
{
    for (int i = 0; i < n; i++) {
        T(" & ");
        NUM(fabs(v[i]) <= 1e-9 * scale ? 0.0 : v[i]);
    }
}

double rep_max_abs(const double *v, int n, double m)
{
    for (int i = 0; i < n; i++)
        if (isfinite(v[i]))
            m = fmax(m, fabs(v[i]));
    return m;
}

void rep_item_name(rep *r, const char *name, int index)
{
    if (name && name[0])
        ESC(name);
    else
        tb_printf(&r->tex, "(item %d)", index + 1);
}

/* Units of a ratio out/in, escaped: "rad/(N m)". */
void rep_ratio_units(rep *r, const char *out, const char *in)
{
    int has_out = out && out[0], has_in = in && in[0];
    if (!has_out && !has_in)
        return;
    if (has_out)
        ESC(out);
    else
        T("1");
    if (has_in) {
        int paren = strpbrk(in, " /*") != NULL;
        T(paren ? "/(" : "/");
        ESC(in);
        if (paren)
            T(")");
    }
}

/* A longtable with booktabs rules; head is the header row(s), without the
 * rules. */
void rep_table_begin(rep *r, const char *spec, const char *caption, const char *head)
{
    tb_printf(&r->tex, "{\\footnotesize\\setlength{\\tabcolsep}{3pt}\n"
              "\\begin{longtable}{%s}\n\\caption{", spec);
    T(caption);
    T("}\\\\\n\\toprule\n");
    T(head);
    T("\\\\\n\\midrule\n\\endfirsthead\n\\toprule\n");
    T(head);
    T("\\\\\n\\midrule\n\\endhead\n\\bottomrule\n\\endfoot\n");
}

void rep_table_end(rep *r)
{
    T("\\end{longtable}}\n\n");
}

const char *rep_type_label(int type, int twist)
{
    switch (type) {
    case EOM_ITEM_BODY: return "body";
    case EOM_ITEM_LOAD: return "load";
    case EOM_ITEM_WEIGHT: return "weight";
    case EOM_ITEM_SPRING: return twist ? "torsion spring" : "spring";
    case EOM_ITEM_LINK: return twist ? "torsion link" : "link";
    case EOM_ITEM_RIGID_POINT: return "rigid point";
    case EOM_ITEM_FLEX_POINT: return "flexible point";
    case EOM_ITEM_NH_POINT: return "nonholonomic point";
    case EOM_ITEM_BEAM: return "beam";
    case EOM_ITEM_TRIANGLE_3: return "triangle (3 dof)";
    case EOM_ITEM_TRIANGLE_5: return "triangle (5 dof)";
    case EOM_ITEM_ACTUATOR: return twist ? "torque actuator" : "force actuator";
    case EOM_ITEM_SENSOR: return twist ? "angle sensor" : "distance sensor";
    case EOM_ITEM_TYRE: return "tyre";
    default: return "item";
    }
}

const void *rep_item_in(const eom_system *sys, int i, unsigned mask, int *type)
{
    const void *d = eom_system_item(sys, i, type);
    return d && (mask >> *type & 1u) ? d : NULL;
}

int rep_count_type(const eom_system *sys, unsigned mask)
{
    int n = 0, type;
    for (int i = 0; i < eom_system_item_count(sys); i++)
        if (eom_system_item(sys, i, &type) && (mask >> type & 1u))
            n++;
    return n;
}

/* The types of shape classes a and b, as a mask for count_type. */
unsigned rep_class_mask(eom_shape_class a, eom_shape_class b)
{
    unsigned mask = 0;
    for (int t = 0; t < EOM_ITEM_TYPE_COUNT; t++)
        if (eom_item_class(t) == a || eom_item_class(t) == b)
            mask |= 1u << t;
    return mask;
}

/* ---- title page and preamble --------------------------------------------- */

void rep_preamble(rep *r, const char *name, const char *subtitle)
{
    T("% Written by libeom-report ");
    T(eom_version_string());
    T(". Compile with pdflatex (twice, for the contents).\n"
      "\\documentclass[11pt,a4paper]{article}\n"
      "\\usepackage[a4paper,margin=22mm,headheight=14pt]{geometry}\n"
      "\\IfFileExists{lmodern.sty}{\\usepackage{lmodern}\\usepackage[T1]{fontenc}%\n"
      "  \\newcommand{\\eomlt}{\\textless}\\newcommand{\\eomgt}{\\textgreater}%\n"
      "  \\newcommand{\\eombar}{\\textbar}\\newcommand{\\eomquote}{\\textquotedbl}}%\n"
      " {\\newcommand{\\eomlt}{\\ensuremath{<}}\\newcommand{\\eomgt}{\\ensuremath{>}}%\n"
      "  \\newcommand{\\eombar}{\\ensuremath{|}}\\newcommand{\\eomquote}{''}}\n"
      "\\usepackage{textcomp}\n"
      "\\usepackage{amsmath}\n"
      "\\usepackage{array}\n"
      "\\usepackage{booktabs}\n"
      "\\usepackage{longtable}\n"
      "\\usepackage{xcolor}\n"
      "\\usepackage{fancyhdr}\n"
      "\\usepackage{graphicx}\n"
      "\\usepackage{pgfplots}\n"
      "\\pgfplotsset{compat=1.16}\n"
      "\\usepackage[hidelinks]{hyperref}\n"

      "\\renewcommand{\\arraystretch}{1.1}\n"
      "\\setlength{\\parindent}{0pt}\n"
      "\\setlength{\\parskip}{0.5\\baselineskip}\n"
      "\\definecolor{eomblue}{RGB}{31,84,153}\n"
      "\\definecolor{eomred}{RGB}{192,57,43}\n"
      "\\definecolor{eomgrey}{RGB}{110,110,110}\n"
      "\\pgfplotsset{eom/.style={width=0.95\\linewidth, height=0.42\\linewidth, grid=major,\n"
      "  grid style={gray!25}, tick label style={font=\\footnotesize},\n"
      "  label style={font=\\small}, legend style={font=\\footnotesize},\n"
      "  unbounded coords=jump, scaled ticks=false,\n"
      "  y tick label style={/pgf/number format/fixed}},\n"
      "  eomline/.style={eomblue, thick, mark=none},\n"
      "  eommarks/.style={only marks, mark=*, mark size=1.2pt, eomblue}}\n"
      /* the curves of one figure (Bode plots of one input): distinct
       * colours, then dashes */
      "\\definecolor{eomgreen}{RGB}{39,140,72}\n\\definecolor{eomorange}{RGB}{214,120,20}\n"
      "\\definecolor{eompurple}{RGB}{125,60,152}\n\\definecolor{eomteal}{RGB}{22,150,160}\n"
      "\\definecolor{eombrown}{RGB}{140,86,45}\n\\definecolor{eompink}{RGB}{210,80,150}\n"
      "\\pgfplotscreateplotcyclelist{eomcurves}{{eomblue,thick},{eomred,thick},{eomgreen,thick},"
      "{eomorange,thick},{eompurple,thick},{eomteal,thick},{eombrown,thick},{eompink,thick},"
      "{eomblue,thick,dashed},{eomred,thick,dashed},{eomgreen,thick,dashed},"
      "{eomorange,thick,dashed},{eompurple,thick,dashed},{eomteal,thick,dashed},"
      "{eombrown,thick,dashed},{eompink,thick,dashed}}\n"
      /* the branches of a sweep: the same eight colours, by branch number
       * modulo 8 (point meta), one colour per bin */
      "\\pgfplotsset{eombranches/.style={scatter, only marks, mark=*, mark size=1.2pt,\n"
      "  scatter/use mapped color={draw=mapped color, fill=mapped color},\n"
      "  point meta min=0, point meta max=8, colormap access=piecewise const,\n"
      "  colormap={eomeight}{rgb255=(31,84,153) rgb255=(192,57,43) rgb255=(39,140,72)\n"
      "  rgb255=(214,120,20) rgb255=(125,60,152) rgb255=(22,150,160) rgb255=(140,86,45)\n"
      "  rgb255=(210,80,150)}}}\n"
      /* the gain maps' colours: report_sweep.c paints them the same */
      "\\pgfplotsset{colormap={eommap}{rgb255=(68,1,84) rgb255=(59,82,139) rgb255=(33,145,140) "
      "rgb255=(94,201,98) rgb255=(253,231,37)}}\n"
      /* a heading never ends a page: it starts a new one unless this much
       * is left below it (needspace's rule, written here: needspace is
       * not in texlive-latex-recommended) */
      "\\makeatletter\n\\newcommand{\\eomneed}[1]{\\par\\begingroup\\dimen@=\\pagegoal"
      "\\advance\\dimen@ by -\\pagetotal\n"
      "  \\ifdim\\dimen@<#1\\relax\\ifdim\\pagegoal<\\maxdimen\\newpage\\fi\\fi\\endgroup}\n"
      "\\makeatother\n"
      "\\let\\eomsection\\section\\renewcommand{\\section}{\\eomneed{12\\baselineskip}\\eomsection}\n"
      "\\let\\eomsubsection\\subsection"
      "\\renewcommand{\\subsection}{\\eomneed{9\\baselineskip}\\eomsubsection}\n"
      "\\hypersetup{pdftitle={");
    tb_plain(&r->tex, name);
    T("}, pdfcreator={libeom-report}}\n"
      "\\pagestyle{fancy}\n\\fancyhf{}\n\\fancyhead[L]{\\small\\scshape ");
    ESC(name);
    T("}\n\\fancyhead[R]{\\small\\thepage}\n"
      "\\fancyfoot[L]{\\footnotesize\\color{eomgrey}Linearised equations of motion}\n"
      "\\fancyfoot[R]{\\footnotesize\\color{eomgrey}libeom ");
    T(eom_version_string());
    T("}\n\\renewcommand{\\headrulewidth}{0.4pt}\n\n\\begin{document}\n\n"
      "\\begin{titlepage}\n\\centering\n\\vspace*{0.22\\textheight}\n"
      "{\\Huge\\bfseries ");
    if (r->o.title)
        ESC(r->o.title);
    else
        ESC(name);
    T("\\par}\n\\vspace{1.2em}\n{\\color{eomblue}\\rule{0.6\\textwidth}{1pt}\\par}\n"
      "\\vspace{1.2em}\n{\\Large ");
    T(subtitle);
    T("\\par}\n\\vspace{3em}\n");
    if (r->o.author) {
        T("{\\large ");
        ESC(r->o.author);
        T("\\par}\n\\vspace{1em}\n");
    }
    T("{\\large ");
    T(r->o.date ? r->o.date : "\\today");
    T("\\par}\n\\vfill\n{\\small\\color{eomgrey} Generated by libeom ");
    T(eom_version_string());
    T(", a rebuild of the EoM software (University of Windsor)\\par}\n"
      "\\end{titlepage}\n\n\\tableofcontents\n\\listoffigures\n\\listoftables\n\\clearpage\n\n");
}

/* ---- eigenvalues and modes ----------------------------------------------- */

/* Is eigenvalue k the second member (Im < 0) of a conjugate pair? */
int rep_is_conjugate(const double *e, int k)
{
    return k > 0 && e[2 * k + 1] < 0.0 && e[2 * k - 2] == e[2 * k] && e[2 * k - 1] == -e[2 * k + 1];
}

/* The number of eigenvalue k, as the VRML files, the terminal and
 * results.json count them (k + 1, the position in the eigenvalue list);
 * "3, 4" for a pair listed once. */
void rep_mode_label(rep *r, const double *e, int n, int k)
{
    if (k + 1 < n && rep_is_conjugate(e, k + 1))
        tb_printf(&r->tex, "%d,\\,%d", k + 1, k + 2);
    else
        tb_printf(&r->tex, "%d", k + 1);
}

void rep_eigen_number(rep *r, const double *e, int k)
{
    NUM(e[2 * k]);
    if (e[2 * k + 1] != 0.0) {
        T(" $\\pm$ ");
        NUM(fabs(e[2 * k + 1]));
        T("\\,$i$");
    }
}

void rep_warnings_section(rep *r, const eom_result *res)
{
    int n = res ? eom_result_warning_count(res) : 0;
    if (!n)
        return;
    T("\\section{Warnings}\n\n\\begin{itemize}\n");
    for (int i = 0; i < n; i++) {
        T("\\item ");
        ESC(eom_result_warning(res, i));
        T("\n");
    }
    T("\\end{itemize}\n\n");
}

/* ---- entry points --------------------------------------------------------- */

static void eom_report_options_defaults(eom_report_options *opts)
{
    memset(opts, 0, sizeof *opts);
    opts->struct_size = sizeof *opts;
    opts->sections = EOM_REPORT_ALL;
    opts->digits = 6;
}

EOMI_DEFINE_OPTIONS_INIT(eom_report_options, eom_report_options, sections, reserved_size)

int rep_start(rep *r, const char *dir, const eom_system *sys, const eom_report_options *opts,
              char *errbuf, size_t errsize)
{
    memset(r, 0, sizeof *r);
    r->errbuf = errbuf;
    r->errsize = errsize;
    if (errbuf && errsize)
        errbuf[0] = '\0';
    eom_report_options_defaults(&r->o);
    tb_init(&r->tex); /* the callers free it also when the start fails */
    char why[256];
    if (opts && eomi_struct_read(&r->o, sizeof r->o, opts,
                                 EOMI_SIZE_THROUGH(eom_report_options, sections),
                                 "eom_report_options", why, sizeof why)) {
        rep_fail(r, EOM_ERR_ARGUMENT, "%s%s", why, NULL);
        return r->status;
    }
    if (r->o.digits < 1 || r->o.digits > 17)
        r->o.digits = 6;
    r->dir = dir;
    r->sys = sys;
    if (!dir || !dir[0]) {
        rep_fail(r, EOM_ERR_ARGUMENT, "no output folder given%s%s", NULL, NULL);
        return r->status;
    }
    return EOM_OK;
}

int rep_finish(rep *r)
{
    T("\\end{document}\n");
    rep_write_file(r, "report.tex", &r->tex);
    tb_free(&r->tex);
    return r->status;
}

/* The sections index the analysis's arrays (frequency response, modes,
 * gains) by the result's sizes: an must be an analysis of res (of its
 * state space, or of a reduced form with the same inputs, outputs and
 * coordinates).  Fails r otherwise. */
int rep_check_analysis_of(rep *r, const eom_result *res, const eom_analysis *an)
{
    static const eom_dimension dims[3] = {EOM_DIM_INPUTS, EOM_DIM_OUTPUTS, EOM_DIM_COORDINATES};
    static const char *const what[3] = {"inputs", "outputs", "body coordinates"};
    for (int k = 0; k < 3; k++) {
        int na = eom_analysis_dimension(an, dims[k]), nr = eom_result_dimension(res, dims[k]);
        if (na == nr || (dims[k] == EOM_DIM_COORDINATES && na == 0))
            continue; /* no coordinates: no mode shapes to index */
        char msg[160];
        eomb_snprintf(msg, sizeof msg, "the analysis does not belong to the result (%d %s, "
                      "not %d)", na, what[k], nr);
        rep_fail(r, EOM_ERR_ARGUMENT, "%s%s", msg, NULL);
        return r->status;
    }
    return EOM_OK;
}

/* ---- helpers exported for callers and tests ------------------------------- */

int eom_report_format_number(double x, int digits, char *buf, size_t size)
{
    char tmp[64];
    int n = rep_format_plain(x, digits, tmp, sizeof tmp);
    if (buf && size)
        snprintf(buf, size, "%s", tmp);
    return n;
}

size_t eom_report_escape(const char *text, char *buf, size_t size)
{
    texbuf b;
    tb_init(&b);
    tb_escape(&b, text ? text : "");
    size_t n = b.n;
    if (buf && size) {
        size_t k = n < size - 1 ? n : size - 1;
        if (k)
            memcpy(buf, b.p, k);
        buf[k] = '\0';
    }
    tb_free(&b);
    return n;
}
