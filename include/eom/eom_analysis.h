/* libeom: linear analysis of the linearised equations of motion.
 *
 * Copyright (C) 2026 the libeom developers.
 * SPDX-License-Identifier: GPL-2.0-or-later
 *
 * The conventions of eom.h hold here: status codes, opaque handles with
 * create/free pairs (free(NULL) is a no-op), column-major matrices with
 * their dimensions, borrowed pointers valid until their handle is freed,
 * no printing, no global state (separate handles may be used from separate
 * threads at the same time).  Complex numbers are stored as interleaved
 * (re, im) pairs of doubles.  docs/analysis.md describes the methods and
 * every tolerance.
 *
 * Three handles:
 *   eom_ss        a state space E x' = A x + B u, y = C x + D u (E may be
 *                 singular), with the body-motion map PHI when known;
 *   eom_analysis  everything computed for one state space: eigenvalues,
 *                 modes, explicit and minimal realisations, zeros, gains,
 *                 Hankel singular values, frequency and time responses;
 *   eom_sweep     a parameter sweep: one result and analysis per value,
 *                 and the stability boundaries between them.
 */
#ifndef EOM_ANALYSIS_H
#define EOM_ANALYSIS_H

#include "eom.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- State spaces ------------------------------------------------------- */

typedef struct eom_ss eom_ss;

/* A copy of the state space of res (A, B, C, D, E, PHI and the input and
 * output names).  *out is owned by the caller (eom_ss_free). */
EOM_API int eom_ss_from_result(const eom_result *res, eom_ss **out);

/* A state space from raw column-major matrices (copied): A, E n x n, B n x m,
 * C p x n, D p x m, PHI ncoord x n.  E == NULL means the identity; B, C, D
 * may be NULL when their size is 0, D == NULL means zero; PHI may be NULL
 * (ncoord is then ignored: no mode shapes).  ncoord is 6 per body. */
EOM_API int eom_ss_from_matrices(int n, int m, int p, const double *A, const double *B,
                                 const double *C, const double *D, const double *E,
                                 int ncoord, const double *PHI, eom_ss **out);
EOM_API void eom_ss_free(eom_ss *ss);

/* EOM_DIM_STATES, EOM_DIM_INPUTS, EOM_DIM_OUTPUTS, EOM_DIM_COORDINATES (rows
 * of PHI, 0 without) and EOM_DIM_BODIES (coordinates / 6); -1 otherwise. */
EOM_API int eom_ss_dimension(const eom_ss *ss, eom_dimension which);
/* Borrowed matrix (EOM_A ... EOM_PHI) and its dimensions; E is stored even
 * when it is the identity.  PHI is NULL when not known. */
EOM_API const double *eom_ss_matrix(const eom_ss *ss, eom_matrix which, int *rows, int *cols);
/* 1 when E is exactly the identity (an explicit state space), else 0. */
EOM_API int eom_ss_is_explicit(const eom_ss *ss);
/* The name of state index (borrowed; eom_result_state_name for a state
 * space from a result, kept by eom_ss_explicit when it can keep the
 * states), or NULL: out of range, or the states have no names (from
 * matrices, a minimal realisation, an explicit form in mixed states). */
EOM_API const char *eom_ss_state_name(const eom_ss *ss, int index);

/* The explicit state space x1' = A x1 + B u, y = C x1 + D u of a descriptor
 * system: orthogonal reduction of E (SLICOT TG01FD, on the pencil
 * equilibrated by powers of 2 so that units do not matter) and elimination
 * of the algebraic states, which must be determined by the equations
 * (index 1: the massless bodies and the input states of EoM).  PHI follows
 * (body motions per explicit state).  tol: relative rank tolerance for E
 * and the algebraic block (of the equilibrated pencil), 0 for the default
 * (n^2 eps).  EOM_ERR_UNSUPPORTED for a pencil of index above 1 (algebraic
 * states not determined).  When the states are named and r of them that
 * do not depend on u determine the explicit states, those become its
 * states (the similarity Ts Ae Ts^-1, docs/analysis.md), named as before:
 * the positions and velocities of a linearised model, its input states
 * eliminated. */
EOM_API int eom_ss_explicit(const eom_ss *ss, double tol, eom_ss **out);

/* A minimal (controllable and observable) realisation of the explicit form
 * of ss (SLICOT TB01PD with scaling).  tol: the reciprocal-condition bound
 * of the rank decisions, 0 for the default 1e-10.  The states have no body
 * meaning: PHI is dropped. */
EOM_API int eom_ss_minimal(const eom_ss *ss, double tol, eom_ss **out);

