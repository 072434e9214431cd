/* libeom: the field lists of every item type.
 *
 * Copyright (C) 2026 the libeom developers.
 * SPDX-License-Identifier: GPL-2.0-or-later
 *
 * Each item type's fields are declared once, here.  The lists generate the
 * descriptor structs of eom.h, the defaults applied by eom_<type>_init(),
 * the JSON keys of the model format and the field table that the Python
 * binding reads at run time (eom_item_field()).
 *
 * A list entry is X(KIND, member, default, flags, "documentation"):
 *   KIND     STRING (const char *), BODY (const char *, a body name),
 *            REAL (double), INT (int), VEC2 (double[2]), VEC3 (double[3]).
 *   default  a number for REAL/INT/VEC2/VEC3 (copied into every component;
 *            EOM_UNSET, a NaN, marks "not given"), or a string literal or
 *            NULL for STRING/BODY.
 *   flags    EOM_FIELD_REQUIRED or 0.
 * Fields are only ever appended to a list, never reordered or removed, so
 * that a caller compiled against an older header keeps working (see
 * struct_size in eom.h).
 */
#ifndef EOM_ITEMS_H
#define EOM_ITEMS_H

/* Field flags. */
#define EOM_FIELD_REQUIRED 1

/* Every descriptor starts with these. */
#define EOM_COMMON_FIELDS(X)                                                   \
    X(STRING, name, NULL, 0, "item name (required and unique for bodies)")     \
    X(STRING, group, NULL, 0, "free-form group label")

#define EOM_BODY_FIELDS(X)                                                     \
    X(VEC3, location, 0, 0, "mass centre (m)")                                 \
    X(REAL, mass, 0, 0, "mass (kg)")                                           \
    X(VEC3, momentsofinertia, 0, 0, "Ixx, Iyy, Izz about the mass centre (kg m^2)") \
    X(VEC3, productsofinertia, 0, 0, "Ixy, Iyz, Izx as positive integrals (kg m^2)") \
    X(VEC3, velocity, 0, 0, "reference velocity of the mass centre (m/s)")     \
    X(VEC3, angular_velocity, 0, 0, "reference angular velocity (rad/s)")

#define EOM_LOAD_FIELDS(X)                                                     \
    X(BODY, body, NULL, EOM_FIELD_REQUIRED, "body the load acts on")           \
    X(VEC3, location, EOM_UNSET, EOM_FIELD_REQUIRED, "point of application (m)") \
    X(VEC3, force, 0, 0, "force (N)")                                          \
    X(VEC3, moment, 0, 0, "moment (N m)")                                      \
    X(BODY, frame, "ground", 0, "body whose axes the load direction follows")

#define EOM_WEIGHT_FIELDS(X)                                                   \
    X(BODY, body, NULL, EOM_FIELD_REQUIRED, "body whose weight this is")       \
    X(VEC3, g, EOM_UNSET, 0, "gravity vector (m/s^2); unset: (0, 0, -9.81)")

#define EOM_SPRING_FIELDS(X)                                                   \
    X(BODY, body1, NULL, EOM_FIELD_REQUIRED, "first body")                     \
    X(BODY, body2, NULL, EOM_FIELD_REQUIRED, "second body")                    \
    X(VEC3, location1, EOM_UNSET, EOM_FIELD_REQUIRED, "end on body1 (m)")      \
    X(VEC3, location2, EOM_UNSET, EOM_FIELD_REQUIRED, "end on body2 (m)")      \
    X(REAL, stiffness, 0, 0, "stiffness (N/m, or N m/rad with twist)")         \
    X(REAL, damping, 0, 0, "damping (N s/m, or N m s/rad with twist)")         \
    X(REAL, inertia, 0, 0, "inertance (kg, or kg m^2 with twist)")             \
    X(REAL, preload, EOM_UNSET, 0, "given preload, tension positive (N or N m); unset: computed") \
    X(INT, twist, 0, 0, "0: acts along the line, 1: acts as a torsion about it")

