#pragma once
/// \file
/// Experiment files: a scan specification as TOML, read strictly (an unknown key, a wrong type
/// or a malformed file is an error naming its line) and written back canonically, so a file's
/// `configuration` attribute reruns its scan.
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

/// "physical" or "seed" to Rules; throws Error naming the choices otherwise.
Rules parse_rules(const std::string& name);

} // namespace slipwalk
