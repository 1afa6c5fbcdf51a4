#include <slipwalk/io/config.hpp>

#include <toml++/toml.h>

#include <cstdio>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>

#include <slipwalk/io/error.hpp>

namespace slipwalk {
namespace {

std::string where(const std::string& source, const toml::source_region& region) {
  return source + ":" + std::to_string(region.begin.line);
}

double as_number(const toml::node& node, const std::string& key, const std::string& source) {
  if (auto v = node.as_floating_point()) return v->get();
  if (auto v = node.as_integer()) return static_cast<double>(v->get());
  throw Error(where(source, node.source()) + ": " + key + " must be a number");
}

int as_count(const toml::node& node, const std::string& key, const std::string& source) {
  const auto v = node.as_integer();
  if (!v) throw Error(where(source, node.source()) + ": " + key + " must be an integer");
  if (v->get() < INT32_MIN || v->get() > INT32_MAX) {
    throw Error(where(source, node.source()) + ": " + key + " is out of range");
  }
  return static_cast<int>(v->get());
}

using Setter = std::function<void(const toml::node&, const std::string& key)>;

// Applies each key of `table` with its setter; a key without one is an error.
void apply(const toml::table& table, const std::map<std::string, Setter>& setters, const std::string& prefix,
           const std::string& source) {
  for (auto&& [key, node] : table) {
    const std::string name = prefix + std::string(key.str());
    const auto it = setters.find(std::string(key.str()));
    if (it == setters.end()) throw Error(where(source, key.source()) + ": unknown key " + name);
    it->second(node, name);
  }
}

Setter number(double& target, const std::string& source) {
  return
      [&target, source](const toml::node& n, const std::string& key) { target = as_number(n, key, source); };
}

Setter count(int& target, const std::string& source) {
  return
      [&target, source](const toml::node& n, const std::string& key) { target = as_count(n, key, source); };
}

Setter table(std::map<std::string, Setter> setters, const std::string& source) {
  return [setters = std::move(setters), source](const toml::node& n, const std::string& key) {
    const toml::table* t = n.as_table();
    if (t == nullptr) throw Error(where(source, n.source()) + ": " + key + " must be a table");
    apply(*t, setters, key + ".", source);
  };
}

Setter axis(Axis& a, const std::string& source) {
  return table(
      {{"min", number(a.min, source)}, {"max", number(a.max, source)}, {"count", count(a.count, source)}},
      source);
}

std::string number_text(double v) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.17g", v);
  std::string text = buffer;
  // TOML has no bare nan/inf spelled by printf's way; such values never pass validate() anyway.
  if (text.find_first_of(".en") == std::string::npos) text += ".0";
  return text;
}

} // namespace

Rules parse_rules(const std::string& name) {
  if (name == "physical") return Rules::physical;
  if (name == "seed") return Rules::seed;
  throw Error("unknown rule set '" + name + "' (choose physical or seed)");
}

ScanSpec parse_scan_config(std::string_view text, const std::string& source, ScanSpec spec) {
  toml::table document;
  try {
    document = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    throw Error(where(source, e.source()) + ": malformed TOML: " + std::string(e.description()));
  }
  const std::map<std::string, Setter> setters{
      {"rules",
       [&](const toml::node& n, const std::string& key) {
         const auto v = n.as_string();
         if (!v) throw Error(where(source, n.source()) + ": " + key + " must be a string");
         try {
           spec.rules = parse_rules(v->get());
         } catch (const Error& e) {
           throw Error(where(source, n.source()) + ": " + e.what());
         }
       }},
      {"strides", count(spec.strides, source)},
      {"dt", number(spec.dt, source)},
      {"survival_steps", count(spec.survival_steps, source)},
      {"survival_dt", number(spec.survival_dt, source)},
      {"max_stride_time", number(spec.max_stride_time, source)},
      {"locate_events",
       [&](const toml::node& n, const std::string& key) {
         const auto v = n.as_boolean();
         if (!v) throw Error(where(source, n.source()) + ": " + key + " must be true or false");
         spec.locate_events = v->get();
       }},
      {"model", table({{"mass", number(spec.model.mass, source)},
                       {"leg_length", number(spec.model.leg_length, source)},
                       {"stiffness", number(spec.model.stiffness, source)},
                       {"gravity", number(spec.model.gravity, source)}},
                      source)},
      {"energy", axis(spec.grid.energy, source)},
      {"alpha", axis(spec.grid.alpha, source)},
      {"y0", axis(spec.grid.y0_fraction, source)},
  };
  apply(document, setters, "", source);
  return spec;
}

ScanSpec read_scan_config(const std::string& path, ScanSpec spec) {
  std::ifstream in(path);
  if (!in) throw Error("config file " + path + " cannot be read (missing?)");
  std::stringstream text;
  text << in.rdbuf();
  return parse_scan_config(text.str(), path, spec);
}

std::string to_toml(const ScanSpec& s) {
  std::ostringstream out;
  const auto axis_text = [&](const char* name, const char* comment, const Axis& a) {
    out << "\n[" << name << "] # " << comment << "\nmin = " << number_text(a.min)
        << "\nmax = " << number_text(a.max) << "\ncount = " << a.count << "\n";
  };
  out << "# slipwalk scan: left ends of `count` equal subdivisions of each [min, max]\n"
      << "rules = \"" << rules_name(s.rules) << "\"\n"
      << "strides = " << s.strides << "\n"
      << "dt = " << number_text(s.dt) << " # [s]\n"
      << "survival_steps = " << s.survival_steps << "\n"
      << "survival_dt = " << number_text(s.survival_dt) << " # [s]\n"
      << "max_stride_time = " << number_text(s.max_stride_time) << " # [s]\n"
      << "locate_events = " << (s.locate_events ? "true" : "false") << "\n"
      << "\n[model]\n"
      << "mass = " << number_text(s.model.mass) << " # [kg]\n"
      << "leg_length = " << number_text(s.model.leg_length) << " # [m]\n"
      << "stiffness = " << number_text(s.model.stiffness) << " # [N/m]\n"
      << "gravity = " << number_text(s.model.gravity) << " # [m/s^2]\n";
  axis_text("energy", "[J]", s.grid.energy);
  axis_text("alpha", "touchdown angle from the horizontal [rad]", s.grid.alpha);
  axis_text("y0", "fractions of [l0 sin(alpha), l0]", s.grid.y0_fraction);
  return out.str();
}

} // namespace slipwalk
