#include "gait_atlas_command.hpp"

#include <utility>
#include <vector>

#include <slipwalk/io/config.hpp>
#include <slipwalk/io/output_file.hpp>
#include "cli.hpp"

namespace slipwalk {
namespace {

/// "A,B" as two parts.
std::pair<std::string, std::string> split_pair(const std::string& text, char separator,
                                               const std::string& what) {
  const std::size_t at = text.find(separator);
  if (at == std::string::npos || text.find(separator, at + 1) != std::string::npos) {
    throw Error(what + ", got '" + text + "'");
  }
  return {text.substr(0, at), text.substr(at + 1)};
}

double parse_number(const std::string& text, const std::string& what) {
  try {
    std::size_t used = 0;
    const double v = std::stod(text, &used);
    if (used == text.size()) return v;
  } catch (const std::logic_error&) {
  }
  throw Error(what + ": '" + text + "' is not a number");
}

/// --range NAME=MIN,MAX on the spec.
void apply_range(AtlasSpec& spec, const std::string& text) {
  const auto [name, bounds] = split_pair(text, '=', "--range takes NAME=MIN,MAX");
  const auto [low, high] = split_pair(bounds, ',', "--range takes NAME=MIN,MAX");
  ParameterRange& r = spec.ranges[index_of(parse_parameter_name(name))];
  r = {parse_number(low, "--range " + name), parse_number(high, "--range " + name)};
}

} // namespace

int parse_gait_atlas_command(int argc, const char* const* argv, GaitAtlasCommand& c) {
  CLI::App app{
      "Families of periodic gaits by pseudo-arclength continuation in one parameter, with their folds, "
      "flips, "
      "Neimark-Sacker and branch points located; or (--region) the curves in a parameter plane that bound "
      "the "
      "regions of stable walking, written to atlas.h5.",
      "gait_atlas"};
  configure_app(app);
  std::string config_path;
  std::string vary;
  std::string region;
  std::string rules;
  std::string jacobian;
  std::vector<std::string> ranges;
  app.add_option("--config", config_path, "experiment file (TOML); command-line options override it");
  Overrides<AtlasSpec> o(default_atlas_spec());
  o.add<double>(app, "--energy", "energy [J]: of the start (families) or fixed (a region without energy)",
                [](AtlasSpec& s) -> double& { return s.energy; });
  o.add<double>(app, "--alpha", "touchdown angle [rad]: of the start, or fixed",
                [](AtlasSpec& s) -> double& { return s.settings.touchdown_angle; });
  add_model_options(app, o, [](AtlasSpec& s) -> ModelParameters& { return s.settings.model; });
  o.add<double>(app, "--map-dt", "RK4 step of the stride map [s]",
                [](AtlasSpec& s) -> double& { return s.settings.dt; });
  o.add<double>(app, "--difference-step",
                "step of the differences Jacobian [m, m/s] (--jacobian differences)",
                [](AtlasSpec& s) -> double& { return s.derivatives.difference_step; });
  o.add<int>(app, "--lines", "region: values of the second parameter where families are followed",
             [](AtlasSpec& s) -> int& { return s.lines; });
  o.add<int>(app, "--seed-points",
             "region: values of the first parameter on each line where gaits are sought",
             [](AtlasSpec& s) -> int& { return s.seed_points; });
  app.add_option("--vary", vary, "families: the parameter to follow them in (alpha, energy, stiffness, ...)")
      ->default_str("alpha");
  app.add_option("--region", region, "the parameter plane P1,P2 of the curves (families followed in P1)");
  app.add_option("--range", ranges, "range of a parameter, NAME=MIN,MAX (repeatable)")
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  app.add_option("--start", c.start_text,
                 "families: Newton from Y,VY [m, m/s] only, instead of the point search");
  app.add_option("--rules", rules, "rule set: physical or seed")->default_str("physical");
  app.add_option("--jacobian", jacobian, "how the stride map is differentiated: variational or differences")
      ->default_str("differences");
  app.add_option("-o,--output", c.output, "output HDF5 file (region: atlas.h5 unless given)");
  app.add_flag("--overwrite", c.overwrite, "replace the output file if it exists");
  app.add_flag("--json", c.json, "print JSON on stdout instead of the summary");
  CLI::Option* threads_option = app.add_option("--threads", c.threads, "OpenMP threads (default: all cores)");
  app.add_flag("-q,--quiet", c.quiet, "no progress line on stderr");

  if (const int code = parse_command_line(app, argc, argv); code >= 0) return code;
  return run_reporting("gait_atlas", [&] {
    AtlasSpec& spec = c.spec;
    spec = config_path.empty() ? default_atlas_spec() : read_atlas_config(config_path);
    o.apply(spec);
    if (!rules.empty()) spec.settings.rules = parse_rules(rules);
    if (!jacobian.empty()) spec.derivatives.method = parse_jacobian(jacobian);
    if (!vary.empty()) spec.vary = parse_parameter_name(vary);
    if (!region.empty()) {
      const auto [first, second] = split_pair(region, ',', "--region takes two parameter names P1,P2");
      spec.region = {parse_parameter_name(first), parse_parameter_name(second)};
      spec.mode = "region";
    }
    for (const std::string& r : ranges) apply_range(spec, r);
    if (!c.start_text.empty()) {
      if (spec.mode == "region") throw Error("--start is for families, not a region");
      const auto [y, vy] = split_pair(c.start_text, ',', "--start takes Y,VY (two numbers)");
      c.start = VloState{parse_number(y, "--start"), parse_number(vy, "--start")};
    }
    if (const std::string problem = validate(spec); !problem.empty()) throw Error(problem);
    if (threads_option->count() > 0) check_threads(c.threads);
    if (spec.mode == "region" && c.output.empty()) c.output = "atlas.h5";
    if (!c.output.empty()) check_output_path(c.output, c.overwrite, {config_path});
    return -1;
  });
}

} // namespace slipwalk
