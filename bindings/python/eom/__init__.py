# libeom Python binding (ctypes; no compiled code).
# SPDX-License-Identifier: GPL-2.0-or-later
"""Linearised equations of motion of multibody systems (libeom).

    import eom
    sys = eom.load("smd.json", k=20)        # or eom.System("name").add_body(...)
    ss = sys.linearise()                    # E x' = A x + B u, y = C x + D u
    an = ss.analyse()                       # eigenvalues, modes, zeros, ...
    sw = eom.sweep("bicycle.json", "v", eom.sweep_values(0, 0.2, 10))

Every array returned is a numpy array owned by Python (a copy of the
library's data).  Native handles are freed exactly once: by close(), by
leaving a ``with`` block, or when the object is garbage collected.  Library
errors raise EomError (message and .status); library warnings go through
the warnings module with category EomWarning.  See docs/python.md.
"""

import collections
import contextlib
import ctypes
import enum
import errno
import inspect
import math
import operator
import os
import signal
import sys
import threading
import warnings
import weakref

import numpy as np

from ._version import __version__
from . import _lib
from ._lib import lib, text, c_double_p
from ._items import ITEM_TYPES, BY_NAME, Field, _real
from . import _control
from ._control import DiscreteStateSpace
from ._study import study  # libeom-study, loaded on first use (docs/study.md)

__all__ = [
    "__version__", "System", "StateSpace", "Analysis", "Model", "SweepResult", "EomError", "EomWarning",
    "EomFileNotFoundError",
    "Status", "load", "loads", "sweep", "sweep_values", "item_types", "item_fields",
    "FrequencyResponse", "TimeResponse", "ExplicitStateSpace", "Boundary", "Field",
    "library_version", "library_path", "study", "ANALYSE_MODES", "ANALYSE_MINIMAL", "ANALYSE_ZEROS",
    "ANALYSE_GAIN", "ANALYSE_HSV", "ANALYSE_FREQUENCY", "ANALYSE_TIME", "ANALYSE_ALL",
]

library_version = _lib.library_version
library_path = _lib.path


def __dir__():
    """The API only: the private modules and helpers stay out of dir(eom)."""
    return sorted(__all__)

# ---- Status codes and errors ---------------------------------------------


class Status(enum.IntEnum):
    """The status codes of eom.h (EOM_<name>); a test checks them against
    the header."""
    OK = 0
    ERR_NOMEM = -1
    ERR_ARGUMENT = -2
    ERR_UNKNOWN_BODY = -3
    ERR_DUPLICATE_NAME = -4
    ERR_GROUND_REDEFINED = -5
    ERR_COUNT = -6
    ERR_AXIS = -7
    ERR_ZERO_LENGTH = -8
    ERR_SELF_JOINED = -9
    ERR_MISSING_FIELD = -10
    ERR_NOT_FINITE = -11
    ERR_OFF_AXIS_SPIN = -12
    ERR_NOT_EQUILIBRIUM = -13
    ERR_UNDEFINED_OUTPUT = -14
    ERR_UNKNOWN_ACTUATOR = -15
    ERR_INVALID_VALUE = -16
    ERR_NUMERICAL = -17
    ERR_PARSE = -18
    ERR_TYPE = -19
    ERR_UNKNOWN_TYPE = -20
    ERR_UNKNOWN_FIELD = -21
    ERR_EXPRESSION = -22
    ERR_UNKNOWN_PARAMETER = -23
    ERR_IO = -24
    ERR_DEGENERATE = -25
    ERR_EMPTY = -26
    ERR_UNSUPPORTED = -27


def _status(code):
    try:
        return Status(code)
    except ValueError:
        return code


class EomError(Exception):
    """A libeom call failed.  str(e) is the library's message (eom_errmsg /
    eom_json_errmsg, which names the item and the field at fault); .status
    is the status code (a Status, or a plain int for a code newer than this
    binding) and .status_name its name in eom.h ("EOM_ERR_UNKNOWN_BODY")."""

    def __init__(self, message, status):
        super().__init__(message)
        self.message = message
        self.status = _status(status)

    @property
    def status_name(self):
        if isinstance(self.status, Status):
            return "EOM_" + self.status.name
        return "EOM status %d" % self.status

    def __reduce__(self):
        return (type(self), (self.message, int(self.status)))


class EomFileNotFoundError(EomError, FileNotFoundError):
    """A model file that is not there: both EomError (status ERR_IO) and
    FileNotFoundError, so that either except clause catches it."""

    def __init__(self, message, status, path=None):
        EomError.__init__(self, message, status)
        self.errno, self.strerror, self.filename = errno.ENOENT, message, path

    def __str__(self):
        return self.message

    def __reduce__(self):
        return (EomFileNotFoundError, (self.message, int(self.status), self.filename))


class EomWarning(UserWarning):
    """A warning raised by libeom (loader, builder or linearisation)."""


def _error(status, message):
    if not message:
        message = text(lib.eom_strerror(status))
    return EomError(message, status)


_PACKAGE_DIR = os.path.dirname(os.path.abspath(__file__)) + os.sep


def _warn(messages):
    """Warns with the line of the first caller outside this package."""
    f, level = sys._getframe(0), 1
    while f is not None and f.f_code.co_filename.startswith(_PACKAGE_DIR):
        f, level = f.f_back, level + 1
    for m in messages:
        warnings.warn(m, EomWarning, stacklevel=level)


# ---- Handles -------------------------------------------------------------


