// find_fixed_points: periodic gaits of the stride map and their stability, from a scan file or
// at one (energy, touchdown angle).
#include <chrono>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include <slipwalk/fixed_points.hpp>

#include <slipwalk/io/config.hpp>
#include <slipwalk/io/error.hpp>
#include <slipwalk/io/fixed_points_file.hpp>
#include <slipwalk/io/integrators.hpp>
#include <slipwalk/io/output_file.hpp>
#include <slipwalk/io/scan_file.hpp>
#include "cli.hpp"

namespace {

using namespace slipwalk;

VloState parse_guess(const std::string& text) {
  const std::size_t comma = text.find(',');
  try {
    std::size_t used_y = 0;
    std::size_t used_vy = 0;
    if (comma == std::string::npos) throw std::invalid_argument(text);
    const VloState z{std::stod(text.substr(0, comma), &used_y), std::stod(text.substr(comma + 1), &used_vy)};
    if (used_y != comma || used_vy != text.size() - comma - 1) throw std::invalid_argument(text);
    return z;
  } catch (const std::logic_error&) {
    throw Error("--guess takes Y,VY (two numbers), got '" + text + "'");
  }
}

/// Scan mode: the seed's criterion on the scan's grid, then Newton from each candidate;
/// `completed` is set to the number of configurations that completed their strides.
FixedPointsReport from_scan(const std::string& path, const Integrator& integrator, double map_dt,
                            const NewtonOptions& newton, std::int64_t& completed) {
  const ScanFile scan = read_scan_file(path);
  completed = std::count(scan.results.status.begin(), scan.results.status.end(), Status::ok);
  const ScanSpec& spec = scan.run.spec;
  if (spec.strides < 2) throw Error(path + ": the seed's criterion needs a scan of at least 2 strides");
  FixedPointsReport report{"scan", spec.model, spec.rules, integrator, map_dt, newton, path, {}, {}, 0.0};
  const ScanFixedPoints found = fixed_points_from_scan(integrator, spec, scan.results, map_dt, newton);
  report.gaits = found.gaits;
  for (std::size_t c = 0; c < found.candidates.size(); ++c) {
    const std::int64_t n = found.candidates[c];
    const GridIndex g = spec.grid.unflat(n);
    report.candidates.push_back({spec.grid.energy.value(g.energy), spec.grid.alpha.value(g.alpha),
                                 scan.results.y_vlo[n * (spec.strides + 1)], g, found.candidate_gait[c]});
  }
  return report;
}

void print_counts(const FixedPointsReport& r, std::int64_t completed) {
  const auto stable =
      std::count_if(r.gaits.begin(), r.gaits.end(), [](const FixedPoint& g) { return g.stable; });
  if (r.mode == "scan") {
    const auto converged = std::count_if(r.candidates.begin(), r.candidates.end(),
                                         [](const Candidate& c) { return c.gait >= 0; });
    std::printf(
        "seed criterion (|dx2 - dx1|, |y1 - y0|, |y2 - y1| < 1 mm): %zu of %lld completed configurations "
        "(the seed report: 11 fixed points, 5 stable, 6 unstable)\n",
        r.candidates.size(), static_cast<long long>(completed));
    std::printf(
        "Newton to |P(z) - z| < %.0e: %lld of %zu candidates converged, to %zu distinct fixed points\n",
        r.newton.tolerance, static_cast<long long>(converged), r.candidates.size(), r.gaits.size());
  }
  std::printf("%zu fixed point%s: %lld stable, %lld unstable (rules %s, map by %s, Jacobian %s); %.2f s\n",
              r.gaits.size(), r.gaits.size() == 1 ? "" : "s", static_cast<long long>(stable),
              static_cast<long long>(r.gaits.size() - stable), std::string(rules_name(r.rules)).c_str(),
              describe(r.integrator, r.map_dt).c_str(), describe(r.newton).c_str(), r.wall_seconds);
}

} // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Fixed points of the stride map (periodic gaits) and their stability: from a scan file (the "
      "seed's criterion, then Newton from each candidate), or at one energy and touchdown angle (all "
      "the fixed points there).",
      "find_fixed_points"};
  configure_app(app);
  std::string scan_path;
  std::string output;
  std::string rules;
  std::vector<std::string> guesses;
  bool overwrite = false;
  bool json = false;
  int threads = 0;
  double map_dt = kDefaultMapDt;
  WalkSettings point;
  double energy = 0.0;
  NewtonOptions newton;
  // Finite differences of a CVODE map amplify its tolerance-level noise by 1/h: tighter
  // tolerances than a scan's keep the eigenvalues to 1e-5.
  Integrator integrator;
  integrator.cvode.relative_tolerance = 1e-13;
  integrator.cvode.absolute_tolerance = 1e-15;
  const IntegratorOptions integrator_options(app, integrator);
  app.add_option("scan", scan_path, "scan file written by scan_grid (scan mode)");
  CLI::Option* energy_option = app.add_option("--energy", energy, "energy [J] (point mode)");
  CLI::Option* alpha_option =
      app.add_option("--alpha", point.touchdown_angle, "touchdown angle [rad] (point mode)");
  CLI::Option* rules_option = app.add_option("--rules", rules, "rule set in point mode: physical or seed");
  app.add_option("--guess", guesses, "a further Newton start Y,VY [m, m/s] (point mode; repeatable)")
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  Overrides<WalkSettings> model_options;
  add_model_options(app, model_options, [](WalkSettings& s) -> ModelParameters& { return s.model; });
  app.add_option("--map-dt", map_dt, "RK4 step of the stride map [s]")->capture_default_str();
  std::optional<std::string> jacobian;
  app.add_option(
      "--jacobian", jacobian,
      "how the stride map's Jacobian is computed: variational (exact, from the stride itself; rk4, the "
      "default) or differences (Richardson-extrapolated central differences, the cross-check; always "
      "with cvode)");
  std::optional<double> difference_step;
  app.add_option("--difference-step", difference_step,
                 "with --jacobian differences: the step of the central differences [m, m/s] (1e-5 with "
                 "cvode, whose map is smooth only to its tolerance)")
      ->default_str(std::to_string(newton.difference_step));
  app.add_option("--tolerance", newton.tolerance, "Newton's tolerance on |P(z) - z|")->capture_default_str();
  CLI::Option* output_option =
      app.add_option("-o,--output", output, "output HDF5 file (scan mode: fixed_points.h5 unless given)");
  app.add_flag("--overwrite", overwrite, "replace the output file if it exists");
  app.add_flag("--json", json, "print JSON on stdout instead of the table");
  CLI::Option* threads_option = app.add_option("--threads", threads, "OpenMP threads (default: all cores)");

  if (const int code = parse_command_line(app, argc, argv); code >= 0) return code;
  try {
    const bool point_mode = energy_option->count() > 0 || alpha_option->count() > 0;
    if (point_mode == !scan_path.empty()) {
      throw Error(point_mode ? "give either a scan file or --energy and --alpha, not both"
                             : "give a scan file, or --energy and --alpha");
    }
    if (point_mode && (energy_option->count() == 0 || alpha_option->count() == 0)) {
      throw Error("point mode needs both --energy and --alpha");
    }
    if (!point_mode && (rules_option->count() > 0 || !guesses.empty())) {
      throw Error("--rules and --guess are for point mode; a scan file brings its own rules");
    }
    integrator_options.check();
    choose_jacobian(newton, integrator, jacobian, difference_step);
    if (threads_option->count() > 0) {
      if (threads < 1) throw Error("--threads must be at least 1, got " + std::to_string(threads));
      omp_set_num_threads(threads);
    }
    if (!point_mode && output_option->count() == 0) output = "fixed_points.h5";
    if (!output.empty()) check_output_path(output, overwrite);
    install_interrupt_handler();

    const auto start = std::chrono::steady_clock::now();
    FixedPointsReport report;
    std::int64_t completed = 0;
    if (point_mode) {
      model_options.apply(point);
      if (rules_option->count() > 0) point.rules = parse_rules(rules);
      point.dt = map_dt;
      if (const std::string problem = validate_point_search(point, energy, newton); !problem.empty()) {
        throw Error(problem);
      }
      PointSearch search;
      for (const std::string& g : guesses) search.guesses.push_back(parse_guess(g));
      report = {"point", point.model, point.rules, integrator, map_dt, newton, "", {}, {}, 0.0};
      report.gaits = fixed_points_at(integrator, point, energy, search, newton);
    } else {
      if (!(map_dt > 0.0 && std::isfinite(map_dt))) throw Error("map dt must be positive and finite");
      report = from_scan(scan_path, integrator, map_dt, newton, completed);
    }
    report.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (interrupted()) {
      std::fprintf(stderr, "find_fixed_points: interrupted; no output written\n");
      return 130;
    }
    if (!output.empty()) {
      PendingOutput pending(output, overwrite);
      write_fixed_points_file(pending.temporary(), report, make_provenance("find_fixed_points", argc, argv));
      pending.commit();
    }
    if (json) {
      std::fputs(fixed_points_json(report).c_str(), stdout);
    } else {
      print_counts(report, completed);
      std::fputs(fixed_points_table(report).c_str(), stdout);
      if (!output.empty()) std::printf("wrote %s\n", output.c_str());
    }
  } catch (const Error& e) {
    std::fprintf(stderr, "find_fixed_points: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
