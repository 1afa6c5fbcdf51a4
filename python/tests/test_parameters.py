"""The parameter registry (slipwalk.PARAMETERS) against every app: each row offered on the
command lines where it applies, written into the files with its units, one `[model]` table read
alike by every app that reads an experiment file, and Python's scan() taking every scan axis."""
import re

import pytest

import slipwalk
from conftest import (FIND_FIXED_POINTS, GAIT_ATLAS, SCAN_GRID, WALK, app_error, assert_same_content, open_file,
                      run_app)

APPS = {"scan_grid": SCAN_GRID, "find_fixed_points": FIND_FIXED_POINTS, "walk": WALK, "gait_atlas": GAIT_ATLAS}

# The settings each app takes; the model's parameters, energy and alpha are every app's.
SETTINGS = {
    "scan_grid": {"dt", "survival_dt", "max_stride_time", "strides", "survival_steps", "threads", "rtol", "atol",
                  "max_step"},
    "find_fixed_points": {"map_dt", "threads", "difference_step", "tolerance", "rtol", "atol", "max_step"},
    "walk": {"dt", "max_stride_time", "steps", "every"},
    "gait_atlas": {"map_dt", "difference_step", "threads", "lines", "seed_points"},
}

TINY = ["--energy-min", 830, "--energy-max", 840, "--energy-count", 2, "--alpha-min", 1.1, "--alpha-max", 1.2,
        "--alpha-count", 2, "--y0-count", 2, "--strides", 2, "--survival-steps", 0, "-q"]


def help_text(app):
    return run_app(APPS[app], "--help")


@pytest.fixture(scope="module")
def helps():
    return {app: help_text(app) for app in APPS}


def applies(name, row, app):
    if row["kind"] == "model" or name in ("energy", "alpha"):
        return True
    return name in SETTINGS[app]


@pytest.mark.parametrize("name", sorted(slipwalk.PARAMETERS))
def test_every_app_offers_each_parameter_where_it_applies(name, helps):
    row = slipwalk.PARAMETERS[name]
    takers = [app for app in APPS if applies(name, row, app)]
    assert takers or name in ("y0", "vy0"), f"{name} is taken by no app"
    for app in takers:
        assert row["flag"] + " " in helps[app] or row["flag"] + "," in helps[app], f"{app} --help lacks {row['flag']}"
    if row["scan_axis"]:
        for suffix in ("-min", "-max", "-count"):
            assert row["flag"] + suffix in helps["scan_grid"]


@pytest.mark.parametrize("name", [n for n, r in slipwalk.PARAMETERS.items() if r["scan_axis"] and n != "y0"])
def test_the_scan_file_writes_each_axis_with_its_units(tmp_path, name):
    row = slipwalk.PARAMETERS[name]
    default = row["default"]
    low, high = (1.1, 1.2) if name == "alpha" else (default * 0.95, default * 1.05) if default else (-0.01, 0.01)
    path = tmp_path / "axis.h5"
    run_app(SCAN_GRID, *TINY, f"{row['flag']}-min", low, f"{row['flag']}-max", high, f"{row['flag']}-count", 2,
            "-o", path)
    ds = open_file(path)
    assert ds[name].attrs["units"] == row["units"]
    assert ds[name].attrs["long_name"] == row["long_name"]
    assert ds.sizes[name] == 2


def test_every_file_writes_its_parameters_attributes_with_their_units(tmp_path):
    point = ["--energy", 839, "--alpha", 1.15]
    files = {"scan_grid": (SCAN_GRID, *TINY), "find_fixed_points": (FIND_FIXED_POINTS, *point),
             "walk": (WALK, *point, "--y0", 0.97, "--steps", 2), "gait_atlas": (GAIT_ATLAS, *point, "-q")}
    for app, (executable, *args) in files.items():
        path = tmp_path / f"{app}.h5"
        run_app(executable, *args, "-o", path)
        attrs = open_file(path).attrs
        described = [n for n, r in slipwalk.PARAMETERS.items() if n in attrs and r["units"]]
        # The model's parameters are in every file; the start's and the settings' where they apply.
        assert {n for n, r in slipwalk.PARAMETERS.items() if r["kind"] == "model"} <= set(described), app
        for name in described:
            assert attrs[f"{name}_units"] == slipwalk.PARAMETERS[name]["units"], f"{app}: {name}"


