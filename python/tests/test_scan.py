"""slipwalk.scan and slipwalk.open_scan against scan_grid and its scan.h5."""
import os
import re
import signal
import subprocess
import sys
import time

import h5py
import numpy as np
import pytest
import xarray as xr

import slipwalk
from conftest import FIND_FIXED_POINTS, SCAN_GRID, app_error, assert_same_content, open_file, run_app

# A small grid around the seed's stable band, where some configurations walk and others fail.
GRID = dict(energy=(810.0, 840.0, 6), alpha=(1.1, 1.3, 5), y0_fraction=(0.0, 1.0, 4))
GRID_FLAGS = ["--energy-min", 810, "--energy-max", 840, "--energy-count", 6, "--alpha-min", 1.1,
              "--alpha-max", 1.3, "--alpha-count", 5, "--y0-count", 4]


@pytest.mark.parametrize("rules", ["physical", "seed"])
def test_same_content_as_scan_grid(tmp_path, rules):
    path = tmp_path / "scan.h5"
    run_app(SCAN_GRID, *GRID_FLAGS, "--rules", rules, "--survival-steps", 4, "--threads", 2, "-q", "-o", path)
    ds = slipwalk.scan(**GRID, rules=rules, survival_steps=4, threads=2)
    assert ds.attrs["program"] == "slipwalk.scan"
    assert_same_content(ds, open_file(path))
    assert 0 < int((ds.status == 0).sum()) < ds.status.size  # some walk, some fail


def test_the_seed_scan_as_scan_grid_counts_it():
    """The README's seed scan: 8521 of 30000 complete 2 strides, 2429 survive 10 touchdowns."""
    ds = slipwalk.scan()
    assert ds.status.size == 30000 and int((ds.status == 0).sum()) == 8521
    assert int((ds.steps_survived == 10).sum()) == 2429
    assert float(ds.energy_error.where(ds.status == 0).max()) < 2e-11


def test_the_same_for_any_thread_count():
    one = slipwalk.scan(**GRID, threads=1)
    two = slipwalk.scan(**GRID, threads=2)
    assert (one.attrs.pop("threads"), two.attrs.pop("threads")) == (1, 2)
    assert_same_content(one, two)


def test_open_scan_reads_what_xarray_reads(tmp_path):
    path = tmp_path / "scan.h5"
    run_app(SCAN_GRID, *GRID_FLAGS, "-q", "-o", path)
    xr.testing.assert_identical(slipwalk.open_scan(str(path)), open_file(path))


def test_open_scan_refuses_what_find_fixed_points_refuses(tmp_path):
    walk = tmp_path / "not_a_scan.h5"
    run_app(os.environ["SLIPWALK_WALK"], "--energy", 839, "--alpha", 1.068, "--y0", 0.995, "-o", walk)
    text = tmp_path / "text.h5"
    text.write_text("not HDF5\n")
    for path in (walk, text, tmp_path / "missing.h5"):
        with pytest.raises(ValueError) as raised:
            slipwalk.open_scan(str(path))
        assert str(raised.value) == app_error(FIND_FIXED_POINTS, path)


@pytest.mark.parametrize("python, app", [
    (dict(energy=(800, 840, 0)), ["--energy-count", 0]),
    (dict(alpha=(1.2, 1.1, 5)), ["--alpha-min", 1.2, "--alpha-max", 1.1, "--alpha-count", 5]),
    (dict(alpha=(0.0, 1.5, 5)), ["--alpha-min", 0]),
    (dict(y0_fraction=(0.0, 1.5, 5)), ["--y0-max", 1.5]),
    (dict(dt=float("nan")), ["--dt", "nan"]),
    (dict(strides=0), ["--strides", 0]),
    (dict(survival_steps=101), ["--survival-steps", 101]),
    (dict(model=None), None),
])
def test_bad_input_raises_the_executables_message(python, app):
    if app is None:  # not a Model at all: Python's own TypeError
        with pytest.raises(TypeError):
            slipwalk.scan(**python)
        return
    with pytest.raises(ValueError) as raised:
        slipwalk.scan(**python)
    assert str(raised.value) == app_error(SCAN_GRID, *app)