/* ---- Discretisation, simulation, frequency response (discrete.c) ------- */

/* These work on the explicit form of ss: ss itself when E is the identity,
 * else eom_ss_explicit(ss, 0, ...), whose states x0 and x then refer to
 * (nx = its EOM_DIM_STATES; EOM_ERR_UNSUPPORTED when it does not exist).
 * errbuf (may be NULL) receives the message of a failure, naming the
 * argument at fault.  docs/analysis.md, "Discretisation and simulation". */
typedef enum eom_discretisation {
    EOM_DISCRETE_ZOH = 0,   /* zero-order hold: exp(A dt), int_0^dt exp(A s) ds B */
    EOM_DISCRETE_TUSTIN = 1 /* bilinear (trapezoidal) rule, no prewarping */
} eom_discretisation;

/* The discrete system x[k+1] = Ad x[k] + Bd u[k], y[k] = Cd x[k] + Dd u[k]
 * of the explicit form of ss, sampled every dt > 0 seconds (finite).  *out
 * (E the identity, PHI and names of the explicit form) is owned by the
 * caller (eom_ss_free). */
EOM_API int eom_ss_discretise(const eom_ss *ss, double dt, eom_discretisation method,
                              eom_ss **out, char *errbuf, size_t errsize);

/* The response to the input samples u (m x nt, column k the input at time
 * t[k]; NULL when m == 0) from the state x0 (nx values; NULL: zero) at
 * t[0], times t strictly increasing (nt >= 1, any spacing).  Exact (to
 * round-off) for an input linear between the samples (first-order hold):
 * each step is the exponential of the augmented matrix
 * [A B 0; 0 0 I/h; 0 0 0] h (SLICOT MB05ND).  y (p x nt) gets the outputs,
 * x (nx x nt, or NULL) the states, both caller-allocated, column k at t[k]. */
EOM_API int eom_ss_simulate(const eom_ss *ss, int nt, const double *t, const double *u,
                            const double *x0, double *y, double *x, char *errbuf,
                            size_t errsize);

/* G(j w) = C (j w E - A)^-1 B + D at the nw angular frequencies w (rad/s,
 * finite, any order and sign), from the descriptor form (LAPACK ZGESV; E
 * may be singular).  G (caller-allocated, 2 * p * m * nw doubles) gets
 * entry (i, j) at w[k] as the complex number at index
 * 2 * (i + j * p + k * p * m), the layout of eom_analysis_freq_response;
 * NaN where j w E - A is exactly singular (a pole on the axis);
 * EOM_ERR_NUMERICAL when G leaves the double range. */
EOM_API int eom_ss_freqresp(const eom_ss *ss, int nw, const double *w, double *G, char *errbuf,
                            size_t errsize);

/* ---- Analysis ----------------------------------------------------------- */

/* What eom_analyse computes (eigenvalues always). */
#define EOM_ANALYSE_MODES 0x01     /* mode shapes and centres of rotation */
#define EOM_ANALYSE_MINIMAL 0x02   /* minimal realisation */
#define EOM_ANALYSE_ZEROS 0x04     /* transmission zeros (needs MINIMAL) */
#define EOM_ANALYSE_GAIN 0x08      /* steady-state gain (needs MINIMAL) */
#define EOM_ANALYSE_HSV 0x10       /* Hankel singular values (needs MINIMAL) */
#define EOM_ANALYSE_FREQUENCY 0x20 /* frequency response */
#define EOM_ANALYSE_TIME 0x40      /* impulse and step responses */
#define EOM_ANALYSE_ALL 0x7f

typedef struct eom_analysis_options {
    size_t struct_size;   /* sizeof, set by eom_analysis_options_init */
    unsigned flags;       /* EOM_ANALYSE_* (default EOM_ANALYSE_ALL) */
    double rank_tol;      /* explicit form (eom_ss_explicit), 0: default */
    double minimal_tol;   /* minimal realisation (eom_ss_minimal), 0: default */
    double deflation_tol; /* structural zero eigenvalues: a singular value of
                             the balanced block of the explicit A at most
                             deflation_tol * its largest is structural
                             (0, the default: 1e4 n eps; docs/analysis.md) */
    int max_structural;   /* at most this many structural zeros (-1: no
                             limit, the default; sweeps set it) */
    int nfreq;            /* frequency grid points; 0: 100 per decade */
    const double *freq_hz;/* the grid itself (nfreq values, Hz), or NULL:
                             chosen from the eigenvalues */
    double fmin_hz, fmax_hz; /* grid limits when freq_hz is NULL; 0: chosen */
    int ntime;            /* time points; 0: chosen (at most 2001) */
    double tmax;          /* time span (s); 0: chosen from the eigenvalues */
} eom_analysis_options;