class _Handle:
    """Owns one native pointer, freed exactly once: by close(), __exit__ or
    the finaliser (weakref.finalize runs its function at most once)."""

    __slots__ = ("_ptr", "_finalizer", "__weakref__")

    def _own(self, ptr, free):
        self._ptr = ptr
        self._finalizer = weakref.finalize(self, free, ptr)

    @property
    def closed(self):
        return not self._finalizer.alive

    def close(self):
        """Frees the native object now (further calls do nothing)."""
        self._finalizer()

    def _handle(self):
        if not self._finalizer.alive:
            raise ValueError("%s is closed" % type(self).__name__)
        return self._ptr

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False


def _copy(ptr, n):
    """n doubles at a borrowed pointer, copied into a new array."""
    if n <= 0 or not ptr:
        return np.zeros(0)
    return np.ctypeslib.as_array(ptr, shape=(n,)).copy()


def _copy_complex(ptr, n):
    d = _copy(ptr, 2 * n)
    if d.size == 0:
        return np.zeros(0, dtype=complex)
    return d.view(np.complex128).copy()


def _matrix(ptr, rows, cols):
    """A borrowed column-major matrix, copied into a C-ordered array."""
    if rows <= 0 or cols <= 0 or not ptr:
        return np.zeros((max(rows, 0), max(cols, 0)))
    flat = np.ctypeslib.as_array(ptr, shape=(rows * cols,))
    # np.array copies always (ascontiguousarray would return a view of the
    # library's memory for a single row or column).
    return np.array(flat.reshape(cols, rows).T, order="C", copy=True)


# ---- Item types ----------------------------------------------------------


def item_types():
    """The names of the item types, in the library's order."""
    return [t.name for t in ITEM_TYPES]


def item_fields(type_name):
    """The fields (eom.Field) of an item type, common fields first."""
    return list(_item_type(type_name).fields)


def _item_type(type_name):
    t = BY_NAME.get(type_name)
    if t is None:
        raise ValueError("unknown item type '%s' (types: %s)" % (type_name, ", ".join(BY_NAME)))
    return t


# ---- Systems -------------------------------------------------------------


class System(_Handle):
    """A multibody system (eom_system).  System(name) makes an empty one
    (ground only); add items with add_body(...), add_spring(...) ... (one
    method per item type, the model-format field names as keyword
    arguments), or load one with eom.load().  A system is used by one
    thread at a time."""

    __slots__ = ("_nwarned",)

    def __init__(self, name=None):
        ptr = lib.eom_system_create(None if name is None else _encode(name, "name"))
        if not ptr:
            raise MemoryError("eom_system_create failed")
        self._adopt(ptr)

    def _adopt(self, ptr):
        self._own(ptr, lib.eom_system_free)
        self._nwarned = 0

    @classmethod
    def _from_pointer(cls, ptr):
        obj = cls.__new__(cls)
        obj._adopt(ptr)
        return obj

    @property
    def name(self):
        return text(lib.eom_system_name(self._handle()))

    @name.setter
    def name(self, value):
        self._check(lib.eom_system_set_name(self._handle(), _encode(value, "name")))

    def _check(self, status):
        if status:
            raise _error(status, text(lib.eom_errmsg(self._handle())))

    def _new_warnings(self):
        h = self._handle()
        n = lib.eom_warning_count(h)
        while self._nwarned < n:
            m = text(lib.eom_warning(h, self._nwarned))
            self._nwarned += 1
            yield m

    def _emit_warnings(self):
        _warn(list(self._new_warnings()))

    @property
    def warnings(self):
        """Every warning raised on the system so far, oldest first."""
        h = self._handle()
        return [text(lib.eom_warning(h, i)) for i in range(lib.eom_warning_count(h))]

    def add(self, type_name, **fields):
        """Adds an item of the named type; returns its index.  The same as
        add_<type_name>(**fields)."""
        return self._add(_item_type(type_name), "add", fields)

    def _add(self, t, method, fields):
        h = self._handle()
        desc = t.new_desc()
        keep = t.fill(desc, fields, method)
        self._check(lib.eom_add_item(h, t.index, ctypes.byref(desc)))
        del keep  # the library has copied the strings
        self._emit_warnings()
        return lib.eom_system_item_count(h) - 1

    def __len__(self):
        return lib.eom_system_item_count(self._handle())

    def item(self, index):
        """The stored item index: (type name, dict of its fields)."""
        h = self._handle()
        index = _index(index, "System.item(): index")
        if not -len(self) <= index < len(self):
            raise IndexError("item index out of range")
        if index < 0:
            index += len(self)
        kind = ctypes.c_int()
        p = lib.eom_system_item(h, index, ctypes.byref(kind))
        t = ITEM_TYPES[kind.value]
        return t.name, t.to_dict(t.struct.from_address(p))

    def items(self):
        """All items as (type name, fields) pairs."""
        return [self.item(i) for i in range(len(self))]

    def linearise(self, coordinates="physical"):
        """Linearises the system about its reference state (eom_linearise);
        returns a StateSpace.  coordinates: "physical" (the coordinate items
        and bodies' own motions, named: ss.state_names; the default) or
        "orthonormal" (EoM's states q1 .., w1 ..).  Raises EomError naming the item
        and field at fault; warnings go through the warnings module
        (EomWarning)."""
        h = self._handle()
        if coordinates not in ("orthonormal", "physical"):
            raise ValueError("linearise(): coordinates must be 'orthonormal' or 'physical', "
                             "not %r" % (coordinates,))
        _check_ss(lib.eom_system_set_coordinates(h, 0 if coordinates == "physical" else 1),
                  "eom_system_set_coordinates")
        out = ctypes.c_void_p()
        status = lib.eom_linearise(h, ctypes.byref(out))
        if status:
            err = _error(status, text(lib.eom_errmsg(h)))
            self._emit_warnings()
            raise err
        ss = StateSpace._from_result(out.value)
        self._emit_warnings()
        return ss

    linearize = linearise

    def __repr__(self):
        if self.closed:
            return "<eom.System (closed)>"
        return "<eom.System %r, %d items>" % (self.name, len(self))


