/* libeom core: the matrices of the unconstrained system (method.md 4-7).
 * SPDX-License-Identifier: GPL-2.0-or-later
 *
 * Two storages, one pipeline (docs/performance.md, docs/architecture.md;
 * the operations that differ are behind core/storage.h):
 * - the dense path: all matrices dense, column-major, over the n6 = 6 *
 *   nbody body coordinates (ground's columns dropped);
 * - the structured path (sparse = 1): J, J_nh, H, K_s and the n6 x n6
 *   matrices M, K_e, K, C, V in compressed columns (built from each item's
 *   body blocks, never densified), one sparse QR of J^T (SuiteSparseQR)
 *   whose Q is applied in Householder form.  J_a, J_s, F stay dense.
 * A structured stage that meets a case it does not handle (rank J < q, a
 * singular preload system ...) returns EOMI_FALLBACK before any warning of
 * its own, and eom_linearise starts again on the dense path.
 */
#ifndef EOM_CORE_EQUATIONS_H
#define EOM_CORE_EQUATIONS_H

#include "core/model.h"
#include "linalg/la.h"
#include "linalg/sparse.h"

/* A structured stage cannot handle the model: use the dense path. */
#define EOMI_FALLBACK 1

/* Which storage eom_linearise uses. */
typedef enum eomi_path { EOMI_PATH_AUTO, EOMI_PATH_DENSE, EOMI_PATH_SPARSE } eomi_path;

/* The automatic choice: the structured path from this many bodies on. */
#define EOMI_SPARSE_MIN_BODIES 24

struct eomi_storage;

typedef struct eomi_eqs {
    const struct eomi_storage *store; /* the storage's operations (storage.h) */
    int n6;
    int nrow[ROW_SET_COUNT];    /* q (J), t (J_nh), s (H), actuators, sensors */
    double *rows[ROW_SET_COUNT]; /* J, J_nh, H, J_a, J_s: nrow x n6 */
    double *Ks, *Cs, *Is;       /* s x s: stiffness, damping, inertance of H's rows */
    double *M;                  /* M0 + M_e */
    double *Ke;                 /* K_e = H^T K_s H alone (the preload solve needs it) */
    double *K;                  /* K_e + K_t + K_load, once eomi_tangent has run */
    double *C;                  /* C_e + C_g */
    double *V;                  /* reference-motion matrix */
    double *F;                  /* applied loads (n6) */
    double *lambda;             /* preloads: q of J, then s of H */
    double *defl;               /* static deflection, -x (n6) */
    double preload_cond;        /* largest condition estimate of the preload solves */
    /* The constraint bases (constraints.c): one factorisation of J^T (on
     * the dense path of (J D)^T, D = eomi_null_scale_cols's weights) and
     * one of (J_nh N1)^T serve the preloads, the redundancy warnings and
     * the elimination. */
    la_qr fJ, fN;
    int k1, k2;                 /* dimensions of null(J) and null([J; J_nh]) */
    const double *N1;           /* null(J), n6 x k1 (N1own's): orthonormal, but on the
                                 * structured path with L != 1 D Q [0; I] / L */
    double *N2;                 /* null([J; J_nh]) = N1 null(J_nh N1), n6 x k2 */
    int rankJ;                  /* rank of J */
    double null_len;            /* L of N1's weights (eomi_null_length) */
    /* ---- the structured path ---- */
    int sparse;
    la_sp sJ, sJnh, sH;         /* J, J_nh, H (rows[] of these sets stay NULL) */
    la_sp sKs;                  /* block-diagonal K_s */
    la_sp sM, sKe, sK, sC, sV;  /* M0 + M_e, K_e, K, C, V */
    la_sp sMt, sKt, sCt;        /* M^T, K^T, C^T: formed by the assembly without
                                 * nonholonomic rows (n2_alias), read again by
                                 * coordinates_sparse.c; else empty */
    la_trip tKe, tK;            /* K_e and the load + tangent stiffness, until K is formed */
    la_sqr qJ;                  /* A E = Q R for A = J^T */
    double *N1own;              /* N1's storage: dense orthonormalise(D null(J D));
                                 * structured Q(:, q:), room for n1_cols columns */
    int n1_cols;
    int n1_zeroed;              /* N1own came zeroed (fresh pages): what is not
                                 * written of it is zero already */
    int n2_alias;               /* N2 is N1 (no nonholonomic rows) */
    int qJ_borrowed;            /* qJ is a kept factor cache's (not freed with e) */
    int factors_borrowed;       /* dense: fJ, fN, N1, N2 are a kept cache's (not freed) */
    int n1_finite;              /* every entry of N1 is finite (checked where
                                 * formed; a kept cache's when it was kept) */
    struct eomi_factor_cache *kept; /* the cache this call's N1 was taken from
                                     * or kept in (eomi_factor_kept), or NULL */
} eomi_eqs;

