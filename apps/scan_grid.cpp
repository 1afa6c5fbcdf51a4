// scan_grid: the seed's scan of (energy, touchdown angle, initial height), or any other, to HDF5;
// under mpirun over many processes, streamed through a resumable journal.
#include <cstdio>
#include <optional>
#include <string>

#include <slipwalk/io/error.hpp>
#include <slipwalk/io/provenance.hpp>
#include "cli.hpp"
#include "scan_campaign.hpp"
#include "scan_grid_command.hpp"
#include "scan_team.hpp"

namespace {

using namespace slipwalk;

void print_summary(const ScanCampaignReport& report, const std::string& output) {
  const ScanRun& run = report.run;
  const ScanSummary& s = report.summary;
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

} // namespace

int main(int argc, char** argv) {
  std::optional<ScanTeam> team;
  if (const int code = join_scan_team(&argc, &argv, team); code >= 0) return code;
  ScanGridCommand command;
  if (const int code = parse_scan_grid_command(argc, argv, command); code >= 0) return code;
  ScanCampaignReport report;
  const int code = run_scan_campaign(*team, command, make_provenance("scan_grid", argc, argv), report);
  if (code == 0 && team->rank() == 0) print_summary(report, command.output);
  return checked_exit("scan_grid", code);
}
