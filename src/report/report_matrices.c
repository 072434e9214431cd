/* libeom-report: the appendix "Matrices of the equations": M, C, K of the
 * second-order form where the descriptor system has it, and A, B, C, D, E
 * with their state, input and output labels, for models of at most
 * MATRIX_MAX_STATES states.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#define _POSIX_C_SOURCE 200809L

#include "report_internal.h"

#include <math.h>
#include <stdlib.h>

/* Larger models: a page of numbers nobody reads (statespaces.json holds
 * them). */
#define MATRIX_MAX_STATES 12
/* Columns per block: a 12-state matrix is printed in two blocks that fit
 * the text width. */
#define MATRIX_COLS 8
/* Significant digits of the entries: enough to recognise a number, few
 * enough for eight columns. */
#define MATRIX_DIGITS 4

/* The label of state i: the one place the report names states. */
static void state_label(rep *r, const eom_result *res, int i)
{
    const char *name = eom_result_state_name(res, i);
    if (name && *name)
        ESC(name); /* a model's text: escaped like every other name */
    else
        tb_printf(&r->tex, "$x_{%d}$", i + 1);
}

typedef enum label_kind { LABEL_STATE, LABEL_INPUT, LABEL_OUTPUT } label_kind;

/* Label i of kind k; offset is added to a state's index (the velocity
 * rows of M, C, K are states dof + i). */
static void label(rep *r, const eom_result *res, label_kind k, int i, int offset)
{
    if (k == LABEL_STATE)
        state_label(r, res, i + offset);
    else
        ESC(k == LABEL_INPUT ? eom_result_input_name(res, i) : eom_result_output_name(res, i));
}

/* One labelled matrix: the rows x cols block of a column-major matrix m
 * (leading dimension ld) at (r0, c0), times sign; entries below 1e-9 of
 * its largest magnitude (round-off of a zero) shown as 0. */
typedef struct matrix_view {
    const char *caption;
    const double *m;
    int ld, r0, c0, rows, cols;
    double sign;
    label_kind row_kind, col_kind;
    int row_offset, col_offset;
} matrix_view;

static double entry(const matrix_view *v, int i, int j)
{
    return v->sign * v->m[(size_t)(v->r0 + i) + (size_t)(v->c0 + j) * v->ld];
}

static void matrix_block(rep *r, const eom_result *res, const matrix_view *v, int j0, int j1,
                         double big)
{
    texbuf spec, head;
    tb_init(&spec);
    tb_init(&head);
    tb_puts(&spec, "@{}l");
    for (int j = j0; j < j1; j++)
        tb_puts(&spec, "r");
    tb_puts(&spec, "@{}");
    /* the header through the report's own writers, into a buffer */
    texbuf doc = r->tex;
    r->tex = head;
    for (int j = j0; j < j1; j++) {
        T(" & ");
        label(r, res, v->col_kind, j, v->col_offset);
    }
    head = r->tex;
    r->tex = doc;
    char caption[160];
    if (j0 == 0 && j1 == v->cols)
        snprintf(caption, sizeof caption, "%s", v->caption);
    else
        snprintf(caption, sizeof caption, "%s, columns %d to %d", v->caption, j0 + 1, j1);
    rep_table_begin(r, spec.oom ? "l" : spec.p, caption, head.oom ? "" : head.p);
    r->tex.oom |= spec.oom | head.oom;
    tb_free(&spec);
    tb_free(&head);
    for (int i = 0; i < v->rows; i++) {
        label(r, res, v->row_kind, i, v->row_offset);
        for (int j = j0; j < j1; j++) {
            double x = entry(v, i, j);
            T(" & ");
            tb_number(&r->tex, fabs(x) <= 1e-9 * big ? 0.0 : x, MATRIX_DIGITS);
        }
        T("\\\\\n");
    }
    rep_table_end(r);
}

static void matrix_table(rep *r, const eom_result *res, const matrix_view *v)
{
    if (!v->m || v->rows <= 0 || v->cols <= 0)
        return;
    double big = 0.0;
    for (int i = 0; i < v->rows; i++)
        for (int j = 0; j < v->cols; j++)
            big = fmax(big, fabs(entry(v, i, j)));
    for (int j0 = 0; j0 < v->cols; j0 += MATRIX_COLS)
        matrix_block(r, res, v, j0, j0 + MATRIX_COLS < v->cols ? j0 + MATRIX_COLS : v->cols,
                     big);
}

/* Is the dof x dof block of E (n x n) at (r0, c0) the identity
 * (is_identity) or zero? */
static int block_is(const double *E, int n, int r0, int c0, int dof, int is_identity)
{
    for (int i = 0; i < dof; i++)
        for (int j = 0; j < dof; j++)
            if (E[(size_t)(r0 + i) + (size_t)(c0 + j) * n] != (is_identity && i == j ? 1.0 : 0.0))
                return 0;
    return 1;
}

