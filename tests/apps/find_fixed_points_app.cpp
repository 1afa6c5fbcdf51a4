// find_fixed_points as a user runs it: scan mode on a small scan, point mode with JSON, and each
// bad input refused in one line with no file written or replaced.
#include <catch2/catch.hpp>

#include <algorithm>

#include "h5.hpp"
#include "process.hpp"

using namespace slipwalk;
using namespace slipwalk::testing;

namespace {

const std::string kScanGrid = SLIPWALK_SCAN_GRID;
const std::string kFind = SLIPWALK_FIND_FIXED_POINTS;

// E = 807 J, alpha_17 of the seed grid, heights around a stable gait's.
const std::string kSmallScan =
    " -q --energy-min 807 --energy-max 808 --energy-count 1 --alpha-min 1.2985249 --alpha-max 1.32 "
    "--alpha-count 1 --y0-min 0 --y0-max 0.4 --y0-count 40 --survival-steps 0";

} // namespace

TEST_CASE("find_fixed_points smoke test: scan mode writes fixed_points.h5 and a table",
          "[app][fixed_points]") {
  const ScratchDir dir;
  const std::string scan = (dir / "scan.h5").string();
  REQUIRE(run(kScanGrid + kSmallScan + " -o " + scan).exit_code == 0);
  const Run r = run("cd " + dir.path().string() + " && " + kFind + " scan.h5");
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK(r.out.find("seed criterion") != std::string::npos);
  CHECK(r.out.find("stable") != std::string::npos);
  const h5::Reader f((dir / "fixed_points.h5").string());
  CHECK(f.string_attribute("slipwalk_file") == "fixed_points");
  const auto n = f.shape("y")[0];
  CHECK(n >= 1);
  CHECK(f.shape("eig_re") == std::vector<hsize_t>{n, 2});
  for (double y : f.read<double>("y", {n})) CHECK((y > 0.96 && y < 1.0));
}

TEST_CASE("find_fixed_points point mode prints JSON with the eigenvalues", "[app][fixed_points]") {
  const Run r = run(kFind + " --energy 807 --alpha 1.2985249 --json");
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK(r.out.rfind("{\"fixed_points\": [", 0) == 0);
  CHECK(r.out.find("\"eigenvalues\": [{\"re\": ") != std::string::npos);
  CHECK(r.out.find("\"stable\": true") != std::string::npos);
}

TEST_CASE(
    "find_fixed_points point mode at the branch point at 816 J, 12 kN/m: each gait once, flagged near it",
    "[app][fixed_points][branch_point]") {
  // 3.3e-7 rad past the branch point at 816 J, 12 kN/m (tests/numeric/continuation.cpp): a far
  // symmetric gait, and the symmetric and asymmetric gaits of the crossing (it reported 27).
  const ScratchDir dir;
  const std::string out = (dir / "fp.h5").string();
  const Run r = run(kFind + " --energy 816 --stiffness 12000 --alpha 1.20530 --json -o " + out);
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  int gaits = 0;
  int near = 0;
  for (std::size_t at = r.out.find("\"energy\""); at != std::string::npos;
       at = r.out.find("\"energy\"", at + 1))
    ++gaits;
  for (std::size_t at = r.out.find("\"near_bifurcation\": true"); at != std::string::npos;
       at = r.out.find("\"near_bifurcation\": true", at + 1)) {
    ++near;
  }
  CHECK(gaits == 3);
  CHECK(near == 2);
  const h5::Reader f(out);
  const std::vector<std::int8_t> flags = f.read<std::int8_t>("near_bifurcation", {3});
  CHECK(std::count(flags.begin(), flags.end(), 1) == 2);
}

TEST_CASE("find_fixed_points refuses bad input in one line and writes nothing",
          "[app][fixed_points][bad-input]") {
  const ScratchDir dir;
  const std::string sentinel = (dir / "existing.h5").string();
  write_text(sentinel, "precious");
  write_text(dir / "text.h5", "this is not HDF5\n");
  { // HDF5, but not a scan
    h5::Writer w((dir / "other.h5").string());
    h5::write_attribute(w.root(), "title", std::string("something else"));
    w.close();
  }
  { // claims to be a scan, has none of its variables
    h5::Writer w((dir / "empty_scan.h5").string());
    h5::write_attribute(w.root(), "slipwalk_file", std::string("scan"));
    h5::write_attribute(w.root(), "slipwalk_schema", std::int64_t{1});
    h5::write_attribute(w.root(), "configuration", std::string("strides = 2\n"));
    h5::write_attribute(w.root(), "integrator", std::string("rk4"));
    w.close();
  }
  { // a schema from the future
    h5::Writer w((dir / "future.h5").string());
    h5::write_attribute(w.root(), "slipwalk_file", std::string("scan"));
    h5::write_attribute(w.root(), "slipwalk_schema", std::int64_t{99});
    w.close();
  }
  // A real scan, cut in half.
  const std::string scan = (dir / "scan.h5").string();
  REQUIRE(run(kScanGrid + kSmallScan + " -o " + scan).exit_code == 0);
  const std::string whole = read_text(scan);
  write_text(dir / "truncated.h5", whole.substr(0, whole.size() / 2));

  const struct {
    std::string args;
    std::string says;
  } cases[] = {
      {(dir / "missing.h5").string(), "no such file"},
      {(dir / "text.h5").string(), "not an HDF5 file"},
      {(dir / "other.h5").string(), "not a slipwalk scan file"},
      {(dir / "empty_scan.h5").string(), "has no"},
      {(dir / "future.h5").string(), "schema version 99 is not known"},
      {(dir / "truncated.h5").string(), "truncated"},
      {"--energy 100 --alpha 1.2", "below the potential energy of every VLO height"},
      {"--energy 810 --alpha 0", "alpha must lie in (0, pi/2]"},
      {"--energy 810 --alpha 1.7", "alpha must lie in (0, pi/2]"},
      {"--energy 810", "needs both --energy and --alpha"},
      {"", "give a scan file, or --energy and --alpha"},
      {scan + " --energy 810 --alpha 1.2", "not both"},
      {"--energy 810 --alpha 1.2 --guess 0.9", "--guess takes Y,VY"},
      {"--energy 810 --alpha 1.2 --map-dt 0", "map dt must be positive"},
      {"--energy 810 --alpha 1.2 --threads 0", "threads must be at least 1"},
  };
  for (const auto& c : cases) {
    const Run r = run(kFind + " " + c.args + " --overwrite -o " + sentinel);
    INFO("find_fixed_points " << c.args << " -> exit " << r.exit_code << ", stderr: " << r.err);
    CHECK(r.exit_code != 0);
    CHECK(lines(r.err) == 1);
    CHECK(r.err.rfind("find_fixed_points: error: ", 0) == 0);
    CHECK(r.err.find(c.says) != std::string::npos);
    CHECK(read_text(sentinel) == "precious");
  }
  SECTION("an existing output is not replaced without --overwrite") {
    const Run r = run(kFind + " " + scan + " -o " + sentinel);
    CHECK(r.exit_code != 0);
    CHECK(r.err.find("exists; pass --overwrite") != std::string::npos);
    CHECK(read_text(sentinel) == "precious");
  }
}
