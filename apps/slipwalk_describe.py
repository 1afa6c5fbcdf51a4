#!/usr/bin/env python3
"""Prints what a slipwalk file holds: its dimensions, each variable's dimensions, type, units and
meaning, each enumeration's flag values and meanings, and the root attributes, from the file
itself (the writers' field tables put all of it there). docs/file-formats.md shows its output for
each file kind, so the page cannot drift from the files.

    /usr/bin/python3 apps/slipwalk_describe.py FILE.h5 [--attributes]

With --attributes, the root attributes' values too (provenance included); without, their names.
"""
import argparse
import sys

import h5py
import xarray as xr


def text(value):
    if isinstance(value, bytes):
        return value.decode()
    if hasattr(value, "tolist"):
        value = value.tolist()
    if isinstance(value, list):
        return " ".join(str(v) for v in value)
    return str(value)


def describe(ds, out):
    print("  dimensions:", file=out)
    for name, size in ds.sizes.items():
        units = text(ds[name].attrs.get("units", "")) if name in ds.variables else ""
        print(f"    {name} = {size}" + (f" [{units}]" if units else ""), file=out)
    print("  variables:", file=out)
    for name, var in ds.variables.items():
        if name in ds.sizes:
            continue
        units = text(var.attrs.get("units", ""))
        head = f"    {name} ({', '.join(var.dims)}) {var.dtype}" + (f" [{units}]" if units else "")
        print(f"{head}: {text(var.attrs.get('long_name', ''))}", file=out)
        if "flag_values" in var.attrs:
            values = var.attrs["flag_values"].tolist()
            meanings = text(var.attrs["flag_meanings"]).split()
            print("      flags: " + ", ".join(f"{v} {m}" for v, m in zip(values, meanings)), file=out)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("file")
    parser.add_argument("--attributes", action="store_true", help="print the root attributes' values")
    args = parser.parse_args()
    try:
        with h5py.File(args.file, "r") as f:
            attrs = {k: f.attrs[k] for k in f.attrs}
            groups = [k for k in f if isinstance(f[k], h5py.Group)]
    except (OSError, ValueError) as e:
        sys.exit(f"slipwalk_describe.py: error: cannot read {args.file}: {e}")
    out = sys.stdout
    print(f"{args.file}: slipwalk_file {text(attrs.get('slipwalk_file', '?'))}, "
          f"slipwalk_schema {text(attrs.get('slipwalk_schema', '?'))}", file=out)
    for group in groups or [None]:
        if group is not None:
            print(f"group {group}:", file=out)
        with xr.open_dataset(args.file, group=group, decode_cf=False) as ds:
            describe(ds, out)
    names = [k for k in attrs if k not in ("Conventions", "title")]
    if args.attributes:
        print("root attributes:", file=out)
        for k in names:
            value = text(attrs[k]).replace("\n", " ")
            print(f"  {k} = {value if len(value) <= 60 else value[:57] + '...'}", file=out)
    else:
        print("root attributes: " + ", ".join(names), file=out)


if __name__ == "__main__":
    main()
