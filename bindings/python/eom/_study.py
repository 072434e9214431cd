# libeom Python binding: design studies (libeom-study, docs/study.md).
# SPDX-License-Identifier: GPL-2.0-or-later
"""eom.study(model, grid=..., samples=..., random=..., ...): every point of a
design built, linearised and analysed by libeom-study, here, or on a
dask.distributed Client (one task per chunk of points; each worker process
loads libeom once and keeps its model).  The points are computed by the
same C code however they are spread, so the results are bit-identical to
`eom study` with any --jobs and under mpirun.  With out= the HDF5 file is
written by libeom-study (the layout of docs/study.md, which h5py reads);
without, a dict of numpy arrays named as the file's datasets is returned.
"""

import ctypes
import os

import numpy as np

from . import _lib

_P = ctypes.c_void_p
_I = ctypes.c_int
_I64 = ctypes.c_int64
_D = ctypes.c_double
_S = ctypes.c_char_p
_SZ = ctypes.c_size_t
_PP = ctypes.POINTER(ctypes.c_void_p)

# The fields of eom_study.h in enum order: (dataset name, numpy type).
FIELDS = [("params", np.float64), ("max_real", np.float64), ("min_damping", np.float64),
          ("eig_re", np.float64), ("eig_im", np.float64), ("gain", np.float64),
          ("freq_re", np.float64), ("freq_im", np.float64), ("status", np.int32),
          ("eig_count", np.int32), ("structural_zeros", np.int32), ("unstable", np.int32)]
_DIMS = dict(points=0, chunks=1, chunk_size=2, parameters=3, width=4, inputs=5, outputs=6,
             frequencies=7)
RESUME, FORCE = 1, 2


class RunOptions(ctypes.Structure):
    _fields_ = [("struct_size", _SZ), ("jobs", _I), ("progress", _P), ("progress_user", _P),
                ("stride", _I64), ("offset", _I64), ("skip", _P), ("sink", _P),
                ("sink_user", _P)]


_PROTOTYPES = {
    "eom_study_create_from_string": (_I, [_S, _S, _I, _PP, _S, _SZ]),
    "eom_study_free": (None, [_P]),
    "eom_study_errmsg": (_S, [_P]),
    "eom_study_set": (_I, [_P, _S, _D]),
    "eom_study_add_grid": (_I, [_P, _S, _I, _lib.c_double_p]),
    "eom_study_add_random": (_I, [_P, _S, _D, _D]),
    "eom_study_set_random": (_I, [_P, _I64, ctypes.c_uint64]),
    "eom_study_set_samples": (_I, [_P, _I, ctypes.POINTER(_S), _I64, _lib.c_double_p]),
    "eom_study_set_frequencies": (_I, [_P, _I, _lib.c_double_p]),
    "eom_study_set_chunk_size": (_I, [_P, _I]),
    "eom_study_prepare": (_I, [_P]),
    "eom_study_dimension": (_I64, [_P, _I]),
    "eom_study_id": (_S, [_P]),
    "eom_study_worker_create": (_I, [_P, _PP]),
    "eom_study_worker_free": (None, [_P]),
    "eom_study_compute": (_I, [_P, _I64, _PP]),
    "eom_study_chunk_free": (None, [_P]),
    "eom_study_chunk_bytes": (_P, [_P, ctypes.POINTER(_SZ)]),
    "eom_study_chunk_from_bytes": (_I, [_P, _S, _SZ, _PP]),
    "eom_study_chunk_first": (_I64, [_P]),
    "eom_study_chunk_count": (_I, [_P]),
    "eom_study_chunk_field": (_P, [_P, _I, ctypes.POINTER(_I)]),
    "eom_study_chunk_failure_count": (_I, [_P]),
    "eom_study_chunk_failure": (_S, [_P, _I, ctypes.POINTER(_I64), ctypes.POINTER(_I)]),
    "eom_study_file_open": (_I, [_P, _S, _I, _S, _PP, _S, _SZ]),
    "eom_study_file_has": (_I, [_P, _I64]),
    "eom_study_file_append": (_I, [_P, _P]),
    "eom_study_file_finish": (_I, [_P]),
    "eom_study_file_close": (None, [_P]),
    "eom_study_file_errmsg": (_S, [_P]),
    "eom_study_run_options_init": (None, [_P]),
    "eom_study_run": (_I, [_P, _P, ctypes.POINTER(RunOptions)]),
}

