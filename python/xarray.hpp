#pragma once
/// \file
/// The in-memory content of a slipwalk file (dataset.hpp) as an xarray.Dataset: what
/// xarray.open_dataset gives for the file the same Dataset is written to.
#include <pybind11/pybind11.h>

#include <slipwalk/io/dataset.hpp>

namespace slipwalk::python {

/// `d` as an xarray.Dataset: each dimension a coordinate, each variable on its dimensions with
/// its attributes, the root's attributes as the Dataset's; numbers as numpy scalars, as a file
/// read back gives them. A variable's `coordinates` attribute makes the variables it names
/// coordinates, as xarray's CF decoding does on reading.
pybind11::object to_xarray(const Dataset& d);

/// The groups of `d` by name, each as an xarray.Dataset (to_xarray) with the root's attributes
/// before its own: what xarray.open_dataset(path, group=name) gives for each, with the file's.
pybind11::dict to_xarray_groups(const Dataset& d);

} // namespace slipwalk::python
