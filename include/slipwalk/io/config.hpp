#pragma once
/// \file
/// Experiment files: a scan specification as TOML, read strictly (an unknown key, a wrong type
/// or a malformed file is an error naming its line) and written back canonically, so a file's
/// `configuration` attribute reruns its scan.
///
/// Every app reads one schema: a key means the same in each, and the keys of the model's
/// parameters and the rule set, which every app takes, are read by one reader. The `[model]`
/// table holds the registry's model rows by name (mass, leg_length, stiffness, gravity).
#include <optional>
#include <string>
#include <string_view>

#include <slipwalk/scan.hpp>

namespace slipwalk {

/// Applies the settings in the TOML file `path` on top of `spec`; throws Error on any problem.
ScanSpec read_scan_config(const std::string& path, ScanSpec spec = {});

/// As read_scan_config, from text; `source` names it in messages.
ScanSpec parse_scan_config(std::string_view text, const std::string& source, ScanSpec spec = {});

/// The whole of `spec` as TOML that parse_scan_config reads back exactly.
std::string to_toml(const ScanSpec& spec);

/// What an experiment file sets that every app reads: the model (its `[model]` table on top of
/// the defaults given) and the rule set (`rules`), if it names one.
struct ModelConfig {
  ModelParameters model;
  std::optional<Rules> rules;
};

/// The `[model]` table and `rules` of the TOML file `path`, for an app that reads no other key
/// (walk, find_fixed_points' point mode): `app` names it where another key is refused. Throws
/// Error on any problem.
ModelConfig read_model_config(const std::string& path, const std::string& app, ModelConfig config = {});

/// "physical" or "seed" to Rules; throws Error naming the choices otherwise.
Rules parse_rules(const std::string& name);

} // namespace slipwalk