@pytest.mark.parametrize("threads", [-2, 0])
def test_bad_thread_count(threads):
    with pytest.raises(ValueError, match=f"threads must be at least 1 and at most 1024, got {threads}"):
        slipwalk.scan(**GRID, threads=threads)


def test_too_many_threads_raise_the_executables_message():
    # 1025 threads killed the interpreter in libgomp; every app and Python share one bound.
    with pytest.raises(ValueError) as raised:
        slipwalk.scan(**GRID, threads=1025)
    assert str(raised.value) == app_error(SCAN_GRID, "--threads", 1025)


CHILD = """
import sys, time
import slipwalk
print("scanning", flush=True)
start = time.monotonic()
try:
    slipwalk.scan(energy=(800, 840, 100), alpha=(1.0, 1.5, 100), y0_fraction=(0, 1, 50))
except KeyboardInterrupt:
    print("interrupted at %.6f" % time.monotonic(), flush=True)
    raise
print("finished", flush=True)
"""


def test_ctrl_c_interrupts_a_scan():
    """SIGINT half a second into a scan of half a million configurations (seconds of work) ends it
    with KeyboardInterrupt within a second: the scan's own stop, timed by the child on the same
    monotonic clock, not the interpreter's exit after it, which a loaded machine may delay."""
    child = subprocess.Popen([sys.executable, "-c", CHILD], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                             text=True, env=os.environ)
    assert child.stdout.readline().strip() == "scanning"
    time.sleep(0.5)
    sent = time.monotonic()
    child.send_signal(signal.SIGINT)
    out, err = child.communicate(timeout=60)
    assert child.returncode != 0 and "KeyboardInterrupt" in err and "finished" not in out
    stopped = float(re.search(r"interrupted at ([0-9.]+)", out).group(1))
    assert 0.0 < stopped - sent < 1.0


def test_open_scan_is_lazy(tmp_path):
    path = tmp_path / "scan.h5"
    run_app(SCAN_GRID, *GRID_FLAGS, "-q", "-o", path)
    with slipwalk.open_scan(str(path)) as ds:
        # Not loaded: each variable is read from the file when it is used.
        assert not ds["y_vlo"].variable._in_memory
        assert int((ds["status"] == 0).sum()) == int((open_file(path)["status"] == 0).sum())


def edited_copy(source, target, edit):
    target.write_bytes(source.read_bytes())
    with h5py.File(target, "r+") as f:
        edit(f)
    return target


def test_open_scan_refuses_a_file_that_disagrees_with_itself(tmp_path):
    path = tmp_path / "scan.h5"
    run_app(SCAN_GRID, *GRID_FLAGS, "-q", "-o", path)

    def moved_configuration(f):
        text = f.attrs["configuration"]
        text = text.decode() if isinstance(text, bytes) else text
        f.attrs["configuration"] = np.bytes_(text.replace("[energy] # [J]\nmin = 810.0", "[energy] # [J]\nmin = 815.0"))

    def survival_beyond_the_test(f):
        survived = f["steps_survived"][()]
        survived.flat[3] = 127
        f["steps_survived"][()] = survived

    def nan_coordinate(f):
        alpha = f["alpha"][()]
        alpha[1] = np.nan
        f["alpha"][()] = alpha

    for name, edit, says in (("moved.h5", moved_configuration, "disagrees with coordinate energy at index 0"),
                             ("survival.h5", survival_beyond_the_test, "configuration 3 has steps_survived 127"),
                             ("nan.h5", nan_coordinate, "coordinate alpha is not finite at index 1")):
        edited = edited_copy(path, tmp_path / name, edit)
        with pytest.raises(slipwalk.Error) as raised:
            slipwalk.open_scan(str(edited))
        assert says in str(raised.value)
        assert str(raised.value) == app_error(FIND_FIXED_POINTS, edited)
