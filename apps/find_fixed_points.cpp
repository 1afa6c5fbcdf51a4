// find_fixed_points: periodic gaits of the stride map and their stability, from a scan file or
// at one (energy, touchdown angle).
#include <chrono>
#include <cstdio>
#include <string>

#include <slipwalk/fixed_points.hpp>

#include <slipwalk/io/error.hpp>
#include <slipwalk/io/fixed_points_file.hpp>
#include <slipwalk/io/integrators.hpp>
#include <slipwalk/io/output_file.hpp>
#include <slipwalk/io/scan_file.hpp>
#include "cli.hpp"
#include "find_fixed_points_command.hpp"

namespace {

using namespace slipwalk;

/// Scan mode: the seed's criterion on the scan's grid, a chunk of configurations at a time,
/// then Newton from each candidate; `completed` is set to the number of configurations that
/// completed their strides.
FixedPointsReport from_scan(const FindFixedPointsCommand& c, const StopRequest& stop,
                            std::int64_t& completed) {
  const ScanFileReader scan(c.scan_path);
  const ScanSpec& spec = scan.run().spec;
  if (spec.strides < 2)
    throw Error(c.scan_path + ": the seed's criterion needs a scan of at least 2 strides");
  // Its gaits are reported with one model (fixed_points.h5): a scan over vy0 is fine, one over
  // a model parameter is not.
  for (Parameter p : kScanParameters) {
    if (info(p).kind == ParameterKind::model && spec.grid.extra_axis(p)) {
      throw Error(
          c.scan_path + ": " + std::string(parameter_name(p)) +
          " is an axis of this scan; find_fixed_points takes scans of one model (scan each value apart)");
    }
  }
  SeedCandidates found;
  completed = 0;
  for_each_chunk(scan, [&](const ScanResults& r) {
    if (stop()) throw Interrupted();
    completed += std::count(r.status.begin(), r.status.end(), Status::ok);
    found.add(r);
  });
  FixedPointsReport report{"scan",   spec.model,  spec.rules, c.integrator, c.map_dt,
                           c.newton, c.scan_path, {},         {},           0.0};
  const ScanFixedPoints gaits =
      fixed_points_from_candidates(c.integrator, spec, found, c.map_dt, c.newton, stop);
  report.gaits = gaits.gaits;
  for (std::size_t i = 0; i < gaits.candidates.size(); ++i) {
    const GridIndex g = spec.grid.unflat(gaits.candidates[i]);
    report.candidates.push_back({spec.grid.energy.value(g.energy), spec.grid.alpha.value(g.alpha),
                                 found.y0[i], g, gaits.candidate_gait[i]});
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
  FindFixedPointsCommand c;
  if (const int code = parse_find_fixed_points_command(argc, argv, c); code >= 0) return code;
  return run_reporting("find_fixed_points", [&] {
    if (c.threads > 0) detail::set_max_threads(c.threads);
    install_interrupt_handler();
    const StopRequest stop = [] { return interrupted(); };
    const auto start = std::chrono::steady_clock::now();
    FixedPointsReport report;
    std::int64_t completed = 0;
    if (c.point_mode) {
      report = {"point", c.point.model, c.point.rules, c.integrator, c.map_dt, c.newton, "", {}, {}, 0.0};
      report.gaits = fixed_points_at(c.integrator, c.point, c.energy, c.search, c.newton, stop);
    } else {
      report = from_scan(c, stop, completed);
    }
    report.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (interrupted()) throw Interrupted();
    if (!c.output.empty()) {
      PendingOutput pending(c.output, c.overwrite);
      write_fixed_points_file(pending.temporary(), report, make_provenance("find_fixed_points", argc, argv));
      if (interrupted()) throw Interrupted();
      pending.commit();
    }
    if (c.json) {
      std::fputs(fixed_points_json(report).c_str(), stdout);
    } else {
      print_counts(report, completed);
      std::fputs(fixed_points_table(report).c_str(), stdout);
      if (!c.output.empty()) std::printf("wrote %s\n", c.output.c_str());
    }
    return 0;
  });
}
