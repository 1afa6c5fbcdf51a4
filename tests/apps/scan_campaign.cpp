// The scan campaign (src/scan_campaign.hpp) in one process: a scan kept in memory and one
// streamed through its journal write the same file, with the results of the scan driver itself.
#include <catch2/catch.hpp>

#include <filesystem>
#include <optional>
#include <string>

#include <slipwalk/io/scan_file.hpp>
#include "../regression/same_results.hpp"
#include "process.hpp"
#include "scan_campaign.hpp"
#include "scan_team.hpp"

using namespace slipwalk;
using namespace slipwalk::testing;

TEST_CASE("A scan kept in memory and one streamed through its journal write the same results", "[campaign]") {
  const ScratchDir dir;
  ScanCampaign c;
  c.spec.grid.energy = {800.0, 840.0, 4};
  c.spec.grid.alpha.count = 6;
  c.spec.grid.y0_fraction.count = 5;
  c.threads = 1;
  c.chunk_size = 7; // the last chunk shorter than the others
  c.quiet = true;
  ScanResults direct(c.spec);
  REQUIRE(run_scan(c.spec, 0, c.spec.grid.size(), direct, {1, {}}));
  const ScanSummary expected = summarize(c.spec, direct);
  REQUIRE(expected.completed > 0);

  int argc = 1;
  char program[] = "scan_grid";
  char* arguments[] = {program, nullptr};
  char** argv = arguments;
  std::optional<ScanTeam> team;
  team.emplace(&argc, &argv);
  REQUIRE(team->size() == 1);
  const Provenance provenance = make_provenance("scan_grid", argc, argv);
  for (const std::int64_t budget : {kInMemoryResultBytes, std::int64_t{0}}) {
    CAPTURE(budget);
    c.memory_budget = budget;
    c.output = (dir / (budget > 0 ? "memory.h5" : "streamed.h5")).string();
    ScanCampaignReport report;
    REQUIRE(run_scan_campaign(*team, c, provenance, report) == 0);
    CHECK_FALSE(std::filesystem::exists(c.output + ".partial"));
    CHECK(report.summary.configurations == expected.configurations);
    CHECK(report.summary.completed == expected.completed);
    CHECK(report.summary.per_status == expected.per_status);
    CHECK(report.summary.survival == expected.survival);
    CHECK(report.summary.integration_steps == expected.integration_steps);
    const ScanFile file = read_scan_file(c.output);
    check_same_results(file.results, direct);
  }
}