/* The two ends of a line item (the link's and the coordinate's). */
#define EOM_LINE_ENDS(X)                                                       \
    X(BODY, body1, NULL, EOM_FIELD_REQUIRED, "first body")                     \
    X(BODY, body2, NULL, EOM_FIELD_REQUIRED, "second body")                    \
    X(VEC3, location1, EOM_UNSET, EOM_FIELD_REQUIRED, "end on body1 (m)")      \
    X(VEC3, location2, EOM_UNSET, EOM_FIELD_REQUIRED, "end on body2 (m)")

#define EOM_LINK_FIELDS(X)                                                     \
    EOM_LINE_ENDS(X)                                                           \
    X(INT, twist, 0, 0, "0: rigid in tension, 1: rigid in torsion")

#define EOM_POINT_FIELDS(X)                                                    \
    X(BODY, body1, NULL, EOM_FIELD_REQUIRED, "first (rolling or sliding) body") \
    X(BODY, body2, NULL, EOM_FIELD_REQUIRED, "second body (the surface)")      \
    X(VEC3, location, EOM_UNSET, EOM_FIELD_REQUIRED, "the point (m)")          \
    X(INT, forces, 0, 0, "number of forces carried, 0..3")                     \
    X(INT, moments, 0, 0, "number of moments carried, 0..3")                   \
    X(VEC3, axis, EOM_UNSET, 0, "axis (needed when forces or moments is 1 or 2)")

#define EOM_RIGID_POINT_FIELDS(X)                                              \
    EOM_POINT_FIELDS(X)                                                        \
    X(VEC3, rolling_axis, EOM_UNSET, 0, "axle of a rolling contact; unset: none")

#define EOM_FLEX_POINT_FIELDS(X)                                               \
    EOM_RIGID_POINT_FIELDS(X)                                                  \
    X(VEC2, stiffness, 0, 0, "translational (N/m) and torsional (N m/rad) stiffness") \
    X(VEC2, damping, 0, 0, "translational (N s/m) and torsional (N m s/rad) damping")

#define EOM_NH_POINT_FIELDS(X) EOM_POINT_FIELDS(X)

#define EOM_BEAM_FIELDS(X)                                                     \
    X(BODY, body1, NULL, EOM_FIELD_REQUIRED, "first body")                     \
    X(BODY, body2, NULL, EOM_FIELD_REQUIRED, "second body")                    \
    X(VEC3, location1, EOM_UNSET, EOM_FIELD_REQUIRED, "end on body1 (m)")      \
    X(VEC3, location2, EOM_UNSET, EOM_FIELD_REQUIRED, "end on body2 (m)")      \
    X(REAL, stiffness, 0, 0, "bending stiffness EI/L (N m)")

#define EOM_TRIANGLE_FIELDS(X)                                                 \
    X(BODY, body1, NULL, EOM_FIELD_REQUIRED, "body at corner 1")               \
    X(BODY, body2, NULL, EOM_FIELD_REQUIRED, "body at corner 2")               \
    X(BODY, body3, NULL, EOM_FIELD_REQUIRED, "body at corner 3")               \
    X(VEC3, location1, EOM_UNSET, EOM_FIELD_REQUIRED, "corner 1 (m)")          \
    X(VEC3, location2, EOM_UNSET, EOM_FIELD_REQUIRED, "corner 2 (m)")          \
    X(VEC3, location3, EOM_UNSET, EOM_FIELD_REQUIRED, "corner 3 (m)")          \
    X(REAL, modulus, 0, 0, "Young's modulus (Pa)")                             \
    X(REAL, thickness, 1, 0, "thickness (m)")                                  \
    X(REAL, psn_ratio, 0.5, 0, "Poisson's ratio")

#define EOM_ACTUATOR_FIELDS(X)                                                 \
    X(BODY, body1, NULL, EOM_FIELD_REQUIRED, "first body")                     \
    X(BODY, body2, NULL, EOM_FIELD_REQUIRED, "second body")                    \
    X(VEC3, location1, EOM_UNSET, EOM_FIELD_REQUIRED, "end on body1 (m)")      \
    X(VEC3, location2, EOM_UNSET, EOM_FIELD_REQUIRED, "end on body2 (m)")      \
    X(REAL, gain, 1, 0, "force (or moment) per unit input")                    \
    X(REAL, rategain, 0, 0, "force (or moment) per unit input rate")           \
    X(INT, twist, 0, 0, "0: pushes the ends apart, 1: twists them about the line") \
    X(STRING, units, NULL, 0, "units of the input, for reports")

