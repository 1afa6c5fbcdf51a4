// Comparing two scans: a scan agrees with itself, and a planted difference is found where it is.
#include <catch2/catch.hpp>

#include <slipwalk/io/error.hpp>
#include <slipwalk/io/scan_compare.hpp>

using namespace slipwalk;

namespace {

ScanFile small_scan() {
  ScanSpec spec;
  spec.grid.energy = {820.0, 840.0, 2};
  spec.grid.alpha = {1.0, 1.3, 3};
  spec.grid.y0_fraction = {0.0, 1.0, 5};
  ScanRun run;
  run.spec = spec;
  ScanFile f{run, ScanResults(spec), ""};
  run_scan(spec, 0, spec.grid.size(), f.results);
  return f;
}

int row(Status s) { return static_cast<int>(s) + 1; }

} // namespace

TEST_CASE("compare_scans: a scan agrees with itself", "[unit][compare]") {
  const ScanFile a = small_scan();
  const ScanComparison c = compare_scans(a, a);
  CHECK(c.configurations == a.results.size);
  CHECK(c.status_differs == 0);
  std::int64_t diagonal = 0;
  for (std::size_t i = 0; i < kFileStatuses.size(); ++i) diagonal += c.statuses[i][i];
  CHECK(diagonal == c.configurations);
  const ScanSummary summary = summarize(a.run.spec, a.results);
  REQUIRE(summary.completed > 1);
  CHECK(c.both_completed == summary.completed);
  CHECK(c.statuses[row(Status::ok)][row(Status::ok)] == summary.completed);
  for (const LargestDifference* d : {&c.y_vlo, &c.vy_vlo, &c.step_length, &c.t_vlo}) {
    CHECK(d->difference == 0.0);
  }
}

TEST_CASE("compare_scans: a planted difference and a changed status are found where they are",
          "[unit][compare]") {
  const ScanFile a = small_scan();
  ScanFile b = a;
  const ScanResults& r = a.results;
  std::int64_t first_ok = -1;
  std::int64_t last_ok = -1;
  for (std::int64_t n = 0; n < r.size; ++n) {
    if (r.status[n] != Status::ok) continue;
    if (first_ok < 0) first_ok = n;
    last_ok = n;
  }
  REQUIRE(first_ok != last_ok);
  b.results.y_vlo[first_ok * (r.strides + 1) + 2] += 1e-3;
  b.results.step_length[first_ok * r.strides + 0] -= 2e-3;
  b.results.status[last_ok] = Status::flight;

  const ScanComparison c = compare_scans(a, b);
  CHECK(c.status_differs == 1);
  CHECK(c.statuses[row(Status::ok)][row(Status::flight)] == 1);
  CHECK(c.both_completed == summarize(a.run.spec, r).completed - 1);
  CHECK(c.y_vlo.index == first_ok);
  CHECK(c.y_vlo.entry == 2);
  CHECK(c.y_vlo.difference == Approx(1e-3).epsilon(1e-9));
  CHECK(c.step_length.index == first_ok);
  CHECK(c.step_length.entry == 1); // strides count from 1
  CHECK(c.step_length.difference == Approx(2e-3).epsilon(1e-9));
  const GridIndex g = a.run.spec.grid.unflat(first_ok);
  CHECK(c.y_vlo.energy == a.run.spec.grid.energy.value(g.energy));
  CHECK(c.y_vlo.alpha == a.run.spec.grid.alpha.value(g.alpha));
  CHECK(c.y_vlo.y0 == a.run.spec.grid.y0(g.alpha, g.y0, a.run.spec.model.leg_length));
  CHECK(c.vy_vlo.difference == 0.0);
}

TEST_CASE("compare_scans refuses scans of different configurations", "[unit][compare]") {
  const ScanFile a = small_scan();
  ScanFile b = a;
  b.run.spec.grid.alpha.max = 1.4;
  CHECK_THROWS_WITH(compare_scans(a, b), Catch::Contains("alpha axes differ"));
  b = a;
  b.run.spec.model.stiffness = 15000.0;
  CHECK_THROWS_WITH(compare_scans(a, b), Catch::Contains("model parameters differ"));
  b = a;
  b.run.spec.rules = Rules::seed; // another rule set on the same grid is a fair comparison
  CHECK_NOTHROW(compare_scans(a, b));
}

TEST_CASE("compare_scans refuses a status no scan file holds instead of counting out of bounds",
          "[unit][compare][bad-input]") {
  const ScanFile a = small_scan();
  for (const int status : {100, 9, -2}) {
    ScanFile b = a;
    b.results.status[3] = static_cast<Status>(status);
    CHECK_THROWS_WITH(compare_scans(a, b), "configuration 3 of scan B has status " + std::to_string(status) +
                                               ", which no scan file holds");
    CHECK_THROWS_WITH(compare_scans(b, a), Catch::Contains("of scan A has status"));
  }
}