_slib = None


def _study_lib():
    """libeom-study: EOM_STUDY_LIBRARY, else beside libeom."""
    global _slib
    if _slib is None:
        name = "libeom-study.so.%d" % _lib.VERSION_MAJOR
        path = os.environ.get("EOM_STUDY_LIBRARY") or os.path.join(
            os.path.dirname(os.path.abspath(_lib.path)), name)
        try:
            lib = ctypes.CDLL(path if os.path.exists(path) else name)
        except OSError as e:
            raise ImportError("eom.study: libeom-study not found (built when HDF5 is found; "
                              "set EOM_STUDY_LIBRARY): %s" % e) from None
        for fn, (res, args) in _PROTOTYPES.items():
            getattr(lib, fn).restype = res
            getattr(lib, fn).argtypes = args
        _slib = lib
    return _slib


def _check(status, message):
    if status:
        from . import EomError
        raise EomError(message, status)


def _bytes(s):
    return s.encode() if isinstance(s, str) else s


class _Study:
    """A prepared eom_study from a picklable spec (what a Dask task gets)."""

    def __init__(self, spec):
        L = _study_lib()
        self.L = L
        h = ctypes.c_void_p()
        err = ctypes.create_string_buffer(1024)
        _check(L.eom_study_create_from_string(_bytes(spec["text"]), _bytes(spec["source"]),
                                              spec.get("flags", 0), ctypes.byref(h), err, 1024),
               err.value.decode())
        self.h = h
        try:
            self._define(spec)
        except Exception:
            self.close()
            raise
        self.dims = {k: int(L.eom_study_dimension(h, v)) for k, v in _DIMS.items()}
        self.id = L.eom_study_id(h).decode()

    def _call(self, status):
        _check(status, _lib.text(self.L.eom_study_errmsg(self.h)))

    def _define(self, spec):
        L, h = self.L, self.h
        for name, value in spec["sets"]:
            self._call(L.eom_study_set(h, _bytes(name), float(value)))
        for name, values in spec["grid"]:
            v = np.ascontiguousarray(values, dtype=float)
            self._call(L.eom_study_add_grid(h, _bytes(name), int(v.size),
                                            v.ctypes.data_as(_lib.c_double_p)))
        if spec["samples"] is not None:
            names, rows = spec["samples"]
            rows = np.ascontiguousarray(rows, dtype=float)
            cnames = (_S * len(names))(*[_bytes(n) for n in names])
            self._call(L.eom_study_set_samples(h, len(names), cnames, rows.shape[0],
                                               rows.ctypes.data_as(_lib.c_double_p)))
        for name, lo, hi in spec["random"]:
            self._call(L.eom_study_add_random(h, _bytes(name), float(lo), float(hi)))
        if spec["random"]:
            self._call(L.eom_study_set_random(h, int(spec["count"] or 0), int(spec["seed"])))
        if spec["freq"] is not None:
            w = np.ascontiguousarray(spec["freq"], dtype=float)
            self._call(L.eom_study_set_frequencies(h, int(w.size), w.ctypes.data_as(_lib.c_double_p)))
        self._call(L.eom_study_set_chunk_size(h, int(spec["chunk"])))
        self._call(L.eom_study_prepare(h))

    def close(self):
        if self.h:
            self.L.eom_study_free(self.h)
            self.h = None


