# libeom Python binding: item types and their descriptor structs, built at
# import time from the library's field tables (eom_item_field), so that no
# field list is written down in Python.
# SPDX-License-Identifier: GPL-2.0-or-later

import collections
import ctypes
import math
import operator

import numpy as np

from ._lib import lib, text

# enum eom_field_kind (eom.h)
STRING, BODY, REAL, INT, VEC2, VEC3 = range(6)
KIND_NAMES = {STRING: "string", BODY: "body", REAL: "real", INT: "int", VEC2: "vec2", VEC3: "vec3"}
_CTYPES = {STRING: ctypes.c_char_p, BODY: ctypes.c_char_p, REAL: ctypes.c_double,
           INT: ctypes.c_int, VEC2: ctypes.c_double * 2, VEC3: ctypes.c_double * 3}
_LENGTH = {VEC2: 2, VEC3: 3}
FIELD_REQUIRED = 1  # EOM_FIELD_REQUIRED (eom_items.h)

Field = collections.namedtuple("Field", "name kind offset required default doc")
Field.__doc__ = """One field of an item type (from eom_item_field): name (the model-format
key and keyword argument), kind ('string', 'body', 'real', 'int', 'vec2', 'vec3'),
offset in the C descriptor, required (bool), default (number, NaN = unset, or
string/None) and doc (one line, with units)."""


class ItemType:
    """An item type of libeom: its number, name, fields and ctypes mirror of
    its descriptor struct (eom_<name>_desc)."""

    def __init__(self, index):
        self.index = index
        self.name = text(lib.eom_item_type_name(index))
        self.size = lib.eom_item_desc_size(index)
        fields = []
        for k in range(lib.eom_item_field_count(index)):
            fi = lib.eom_item_field(index, k).contents
            kind = fi.kind
            if kind not in _CTYPES:
                raise ImportError("eom: item type %s, field %s: unknown field kind %d (the library "
                                  "is newer than this binding)" % (self.name, text(fi.name), kind))
            default = text(fi.default_string) if kind in (STRING, BODY) else fi.default_number
            if kind == INT and math.isfinite(default):
                default = int(default)
            fields.append(Field(text(fi.name), KIND_NAMES[kind], fi.offset,
                                bool(fi.flags & FIELD_REQUIRED), default, text(fi.doc)))
        self.fields = tuple(fields)
        self._kinds = {f.name: kind_of(f) for f in fields}
        self.struct = self._make_struct()

    def _make_struct(self):
        members, pos = [], 0
        ordered = sorted(self.fields, key=lambda f: f.offset)
        if not ordered or ordered[0].offset >= ctypes.sizeof(ctypes.c_size_t):
            members.append(("struct_size", ctypes.c_size_t))
            pos = ctypes.sizeof(ctypes.c_size_t)
        for f in ordered:
            if f.offset > pos:
                members.append(("_pad_%d" % pos, ctypes.c_char * (f.offset - pos)))
                pos = f.offset
            ct = _CTYPES[kind_of(f)]
            members.append((f.name, ct))
            pos += ctypes.sizeof(ct)
        if self.size > pos:
            members.append(("_pad_%d" % pos, ctypes.c_char * (self.size - pos)))
        struct = type("eom_%s_desc" % self.name, (ctypes.Structure,), {"_fields_": members})
        bad = [f.name for f in self.fields if getattr(struct, f.name).offset != f.offset]
        if bad or ctypes.sizeof(struct) != self.size:
            raise ImportError("eom: cannot mirror eom_%s_desc (size %d, library %d; misplaced: %s)"
                              % (self.name, ctypes.sizeof(struct), self.size, ", ".join(bad)))
        return struct

    def new_desc(self):
        """A descriptor with the library's defaults (eom_item_init_size)."""
        d = self.struct()
        status = lib.eom_item_init_size(self.index, ctypes.byref(d), ctypes.sizeof(d))
        if status:
            raise RuntimeError("eom_item_init_size(%s) failed with status %d" % (self.name, status))
        return d

    def fill(self, desc, values, method):
        """Sets the fields given as keyword arguments; returns the encoded
        strings, which the caller keeps alive until the library copied them."""
        keep = []
        for key, value in values.items():
            kind = self._kinds.get(key)
            if kind is None:
                raise TypeError("%s() got an unexpected keyword argument '%s' (fields of %s: %s)"
                                % (method, key, self.name, ", ".join(f.name for f in self.fields)))
            where = "%s(): field '%s'" % (method, key)
            if kind in (STRING, BODY):
                if value is None:
                    setattr(desc, key, None)
                    continue
                if isinstance(value, str):
                    value = value.encode("utf-8")
                elif not isinstance(value, bytes):
                    raise TypeError("%s must be a string, not %s" % (where, type(value).__name__))
                if b"\0" in value:
                    raise ValueError("%s contains a NUL character" % where)
                keep.append(value)
                setattr(desc, key, value)
            elif kind == REAL:
                setattr(desc, key, _real(value, where))
            elif kind == INT:
                setattr(desc, key, _int(value, where))
            else:
                n = _LENGTH[kind]
                if self.name == "weight" and key == "g" and np.ndim(value) == 0:
                    # As in the model format: a scalar g is the weight along
                    # -z; 0.0 - g keeps g = 0 from giving -0.
                    g = _real(value, where)
                    vec = [0.0, 0.0, 0.0 - g]
                else:
                    vec = _vector(value, n, where)
                arr = getattr(desc, key)
                for k in range(n):
                    arr[k] = vec[k]
        return keep

    def to_dict(self, desc):
        """The fields of a descriptor as a dict (vectors as numpy arrays)."""
        out = {}
        for f in self.fields:
            v = getattr(desc, f.name)
            kind = self._kinds[f.name]
            if kind in (STRING, BODY):
                v = text(v)
            elif kind in (VEC2, VEC3):
                v = np.array(list(v), dtype=float)
            out[f.name] = v
        return out

    def __repr__(self):
        return "<eom item type %s (%d fields)>" % (self.name, len(self.fields))