/* The second-order form M w' = -K q - C w + ..., read from the descriptor
 * system when its states are [q; w; ...] with E = [I 0; 0 M] and q' = w
 * (the kinematic rows of A are [. I]): no nonholonomic constraints (as many
 * velocities as coordinates) and E and A of that shape.  Returns dof, or 0
 * when the form is not there. */
static int second_order_dof(const eom_result *res, const double *A, const double *E, int n)
{
    int dof = eom_result_dimension(res, EOM_DIM_DOF);
    if (eom_result_dimension(res, EOM_DIM_NH_CONSTRAINTS) != 0 || dof <= 0 || 2 * dof > n ||
        !E || !A)
        return 0;
    if (!block_is(E, n, 0, 0, dof, 1) || !block_is(E, n, 0, dof, dof, 0) ||
        !block_is(E, n, dof, 0, dof, 0) || !block_is(A, n, 0, dof, dof, 1))
        return 0;
    return dof;
}

static void second_order_tables(rep *r, const eom_result *res, const double *A, const double *E,
                                int n)
{
    int dof = second_order_dof(res, A, E, n);
    if (!dof) {
        T("The descriptor system has no second-order form $M\\ddot q + C\\dot q + K q$ to "
          "read off (nonholonomic constraints, or states that are not coordinates and their "
          "velocities): only its state-space matrices are shown.\n\n");
        return;
    }
    tb_printf(&r->tex, "On the first %d state%s (the independent coordinates $q$) and the "
              "next %d (their velocities $w$), $E = \\mathrm{diag}(I, M)$ and the velocity rows "
              "of $A$ are $[-K\\ \\ {-C}]$, which gives the mass, damping and stiffness "
              "matrices (damping includes the gyroscopic terms, stiffness the tangent stiffness "
              "of the preloads).\n\n", dof, dof == 1 ? "" : "s", dof);
    matrix_view m = {"Mass matrix $M$", E, n, dof, dof, dof, dof, 1.0,
                     LABEL_STATE, LABEL_STATE, dof, dof};
    matrix_table(r, res, &m);
    matrix_view c = {"Damping matrix $C$", A, n, dof, dof, dof, dof, -1.0,
                     LABEL_STATE, LABEL_STATE, dof, dof};
    matrix_table(r, res, &c);
    matrix_view k = {"Stiffness matrix $K$", A, n, dof, 0, dof, dof, -1.0,
                     LABEL_STATE, LABEL_STATE, dof, 0};
    matrix_table(r, res, &k);
}

void rep_matrices_appendix(rep *r, const eom_result *res)
{
    int n = eom_result_dimension(res, EOM_DIM_STATES);
    int ni = eom_result_dimension(res, EOM_DIM_INPUTS), no = eom_result_dimension(res, EOM_DIM_OUTPUTS);
    /* a page of its own, unless it is only the sentence of a large model */
    T(n > MATRIX_MAX_STATES ? "\\appendix\n" : "\\clearpage\n\\appendix\n");
    T("\\section{Matrices of the equations}\n\n");
    if (n > MATRIX_MAX_STATES) {
        tb_printf(&r->tex, "The system has %d states, more than the %d whose matrices this "
                  "report prints; statespaces.json of the run holds them.\n\n", n,
                  MATRIX_MAX_STATES);
        return;
    }
    tb_printf(&r->tex, "The descriptor system $E\\dot x = A x + B u$, $y = C x + D u$ with "
              "%d state%s $x$, %d input%s $u$ and %d output%s $y$, its entries with %d "
              "significant digits (round-off below $10^{-9}$ of a matrix's largest entry is "
              "shown as 0).\n\n", n, n == 1 ? "" : "s", ni, ni == 1 ? "" : "s", no,
              no == 1 ? "" : "s", MATRIX_DIGITS);
    const double *A = eom_result_matrix(res, EOM_A, NULL, NULL);
    const double *E = eom_result_matrix(res, EOM_E, NULL, NULL);
    second_order_tables(r, res, A, E, n);
    const matrix_view views[5] = {
        {"Matrix $A$ (states $\\times$ states)", A, n, 0, 0, n, n, 1.0, LABEL_STATE, LABEL_STATE, 0, 0},
        {"Matrix $B$ (states $\\times$ inputs)", eom_result_matrix(res, EOM_B, NULL, NULL), n, 0,
         0, n, ni, 1.0, LABEL_STATE, LABEL_INPUT, 0, 0},
        {"Matrix $C$ (outputs $\\times$ states)", eom_result_matrix(res, EOM_C, NULL, NULL), no,
         0, 0, no, n, 1.0, LABEL_OUTPUT, LABEL_STATE, 0, 0},
        {"Matrix $D$ (outputs $\\times$ inputs)", eom_result_matrix(res, EOM_D, NULL, NULL), no,
         0, 0, no, ni, 1.0, LABEL_OUTPUT, LABEL_INPUT, 0, 0},
        {"Matrix $E$ (states $\\times$ states)", E, n, 0, 0, n, n, 1.0, LABEL_STATE, LABEL_STATE, 0, 0},
    };
    for (int k = 0; k < 5; k++)
        matrix_table(r, res, &views[k]);
}
