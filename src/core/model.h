/* libeom core: the compiled model that eom_linearise works on.
 * SPDX-License-Identifier: GPL-2.0-or-later
 *
 * Compiling checks every item (method.md section 2) and reduces it to its
 * geometry: the bodies it joins, its radii, its axes and its Jacobian rows
 * G_j (method.md section 3), stored per body as small dense blocks.
 */
#ifndef EOM_CORE_MODEL_H
#define EOM_CORE_MODEL_H

#include "core/internal.h"

/* Which matrix an item's rows belong to. */
typedef enum row_set {
    ROWS_NONE,     /* bodies and loads */
    ROWS_CONSTRAINT, /* J: links, rigid points */
    ROWS_NH,       /* J_nh: nh points */
    ROWS_DEFLECTION, /* H: springs, flex points, beams, triangles */
    ROWS_ACTUATOR, /* J_a */
    ROWS_SENSOR,   /* J_s */
    ROW_SET_COUNT
} row_set;

#define MAX_ITEM_BODIES 3
#define MAX_ITEM_ROWS 6

typedef struct cbody {
    int item;          /* index in the system's items */
    const char *name;
    double loc[3];
    double mass;
    double inertia[9]; /* column-major 3x3, products with their sign changed */
    double v[3], w[3];
} cbody;

typedef struct citem {
    int item;  /* index in the system's items */
    int type;  /* eom_item_type */
    const void *desc;
    int nb;                           /* bodies joined (1 for loads) */
    int body[MAX_ITEM_BODIES];        /* body index; the ground is nbody */
    double loc[MAX_ITEM_BODIES][3];   /* attachment point on each body */
    double r[MAX_ITEM_BODIES][3];     /* attachment point minus mass centre */
    double u[3];                      /* unit axis (line, point axis, normal) */
    double nu[2][3];                  /* basis of the plane normal to u */
    double len;                       /* two-point items */
    double ur[3];                     /* rolling axis, unit */
    int rolling;
    int nf, nm;                       /* forces and moments carried */
    double sf[3][3], sm[3][3];        /* selection rows S_f (nf x 3), S_m (nm x 3) */
    row_set set;
    int row0, nrows;                  /* position in its matrix */
    /* G[b] is the nrows x 6 block of body b (row-major), signs included. */
    double G[MAX_ITEM_BODIES][MAX_ITEM_ROWS][6];
    int frame;                        /* loads: body whose axes they follow */
    double force[3], moment[3];       /* loads, weights */
    int actuator;                     /* sensors: input index of the paired actuator, or -1 */
    double speed;                     /* tyres: V, reference speed of the contact point */
} citem;

typedef struct eomi_model {
    eom_system *sys;
    const eomi_allocator *al;
    int nbody;
    cbody *bodies;
    int nitems;
    citem *items;
    int rows[ROW_SET_COUNT];  /* row count of each matrix */
    int *by_name;             /* body indices sorted by name */
    /* eom_linearise_into: where the dense constraint factorisation is kept
     * for the next call (equations.h, eomi_factor_cache), and the
     * allocator to keep it with; NULL for eom_linearise. */
    struct eomi_factor_cache **factors;
    const eomi_allocator *factors_al;
} eomi_model;

/* Compiles sys into m (validating every item).  On failure the message is
 * on sys; eomi_model_free(m) is safe either way. */
int eomi_model_compile(eom_system *sys, eomi_model *m);
void eomi_model_free(eomi_model *m);

/* The bodies' reference velocities against the constraint rows
 * (motion.c): an error naming the item and its bodies when a constraint
 * would slide. */
int eomi_check_reference_motion(const eomi_model *m);

/* Warnings name at most this many items, then say how many more. */
#define EOMI_LIST_MAX 8
void eomi_list_items(const eomi_model *m, row_set set, const int *dep, char *list, size_t size,
                     size_t *used);

