#include <slipwalk/io/atlas_config.hpp>

#include <toml++/toml.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <numbers>
#include <vector>

#include <slipwalk/io/config.hpp>
#include <slipwalk/io/error.hpp>

#include "toml_text.hpp"

namespace slipwalk {
namespace {

std::string at_line(const std::string& source, const toml::node& node) {
  return where(source, node.source()) + ": ";
}

std::string toml_string(std::string_view text) {
  std::string out(1, '"');
  out += text;
  out += '"';
  return out;
}

/// One key of the file: how it is read into a spec and written from one. Every key is one
/// entry, so the reader and the writer cannot disagree.
struct Field {
  std::string key; ///< "model.mass", "range.alpha.min", ...
  std::function<void(AtlasSpec&, const toml::node&, const std::string& where)> read;
  std::function<std::string(const AtlasSpec&)> write; ///< the value's TOML text
};

double number(const toml::node& n, const std::string& where, const std::string& key) {
  if (auto v = n.as_floating_point()) return v->get();
  if (auto v = n.as_integer()) return static_cast<double>(v->get());
  throw Error(where + key + " must be a number");
}

std::string text(const toml::node& n, const std::string& where, const std::string& key) {
  if (auto v = n.as_string()) return v->get();
  throw Error(where + key + " must be a string");
}

/// An integer setting of `p`'s row, refused outside its range with the row's message.
int count(const toml::node& n, const std::string& where, Parameter p) {
  const auto v = n.as_integer();
  if (!v) throw Error(where + std::string(parameter_name(p)) + " must be an integer");
  if (std::string problem = check_parameter(p, double(v->get())); !problem.empty())
    throw Error(where + problem);
  return static_cast<int>(v->get());
}

/// A number: `at(spec)` is its place in a spec, const or not.
template <class At>
Field number_field(const std::string& key, At at) {
  return {key,
          [key, at](AtlasSpec& s, const toml::node& n, const std::string& w) { at(s) = number(n, w, key); },
          [at](const AtlasSpec& s) { return number_text(at(s)); }};
}

std::vector<Field> fields() {
  std::vector<Field> f;
  f.push_back(Field{
      "mode", [](AtlasSpec& s, const toml::node& n, const std::string& w) { s.mode = text(n, w, "mode"); },
      [](const AtlasSpec& s) { return toml_string(s.mode); }});
  f.push_back(Field{"rules",
                    [](AtlasSpec& s, const toml::node& n, const std::string& w) {
                      try {
                        s.settings.rules = parse_rules(text(n, w, "rules"));
                      } catch (const Error& e) {
                        throw Error(w + e.what());
                      }
                    },
                    [](const AtlasSpec& s) { return toml_string(rules_name(s.settings.rules)); }});
  f.push_back(number_field(
      "map_dt", [](auto& s) -> auto& { return s.settings.dt; }));
  f.push_back(Field{"jacobian",
                    [](AtlasSpec& s, const toml::node& n, const std::string& w) {
                      try {
                        s.derivatives.method = parse_jacobian(text(n, w, "jacobian"));
                      } catch (const Error& e) {
                        throw Error(w + e.what());
                      }
                    },
                    [](const AtlasSpec& s) { return toml_string(jacobian_name(s.derivatives.method)); }});
  f.push_back(number_field(
      "difference_step", [](auto& s) -> auto& { return s.derivatives.difference_step; }));
  f.push_back(number_field(
      "energy", [](auto& s) -> auto& { return s.energy; }));
  f.push_back(number_field(
      "alpha", [](auto& s) -> auto& { return s.settings.touchdown_angle; }));
  f.push_back(Field{"vary",
                    [](AtlasSpec& s, const toml::node& n, const std::string& w) {
                      try {
                        s.vary = parse_parameter_name(text(n, w, "vary"));
                      } catch (const Error& e) {
                        throw Error(w + e.what());
                      }
                    },
                    [](const AtlasSpec& s) { return toml_string(parameter_name(s.vary)); }});
  f.push_back(Field{"region",
                    [](AtlasSpec& s, const toml::node& n, const std::string& w) {
                      const toml::array* a = n.as_array();
                      if (a == nullptr || a->size() != 2)
                        throw Error(w + "region must be an array of two parameter names");
                      for (std::size_t i = 0; i < 2; ++i) {
                        try {
                          s.region[i] = parse_parameter_name(text(*a->get(i), w, "region"));
                        } catch (const Error& e) {
                          throw Error(w + e.what());
                        }
                      }
                    },
                    [](const AtlasSpec& s) {
                      std::string list = "[";
                      list += toml_string(parameter_name(s.region[0]));
                      list += ", ";
                      list += toml_string(parameter_name(s.region[1]));
                      return list + "]";
                    }});
  f.push_back(Field{"lines",
                    [](AtlasSpec& s, const toml::node& n, const std::string& w) {
                      s.lines = count(n, w, Parameter::lines);
                    },
                    [](const AtlasSpec& s) { return std::to_string(s.lines); }});
  f.push_back(Field{"seed_points",
                    [](AtlasSpec& s, const toml::node& n, const std::string& w) {
                      s.seed_points = count(n, w, Parameter::seed_points);
                    },
                    [](const AtlasSpec& s) { return std::to_string(s.seed_points); }});
  // The [model] table: a key for each of the registry's model rows, in the order the atlas
  // files' configuration has always listed them.
  constexpr std::array kModel{Parameter::mass, Parameter::leg_length, Parameter::stiffness,
                              Parameter::gravity};
  static_assert(std::ranges::is_permutation(kModel, kModelParameters),
                "every model parameter has its key in the atlas's [model] table");
  for (Parameter p : kModel) {
    f.push_back(number_field(
        "model." + std::string(parameter_name(p)), [p](auto& s) -> auto& {
          return s.settings.model.*info(p).model_field;
        }));
  }
  for (Parameter p : kParameters) {
    const std::string name(parameter_name(p));
    const int i = index_of(p);
    for (const bool low : {true, false}) {
      std::string key = "range.";
      key += name;
      key += low ? ".min" : ".max";
      f.push_back(
          {key,
           [key, i, low](AtlasSpec& s, const toml::node& n, const std::string& w) {
             (low ? s.ranges[i].min : s.ranges[i].max) = number(n, w, key);
           },
           [i, low](const AtlasSpec& s) { return number_text(low ? s.ranges[i].min : s.ranges[i].max); }});
    }
  }
  return f;
}

// Reads every leaf of `table` (keys joined by dots) with its field; an unknown key is an error.
void read_table(const toml::table& table, const std::string& prefix, const std::vector<Field>& f,
                AtlasSpec& spec, const std::string& source) {
  for (auto&& [key, node] : table) {
    const std::string name = prefix + std::string(key.str());
    if (const toml::table* t = node.as_table()) {
      read_table(*t, name + ".", f, spec, source);
      continue;
    }
    const auto it = std::find_if(f.begin(), f.end(), [&](const Field& field) { return field.key == name; });
    if (it == f.end()) throw Error(where(source, key.source()) + ": unknown key " + excerpt(name, 60));
    it->read(spec, node, at_line(source, node));
  }
}

} // namespace

std::array<ParameterRange, kParameterCount> default_ranges() {
  std::array<ParameterRange, kParameterCount> r{};
  const WalkSettings defaults;
  for (Parameter p : kParameters) {
    const double v = parameter_value(defaults, 0.0, p);
    r[index_of(p)] = {0.5 * v, 2.0 * v};
  }
  r[index_of(Parameter::alpha)] = {std::numbers::pi / 2 - std::numbers::pi / 5, std::numbers::pi / 2};
  r[index_of(Parameter::energy)] = {800.0, 840.0};
  r[index_of(Parameter::stiffness)] = {5000.0, 30000.0};
  return r;
}

AtlasSpec default_atlas_spec() {
  AtlasSpec s;
  s.settings.dt = 1e-4;
  s.settings.touchdown_angle = 1.15;
  return s;
}

std::string validate(const AtlasSpec& s) {
  if (s.mode != "families" && s.mode != "region")
    return "mode must be families or region, got '" + s.mode + "'";
  // Its families' ends and contact-sequence tests know walking only: a family would pass from
  // walking into running unseen.
  if (s.settings.rules == Rules::flight) return "gait_atlas does not follow gaits under the flight rules";
  if (std::string problem = validate(s.settings.model); !problem.empty()) return problem;
  for (const auto& [p, v] :
       {std::pair{Parameter::map_dt, s.settings.dt}, std::pair{Parameter::energy, s.energy},
        std::pair{Parameter::alpha, s.settings.touchdown_angle}, std::pair{Parameter::lines, double(s.lines)},
        std::pair{Parameter::seed_points, double(s.seed_points)},
        std::pair{Parameter::difference_step, s.derivatives.difference_step}}) {
    if (std::string problem = check_parameter(p, v); !problem.empty()) return problem;
  }
  if (std::string problem = validate_jacobian(Integrator{}, s.settings.dt, s.derivatives); !problem.empty())
    return problem;
  for (Parameter p : kParameters) {
    const ParameterRange& r = s.ranges[index_of(p)];
    const std::string name(parameter_name(p));
    if (!std::isfinite(r.min) || !std::isfinite(r.max)) return "the range of " + name + " must be finite";
    if (!(r.min < r.max)) {
      return "the range of " + name + " is empty or inverted (min " + number_text(r.min) + ", max " +
             number_text(r.max) + ")";
    }
    if (p != Parameter::gravity && p != Parameter::energy && r.min <= 0.0) {
      return "the range of " + name + " must be positive";
    }
  }
  const ParameterRange& a = s.ranges[index_of(Parameter::alpha)];
  if (a.max > std::numbers::pi / 2 + 1e-15) return "the range of alpha must lie in (0, pi/2] rad";
  if (s.mode == "region") {
    if (s.region[0] == s.region[1]) return "the region needs two different parameters";
  }
  return {};
}

AtlasSpec parse_atlas_config(std::string_view text, const std::string& source, AtlasSpec spec) {
  read_table(parse_toml(text, source), "", fields(), spec, source);
  return spec;
}

AtlasSpec read_atlas_config(const std::string& path, AtlasSpec spec) {
  return parse_atlas_config(read_config_text(path), path, spec);
}

std::string to_toml(const AtlasSpec& spec) {
  // Top-level keys first, then each table under its header, in the fields' order.
  std::string top = "# slipwalk gait atlas\n";
  std::string tables;
  std::string table;
  for (const Field& f : fields()) {
    const std::size_t dot = f.key.rfind('.');
    if (dot == std::string::npos) {
      top += f.key + " = " + f.write(spec) + "\n";
      continue;
    }
    const std::string header = f.key.substr(0, dot);
    if (header != table) {
      tables += "\n[" + header + "]\n";
      table = header;
    }
    tables += f.key.substr(dot + 1) + " = " + f.write(spec) + "\n";
  }
  return top + tables;
}

AtlasOptions atlas_options(const AtlasSpec& spec) {
  AtlasOptions o;
  const ParameterRange& r = spec.ranges[index_of(spec.mode == "region" ? spec.region[0] : spec.vary)];
  o.family.parameter = spec.mode == "region" ? spec.region[0] : spec.vary;
  o.family.min = r.min;
  o.family.max = r.max;
  o.family.derivatives = spec.derivatives;
  o.family.switch_only_at_stability_boundaries = spec.mode == "region";
  o.curve.derivatives = spec.derivatives;
  // A differences Jacobian is smooth only to about 1e-8 (its step divides the map's rounding):
  // the test functions, determinants of it, are known no better than 1e-7, and their
  // differences over the step of the test's gradient must stand well above that.
  const bool differences = spec.derivatives.method == JacobianMethod::differences;
  o.curve.continuation.tolerance = differences ? 1e-7 : 1e-9;
  if (differences) o.curve.difference_step = 1e-5;
  o.lines = spec.lines;
  o.seed_points = spec.seed_points;
  return o;
}

ParameterBox region_box(const AtlasSpec& spec) {
  ParameterBox box;
  box.parameters = spec.region;
  for (int k = 0; k < 2; ++k) {
    box.min[k] = spec.ranges[index_of(spec.region[k])].min;
    box.max[k] = spec.ranges[index_of(spec.region[k])].max;
  }
  return box;
}

} // namespace slipwalk
