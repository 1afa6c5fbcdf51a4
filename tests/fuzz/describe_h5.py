#!/usr/bin/env python3
"""Prints an HDF5 file as the text the reader fuzz targets decode back into a file
(tests/fuzz/h5_text.cpp): the seed corpus of tests/fuzz/corpus/*_file is made so.

    /usr/bin/python3 tests/fuzz/describe_h5.py FILE.h5 > tests/fuzz/corpus/scan_file/seed

One line an object: `attr NAME TYPE SHAPE VALUE...` for a root attribute, `attr VARIABLE/NAME ...`
for a variable's, `var NAME TYPE SHAPE VALUE...` for a variable, its name a path in a group
(`branches/y`), which the line makes. SHAPE is `-` for a scalar or
the dimensions joined by commas. Dimension-scale bookkeeping (object references) is left out.
"""
import sys

import h5py
import numpy as np

SKIPPED = {"CLASS", "NAME", "REFERENCE_LIST", "DIMENSION_LIST", "_Netcdf4Dimid", "_Netcdf4Coordinates"}


def type_name(dtype, h5type):
    if dtype.kind in "SOU":
        if isinstance(h5type, h5py.h5t.TypeStringID) and h5type.is_variable_str():
            return "vstr"
        pad = h5type.get_strpad() if isinstance(h5type, h5py.h5t.TypeStringID) else h5py.h5t.STR_NULLTERM
        return "strpad" if pad == h5py.h5t.STR_NULLPAD else "str"
    return {"f": "f", "i": "i", "u": "u"}[dtype.kind] + str(8 * dtype.itemsize)


def text(value):
    if isinstance(value, bytes):
        value = value.decode()
    return value.replace("\\", "\\\\").replace("\n", "\\n")


def values(array, kind):
    flat = np.asarray(array).reshape(-1)
    if kind in ("str", "strpad", "vstr"):
        return text(flat[0])
    if kind.startswith("f"):
        return " ".join(repr(float(v)) for v in flat)
    return " ".join(str(int(v)) for v in flat)


def shape(s):
    return "-" if not s else ",".join(str(n) for n in s)


def attributes(obj, prefix):
    for name in obj.attrs:
        if name in SKIPPED:
            continue
        attribute = obj.attrs.get_id(name)
        value = obj.attrs[name]
        kind = type_name(attribute.dtype, attribute.get_type())
        print(f"attr {prefix}{name} {kind} {shape(attribute.shape)} {values(value, kind)}".rstrip())


def main(path):
    with h5py.File(path, "r") as f:
        attributes(f, "")
        groups = []

        def describe(name, obj):
            if isinstance(obj, h5py.Group):
                groups.append((name, obj))
                return
            kind = type_name(obj.dtype, obj.id.get_type())
            print(f"var {name} {kind} {shape(obj.shape)} {values(obj[()], kind)}".rstrip())
            attributes(obj, name + "/")

        # Variables in groups by their paths ("branches/y"), which make the groups; the groups'
        # own attributes after them.
        f.visititems(describe)
        for name, group in groups:
            attributes(group, name + "/")


if __name__ == "__main__":
    main(sys.argv[1])