def _encode(value, what):
    if isinstance(value, bytes):
        b = value
    elif isinstance(value, str):
        b = value.encode("utf-8")
    else:
        raise TypeError("%s must be a string, not %s" % (what, type(value).__name__))
    if b"\0" in b:
        raise ValueError("%s contains a NUL character" % what)
    return b


# ---- Arguments passed to C: checked here, so that no value is cut, cast or
# read past its end on the way (docs/python.md, "Arguments").

_INT_MAX = 2**31 - 1  # the C ints of the API (counts, sizes)


def _finite(value, where, minimum=None):
    """A finite float: TypeError for a non-number, ValueError for NaN, an
    infinity or a value below minimum."""
    x = _real(value, where)
    if not math.isfinite(x):
        raise ValueError("%s must be finite, not %r" % (where, value))
    if minimum is not None and x < minimum:
        raise ValueError("%s must be at least %g, not %r" % (where, minimum, value))
    return x


def _count(value, where, minimum, maximum=_INT_MAX):
    """An integer in minimum..maximum (a C int): TypeError for a
    non-integer, ValueError outside the range."""
    v = _index(value, where)
    if not minimum <= v <= maximum:
        raise ValueError("%s must be an integer in %d..%d, not %r" % (where, minimum, maximum, value))
    return v


def _index(value, where):
    """value as a Python int (integral floats accepted, as in fields)."""
    if isinstance(value, (str, bytes)) or np.ndim(value) != 0:
        raise TypeError("%s must be an integer, not %s" % (where, type(value).__name__))
    try:
        return operator.index(value)
    except TypeError:
        x = _real(value, where)
        if not math.isfinite(x) or x != math.floor(x):
            raise ValueError("%s must be an integer, not %r" % (where, value)) from None
        return int(x)


def _float_array(value, where, minimum=None):
    """A one-dimensional array of finite numbers (at most _INT_MAX, as C
    counts them in an int), contiguous, as a C double array."""
    if isinstance(value, (str, bytes)):
        raise TypeError("%s must be a sequence of numbers, not a string" % where)
    a = np.asarray(value)
    if a.dtype.kind not in "biuf":
        raise TypeError("%s must be a sequence of numbers, not %s of %s"
                        % (where, type(value).__name__, a.dtype))
    if a.ndim != 1:
        raise ValueError("%s must be one-dimensional, not of shape %s" % (where, a.shape))
    if a.size > _INT_MAX:
        raise ValueError("%s has %d values, more than a C int counts (%d)" % (where, a.size, _INT_MAX))
    a = np.ascontiguousarray(a, dtype=float)
    if not np.all(np.isfinite(a)):
        raise ValueError("%s must be finite (value %d is %r)"
                         % (where, int(np.flatnonzero(~np.isfinite(a))[0]),
                            float(a[~np.isfinite(a)][0])))
    if minimum is not None and a.size and a.min() < minimum:
        raise ValueError("%s must be at least %g (value %d is %r)"
                         % (where, minimum, int(np.argmin(a)), float(a.min())))
    return a


def _path(value, what):
    """A file name as bytes (str, bytes or os.PathLike), without NUL."""
    b = os.fsencode(value)
    if b"\0" in b:
        raise ValueError("%s contains a NUL character" % what)
    return b


def _make_adder(t):
    method = "add_" + t.name

    def adder(self, **fields):
        return self._add(t, method, fields)

    adder.__name__ = adder.__qualname__ = method
    lines = ["Adds a %s item (eom_add_%s); returns its index in the system.\n" % (t.name, t.name),
             "Keyword arguments (model-format field names; vectors as sequences or arrays):"]
    for f in t.fields:
        if f.kind in ("string", "body"):
            dflt = "required" if f.required else repr(f.default)
        else:
            dflt = "required" if f.required else ("unset" if math.isnan(f.default) else repr(f.default))
        lines.append("  %s (%s, %s): %s" % (f.name, f.kind, dflt, f.doc))
    adder.__doc__ = "\n".join(lines)
    adder.__signature__ = inspect.Signature(
        [inspect.Parameter("self", inspect.Parameter.POSITIONAL_OR_KEYWORD)] +
        [inspect.Parameter(f.name, inspect.Parameter.KEYWORD_ONLY, default=f.default)
         for f in t.fields])
    return method, adder


for _t in ITEM_TYPES:
    _m, _f = _make_adder(_t)
    setattr(System, _m, _f)
del _t, _m, _f

# ---- State spaces ----------------------------------------------------------

# enum eom_matrix, eom_dimension (eom.h)
_EOM_A, _EOM_B, _EOM_C, _EOM_D, _EOM_E, _EOM_PHI = range(6)
(_DIM_STATES, _DIM_INPUTS, _DIM_OUTPUTS, _DIM_BODIES, _DIM_COORDINATES, _DIM_CONSTRAINTS,
 _DIM_NH_CONSTRAINTS, _DIM_DOF, _DIM_ITEMS) = range(9)
_DIMENSIONS = {"states": _DIM_STATES, "inputs": _DIM_INPUTS, "outputs": _DIM_OUTPUTS,
               "bodies": _DIM_BODIES, "coordinates": _DIM_COORDINATES,
               "constraints": _DIM_CONSTRAINTS, "nh_constraints": _DIM_NH_CONSTRAINTS,
               "dof": _DIM_DOF, "items": _DIM_ITEMS}
_PRELOAD_KINDS = ("tension", "point", "beam", "stress")

ExplicitStateSpace = collections.namedtuple("ExplicitStateSpace", "A B C D phys state_names",
                                            defaults=(None,))
