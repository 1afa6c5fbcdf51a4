"""Every app's --json is strict JSON (RFC 8259): no NaN or Infinity, which Python's json module
would otherwise accept; a non-finite value is null."""
import json

import h5py
import numpy as np

from conftest import FIND_FIXED_POINTS, GAIT_ATLAS, WALK, run_app


def strict(text):
    def refuse(name):
        raise ValueError(f"not JSON: {name}")

    return json.loads(text, parse_constant=refuse)


def test_walk_json_writes_the_files_nan_as_null(tmp_path):
    """A swinging leg's toe and a non-VLO event's step length are NaN in walk.h5: null in the JSON."""
    path = tmp_path / "walk.h5"
    args = ("--energy", 839, "--alpha", 1.068, "--y0", 0.995, "--steps", 4)
    doc = strict(run_app(WALK, *args, "--json"))
    run_app(WALK, *args, "-o", path)
    with h5py.File(path) as f:
        toe = f["toe"][()]
        step_length = f["event_step_length"][()]
        event_kind = f["event_kind"][()]
    assert np.isnan(toe).any() and np.isnan(step_length).any()  # the case has NaNs
    assert len(doc["samples"]) == toe.shape[0] and len(doc["events"]) == len(step_length)
    for sample, toes in zip(doc["samples"], toe):
        assert [None if np.isnan(t) else t for t in toes] == sample["toe"]
    for event, length, kind in zip(doc["events"], step_length, event_kind):
        assert event.get("event_step_length") == (None if np.isnan(length) else length)
        assert event["event_kind"] == ("start", "vlo", "touchdown", "takeoff", "end")[kind]


def test_find_fixed_points_json_is_strict():
    doc = strict(run_app(FIND_FIXED_POINTS, "--energy", 839, "--alpha", 1.068, "--json"))
    (gait,) = doc["fixed_points"]
    assert gait["stable"] is False and len(gait["eigenvalues"]) == 2


def test_gait_atlas_json_is_strict():
    doc = strict(run_app(GAIT_ATLAS, "--energy", 839, "--alpha", 1.15, "--vary", "alpha", "-q", "--json"))
    assert doc["branches"] and all(b["points"] for b in doc["branches"])
    ends = [b for b in doc["bifurcations"] if b["kind"] == "end"]
    assert ends and all("end_reason" in b for b in ends)
    assert all("end_reason" not in b for b in doc["bifurcations"] if b["kind"] != "end")