/* The physical coordinates' picks (coordinates.c) made with a kept
 * factorisation's N1, beside it: they are a function of the candidates
 * [S_g N1; N1] and the motion weights (positions) and of T Y (velocities),
 * and so are the inverses of T and Lb, so a call that takes the
 * factorisation takes them too when the rest of that key has the same bits
 * (docs/api.md "Repeated linearisation"). */
typedef struct eomi_kept_picks {
    void *block;    /* one allocation for what follows but ty and lbinv,
                     * made with the cache (constraints.c); NULL: none
                     * are kept */
    void *vblock;   /* ty and lbinv, made by coordinates.c when picks
                     * without unit kinematic rows are first kept */
    int ng_room;    /* coordinate items rows has room for */
    int valid;      /* pos and vel hold picks for the key below */
    int ng;         /* coordinate items */
    double weight;  /* the translations' weight (1 / the model's length) */
    double *rows;   /* ng x k1: the coordinate rows S_g N1 */
    int unit;       /* unit kinematic rows: the velocity picks are 0 .. k2-1 */
    double *ty;     /* k1 x k2: T Y, when not unit */
    int *pos, *vel; /* k1 candidate rows; k2 rows of T Y */
    int inv_valid;  /* tinv and lbinv are the inverses for these picks */
    double *tinv;   /* k1 x k1: T^-1 (T = S N1) */
    double *lbinv;  /* k2 x k2: Lb^-1 (Lb = P T Y), when not unit */
    void *pblock;   /* npd, made by coordinates_sparse.c when first kept */
    size_t npd_room; /* doubles pblock holds */
    int npd_valid;  /* npd is N_P(D, :) for these picks (its route's kind,
                     * eomi_partition's; 0: not valid) */
    double *npd;    /* nd x k1: the coordinate partitioning's N_P(D, :) */
    la_sqr jd;      /* its factor of J_D (coordinates_sparse.c), when npd_valid
                     * and J_D has full column rank (jd.R.p not NULL) */
    long reuses;    /* calls that took them */
} eomi_kept_picks;

/* A path's constraint factorisation, kept by a result for the next
 * eom_linearise_into on it: that call takes it instead of factoring again
 * when its n6, J and J_nh are bit for bit the ones it was made from (the
 * factorisation is a function of them alone), so a sweep over a parameter
 * that leaves the geometry alone (speed, stiffness, mass) factors once.
 * The dense path (storage_dense.c) keeps fJ, fN, N1, N2; the structured one
 * (storage_sparse.c, sparse = 1) the sparse QR qJ, N1 = Q [0; I] and, with
 * nonholonomic rows, fN and N2.  A cache of the other path never fits. */
typedef struct eomi_factor_cache {
    eomi_allocator al; /* what its blocks (and it) were allocated with */
    int sparse;        /* made by the structured path */
    int n6, q, t;
    double *J, *Jnh; /* the dense path's inputs */
    la_qr fJ, fN;
    double *N2;
    int k1, k2;
    double null_len; /* the L N1 was weighted with */
    la_sp sJ, sJnh; /* the structured path's inputs */
    la_sqr qJ;
    double *N1; /* n6 x k1 */
    int n1_finite; /* every entry of N1 is finite */
    int fallback;  /* structured: rank J < q for these inputs, nothing factored:
                    * the path falls back at once (the dense cache does the work) */
    long reuses; /* calls that took a kept one, over the result's life */
    eomi_kept_picks picks; /* dropped with the factorisation */
    /* The other path's cache, kept beside this one (at most one of each
     * path): a structured model that falls back to the dense path takes
     * both, and a result used for a dense and a structured model in turn
     * keeps each one's. */
    struct eomi_factor_cache *other;
} eomi_factor_cache;