ExplicitStateSpace.__doc__ = """The explicit form x1' = A x1 + B u, y = C x1 + D u
(eom_ss_explicit); phys maps the explicit states to body motions;
state_names names them (the descriptor's states it keeps), or is None when
the explicit states mix them."""


def _check_ss(status, what):
    if status:
        raise _error(status, "%s: %s" % (what, text(lib.eom_strerror(status))))


class StateSpace(_Handle):
    """The linearised equations of motion E x' = A x + B u, y = C x + D u of
    a system (an eom_result).  A, B, C, D, E and phys (EOM_PHI: 6 body
    motions x, y, z, rx, ry, rz per body, by states) are numpy arrays;
    input_names, output_names, input_units, output_units and body_names are
    lists; preloads maps item names ("#index" for an unnamed item) to arrays
    (preload_kinds to 'tension', 'point', 'beam' or 'stress');
    deflections maps body names to arrays of 6; warnings lists the warnings
    raised while it was built; dimensions is a dict (states, inputs,
    outputs, bodies, coordinates, constraints, nh_constraints, dof, items).
    The matrices are copies: they stay valid after close()."""

    __slots__ = ("name", "A", "B", "C", "D", "E", "phys", "input_names", "output_names",
                 "state_names", "input_units", "output_units", "body_names", "preloads", "preload_kinds",
                 "deflections", "warnings", "dimensions")

    def __init__(self):
        raise TypeError("a StateSpace is made by System.linearise()")

    @classmethod
    def _from_result(cls, ptr):
        self = cls.__new__(cls)
        self._own(ptr, lib.eom_result_free)
        r = ptr
        self.dimensions = {k: lib.eom_result_dimension(r, v) for k, v in _DIMENSIONS.items()}
        rows, cols = ctypes.c_int(), ctypes.c_int()
        for attr, which in (("A", _EOM_A), ("B", _EOM_B), ("C", _EOM_C), ("D", _EOM_D),
                            ("E", _EOM_E), ("phys", _EOM_PHI)):
            p = lib.eom_result_matrix(r, which, ctypes.byref(rows), ctypes.byref(cols))
            setattr(self, attr, _matrix(p, rows.value, cols.value))
        self.name = text(lib.eom_result_name(r))
        ni, no = self.dimensions["inputs"], self.dimensions["outputs"]
        self.input_names = [text(lib.eom_result_input_name(r, i)) for i in range(ni)]
        self.output_names = [text(lib.eom_result_output_name(r, i)) for i in range(no)]
        self.state_names = [text(lib.eom_result_state_name(r, i))
                            for i in range(self.dimensions["states"])]
        self.input_units = [text(lib.eom_result_input_units(r, i)) for i in range(ni)]
        self.output_units = [text(lib.eom_result_output_units(r, i)) for i in range(no)]
        nb = self.dimensions["bodies"]
        self.body_names = [text(lib.eom_result_body_name(r, i)) for i in range(nb)]
        self.deflections = {self.body_names[i]: _copy(lib.eom_result_deflection(r, i), 6)
                            for i in range(nb)}
        self.preloads, self.preload_kinds = {}, {}
        for i in range(lib.eom_result_preload_count(r)):
            p = lib.eom_result_preload(r, i).contents
            key = text(p.name) or "#%d" % p.item
            while key in self.preloads:  # two items of one name: the later gets its index
                key = "%s#%d" % (key, p.item)
            self.preloads[key] = _copy(p.values, p.count)
            self.preload_kinds[key] = (_PRELOAD_KINDS[p.kind] if 0 <= p.kind < len(_PRELOAD_KINDS)
                                       else p.kind)
        self.warnings = [text(lib.eom_result_warning(r, i))
                         for i in range(lib.eom_result_warning_count(r))]
        return self

    @property
    def states(self):
        return self.dimensions["states"]

    @property
    def inputs(self):
        return self.dimensions["inputs"]

    @property
    def outputs(self):
        return self.dimensions["outputs"]

    def analyse(self, flags=None, **options):
        """Analyses the state space (eom_analyse_result); returns an
        Analysis.  flags: ANALYSE_* (default ANALYSE_ALL).  Options (see
        eom_analysis_options in eom_analysis.h): rank_tol, minimal_tol,
        deflation_tol, max_structural, nfreq, freq_hz (a sequence of Hz),
        fmin_hz, fmax_hz, ntime, tmax."""
        opts, keep = _analysis_options(flags, options, "analyse()")
        out = ctypes.c_void_p()
        status = lib.eom_analyse_result(self._handle(), ctypes.byref(opts), ctypes.byref(out))
        del keep
        if status:
            # a failed analysis is handed back with its message (eom_analysis_errmsg)
            msg = text(lib.eom_analysis_errmsg(out.value)) if out.value else ""
            lib.eom_analysis_free(out.value)
            raise _error(status, msg or "eom_analyse: %s" % text(lib.eom_strerror(status)))
        try:
            return Analysis._from_pointer(out.value, self.dimensions, self.warnings)
        finally:
            lib.eom_analysis_free(out.value)

    analyze = analyse

    def explicit(self, tol=0.0):
        """The explicit state space (eom_ss_explicit): algebraic states
        eliminated.  tol: rank tolerance, 0 for the default."""
        tol = _finite(tol, "explicit(): tol", 0.0)
        ss, ex = ctypes.c_void_p(), ctypes.c_void_p()
        _check_ss(lib.eom_ss_from_result(self._handle(), ctypes.byref(ss)), "eom_ss_from_result")
        try:
            _check_ss(lib.eom_ss_explicit(ss.value, float(tol), ctypes.byref(ex)),
                      "eom_ss_explicit")
            try:
                mats = [_ss_matrix(ex.value, w) for w in (_EOM_A, _EOM_B, _EOM_C, _EOM_D, _EOM_PHI)]
                names = [text(lib.eom_ss_state_name(ex.value, i)) for i in range(mats[0].shape[0])]
                return ExplicitStateSpace(*mats, names if all(n is not None for n in names)
                                          else None)
            finally:
                lib.eom_ss_free(ex.value)
        finally:
            lib.eom_ss_free(ss.value)

    def to_scipy(self, tol=0.0):
        """scipy.signal.StateSpace of the explicit realisation (needs scipy).

        What it drops: E (the algebraic states of massless bodies and
        constraints are eliminated first, see explicit(); a descriptor
        system that has no explicit form, e.g. a massless body that nothing
        holds, raises EomError), the physical-coordinate matrix phys, and
        the names of the states, inputs and outputs (scipy's StateSpace has
        none: keep ss.inputs / ss.outputs beside it)."""
        try:
            import scipy.signal
        except ImportError as e:
            raise ImportError("StateSpace.to_scipy() needs scipy, which is not installed "
                              "(Debian: apt install python3-scipy)") from e
        ex = self.explicit(tol)
        return scipy.signal.StateSpace(ex.A, ex.B, ex.C, ex.D)

    def discretise(self, dt, method="zoh"):
        """DiscreteStateSpace(A, B, C, D, dt) of explicit() sampled every dt
        seconds: method "zoh" (zero-order hold) or "tustin" (bilinear, as
        scipy.signal.cont2discrete's "bilinear")."""
        return _control.discretise(self, dt, method)

    discretize = discretise

    def simulate(self, t, u, x0=None):
        """(y, x) at the times t (increasing, any spacing) for the input u
        ((len(t), inputs), or (len(t),) for one input; None: zero) linear
        between the samples, from the state x0 of explicit() (None: zero):
        the shapes of scipy.signal.lsim's yout and xout."""
        return _control.simulate(self, t, u, x0)

    def freqresp(self, w):
        """G(j w) (complex, len(w) x outputs x inputs) at the angular
        frequencies w (rad/s)."""
        return _control.freqresp(self, w)

    def to_mat(self, path):
        """A MAT-file (level 5) with the variables of `eom linearise
        --format mat` (needs scipy)."""
        _control.to_mat(self, path)

    def __repr__(self):
        return "<eom.StateSpace %r: %d states, %d inputs, %d outputs%s>" % (
            self.name, self.states, self.inputs, self.outputs, " (closed)" if self.closed else "")