/* Defaults; sets struct_size to sizeof *opts as the caller was compiled
 * (a macro over eom_analysis_options_init_size, which writes only that
 * many bytes and returns EOM_ERR_ARGUMENT for a NULL opts or a size below
 * struct_size and flags; the function in parentheses fills the layout of
 * the headers before the macro).  The library reads struct_size bytes: a
 * shorter struct gets the defaults for the fields it lacks, a longer one
 * is accepted when its bytes past this library's layout are zero
 * (docs/api.md, "Struct sizes"); any other struct_size is
 * EOM_ERR_ARGUMENT. */
EOM_API int eom_analysis_options_init_size(eom_analysis_options *opts, size_t size);
EOM_API void (eom_analysis_options_init)(eom_analysis_options *opts);
#define eom_analysis_options_init(opts) EOM__INIT_SIZED(eom_analysis_options_init, opts)

typedef struct eom_analysis eom_analysis;

/* Analyses ss (which is not kept: eom_analysis holds its own copies).
 * opts may be NULL for the defaults.  *out is owned by the caller, also
 * when the call fails (as SQLite's open_v2 does): it then holds no data
 * (every count 0, every status the call's) and eom_analysis_errmsg says
 * why; *out is NULL only when ss or out is NULL or not even that handle
 * could be allocated.  A part that cannot be computed for this system
 * (the minimal realisation of a system of index above 1, the Hankel
 * singular values of a system whose stable part cannot be separated) is
 * left empty, and eom_analysis_status(an, flag) tells why; only bad
 * options, a failure of the eigenvalues, or running out of memory, fail
 * the call. */
EOM_API int eom_analyse(const eom_ss *ss, const eom_analysis_options *opts,
                        eom_analysis **out);
/* Convenience: eom_ss_from_result then eom_analyse (*out NULL when the
 * first fails: no handle exists yet). */
EOM_API int eom_analyse_result(const eom_result *res, const eom_analysis_options *opts,
                               eom_analysis **out);
EOM_API void eom_analysis_free(eom_analysis *an);
/* The message of the failed eom_analyse that made an, naming the option
 * or the step at fault; "" after success (never NULL; "" for NULL).
 * Borrowed: valid while an lives.  Written only inside eom_analyse, so
 * reading it from several threads is safe. */
EOM_API const char *eom_analysis_errmsg(const eom_analysis *an);

/* eom_analysis_status of a part the options did not ask for: positive,
 * neither success nor an error code. */
#define EOM_ANALYSIS_NOT_REQUESTED 1

/* Status of one part (one EOM_ANALYSE_* flag): EOM_OK when computed,
 * EOM_ANALYSIS_NOT_REQUESTED when its flag was not set,
 * EOM_ERR_UNSUPPORTED when not possible for this system, EOM_ERR_NUMERICAL
 * (or another error) when a routine failed.  Only a part with EOM_OK hands
 * out data: the counts of any other part are 0 and its arrays NULL. */
EOM_API int eom_analysis_status(const eom_analysis *an, unsigned flag);

/* Sizes of the system that was analysed, as eom_ss_dimension gives them
 * (EOM_DIM_STATES, _INPUTS, _OUTPUTS, _COORDINATES, _BODIES; -1 for the
 * others): what a caller checks before pairing an analysis with a result. */
EOM_API int eom_analysis_dimension(const eom_analysis *an, eom_dimension which);

/* The explicit and the minimal state spaces (borrowed; NULL when not
 * computed). */
EOM_API const eom_ss *eom_analysis_explicit(const eom_analysis *an);
EOM_API const eom_ss *eom_analysis_minimal(const eom_analysis *an);

/* Finite eigenvalues, sorted by modulus, then real part, then imaginary
 * part (descending, so the member of a pair with Im > 0 comes first):
 * count, and 2 * count doubles (re, im).  Structural zeros (free rigid-body
 * motions, removed exactly by deflation) are exact zeros;
 * eom_analysis_structural_zeros counts them. */
