/* libeom analysis: private declarations of the analysis layer.
 * SPDX-License-Identifier: GPL-2.0-or-later
 *
 * This layer uses only the public API (eom.h), linalg/la.h and base/alloc.h.
 */
#ifndef EOM_ANALYSIS_INTERNAL_H
#define EOM_ANALYSIS_INTERNAL_H

#include <lapacke.h>

#include "base/alloc.h"
#include "eom/eom_analysis.h"

struct eom_ss {
    eomi_allocator alloc;
    int n, m, p, ncoord;
    int is_explicit; /* E == I exactly */
    double *A, *B, *C, *D, *E, *PHI; /* PHI NULL when unknown */
    char **input_names, **output_names; /* NULL or m / p strings */
    char **state_names; /* NULL or n strings */
};

/* The explicit form ex of ss (x = diag(D) T x1 + U u, T n x r, D n
 * powers of 2, U n x m) in r of ss's own named states when they determine
 * it (explicit_states.c); ex is left as it is (no state names) otherwise. */
int eoma_keep_states(const eom_ss *ss, eom_ss *ex, const double *T, const double *D,
                     const double *U);

/* Joint row and column equilibration of the pencil (A, E) (n x n) by
 * powers of 2 (eigen.c): (A, E) := diag(f) (A, E) diag(g); rows and cols,
 * when not NULL, are multiplied by f and g; work holds n doubles. */
void eoma_equilibrate_pencil(int n, double *A, double *E, double *rows, double *cols,
                             double *work);

/* The same equivalence steered by E: E's rows and columns equilibrated by
 * E alone, A balanced on E's identity lines (row and column i of E zero
 * but for E(i, i)) by a similarity that keeps E, then the rows and
 * columns where E is zero (the algebraic ones) by A.  E's rank is a
 * property of E alone; this scaling lets the rank test of E see it where
 * the joint one holds E's rows at the size of an algebraic column's
 * entries, and keeps TG01FD's row mixing from putting stiffnesses'
 * round-off into kinematic rows (eom_ss_explicit, src/analysis/ss.c). */
void eoma_equilibrate_by_e(int n, double *A, double *E, double *rows, double *cols,
                           double *work);

/* How a pencil is equilibrated: one of the two above. */
typedef void (*pencil_equilibrator)(int n, double *A, double *E, double *rows, double *cols,
                                    double *work);

/* (A, E) := (2^k diag(rows) A diag(cols), diag(rows) E diag(cols)): the
 * rows and columns equilibrated, then the time scaled by 2^k so that A
 * and E have about the same Frobenius norm (Ruiz balances rows and
 * columns of A and E together, and cannot see the smaller of the two),
 * then equilibrated again.  rows and cols (n each) get the factors
 * (starting from 1); work holds n doubles.  Returns k: the pencil's
 * eigenvalues are 2^k times those of the one given. */
int eoma_equilibrate_timed(int n, pencil_equilibrator equilibrate, double *A, double *E,
                           double *rows, double *cols, double *work);

/* How many binary orders of magnitude the largest moduli of the n x n E's
 * nonzero rows, or of its nonzero columns, span (whichever more; 0 for a
 * zero E), leaving out the lines that are round-off in E0 (E before its
 * equilibration; NULL: none): a row (column) whose largest modulus is at
 * most n eps of the largest of a column (row) it has a nonzero in.  Such
 * a line is a massless motion's in a mass matrix formed in orthonormal
 * states, and the equilibration by E alone would blow it up to the size
 * of the masses (docs/analysis.md).  work: 2n doubles.  Above EOMA_JOINT_SPREAD_MAX after the joint equilibration,
 * that equilibration is not trusted alone: TG01FD's backward error, eps
 * times the norm of E, is then more than 2^16 eps of E's smallest rows,
 * and the Wong steps' rank decisions see E's small rows as round-off
 * (docs/analysis.md; the model files reach 2^8.8). */
int eoma_spread_exponent(int n, const double *E, const double *E0, double *work);
#define EOMA_JOINT_SPREAD_MAX 16

/* eom_eigen_property values */
#define EOMA_NPROP 5

struct eom_analysis {
    eomi_allocator alloc;
    char errmsg[256]; /* set while eom_analyse runs, then read-only */
    int status[7]; /* per EOM_ANALYSE_* bit */
    eom_ss *expl, *minimal;
    /* sizes of the analysed system (eom_analysis_dimension) */
    int sys_states, sys_inputs, sys_outputs, sys_coords;
    int neig, nstruct;
    double *eig;      /* 2 * neig */
    double *prop[EOMA_NPROP]; /* neig each, by eom_eigen_property */
    int ncoord, nbody;
    double *modes;    /* 2 * ncoord * neig */
    double *centres;  /* 6 * nbody * neig */
    /* eigenvalues of the deflated part (no structural zeros), unsorted
     * order of LAPACK, for root tracking */
    int ntrack;
    double *track;    /* 2 * ntrack, real parts as computed (not snapped) */
    char *track_marginal; /* ntrack: 1 when reported with real part 0 */
    int nzero, nzero_inf, nzero_dropped; /* kept, infinite, ill-determined */
    double *zeros;
    double *gain;     /* p x m */
    int gain_rows, gain_cols;
    int nhsv;
    double *hsv;
    int nfreq;
    double *freq, *fresp;
    int ntime;
    double *times, *impulse, *step;
};