def _ss_matrix(ss, which):
    rows, cols = ctypes.c_int(), ctypes.c_int()
    p = lib.eom_ss_matrix(ss, which, ctypes.byref(rows), ctypes.byref(cols))
    return _matrix(p, rows.value, cols.value)


# ---- Analysis --------------------------------------------------------------

ANALYSE_MODES = 0x01
ANALYSE_MINIMAL = 0x02
ANALYSE_ZEROS = 0x04
ANALYSE_GAIN = 0x08
ANALYSE_HSV = 0x10
ANALYSE_FREQUENCY = 0x20
ANALYSE_TIME = 0x40
ANALYSE_ALL = 0x7F
_PARTS = {"modes": ANALYSE_MODES, "minimal": ANALYSE_MINIMAL, "zeros": ANALYSE_ZEROS,
          "gain": ANALYSE_GAIN, "hsv": ANALYSE_HSV, "frequency": ANALYSE_FREQUENCY,
          "time": ANALYSE_TIME}
_OPTION_NAMES = ("rank_tol", "minimal_tol", "deflation_tol", "max_structural", "nfreq",
                 "freq_hz", "fmin_hz", "fmax_hz", "ntime", "tmax")

class FrequencyResponse(collections.namedtuple("FrequencyResponse", "frequencies G")):
    """frequencies (Hz, nfreq) and G (complex, nfreq x outputs x inputs):
    G[k, i, j] is output i over input j at frequencies[k].  G_oik is the
    same array in python-control's layout, [output, input, k]."""

    __slots__ = ()

    @property
    def G_oik(self):
        """G as outputs x inputs x nfreq (python-control's
        FrequencyResponseData layout): G_oik[i, j, k] == G[k, i, j]."""
        return np.ascontiguousarray(np.moveaxis(self.G, 0, -1))
TimeResponse = collections.namedtuple("TimeResponse", "times impulse step")
TimeResponse.__doc__ = """times (s, ntime); impulse and step (ntime x outputs x inputs):
[k, i, j] is output i for a unit impulse / step of input j at times[k]."""


# The analysis options by kind: (minimum) for numbers, (minimum, maximum)
# for C ints; freq_hz is an array.
_OPTION_NUMBERS = {"rank_tol": 0.0, "minimal_tol": 0.0, "deflation_tol": 0.0, "fmin_hz": 0.0,
                   "fmax_hz": 0.0, "tmax": 0.0}
_OPTION_COUNTS = {"max_structural": (-1, _INT_MAX), "nfreq": (0, _INT_MAX),
                  "ntime": (0, _INT_MAX)}