EOM_API int eom_analysis_eigen_count(const eom_analysis *an);
EOM_API const double *eom_analysis_eigenvalues(const eom_analysis *an);
EOM_API int eom_analysis_structural_zeros(const eom_analysis *an);
/* The stability verdict of the eigenvalues, counted once for every caller
 * (eom run's results.json, the report, the study): of the roots that are
 * not structural zeros, *unstable (Re > 0), *marginal (Re = 0: undamped,
 * or a zero root, after the analysis' own round-off snapping, docs/
 * analysis.md "Round-off bounds and marginal roots") and *stable (Re < 0);
 * any pointer may be NULL.  Returns EOM_OK (all 0 when no eigenvalues were
 * computed) or EOM_ERR_ARGUMENT for a NULL an (counts 0).  The system is
 * asymptotically stable when unstable and marginal are 0, marginally
 * stable when unstable is 0 and marginal is not. */
EOM_API int eom_analysis_root_counts(const eom_analysis *an, int *unstable, int *marginal,
                                     int *stable);

typedef enum eom_eigen_property {
    EOM_NATURAL_FREQUENCY_HZ, /* |l| / 2 pi; 0 for a zero root */
    EOM_DAMPING_RATIO,        /* -Re l / |l|: +-1 for real roots, NaN for 0 */
    EOM_TIME_CONSTANT,        /* -1 / Re l (s): negative when unstable,
                                 +Inf when Re l = 0, +-Inf (the sign of
                                 -1 / Re l) beyond DBL_MAX */
    EOM_WAVELENGTH,           /* 2 pi / |Im l| (s): +Inf for real roots
                                 or beyond DBL_MAX */
    EOM_EIGEN_ERROR_BOUND     /* round-off bound on |l - exact l| (1/s, absolute):
                                 eps ||M||_F / s_l for the balanced matrix M
                                 and the reciprocal condition number s_l of
                                 l; 0 for a structural zero, NaN when
                                 not computed (a pencil of index > 1) */
} eom_eigen_property;
/* count doubles, in the order of eom_analysis_eigenvalues (borrowed). */
EOM_API const double *eom_analysis_eigen_property(const eom_analysis *an,
                                                  eom_eigen_property which);

/* Mode shape of eigenvalue k in body coordinates (PHI times the right
 * eigenvector), 2 * EOM_DIM_COORDINATES doubles (complex), scaled so that
 * its largest entry is exactly 1; NULL without PHI or MODES.  For a
 * defective structural zero the shape is a generalised eigenvector. */
EOM_API const double *eom_analysis_mode(const eom_analysis *an, int k);
/* Instantaneous centre of rotation of body b in mode k: 6 doubles, the
 * radius from the body's mass centre to the nearest point of the
 * instantaneous screw axis (3), then the unit axis (3).  Computed from the
 * body's motion turned in phase so that its largest rotation is real; the
 * radius is NaN and the axis 0 when the body does not rotate. */
EOM_API const double *eom_analysis_centre(const eom_analysis *an, int k, int b);

/* Transmission zeros (finite invariant zeros of the minimal realisation,
 * computed on a scaled copy: docs/analysis.md), sorted as the
 * eigenvalues: count and 2 * count doubles; the members of a complex pair
 * are exact conjugates, the one with Im > 0 first. */
EOM_API int eom_analysis_zero_count(const eom_analysis *an);
EOM_API const double *eom_analysis_zeros(const eom_analysis *an);
/* The zeros left out: returns how many finite zeros could not be told
 * from infinite ones at the accuracy of the minimal realisation
 * (ill-determined), and *infinite (may be NULL) gets the number of
 * infinite zeros (with multiplicity).  0 (and *infinite 0) when the zeros
 * were not computed. */
EOM_API int eom_analysis_zeros_dropped(const eom_analysis *an, int *infinite);

/* Steady-state gain G(0), outputs x inputs, column-major.  From the minimal
 * realisation: D - C A^-1 B; a channel whose own minimal realisation has a
 * pole at 0 (an integrator) gets +Inf.  NULL when not computed. */
EOM_API const double *eom_analysis_gain(const eom_analysis *an, int *rows, int *cols);

/* Hankel singular values of the stable part (Re l < -sqrt(eps)) of the
 * minimal realisation, decreasing (SLICOT AB13AD). */
EOM_API int eom_analysis_hsv_count(const eom_analysis *an);
EOM_API const double *eom_analysis_hsv(const eom_analysis *an);

/* Frequency response G(j w) = C (j w E - A)^-1 B + D on the grid f (Hz):
 * nfreq values, and 2 * p * m * nfreq doubles: entry (i, j) at frequency k is
 * the complex number at index 2 * (i + j * p + k * p * m).  Singular points
 * (an undamped pole on the grid) are NaN. */
EOM_API int eom_analysis_freq_count(const eom_analysis *an);
EOM_API const double *eom_analysis_frequencies(const eom_analysis *an);
EOM_API const double *eom_analysis_freq_response(const eom_analysis *an);