/* The error-message label of compiled item ci. */
const char *eomi_citem_label(const eomi_model *m, const citem *ci, char *buf, size_t size);

/* ---- per-type rules (one file per family of item types) ----
 *
 * Everything the core knows about an item type is in its rules object,
 * eomi_<type>_rules, defined in its item_*.c file and reached through one
 * table indexed by type (compile.c, generated from EOM_ITEM_TYPES: a type
 * without a rules object does not link).  Which hooks a type needs
 * follows from its row set (eomi_rules_complete); tests/core/test_rules.c
 * checks every type, so a forgotten hook fails the tests instead of being
 * skipped silently.  docs/architecture.md walks through adding a type. */

struct eomi_sink;

/* The law of one state s that an item owns (method.md "Item states"):
 *   rate ds/dt = self s + gain (G_k w),
 * where G_k w is row k of the item's rows ci->G applied to the body-frame
 * velocities w; the state acts on the bodies as the generalised force
 * G_k^T s (on body2 with G's sign, i.e. the reaction). */
typedef struct eomi_state_law {
    double rate, self, gain;
} eomi_state_law;

typedef struct item_rules {
    row_set set;
    eom_shape_class shape; /* how report and VRML draw it (eom_item_class) */
    /* Position of the type's rows within its matrix (method.md section 3:
     * links before rigid points; springs, flex points, beams, triangle_3,
     * triangle_5): rows go in increasing order, then item order. */
    int row_order;
    /* Checks the item's own fields and fills ci's geometry and rows
     * (every type but the body, which compile.c compiles itself). */
    int (*compile)(eomi_model *m, citem *ci);
    /* Deflection items: writes the item's nrows x nrows stiffness, damping
     * and inertance blocks at S[0], with leading dimension ld (NULL: none). */
    void (*elastic)(const citem *ci, double *Ks, double *Cs, double *Is, int ld);
    /* Constraint and deflection items: the basis-free preload quantities of
     * method.md section 5 from the item's slice of lambda; returns how many
     * (at most EOMI_MAX_PRELOAD) and sets *kind. */
    int (*preload)(const citem *ci, const double *lambda, double *out, eom_preload_kind *kind);
    /* Constraint and deflection items: adds the tangent stiffness of the
     * preload lambda (the item's slice) to k (method.md section 6);
     * eomi_no_tangent for types whose preloads give none. */
    void (*tangent)(struct eomi_sink *k, const citem *ci, const double *lambda);
    /* Deflection items: 1 when the preload of the item is given (then *value
     * is it and *stiffness the stiffness of its one row), else 0; NULL:
     * never given. */
    int (*given_preload)(const citem *ci, double *value, double *stiffness);
    /* Items that own states: fills law[k] for each state, k < ci->nrows,
     * and returns how many (0: none for this item).  The elimination adds
     * them after the inputs, one equation and one column each (rows of E,
     * A and zero columns of B, C and D); NULL: never any. */
    int (*states)(const citem *ci, eomi_state_law *law);
    /* Row-free items (set ROWS_NONE) may have an elastic hook too: its
     * damping block on the item's rows ci->G enters C as G^T C_s G (the
     * tyre without relaxation length).  Stiffness and inertance of
     * row-free items are not supported and must stay zero. */
} item_rules;

/* The hooks the rules of type need but lack: NULL when complete, else the
 * name of the first one missing. */
const char *eomi_rules_missing(int type);
/* The same for one rules object (is_body: the body's, which needs none). */
const char *eomi_rules_lack(const item_rules *r, int is_body);

/* Tangent hooks (tangent.c). */
void eomi_line_tangent(struct eomi_sink *k, const citem *ci, const double *lambda);
void eomi_point_tangent(struct eomi_sink *k, const citem *ci, const double *lambda);
void eomi_no_tangent(struct eomi_sink *k, const citem *ci, const double *lambda);

/* The states the items of m own, in item order (sum of the states hooks). */
int eomi_item_state_count(const eomi_model *m);