def _analysis_options(flags, options, where):
    """eom_analysis_options from flags and the keyword options, every value
    checked; returns the struct and the array it points to (keep it alive
    for the call)."""
    opts = _lib.init_struct(_lib.AnalysisOptions, lib.eom_analysis_options_init_size)
    if flags is not None:
        opts.flags = _count(flags, where + ": flags (ANALYSE_* bits)", 0, ANALYSE_ALL)
    keep = None
    for key, value in options.items():
        what = "%s: %s" % (where, key)
        if key in _OPTION_NUMBERS:
            setattr(opts, key, _finite(value, what, _OPTION_NUMBERS[key]))
        elif key in _OPTION_COUNTS:
            setattr(opts, key, _count(value, what, *_OPTION_COUNTS[key]))
        elif key != "freq_hz":
            raise TypeError("%s got an unexpected keyword argument '%s' (options: %s)"
                            % (where, key, ", ".join(_OPTION_NAMES)))
    if options.get("freq_hz") is not None:
        keep = _float_array(options["freq_hz"], where + ": freq_hz", 0.0)
        if keep.size == 0:
            raise ValueError("%s: freq_hz is empty (None: a grid chosen from the eigenvalues)"
                             % where)
        if options.get("nfreq", keep.size) != keep.size:
            raise ValueError("%s: nfreq=%r but freq_hz has %d values (give one of the two)"
                             % (where, options["nfreq"], keep.size))
        opts.freq_hz = keep.ctypes.data_as(c_double_p)
        opts.nfreq = keep.size
    return opts, keep


class Analysis:
    """Everything eom_analyse computed for one state space, copied into
    numpy arrays (no native handle is kept).

    eigenvalues (complex, sorted as in eom_analysis.h), structural_zeros,
    unstable_roots, marginal_roots, stable_roots (the roots other than the
    structural zeros with Re > 0, Re = 0, Re < 0: eom_analysis_root_counts),
    natural_frequencies (Hz), damping_ratios, time_constants (s),
    wavelengths (s) (same order); modes (complex, eigenvalues x 6 per body,
    or None); centres (eigenvalues x bodies x 6: radius to the instantaneous
    axis, then the axis; or None); zeros (complex, pairs exactly
    conjugate); zeros_dropped (finite zeros left out as not distinguishable
    from infinite ones), zeros_infinite (infinite zeros); steady_state_gain
    (outputs x inputs, inf for an integrating channel; or None);
    hankel_singular_values; frequency_response (FrequencyResponse or None);
    time_response (TimeResponse or None); minimal_states (-1: not computed);
    status (part name -> Status); warnings (of the linearisation)."""

    __slots__ = ("eigenvalues", "structural_zeros", "unstable_roots", "marginal_roots",
                 "stable_roots", "natural_frequencies", "damping_ratios",
                 "time_constants", "wavelengths", "modes", "centres", "zeros",
                 "zeros_dropped", "zeros_infinite",
                 "steady_state_gain", "hankel_singular_values", "frequency_response",
                 "time_response", "minimal_states", "status", "warnings")

    def __init__(self):
        raise TypeError("an Analysis is made by StateSpace.analyse() or eom.sweep()")

    @classmethod
    def _from_pointer(cls, an, dims, warnings_=()):
        self = cls.__new__(cls)
        n = lib.eom_analysis_eigen_count(an)
        self.eigenvalues = _copy_complex(lib.eom_analysis_eigenvalues(an), n)
        self.structural_zeros = lib.eom_analysis_structural_zeros(an)
        counts = [ctypes.c_int() for _ in range(3)]
        lib.eom_analysis_root_counts(an, *(ctypes.byref(c) for c in counts))
        self.unstable_roots, self.marginal_roots, self.stable_roots = (c.value for c in counts)
        prop = lambda k: _copy(lib.eom_analysis_eigen_property(an, k), n)  # noqa: E731
        self.natural_frequencies, self.damping_ratios = prop(0), prop(1)
        self.time_constants, self.wavelengths = prop(2), prop(3)
        self.status = {k: _status(lib.eom_analysis_status(an, v)) for k, v in _PARTS.items()}
        ncoord, nb = dims["coordinates"], dims["bodies"]
        p, m = dims["outputs"], dims["inputs"]
        self.modes = self.centres = None
        if n and ncoord and lib.eom_analysis_mode(an, 0):
            self.modes = np.array([_copy_complex(lib.eom_analysis_mode(an, k), ncoord)
                                   for k in range(n)]).reshape(n, ncoord)
            self.centres = np.array([[_copy(lib.eom_analysis_centre(an, k, b), 6)
                                      for b in range(nb)] for k in range(n)]).reshape(n, nb, 6)
        self.zeros = _copy_complex(lib.eom_analysis_zeros(an), lib.eom_analysis_zero_count(an))
        infinite = ctypes.c_int()
        self.zeros_dropped = lib.eom_analysis_zeros_dropped(an, ctypes.byref(infinite))
        self.zeros_infinite = infinite.value
        rows, cols = ctypes.c_int(), ctypes.c_int()
        g = lib.eom_analysis_gain(an, ctypes.byref(rows), ctypes.byref(cols))
        self.steady_state_gain = _matrix(g, rows.value, cols.value) if g else None
        self.hankel_singular_values = _copy(lib.eom_analysis_hsv(an), lib.eom_analysis_hsv_count(an))
        nf = lib.eom_analysis_freq_count(an)
        self.frequency_response = None
        if nf:
            G = _copy_complex(lib.eom_analysis_freq_response(an), p * m * nf)
            self.frequency_response = FrequencyResponse(
                _copy(lib.eom_analysis_frequencies(an), nf),
                np.ascontiguousarray(G.reshape(nf, m, p).transpose(0, 2, 1)))
        nt = lib.eom_analysis_time_count(an)
        self.time_response = None
        if nt:
            resp = lambda ptr: np.ascontiguousarray(  # noqa: E731
                _copy(ptr, p * m * nt).reshape(nt, m, p).transpose(0, 2, 1))
            self.time_response = TimeResponse(_copy(lib.eom_analysis_times(an), nt),
                                              resp(lib.eom_analysis_impulse(an)),
                                              resp(lib.eom_analysis_step(an)))
        mini = lib.eom_analysis_minimal(an)
        self.minimal_states = lib.eom_ss_dimension(mini, _DIM_STATES) if mini else -1
        self.warnings = list(warnings_)
        return self

    @property
    def stable(self):
        """True when every eigenvalue but the structural zeros (free
        rigid-body motions, exact zeros) has a negative real part (a NaN
        root, counted by none of the three, is not stable)."""
        return self.stable_roots == len(self.eigenvalues) - self.structural_zeros

    def __repr__(self):
        return "<eom.Analysis: %d eigenvalues>" % len(self.eigenvalues)