class _Worker:
    """One process's study and worker, made once per spec."""

    def __init__(self, spec):
        self.study = _Study(spec)
        w = ctypes.c_void_p()
        _check(self.study.L.eom_study_worker_create(self.study.h, ctypes.byref(w)),
               "eom.study: a worker could not load the model")
        self.w = w

    def close(self):
        self.study.L.eom_study_worker_free(self.w)
        self.study.close()

    def compute(self, k):
        L = self.study.L
        c = ctypes.c_void_p()
        _check(L.eom_study_compute(self.w, int(k), ctypes.byref(c)), "eom.study: chunk %d" % k)
        try:
            size = _SZ()
            p = L.eom_study_chunk_bytes(c, ctypes.byref(size))
            return ctypes.string_at(p, size.value)
        finally:
            L.eom_study_chunk_free(c)


_workers = {}  # per process: spec key -> _Worker (the model parsed once)


def _compute_chunks(spec, key, chunks):
    """A Dask task: the bytes of each chunk (the same as eom study's)."""
    w = _workers.get(key)
    if w is None:
        w = _workers[key] = _Worker(spec)
    return [w.compute(k) for k in chunks]


def _shape(study, name, n):
    d = study.dims
    pm = (d["outputs"], d["inputs"])
    extra = {"params": (d["parameters"],), "eig_re": (d["width"],), "eig_im": (d["width"],),
             "gain": pm, "freq_re": (d["frequencies"],) + pm, "freq_im": (d["frequencies"],) + pm}
    return (n,) + extra.get(name, ())


def _with_chunk(study, raw, use):
    """use(chunk handle) on the chunk made from raw bytes, then frees it."""
    c = ctypes.c_void_p()
    _check(study.L.eom_study_chunk_from_bytes(study.h, raw, len(raw), ctypes.byref(c)),
           "eom.study: a damaged chunk")
    try:
        use(c)
    finally:
        study.L.eom_study_chunk_free(c)


class _Arrays:
    """The results as numpy arrays, filled chunk by chunk."""

    def __init__(self, study):
        self.study = study
        n = study.dims["points"]
        self.data = {}
        for name, t in FIELDS:
            shape = _shape(study, name, n)
            if all(shape[1:]) or len(shape) == 1:
                self.data[name] = np.zeros(shape, dtype=t)
        self.failures = []

    def add(self, raw):
        _with_chunk(self.study, raw, self._fill)

    def _fill(self, c):
        L = self.study.L
        first, count = L.eom_study_chunk_first(c), L.eom_study_chunk_count(c)
        for f, (name, t) in enumerate(FIELDS):
            if name not in self.data:
                continue
            per = _I()
            p = L.eom_study_chunk_field(c, f, ctypes.byref(per))
            flat = np.frombuffer(ctypes.string_at(p, count * per.value * np.dtype(t).itemsize), t)
            self.data[name][first:first + count] = flat.reshape((count,) + self.data[name].shape[1:])
        for k in range(L.eom_study_chunk_failure_count(c)):
            point, status = _I64(), _I()
            msg = L.eom_study_chunk_failure(c, k, ctypes.byref(point), ctypes.byref(status))
            self.failures.append((point.value, status.value, _lib.text(msg)))

    def result(self):
        self.failures.sort()
        out = dict(self.data)
        out["failed_point"] = np.array([f[0] for f in self.failures], dtype=np.int64)
        out["failed_status"] = np.array([f[1] for f in self.failures], dtype=np.int32)
        out["failed_message"] = [f[2] for f in self.failures]
        return out


class _File:
    """An eom_study_file (journal, then HDF5)."""

    def __init__(self, study, path, flags, command):
        self.study = study
        L = study.L
        h = ctypes.c_void_p()
        err = ctypes.create_string_buffer(1024)
        _check(L.eom_study_file_open(study.h, os.fsencode(path), flags, _bytes(command),
                                     ctypes.byref(h), err, 1024), err.value.decode())
        self.h = h

    def has(self, k):
        return bool(self.study.L.eom_study_file_has(self.h, k))

    def add(self, raw):
        _with_chunk(self.study, raw, lambda c: self._call(self.study.L.eom_study_file_append(self.h, c)))

    def _call(self, status):
        _check(status, _lib.text(self.study.L.eom_study_file_errmsg(self.h)))

    def run_here(self, jobs):
        L = self.study.L
        o = RunOptions()
        L.eom_study_run_options_init(ctypes.byref(o))
        o.jobs = int(jobs)
        self._call(L.eom_study_run(self.study.h, self.h, ctypes.byref(o)))

    def finish(self):
        self._call(self.study.L.eom_study_file_finish(self.h))

    def close(self):
        if self.h:
            self.study.L.eom_study_file_close(self.h)
            self.h = None


