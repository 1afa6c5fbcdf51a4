#include <slipwalk/io/dataset.hpp>

#include <algorithm>
#include <numeric>

#include <slipwalk/parameters.hpp>

#include <slipwalk/io/error.hpp>
#include <slipwalk/io/integrators.hpp>
#include "dataset_writer.hpp"
#include "file_header.hpp"
#include "h5.hpp"

namespace slipwalk {

void Dataset::add_dimension(std::string name, Values values, std::string units, std::string long_name) {
  Variable v{name, {name}, std::move(values), {}};
  // The order the writer has always used for a dimension: units first.
  if (!units.empty()) v.attributes.push_back({"units", std::move(units)});
  v.attributes.push_back({"long_name", std::move(long_name)});
  dimensions.push_back(std::move(v));
}

Variable& Dataset::add_variable(std::string name, std::vector<std::string> dims, Values values,
                                std::string long_name, std::string units) {
  Variable v{std::move(name), std::move(dims), std::move(values), {{"long_name", std::move(long_name)}}};
  if (!units.empty()) v.attributes.push_back({"units", std::move(units)});
  variables.push_back(std::move(v));
  return variables.back();
}

void Dataset::add_attributes(const std::vector<Attribute>& more) {
  attributes.insert(attributes.end(), more.begin(), more.end());
}

Dataset& Dataset::add_group(std::string group) {
  groups.push_back(Dataset{});
  groups.back().name = std::move(group);
  return groups.back();
}

std::size_t Dataset::dimension_size(std::string_view name) const {
  const auto d =
      std::find_if(dimensions.begin(), dimensions.end(), [&](const Variable& v) { return v.name == name; });
  if (d == dimensions.end()) throw Error("internal: no dimension " + std::string(name));
  return std::visit([](const auto& values) { return values.size(); }, d->values);
}

std::vector<std::int32_t> index_values(std::size_t count, int first) {
  std::vector<std::int32_t> v(count);
  std::iota(v.begin(), v.end(), first);
  return v;
}

std::vector<Attribute> header_attributes(const std::string& kind, std::int64_t schema,
                                         const std::string& title, const Provenance& p) {
  return {{"slipwalk_file", kind},
          {"slipwalk_schema", schema},
          {"Conventions", std::string("CF-1.8")},
          {"title", title},
          {"program", p.program},
          {"version", p.version},
          {"git_revision", p.git_revision},
          {"command_line", p.command_line},
          {"created_utc", p.created_utc}};
}

std::vector<Attribute> model_attributes(const ModelParameters& model) {
  std::vector<Attribute> a;
  for (const Parameter p : kModelParameters)
    a.push_back({std::string(parameter_name(p)), model.*info(p).model_field});
  return a;
}

std::vector<Attribute> integrator_attributes(const Integrator& integrator) {
  std::vector<Attribute> a{{"integrator", integrator.name}};
  if (integrator.name == "cvode") {
    a.push_back({"rtol", integrator.cvode.relative_tolerance});
    a.push_back({"atol", integrator.cvode.absolute_tolerance});
    a.push_back({"max_step", integrator.cvode.max_step});
  }
  return a;
}

void write_attributes(hid_t object, const std::vector<Attribute>& attributes) {
  for (const Attribute& a : attributes) {
    std::visit(
        [&](const auto& value) {
          if constexpr (std::is_same_v<std::decay_t<decltype(value)>, std::vector<std::int8_t>>) {
            h5::write_attribute(object, a.name, std::span<const std::int8_t>(value));
          } else {
            h5::write_attribute(object, a.name, value);
          }
        },
        a.value);
  }
}

namespace {

/// The text attribute `name` of `v`, or "" where it has none.
std::string text_attribute(const Variable& v, std::string_view name) {
  for (const Attribute& a : v.attributes) {
    if (a.name == name) return std::get<std::string>(a.value);
  }
  return {};
}

} // namespace

std::vector<Attribute> with_units(const std::vector<Attribute>& attributes) {
  std::vector<Attribute> described;
  for (const Attribute& a : attributes) {
    described.push_back(a);
    const std::optional<Parameter> p = find_parameter(a.name);
    if (p && !parameter_units(*p).empty() && !std::holds_alternative<std::string>(a.value))
      described.push_back({a.name + "_units", std::string(parameter_units(*p))});
  }
  return described;
}

void write_dataset(const std::string& path, const Dataset& d) {
  h5::Writer file(path);
  write_into(file, d);
  file.close();
}

namespace {

/// Writes the dimensions, variables and groups of `d`, a group whose objects' names begin with
/// `prefix` ("" for the root, "group/" for a group).
void write_group(h5::Writer& file, const Dataset& d, const std::string& prefix) {
  const auto in_group = [&](const std::vector<std::string>& dims) {
    std::vector<std::string> named;
    for (const std::string& dim : dims) named.push_back(prefix + dim);
    return named;
  };
  for (const Variable& v : d.dimensions) {
    std::visit(
        [&](const auto& values) {
          using T = typename std::decay_t<decltype(values)>::value_type;
          if constexpr (std::is_same_v<T, std::int8_t>) {
            throw Error("internal: dimension " + v.name + " of int8");
          } else {
            file.dimension<T>(prefix + v.name, values, text_attribute(v, "units"),
                              text_attribute(v, "long_name"));
          }
        },
        v.values);
  }
  for (const Variable& v : d.variables) {
    const h5::Id dataset = std::visit(
        [&](const auto& values) {
          using T = typename std::decay_t<decltype(values)>::value_type;
          return file.variable<T>(prefix + v.name, in_group(v.dims), values, text_attribute(v, "long_name"),
                                  text_attribute(v, "units"));
        },
        v.values);
    // Writer::variable has written long_name and units; the others follow in their order.
    std::vector<Attribute> others;
    std::copy_if(v.attributes.begin(), v.attributes.end(), std::back_inserter(others),
                 [](const Attribute& a) { return a.name != "long_name" && a.name != "units"; });
    write_attributes(dataset.get(), others);
  }
  for (const Dataset& g : d.groups) {
    const h5::Id group = file.group(prefix + g.name);
    write_attributes(group.get(), with_units(g.attributes));
    write_group(file, g, prefix + g.name + "/");
  }
}

} // namespace

void write_into(h5::Writer& file, const Dataset& d) {
  write_attributes(file.root(), with_units(d.attributes));
  write_group(file, d, "");
}

} // namespace slipwalk
