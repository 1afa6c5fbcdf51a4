"""slipwalk.fixed_points against find_fixed_points and its fixed_points.h5."""
import numpy as np
import pytest

import slipwalk
from conftest import FIND_FIXED_POINTS, app_error, assert_same_content, open_file, run_app


@pytest.fixture(scope="module")
def example_files(tmp_path_factory):
    """fixed_points.h5 in point mode at the seed's two example gaits."""
    directory = tmp_path_factory.mktemp("fixed_points")
    files = {}
    for energy, alpha in ((839, 1.068), (812, 1.236)):
        path = directory / f"{energy}.h5"
        run_app(FIND_FIXED_POINTS, "--energy", energy, "--alpha", alpha, "-o", path)
        files[energy, alpha] = open_file(path)
    return files


@pytest.mark.parametrize("energy, alpha", [(839, 1.068), (812, 1.236)])
def test_same_content_as_the_fixed_points_file(example_files, energy, alpha):
    ds = slipwalk.fixed_points(energy, alpha)
    assert_same_content(ds, example_files[energy, alpha])


def test_the_seeds_example_gaits(example_files):
    """The README's table: one unstable focus at 839 J, three unstable gaits at 812 J."""
    stable = slipwalk.fixed_points(839, 1.068)
    assert stable.sizes["fixed_point"] == 1 and not stable.stable.any()
    assert abs(float(stable.y[0]) - 0.9944123309) < 1e-10 and abs(float(stable.max_modulus[0]) - 1.11798) < 1e-5
    unstable = slipwalk.fixed_points(812, 1.236)
    np.testing.assert_allclose(unstable.y, [0.9557163471, 0.9612698936, 0.9625440835], atol=1e-10)
    assert not unstable.stable.any() and abs(float(unstable.vy[2]) - 0.0407) < 1e-4


def test_records_hold_the_datasets_numbers():
    ds = slipwalk.fixed_points(812, 1.236)
    records = slipwalk.fixed_points(812, 1.236, records=True)
    assert len(records) == ds.sizes["fixed_point"]
    for i, r in enumerate(records):
        for name in ("energy", "alpha", "y", "vy", "vx", "max_modulus", "step_length", "residual"):
            assert r[name] == ds[name].values[i]
        assert r["stable"] == bool(ds.stable.values[i])
        assert r["eig_re"] == tuple(ds.eig_re.values[i]) and r["eig_im"] == tuple(ds.eig_im.values[i])


def test_every_gait_is_a_fixed_point_and_its_eigenvalues_are_of_its_jacobian():
    for g in slipwalk.fixed_points(812, 1.236, records=True):
        s = slipwalk.stride_map(812, 1.236, g["y"], g["vy"], jacobian=True)
        assert max(abs(s.z[0] - g["y"]), abs(s.z[1] - g["vy"])) < 1e-10
        modulus = max(abs(np.linalg.eigvals(s.jacobian)))
        assert abs(modulus - g["max_modulus"]) < 1e-5 and g["stable"] == (g["max_modulus"] < 1)


def test_the_same_for_any_thread_count():
    assert_same_content(slipwalk.fixed_points(812, 1.236, threads=1), slipwalk.fixed_points(812, 1.236, threads=2))


def test_a_guess():
    ds = slipwalk.fixed_points(839, 1.068, guesses=[(0.99441, 0.0)])
    assert ds.sizes["fixed_point"] == 1


@pytest.mark.parametrize("python, app", [
    (dict(energy=700, alpha=1.068), ["--energy", 700, "--alpha", 1.068]),
    (dict(energy=839, alpha=1.7), ["--energy", 839, "--alpha", 1.7]),
    (dict(energy=839, alpha=1.068, dt=0), ["--energy", 839, "--alpha", 1.068, "--map-dt", 0]),
    (dict(energy=839, alpha=1.068, tolerance=-1), ["--energy", 839, "--alpha", 1.068, "--tolerance", -1]),
    (dict(energy=839, alpha=1.068, jacobian_method="differences", difference_step=0),
     ["--energy", 839, "--alpha", 1.068, "--jacobian", "differences", "--difference-step", 0]),
    (dict(energy=839, alpha=1.068, difference_step=1e-6),
     ["--energy", 839, "--alpha", 1.068, "--difference-step", 1e-6]),
    # A step of 1e-17 made the Jacobian rounding noise: the unstable gait (|lambda| 1.118) "stable".
    (dict(energy=839, alpha=1.068, jacobian_method="differences", difference_step=1e-17),
     ["--energy", 839, "--alpha", 1.068, "--jacobian", "differences", "--difference-step", 1e-17]),
    (dict(energy=839, alpha=1.068, threads=100000), ["--energy", 839, "--alpha", 1.068, "--threads", 100000]),
])
def test_bad_input_raises_the_executables_message(python, app):
    with pytest.raises(ValueError) as raised:
        slipwalk.fixed_points(**python)
    assert str(raised.value) == app_error(FIND_FIXED_POINTS, *app)


def test_bad_thread_count():
    with pytest.raises(ValueError, match="threads must be at least 1 and at most 1024, got 0"):
        slipwalk.fixed_points(839, 1.068, threads=0)
