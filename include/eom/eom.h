/* libeom: linearised equations of motion of multibody systems.
 *
 * Copyright (C) 2026 the libeom developers.
 * SPDX-License-Identifier: GPL-2.0-or-later
 *
 * Conventions used throughout this header:
 * - Every function that can fail returns an int status: EOM_OK (0) or a
 *   negative eom_status.  The message of the last failure on a system is
 *   eom_errmsg(sys); it names the item and the field at fault.
 * - Handles are opaque.  Every *_create / eom_linearise has a matching
 *   *_free; passing NULL to a *_free function does nothing.
 * - Matrices are column-major (LAPACK's layout): entry (i, j) of an
 *   r-by-c matrix M is M[i + j * r].  Their dimensions are returned beside
 *   them.  Pointers returned by a result are borrowed: valid until that
 *   result is freed.  Strings returned are borrowed likewise.
 * - The library never prints, exits or aborts, and keeps no mutable global
 *   state: separate systems and results may be used from separate threads
 *   at the same time; one handle is used by one thread at a time.
 * - Units are the caller's; SI is assumed only in the field documentation.
 */
#ifndef EOM_H
#define EOM_H

#include <math.h>
#include <stddef.h>

#include "eom_items.h"

#ifdef __cplusplus
extern "C" {
#endif

#if defined(_WIN32) && defined(EOM_BUILDING_SHARED)
#define EOM_API __declspec(dllexport)
#elif defined(_WIN32) && !defined(EOM_STATIC)
#define EOM_API __declspec(dllimport)
#elif defined(__GNUC__)
#define EOM_API __attribute__((visibility("default")))
#else
#define EOM_API
#endif

/* ---- Version ------------------------------------------------------------ */

#define EOM_VERSION_MAJOR 0
#define EOM_VERSION_MINOR 1
#define EOM_VERSION_PATCH 0
#define EOM_VERSION_STRING "0.1.0"
/* MAJOR * 1000000 + MINOR * 1000 + PATCH. */
#define EOM_VERSION_NUMBER                                                     \
    (EOM_VERSION_MAJOR * 1000000 + EOM_VERSION_MINOR * 1000 + EOM_VERSION_PATCH)

/* EOM_VERSION_NUMBER of the library actually linked. */
EOM_API int eom_version_number(void);
/* EOM_VERSION_STRING of the library actually linked (static storage). */
EOM_API const char *eom_version_string(void);

/* ---- Status codes ------------------------------------------------------- */

/* Values are fixed; new codes are only appended. */
typedef enum eom_status {
    EOM_OK = 0,
    EOM_ERR_NOMEM = -1,             /* an allocation failed */
    EOM_ERR_ARGUMENT = -2,          /* NULL handle or pointer, bad struct_size, index out of range */
    EOM_ERR_UNKNOWN_BODY = -3,      /* an item names a body that does not exist */
    EOM_ERR_DUPLICATE_NAME = -4,    /* two bodies (or two actuators) with one name */
    EOM_ERR_GROUND_REDEFINED = -5,  /* a body named "ground" */
    EOM_ERR_COUNT = -6,             /* forces or moments outside 0..3 */
    EOM_ERR_AXIS = -7,              /* a needed axis is missing or of zero length */
    EOM_ERR_ZERO_LENGTH = -8,       /* a two-point item whose ends coincide */
    EOM_ERR_SELF_JOINED = -9,       /* an item joins a body to itself */
    EOM_ERR_MISSING_FIELD = -10,    /* a required field was not given */
    EOM_ERR_NOT_FINITE = -11,       /* NaN or infinite number in a field */
    EOM_ERR_OFF_AXIS_SPIN = -12,    /* body spinning about a non-principal axis */
    EOM_ERR_NOT_EQUILIBRIUM = -13,  /* the loads cannot be balanced */
    EOM_ERR_UNDEFINED_OUTPUT = -14, /* a sensor reading the method does not define */
    EOM_ERR_UNKNOWN_ACTUATOR = -15, /* a sensor paired with an unknown actuator */
    EOM_ERR_INVALID_VALUE = -16,    /* a value outside its range (twist, order, mass ...) */
    EOM_ERR_NUMERICAL = -17,        /* a linear-algebra routine failed */
    EOM_ERR_PARSE = -18,            /* malformed JSON */
    EOM_ERR_TYPE = -19,             /* a JSON value of the wrong type or length */
    EOM_ERR_UNKNOWN_TYPE = -20,     /* an unknown item type */
    EOM_ERR_UNKNOWN_FIELD = -21,    /* an unknown field (strict mode only) */
    EOM_ERR_EXPRESSION = -22,       /* a malformed arithmetic expression */
    EOM_ERR_UNKNOWN_PARAMETER = -23,/* an unknown parameter name */
    EOM_ERR_IO = -24,               /* a file could not be read or written */
    EOM_ERR_DEGENERATE = -25,       /* degenerate geometry (zero-area triangle ...,
                                       a dependent set of coordinates) */
    EOM_ERR_EMPTY = -26,            /* a system with no bodies */
    EOM_ERR_UNSUPPORTED = -27       /* a capability not available in this build */
} eom_status;

/* Static text describing a status code ("unknown status" for others). */
EOM_API const char *eom_strerror(int status);

/* ---- The system handle -------------------------------------------------- */

typedef struct eom_system eom_system;

/* Allocation functions a caller may supply (see *_create_with_allocator). */
typedef void *(*eom_realloc_fn)(void *user, void *ptr, size_t size);
typedef void (*eom_free_fn)(void *user, void *ptr);

/* Creates an empty system (ground only).  name may be NULL ("Unnamed
 * System"); it is copied.  Returns NULL only when memory runs out. */
EOM_API eom_system *eom_system_create(const char *name);
/* The same, with every allocation of the system (the handle included) and
 * of its results made by realloc_fn / free_fn, which receive user.
 * realloc_fn(user, NULL, n) must behave as malloc(n).  Both NULL: the C
 * library's.  Returns NULL when memory runs out or only one is given. */
EOM_API eom_system *eom_system_create_with_allocator(const char *name, eom_realloc_fn realloc_fn,
                                                     eom_free_fn free_fn, void *user);
EOM_API void eom_system_free(eom_system *sys);
/* The system's name (borrowed). */
EOM_API const char *eom_system_name(const eom_system *sys);
/* Renames the system (name copied). */
EOM_API int eom_system_set_name(eom_system *sys, const char *name);

/* Replaces the allocator of an empty system (no items, no warnings);
 * EOM_ERR_ARGUMENT otherwise.  The handle itself stays with the allocator
 * that made it.  Prefer eom_system_create_with_allocator. */
EOM_API int eom_system_set_allocator(eom_system *sys, eom_realloc_fn realloc_fn,
                                     eom_free_fn free_fn, void *user);

/* Message of the last error on sys, or "" (borrowed; valid until the next
 * call on sys).  Never NULL, even for sys == NULL. */
EOM_API const char *eom_errmsg(const eom_system *sys);

/* Warnings raised on sys so far (by loaders, builders and every
 * eom_linearise), oldest first.  Each message names the items involved.
 * eom_clear_warnings empties the list; a result keeps its own copy of the
 * warnings raised while it was built. */
EOM_API int eom_warning_count(const eom_system *sys);
EOM_API const char *eom_warning(const eom_system *sys, int index);
EOM_API void eom_clear_warnings(eom_system *sys);
/* Raise a warning on sys (used by loaders; message copied).  EOM_OK or
 * EOM_ERR_NOMEM. */
EOM_API int eom_add_warning(eom_system *sys, const char *message);
/* Also deliver each warning to fn as it is raised (NULL fn: stop).  fn must
 * not call back into sys. */
typedef void (*eom_warning_fn)(void *user, const char *message);
EOM_API void eom_set_warning_callback(eom_system *sys, eom_warning_fn fn, void *user);

/* ---- Items --------------------------------------------------------------
 *
 * One descriptor struct per item type, generated from the field lists of
 * eom_items.h:  eom_body_desc, eom_load_desc, eom_weight_desc,
 * eom_spring_desc, eom_link_desc, eom_rigid_point_desc, eom_flex_point_desc,
 * eom_nh_point_desc, eom_beam_desc, eom_triangle_3_desc,
 * eom_triangle_5_desc, eom_actuator_desc, eom_sensor_desc, eom_tyre_desc,
 * eom_coordinate_desc.  Each starts with
 * struct_size, name and group, then the fields of its list, in order.
 *
 * eom_<type>_init(&d) fills d with the defaults of the EoM manual and sets
 * d.struct_size = sizeof d, the size d has in the caller's compile: it is a
 * macro passing sizeof *(&d) to eom_<type>_init_size, which writes only
 * that many bytes, so a program compiled against an older, shorter header
 * is safe with a newer library.  eom_add_<type>(sys, &d) copies d (strings
 * too) into sys; it reads only d.struct_size bytes, so a program compiled
 * against an older, shorter struct keeps working (the missing fields take
 * their defaults).  A struct_size larger than this library's struct (a
 * program compiled against a newer header) is accepted when the bytes this
 * library does not know are all zero, and is EOM_ERR_ARGUMENT otherwise
 * (docs/api.md, "Struct sizes").  Fields are checked when eom_linearise
 * runs, in item order, so items may refer to bodies added after them.
 *
 * Numbers equal to EOM_UNSET (a NaN) mean "not given".
 */
#define EOM_UNSET NAN

#define EOM__CTYPE_STRING(m) const char *m
#define EOM__CTYPE_BODY(m) const char *m
#define EOM__CTYPE_REAL(m) double m
#define EOM__CTYPE_INT(m) int m
#define EOM__CTYPE_VEC2(m) double m[2]
#define EOM__CTYPE_VEC3(m) double m[3]
#define EOM__MEMBER(kind, m, dflt, flags, doc) EOM__CTYPE_##kind(m);

#define EOM__DESCRIPTOR(E, lower, LIST)                                        \
    typedef struct eom_##lower##_desc {                                        \
        size_t struct_size;                                                    \
        EOM_COMMON_FIELDS(EOM__MEMBER)                                         \
        LIST(EOM__MEMBER)                                                      \
    } eom_##lower##_desc;                                                      \
    EOM_API int eom_##lower##_init_size(eom_##lower##_desc *d, size_t size);   \
    EOM_API void (eom_##lower##_init)(eom_##lower##_desc *d);                  \
    EOM_API int eom_add_##lower(eom_system *sys, const eom_##lower##_desc *d);
EOM_ITEM_TYPES(EOM__DESCRIPTOR)

/* eom_<type>_init_size(d, size) fills the first size bytes of d (size is
 * the caller's sizeof) with the defaults, zero past the library's struct,
 * and sets d->struct_size = size; EOM_ERR_ARGUMENT, writing nothing, for a
 * NULL d or a size below struct_size and name.  The functions
 * (eom_<type>_init), reached by the name in parentheses or by address,
 * remain for programs compiled before these macros: they fill the layout
 * of those headers.  EOM__INIT_SIZED serves every *_init macro of the
 * headers. */
#define EOM__INIT_SIZED(fn, p) ((void)fn##_size((p), sizeof *(p)))
#define eom_body_init(d) EOM__INIT_SIZED(eom_body_init, d)
#define eom_load_init(d) EOM__INIT_SIZED(eom_load_init, d)
#define eom_weight_init(d) EOM__INIT_SIZED(eom_weight_init, d)
#define eom_spring_init(d) EOM__INIT_SIZED(eom_spring_init, d)
#define eom_link_init(d) EOM__INIT_SIZED(eom_link_init, d)
#define eom_rigid_point_init(d) EOM__INIT_SIZED(eom_rigid_point_init, d)
#define eom_flex_point_init(d) EOM__INIT_SIZED(eom_flex_point_init, d)
#define eom_nh_point_init(d) EOM__INIT_SIZED(eom_nh_point_init, d)
#define eom_beam_init(d) EOM__INIT_SIZED(eom_beam_init, d)
#define eom_triangle_3_init(d) EOM__INIT_SIZED(eom_triangle_3_init, d)
#define eom_triangle_5_init(d) EOM__INIT_SIZED(eom_triangle_5_init, d)
#define eom_actuator_init(d) EOM__INIT_SIZED(eom_actuator_init, d)
#define eom_sensor_init(d) EOM__INIT_SIZED(eom_sensor_init, d)
#define eom_tyre_init(d) EOM__INIT_SIZED(eom_tyre_init, d)
#define eom_coordinate_init(d) EOM__INIT_SIZED(eom_coordinate_init, d)

/* Item types, in the order of EOM_ITEM_TYPES. */
#define EOM__TYPE_ENUM(E, lower, LIST) EOM_ITEM_##E,
typedef enum eom_item_type { EOM_ITEM_TYPES(EOM__TYPE_ENUM) EOM_ITEM_TYPE_COUNT } eom_item_type;

/* ---- Generic item access (for loaders, bindings and writers) ------------ */

typedef enum eom_field_kind {
    EOM_FIELD_STRING, /* const char * */
    EOM_FIELD_BODY,   /* const char *, the name of a body or "ground" */
    EOM_FIELD_REAL,   /* double */
    EOM_FIELD_INT,    /* int */
    EOM_FIELD_VEC2,   /* double[2] */
    EOM_FIELD_VEC3    /* double[3] */
} eom_field_kind;

typedef struct eom_field_info {
    const char *name;           /* member name = JSON key */
    eom_field_kind kind;
    size_t offset;              /* offsetof in the descriptor */
    int flags;                  /* EOM_FIELD_REQUIRED */
    double default_number;      /* every component; NaN = unset */
    const char *default_string; /* for STRING and BODY */
    const char *doc;            /* one line, with units */
} eom_field_info;

/* "spring" for EOM_ITEM_SPRING ...; NULL when out of range. */
EOM_API const char *eom_item_type_name(int type);
/* The type with that name, or -1. */
EOM_API int eom_item_type_from_name(const char *name);
/* The shape of an item type, for writers that draw or tabulate items
 * without knowing every type: each class promises fields, read through
 * eom_item_field (by name) on the descriptor of eom_system_item:
 *   BODY         location (the mass centre);
 *   LINE         body1, body2, location1, location2 (springs, links,
 *                beams, actuators);
 *   POINT        body1, body2, location (rigid, flex and nh points);
 *   TRIANGLE     body1..3, location1..3;
 *   LOAD         body (loads also a location; a weight acts at the
 *                body's mass centre);
 *   MEASUREMENT  body1, body2, location1, location2 (sensors,
 *                coordinates).
 * The core's rules table holds it (one entry per type; a type without one
 * fails tests/core/test_rules.c). */
typedef enum eom_shape_class {
    EOM_SHAPE_NONE = 0, /* not a type */
    EOM_SHAPE_BODY,
    EOM_SHAPE_LINE,
    EOM_SHAPE_POINT,
    EOM_SHAPE_TRIANGLE,
    EOM_SHAPE_LOAD,
    EOM_SHAPE_MEASUREMENT
} eom_shape_class;
/* The shape class of type, EOM_SHAPE_NONE when out of range. */
EOM_API eom_shape_class eom_item_class(int type);
/* sizeof the descriptor of type (0 when out of range). */
EOM_API size_t eom_item_desc_size(int type);
/* Fields of type, common fields (name, group) first. */
EOM_API int eom_item_field_count(int type);
EOM_API const eom_field_info *eom_item_field(int type, int index);
/* Same as eom_<type>_init / eom_add_<type>, with the type as a number.
 * desc must be at least eom_item_desc_size(type) bytes for eom_item_init;
 * eom_item_init_size fills size bytes (the rule of eom_<type>_init_size). */
EOM_API int eom_item_init(int type, void *desc);
EOM_API int eom_item_init_size(int type, void *desc, size_t size);
EOM_API int eom_add_item(eom_system *sys, int type, const void *desc);

/* Items added so far, in order.  eom_system_item returns the stored copy of
 * item index (a full-size descriptor of its type, borrowed) and its type. */
EOM_API int eom_system_item_count(const eom_system *sys);
EOM_API const void *eom_system_item(const eom_system *sys, int index, int *type);

/* ---- Linearisation ------------------------------------------------------ */

/* Which states eom_linearise returns (docs/method.md "Coordinates"):
 *   PHYSICAL     positions are the coordinate items, in order, completed
 *                with bodies' own motions (BODY.x .. BODY.rz); velocities
 *                their rates (NAME'); E = [I 0; 0 M] on them;
 *   ORTHONORMAL  the null-space coordinates of EoM (q1 .., w1 ..), as the
 *                original EoM gives them.
 * Eigenvalues and transfer functions are the same either way.  The
 * default, EOM_COORDINATES_DEFAULT, is PHYSICAL; ORTHONORMAL gives results
 * comparable to EoM's own. */
typedef enum eom_coordinates {
    EOM_COORDINATES_PHYSICAL = 0,
    EOM_COORDINATES_ORTHONORMAL = 1
} eom_coordinates;
#define EOM_COORDINATES_DEFAULT EOM_COORDINATES_PHYSICAL
/* Sets (EOM_OK; EOM_ERR_ARGUMENT for an unknown value) or returns the
 * choice of sys (EOM_COORDINATES_DEFAULT for a NULL sys or unless set). */
EOM_API int eom_system_set_coordinates(eom_system *sys, int which);
EOM_API int eom_system_coordinates(const eom_system *sys);

typedef struct eom_result eom_result;

/* Builds the linearised equations of motion of sys about its reference
 * state (method.md sections 1-8): E x' = A x + B u, y = C x + D u.
 * On success *out is a new result owned by the caller (eom_result_free).
 * On failure *out is NULL and eom_errmsg(sys) says why.  sys is not
 * changed, except for its warning list and error message. */
EOM_API int eom_linearise(eom_system *sys, eom_result **out);
/* The same, written into res, a result of an earlier eom_linearise or
 * eom_linearise_into (of any system) that the caller still owns: its
 * memory is reused.  The system keeps the blocks one linearisation frees
 * (until eom_system_free), so from the second call of the same shape on,
 * this call asks the allocator for nothing (docs/api.md, "Repeated
 * linearisation").  Pointers obtained from res before are invalid
 * afterwards.  On failure res holds an empty result (no matrices, all
 * dimensions 0), still freed with eom_result_free. */
EOM_API int eom_linearise_into(eom_system *sys, eom_result *res);
EOM_API void eom_result_free(eom_result *res);

typedef enum eom_matrix {
    EOM_A,   /* states x states */
    EOM_B,   /* states x inputs */
    EOM_C,   /* outputs x states */
    EOM_D,   /* outputs x inputs */
    EOM_E,   /* states x states; singular for massless bodies (a DAE) */
    EOM_PHI  /* (6 bodies) x states: the motions of every body (x, y, z,
                three small rotations, in the order of the bodies) for a
                state vector */
} eom_matrix;

/* Borrowed column-major matrix and its dimensions (rows, cols may be NULL).
 * An empty matrix (a dimension 0) may return NULL. */
EOM_API const double *eom_result_matrix(const eom_result *res, eom_matrix which,
                                        int *rows, int *cols);

typedef enum eom_dimension {
    EOM_DIM_STATES,
    EOM_DIM_INPUTS,
    EOM_DIM_OUTPUTS,
    EOM_DIM_BODIES,         /* user bodies, ground excluded */
    EOM_DIM_COORDINATES,    /* 6 per body */
    EOM_DIM_CONSTRAINTS,    /* rows of holonomic constraints */
    EOM_DIM_NH_CONSTRAINTS, /* rows of nonholonomic constraints */
    EOM_DIM_DOF,            /* coordinates minus independent constraints */
    EOM_DIM_ITEMS
} eom_dimension;
EOM_API int eom_result_dimension(const eom_result *res, eom_dimension which);

/* The system name, input and output names and units (borrowed; units may be
 * ""). */
EOM_API const char *eom_result_name(const eom_result *res);
EOM_API const char *eom_result_input_name(const eom_result *res, int index);
EOM_API const char *eom_result_output_name(const eom_result *res, int index);
EOM_API const char *eom_result_input_units(const eom_result *res, int index);
EOM_API const char *eom_result_output_units(const eom_result *res, int index);

/* The name of state index (borrowed): a coordinate's name or BODY.x ..
 * BODY.rz for positions, NAME' for the rate of position NAME, the
 * actuator's name for its input state, the item's name (NAME.k when it
 * owns several) for an item's state; q1 .., w1 .. with orthonormal
 * coordinates.  NULL when index is out of range. */
EOM_API const char *eom_result_state_name(const eom_result *res, int index);

/* Bodies, in the order they were added; deflection: the static deflection of
 * the body in its reference state under the loads: x, y, z of the mass centre
 * and three small rotations (6 numbers, borrowed). */
EOM_API const char *eom_result_body_name(const eom_result *res, int index);
EOM_API const double *eom_result_deflection(const eom_result *res, int index);

/* What the numbers of a preload are. */
typedef enum eom_preload_kind {
    EOM_PRELOAD_TENSION, /* 1: tension of a spring or link, positive pulling
                            its ends together (with twist: the moment about u
                            that it exerts on body1) */
    EOM_PRELOAD_POINT,   /* 6: global force vector, then global moment vector,
                            that the item exerts on body1 */
    EOM_PRELOAD_BEAM,    /* 12: shear force and bending moment vectors that the
                            beam exerts on body1 at end 1, then on body2 at
                            end 2 */
    EOM_PRELOAD_STRESS   /* 3: in-plane stresses sigma_x, sigma_y, tau in the
                            element axes */
} eom_preload_kind;

typedef struct eom_preload {
    const char *name;      /* item name, or "" */
    int item;              /* index of the item in the system */
    int type;              /* eom_item_type */
    eom_preload_kind kind;
    int count;             /* number of values */
    const double *values;
} eom_preload;

/* Preloads of every elastic and constraint item, in item order. */
EOM_API int eom_result_preload_count(const eom_result *res);
EOM_API const eom_preload *eom_result_preload(const eom_result *res, int index);

/* Warnings raised while this result was built (borrowed). */
EOM_API int eom_result_warning_count(const eom_result *res);
EOM_API const char *eom_result_warning(const eom_result *res, int index);

#ifdef __cplusplus
}
#endif

#endif
