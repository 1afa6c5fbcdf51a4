// compare_scans as a user runs it, on files scan_grid wrote: the CVODE cross-check of a tiny
// grid (where built), and bad input refused in one line with a non-zero exit.
#include <catch2/catch.hpp>

#include <slipwalk/io/scan_file.hpp>
#include "process.hpp"

using namespace slipwalk;
using namespace slipwalk::testing;

namespace {

const std::string kScanGrid = SLIPWALK_SCAN_GRID;
const std::string kCompareScans = SLIPWALK_COMPARE_SCANS;
const std::string kTiny =
    " --energy-count 3 --energy-min 810 --energy-max 840 --alpha-count 4 --alpha-min 1.05 "
    "--alpha-max 1.25 --y0-count 3 -q";

std::string scan(const ScratchDir& dir, const std::string& name, const std::string& args) {
  const std::string path = (dir / name).string();
  const Run r = run(kScanGrid + kTiny + " -o " + path + " " + args);
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  return path;
}

} // namespace

#if SLIPWALK_WITH_CVODE
TEST_CASE("scan_grid --integrator cvode and RK4 agree on a tiny grid as compare_scans reports",
          "[app][compare_scans][cvode]") {
  const ScratchDir dir;
  const std::string rk4 = scan(dir, "rk4.h5", "");
  const std::string cvode = scan(dir, "cvode.h5", "--integrator cvode --rtol 1e-11");
  const ScanFile f = read_scan_file(cvode);
  CHECK(f.run.integrator.name == "cvode");
  CHECK(f.run.integrator.cvode.relative_tolerance == 1e-11);
  const Run r = run(kCompareScans + " " + rk4 + " " + cvode);
  INFO(r.out << r.err);
  REQUIRE(r.exit_code == 0);
  CHECK(r.err.empty());
  CHECK(r.out.find("36 configurations; status differs in 0;") != std::string::npos);
  CHECK(r.out.find("| ok | ") != std::string::npos); // the status table has a row of completed runs
  CHECK(r.out.find("| y_vlo [m] |") != std::string::npos);
}
#else
TEST_CASE("Without CVODE scan_grid --integrator cvode is refused in one line", "[app][scan_grid]") {
  const ScratchDir dir;
  const Run r = run(kScanGrid + kTiny + " --integrator cvode -o " + (dir / "cvode.h5").string());
  CHECK(r.exit_code != 0);
  CHECK(lines(r.err) == 1);
  CHECK(r.err.find("this build has no CVODE") != std::string::npos);
  CHECK(std::filesystem::is_empty(dir.path()));
}
#endif

TEST_CASE("compare_scans refuses bad input in one line", "[app][compare_scans][bad-input]") {
  const ScratchDir dir;
  const std::string good = scan(dir, "good.h5", "");
  const std::string other_grid = scan(dir, "other.h5", "--energy-count 2");
  const std::string other_strides = scan(dir, "strides.h5", "--strides 3");
  write_text(dir / "text.h5", "not a scan");
  const struct {
    std::string args;
    std::string says;
  } cases[] = {
      {good + " " + (dir / "missing.h5").string(), "missing.h5: no such file"},
      {(dir / "text.h5").string() + " " + good, "text.h5: not an HDF5 file"},
      {good + " " + other_grid, "energy axes differ"},
      {good + " " + other_strides, "numbers of strides differ"},
      {good, "B is required"},
      {good + " " + good + " " + good, "argument was not expected"},
  };
  for (const auto& c : cases) {
    const Run r = run(kCompareScans + " " + c.args);
    INFO("compare_scans " << c.args << " -> exit " << r.exit_code << ", stderr: " << r.err);
    CHECK(r.exit_code != 0);
    CHECK(lines(r.err) == 1);
    CHECK(r.err.rfind("compare_scans: error: ", 0) == 0);
    CHECK(r.err.find(c.says) != std::string::npos);
    CHECK(r.out.empty());
  }
}