/* constraints.c: the cache and the keep-or-factor rule serve both storages. */
void eomi_factor_cache_free(eomi_factor_cache *c);
/* A path's way with its cache: whether one fits e, e's factors taken from
 * one (a reuse), factored afresh, and a new cache of e's (NULL: out of
 * memory). */
typedef struct eomi_factor_ops {
    int (*fits)(const eomi_factor_cache *c, const eomi_eqs *e);
    int (*take)(const eomi_allocator *al, eomi_factor_cache *c, eomi_eqs *e);
    int (*afresh)(const eomi_model *m, eomi_eqs *e);
    eomi_factor_cache *(*make)(const eomi_allocator *al, const eomi_eqs *e);
} eomi_factor_ops;
/* e's factors from a kept cache (m->factors and its other) when one fits;
 * else afresh, and kept when the caller keeps them (replacing the cache of
 * the same path, whose count of reuses carries over; a structured
 * fallback for rank J < q is kept as such).  A copy that runs out of
 * memory is not kept and the call goes on (the cache is optional). */
int eomi_factor_kept(const eomi_model *m, eomi_eqs *e, const eomi_factor_ops *ops);

/* Dense or triplet target of 3 x 3 blocks (mass, loads, tangent). */
typedef struct eomi_sink {
    double *D;          /* dense n6 x n6, or NULL */
    la_trip *T;         /* triplets otherwise */
    const eomi_allocator *al;
    int n6, nbody, err; /* err: an allocation failed */
} eomi_sink;
void eomi_sink_block(eomi_sink *k, int rb, int ro, int cb, int co, const double B[9], double s);

/* Builds rows, mass, elastic, load and reference-motion matrices. */
int eomi_eqs_build(const eomi_model *m, eomi_eqs *e);
/* The same in the structured storage (e->sparse = 1). */
int eomi_eqs_build_sparse(const eomi_model *m, eomi_eqs *e);
/* Factors the constraints and warns of redundant ones (constraints.c). */
int eomi_constraints(const eomi_model *m, eomi_eqs *e);
/* Solves for the preloads and the static deflection, checks equilibrium
 * (preload.c). */
int eomi_preload(const eomi_model *m, eomi_eqs *e);
/* Adds the tangent stiffness of the preloads to e->K (tangent.c). */
int eomi_tangent(const eomi_model *m, eomi_eqs *e);
/* The relative error of a result beyond which a step that loses accuracy
 * warns (docs/method.md). */
#define EOMI_ACCURACY_RTOL 1e-6
/* Estimates the accuracy the elimination of the massless bodies costs and
 * warns when it is poor (accuracy.c). */
int eomi_check_massless_accuracy(const eomi_model *m, const eomi_eqs *e);
void eomi_eqs_free(const eomi_allocator *al, eomi_eqs *e);

/* eom_linearise on the path asked for (EOMI_PATH_AUTO: by size).  The
 * comparison test and the benchmark call it through the static library. */
int eomi_linearise_path(eom_system *sys, eomi_path path, eom_result **out);
/* The same; *sparse (may be NULL) tells whether the structured path made
 * the result (0 after a fallback or on the dense path). */
int eomi_linearise_used(eom_system *sys, eomi_path path, eom_result **out, int *sparse);

/* Adds s * B (3x3, column-major) into the n x n matrix K at the block of
 * (body rb, offset ro) rows and (body cb, offset co) columns; blocks of the
 * ground (body index >= nbody) are dropped. */
void eomi_add_block(double *K, int n6, int nbody, int rb, int ro, int cb, int co,
                    const double B[9], double s);

#endif