/* Impulse and step responses from rest, one input at a time: ntime times
 * (s) and p * m * ntime doubles each: output i for input j at time k is at
 * index i + j * p + k * p * m.  Exact discretisation (matrix exponential)
 * of the minimal realisation; the impulse response omits the D delta. */
EOM_API int eom_analysis_time_count(const eom_analysis *an);
EOM_API const double *eom_analysis_times(const eom_analysis *an);
EOM_API const double *eom_analysis_impulse(const eom_analysis *an);
EOM_API const double *eom_analysis_step(const eom_analysis *an);

/* ---- Sweeps and stability boundaries ------------------------------------ */

/* Builds the system for one parameter value; *out owned by the sweep.
 * With jobs > 1 it is called from several threads at once. */
typedef int (*eom_build_fn)(void *user, double value, eom_system **out);
/* Same for a ready state space (eom_sweep_run_ss). */
typedef int (*eom_build_ss_fn)(void *user, double value, eom_ss **out);
/* Progress: done of total points analysed; called from the worker threads,
 * one call at a time. */
typedef void (*eom_progress_fn)(void *user, int done, int total);

typedef struct eom_sweep_options {
    size_t struct_size;
    int jobs;                 /* threads (default 1; <= 0: 1; at most 64) */
    int boundaries;           /* find stability boundaries (default 1) */
    double boundary_tol;      /* on the parameter (default 1e-10) */
    const eom_analysis_options *analysis; /* NULL: defaults */
    eom_progress_fn progress; /* may be NULL */
    void *progress_user;
    /* Reserved (was errbuf/errsize before the message moved to the sweep:
     * eom_sweep_errmsg); ignored, keeps the layout of older programs. */
    void *reserved_ptr;
    size_t reserved_size;
} eom_sweep_options;

/* Defaults; struct_size and its rule as eom_analysis_options_init (the
 * message of a bad struct_size goes to the sweep handed back). */
EOM_API int eom_sweep_options_init_size(eom_sweep_options *opts, size_t size);
EOM_API void (eom_sweep_options_init)(eom_sweep_options *opts);
#define eom_sweep_options_init(opts) EOM__INIT_SIZED(eom_sweep_options_init, opts)

typedef struct eom_sweep eom_sweep;

/* Builds, linearises and analyses every value (in any order, results in
 * the order given, identical for any number of jobs), then finds the
 * stability boundaries.  *out is owned by the caller, also when the call
 * fails (as eom_analyse): it then holds no points and no boundaries, the
 * status is the failing point's and eom_sweep_errmsg names the value (or
 * the option at fault); *out is NULL only when out is NULL or not even
 * that handle could be allocated. */
EOM_API int eom_sweep_run(eom_build_fn build, void *user, int nvalues, const double *values,
                          const eom_sweep_options *opts, eom_sweep **out);
EOM_API int eom_sweep_run_ss(eom_build_ss_fn build, void *user, int nvalues,
                             const double *values, const eom_sweep_options *opts,
                             eom_sweep **out);
EOM_API void eom_sweep_free(eom_sweep *sw);

EOM_API int eom_sweep_count(const eom_sweep *sw);
/* The message of the failed run that made sw, naming the value, option or
 * step at fault; "" after success (never NULL; "" for NULL).  Borrowed:
 * valid while sw lives. */
EOM_API const char *eom_sweep_errmsg(const eom_sweep *sw);
EOM_API double eom_sweep_value(const eom_sweep *sw, int i);
/* Borrowed: the analysis of point i, and its linearisation (NULL for
 * eom_sweep_run_ss). */
EOM_API const eom_analysis *eom_sweep_analysis(const eom_sweep *sw, int i);
EOM_API const eom_result *eom_sweep_result(const eom_sweep *sw, int i);

typedef enum eom_boundary_kind {
    EOM_BOUNDARY_REAL,   /* a real root crosses zero */
    EOM_BOUNDARY_COMPLEX /* a complex pair crosses the imaginary axis */
} eom_boundary_kind;

typedef struct eom_boundary {
    double value;        /* parameter value of the crossing */
    eom_boundary_kind kind;
    double re, im;       /* the eigenvalue there (im >= 0) */
    int direction;       /* +1: the root becomes unstable as the parameter
                            grows, -1: it becomes stable */
} eom_boundary;

/* Boundaries, in increasing parameter value (borrowed). */
EOM_API int eom_sweep_boundary_count(const eom_sweep *sw);
EOM_API const eom_boundary *eom_sweep_boundary(const eom_sweep *sw, int i);

#ifdef __cplusplus
}
#endif

#endif