_KIND_FROM_NAME = {v: k for k, v in KIND_NAMES.items()}


def kind_of(field):
    return _KIND_FROM_NAME[field.kind]


def _real(value, where):
    if isinstance(value, (str, bytes)) or np.ndim(value) != 0:
        raise TypeError("%s must be a number, not %s" % (where, type(value).__name__))
    try:
        return float(value)
    except (TypeError, ValueError):
        raise TypeError("%s must be a number, not %s" % (where, type(value).__name__)) from None


def _int(value, where):
    if isinstance(value, (str, bytes)) or np.ndim(value) != 0:
        raise TypeError("%s must be an integer, not %s" % (where, type(value).__name__))
    try:
        v = operator.index(value)
    except TypeError:
        x = _real(value, where)
        if not math.isfinite(x) or x != math.floor(x):
            raise ValueError("%s must be an integer, not %r" % (where, value)) from None
        v = int(x)
    if not -2**31 <= v < 2**31:
        raise ValueError("%s: %d is out of the range of a C int" % (where, v))
    return v


def _vector(value, n, where):
    if isinstance(value, (str, bytes)):
        raise TypeError("%s must be a sequence of %d numbers, not a string" % (where, n))
    try:
        a = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise TypeError("%s must be a sequence of %d numbers" % (where, n)) from None
    if a.shape != (n,):
        raise ValueError("%s must have %d numbers, not shape %s" % (where, n, a.shape))
    return [float(x) for x in a]


def _all_types():
    types, i = [], 0
    while lib.eom_item_type_name(i) is not None:
        types.append(ItemType(i))
        i += 1
    return types


ITEM_TYPES = _all_types()
BY_NAME = {t.name: t for t in ITEM_TYPES}