def test_one_model_table_is_read_alike_by_every_app(tmp_path):
    model = {"mass": 75.0, "leg_length": 0.98, "stiffness": 15000.0, "gravity": 9.7}
    config = tmp_path / "model.toml"
    config.write_text("[model]\n" + "".join(f"{k} = {v}\n" for k, v in model.items()))
    scan = tmp_path / "scan.h5"
    run_app(SCAN_GRID, "--config", config, *TINY, "-o", scan)
    assert {k: float(open_file(scan).attrs[k]) for k in model} == model
    # gait_atlas reads the same table: the least energy it asks of a start depends on every
    # model parameter, and is the one find_fixed_points asks with that model on its command line.
    flags = [x for k, v in model.items() for x in (slipwalk.PARAMETERS[k]["flag"], v)]
    atlas = app_error(GAIT_ATLAS, "--config", config, "--energy", 10, "--alpha", 1.15)
    assert atlas == app_error(FIND_FIXED_POINTS, "--energy", 10, "--alpha", 1.15, *flags)
    assert atlas != app_error(FIND_FIXED_POINTS, "--energy", 10, "--alpha", 1.15)
    # find_fixed_points and walk read it too, as their model options say it.
    point = ["--energy", 839, "--alpha", 1.15]
    def gaits(*args):  # the table and summary, less the time taken
        return re.sub(r"; [0-9.]+ s$", "", run_app(FIND_FIXED_POINTS, *point, *args), flags=re.M)
    assert gaits("--config", config) == gaits(*flags)
    assert gaits("--config", config) != gaits()
    start = [*point, "--y0", 0.97, "--steps", 3]
    assert run_app(WALK, *start, "--config", config) == run_app(WALK, *start, *flags)
    assert run_app(WALK, *start, "--config", config) != run_app(WALK, *start)


@pytest.mark.parametrize("app", ["walk", "find_fixed_points"])
def test_an_app_refuses_the_keys_of_another(tmp_path, app):
    config = tmp_path / "scan.toml"
    config.write_text('rules = "seed"\nstrides = 3\n')
    message = app_error(APPS[app], "--energy", 839, "--alpha", 1.15, "--y0", 0.99, "--config", config) \
        if app == "walk" else app_error(APPS[app], "--energy", 839, "--alpha", 1.15, "--config", config)
    assert message.endswith(f"{config}:2: {app} reads only the model and rules of an experiment file, not strides")


def test_scan_takes_every_axis_that_scan_grid_takes(tmp_path):
    path = tmp_path / "stiffness.h5"
    grid = dict(energy=(830.0, 840.0, 2), alpha=(1.1, 1.2, 2), y0_fraction=(0.0, 1.0, 2), strides=2,
                survival_steps=0)
    run_app(SCAN_GRID, "--energy-min", 830, "--energy-max", 840, "--energy-count", 2, "--alpha-min", 1.1,
            "--alpha-max", 1.2, "--alpha-count", 2, "--y0-count", 2, "--strides", 2, "--survival-steps", 0,
            "--stiffness-min", 10000, "--stiffness-max", 30000, "--stiffness-count", 5, "--vy0", 0.01, "-q",
            "-o", path)
    ds = slipwalk.scan(**grid, stiffness=(10000, 30000, 5), vy0=0.01)
    assert ds.sizes["stiffness"] == 5
    assert_same_content(ds, open_file(path))


def test_a_fixed_model_parameter_overrides_the_model():
    ds = slipwalk.scan(energy=(830.0, 840.0, 2), alpha=1.15, y0_fraction=(0.0, 1.0, 2), strides=2,
                       survival_steps=0, model=slipwalk.Model(mass=70), mass=81.0)
    assert ds.attrs["mass"] == 81.0 and ds.sizes["alpha"] == 1


def test_model_takes_each_model_row_and_nothing_else():
    rows = [n for n, r in slipwalk.PARAMETERS.items() if r["kind"] == "model"]
    assert rows
    changed = {n: slipwalk.PARAMETERS[n]["default"] * 1.5 for n in rows}
    m = slipwalk.Model(**changed)
    assert {n: getattr(m, n) for n in rows} == changed
    assert eval(repr(m), {"Model": slipwalk.Model}) == m
    with pytest.raises(TypeError, match="unexpected keyword argument 'energy'"):
        slipwalk.Model(energy=800)
