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

/* AB08ND + DGGEV: finite invariant zeros of (A, B, C, D) (all n-leading,
 * lda = n, ldb = n, ldc = p, ldd = p).  *z gets 2 * *nz doubles (re, im),
 * allocated with al. */
int eoma_zeros(const eomi_allocator *al, int n, int m, int p, const double *A, const double *B,
               const double *C, const double *D, double **z, int *nz);

/* Hankel singular values of the stable part (Re l < -sqrt(eps)) of
 * (A, B, C) (copies taken); hsv has room for n values; *ns the count. */
int eoma_ab13ad(const eomi_allocator *al, int n, int m, int p, const double *A,
                const double *B, const double *C, double alpha, double *hsv, int *ns,
                int *info);

#endif