#define EOMI_MAX_PRELOAD 12

/* Preload quantities shared by item families (item_line.c, item_point.c). */
int eomi_tension_preload(const citem *ci, const double *lambda, double *out,
                         eom_preload_kind *kind);
int eomi_point_preload(const citem *ci, const double *lambda, double *out, eom_preload_kind *kind);

const item_rules *eomi_rules(int type);

#define EOMI__RULES_DECL(E, lower, LIST) extern const item_rules eomi_##lower##_rules;
EOM_ITEM_TYPES(EOMI__RULES_DECL)

/* ---- shared geometry helpers (geometry.c) ---- */

void v3_sub(const double a[3], const double b[3], double out[3]);
void v3_cross(const double a[3], const double b[3], double out[3]);
double v3_dot(const double a[3], const double b[3]);
double v3_norm(const double a[3]);
/* [a]x as a column-major 3x3 matrix. */
void skew3(const double a[3], double S[9]);
/* Eigenvalues (ascending) of a symmetric 3x3 column-major matrix. */
void sym3_eigenvalues(const double A[9], double ev[3]);
/* Orthonormal nu1, nu2 normal to the unit vector u with u . (nu1 x nu2) = +1. */
void normal_basis(const double u[3], double nu[2][3]);
/* Selection rows for k = 0..3 directions about axis u (method.md section 2). */
int selection_rows(int k, const double u[3], const double nu[2][3], double rows[3][3]);
/* Fills ci->G for a point or line item from sf/sm/r: +G_1 for body 0 and
 * sign2 * G_2 for body 1 (sign2 = -1 for most items). */
void point_line_rows(citem *ci, double sign2);

/* u = the unit vector along the direction field a: an error naming the
 * field when it is not given (NaN: needed when forces or moments is 1 or
 * 2) or has zero length. */
int eomi_unit_axis(eomi_model *m, citem *ci, const char *field, const double a[3], double u[3]);

/* The largest distance of a mass centre or an attachment point from the
 * mass centres' centroid (0 when all coincide): the model's size, which
 * scales with the length unit. */
double eomi_model_extent(const eomi_model *m);

/* Resolves a body name to an index (ground = m->nbody); reports an error
 * naming the field otherwise. */
int eomi_find_body(eomi_model *m, const citem *ci, const char *field, const char *name, int *index);

/* One-point geometry of a two-body item: loc on both bodies and the radii
 * from their mass centres (the ground's is the origin). */
void eomi_point_radii(const eomi_model *m, citem *ci, const double loc[3]);
/* Two-point geometry: locations, length (zero is an error), unit vector,
 * normal basis, radii. */
int eomi_line_geometry(eomi_model *m, citem *ci, const char *b1, const char *b2,
                       const double l1[3], const double l2[3]);
/* Two-point geometry and the one row along (twist 0) or about (twist 1)
 * the line of a line item whose descriptor begins as the link's
 * (item_line.c): the row a position sensor with the same fields reads
 * (with the sign changed). */
int eomi_compile_line(eomi_model *m, citem *ci, int twist);
/* The states an item owns (its rules' states hook; 0 without one). */
int eomi_item_states(const citem *ci, eomi_state_law *law);
/* EOM_ERR_DUPLICATE_NAME on ci's field "name" when one of the first n
 * items of m has ci's type and name_of gives it the same name (name_of
 * may give NULL: no name); what names the kind in the message
 * ("coordinate": "the coordinate name 'x' is used already by item #3"). */
int eomi_unique_name(eomi_model *m, const citem *ci, int n, const char *name,
                     const char *(*name_of)(const citem *), const char *what);
/* Error helper: "item ...: field 'F': message". */
int eomi_field_error(eomi_model *m, const citem *ci, int status, const char *field,
                     const char *fmt, ...) __attribute__((format(printf, 5, 6)));

#endif
