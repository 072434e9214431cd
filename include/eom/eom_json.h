/* libeom: loading JSON models (docs/model-format.md) into systems.
 *
 * Copyright (C) 2026 the libeom developers.
 * SPDX-License-Identifier: GPL-2.0-or-later
 *
 * A model is parsed once into an eom_json_model; its parameters can then be
 * overridden and the model built into any number of systems (a sweep
 * rebuilds it for every parameter value).  Error messages name the file,
 * the item (by name, else by its index in "items"), the field and, for JSON
 * syntax errors, the line and column.  Warnings (unknown fields or keys,
 * loaded with EOM_JSON_LENIENT) are raised on every system built from the
 * model.
 */
#ifndef EOM_JSON_H
#define EOM_JSON_H

#include "eom.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct eom_json_model eom_json_model;

/* Flags for eom_json_model_load_*.  By default an unknown field, top-level
 * key or item type is an error whose message suggests the nearest valid
 * names ("did you mean 'stiffness'?"); EOM_JSON_LENIENT makes them
 * warnings (the field or key is ignored, the item left out).
 * EOM_JSON_STRICT names the default; it cannot be combined with
 * EOM_JSON_LENIENT. */
#define EOM_JSON_STRICT 1
#define EOM_JSON_LENIENT 2

/* A new empty model; NULL only when memory runs out. */
EOM_API eom_json_model *eom_json_model_create(void);
/* The same with a caller's allocator (see eom_system_create_with_allocator)
 * for the model and every system built from it; NULL when memory runs out
 * or only one of the two functions is given. */
EOM_API eom_json_model *eom_json_model_create_with_allocator(eom_realloc_fn realloc_fn,
                                                             eom_free_fn free_fn, void *user);
EOM_API void eom_json_model_free(eom_json_model *model);
/* Message of the last error on model, or "" (borrowed).  Never NULL. */
EOM_API const char *eom_json_errmsg(const eom_json_model *model);

/* Parse a model file / a NUL-terminated string (source names it in
 * messages; NULL: "<string>").  Replaces what model held.  Checks the
 * structure of every item (types, field names, value types and lengths,
 * expressions); physics is checked when a built system is linearised. */
EOM_API int eom_json_model_load_file(eom_json_model *model, const char *path, int flags);
EOM_API int eom_json_model_load_string(eom_json_model *model, const char *json,
                                       const char *source, int flags);

/* The model's name ("Unnamed System" if none), borrowed. */
EOM_API const char *eom_json_model_name(const eom_json_model *model);

/* Parameters in file order, with their current values (after overrides,
 * expressions evaluated). */
EOM_API int eom_json_model_parameter_count(const eom_json_model *model);
EOM_API const char *eom_json_model_parameter_name(const eom_json_model *model, int index);
EOM_API double eom_json_model_parameter_value(const eom_json_model *model, int index);
/* The units ("m/s") and description of parameter index, given in the
 * object form of the file ({"value": 5, "units": "m/s", "description":
 * "forward speed"}); NULL when not given (the plain number form) or index
 * is out of range.  Borrowed: valid while the model lives. */
EOM_API const char *eom_json_model_parameter_units(const eom_json_model *model, int index);
EOM_API const char *eom_json_model_parameter_description(const eom_json_model *model, int index);
/* The index of the parameter called name, or -1. */
EOM_API int eom_json_model_parameter_index(const eom_json_model *model, const char *name);
/* Override a parameter declared in the file (EOM_ERR_UNKNOWN_PARAMETER
 * otherwise).  Parameters defined by expressions over it follow. */
EOM_API int eom_json_model_set_parameter(eom_json_model *model, const char *name, double value);

/* The same with VALUE given as text: a number or an expression of the
 * model format ("2*pi", "m/2", naming the model's parameters), evaluated
 * once with the current values.  Errors: those of the expression (quoting
 * it), then those of eom_json_model_set_parameter. */
EOM_API int eom_json_model_set_parameter_text(eom_json_model *model, const char *name,
                                              const char *text);

/* The coordinates (eom_coordinates of eom.h) of every system built from
 * model from now on: EOM_OK, or EOM_ERR_ARGUMENT for an unknown value.
 * EOM_COORDINATES_DEFAULT unless set. */
EOM_API int eom_json_model_set_coordinates(eom_json_model *model, int which);

/* Builds a new system from the model with the current parameter values.
 * On success *out is owned by the caller (eom_system_free). */
EOM_API int eom_json_model_build(eom_json_model *model, eom_system **out);

/* Convenience: load path, apply nset overrides (names[i] = values[i]) and
 * build.  On failure *out is NULL and a message is written to errbuf (if
 * not NULL, truncated to errsize). */
EOM_API int eom_json_load_file(const char *path, int flags, int nset, const char *const *names,
                               const double *values, eom_system **out, char *errbuf,
                               size_t errsize);

#ifdef __cplusplus
}
#endif

#endif
