#include <slipwalk/io/config.hpp>

#include <toml++/toml.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <functional>
#include <map>
#include <optional>
#include <sstream>

#include <slipwalk/io/error.hpp>

#include "toml_text.hpp"

namespace slipwalk {

std::string where(const std::string& source, const toml::source_region& region) {
  return source + ":" + std::to_string(region.begin.line);
}

namespace {

/// The largest experiment text read, from a file or a file's `configuration` attribute [bytes]:
/// ours are about 1 KB.
constexpr std::size_t kMaxConfigBytes = 1u << 20;

/// The most levels one statement may open: tables of a header, parts of a dotted key, arrays
/// and inline tables. toml++ recurses once a level (50000 levels overflow the stack); ours use
/// two.
constexpr int kMaxNesting = 32;

/// Throws Error if `text` is too long or a statement in it nests deeper than kMaxNesting,
/// before toml++ sees it. A light scan of TOML's lexical structure: strings and comments are
/// skipped, a dot counts in a key (a header, before `=`, or in an inline table), a bracket or
/// brace everywhere.
void check_shape(std::string_view text, const std::string& source) {
  if (text.size() > kMaxConfigBytes) {
    throw Error(source + ": too long (" + std::to_string(text.size()) + " bytes; an experiment is at most " +
                std::to_string(kMaxConfigBytes) + ")");
  }
  enum class In { code, comment, basic, literal, multiline_basic, multiline_literal } in = In::code;
  int line = 1;
  int nesting = 0;     // levels opened by the current statement
  bool key = true;     // in a key: at a statement's start, in a header, after `{` or `,` in a table
  bool header = false; // inside [table] or [[array of tables]]
  bool fresh = true;   // nothing but blanks yet in the statement
  std::string open;    // the brackets and braces open in the statement's value
  const auto at = [&](std::size_t i, std::string_view s) { return text.substr(i, s.size()) == s; };
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
      if (in == In::comment || in == In::basic || in == In::literal) in = In::code;
      if (in == In::code && open.empty()) {
        nesting = 0;
        key = fresh = true;
        header = false;
      }
      continue;
    }
    switch (in) {
    case In::comment: continue;
    case In::basic:
    case In::multiline_basic:
      if (c == '\\') {
        if (++i < text.size() && text[i] == '\n') ++line; // an escaped character, or a line's end
      } else if (in == In::basic ? c == '"' : at(i, "\"\"\"")) {
        if (in == In::multiline_basic) i += 2;
        in = In::code;
      }
      continue;
    case In::literal:
    case In::multiline_literal:
      if (in == In::literal ? c == '\'' : at(i, "\'\'\'")) {
        if (in == In::multiline_literal) i += 2;
        in = In::code;
      }
      continue;
    case In::code: break;
    }
    const bool starts = fresh && c != ' ' && c != '\t' && c != '\r';
    if (starts) fresh = false;
    switch (c) {
    case '#': in = In::comment; break;
    case '"':
      in = at(i, "\"\"\"") ? In::multiline_basic : In::basic;
      if (in == In::multiline_basic) i += 2;
      break;
    case '\'':
      in = at(i, "\'\'\'") ? In::multiline_literal : In::literal;
      if (in == In::multiline_literal) i += 2;
      break;
    case '[':
      ++nesting;
      if (starts || header) {
        header = true;
      } else {
        open += '[';
        key = false;
      }
      break;
    case '{':
      ++nesting;
      open += '{';
      key = true;
      break;
    case ']':
    case '}':
      if (header && open.empty()) {
        key = false;
      } else if (!open.empty()) {
        open.pop_back();
      }
      break;
    case '=': key = false; break;
    case ',':
      if (!open.empty() && open.back() == '{') key = true;
      break;
    case '.':
      if (key) ++nesting;
      break;
    default: break;
    }
    if (nesting > kMaxNesting) {
      throw Error(source + ":" + std::to_string(line) + ": nested too deeply (more than " +
                  std::to_string(kMaxNesting) + " levels of tables, dotted keys or arrays in one statement)");
    }
  }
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

// Applies each key of `table` with its setter; a key without one is an error, "<refusal> <key>".
void apply(const toml::table& table, const std::map<std::string, Setter>& setters, const std::string& prefix,
           const std::string& source, const std::string& refusal = "unknown key") {
  for (auto&& [key, node] : table) {
    const std::string name = prefix + std::string(key.str());
    const auto it = setters.find(std::string(key.str()));
    if (it == setters.end())
      throw Error(where(source, key.source()) + ": " + refusal + " " + excerpt(name, 60));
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

/// An axis that every grid has (energy, alpha, y0): a table `[name]` of min, max and count, or
/// a number, its only value.
Setter seed_axis(Axis& a, const std::string& source) {
  const Setter as_axis = axis(a, source);
  return [&a, as_axis, source](const toml::node& n, const std::string& key) {
    if (n.is_table()) return as_axis(n, key);
    const double v = as_number(n, key, source);
    a = {v, v, 1};
  };
}

/// An extra axis (Grid::extra_axis): a table `[name]` makes the parameter an axis.
Setter extra_axis(std::optional<Axis>& a, const std::string& source) {
  return [&a, source](const toml::node& n, const std::string& key) {
    if (!a) a = Axis{0.0, 0.0, 1};
    axis(*a, source)(n, key);
  };
}

/// The `[model]` table: a number for each of the registry's model rows, by name.
Setter model_table(ModelParameters& model, const std::string& source) {
  std::map<std::string, Setter> setters;
  for (Parameter p : kModelParameters)
    setters[std::string(parameter_name(p))] = number(model_field(model, p), source);
  return table(std::move(setters), source);
}

/// `rules = "physical"`, `"seed"` or `"flight"`.
Setter rules_key(Rules& rules, const std::string& source) {
  return [&rules, source](const toml::node& n, const std::string& key) {
    const auto v = n.as_string();
    if (!v) throw Error(where(source, n.source()) + ": " + key + " must be a string");
    try {
      rules = parse_rules(v->get());
    } catch (const Error& e) {
      throw Error(where(source, n.source()) + ": " + e.what());
    }
  };
}

} // namespace

std::string number_text(double v) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.17g", v);
  std::string text = buffer;
  // TOML has no bare nan/inf spelled by printf's way; such values never pass validate() anyway.
  if (text.find_first_of(".en") == std::string::npos) text += ".0";
  return text;
}

toml::table parse_toml(std::string_view text, const std::string& source) {
  check_shape(text, source);
  try {
    return toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    throw Error(where(source, e.source()) + ": malformed TOML: " + std::string(e.description()));
  }
}

Rules parse_rules(const std::string& name) {
  if (const std::optional<Rules> r = kRulesNames.parse(name)) return *r;
  throw Error("unknown rule set " + quote(name) + " (choose physical, seed or flight)");
}

ScanSpec parse_scan_config(std::string_view text, const std::string& source, ScanSpec spec) {
  const toml::table document = parse_toml(text, source);
  const std::map<std::string, Setter> setters{
      {"rules", rules_key(spec.rules, source)},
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
      {"model", model_table(spec.model, source)},
      {"y0_absolute",
       [&](const toml::node& n, const std::string& key) {
         const auto v = n.as_boolean();
         if (!v) throw Error(where(source, n.source()) + ": " + key + " must be true or false");
         spec.grid.y0_absolute = v->get();
       }},
  };
  std::map<std::string, Setter> all = setters;
  for (Parameter p : kScanParameters) {
    Grid& g = spec.grid;
    const std::string name(parameter_name(p));
    switch (p) {
    case Parameter::energy:
    case Parameter::alpha:
    case Parameter::y0: all[name] = seed_axis(*g.axis(p), source); break;
    case Parameter::vy0:
      // vy0 = v fixes it, a table makes it an axis.
      all[name] = [&g, source, axis = extra_axis(g.extra_axis(p), source)](const toml::node& n,
                                                                           const std::string& key) {
        if (n.is_table()) return axis(n, key);
        g.vy0 = as_number(n, key, source);
        g.extra_axis(Parameter::vy0).reset();
      };
      break;
    default: all[name] = extra_axis(g.extra_axis(p), source); break; // fixed: [model]
    }
  }
  apply(document, all, "", source);
  return spec;
}

std::string read_config_text(const std::string& path) {
  // Non-blocking, so that a FIFO does not hang the open; then only a regular file of a bounded
  // size is read (not a directory, nor /dev/zero).
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) throw Error("config file " + path + " cannot be read: " + std::strerror(errno));
  std::string text;
  try {
    struct stat info {};
    if (::fstat(fd, &info) != 0)
      throw Error("config file " + path + " cannot be read: " + std::strerror(errno));
    if (S_ISDIR(info.st_mode)) throw Error("config file " + path + " is a directory");
    if (!S_ISREG(info.st_mode)) throw Error("config file " + path + " is not a regular file");
    char buffer[1 << 16];
    for (;;) {
      const ssize_t n = ::read(fd, buffer, sizeof buffer);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) throw Error("config file " + path + " cannot be read: " + std::strerror(errno));
      if (n == 0) break;
      text.append(buffer, static_cast<std::size_t>(n));
      if (text.size() > kMaxConfigBytes) break; // check_shape refuses it
    }
  } catch (...) {
    ::close(fd);
    throw;
  }
  ::close(fd);
  return text;
}

