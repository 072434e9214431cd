# libeom Python binding: finding and loading the shared library, prototypes.
# SPDX-License-Identifier: GPL-2.0-or-later
"""Loads libeom with ctypes and declares the prototypes the binding uses.

The library is looked for, in this order:

1. the file named by the environment variable ``EOM_LIBRARY``;
2. ``libeom.so.<major>`` or ``libeom.so`` next to the package (in the
   package folder, or the folder holding it);
3. the library folder of the install tree the package was installed with
   (``_libdir.py``, written by ``cmake --install``);
4. the system loader: ``libeom.so.<major>``, then
   ``ctypes.util.find_library("eom")``.

Then ``eom_version_number()`` must match the binding's version (same major
and minor; the patch level may differ), otherwise ImportError says which
library was found and which version it is.
"""

import ctypes
import ctypes.util
import os

from ._version import __version__, VERSION_MAJOR, VERSION_MINOR, VERSION_PATCH

VERSION_NUMBER = VERSION_MAJOR * 1000000 + VERSION_MINOR * 1000 + VERSION_PATCH

c_double_p = ctypes.POINTER(ctypes.c_double)
c_int_p = ctypes.POINTER(ctypes.c_int)
c_void_pp = ctypes.POINTER(ctypes.c_void_p)


def _candidates():
    env = os.environ.get("EOM_LIBRARY")
    if env:
        yield env, True
        return
    here = os.path.dirname(os.path.abspath(__file__))
    names = ("libeom.so.%d" % VERSION_MAJOR, "libeom.so")
    for folder in (here, os.path.dirname(here)):
        for n in names:
            p = os.path.join(folder, n)
            if os.path.exists(p):
                yield p, False
    try:
        from . import _libdir  # written at install time

        folder = os.path.normpath(os.path.join(here, _libdir.LIBDIR_FROM_PACKAGE))
        for n in names:
            p = os.path.join(folder, n)
            if os.path.exists(p):
                yield p, False
    except ImportError:
        pass
    yield names[0], False
    found = ctypes.util.find_library("eom")
    if found:
        yield found, False


def _load():
    errors = []
    for path, explicit in _candidates():
        try:
            return ctypes.CDLL(path), path
        except OSError as e:
            if explicit:
                raise ImportError("eom: cannot load EOM_LIBRARY=%s: %s" % (path, e)) from None
            errors.append("%s: %s" % (path, e))
    raise ImportError("eom: libeom not found (set EOM_LIBRARY to the path of libeom.so.%d); tried:\n  %s"
                      % (VERSION_MAJOR, "\n  ".join(errors)))


lib, path = _load()

lib.eom_version_number.restype = ctypes.c_int
lib.eom_version_number.argtypes = []
lib.eom_version_string.restype = ctypes.c_char_p
lib.eom_version_string.argtypes = []
library_version_number = lib.eom_version_number()
library_version = lib.eom_version_string().decode()
if library_version_number // 1000 != VERSION_NUMBER // 1000:
    raise ImportError(
        "eom: the library %s is libeom %s (version number %d) but this Python binding is %s "
        "and needs libeom %d.%d.x; set EOM_LIBRARY to a matching libeom.so"
        % (path, library_version, library_version_number, __version__, VERSION_MAJOR, VERSION_MINOR))

_P = ctypes.c_void_p
_I = ctypes.c_int
_D = ctypes.c_double
_S = ctypes.c_char_p
_U = ctypes.c_uint


class FieldInfo(ctypes.Structure):
    _fields_ = [("name", _S), ("kind", _I), ("offset", ctypes.c_size_t), ("flags", _I),
                ("default_number", _D), ("default_string", _S), ("doc", _S)]


class Preload(ctypes.Structure):
    _fields_ = [("name", _S), ("item", _I), ("type", _I), ("kind", _I), ("count", _I),
                ("values", c_double_p)]


class Boundary(ctypes.Structure):
    _fields_ = [("value", _D), ("kind", _I), ("re", _D), ("im", _D), ("direction", _I)]


