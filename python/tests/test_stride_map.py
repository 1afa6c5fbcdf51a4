"""slipwalk.stride_map: P(z) and dP/dz, against the executables' walk and fixed points."""
import numpy as np
import pytest

import slipwalk
from conftest import FIND_FIXED_POINTS, WALK, app_error, open_file, run_app

# The one fixed point at the seed's "stable" example (find_fixed_points --energy 839 --alpha 1.068).
E, ALPHA = 839.0, 1.068


@pytest.fixture(scope="module")
def gait():
    (g,) = slipwalk.fixed_points(E, ALPHA, records=True)
    return g


def test_fixed_point_maps_to_itself(gait):
    s = slipwalk.stride_map(E, ALPHA, gait["y"], gait["vy"])
    assert s.status == "ok" and s.jacobian is None
    assert abs(s.z[0] - gait["y"]) < 1e-10 and abs(s.z[1] - gait["vy"]) < 1e-10
    assert s.step_length == gait["step_length"] and s.step_time == gait["step_time"]


def test_first_vlo_of_the_walk_executable_to_the_bit(tmp_path):
    """A stride is the walk to its first VLO: the same RK4 steps, the same numbers."""
    run_app(WALK, "--energy", E, "--alpha", ALPHA, "--y", 0.99, "--vy", 0.02, "--dt", 1e-4, "--steps", 2,
            "-o", tmp_path / "walk.h5")
    walk = open_file(tmp_path / "walk.h5")
    first_vlo = walk.event_kind.values.tolist().index(1)
    s = slipwalk.stride_map(E, ALPHA, 0.99, 0.02, dt=1e-4)
    assert s.z == (walk.event_y.values[first_vlo], walk.event_vy.values[first_vlo])
    assert s.step_time == walk.event_time.values[first_vlo]


def test_jacobian_has_the_fixed_points_eigenvalues(gait):
    """find_fixed_points takes its eigenvalues from the same core call at z*."""
    s = slipwalk.stride_map(E, ALPHA, gait["y"], gait["vy"], jacobian=True)
    assert s.jacobian.shape == (2, 2)
    eigenvalues = sorted(np.linalg.eigvals(s.jacobian), key=lambda z: z.imag)
    expected = sorted((complex(re, im) for re, im in zip(gait["eig_re"], gait["eig_im"])), key=lambda z: z.imag)
    np.testing.assert_allclose(eigenvalues, expected, rtol=0, atol=1e-12)


def central_difference(h, **at):
    """(P(at + h) - P(at - h)) / 2h in the one argument of stride_map that `h` names."""
    (name, step), = h.items()
    plus = slipwalk.stride_map(**(at | {name: at[name] + step})).z
    minus = slipwalk.stride_map(**(at | {name: at[name] - step})).z
    return (np.array(plus) - np.array(minus)) / (2 * step)


def test_derivatives_are_differences_of_the_map():
    at = dict(energy=E, alpha=ALPHA, y=0.99, vy=0.02)
    s = slipwalk.stride_map(**at, jacobian=True, parameters=["alpha", "energy"])
    assert s.status == "ok"
    np.testing.assert_allclose(s.jacobian[:, 0], central_difference({"y": 1e-5}, **at), rtol=1e-4)
    np.testing.assert_allclose(s.jacobian[:, 1], central_difference({"vy": 1e-5}, **at), rtol=1e-4)
    assert list(s.parameter_derivatives) == ["energy", "alpha"]  # in the core's order
    np.testing.assert_allclose(s.parameter_derivatives["alpha"], central_difference({"alpha": 1e-5}, **at),
                               rtol=1e-4)
    np.testing.assert_allclose(s.parameter_derivatives["energy"], central_difference({"energy": 1e-3}, **at),
                               rtol=1e-4)
    assert slipwalk.stride_map(**at).jacobian is None and slipwalk.stride_map(**at).parameter_derivatives == {}


def test_unknown_parameter():
    with pytest.raises(ValueError, match=r"unknown parameter 'angle' \(choose energy, alpha, stiffness, mass, "
                                         r"leg_length, gravity\)"):
        slipwalk.stride_map(E, ALPHA, 0.99, parameters=["angle"])


@pytest.mark.parametrize("python, app", [
    (dict(y=1.5), ["--y", 1.5, "--vy", 0]),
    (dict(y=0.99, vy=float("nan")), ["--y", 0.99, "--vy", "nan"]),
    (dict(y=0.99, dt=-1e-4), ["--y", 0.99, "--vy", 0, "--dt", -1e-4]),
    (dict(y=0.99, alpha=0.0), ["--y", 0.99, "--vy", 0, "--alpha", 0]),
])
def test_bad_input_raises_the_executables_message(python, app):
    args = dict(energy=E, alpha=ALPHA) | python
    with pytest.raises(ValueError) as raised:
        slipwalk.stride_map(**args)
    assert str(raised.value) == app_error(WALK, "--energy", E, "--alpha", ALPHA, *app)


def test_variational_jacobian_agrees_with_the_differences(gait):
    """The exact Jacobian of the RK4 map against its Richardson-extrapolated differences."""
    at = dict(energy=E, alpha=ALPHA, y=gait["y"], vy=gait["vy"], jacobian=True)
    exact = slipwalk.stride_map(**at).jacobian
    differences = slipwalk.stride_map(**at, jacobian_method="differences").jacobian
    assert np.abs(exact - differences).max() < 1e-6 and not np.array_equal(exact, differences)


@pytest.mark.parametrize("python, app", [
    (dict(jacobian_method="differences", difference_step=0.0),
     ["--jacobian", "differences", "--difference-step", 0]),
    (dict(difference_step=1e-6), ["--difference-step", 1e-6]),
    (dict(jacobian_method="exact"), ["--jacobian", "exact"]),
])
def test_bad_jacobian_choice(python, app):
    with pytest.raises(ValueError) as raised:
        slipwalk.stride_map(E, ALPHA, 0.99, jacobian=True, **python)
    assert str(raised.value) == app_error(FIND_FIXED_POINTS, "--energy", E, "--alpha", ALPHA, *app)


def test_a_stride_that_fails_says_how_as_the_walk_ends():
    s = slipwalk.stride_map(E, ALPHA, 0.88, 0.0)
    end = run_app(WALK, "--energy", E, "--alpha", ALPHA, "--y", 0.88, "--vy", 0, "--dt", 1e-4).splitlines()[-1]
    assert s.status == "flight" and end.startswith("end: flight at") and " and 0 strides;" in end
