"""The module under a comma-decimal locale: Python's locale.setlocale sets the C library's,
which printf and strtod follow, and the module's numbers must still read and print as the
executables' do (which run here in the C locale)."""
import locale

import pytest

import slipwalk
from conftest import SCAN_GRID, WALK, app_error, assert_same_content, open_file, run_app

COMMA_LOCALES = ("de_DE.UTF-8", "de_DE.utf8", "fr_FR.UTF-8", "nl_NL.UTF-8", "ru_RU.UTF-8")


@pytest.fixture
def comma_decimals():
    """LC_NUMERIC set to a locale that writes 0,5 for the test's duration (skipped without one)."""
    before = locale.setlocale(locale.LC_NUMERIC)
    for name in COMMA_LOCALES:
        try:
            locale.setlocale(locale.LC_NUMERIC, name)
        except locale.Error:
            continue
        if locale.localeconv()["decimal_point"] == ",":
            break
    else:
        locale.setlocale(locale.LC_NUMERIC, before)
        pytest.skip("no comma-decimal locale is installed")
    yield
    locale.setlocale(locale.LC_NUMERIC, before)


def test_the_locale_is_in_force(comma_decimals):
    # What the module must not be subject to: the C library's formatting follows the locale.
    assert locale.format_string("%.1f", 0.5) == "0,5"


def test_messages_print_numbers_as_the_executables_do(comma_decimals):
    with pytest.raises(slipwalk.Error) as raised:
        slipwalk.walk(700.5, 1.068)
    assert str(raised.value) == app_error(WALK, "--energy", 700.5, "--alpha", 1.068, "--y0", 0.995)
    assert "700.5" in str(raised.value)


def test_a_scan_configuration_reads_back_with_scan_grid(comma_decimals, tmp_path):
    ds = slipwalk.scan(energy=(830.5, 839.25, 3), alpha=(1.0625, 1.1875, 2), y0_fraction=(0.875, 0.9375, 2),
                       dt=0.00125, survival_steps=2, threads=1)
    config = tmp_path / "scan.toml"
    config.write_text(ds.attrs["configuration"])
    assert "830.5" in ds.attrs["configuration"] and "830,5" not in ds.attrs["configuration"]
    out = tmp_path / "scan.h5"
    run_app(SCAN_GRID, "--config", config, "--threads", 1, "-q", "-o", out)
    written = open_file(out)
    for name in ("threads",):
        written.attrs.pop(name)
        ds.attrs.pop(name)
    assert_same_content(ds, written)


def test_results_as_in_the_c_locale(comma_decimals):
    here = slipwalk.fixed_points(839, 1.068, records=True)
    locale.setlocale(locale.LC_NUMERIC, "C")
    assert slipwalk.fixed_points(839, 1.068, records=True) == here