/* The larger of x and y, inline: libm's fmax, a call, took 2.5% of an
 * analysis point's time in the equilibration loops.  NaN convention: a
 * NaN x is passed over (y is returned), a NaN y is returned; callers
 * pass the value that may be NaN as x where it is to be ignored. */
static inline double eoma_larger(double x, double y) { return x > y ? x : y; }

/* Default reciprocal-condition bound of the minimal realisation (TB01PD):
 * also the relative accuracy assumed of its matrices by the zeros. */
#define EOMA_MINIMAL_TOL 1e-10

/* Transmission zeros of the minimal realisation mn (zeros.c): *z gets
 * 2 * *nz doubles (exact conjugate pairs, sorted as the eigenvalues),
 * allocated with al; *ninf the infinite zeros, *ndropped the finite ones
 * left out as not distinguishable from infinity at the relative accuracy
 * tol of the data. */
int eoma_zeros(const eomi_allocator *al, const eom_ss *mn, double tol, double **z, int *nz,
               int *ninf, int *ndropped);

/* Brings (A, B, C, D) (lda = ldb = n, ldc >= max(1, p), ldd = p; D may
 * be NULL) in place to a form that does not depend on the units of the
 * states, inputs, outputs and of time (zeros.c): TB01ID on A alone, time
 * scaled by 4^k nearest ||A||_1 (A / 4^k, B and C / 2^k), input columns of
 * [B; D] and output rows of [C D] to norm about 1, TB01ID on the whole,
 * inputs and outputs again.  Every factor is a power of 2, applied entry
 * by entry.  The input j was multiplied by 2^ein[j] (m exponents, held as
 * doubles), output i by 2^eout[i] (p) on top of the 2^-k of B and C:
 * exponents, since the factors of a subnormal column overflow.
 * docs/analysis.md, "Transmission zeros". */
int eoma_scale_unitless(const eomi_allocator *al, int n, int m, int p, double *A, double *B,
                        double *C, int ldc, double *D, double *ein, double *eout, int *k);

/* The caller's analysis options in (NULL: the defaults) read into *o by
 * the rule of base/struct_size.h; EOM_ERR_ARGUMENT with msg saying why. */
int eoma_read_options(const eom_analysis_options *in, eom_analysis_options *o, char *msg,
                      size_t msgsize);

/* LAPACK workspace of the size a workspace query returned, from al: the
 * analysis calls only the LAPACKE _work variants, so that the library never
 * allocates outside its allocator (nor prints LAPACKE's "Not enough
 * memory"). */
double *eoma_work(const eomi_allocator *al, double query, lapack_int *lw);

/* LAPACK's dggev of the n x n pencil (A, E) (both overwritten; leading
 * dimensions lda, lde): alpha in (ar, ai), beta in be, the right vectors
 * into VR (n x n) when want_vectors (VR may be NULL otherwise).  Its
 * workspace comes from al.  EOM_OK, EOM_ERR_NOMEM or EOM_ERR_NUMERICAL. */
int eoma_dggev(const eomi_allocator *al, int n, int want_vectors, double *A, int lda, double *E,
               int lde, double *ar, double *ai, double *be, double *VR);

/* Is alpha/beta a finite generalised eigenvalue?  |beta| must not be tiny
 * relative to |alpha| and to the norms of the pencil. */
int eoma_finite_pair(double ar, double ai, double beta, double norm_a, double norm_b, int n);
/* Sort n complex numbers (interleaved) by modulus, real part, imaginary
 * part descending; stable and deterministic. */
void eoma_sort_complex(double *z, int n);
/* Same, also permuting idx (n ints) alongside. */
void eoma_sort_complex_idx(double *z, int *idx, int n);

/* Are the matrices of (A, E, B, C, D) finite (any NULL or empty one
 * passes; A and E n x n, B n x m, C p x n with leading dimension ldc, D
 * p x m)?  The one check of every SLICOT wrapper (slicot.c): on a NaN or
 * an infinity TB01ID's and TB01PD's scaling loops never end (a NaN norm
 * fails every comparison that stops them), LAPACK's DLASCL under AB13AD's
 * Schur form prints through XERBLA, and TG01FD, AB08ND and MB05ND return
 * INFO = 0 with garbage; the wrappers refuse such input
 * (EOM_ERR_NUMERICAL). */