def _samples_spec(samples):
    if samples is None:
        return None
    if isinstance(samples, (str, os.PathLike)):
        import csv
        with open(samples, newline="") as fp:
            rows = list(csv.reader(fp))
        names = [n.strip() for n in rows[0]]
        return names, np.array([[float(x) for x in r] for r in rows[1:] if r], dtype=float)
    if isinstance(samples, dict):
        names = list(samples)
        return names, np.column_stack([np.asarray(samples[n], dtype=float) for n in names])
    names = list(samples.dtype.names)  # a structured array
    return names, np.column_stack([np.asarray(samples[n], dtype=float) for n in names])


def _spec(model, grid, samples, random, count, seed, freq, chunk, strict, fixed):
    with open(model, "rb") as fp:
        text = fp.read()
    return {"text": text, "source": os.fsencode(model), "flags": 0 if strict else 2,
            "sets": sorted(fixed.items()), "grid": [(n, list(np.atleast_1d(v))) for n, v in
                                                   (grid or {}).items()],
            "samples": _samples_spec(samples),
            "random": [(n, lo, hi) for n, (lo, hi) in (random or {}).items()],
            "count": count, "seed": seed, "freq": None if freq is None else list(freq),
            "chunk": chunk}


def _distribute(client, spec, key, todo, sink, batch):
    """Chunks as Dask tasks (batch chunks a task), at most a few tasks in
    flight per worker so that memory stays bounded."""
    from dask.distributed import as_completed
    spec_future = client.scatter(spec, broadcast=True)
    groups = [todo[i:i + batch] for i in range(0, len(todo), batch)]
    limit = 2 * max(1, len(client.scheduler_info()["workers"]))
    running = as_completed()
    for g in groups:
        running.add(client.submit(_compute_chunks, spec_future, key, g, pure=False))
        if running.count() >= limit:
            for raw in next(running).result():
                sink(raw)
    for fut in running:
        for raw in fut.result():
            sink(raw)


def study(model, grid=None, samples=None, random=None, count=None, seed=0, freq=None, out=None,
          client=None, jobs=1, chunk=1024, resume=False, force=False, strict=True,
          parameters=None, batch=1):
    """A design study of the JSON model at path `model` (docs/study.md).

    grid: dict name -> values (the Cartesian product, the first name varying
    slowest); samples: a CSV path, a dict name -> column, or a structured
    array; random: dict name -> (lo, hi) with count Latin-hypercube designs
    from seed.  freq: frequencies (rad/s).  parameters: fixed overrides.
    client: a dask.distributed.Client (chunks as tasks, batch chunks a task);
    without one, jobs C threads here.  out: the HDF5 file to write (resume,
    force as eom study's --resume, --force); returns out.  Without out,
    returns a dict of numpy arrays named as the file's datasets (and
    failed_point, failed_status, failed_message)."""
    spec = _spec(model, grid, samples, random, count, seed, freq, chunk, strict,
                 dict(parameters or {}))
    st = _Study(spec)
    try:
        key = st.id
        n = st.dims["chunks"]
        if out is None:
            target = _Arrays(st)
            todo = list(range(n))
        else:
            flags = (RESUME if resume else 0) | (FORCE if force else 0)
            target = _File(st, out, flags, "eom.study(%r)" % os.fspath(model))
            todo = [k for k in range(n) if not target.has(k)]
        try:
            if client is not None:
                _distribute(client, spec, key, todo, target.add, max(1, int(batch)))
            elif out is not None:
                target.run_here(jobs)
            else:
                w = _Worker(spec)
                try:
                    for k in todo:
                        target.add(w.compute(k))
                finally:
                    w.close()
            if out is None:
                return target.result()
            target.finish()
            return out
        finally:
            if out is not None:
                target.close()
    finally:
        st.close()