#define EOM_SENSOR_FIELDS(X)                                                   \
    X(BODY, body1, NULL, EOM_FIELD_REQUIRED, "first body")                     \
    X(BODY, body2, NULL, EOM_FIELD_REQUIRED, "second body")                    \
    X(VEC3, location1, EOM_UNSET, EOM_FIELD_REQUIRED, "end on body1 (m)")      \
    X(VEC3, location2, EOM_UNSET, EOM_FIELD_REQUIRED, "end on body2 (m)")      \
    X(REAL, gain, 1, 0, "output per unit of the measured motion")             \
    X(INT, twist, 0, 0, "0: measures stretch, 1: measures twist about the line") \
    X(INT, order, 1, 0, "1 position, 2 velocity, 3 acceleration")              \
    X(INT, frame, 1, 0, "1 global, 0 local (body-fixed) frame")                \
    X(STRING, actuator, NULL, 0, "name of a paired actuator (feed-through)")   \
    X(STRING, units, NULL, 0, "units of the output, for reports")

/* A linear tyre (docs/manual.md): with v_lat the velocity of body1's
 * contact point relative to body2 along axis, in body1's axes, and V the
 * magnitude of its reference velocity, the lateral force F on body1 obeys
 * (sigma/V) dF/dt + F = -C v_lat / V. */
#define EOM_TYRE_FIELDS(X)                                                     \
    X(BODY, body1, NULL, EOM_FIELD_REQUIRED, "the wheel or the vehicle body")  \
    X(BODY, body2, "ground", 0, "the road")                                    \
    X(VEC3, location, EOM_UNSET, EOM_FIELD_REQUIRED, "the contact point (m)")  \
    X(VEC3, axis, EOM_UNSET, EOM_FIELD_REQUIRED, "lateral direction of the tyre force, fixed in body1") \
    X(REAL, cornering_stiffness, EOM_UNSET, EOM_FIELD_REQUIRED, "cornering stiffness C (N/rad, > 0)") \
    X(REAL, relaxation_length, 0, 0, "relaxation length sigma (m, >= 0); 0: no lag")

/* A physical coordinate (docs/manual.md "Coordinates"): it names a state.
 * Its value is what a position sensor (order 1, frame global, gain 1) with
 * the same fields reads; declared coordinates are the first position
 * states, in item order, and their rates the first velocity states. */
#define EOM_COORDINATE_FIELDS(X)                                               \
    EOM_LINE_ENDS(X)                                                           \
    X(INT, twist, 0, 0, "0: stretch along the line, 1: twist about it")

/* The item types: X(enum suffix, lower-case name, FIELD LIST macro). */
#define EOM_ITEM_TYPES(X)                                                      \
    X(BODY, body, EOM_BODY_FIELDS)                                             \
    X(LOAD, load, EOM_LOAD_FIELDS)                                             \
    X(WEIGHT, weight, EOM_WEIGHT_FIELDS)                                       \
    X(SPRING, spring, EOM_SPRING_FIELDS)                                       \
    X(LINK, link, EOM_LINK_FIELDS)                                             \
    X(RIGID_POINT, rigid_point, EOM_RIGID_POINT_FIELDS)                        \
    X(FLEX_POINT, flex_point, EOM_FLEX_POINT_FIELDS)                           \
    X(NH_POINT, nh_point, EOM_NH_POINT_FIELDS)                                 \
    X(BEAM, beam, EOM_BEAM_FIELDS)                                             \
    X(TRIANGLE_3, triangle_3, EOM_TRIANGLE_FIELDS)                             \
    X(TRIANGLE_5, triangle_5, EOM_TRIANGLE_FIELDS)                             \
    X(ACTUATOR, actuator, EOM_ACTUATOR_FIELDS)                                 \
    X(SENSOR, sensor, EOM_SENSOR_FIELDS)                                       \
    X(TYRE, tyre, EOM_TYRE_FIELDS)                                             \
    X(COORDINATE, coordinate, EOM_COORDINATE_FIELDS)

#endif
