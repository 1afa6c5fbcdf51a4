// walk: one configuration of the walker in detail: its VLOs on stdout, its trajectory to HDF5.
#include <cstdio>
#include <string>

#include <slipwalk/trajectory.hpp>

#include <slipwalk/io/config.hpp>
#include <slipwalk/io/error.hpp>
#include <slipwalk/io/output_file.hpp>
#include <slipwalk/io/walk_file.hpp>
#include "cli.hpp"

namespace {

using namespace slipwalk;

void print_header(const WalkSpec& spec) {
  std::printf(
      "walk: E = %g J, alpha = %.10g rad, start y = %.10g m, vy = %g m/s; rules %s, RK4 dt %g s, up to %d "
      "steps\n",
      spec.energy, spec.touchdown_angle, spec.start.y, spec.start.vy,
      std::string(rules_name(spec.rules)).c_str(), spec.dt, spec.steps);
  std::printf("%7s %11s %12s %13s %12s %16s %13s\n", "stride", "t [s]", "y [m]", "vy [m/s]", "vx [m/s]",
              "step length [m]", "energy error");
}

void print_vlos(const WalkResult& r) {
  for (const TrajectoryEvent& e : r.events) {
    if (e.event.kind != EventKind::vlo) continue;
    const State<>& s = e.event.state;
    std::printf("%7d %11.6f %12.9f %+13.9f %12.9f %16.9f %+13.2e\n", e.event.count, e.event.t, s.y, s.vy,
                s.vx, e.event.step_length, e.energy_error);
  }
  std::printf("end: %s at t = %.6f s after %d steps and %d strides; largest energy error %.2e\n",
              std::string(status_name(r.status)).c_str(), r.end_time, r.steps, r.strides, r.max_energy_error);
}

} // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Walk one configuration of the bipedal spring-mass walker from a VLO of leg 1 for a number of "
      "touchdowns or until it fails; print its VLOs and write its trajectory on request.",
      "walk"};
  configure_app(app);
  WalkSpec spec;
  std::string output;
  std::string rules;
  bool overwrite = false;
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
  app.add_option("--steps", spec.steps, "touchdowns to walk")->capture_default_str();
  app.add_option("--dt", spec.dt, "RK4 step [s]")->capture_default_str();
  app.add_option("--max-stride-time", spec.max_stride_time,
                 "a run with no VLO for this long ends in timeout [s]")
      ->capture_default_str();
  CLI::Option* rules_option =
      app.add_option("--rules", rules, "rule set: physical or seed")->default_str("physical");
  Overrides<WalkSpec> o;
  add_model_options(app, o, [](WalkSpec& s) -> ModelParameters& { return s.model; });
  app.add_option("-o,--output", output, "trajectory file (HDF5); none by default");
  app.add_flag("--overwrite", overwrite, "replace the output file if it exists");
  app.add_option("--every", spec.sample_every, "with -o: a sample every N RK4 steps (and at every event)")
      ->capture_default_str();

  if (const int code = parse_command_line(app, argc, argv); code >= 0) return code;
  try {
    o.apply(spec);
    if (rules_option->count() > 0) spec.rules = parse_rules(rules);
    if (const std::string problem = validate(spec); !problem.empty()) throw Error(problem);
    if (!output.empty()) check_output_path(output, overwrite);

    const WalkResult result = run_walk(spec, !output.empty());
    print_header(spec);
    print_vlos(result);
    if (!output.empty()) {
      // Only now: until here an interrupt may kill the process, as nothing is on disk yet.
      install_interrupt_handler();
      PendingOutput pending(output, overwrite);
      write_walk_file(pending.temporary(), spec, result, make_provenance("walk", argc, argv));
      if (interrupted()) {
        std::fprintf(stderr, "walk: interrupted; no output written\n");
        return 130;
      }
      pending.commit();
      std::printf("wrote %s: %zu samples, %zu events\n", output.c_str(), result.samples.size(),
                  result.events.size());
    }
  } catch (const Error& e) {
    std::fprintf(stderr, "walk: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
