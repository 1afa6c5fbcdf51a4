#include "find_fixed_points_command.hpp"

#include <cmath>
#include <optional>
#include <vector>

#include <slipwalk/io/config.hpp>
#include <slipwalk/io/output_file.hpp>
#include "cli.hpp"

namespace slipwalk {
namespace {

VloState parse_guess(const std::string& text, double leg_length) {
  const std::size_t comma = text.find(',');
  VloState z;
  try {
    std::size_t used_y = 0;
    std::size_t used_vy = 0;
    if (comma == std::string::npos) throw std::invalid_argument(text);
    z = {std::stod(text.substr(0, comma), &used_y), std::stod(text.substr(comma + 1), &used_vy)};
    if (used_y != comma || used_vy != text.size() - comma - 1) throw std::invalid_argument(text);
  } catch (const std::logic_error&) {
    throw Error("--guess takes Y,VY (two numbers), got " + quote(text));
  }
  if (!(z.y > 0.0 && z.y <= leg_length) || !std::isfinite(z.vy)) {
    throw Error("--guess " + quote(text) + ": Y must lie in (0, l0] m and VY be finite");
  }
  return z;
}

} // namespace

int parse_find_fixed_points_command(int argc, const char* const* argv, FindFixedPointsCommand& c) {
  CLI::App app{
      "Fixed points of the stride map (periodic gaits) and their stability: from a scan file (the "
      "seed's criterion, then Newton from each candidate), or at one energy and touchdown angle (all "
      "the fixed points there).",
      "find_fixed_points"};
  configure_app(app);
  std::string rules;
  std::vector<std::string> guesses;
  // Finite differences of a CVODE map amplify its tolerance-level noise by 1/h: tighter
  // tolerances than a scan's keep the eigenvalues to 1e-5.
  c.integrator.cvode.relative_tolerance = 1e-13;
  c.integrator.cvode.absolute_tolerance = 1e-15;
  const IntegratorOptions integrator_options(app, c.integrator);
  app.add_option("scan", c.scan_path, "scan file written by scan_grid (scan mode)");
  CLI::Option* energy_option = app.add_option("--energy", c.energy, "energy [J] (point mode)");
  CLI::Option* alpha_option =
      app.add_option("--alpha", c.point.touchdown_angle, "touchdown angle [rad] (point mode)");
  CLI::Option* rules_option =
      app.add_option("--rules", rules, "rule set in point mode: physical, seed or flight");
  app.add_option("--guess", guesses, "a further Newton start Y,VY [m, m/s] (point mode; repeatable)")
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  std::string config_path;
  app.add_option("--config", config_path,
                 "experiment file (TOML) in point mode: its [model] table and rules; command-line options "
                 "override them");
  Overrides<WalkSettings> model_options;
  add_model_options(app, model_options, [](WalkSettings& s) -> ModelParameters& { return s.model; });
  app.add_option("--map-dt", c.map_dt,
                 range_help("RK4 step of the stride map [s]", kMinTimeStep, kMaxTimeStep))
      ->capture_default_str();
  std::optional<std::string> jacobian;
  app.add_option(
      "--jacobian", jacobian,
      "how the stride map's Jacobian is computed: variational (exact, from the stride itself; rk4, the "
      "default) or differences (Richardson-extrapolated central differences, the cross-check; always "
      "with cvode)");
  std::optional<double> difference_step;
  app.add_option("--difference-step", difference_step,
                 "with --jacobian differences: the step of the central differences [m, m/s], at most 1e-3 "
                 "and at least 1e5 times the map's accuracy (1e-5 with cvode, whose map is smooth only to "
                 "its tolerance)")
      ->default_str(std::to_string(c.newton.difference_step));
  app.add_option("--tolerance", c.newton.tolerance, "Newton's tolerance on |P(z) - z|")
      ->capture_default_str();
  CLI::Option* output_option =
      app.add_option("-o,--output", c.output, "output HDF5 file (scan mode: fixed_points.h5 unless given)");
  app.add_flag("--overwrite", c.overwrite, "replace the output file if it exists");
  app.add_flag("--json", c.json, "print JSON on stdout instead of the table");
  CLI::Option* threads_option =
      app.add_option("--threads", c.threads,
                     "OpenMP threads, at most " + std::to_string(kMaxThreads) + " (default: all cores)");

  if (const int code = parse_command_line(app, argc, argv); code >= 0) return code;
  return run_reporting("find_fixed_points", [&] {
    c.point_mode = energy_option->count() > 0 || alpha_option->count() > 0;
    if (c.point_mode == !c.scan_path.empty()) {
      throw Error(c.point_mode ? "give either a scan file or --energy and --alpha, not both"
                               : "give a scan file, or --energy and --alpha");
    }
    if (c.point_mode && (energy_option->count() == 0 || alpha_option->count() == 0)) {
      throw Error("point mode needs both --energy and --alpha");
    }
    if (!c.point_mode && (rules_option->count() > 0 || !guesses.empty() || !config_path.empty())) {
      throw Error(
          "--rules, --guess and --config are for point mode; a scan file brings its own model and rules");
    }
    integrator_options.check();
    choose_jacobian(c.newton, c.integrator, jacobian, difference_step);
    if (threads_option->count() > 0) check_threads(c.threads);
    if (c.point_mode) {
      if (!config_path.empty()) {
        const ModelConfig config =
            read_model_config(config_path, "find_fixed_points", {c.point.model, c.point.rules});
        c.point.model = config.model;
        c.point.rules = *config.rules;
      }
      model_options.apply(c.point);
      if (rules_option->count() > 0) c.point.rules = parse_rules(rules);
      c.point.dt = c.map_dt;
      if (const std::string problem = validate_point_search(c.point, c.energy, c.newton); !problem.empty()) {
        throw Error(problem);
      }
      for (const std::string& g : guesses)
        c.search.guesses.push_back(parse_guess(g, c.point.model.leg_length));
    } else if (const std::string problem = check_parameter(Parameter::map_dt, c.map_dt); !problem.empty()) {
      throw Error(problem);
    }
    if (const std::string problem =
            validate_jacobian(c.integrator, c.map_dt, {c.newton.jacobian, c.newton.difference_step});
        !problem.empty()) {
      throw Error(problem);
    }
    if (!c.point_mode && output_option->count() == 0) c.output = "fixed_points.h5";
    if (!c.output.empty()) check_output_path(c.output, c.overwrite, {c.scan_path, config_path});
    return -1;
  });
}

} // namespace slipwalk
