# StateSpace.discretise, simulate, freqresp and to_mat (docs/python.md,
# "Discretisation, simulation, export"): eom_ss_discretise, eom_ss_simulate
# and eom_ss_freqresp of eom_analysis.h over ctypes.
# SPDX-License-Identifier: GPL-2.0-or-later
import collections
import contextlib
import ctypes
import os
import sys

import numpy as np

from ._lib import lib, c_double_p

_P, _I, _D, _S = ctypes.c_void_p, ctypes.c_int, ctypes.c_double, ctypes.c_char_p
_SIZE = ctypes.c_size_t
for _name, _args in {
        "eom_ss_discretise": [_P, _D, _I, ctypes.POINTER(_P), _S, _SIZE],
        "eom_ss_simulate": [_P, _I, c_double_p, c_double_p, c_double_p, c_double_p,
                            c_double_p, _S, _SIZE],
        "eom_ss_freqresp": [_P, _I, c_double_p, c_double_p, _S, _SIZE]}.items():
    getattr(lib, _name).restype = _I
    getattr(lib, _name).argtypes = _args

_METHODS = {"zoh": 0, "tustin": 1, "bilinear": 1}
_EOM_A, _EOM_B, _EOM_C, _EOM_D = range(4)
_DIM_STATES = 0

DiscreteStateSpace = collections.namedtuple("DiscreteStateSpace", "A B C D dt")
DiscreteStateSpace.__doc__ = """x[k+1] = A x[k] + B u[k], y[k] = C x[k] + D u[k], sampled
every dt seconds (eom_ss_discretise), states those of StateSpace.explicit()."""


def _pkg():
    """The eom package (its argument checks and errors), imported by now."""
    return sys.modules[__package__]


@contextlib.contextmanager
def _native_ss(result):
    """An eom_ss of the result, freed on leaving."""
    pkg = _pkg()
    ss = ctypes.c_void_p()
    pkg._check_ss(lib.eom_ss_from_result(result._handle(), ctypes.byref(ss)),
                  "eom_ss_from_result")
    try:
        yield ss.value
    finally:
        lib.eom_ss_free(ss.value)


def _call(fn, *args):
    """fn(*args, errbuf, errsize), raising EomError with the library's
    message (which names the argument at fault)."""
    msg = ctypes.create_string_buffer(512)
    status = fn(*args, msg, len(msg))
    if status:
        raise _pkg()._error(status, "%s: %s" % (fn.__name__, msg.value.decode("utf-8", "replace")))


def _ptr(a):
    return a.ctypes.data_as(c_double_p) if a is not None and a.size else None


def discretise(result, dt, method):
    pkg = _pkg()
    dt = pkg._finite(dt, "discretise(): dt")
    if dt <= 0:
        raise ValueError("discretise(): dt must be positive, not %r" % dt)
    if not isinstance(method, str):
        raise TypeError("discretise(): method must be a string, not %s" % type(method).__name__)
    if method.lower() not in _METHODS:
        raise ValueError("discretise(): method must be 'zoh' or 'tustin', not %r" % method)
    with _native_ss(result) as ss:
        d = ctypes.c_void_p()
        _call(lib.eom_ss_discretise, ss, dt, _METHODS[method.lower()], ctypes.byref(d))
        try:
            return DiscreteStateSpace(*(pkg._ss_matrix(d.value, w) for w in
                                        (_EOM_A, _EOM_B, _EOM_C, _EOM_D)), dt)
        finally:
            lib.eom_ss_free(d.value)


def _times(t):
    a = _pkg()._float_array(t, "simulate(): t")
    if a.size < 1:
        raise ValueError("simulate(): t must hold at least one time")
    if a.size > 1 and not np.all(np.diff(a) > 0):
        k = int(np.flatnonzero(~(np.diff(a) > 0))[0]) + 1
        raise ValueError("simulate(): t must increase (t[%d] = %r follows %r)"
                         % (k, float(a[k]), float(a[k - 1])))
    return a


def _samples(u, nt, m):
    """u as scipy.signal.lsim takes it ((nt,) for one input, (nt, m); None:
    zero) into the C layout (m x nt column-major: sample after sample)."""
    if u is None:
        return np.zeros(nt * m)
    if isinstance(u, (str, bytes)):
        raise TypeError("simulate(): u must be an array of numbers, not a string")
    a = np.asarray(u)
    if a.dtype.kind not in "biuf":
        raise TypeError("simulate(): u must be an array of numbers, not %s" % a.dtype)
    if a.ndim == 1 and m == 1:
        a = a[:, None]
    if a.shape != (nt, m):
        raise ValueError("simulate(): u must have shape (%d, %d) (times, inputs)%s, not %s"
                         % (nt, m, " or (%d,)" % nt if m == 1 else "", a.shape))
    a = np.ascontiguousarray(a, dtype=float)
    if not np.all(np.isfinite(a)):
        raise ValueError("simulate(): u must be finite")
    return a.ravel()


def simulate(result, t, u, x0):
    pkg = _pkg()
    t = _times(t)
    nt, m, p = t.size, result.inputs, result.outputs
    us = _samples(u, nt, m)
    with _native_ss(result) as ss:
        ex = ctypes.c_void_p()
        pkg._check_ss(lib.eom_ss_explicit(ss, 0.0, ctypes.byref(ex)), "eom_ss_explicit")
        nx = lib.eom_ss_dimension(ex.value, _DIM_STATES)
        lib.eom_ss_free(ex.value)
        if x0 is not None:
            x0 = pkg._float_array(x0, "simulate(): x0")
            if x0.size != nx:
                raise ValueError("simulate(): x0 must hold %d values (the states of "
                                 "explicit()), not %d" % (nx, x0.size))
        y = np.zeros(nt * p)
        x = np.zeros(nt * nx)
        _call(lib.eom_ss_simulate, ss, nt, _ptr(t), _ptr(us), _ptr(x0), _ptr(y), _ptr(x))
    # scipy.signal.lsim's shapes: (nt, p) and (nt, nx), squeezed
    return np.squeeze(y.reshape(nt, p)), np.squeeze(x.reshape(nt, nx))


def freqresp(result, w):
    w = _pkg()._float_array(w, "freqresp(): w")
    p, m = result.outputs, result.inputs
    G = np.zeros(2 * p * m * w.size)
    with _native_ss(result) as ss:
        _call(lib.eom_ss_freqresp, ss, w.size, _ptr(w), _ptr(G))
    # [k, i, j]: output i over input j at w[k], as Analysis.frequency_response
    return G.view(np.complex128).reshape(w.size, m, p).transpose(0, 2, 1).copy()


def to_mat(result, path):
    """The variables of `eom linearise --format mat`, by scipy.io.savemat."""
    pkg = _pkg()
    fname = pkg._path(path, "to_mat(): path")
    try:
        import scipy.io
    except ImportError as e:
        raise ImportError("StateSpace.to_mat() needs scipy, which is not installed "
                          "(Debian: apt install python3-scipy)") from e

    def cell(names):
        c = np.empty((len(names), 1), dtype=object)
        for i, s in enumerate(names):
            c[i, 0] = s
        return c

    n = result.states
    variables = {k: np.asarray(getattr(result, k), dtype=float) for k in "ABCDE"}
    variables["state_names"] = cell(result.state_names)
    variables["input_names"] = cell(result.input_names)
    variables["output_names"] = cell(result.output_names)
    # complete or not at all: a temporary name in the same folder, renamed
    tmp = fname + b".part-%d" % os.getpid()
    try:
        scipy.io.savemat(tmp, variables, format="5", oned_as="column")
        os.replace(tmp, fname)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise
