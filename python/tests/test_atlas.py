"""slipwalk.gait_atlas and slipwalk.open_atlas against gait_atlas and its atlas file."""
import pytest

import slipwalk
from conftest import GAIT_ATLAS, WALK, assert_same_content, run_app

GROUPS = ("branches", "bifurcations", "curves")


@pytest.fixture(scope="module")
def families_file(tmp_path_factory):
    """The families through the gaits at 839 J and alpha 1.15, as gait_atlas writes them."""
    path = tmp_path_factory.mktemp("atlas") / "families.h5"
    run_app(GAIT_ATLAS, "--energy", 839, "--alpha", 1.15, "--vary", "alpha", "-q", "-o", path)
    return path


def test_open_atlas_reads_every_group(families_file):
    atlas = slipwalk.open_atlas(str(families_file))
    assert tuple(atlas) == GROUPS
    branches = atlas["branches"]
    assert branches.attrs["slipwalk_file"] == "atlas" and branches.attrs["mode"] == "families"
    # Every point belongs to one of the families, and the families are those of the seed's gaits.
    assert set(branches.branch_of_point.values) == set(range(branches.sizes["branch"]))
    assert branches.branch_kind.attrs["flag_meanings"] == "symmetric asymmetric period_two"
    # A located bifurcation is one: its test function vanishes there.
    bifurcations = atlas["bifurcations"]
    located = bifurcations.kind.values != 4  # not an end
    assert located.any() and abs(bifurcations.test_value.values[located]).max() < 1e-8


def test_gait_atlas_equals_the_executables_file(families_file):
    atlas = slipwalk.gait_atlas(energy=839, alpha=1.15, vary="alpha")
    from_file = slipwalk.open_atlas(str(families_file))
    assert tuple(atlas) == GROUPS
    for group in GROUPS:
        assert_same_content(atlas[group], from_file[group])


def test_open_atlas_refuses_another_kind_of_file(tmp_path):
    path = tmp_path / "walk.h5"
    run_app(WALK, "--energy", 839, "--alpha", 1.068, "--y0", 0.995, "--steps", 2, "-o", path)
    with pytest.raises(slipwalk.Error, match="not a slipwalk atlas file"):
        slipwalk.open_atlas(str(path))


@pytest.mark.parametrize("edit, says", [
    # An index of no family, a flag outside its enumeration, a float where an enumeration was,
    # a variable gone: each is refused before xarray reads the file.
    (lambda f: f["branches/branch_of_point"].__setitem__(0, 99), "branches: branch_of_point holds 99"),
    (lambda f: f["bifurcations/kind"].__setitem__(0, 42), "bifurcations: kind"),
    (lambda f: replace(f, "branches/stable", f["branches/stable"][...].astype("f8")), "branches: stable is"),
    (lambda f: f.__delitem__("curves/curve_kind"), "curve_kind"),
])
def test_open_atlas_refuses_a_damaged_file(families_file, tmp_path, edit, says):
    import shutil

    import h5py
    path = tmp_path / "damaged.h5"
    shutil.copy(families_file, path)
    with h5py.File(path, "r+") as f:
        edit(f)
    with pytest.raises(slipwalk.Error, match=says):
        slipwalk.open_atlas(str(path))


def replace(f, name, values):
    """The variable `name` of f rewritten with `values` (another type), its attributes kept."""
    attrs = {k: v for k, v in f[name].attrs.items() if k not in ("DIMENSION_LIST",)}
    del f[name]
    f[name] = values
    for k, v in attrs.items():
        f[name].attrs[k] = v
