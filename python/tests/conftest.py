"""Shared pieces of the module's pytest suite: the executables it compares with (their paths in
the environment, as ctest sets them: SLIPWALK_SCAN_GRID, SLIPWALK_FIND_FIXED_POINTS,
SLIPWALK_WALK, SLIPWALK_GAIT_ATLAS), their one-line errors, and the comparison of a Python result with a file.
"""
import os
import subprocess

import xarray as xr

SCAN_GRID = os.environ["SLIPWALK_SCAN_GRID"]
FIND_FIXED_POINTS = os.environ["SLIPWALK_FIND_FIXED_POINTS"]
WALK = os.environ["SLIPWALK_WALK"]
GAIT_ATLAS = os.environ["SLIPWALK_GAIT_ATLAS"]

# Attributes that say when, how fast and by what a result was made: they differ between a file
# and a Python result of the same content (git_revision too, between two builds of one tree).
PROVENANCE = ("program", "command_line", "created_utc", "wall_seconds", "git_revision")


def run_app(app, *args):
    """Runs an executable that must succeed; returns its stdout."""
    done = subprocess.run([app, *map(str, args)], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    return done.stdout


def app_error(app, *args):
    """The message of an executable that refuses its arguments, without `<program>: error: `."""
    done = subprocess.run([app, *map(str, args)], capture_output=True, text=True)
    assert done.returncode != 0
    prefix = os.path.basename(app) + ": error: "
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(prefix), done.stderr
    return lines[0][len(prefix):]


def open_file(path):
    with xr.open_dataset(path) as ds:
        return ds.load()


def without_provenance(ds):
    out = ds.copy()
    for name in PROVENANCE:
        out.attrs.pop(name, None)
    return out


def assert_same_content(a, b):
    """Two results (from Python or a file) hold the same, to the bit, but for their provenance."""
    xr.testing.assert_identical(without_provenance(a), without_provenance(b))