# ---- JSON models -------------------------------------------------------------

_EOM_JSON_LENIENT = 2


class Model(_Handle):
    """A parsed JSON model (eom_json_model): Model(path) or
    Model.from_string(text).  parameters is a dict of the current values;
    set(**values) or set_parameter(name, value) override them; build()
    makes a new System.  strict (the default): unknown fields, keys and item
    types are errors suggesting the nearest valid names; strict=False makes
    them EomWarning (the field or key is ignored, the item left out)."""

    __slots__ = ()

    def __init__(self, path=None, strict=True, *, string=None, source=None):
        ptr = lib.eom_json_model_create()
        if not ptr:
            raise MemoryError("eom_json_model_create failed")
        self._own(ptr, lib.eom_json_model_free)
        flags = 0 if strict else _EOM_JSON_LENIENT
        if string is not None:
            st = lib.eom_json_model_load_string(ptr, _encode(string, "model"),
                                                None if source is None else _encode(source, "source"),
                                                flags)
        elif path is not None:
            st = lib.eom_json_model_load_file(ptr, _path(path, "path"), flags)
            if st == Status.ERR_IO and not os.path.exists(path):
                raise EomFileNotFoundError(text(lib.eom_json_errmsg(ptr)), Status.ERR_IO,
                                           os.fspath(path))
        else:
            raise TypeError("Model() needs a path or string=")
        self._check(st)

    @classmethod
    def from_string(cls, string, strict=True, source=None):
        return cls(None, strict, string=string, source=source)

    def _check(self, status):
        if status:
            raise _error(status, text(lib.eom_json_errmsg(self._handle())))

    @property
    def name(self):
        return text(lib.eom_json_model_name(self._handle()))

    @property
    def parameters(self):
        h = self._handle()
        return {text(lib.eom_json_model_parameter_name(h, i)): lib.eom_json_model_parameter_value(h, i)
                for i in range(lib.eom_json_model_parameter_count(h))}

    def set_parameter(self, name, value):
        """value: a number, or an expression of the model format as a string
        ("2*pi", "m/2"), evaluated once with the current values."""
        if isinstance(value, str):
            self._check(lib.eom_json_model_set_parameter_text(
                self._handle(), _encode(name, "parameter"), _encode(value, "parameter value")))
            return
        self._check(lib.eom_json_model_set_parameter(self._handle(), _encode(name, "parameter"),
                                                     _real(value, "parameter '%s'" % name)))

    def set(self, **values):
        for k, v in values.items():
            self.set_parameter(k, v)
        return self

    def build(self):
        """A new System from the model (its loader warnings are emitted)."""
        out = ctypes.c_void_p()
        self._check(lib.eom_json_model_build(self._handle(), ctypes.byref(out)))
        system = System._from_pointer(out.value)
        system._emit_warnings()
        return system


def load(path, strict=True, parameters=None, **values):
    """Loads a JSON model file (docs/model-format.md) into a System.
    Keyword arguments override parameters of the model (a parameter whose
    name clashes with strict or parameters can be given in the dict
    parameters).  Unknown fields are EomError (EomWarning with
    strict=False)."""
    with Model(path, strict) as model:
        model.set(**dict(parameters or {}, **values))
        return model.build()


def loads(string, strict=True, parameters=None, **values):
    """As load(), from a JSON string."""
    with Model.from_string(string, strict) as model:
        model.set(**dict(parameters or {}, **values))
        return model.build()


# ---- Sweeps ----------------------------------------------------------------

Boundary = collections.namedtuple("Boundary", "value kind eigenvalue direction")
Boundary.__doc__ = """A stability boundary: the parameter value, kind ('real' or
'complex'), the eigenvalue there (complex, Im >= 0) and direction (+1: the root
becomes unstable as the parameter grows, -1: it becomes stable)."""


class SweepResult:
    """eom.sweep(): parameter (name), values (array), points (one Analysis
    per value, in order), boundaries (list of Boundary, by value)."""

    __slots__ = ("parameter", "values", "points", "boundaries")

    def __repr__(self):
        return "<eom.SweepResult %s: %d points, %d boundaries>" % (
            self.parameter, len(self.points), len(self.boundaries))


def sweep_values(first, step, last):
    """FIRST:STEP:LAST as `eom run --sweep` makes it: first + k * step while
    not past last (last included when reached up to round-off)."""
    first, step, last = float(first), float(step), float(last)
    if step == 0.0 or (last - first) / step < 0.0:
        raise ValueError("sweep_values: a non-zero step towards last is needed")
    n = int(math.floor((last - first) / step * (1.0 + 1e-12) + 1e-9)) + 1
    return np.array([first + k * step for k in range(n)])


