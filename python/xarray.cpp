#include "xarray.hpp"

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <sstream>
#include <string>
#include <vector>

namespace slipwalk::python {
namespace py = pybind11;

namespace {

py::object attribute_value(const AttributeValue& value) {
  return std::visit(
      [](const auto& v) -> py::object {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, std::string>) {
          return py::str(v);
        } else if constexpr (std::is_same_v<T, std::vector<std::int8_t>>) {
          return py::array_t<std::int8_t>(static_cast<py::ssize_t>(v.size()), v.data());
        } else {
          return py::array_t<T>(std::vector<py::ssize_t>{}, &v)[py::tuple()]; // a numpy scalar
        }
      },
      value);
}

py::dict attributes(const std::vector<Attribute>& list) {
  py::dict out;
  for (const Attribute& a : list) {
    if (a.name != "coordinates") out[py::str(a.name)] = attribute_value(a.value);
  }
  return out;
}

py::array values(const Values& v, const std::vector<py::ssize_t>& shape) {
  return std::visit(
      [&](const auto& data) -> py::array {
        using T = typename std::decay_t<decltype(data)>::value_type;
        py::array_t<T> a(shape);
        std::copy(data.begin(), data.end(), a.mutable_data());
        return a;
      },
      v);
}

/// The names a variable's `coordinates` attribute lists.
std::vector<std::string> coordinate_names(const Variable& v) {
  std::vector<std::string> names;
  for (const Attribute& a : v.attributes) {
    if (a.name != "coordinates") continue;
    std::istringstream words(std::get<std::string>(a.value));
    for (std::string word; words >> word;) names.push_back(word);
  }
  return names;
}

} // namespace

py::object to_xarray(const Dataset& d) {
  const py::module_ xr = py::module_::import("xarray");
  const py::object variable = xr.attr("Variable");
  std::vector<std::string> coordinates;
  for (const Variable& v : d.variables) {
    for (std::string& name : coordinate_names(v)) {
      if (std::find(coordinates.begin(), coordinates.end(), name) == coordinates.end()) {
        coordinates.push_back(std::move(name));
      }
    }
  }
  py::dict coords;
  py::dict data_vars;
  for (const Variable& v : d.dimensions) {
    const auto n = static_cast<py::ssize_t>(d.dimension_size(v.name));
    coords[py::str(v.name)] =
        variable(py::make_tuple(v.name), values(v.values, {n}), attributes(v.attributes));
  }
  for (const Variable& v : d.variables) {
    std::vector<py::ssize_t> shape;
    for (const std::string& dim : v.dims) shape.push_back(static_cast<py::ssize_t>(d.dimension_size(dim)));
    const py::object x = variable(py::cast(v.dims), values(v.values, shape), attributes(v.attributes));
    const bool coordinate = std::find(coordinates.begin(), coordinates.end(), v.name) != coordinates.end();
    (coordinate ? coords : data_vars)[py::str(v.name)] = x;
  }
  return xr.attr("Dataset")(data_vars, coords, attributes(with_units(d.attributes)));
}

py::dict to_xarray_groups(const Dataset& d) {
  py::dict out;
  for (const Dataset& g : d.groups) {
    Dataset with_root = g;
    with_root.attributes = d.attributes;
    with_root.add_attributes(g.attributes);
    out[py::str(g.name)] = to_xarray(with_root);
  }
  return out;
}

} // namespace slipwalk::python
