// scan_grid: the seed's scan of (energy, touchdown angle, initial height), or any other, to HDF5.
#include <chrono>
#include <cstdio>
#include <string>

#include <slipwalk/scan.hpp>

#include <slipwalk/io/config.hpp>
#include <slipwalk/io/error.hpp>
#include <slipwalk/io/integrators.hpp>
#include <slipwalk/io/output_file.hpp>
#include <slipwalk/io/progress.hpp>
#include <slipwalk/io/scan_file.hpp>
#include "cli.hpp"

namespace {

using namespace slipwalk;

void add_axis_options(CLI::App& app, Overrides<ScanSpec>& o, const std::string& name, const std::string& what,
                      Axis& (*axis)(ScanSpec&)) {
  o.add<double>(app, "--" + name + "-min", what + ": first value",
                [axis](ScanSpec& s) -> double& { return axis(s).min; });
  o.add<double>(app, "--" + name + "-max", what + ": end of the range (excluded)",
                [axis](ScanSpec& s) -> double& { return axis(s).max; });
  o.add<int>(app, "--" + name + "-count", what + ": number of values",
             [axis](ScanSpec& s) -> int& { return axis(s).count; });
}

void print_summary(const ScanRun& run, const ScanSummary& s, const std::string& output) {
  const ScanSpec& spec = run.spec;
  const bool cvode = run.integrator.name == "cvode";
  char survival_dt[48] = ""; // CVODE's survival test has the stride run's tolerances
  if (!cvode) std::snprintf(survival_dt, sizeof survival_dt, " dt %g s,", spec.survival_dt);
  std::printf(
      "scan_grid: %lld configurations, rules %s, %s, %d strides; survival test%s up to %d touchdowns; %d "
      "threads\n",
      static_cast<long long>(s.configurations), std::string(rules_name(spec.rules)).c_str(),
      describe(run.integrator, spec.dt).c_str(), spec.strides, survival_dt, spec.survival_steps, run.threads);
  if (!spec.locate_events)
    std::printf("  events taken at the end of the first step past each guard (unlocated)\n");
  std::printf("  completed %d strides: %lld of %lld\n", spec.strides, static_cast<long long>(s.completed),
              static_cast<long long>(s.configurations));
  std::printf("  status:\n");
  for (std::size_t i = 1; i < kFileStatuses.size(); ++i) {
    std::printf("    %-22s %8lld\n", std::string(status_name(kFileStatuses[i])).c_str(),
                static_cast<long long>(s.per_status[i]));
  }
  if (spec.survival_steps > 0) {
    std::printf("  survival test, configurations by touchdowns survived:\n   ");
    for (std::size_t n = 0; n < s.survival.size(); ++n) {
      std::printf(" %zu:%lld", n, static_cast<long long>(s.survival[n]));
    }
    std::printf("\n");
  }
  std::printf("  largest relative energy error: %.3g over completed runs, %.3g over all\n",
              s.max_energy_error_completed, s.max_energy_error);
  std::printf("  %s steps: %lld\n", cvode ? "CVODE" : "RK4", static_cast<long long>(s.integration_steps));
  std::printf("  wall time: %.3f s, %.0f configurations/s\n", run.wall_seconds,
              run.wall_seconds > 0 ? s.configurations / run.wall_seconds : 0.0);
  std::printf("  wrote %s\n", output.c_str());
}

} // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Scan the bipedal spring-mass walker over (energy, touchdown angle, initial height): each "
      "configuration walks from a VLO for a number of strides, those that complete them get the "
      "seed's survival test. With no arguments, the seed's 40 x 30 x 25 scan to scan.h5.",
      "scan_grid"};
  configure_app(app);
  std::string output = "scan.h5";
  std::string config_path;
  std::string rules;
  bool overwrite = false;
  bool quiet = false;
  int threads = 0;
  app.add_option("-o,--output", output, "output HDF5 file")->capture_default_str();
  app.add_flag("--overwrite", overwrite, "replace the output file if it exists");
  app.add_option("--config", config_path, "experiment file (TOML); command-line options override it");
  CLI::Option* threads_option = app.add_option("--threads", threads, "OpenMP threads (default: all cores)");
  CLI::Option* rules_option =
      app.add_option("--rules", rules, "rule set: physical or seed")->default_str("physical");
  app.add_flag("-q,--quiet", quiet, "no progress line on stderr");
  Integrator integrator;
  const IntegratorOptions integrator_options(app, integrator);

  Overrides<ScanSpec> o;
  add_axis_options(app, o, "energy", "energy axis [J]", [](ScanSpec& s) -> Axis& { return s.grid.energy; });
  add_axis_options(app, o, "alpha", "touchdown angle axis [rad]",
                   [](ScanSpec& s) -> Axis& { return s.grid.alpha; });
  add_axis_options(app, o, "y0", "initial height axis [fraction of l0 sin(alpha) .. l0]",
                   [](ScanSpec& s) -> Axis& { return s.grid.y0_fraction; });
  add_model_options(app, o, [](ScanSpec& s) -> ModelParameters& { return s.model; });
  o.add<int>(app, "--strides", "VLOs each configuration must reach",
             [](ScanSpec& s) -> int& { return s.strides; });
  o.add<double>(app, "--dt", "RK4 step of the stride runs [s]", [](ScanSpec& s) -> double& { return s.dt; });
  o.add<int>(app, "--survival-steps", "touchdowns the survival test counts up to (0: no test)",
             [](ScanSpec& s) -> int& { return s.survival_steps; });
  o.add<double>(app, "--survival-dt", "RK4 step of the survival test [s]",
                [](ScanSpec& s) -> double& { return s.survival_dt; });
  o.add<double>(app, "--max-stride-time", "a run with no VLO for this long ends in timeout [s]",
                [](ScanSpec& s) -> double& { return s.max_stride_time; });
  bool unlocated = false;
  app.add_flag("--unlocated-events", unlocated,
               "take events at the end of the first step past their guard, as the seed did (RK4 only)");

  if (const int code = parse_command_line(app, argc, argv); code >= 0) return code;
  try {
    ScanSpec spec = config_path.empty() ? ScanSpec{} : read_scan_config(config_path);
    o.apply(spec);
    if (rules_option->count() > 0) spec.rules = parse_rules(rules);
    if (unlocated) spec.locate_events = false;
    if (const std::string problem = validate(spec); !problem.empty()) throw Error(problem);
    integrator_options.check();
    if (integrator.name == "cvode" && !spec.locate_events) {
      throw Error("unlocated events are for RK4 only; CVODE always locates its roots");
    }
    if (threads_option->count() > 0) check_threads(threads);
    check_output_path(output, overwrite, {config_path});
    install_interrupt_handler();

    ScanRun run{
        spec, integrator, 0, spec.grid.size(), 0.0, threads > 0 ? threads : detail::omp_max_threads()};
    ScanResults results(spec);
    Progress progress("scan_grid", run.end - run.begin, !quiet);
    const auto start = std::chrono::steady_clock::now();
    const bool complete = run_scan(integrator, spec, run.begin, run.end, results,
                                   {run.threads, [&](std::int64_t done) { return progress(done); }});
    progress.finish();
    run.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (!complete || interrupted()) {
      std::fprintf(stderr, "scan_grid: interrupted; no output written\n");
      return 130;
    }
    PendingOutput pending(output, overwrite);
    write_scan_file(pending.temporary(), run, results, make_provenance("scan_grid", argc, argv));
    if (interrupted()) {
      std::fprintf(stderr, "scan_grid: interrupted; no output written\n");
      return 130;
    }
    pending.commit();
    print_summary(run, summarize(spec, results), output);
  } catch (const Error& e) {
    std::fprintf(stderr, "scan_grid: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