def sweep(path, name, values, jobs=1, strict=True, flags=None, boundaries=True,
          boundary_tol=None, progress=None, parameters=None, options=None, **fixed):
    """Sweeps parameter name of a JSON model over values.  path: a file
    name, or a Model (used as it is and left open; its overrides stay
    after the sweep).  options: a dict of the analysis options of
    StateSpace.analyse() (nfreq, freq_hz, ...).  A System has no parameters
    to sweep: pass the Model it was built from.  In eom_sweep_run every
    point is built, linearised and analysed (flags:
    ANALYSE_*, default all), then the stability boundaries are refined.
    fixed (and the dict parameters) override other parameters first.
    jobs > 1 analyses in that many C threads; the points are built by a
    Python callback, which takes the GIL and a lock (building is serialised,
    linearisation and analysis run in parallel).  progress(done, total) is
    called from the worker threads.  Returns a SweepResult."""
    values = _float_array(values, "sweep(): values")
    if values.size == 0:
        raise ValueError("sweep: no values")
    jobs = _count(jobs, "sweep(): jobs", 1)
    if boundary_tol is not None:
        boundary_tol = _finite(boundary_tol, "sweep(): boundary_tol", 0.0)
        if boundary_tol == 0.0:
            raise ValueError("sweep(): boundary_tol must be positive")
    if progress is not None and not callable(progress):
        raise TypeError("sweep(): progress must be callable, not %s" % type(progress).__name__)
    bname = _encode(name, "parameter")
    aopts, keep = _analysis_options(flags, dict(options or {}), "sweep()")
    if isinstance(path, System):
        raise TypeError("sweep(): a System has no parameters to sweep; pass the eom.Model "
                        "it was built from (eom.Model(path)) or the file name")
    given = isinstance(path, Model)
    with contextlib.nullcontext(path) if given else Model(path, strict) as model:
        model.set(**dict(parameters or {}, **fixed))
        model.set_parameter(name, values[0])
        model.build().close()  # emits the loader's warnings once
        return _sweep_run(model, bname, name, values, jobs, boundaries, boundary_tol, progress,
                          aopts)


@contextlib.contextmanager
def _sigint_deferred():
    """While the library runs a sweep: Ctrl-C (SIGINT) only sets a flag,
    yielded as a list that is non-empty once it came.  Python would run its
    handler at the start of the next callback into Python, and the
    KeyboardInterrupt raised there would be lost at the ctypes boundary.
    Only in the main thread and over Python's default handler (a program's
    own SIGINT handler is left alone)."""
    hit = []
    if (threading.current_thread() is not threading.main_thread()
            or signal.getsignal(signal.SIGINT) is not signal.default_int_handler):
        yield hit
        return
    previous = signal.signal(signal.SIGINT, lambda signum, frame: hit.append(signum))
    try:
        yield hit
    finally:
        signal.signal(signal.SIGINT, previous)


def _sweep_run(model, bname, name, values, jobs, boundaries, boundary_tol, progress, aopts):
    """eom_sweep_run over model.  Ctrl-C, or an exception in a callback,
    stops the sweep at the next point built; once the library has returned
    (freeing every point it built) KeyboardInterrupt, or the callback's
    exception, is raised as itself.  The sweep is freed in every case."""
    mh = model._handle()
    lock = threading.Lock()
    py_errors = []
    with _sigint_deferred() as interrupted:
        def build(user, value, out):
            try:
                if interrupted or py_errors:  # stop building
                    return int(Status.ERR_ARGUMENT)
                with lock:
                    st = lib.eom_json_model_set_parameter(mh, bname, value)
                    return st if st else lib.eom_json_model_build(mh, out)
            except BaseException as e:  # never let an exception cross into C
                py_errors.append(e)
                return int(Status.ERR_ARGUMENT)  # a system in out is freed by the sweep

        build_cb = _lib.BUILD_FN(build)
        sopts = _lib.init_struct(_lib.SweepOptions, lib.eom_sweep_options_init_size)
        sopts.jobs = jobs
        sopts.boundaries = 1 if boundaries else 0
        if boundary_tol is not None:
            sopts.boundary_tol = boundary_tol
        sopts.analysis = ctypes.pointer(aopts)
        progress_cb = None
        if progress is not None:
            def on_progress(user, done, total):
                try:
                    progress(done, total)
                except BaseException as e:
                    py_errors.append(e)
            progress_cb = _lib.PROGRESS_FN(on_progress)
            sopts.progress = progress_cb
        out = ctypes.c_void_p()
        try:
            status = lib.eom_sweep_run(build_cb, None, values.size,
                                       values.ctypes.data_as(c_double_p), ctypes.byref(sopts),
                                       ctypes.byref(out))
            if not interrupted and py_errors:
                raise py_errors[0]
            result = None if status or interrupted else _sweep_result(out.value, name)
            if interrupted:
                raise KeyboardInterrupt
            if status:
                # a failed sweep is handed back with its message (eom_sweep_errmsg)
                raise _error(status, text(lib.eom_sweep_errmsg(out.value)))
            return result
        finally:
            lib.eom_sweep_free(out.value)


def _sweep_result(sw, name):
    r = SweepResult()
    r.parameter = name
    n = lib.eom_sweep_count(sw)
    r.values = np.array([lib.eom_sweep_value(sw, i) for i in range(n)])
    r.points = []
    seen = set()
    for i in range(n):
        res = lib.eom_sweep_result(sw, i)
        dims = {k: lib.eom_result_dimension(res, v) for k, v in _DIMENSIONS.items()}
        ws = [text(lib.eom_result_warning(res, k)) for k in range(lib.eom_result_warning_count(res))]
        r.points.append(Analysis._from_pointer(lib.eom_sweep_analysis(sw, i), dims, ws))
        for w in ws:
            if w not in seen:
                seen.add(w)
                _warn(["%s = %.17g: %s" % (name, r.values[i], w)])
    r.boundaries = []
    for i in range(lib.eom_sweep_boundary_count(sw)):
        b = lib.eom_sweep_boundary(sw, i).contents
        r.boundaries.append(Boundary(b.value, "real" if b.kind == 0 else "complex",
                                     complex(b.re, b.im), b.direction))
    return r
