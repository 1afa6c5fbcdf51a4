"""slipwalk.Model, the rule sets, the module's errors and its documentation."""
import pydoc

import pytest

import slipwalk
from conftest import SCAN_GRID, WALK, app_error


def test_defaults_are_the_seeds():
    m = slipwalk.Model()
    assert (m.mass, m.leg_length, m.stiffness, m.gravity) == (80.0, 1.0, 14000.0, 9.81)
    assert m == slipwalk.Model(mass=80, leg_length=1, stiffness=14000, gravity=9.81)
    assert eval(repr(m), {"Model": slipwalk.Model}) == m


@pytest.mark.parametrize("field, flag", [("mass", "--mass"), ("leg_length", "--leg-length"),
                                         ("stiffness", "--stiffness")])
@pytest.mark.parametrize("value", [0.0, -1.0, float("nan"), float("inf")])
def test_bad_model_raises_the_executables_message(field, flag, value):
    with pytest.raises(ValueError) as raised:
        slipwalk.Model(**{field: value})
    assert str(raised.value) == app_error(SCAN_GRID, flag, value)


def test_rule_sets_by_name():
    assert slipwalk.RULE_SETS == ("physical", "seed", "flight")
    for rules in slipwalk.RULE_SETS:
        assert slipwalk.walk(839, 1.068, steps=30, rules=rules).attrs["rules"] == rules
    with pytest.raises(ValueError) as raised:
        slipwalk.scan(rules="Physical")
    assert str(raised.value) == app_error(WALK, "--energy", 839, "--alpha", 1, "--y0", 0.9, "--rules", "Physical")


@pytest.mark.parametrize("function, shown", [
    (slipwalk.walk, ["y0: float = 0.995", "energy [J]"]),
    (slipwalk.stride_map, ["jacobian: bool = False", "vy [m/s]"]),
    (slipwalk.fixed_points, ["dt: float = 0.0001", "alpha [rad]"]),
    (slipwalk.scan, ["strides: int = 2", "energy [J]"]),
    (slipwalk.open_scan, ["open_scan(path: str)", "xarray.Dataset"]),
])
def test_help_shows_the_signature_and_units(function, shown):
    text = pydoc.render_doc(function)
    for fragment in shown:
        assert fragment in text