ScanSpec read_scan_config(const std::string& path, ScanSpec spec) {
  return parse_scan_config(read_config_text(path), path, spec);
}

ModelConfig read_model_config(const std::string& path, const std::string& app, ModelConfig config) {
  Rules rules = config.rules.value_or(Rules{});
  const Setter read_rules = rules_key(rules, path);
  const std::map<std::string, Setter> setters{
      {"model", model_table(config.model, path)},
      {"rules",
       [&](const toml::node& n, const std::string& key) {
         read_rules(n, key);
         config.rules = rules;
       }},
  };
  apply(parse_toml(read_config_text(path), path), setters, "", path,
        app + " reads only the model and rules of an experiment file, not");
  return config;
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
      << "locate_events = " << (s.locate_events ? "true" : "false") << "\n";
  // Top-level keys before the first table; the seed's scan has neither, and its text stays.
  if (s.grid.y0_absolute) out << "y0_absolute = true\n";
  if (s.grid.vy0 != 0.0 && !s.grid.extra_axis(Parameter::vy0))
    out << "vy0 = " << number_text(s.grid.vy0) << " # [m/s]\n";
  // A model parameter that is also an axis below takes the axis' values; [model] keeps its default.
  out << "\n[model]\n"
      << "mass = " << number_text(s.model.mass) << " # [kg]\n"
      << "leg_length = " << number_text(s.model.leg_length) << " # [m]\n"
      << "stiffness = " << number_text(s.model.stiffness) << " # [N/m]\n"
      << "gravity = " << number_text(s.model.gravity) << " # [m/s^2]\n";
  axis_text("energy", "[J]", s.grid.energy);
  axis_text("alpha", "touchdown angle from the horizontal [rad]", s.grid.alpha);
  axis_text("y0", s.grid.y0_absolute ? "heights [m]" : "fractions of [l0 sin(alpha), l0]",
            s.grid.y0_fraction);
  for (Parameter p : kScanParameters) {
    if (extra_index(p) < 0 || !s.grid.extra_axis(p)) continue;
    const std::string comment = "an axis [" + std::string(parameter_units(p)) + "]";
    axis_text(std::string(parameter_name(p)).c_str(), comment.c_str(), *s.grid.extra_axis(p));
  }
  return out.str();
}

} // namespace slipwalk
