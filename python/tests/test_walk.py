"""slipwalk.walk against the executable walk and its walk.h5."""
import numpy as np
import pytest

import slipwalk
from conftest import WALK, app_error, assert_same_content, open_file, run_app


@pytest.fixture(scope="module")
def walk_file(tmp_path_factory):
    """walk.h5 of the seed's stable example, 30 steps, a sample every 3 RK4 steps."""
    path = tmp_path_factory.mktemp("walk") / "walk.h5"
    run_app(WALK, "--energy", 839, "--alpha", 1.068, "--y0", 0.995, "--steps", 30, "--every", 3, "-o", path)
    return open_file(path)


def test_same_content_as_the_walk_file(walk_file):
    ds = slipwalk.walk(839, 1.068, y0=0.995, steps=30, trajectory=True, every=3)
    assert ds.attrs["program"] == "slipwalk.walk"
    assert_same_content(ds, walk_file)


def test_events_without_the_trajectory(walk_file):
    ds = slipwalk.walk(839, 1.068, y0=0.995, steps=30)
    assert ds.sizes["sample"] == 0
    for name in ("event_time", "event_y", "event_vy", "event_kind", "event_step_length"):
        np.testing.assert_array_equal(ds[name].values, walk_file[name].values)
    # The README's numbers: flight after 23 steps and 22 strides.
    assert (ds.attrs["status"], ds.attrs["steps_taken"], ds.attrs["strides"]) == ("flight", 23, 22)


def test_energy_is_conserved_along_the_trajectory():
    ds = slipwalk.walk(839, 1.068, steps=10, trajectory=True)
    total = ds.kinetic_energy + ds.potential_energy + ds.spring_energy
    assert float(abs(total / 839 - 1).max()) < 1e-11
    assert ds.attrs["status"] == "ok" and ds.attrs["steps_taken"] == 10


def test_any_start_state():
    ds = slipwalk.walk(812, 1.236, y0=0.9625440835, vy0=0.0407, steps=5)
    assert ds.event_vy.values[0] == 0.0407 and ds.attrs["start_vy"] == 0.0407


@pytest.mark.parametrize("python, app", [
    (dict(energy=839, alpha=2.0), ["--energy", 839, "--alpha", 2.0, "--y0", 0.995]),
    (dict(energy=839, alpha=1.068, y0=1.5), ["--energy", 839, "--alpha", 1.068, "--y0", 1.5]),
    (dict(energy=700, alpha=1.068), ["--energy", 700, "--alpha", 1.068, "--y0", 0.995]),
    (dict(energy=839, alpha=1.068, dt=0.0), ["--energy", 839, "--alpha", 1.068, "--y0", 0.995, "--dt", 0]),
    (dict(energy=839, alpha=1.068, steps=0), ["--energy", 839, "--alpha", 1.068, "--y0", 0.995, "--steps", 0]),
    (dict(energy=839, alpha=1.068, rules="sideways"),
     ["--energy", 839, "--alpha", 1.068, "--y0", 0.995, "--rules", "sideways"]),
    # A trajectory beyond the walk's memory bound is refused up front, as the app refuses it
    # (10000 steps at dt 1e-6 reached 2 GB before a MemoryError).
    (dict(energy=839, alpha=1.068, steps=10000, dt=1e-6, trajectory=True),
     ["--energy", 839, "--alpha", 1.068, "--y0", 0.995, "--steps", 10000, "--dt", 1e-6, "-o", "unwritten.h5"]),
])
def test_bad_input_raises_the_executables_message(python, app):
    with pytest.raises(ValueError) as raised:
        slipwalk.walk(**python)
    assert isinstance(raised.value, slipwalk.Error)
    assert str(raised.value) == app_error(WALK, *app)


def test_a_trajectory_too_large_is_refused_up_front(tmp_path):
    # 10000 steps of up to 5 s at dt 1e-6 s: gigabytes of samples, refused before the walk.
    with pytest.raises(slipwalk.Error) as raised:
        slipwalk.walk(839, 1.068, y0=0.995, steps=10000, dt=1e-6, trajectory=True)
    assert str(raised.value) == app_error(WALK, "--energy", 839, "--alpha", 1.068, "--y0", 0.995, "--steps", 10000,
                                          "--dt", 1e-6, "-o", tmp_path / "walk.h5")
    assert "more than the 512 MiB a walk may keep" in str(raised.value)
    assert not (tmp_path / "walk.h5").exists()
    # Without the trajectory the same walk keeps only its events, and goes ahead.
    assert slipwalk.walk(839, 1.068, y0=0.995, steps=3, dt=1e-5).sizes["sample"] == 0
