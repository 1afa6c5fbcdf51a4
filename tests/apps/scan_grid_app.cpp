// scan_grid as a user runs it: a smoke test on a tiny grid, and every bad input refused in one
// line with a non-zero exit and no file touched.
#include <catch2/catch.hpp>

#include <csignal>
#include <thread>
#include <vector>

#include <slipwalk/io/scan_file.hpp>
#include "process.hpp"

using namespace slipwalk;
using namespace slipwalk::testing;

namespace {

const std::string kScanGrid = SLIPWALK_SCAN_GRID;
const std::string kTiny =
    " --energy-count 3 --energy-min 810 --energy-max 840 --alpha-count 4 --alpha-min 1.05 "
    "--alpha-max 1.25 --y0-count 3 -q";

} // namespace

TEST_CASE("scan_grid smoke test: a tiny grid to a file that reads back", "[app][scan_grid]") {
  const ScratchDir dir;
  const std::string out = (dir / "tiny.h5").string();
  const Run r = run(kScanGrid + kTiny + " -o " + out);
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK(r.out.find("completed 2 strides") != std::string::npos);
  CHECK(r.err.empty());
  const ScanFile f = read_scan_file(out);
  CHECK(f.run.spec.grid.size() == 36);
  CHECK(f.run.spec.grid.energy.min == 810.0);
  CHECK(f.run.integrator.name == "rk4");
  // The file holds what the library computes for the same spec.
  ScanResults direct(f.run.spec);
  run_scan(f.run.spec, 0, direct.size, direct);
  CHECK(f.results.status == direct.status);
  CHECK(f.results.step_length.size() == direct.step_length.size());
  for (std::size_t n = 0; n < direct.y_vlo.size(); ++n) {
    if (std::isnan(direct.y_vlo[n])) {
      CHECK(std::isnan(f.results.y_vlo[n]));
    } else {
      CHECK(f.results.y_vlo[n] == direct.y_vlo[n]);
    }
  }
  // Nothing left beside it.
  int entries = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir.path())) entries += e.is_regular_file();
  CHECK(entries == 1);
}

TEST_CASE("scan_grid refuses bad input in one line and touches no file", "[app][scan_grid][bad-input]") {
  const ScratchDir dir;
  const std::string sentinel = (dir / "existing.h5").string();
  write_text(sentinel, "precious");
  write_text(dir / "unknown_key.toml", "dt = 1e-3\nstrids = 2\n");
  write_text(dir / "malformed.toml", "dt = 1e-3\n[model\nmass = 80\n");
  const struct {
    std::string args;
    std::string says;
  } cases[] = {
      {"--dt 0", "dt must be positive"},
      {"--dt -0.001", "dt must be positive"},
      {"--dt nan", "dt must be positive"},
      {"--dt fast", "--dt"},
      {"--survival-dt 0", "survival dt must be positive"},
      {"--energy-count 0", "energy count must be positive"},
      {"--alpha-count -2", "alpha count must be positive"},
      {"--energy-min 840 --energy-max 800", "energy range is inverted"},
      {"--mass 0", "mass must be positive"},
      {"--mass -80", "mass must be positive"},
      {"--stiffness 0", "stiffness must be positive"},
      {"--leg-length -1", "leg length must be positive"},
      {"--alpha-max 2", "alpha must lie in (0, pi/2]"},
      {"--bogus 3", "--bogus"},
      {"--config " + (dir / "unknown_key.toml").string(), "unknown_key.toml:2: unknown key strids"},
      {"--config " + (dir / "malformed.toml").string(), "malformed.toml:2: malformed TOML"},
      {"--config " + (dir / "missing.toml").string(), "missing.toml cannot be read"},
      {"--threads 0", "threads must be at least 1"},
      {"--rules fancy", "unknown rule set 'fancy'"},
      {"--rules flight --unlocated-events", "the flight rules locate every event"},
  };
  for (const auto& c : cases) {
    const Run r = run(kScanGrid + kTiny + " --overwrite -o " + sentinel + " " + c.args);
    INFO("scan_grid " << c.args << " -> exit " << r.exit_code << ", stderr: " << r.err);
    CHECK(r.exit_code != 0);
    CHECK(lines(r.err) == 1);
    CHECK(r.err.rfind("scan_grid: error: ", 0) == 0);
    CHECK(r.err.find(c.says) != std::string::npos);
    CHECK(read_text(sentinel) == "precious");
  }

  SECTION("an existing output without --overwrite") {
    const Run r = run(kScanGrid + kTiny + " -o " + sentinel);
    CHECK(r.exit_code != 0);
    CHECK(lines(r.err) == 1);
    CHECK(r.err.find("exists; pass --overwrite") != std::string::npos);
    CHECK(read_text(sentinel) == "precious");
  }
  SECTION("an output directory that does not exist") {
    const Run r = run(kScanGrid + kTiny + " -o " + (dir / "no/such/dir/out.h5").string());
    CHECK(r.exit_code != 0);
    CHECK(lines(r.err) == 1);
    CHECK(r.err.find("does not exist") != std::string::npos);
  }
}

TEST_CASE("An interrupted scan_grid leaves no output file, only its journal", "[app][scan_grid][signal]") {
  const ScratchDir dir;
  const std::string out = (dir / "big.h5").string();
  const pid_t pid = fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    // A grid that takes tens of seconds, interrupted after one.
    execl(kScanGrid.c_str(), "scan_grid", "--energy-count", "2000", "-q", "-o", out.c_str(),
          static_cast<char*>(nullptr));
    _exit(127);
  }
  std::this_thread::sleep_for(std::chrono::seconds(1));
  kill(pid, SIGINT);
  int status = 0;
  waitpid(pid, &status, 0);
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 130);
  // The partial scan that --resume continues (scale_tests), and nothing else.
  std::vector<std::string> left;
  for (const auto& e : std::filesystem::directory_iterator(dir.path())) left.push_back(e.path().filename());
  CHECK(left == std::vector<std::string>{"big.h5.partial"});
}
