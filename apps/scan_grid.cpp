// scan_grid: the seed's scan of (energy, touchdown angle, initial height), or any other, to HDF5;
// under mpirun over many processes, streamed through a resumable journal.
#include <chrono>
#include <cstdio>
#include <optional>
#include <string>
#include <thread>

#include <unistd.h>

#include <slipwalk/scan.hpp>

#include <slipwalk/io/config.hpp>
#include <slipwalk/io/error.hpp>
#include <slipwalk/io/integrators.hpp>
#include <slipwalk/io/output_file.hpp>
#include <slipwalk/io/progress.hpp>
#include <slipwalk/io/scan_file.hpp>
#include <slipwalk/io/scan_journal.hpp>
#include "cli.hpp"
#include "scan_team.hpp"

namespace {

using namespace slipwalk;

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

void print_summary(const ScanRun& run, const ScanSummary& s, const std::string& output) {
  const ScanSpec& spec = run.spec;
  const bool cvode = run.integrator.name == "cvode";
  char survival_dt[48] = ""; // CVODE's survival test has the stride run's tolerances
  if (!cvode) std::snprintf(survival_dt, sizeof survival_dt, " dt %g s,", spec.survival_dt);
  std::printf(
      "scan_grid: %lld configurations, rules %s, %s, %d strides; survival test%s up to %d touchdowns; %d "
      "threads%s\n",
      static_cast<long long>(s.configurations), std::string(rules_name(spec.rules)).c_str(),
      describe(run.integrator, spec.dt).c_str(), spec.strides, survival_dt, spec.survival_steps, run.threads,
      run.processes > 1 ? (" in each of " + std::to_string(run.processes) + " processes").c_str() : "");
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

/// The whole scan on rank 0 (which also hands the other ranks their chunks): returns the exit
/// code. The journal holds every chunk completed, by whichever process.
int lead_scan(ScanTeam& team, ScanRun& run, ScanJournal& journal, const std::string& output, bool overwrite,
              bool quiet, const Provenance& provenance) {
  const ScanSpec& spec = run.spec;
  const Chunking chunks = journal.chunking();
  Progress progress("scan_grid", chunks.size, !quiet);
  std::int64_t cursor = 0;
  const auto next = [&]() -> std::int64_t {
    while (cursor < chunks.count() && journal.done(cursor)) ++cursor;
    return cursor < chunks.count() ? cursor++ : -1;
  };
  std::int64_t outstanding = 0; // handed to workers, not yet back
  const auto hand_out = [&]() -> std::int64_t {
    const std::int64_t c = next();
    if (c >= 0) ++outstanding;
    return c;
  };
  const auto received = [&](std::int64_t c, const char* bytes, std::size_t size) {
    if (c < 0 || c >= chunks.count() || journal.done(c))
      throw Error("internal: a worker sent an unknown chunk");
    ScanResults r(spec, chunks.begin(c), chunks.end(c) - chunks.begin(c));
    if (!set_from_result_bytes(r, bytes, size)) throw Error("internal: a worker's results are damaged");
    journal.append(c, r);
    --outstanding;
  };
  const auto start = std::chrono::steady_clock::now();
  bool complete = true;
  std::int64_t done_here = 0; // of the chunk this process computes
  // Called inside run_scan's OpenMP region, which no exception may leave: a failure (of the
  // journal's write, say) cancels the chunk and is thrown after it.
  std::optional<Error> failure;
  const auto poll = [&](std::int64_t done) {
    done_here = done;
    try {
      team.serve(hand_out, received);
    } catch (const Error& e) {
      failure = e;
      return false;
    }
    return progress(journal.configurations_done() + done_here);
  };
  for (std::int64_t c = next(); c >= 0 && complete; c = next()) {
    ScanResults r(spec, chunks.begin(c), chunks.end(c) - chunks.begin(c));
    complete = run_scan(run.integrator, spec, chunks.begin(c), chunks.end(c), r, {run.threads, poll});
    done_here = 0;
    if (failure) throw *failure;
    if (complete) journal.append(c, r);
  }
  // The workers' last chunks.
  while (complete && (team.serve(hand_out, received) > 0 || outstanding > 0)) {
    complete = progress(journal.configurations_done());
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  progress.finish();
  run.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  journal.sync();
  const std::string partial = output + ".partial";
  if (!complete || interrupted()) {
    std::fprintf(stderr, "scan_grid: interrupted; %lld of %lld chunks are in %s: continue with --resume\n",
                 static_cast<long long>(journal.chunks_done()), static_cast<long long>(chunks.count()),
                 partial.c_str());
    if (team.size() > 1) team.abort(130);
    return 130;
  }
  // Every chunk is in: the file, assembled from the journal in index order.
  ScanSummary summary = summarize(spec, ScanResults(spec, 0, 0));
  {
    PendingOutput pending(output, overwrite);
    {
      ScanFileWriter file(pending.temporary(), run, provenance);
      for (std::int64_t c = 0; c < chunks.count(); ++c) {
        if (interrupted()) throw Interrupted();
        ScanResults r(spec, chunks.begin(c), chunks.end(c) - chunks.begin(c));
        journal.read(c, r);
        file.write(r);
        add_to_summary(summary, r);
      }
      file.close();
    }
    if (interrupted()) throw Interrupted();
    pending.commit();
  }
  std::remove(partial.c_str());
  print_summary(run, summary, output);
  return 0;
}

/// A worker's part: chunks from rank 0 until there are none. Returns the exit code.
int work(const ScanTeam& team, const ScanRun& run, const Chunking& chunks) {
  for (std::int64_t c = team.request(); c >= 0; c = team.request()) {
    ScanResults r(run.spec, chunks.begin(c), chunks.end(c) - chunks.begin(c));
    if (!run_scan(run.integrator, run.spec, chunks.begin(c), chunks.end(c), r,
                  {run.threads, [](std::int64_t) { return !interrupted(); }})) {
      // Rank 0 was interrupted too (mpirun signals every process) and ends the job; should it
      // not, this process does, after a while.
      std::this_thread::sleep_for(std::chrono::seconds(30));
      team.abort(130);
    }
    std::string bytes;
    append_result_bytes(r, bytes);
    team.send(c, bytes);
  }
  return 0;
}

} // namespace

int main(int argc, char** argv) {
  std::optional<ScanTeam> team;
  try {
    team.emplace(&argc, &argv);
  } catch (const Error& e) {
    print_error("scan_grid", e.what());
    return 1;
  }
  const bool lead = team->rank() == 0;
  {
    std::string arguments;
    for (int i = 1; i < argc; ++i) arguments += std::string(argv[i]) + '\0';
    if (!team->agree(fnv1a(arguments.data(), arguments.size()))) {
      if (lead) print_error("scan_grid", "the MPI processes were given different arguments");
      return 1;
    }
  }
  // The other ranks' messages would repeat rank 0's.
  if (!lead) {
    std::freopen("/dev/null", "w", stdout);
    std::freopen("/dev/null", "w", stderr);
  }
  CLI::App app{
      "Scan the bipedal spring-mass walker over (energy, touchdown angle, initial height), and any of "
      "the start's vertical speed and the model's parameters: each configuration walks from a VLO for a "
      "number of strides, those that complete them get the seed's survival test. With no arguments, the "
      "seed's 40 x 30 x 25 scan to scan.h5. Results stream to <output>.partial as chunks complete; "
      "--resume continues a scan stopped in any way. Under mpirun, one scan over all processes.",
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
  bool resume = false;
  app.add_flag("--resume", resume,
               "continue the partial scan in <output>.partial (of the same grid, configuration and version); "
               "without one, start it");
  std::int64_t chunk_size = 0;
  CLI::Option* chunk_option =
      app.add_option("--chunk-size", chunk_size,
                     "configurations a chunk: the unit of work handed out, streamed and resumed "
                     "(default: about 1/64 of the grid, 256 to 16384)");

  if (const int code = parse_command_line(app, argc, argv); code >= 0) return code;
  // Until every process knows the setup is sound, an error ends each process alone; after it,
  // an error on one ends the whole team.
  bool setup = true;
  try {
    ScanSpec spec = config_path.empty() ? ScanSpec{} : read_scan_config(config_path);
    o.apply(spec);
    grid_options.apply(app, spec);
    if (rules_option->count() > 0) spec.rules = parse_rules(rules);
    if (unlocated) spec.locate_events = false;
    if (const std::string problem = validate(spec); !problem.empty()) throw Error(problem);
    integrator_options.check();
    if (integrator.name == "cvode" && !spec.locate_events) {
      throw Error("unlocated events are for RK4 only; CVODE always locates its roots");
    }
    if (threads_option->count() > 0) check_threads(threads);
    if (chunk_option->count() == 0) chunk_size = default_chunk_size(spec.grid.size());
    if (const std::string problem = check_chunk_size(chunk_size, spec.grid.size()); !problem.empty()) {
      throw Error(problem);
    }
    const std::string identity = scan_identity(spec, integrator, chunk_size);
    // The same configuration file read on every node.
    if (!team->agree(fnv1a(identity.data(), identity.size())))
      throw Error("the MPI processes read different configurations");
    ScanRun run{
        spec, integrator, 0, spec.grid.size(), 0.0, threads > 0 ? threads : detail::max_threads()};
    run.processes = team->size();
    const Chunking chunks{spec.grid.size(), chunk_size};

    std::optional<ScanJournal> journal;
    if (lead) {
      std::string problem;
      try {
        check_output_path(output, overwrite, {config_path});
        const std::string partial = output + ".partial";
        check_output_path(partial, true, {config_path});
        const bool exists = ::access(partial.c_str(), F_OK) == 0;
        if (exists && resume) {
          journal.emplace(ScanJournal::open(partial, identity, spec, chunk_size));
        } else if (exists && !overwrite) {
          throw Error(partial +
                      " holds a partial scan: continue it with --resume, or pass --overwrite to start over");
        } else {
          journal.emplace(ScanJournal::create(partial, identity, spec, chunk_size));
        }
      } catch (const Error& e) {
        problem = e.what();
      }
      if (!team->broadcast(problem.empty())) throw Error(problem);
    } else if (!team->broadcast(true)) {
      return 1;
    }
    install_interrupt_handler();
    setup = false;
    if (!lead) return work(*team, run, chunks);
    return checked_exit("scan_grid", lead_scan(*team, run, *journal, output, overwrite, quiet,
                                               make_provenance("scan_grid", argc, argv)));
  } catch (const Interrupted&) {
    std::fprintf(stderr,
                 "scan_grid: interrupted while writing %s; the partial scan %s.partial is whole: "
                 "--resume writes the file\n",
                 output.c_str(), output.c_str());
    if (!setup && team->size() > 1) team->abort(130);
    return 130;
  } catch (const Error& e) {
    print_error("scan_grid", e.what());
    if (!setup && team->size() > 1) team->abort(1);
    return 1;
  }
}