int eoma_finite_system(int n, int m, int p, const double *A, const double *E,
                       const double *B, const double *C, int ldc, const double *D);
/* 1 when every entry of ss's A, B, C, D and E is finite. */
int eoma_ss_finite(const eom_ss *ss);

/* A new zeroed state space of the given sizes, all matrices allocated
 * (PHI only if ncoord > 0), E zero. */
eom_ss *eoma_ss_new(const eomi_allocator *al, int n, int m, int p, int ncoord);

/* G(j w) = C (j w E - A)^-1 B + D of ss at the angular frequency w by
 * one dense factorisation (discrete.c): M (n x n) and X (n x m) are
 * workspace, piv n; G gets 2 p m doubles (column-major, interleaved), NaN
 * where j w E - A is exactly singular; EOM_ERR_NUMERICAL when G (not
 * singular) is not finite, else EOM_OK. */
int eoma_freq_point(const eom_ss *ss, double w, lapack_complex_double *M,
                    lapack_complex_double *X, lapack_int *piv, double *G);

/* G(j 2 pi f) = D + C (j 2 pi f I - A)^-1 B of the explicit system ex at
 * the nf frequencies freq (Hz) into fresp (2 p m doubles each, complex
 * p x m column-major; NaN where the matrix is exactly singular),
 * through the Hessenberg form of A (freq.c), side_by_side 1: four
 * frequencies at a time while the four copies take at most 4 MiB (0, or
 * a larger system: one frequency at a time, the reference of
 * tests/perf/test_freq_lanes.c; the same bits).  EOM_OK, EOM_ERR_NOMEM or
 * EOM_ERR_NUMERICAL (the reduction failed). */
int eoma_freq_explicit(const eomi_allocator *al, const eom_ss *ex, int nf, const double *freq,
                       double *fresp, int side_by_side);

/* The range rule of the layer (docs/analysis.md, "The edges of the double
 * range"): a factor is a power of 2 applied entry by entry (ldexp), and
 * only where the data leave the middle of the range.  The exponent k of
 * the power of 2 nearest the size big (a largest modulus or a norm) when
 * big lies outside [2^-500, 2^500], else 0 (on such data nothing is
 * scaled and the results keep their bits); a k > 0 is capped so that
 * small (the smallest nonzero modulus scaled, 0 for none) 2^-k stays
 * normal (INFINITY: none): entries 2^-1000 next to 2^1000 are not
 * flushed to zero. */
int eoma_range_exponent(double big, double small);
/* k, capped as above (k > 0 only) so that small 2^-k stays normal: also
 * the cap of a scaling applied inside the range (the stable part of the
 * Hankel singular values, slicot.c). */
int eoma_cap_exponent(int k, double small);
/* ||A 2^-e||_1 of the n x n A, each entry scaled (exact) before it is
 * summed: with e = 64, the norm of an A whose own 1-norm overflows. */
double eoma_norm1_pow2(int n, const double *A, int e);
/* log2 ||A||_1 of the n x n A (-Inf for A = 0), also where the norm
 * itself overflows (entries near DBL_MAX: summed on A 2^-64). */
double eoma_norm1_log2(int n, const double *A);
/* The smaller of small and the smallest nonzero modulus of the m x n
 * matrix M (ld): chained from small = INFINITY. */
double eoma_min_nonzero(int m, int n, const double *M, int ld, double small);

/* The exponent j by which the input block of an augmented exponential
 * exp([A B; 0 0] h) is scaled down (B h 2^-j, the block of the result
 * 2^j times it, exact: a diagonal similarity), given amax = max |A h| and
 * bmax = max |B h|: 0 unless bmax exceeds 2^30 max(amax, 1), where
 * scaling and squaring would square exp(A h / 2^s), rounded to I, away.
 * Inside [2^-500, 2^500] too, on purpose (not the range rule): MB05ND's
 * error grows with the squarings B h asks for (exp([-1 1e10; 0 0]) came
 * out 3e-9 off unscaled, to round-off scaled). */
int eoma_input_block_exponent(double amax, double bmax);

/* Matrix exponential of the n x n matrix A (scaling and squaring, [6/6]
 * Pade), into X: EOM_ERR_NUMERICAL when A or X is not finite. */
int eoma_expm(const eomi_allocator *al, int n, const double *A, double *X);

/* Eigen part of eom_analyse (eigen.c): fills eig, prop, modes, centres,
 * track from the explicit state space ex; the number of structural zeros
 * is decided on the descriptor pencil of ss, of which ex is the explicit
 * form. */
int eoma_eigen(eom_analysis *an, const eom_ss *ex, const eom_ss *ss,
               const eom_analysis_options *o);
/* The same from the descriptor pencil directly (DGGEV), when no explicit
 * form exists. */
int eoma_eigen_pencil(eom_analysis *an, const eom_ss *ss, const eom_analysis_options *o);

#endif
