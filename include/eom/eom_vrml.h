/* libeom-vrml: VRML97 scenes of a system at rest and of its mode shapes.
 *
 * Copyright (C) 2026 the libeom developers.
 * SPDX-License-Identifier: GPL-2.0-or-later
 *
 * A separate library (libeom-vrml) on top of libeom.  It writes VRML97
 * ("#VRML V2.0 utf8") files that any VRML97 or X3D browser opens
 * (view3dscene, FreeWRL, ...):
 *   - the system at rest: every body as an ellipsoid of its inertia at its
 *     mass centre, every connector (spring, link, beam, actuator, sensor)
 *     as a cylinder between its ends, every point item as a small sphere
 *     with its axis, triangles as faces, the ground as a grid, the names of
 *     the bodies, and viewpoints that frame the whole system;
 *   - one mode: the same scene with every body moving through the mode
 *     shape (interpolators driven by a looping TimeSensor), connectors and
 *     triangles following the bodies, and the eigenvalue, natural frequency
 *     and damping written in the scene.
 * docs/vrml.md describes the drawing, the scaling of the motion and the
 * laws of the animation.
 *
 * The conventions of eom.h hold: status codes (EOM_OK or a negative
 * eom_status), no printing, no exit, no global state (separate calls may
 * run in separate threads at the same time; the arguments are only read).
 * Numbers are written in metres, with '.' as decimal point whatever the
 * locale.
 */
#ifndef EOM_VRML_H
#define EOM_VRML_H

#include "eom.h"
#include "eom_analysis.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Parts of the scene (eom_vrml_options.flags). */
#define EOM_VRML_NAMES 0x01      /* body names as Text (facing the viewer) */
#define EOM_VRML_GRID 0x02       /* the ground as a reference grid */
#define EOM_VRML_AXES 0x04       /* the model's x, y, z axes at its origin */
#define EOM_VRML_VIEWPOINTS 0x08 /* side, front and top viewpoints besides
                                    the default one */
#define EOM_VRML_DEFAULT_FLAGS 0x0f

/* Options.  Fill with eom_vrml_options_init, then change what you need.
 * The library reads only struct_size bytes: fields are only appended, so
 * a program built against an older header keeps working (the rule of
 * eom_analysis_options_init). */
typedef struct eom_vrml_options {
    size_t struct_size;  /* sizeof, set by eom_vrml_options_init */
    unsigned flags;      /* EOM_VRML_* (default EOM_VRML_DEFAULT_FLAGS) */
    double period;       /* s: one animation cycle of a mode (default 2),
                            whatever the mode's own frequency */
    int keys;            /* K: key frames per cycle (default 32); every
                            interpolator has K + 1 keys, t_k = k / K */
    double amplitude;    /* largest displacement of a body point (a mass
                            centre or an item's location on a body) in a
                            mode, as a fraction of the diagonal of the
                            system's bounding box (default 0.1) */
    double max_rotation; /* largest rotation of a body in a mode (rad,
                            default 0.35, 20 degrees): a body that the
                            mode's scale would turn further has its
                            rotation alone scaled down to this; the
                            translations keep the scale (docs/vrml.md) */
    double up[3];        /* the model's "up" direction; EOM_UNSET (default):
                            opposite to the sum of the weights' gravity
                            vectors, +z when there are no weights */
    /* Reserved (were errbuf, errsize before the message moved to the
     * per-call errbuf, errsize arguments of the writers: an options struct
     * is const in the call, docs/api.md); ignored, same layout. */
    void *reserved_ptr;
    size_t reserved_size;
    const char *caption; /* appended in parentheses to the system name in
                            every title ("v = 5 m/s": the point of a sweep
                            drawn), or NULL (default) */
} eom_vrml_options;

/* Defaults; sets struct_size to the caller's sizeof *opts, with the rule
 * of eom_analysis_options_init (eom_analysis.h): a shorter struct gets the
 * defaults for the fields it lacks, a longer one must be zero past this
 * library's layout, else EOM_ERR_ARGUMENT (the writers name the struct in
 * their errbuf). */
EOM_API int eom_vrml_options_init_size(eom_vrml_options *opts, size_t size);
EOM_API void (eom_vrml_options_init)(eom_vrml_options *opts);
#define eom_vrml_options_init(opts) EOM__INIT_SIZED(eom_vrml_options_init, opts)

/* Writes the scene of sys at rest to path (created or replaced).
 * res must be a linearisation of sys (its bodies are matched by name);
 * opts may be NULL for the defaults.  Returns EOM_OK, EOM_ERR_ARGUMENT
 * (NULL argument, bad struct_size, res not from sys), EOM_ERR_EMPTY (no
 * bodies), EOM_ERR_IO (path not writable) or EOM_ERR_NOMEM.
 * errbuf (may be NULL) receives the message of a failure, truncated to
 * errsize bytes, and "" on success (every writer here). */
EOM_API int eom_vrml_write_system(const eom_system *sys, const eom_result *res,
                                  const char *path, const eom_vrml_options *opts,
                                  char *errbuf, size_t errsize);

/* Writes the animation of mode k of an (0 <= k < eom_analysis_eigen_count)
 * to path.  an must be an analysis of res with EOM_ANALYSE_MODES
 * (EOM_ERR_UNSUPPORTED otherwise).  Body b's displacement at key t_k is
 * s * Re(v_b e^{i phi_k}), phi_k = 2 pi k / K, for an oscillatory mode
 * (Im lambda != 0), and s * Re(v_b) sin(phi_k / 2) for a real mode (out
 * and back once per cycle), where v_b is the body's 6 entries of
 * eom_analysis_mode(an, k) and s the scale of docs/vrml.md.  Translations
 * are written as PositionInterpolator keyValues (displacements of the mass
 * centre), rotations as OrientationInterpolator keyValues (axis and angle
 * of the rotation vector, about the mass centre). */
EOM_API int eom_vrml_write_mode(const eom_system *sys, const eom_result *res,
                                const eom_analysis *an, int k, const char *path,
                                const eom_vrml_options *opts, char *errbuf, size_t errsize);

/* 1 when mode k of an moves some body (its shape has a non-zero entry), is
 * not a structural zero (k < eom_analysis_structural_zeros: a free
 * rigid-body motion, not a mode) and is not the second member of a complex
 * pair (Im lambda < 0: the same motion as its conjugate), else 0.  Modes
 * are numbered k + 1 everywhere (file names, titles, the report, the
 * eigenvalue list of results.json). */
EOM_API int eom_vrml_mode_is_drawn(const eom_analysis *an, int k);

/* Writes dir/system.wrl and dir/mode_NN.wrl (NN = k + 1, two digits at
 * least, the numbering of the eigenvalue list) for every mode k with
 * eom_vrml_mode_is_drawn.  dir is created if it does not exist (its parent
 * must).  an may be NULL (system.wrl only).  *written (may be NULL)
 * receives the number of files written, also on failure. */
EOM_API int eom_vrml_write_all(const eom_system *sys, const eom_result *res,
                               const eom_analysis *an, const char *dir,
                               const eom_vrml_options *opts, int *written, char *errbuf,
                               size_t errsize);

#ifdef __cplusplus
}
#endif

#endif
