// A strided subset of the seed grid against the values a run stored in data/, and the scan's
// independence of the thread count.
#include <catch2/catch.hpp>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "reference.hpp"
#include "same_results.hpp"

using namespace slipwalk;

namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream in(line);
  for (std::string f; std::getline(in, f, ',');) fields.push_back(f);
  return fields;
}

} // namespace

TEST_CASE("A strided subset of the seed scan reproduces the stored reference", "[regression]") {
  std::ifstream file(SLIPWALK_DATA_DIR "/regression_seed_subset.csv");
  REQUIRE(file);
  std::string line;
  std::getline(file, line);
  REQUIRE(line == regression::kHeader);

  ScanSpec specs[2];
  specs[1].rules = Rules::seed;
  ScanResults results[2]{ScanResults(specs[0]), ScanResults(specs[1])};
  int rows = 0;
  int completed = 0;
  while (std::getline(file, line)) {
    const std::vector<std::string> want = split(line);
    REQUIRE(want.size() == 15);
    const int set = want[0] == "seed" ? 1 : 0;
    const std::int64_t n = std::stoll(want[1]);
    run_configuration(specs[set], n, results[set]);
    const std::vector<std::string> got = split(regression::row(specs[set], results[set], n));
    INFO("rules " << want[0] << ", configuration " << n);
    // Outcomes exactly; numbers to 1e-12 (they match to the bit on x86-64 with this build's
    // flags, the margin is for another libm's sin); the energy error to 1e-3 of itself.
    for (int c : {2, 3, 13, 14}) CHECK(got[c] == want[c]);
    for (int c = 4; c <= 12; ++c) {
      if (want[c] == "nan") {
        CHECK(got[c] == "nan");
      } else if (c < 12) {
        CHECK(std::stod(got[c]) == Approx(std::stod(want[c])).margin(1e-12));
      } else {
        CHECK(std::stod(got[c]) == Approx(std::stod(want[c])).epsilon(1e-3).margin(1e-16));
      }
    }
    completed += want[2] == "0";
    ++rows;
  }
  CHECK(rows == 2 * 310);
  CHECK(completed > 100); // the subset exercises walking gaits, not only failures
}

TEST_CASE("Scan results are bitwise equal for 1 and 2 threads", "[regression][threads]") {
  ScanSpec spec;
  spec.grid.energy = {805.0, 835.0, 6};
  spec.grid.alpha = {1.0, 1.3, 10};
  spec.grid.y0_fraction = {0.0, 1.0, 6};
  ScanResults one(spec);
  ScanResults two(spec);
  REQUIRE(run_scan(spec, 0, spec.grid.size(), one, {1, {}}));
  REQUIRE(run_scan(spec, 0, spec.grid.size(), two, {2, {}}));
  testing::check_same_results(one, two);
  const ScanSummary s = summarize(spec, one);
  CHECK(s.completed > 0);
  CHECK(s.completed < s.configurations);
}

TEST_CASE("The lockstep batch of run_scan reproduces single runs bit for bit", "[regression][lockstep]") {
  for (Rules rules : {Rules::physical, Rules::seed}) {
    ScanSpec spec;
    spec.rules = rules;
    spec.grid.energy = {800.0, 840.0, 10}; // every fourth energy of the seed grid, all of the rest
    ScanResults batch(spec);
    ScanResults single(spec);
    REQUIRE(run_scan(spec, 0, spec.grid.size(), batch));
    for (std::int64_t n = 0; n < spec.grid.size(); ++n) run_configuration(spec, n, single);
    INFO("rules " << rules_name(rules));
    testing::check_same_results(batch, single);
    const ScanSummary s = summarize(spec, batch);
    CHECK(s.completed > 1000); // walking gaits, failures of every kind, events in every phase
    CHECK(s.survival.back() > 100);
  }
}

TEST_CASE("A scan with unlocated events gains energy at touchdowns where a located one does not",
          "[regression][unlocated]") {
  ScanSpec located;
  located.grid.energy = {820.0, 840.0, 4};
  located.grid.alpha = {1.1, 1.3, 6};
  located.grid.y0_fraction = {0.1, 1.0, 5};
  located.survival_steps = 0;
  ScanSpec unlocated = located;
  unlocated.locate_events = false;
  ScanResults a(located);
  ScanResults b(unlocated);
  REQUIRE(run_scan(located, 0, located.grid.size(), a));
  REQUIRE(run_scan(unlocated, 0, unlocated.grid.size(), b));
  const ScanSummary sa = summarize(located, a);
  const ScanSummary sb = summarize(unlocated, b);
  INFO("largest energy error over completed runs: located " << sa.max_energy_error_completed << ", unlocated "
                                                            << sb.max_energy_error_completed);
  REQUIRE(sa.completed > 10);
  CHECK(sa.max_energy_error_completed < 1e-9);
  CHECK(sb.max_energy_error_completed > 1e-7);
  // The same gaits on the whole: most configurations end alike.
  int same = 0;
  for (std::int64_t n = 0; n < a.size; ++n) same += a.status[n] == b.status[n];
  CHECK(same > 0.9 * a.size);
}