class AnalysisOptions(ctypes.Structure):
    _fields_ = [("struct_size", ctypes.c_size_t), ("flags", _U), ("rank_tol", _D),
                ("minimal_tol", _D), ("deflation_tol", _D), ("max_structural", _I),
                ("nfreq", _I), ("freq_hz", c_double_p), ("fmin_hz", _D), ("fmax_hz", _D),
                ("ntime", _I), ("tmax", _D)]


BUILD_FN = ctypes.CFUNCTYPE(_I, _P, _D, c_void_pp)
PROGRESS_FN = ctypes.CFUNCTYPE(None, _P, _I, _I)


class SweepOptions(ctypes.Structure):
    _fields_ = [("struct_size", ctypes.c_size_t), ("jobs", _I), ("boundaries", _I),
                ("boundary_tol", _D), ("analysis", ctypes.POINTER(AnalysisOptions)),
                ("progress", PROGRESS_FN), ("progress_user", _P), ("reserved_ptr", _P),
                ("reserved_size", ctypes.c_size_t)]


_PROTOTYPES = {
    # eom.h
    "eom_strerror": (_S, [_I]),
    "eom_system_create": (_P, [_S]),
    "eom_system_free": (None, [_P]),
    "eom_system_name": (_S, [_P]),
    "eom_system_set_name": (_I, [_P, _S]),
    "eom_errmsg": (_S, [_P]),
    "eom_warning_count": (_I, [_P]),
    "eom_warning": (_S, [_P, _I]),
    "eom_clear_warnings": (None, [_P]),
    "eom_item_type_name": (_S, [_I]),
    "eom_item_type_from_name": (_I, [_S]),
    "eom_item_desc_size": (ctypes.c_size_t, [_I]),
    "eom_item_field_count": (_I, [_I]),
    "eom_item_field": (ctypes.POINTER(FieldInfo), [_I, _I]),
    "eom_item_init_size": (_I, [_I, _P, ctypes.c_size_t]),
    "eom_add_item": (_I, [_P, _I, _P]),
    "eom_system_item_count": (_I, [_P]),
    "eom_system_item": (_P, [_P, _I, c_int_p]),
    "eom_linearise": (_I, [_P, c_void_pp]),
    "eom_result_free": (None, [_P]),
    "eom_result_matrix": (c_double_p, [_P, _I, c_int_p, c_int_p]),
    "eom_result_dimension": (_I, [_P, _I]),
    "eom_result_name": (_S, [_P]),
    "eom_result_input_name": (_S, [_P, _I]),
    "eom_result_state_name": (_S, [_P, _I]),
    "eom_ss_state_name": (_S, [_P, _I]),
    "eom_system_set_coordinates": (_I, [_P, _I]),
    "eom_result_output_name": (_S, [_P, _I]),
    "eom_result_input_units": (_S, [_P, _I]),
    "eom_result_output_units": (_S, [_P, _I]),
    "eom_result_body_name": (_S, [_P, _I]),
    "eom_result_deflection": (c_double_p, [_P, _I]),
    "eom_result_preload_count": (_I, [_P]),
    "eom_result_preload": (ctypes.POINTER(Preload), [_P, _I]),
    "eom_result_warning_count": (_I, [_P]),
    "eom_result_warning": (_S, [_P, _I]),
    # eom_json.h
    "eom_json_model_create": (_P, []),
    "eom_json_model_free": (None, [_P]),
    "eom_json_errmsg": (_S, [_P]),
    "eom_json_model_load_file": (_I, [_P, _S, _I]),
    "eom_json_model_load_string": (_I, [_P, _S, _S, _I]),
    "eom_json_model_name": (_S, [_P]),
    "eom_json_model_parameter_count": (_I, [_P]),
    "eom_json_model_parameter_name": (_S, [_P, _I]),
    "eom_json_model_parameter_value": (_D, [_P, _I]),
    "eom_json_model_set_parameter": (_I, [_P, _S, _D]),
    "eom_json_model_set_parameter_text": (_I, [_P, _S, _S]),
    "eom_json_model_build": (_I, [_P, c_void_pp]),
    # eom_analysis.h
    "eom_ss_from_result": (_I, [_P, c_void_pp]),
    "eom_ss_free": (None, [_P]),
    "eom_ss_dimension": (_I, [_P, _I]),
    "eom_ss_matrix": (c_double_p, [_P, _I, c_int_p, c_int_p]),
    "eom_ss_explicit": (_I, [_P, _D, c_void_pp]),
    "eom_analysis_options_init_size": (_I, [_P, ctypes.c_size_t]),
    "eom_analyse_result": (_I, [_P, ctypes.POINTER(AnalysisOptions), c_void_pp]),
    "eom_analysis_free": (None, [_P]),
    "eom_analysis_errmsg": (ctypes.c_char_p, [_P]),
    "eom_analysis_status": (_I, [_P, _U]),
    "eom_analysis_explicit": (_P, [_P]),
    "eom_analysis_minimal": (_P, [_P]),
    "eom_analysis_eigen_count": (_I, [_P]),
    "eom_analysis_eigenvalues": (c_double_p, [_P]),
    "eom_analysis_structural_zeros": (_I, [_P]),
    "eom_analysis_root_counts": (_I, [_P, c_int_p, c_int_p, c_int_p]),
    "eom_analysis_eigen_property": (c_double_p, [_P, _I]),
    "eom_analysis_mode": (c_double_p, [_P, _I]),
    "eom_analysis_centre": (c_double_p, [_P, _I, _I]),
    "eom_analysis_zero_count": (_I, [_P]),
    "eom_analysis_zeros": (c_double_p, [_P]),
    "eom_analysis_zeros_dropped": (_I, [_P, c_int_p]),
    "eom_analysis_gain": (c_double_p, [_P, c_int_p, c_int_p]),
    "eom_analysis_hsv_count": (_I, [_P]),
    "eom_analysis_hsv": (c_double_p, [_P]),
    "eom_analysis_freq_count": (_I, [_P]),
    "eom_analysis_frequencies": (c_double_p, [_P]),
    "eom_analysis_freq_response": (c_double_p, [_P]),
    "eom_analysis_time_count": (_I, [_P]),
    "eom_analysis_times": (c_double_p, [_P]),
    "eom_analysis_impulse": (c_double_p, [_P]),
    "eom_analysis_step": (c_double_p, [_P]),
    "eom_sweep_options_init_size": (_I, [_P, ctypes.c_size_t]),
    "eom_sweep_run": (_I, [BUILD_FN, _P, _I, c_double_p, ctypes.POINTER(SweepOptions), c_void_pp]),
    "eom_sweep_free": (None, [_P]),
    "eom_sweep_count": (_I, [_P]),
    "eom_sweep_errmsg": (ctypes.c_char_p, [_P]),
    "eom_sweep_value": (_D, [_P, _I]),
    "eom_sweep_analysis": (_P, [_P, _I]),
    "eom_sweep_result": (_P, [_P, _I]),
    "eom_sweep_boundary_count": (_I, [_P]),
    "eom_sweep_boundary": (ctypes.POINTER(Boundary), [_P, _I]),
}

for _name, (_res, _args) in _PROTOTYPES.items():
    _f = getattr(lib, _name)
    _f.restype = _res
    _f.argtypes = _args


def init_struct(struct_type, init_size_fn):
    """A ctypes struct filled with the library's defaults by its
    *_init_size, which writes only the bytes of this binding's layout."""
    s = struct_type()
    status = init_size_fn(ctypes.byref(s), ctypes.sizeof(s))
    if status:
        raise RuntimeError("%s(%d bytes) failed with status %d"
                           % (init_size_fn.__name__, ctypes.sizeof(s), status))
    return s


def text(b):
    """A borrowed C string as str (None stays None)."""
    return None if b is None else b.decode("utf-8", "replace")
