#include "scan_grid_command.hpp"

#include <array>
#include <string>
#include <vector>

#include <slipwalk/io/config.hpp>
#include <slipwalk/io/scan_journal.hpp>
#include "cli.hpp"

namespace slipwalk {
namespace {

/// For each of kScanParameters: --<flag> VALUE fixes it, --<flag>-min, -max and -count make it
/// an axis (energy, alpha and y0 are axes already; a fixed one is an axis of one value).
class GridOptions {
 public:
  GridOptions(CLI::App& app, Overrides<ScanSpec>& o) {
    for (Parameter parameter : kScanParameters) {
      const ParameterInfo& p = info(parameter);
      const std::string flag(p.flag);
      // y0's axis holds fractions or heights (--y0-absolute), its file dimension an index.
      const std::string what =
          parameter == Parameter::y0 ? std::string("initial height") : help_text(parameter);
      // The axis the -min, -max and -count options set, made one if the parameter was fixed.
      const auto axis = [parameter](ScanSpec& s) -> Axis& {
        if (extra_index(parameter) < 0) return *s.grid.axis(parameter);
        std::optional<Axis>& a = s.grid.extra_axis(parameter);
        if (!a) a = Axis{0.0, 0.0, 1};
        return *a;
      };
      const std::string range = parameter == Parameter::y0
                                    ? " (fractions of [l0 sin(alpha), l0], or heights [m] with --y0-absolute)"
                                    : "";
      Entry entry{parameter, {}, nullptr};
      entry.axis_options = {
          o.add<double>(app, "--" + flag + "-min", what + " axis: first value" + range,
                        [axis](ScanSpec& s) -> double& { return axis(s).min; }),
          o.add<double>(app, "--" + flag + "-max", what + " axis: end of the range (excluded)",
                        [axis](ScanSpec& s) -> double& { return axis(s).max; }),
          o.add<int>(app, "--" + flag + "-count", what + " axis: number of values",
                     [axis](ScanSpec& s) -> int& { return axis(s).count; })};
      // The model's parameters have their fixed options already (add_model_options).
      if (p.kind != ParameterKind::model) {
        entry.fixed = app.add_option("--" + flag, fixed_[static_cast<std::size_t>(parameter)],
                                     what + ": a fixed value");
      }
      entries_.push_back(entry);
    }
    app.add_flag("--y0-absolute", y0_absolute_,
                 "the y0 axis holds heights [m], not fractions of [l0 sin(alpha), l0]");
  }

  /// After o.apply(spec): the fixed values given, each refused beside an axis option of its own.
  void apply(CLI::App& app, ScanSpec& spec) const {
    if (y0_absolute_) spec.grid.y0_absolute = true;
    for (const Entry& entry : entries_) {
      const CLI::Option* fixed =
          entry.fixed ? entry.fixed : app.get_option("--" + std::string(info(entry.parameter).flag));
      if (fixed->count() == 0) continue;
      for (const CLI::Option* a : entry.axis_options) {
        if (a->count() > 0)
          throw Error(fixed->get_name() + " fixes what " + a->get_name() + " makes an axis");
      }
      const double v = fixed_[static_cast<std::size_t>(entry.parameter)];
      if (extra_index(entry.parameter) < 0) {
        *spec.grid.axis(entry.parameter) = {v, v, 1};
      } else {
        spec.grid.extra_axis(entry.parameter).reset();
        if (entry.parameter == Parameter::vy0) spec.grid.vy0 = v;
      }
    }
  }

 private:
  struct Entry {
    Parameter parameter;
    std::array<CLI::Option*, 3> axis_options;
    CLI::Option* fixed; ///< nullptr for the model's: add_model_options has them
  };
  std::vector<Entry> entries_;
  std::array<double, kRegistry.size()> fixed_{};
  bool y0_absolute_ = false;
};

} // namespace

int parse_scan_grid_command(int argc, const char* const* argv, ScanGridCommand& c) {
  CLI::App app{
      "Scan the bipedal spring-mass walker over (energy, touchdown angle, initial height), and any of "
      "the start's vertical speed and the model's parameters: each configuration walks from a VLO for a "
      "number of strides, those that complete them get the seed's survival test. With no arguments, the "
      "seed's 40 x 30 x 25 scan to scan.h5. Results stream to <output>.partial as chunks complete; "
      "--resume continues a scan stopped in any way. Under mpirun, one scan over all processes.",
      "scan_grid"};
  configure_app(app);
  std::string rules;
  app.add_option("-o,--output", c.output, "output HDF5 file")->capture_default_str();
  app.add_flag("--overwrite", c.overwrite, "replace the output file if it exists");
  app.add_option("--config", c.config_path, "experiment file (TOML); command-line options override it");
  CLI::Option* threads_option = app.add_option("--threads", c.threads, "OpenMP threads (default: all cores)");
  CLI::Option* rules_option =
      app.add_option("--rules", rules, "rule set: physical, seed or flight")->default_str("physical");
  app.add_flag("-q,--quiet", c.quiet, "no progress line on stderr");
  const IntegratorOptions integrator_options(app, c.integrator);

  Overrides<ScanSpec> o;
  const GridOptions grid_options(app, o);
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
  app.add_flag("--resume", c.resume,
               "continue the partial scan in <output>.partial (of the same grid, configuration and version); "
               "without one, start it");
  CLI::Option* chunk_option =
      app.add_option("--chunk-size", c.chunk_size,
                     "configurations a chunk: the unit of work handed out, streamed and resumed "
                     "(default: about 1/64 of the grid, 256 to 16384)");
  std::int64_t memory_mib = kInMemoryResultBytes >> 20;
  app.add_option("--memory", memory_mib,
                 "the most results held in memory [MiB]: a scan within it writes its file from memory, "
                 "uncompressed; a larger one streams its results through the journal into a compressed file")
      ->capture_default_str();

  if (const int code = parse_command_line(app, argc, argv); code >= 0) return code;
  return run_reporting("scan_grid", [&] {
    ScanSpec& spec = c.spec;
    spec = c.config_path.empty() ? ScanSpec{} : read_scan_config(c.config_path);
    o.apply(spec);
    grid_options.apply(app, spec);
    if (rules_option->count() > 0) spec.rules = parse_rules(rules);
    if (unlocated) spec.locate_events = false;
    if (const std::string problem = validate(spec); !problem.empty()) throw Error(problem);
    integrator_options.check();
    if (c.integrator.name == "cvode" && !spec.locate_events) {
      throw Error("unlocated events are for RK4 only; CVODE always locates its roots");
    }
    if (threads_option->count() > 0) check_threads(c.threads);
    if (memory_mib < 0 || memory_mib > kMaxMemoryMiB) {
      throw Error("--memory must be between 0 and " + std::to_string(kMaxMemoryMiB) + " MiB, got " +
                  std::to_string(memory_mib));
    }
    c.memory_budget = memory_mib << 20;
    if (chunk_option->count() == 0) c.chunk_size = default_chunk_size(spec.grid.size());
    if (const std::string problem = check_chunk_size(c.chunk_size, spec.grid.size()); !problem.empty()) {
      throw Error(problem);
    }
    return -1;
  });
}

} // namespace slipwalk
