#include "walk_command.hpp"

#include <slipwalk/io/config.hpp>
#include <slipwalk/io/output_file.hpp>
#include "cli.hpp"

namespace slipwalk {

int parse_walk_command(int argc, const char* const* argv, WalkCommand& command) {
  CLI::App app{
      "Walk one configuration of the bipedal spring-mass walker from a VLO of leg 1 for a number of "
      "touchdowns or until it fails; print its VLOs and write its trajectory on request.",
      "walk"};
  configure_app(app);
  WalkSpec& spec = command.spec;
  std::string rules;
  app.add_option("--energy", spec.energy, "total energy E [J]")->required();
  app.add_option("--alpha", spec.touchdown_angle, "leg angle at touchdown from the horizontal [rad]")
      ->required();
  // The start: either a VLO at rest vertically, or any VLO state. Exactly one of --y0 and --y.
  CLI::Option_group* start = app.add_option_group("start", "the start VLO (give --y0, or --y with --vy)");
  CLI::Option* y0 = start->add_option("--y0", spec.start.y, "start height, vy = 0 [m]");
  CLI::Option* y = start->add_option("--y", spec.start.y, "start height [m], with --vy");
  start->require_option(1);
  CLI::Option* vy = app.add_option("--vy", spec.start.vy, "vertical velocity at the start [m/s], with --y");
  y->needs(vy);
  vy->needs(y);
  y0->excludes(y);
  y0->excludes(vy);
  app.add_option("--steps", spec.steps, "touchdowns to walk, 1 to " + std::to_string(kMaxWalkSteps))
      ->capture_default_str();
  app.add_option("--dt", spec.dt, range_help("RK4 step [s]", kMinTimeStep, kMaxTimeStep))
      ->capture_default_str();
  app.add_option(
         "--max-stride-time", spec.max_stride_time,
         range_help("a run with no VLO for this long ends in timeout [s]", kMinStrideTime, kMaxStrideTime))
      ->capture_default_str();
  CLI::Option* rules_option =
      app.add_option("--rules", rules, "rule set: physical, seed or flight")->default_str("physical");
  std::string config_path;
  app.add_option("--config", config_path,
                 "experiment file (TOML): its [model] table and rules; command-line options override them");
  Overrides<WalkSpec> o;
  add_model_options(app, o, [](WalkSpec& s) -> ModelParameters& { return s.model; });
  app.add_option("-o,--output", command.output, "trajectory file (HDF5); none by default");
  app.add_flag("--overwrite", command.overwrite, "replace the output file if it exists");
  app.add_flag("--json", command.json,
               "print JSON on stdout instead of the table: the events and samples, as the file holds them");
  app.add_option(
         "--every", spec.sample_every,
         "with -o or --json: a sample every N RK4 steps (and at every event); the samples may take at most " +
             std::to_string(kMaxTrajectoryBytes >> 20) + " MiB")
      ->capture_default_str();

  if (const int code = parse_command_line(app, argc, argv); code >= 0) return code;
  return run_reporting("walk", [&] {
    if (!config_path.empty()) {
      const ModelConfig config = read_model_config(config_path, "walk", {spec.model, spec.rules});
      spec.model = config.model;
      spec.rules = *config.rules;
    }
    o.apply(spec);
    if (rules_option->count() > 0) spec.rules = parse_rules(rules);
    if (const std::string problem = validate(spec); !problem.empty()) throw Error(problem);
    if (!command.output.empty() || command.json) {
      if (const std::string problem = check_trajectory_memory(spec); !problem.empty()) throw Error(problem);
    }
    if (!command.output.empty()) check_output_path(command.output, command.overwrite, {config_path});
    return -1;
  });
}

} // namespace slipwalk
