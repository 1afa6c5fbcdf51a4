"""A 4-axis scan file (energy, alpha, y0, stiffness; vy0 fixed) as xarray reads it: the
dimensions in the documented order with their coordinates, and the physics of its starts: a
start is invalid exactly where the energy is below the VLO's potential and vertical kinetic
energy, m g y0 + k (l0 - y0)^2 / 2 + m vy0^2 / 2, which depends on the stiffness axis.

Usage: check_axes.py four.h5 (as scan_scale_app.cpp writes it)."""
import sys

import numpy as np
import xarray as xr

ds = xr.open_dataset(sys.argv[1])
assert ds.status.dims == ("energy", "alpha", "y0_index", "stiffness"), ds.status.dims
assert ds.y_vlo.dims == ("energy", "alpha", "y0_index", "stiffness", "vlo"), ds.y_vlo.dims
assert ds.y0.dims == ("alpha", "y0_index"), ds.y0.dims
np.testing.assert_allclose(ds.energy.values, 700 + 35 * np.arange(4))
np.testing.assert_allclose(ds.stiffness.values, 10000 + 4000 * np.arange(3))
assert ds.stiffness.attrs["units"] == "N m-1"
assert "stiffness" not in ds.attrs and ds.attrs["vy0"] == 0.25 and ds.attrs["mass"] == 80.0
assert "y0" in ds.status.coords

m, g, l0, vy0 = ds.attrs["mass"], ds.attrs["gravity"], ds.attrs["leg_length"], ds.attrs["vy0"]
y0 = ds.y0
need = m * g * y0 + 0.5 * ds.stiffness * (l0 - y0) ** 2 + 0.5 * m * vy0**2
meanings = ds.status.attrs["flag_meanings"].split()
invalid = int(ds.status.attrs["flag_values"][meanings.index("invalid_energy")])
is_invalid = ds.status == invalid
expected = ds.energy < need
clear = abs(ds.energy - need) > 1e-6 * need  # a start on the boundary could go either way
assert bool((is_invalid == expected).where(clear, True).all()), "invalid starts are not where E < potential"
# Both kinds are there, and the stiffness decides some: the test is not vacuous.
assert 0 < int(is_invalid.sum()) < is_invalid.size
assert bool((is_invalid.any("stiffness") & ~is_invalid.all("stiffness")).any())
print("ok")
