/* libeom-vrml internals: the geometric scene built from a system, and the
 * text output.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#ifndef EOM_VRML_INTERNAL_H
#define EOM_VRML_INTERNAL_H

#include <stdio.h>

#include "eom/eom_vrml.h"

#define VR_GROUND (-1)
#define VR_PI 3.14159265358979323846

typedef struct vr_body {
    const char *name;
    const eom_body_desc *desc; /* the system's own (borrowed) */
    double c[3];    /* mass centre */
    double semi[3]; /* semi-axes of the drawn ellipsoid */
    double axes[9]; /* its principal axes, column j = axis j (model frame) */
    double radius;  /* largest semi-axis (the wheel radius for a wheel) */
    int from_inertia;
    int wheel;            /* 1: body1 of a rolling contact, drawn as a disc */
    double wheel_axis[3]; /* its axle (unit, model frame) */
} vr_body;

/* A point of a body that a mode moves: a location of an item on it (the
 * mode's scale makes the largest displacement of these, and of the mass
 * centres, a fixed fraction of the system size). */
typedef struct vr_anchor {
    int body;
    double r[3]; /* from the body's mass centre */
} vr_anchor;

typedef enum vr_conn_kind {
    VR_SPRING,
    VR_LINK,
    VR_BEAM,
    VR_ACTUATOR,
    VR_SENSOR,
    VR_CONN_KINDS
} vr_conn_kind;

typedef struct vr_conn {
    vr_conn_kind kind;
    const char *name;
    int b1, b2; /* body indices or VR_GROUND */
    double p1[3], p2[3];
    int twist;
} vr_conn;

typedef struct vr_point {
    int type; /* EOM_ITEM_RIGID_POINT ... EOM_ITEM_TYRE */
    const char *name;
    int body;  /* the body it is drawn on (body1, or body2 when body1 is ground) */
    double p[3];
    double axis[3];
    int has_axis;
} vr_point;

typedef struct vr_tri {
    const char *name;
    int b[3];
    double p[3][3];
} vr_tri;

/* Where a writer's message goes: the caller's per-call errbuf, errsize
 * (buf may be NULL). */
typedef struct vr_msg {
    char *buf;
    size_t size;
} vr_msg;

typedef struct vr_scene {
    eom_vrml_options o;
    vr_msg msg;
    char title[168]; /* the system name, with the caption of the options */
    int nb, nc, np, nt, na;
    vr_body *bodies;
    const vr_body **by_name; /* the bodies sorted by name, for body_index */
    vr_anchor *anchors;
    vr_conn *conns;
    vr_point *points;
    vr_tri *tris;
    double lo[3], hi[3]; /* bounding box of every location */
    double centre[3], diag;
    double up[3];
    double W[9]; /* model -> world rotation, row-major: world = W model */
    double floor; /* height (along up) of the ground grid */
} vr_scene;

/* Text output with '.' decimals whatever the locale; the first failure
 * sticks. */
typedef struct vr_out {
    FILE *f;
    int failed;
    int err; /* the errno value of the first failure */
} vr_out;

void vr_printf(vr_out *o, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;
void vr_num(vr_out *o, double x);
void vr_vec(vr_out *o, const double v[3]);
void vr_string(vr_out *o, const char *s); /* quoted, escaped */

/* Message into the caller's errbuf; returns status. */
int vr_fail(const vr_msg *m, int status, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

/* The start of every writer: *m is the caller's errbuf, errsize, emptied;
 * reads opts (NULL: defaults) into *dst; EOM_ERR_ARGUMENT for a bad
 * struct_size or option, the message in *m. */
int vr_options(const eom_vrml_options *opts, eom_vrml_options *dst, char *errbuf, size_t errsize,
               vr_msg *m);

/* Builds the scene of sys; res must be its linearisation.  Failures go
 * to *m, which the scene keeps for the writer's. */
int vr_scene_build(const eom_system *sys, const eom_result *res, const eom_vrml_options *o,
                   const vr_msg *m, vr_scene *sc);
void vr_scene_free(vr_scene *sc);

/* Small vector algebra. */
double vr_dot(const double a[3], const double b[3]);
double vr_norm(const double a[3]);
void vr_cross(const double a[3], const double b[3], double out[3]);
/* Rotation matrix (row-major) of the rotation vector r (Rodrigues). */
void vr_rotvec_matrix(const double r[3], double R[9]);
/* Axis and angle (out[0..2], out[3]) of a rotation matrix (row-major);
 * 0 0 1 0 for the identity. */
void vr_matrix_axis_angle(const double R[9], double out[4]);
/* Rotation (axis, angle) taking unit vector a to unit vector b. */
void vr_align(const double a[3], const double b[3], double out[4]);

#endif
