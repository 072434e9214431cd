/* libeom analysis: C wrappers of the SLICOT routines used (Fortran calling
 * conventions stay inside slicot.c).  Each wrapper takes its workspace from
 * the allocator, returns EOM_OK, EOM_ERR_NOMEM or EOM_ERR_NUMERICAL (with
 * the routine's INFO in *info when not NULL), and checks its arguments so
 * that SLICOT's XERBLA is never reached.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#ifndef EOM_ANALYSIS_SLICOT_H
#define EOM_ANALYSIS_SLICOT_H

#include "base/alloc.h"

/* TG01FD with COMPQ = 'N', COMPZ = 'I', JOBA = 'R' on the n x n descriptor
 * system (A, E, B, C): overwritten with Q'AZ, Q'EZ, Q'B, CZ; Z (n x n) out. */
int eoma_tg01fd(const eomi_allocator *al, int n, int m, int p, double *A, double *E,
                double *B, double *C, double *Z, double tol, int *ranke, int *rnka22);

/* TB01PD with JOB = 'M', EQUIL = 'S'.  A n x n (lda n), B n x max(m, p)
 * (ldb n), C max(1, m, p) x n (ldc = max(1, m, p)) as SLICOT requires;
 * the minimal order in *nr. */
int eoma_tb01pd(const eomi_allocator *al, int n, int m, int p, double *A, double *B, int ldb,
                double *C, int ldc, double tol, int *nr);

/* TB01ID: A, B, C (lda = ldb = n, ldc >= max(1, p)) balanced in place by a
 * diagonal similarity of powers of 2 (scale: n values); job "A" balances
 * [A B; C 0], "N" A alone (B and C follow the similarity all the same). */
int eoma_tb01id(const char *job, int n, int m, int p, double *A, double *B, double *C, int ldc,
                double *scale);

/* AB08ND with EQUIL = 'N' and the relative rank tolerance tol on (A, B,
 * C, D) (lda = ldb = n, ldc = ldd = p): the regular pencil (af, bf) of
 * order *nu (leading dimensions n + m and n + p; af (n + m) x (n +
 * min(m, p)), bf (n + p) x (n + m)) whose generalised eigenvalues are the
 * finite invariant zeros, and *ninf the infinite zeros (with
 * multiplicity). */
int eoma_ab08nd(const eomi_allocator *al, int n, int m, int p, const double *A, const double *B,
                const double *C, const double *D, double tol, double *af, double *bf, int *nu,
                int *ninf);

/* Hankel singular values of the stable part (Re l < -sqrt(eps) 4^j, 4^j
 * nearest ||A||_1: slicot.c, time_scale) of
 * (A, B, C) (copies taken); hsv has room for n values; *ns the count. */
int eoma_ab13ad(const eomi_allocator *al, int n, int m, int p, const double *A,
                const double *B, const double *C, double alpha, double *hsv, int *ns,
                int *info);

/* MB05ND: F = exp(A delta) and (when H is not NULL) H = int_0^delta
 * exp(A s) ds, both n x n (ld n), by Pade with scaling and squaring to
 * the accuracy eps; by the Taylor series of both (exact to round-off)
 * when ||A delta||_1 <= 2^-6, where MB05ND's integral has a relative
 * error near eps / ||A delta|| (slicot.c, SHORT_STEP_NORM). */
int eoma_mb05nd(const eomi_allocator *al, int n, double delta, const double *A, double *F,
                double *H);

#endif
