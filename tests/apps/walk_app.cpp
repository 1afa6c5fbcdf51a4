// walk as a user runs it: a smoke test to a file that holds what the library computes, its VLO
// table against a scan of the same configurations, and every bad input refused in one line
// with a non-zero exit and no file touched.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <sstream>
#include <vector>

#include <slipwalk/trajectory.hpp>

#include <slipwalk/io/scan_file.hpp>
#include <slipwalk/io/walk_file.hpp>
#include "h5.hpp"
#include "process.hpp"

using namespace slipwalk;
using namespace slipwalk::testing;

namespace {

const std::string kWalk = SLIPWALK_WALK;
const std::string kScanGrid = SLIPWALK_SCAN_GRID;
const std::string kStable = " --energy 839 --alpha 1.068 --y0 0.995";

/// One row of walk's VLO table.
struct VloRow {
  int stride;
  double t, y, vy, vx, step_length, energy_error;
  std::string gait;
};

/// walk's stdout: the VLO rows, and the status and time of its `end:` line.
struct WalkOutput {
  std::vector<VloRow> vlos;
  std::string status;
  double end_time = NAN;
};

WalkOutput parse(const std::string& out) {
  WalkOutput parsed;
  std::istringstream lines(out);
  for (std::string line; std::getline(lines, line);) {
    VloRow r{};
    char status[32];
    char gait[32];
    if (std::sscanf(line.c_str(), "%d %lf %lf %lf %lf %lf %lf %31s", &r.stride, &r.t, &r.y, &r.vy, &r.vx,
                    &r.step_length, &r.energy_error, gait) == 8) {
      r.gait = gait;
      parsed.vlos.push_back(r);
    } else if (std::sscanf(line.c_str(), "end: %31s at t = %lf s", status, &parsed.end_time) == 2) {
      parsed.status = status;
    }
  }
  return parsed;
}

std::string number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", v);
  return text;
}

} // namespace

TEST_CASE("walk smoke test: the VLO table and a file that holds the trajectory of the library",
          "[app][walk]") {
  const ScratchDir dir;
  const std::string out = (dir / "walk.h5").string();
  const Run r = run(kWalk + kStable + " --steps 4 -o " + out);
  INFO(r.out << r.err);
  REQUIRE(r.exit_code == 0);
  CHECK(r.err.empty());
  const WalkOutput printed = parse(r.out);
  REQUIRE(printed.vlos.size() == 3); // the fourth touchdown ends the walk before a fourth VLO
  CHECK(printed.status == "ok");

  WalkSpec spec;
  spec.steps = 4;
  const WalkResult want = run_walk(spec, true);
  CHECK(printed.end_time == Approx(want.end_time).margin(5e-7));

  const h5::Reader file(out);
  CHECK(file.string_attribute("slipwalk_file") == "walk");
  CHECK(file.int_attribute("slipwalk_schema") == kWalkSchemaVersion);
  CHECK(file.string_attribute("program") == "walk");
  CHECK(file.string_attribute("command_line").find("--alpha 1.068") != std::string::npos);
  CHECK(file.string_attribute("status") == "ok");
  CHECK(file.string_attribute("rules") == "physical");
  CHECK(file.double_attribute("dt") == 5e-4);
  CHECK(file.double_attribute("energy") == 839.0);
  CHECK(file.int_attribute("steps_taken") == 4);
  const hsize_t samples = want.samples.size();
  const hsize_t events = want.events.size();
  const std::vector<double> t = file.read<double>("t", {samples});
  const std::vector<double> grf = file.read<double>("grf_vertical", {samples, 2});
  const std::vector<double> toe = file.read<double>("toe", {samples, 2});
  const std::vector<std::int8_t> phase = file.read<std::int8_t>("phase", {samples});
  const std::vector<double> spring = file.read<double>("spring_energy", {samples});
  for (hsize_t i = 0; i < samples; ++i) {
    const TrajectorySample& s = want.samples[i];
    CHECK(t[i] == s.t);
    CHECK(grf[2 * i + 1] == s.force[1].vertical);
    CHECK((std::isnan(toe[2 * i]) ? std::isnan(s.toe[0]) : toe[2 * i] == s.toe[0]));
    CHECK(phase[i] == static_cast<std::int8_t>(s.phase));
    CHECK(spring[i] == s.energy.spring);
  }
  const std::vector<std::int8_t> kind = file.read<std::int8_t>("event_kind", {events});
  const std::vector<double> event_y = file.read<double>("event_y", {events});
  const std::vector<std::int8_t> leg = file.read<std::int8_t>("event_leg", {events});
  std::size_t vlo = 0;
  for (hsize_t i = 0; i < events; ++i) {
    CHECK(kind[i] == static_cast<std::int8_t>(want.events[i].event.kind));
    CHECK(leg[i] == want.events[i].leg);
    if (want.events[i].event.kind != EventKind::vlo) continue;
    CHECK(event_y[i] == want.events[i].event.state.y);
    REQUIRE(vlo < printed.vlos.size()); // and the table printed it
    CHECK(printed.vlos[vlo].y == Approx(event_y[i]).margin(5e-10));
    ++vlo;
  }
  int entries = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir.path())) entries += e.is_regular_file();
  CHECK(entries == 1);

  SECTION("--every thins the samples, --overwrite replaces the file") {
    const Run again = run(kWalk + kStable + " --steps 4 --every 20 --overwrite -o " + out);
    REQUIRE(again.exit_code == 0);
    const hsize_t thinned = h5::Reader(out).shape("t")[0];
    CHECK(thinned < samples / 15);
    CHECK(thinned > samples / 25);
  }
}

TEST_CASE("The VLO table of walk is that of the scan for the same configurations", "[app][walk]") {
  const ScratchDir dir;
  const std::string scan_path = (dir / "scan.h5").string();
  const Run made = run(kScanGrid +
                       " --energy-min 810 --energy-max 840 --energy-count 3 --alpha-min 1.05 --alpha-max 1.25"
                       " --alpha-count 4 --y0-count 3 --survival-steps 0 -q -o " +
                       scan_path);
  REQUIRE(made.exit_code == 0);
  const ScanFile scan = read_scan_file(scan_path);
  const Grid& g = scan.run.spec.grid;
  const ScanResults& r = scan.results;
  const int strides = scan.run.spec.strides;
  REQUIRE(scan.run.spec.dt == 0.001);
  int completed = 0;
  int failed = 0;
  for (std::int64_t n = 0; n < g.size(); ++n) {
    if (r.status[n] == Status::invalid_energy) continue;
    const GridIndex i = g.unflat(n);
    const std::string configuration = " --energy " + number(g.energy.value(i.energy)) + " --alpha " +
                                      number(g.alpha.value(i.alpha)) + " --y0 " +
                                      number(g.y0(i.alpha, i.y0, scan.run.spec.model.leg_length));
    INFO("configuration " << n << ":" << configuration << ", scan status " << status_name(r.status[n]));
    // --steps 2 ends at the second touchdown, after the first VLO; --steps 3 after the second.
    for (int steps : {2, 3}) {
      const Run walk = run(kWalk + configuration + " --dt 0.001 --steps " + std::to_string(steps));
      REQUIRE(walk.exit_code == 0);
      const WalkOutput w = parse(walk.out);
      REQUIRE(static_cast<int>(w.vlos.size()) == std::min(steps - 1, int{r.strides_completed[n]}));
      for (const VloRow& row : w.vlos) {
        const std::int64_t v = n * (strides + 1) + row.stride;
        CHECK(row.y == Approx(r.y_vlo[v]).margin(5e-10));
        CHECK(row.vy == Approx(r.vy_vlo[v]).margin(5e-10));
        CHECK(row.t == Approx(r.t_vlo[v]).margin(5e-7));
        CHECK(row.step_length == Approx(r.step_length[n * strides + row.stride - 1]).margin(5e-10));
      }
      if (steps == 3 && r.status[n] == Status::ok) {
        CHECK(w.vlos.size() == 2);
        ++completed;
      } else if (steps == 3) {
        // The scan failed before its second VLO: so does the walk, the same way, at the same time.
        CHECK(w.status == status_name(r.status[n]));
        CHECK(w.end_time == Approx(r.t_end[n]).margin(5e-7));
        ++failed;
      }
    }
  }
  CHECK(completed >= 3);
  CHECK(failed >= 3);
}

TEST_CASE("walk names each stride's gait: walking, and running under the flight rules",
          "[app][walk][flight]") {
  const Run walking = run(kWalk + kStable + " --steps 4");
  REQUIRE(walking.exit_code == 0);
  const WalkOutput w = parse(walking.out);
  REQUIRE(w.vlos.size() >= 3);
  for (const VloRow& r : w.vlos) CHECK(r.gait == "walking");
  // The running gait of 5 m/s at alpha = 68 deg, k = 20 kN/m, from near its VLO.
  const Run running = run(
      kWalk + " --rules flight --stiffness 20000 --energy 1784.8 --alpha 1.18682 --y0 0.8956515 --steps 4");
  REQUIRE(running.exit_code == 0);
  const WalkOutput r = parse(running.out);
  CHECK(r.status == "ok");
  REQUIRE(r.vlos.size() >= 3);
  for (const VloRow& row : r.vlos) {
    CHECK(row.gait == "running");
    CHECK(std::fabs(row.y - 0.8956515) < 1e-6); // the fixed point's VLO, stride after stride
  }
  // A start above l0 under the flight rules is a start in flight, at its apex.
  const Run hop = run(kWalk + " --rules flight --energy 950 --alpha 1.3 --y0 1.1 --steps 2");
  CHECK(hop.exit_code == 0);
  CHECK(parse(hop.out).status == "ok");
  // Under the physical rules the same start is refused.
  CHECK(run(kWalk + " --energy 950 --alpha 1.3 --y0 1.1 --steps 2").exit_code != 0);
}

TEST_CASE("walk refuses bad input in one line and touches no file", "[app][walk][bad-input]") {
  const ScratchDir dir;
  const std::string sentinel = (dir / "existing.h5").string();
  write_text(sentinel, "precious");
  const std::string alpha = " --energy 839 --alpha 1.068";
  const struct {
    std::string args;
    std::string says;
  } cases[] = {
      {kStable + " --dt 0", "dt must be positive"},
      {kStable + " --dt -0.001", "dt must be positive"},
      {kStable + " --dt nan", "dt must be positive"},
      {kStable + " --dt fast", "--dt"},
      {" --energy 839 --alpha 0 --y0 0.9", "alpha must lie in (0, pi/2]"},
      {" --energy 839 --alpha 1.6 --y0 0.9", "alpha must lie in (0, pi/2]"},
      {alpha + " --y0 1.01", "start height y must lie in (0, l0]"},
      {alpha + " --y0 0", "start height y must lie in (0, l0]"},
      {alpha + " --y -0.5 --vy 0", "start height y must lie in (0, l0]"},
      {" --energy 700 --alpha 1.068 --y0 0.995", "energy 700 J is below the 781.051 J the start needs"},
      {" --energy 785 --alpha 1.068 --y 0.995 --vy 1", "its potential energy and m vy^2 / 2"},
      {kStable + " --mass 0", "mass must be positive"},
      {kStable + " --stiffness -14000", "stiffness must be positive"},
      {kStable + " --leg-length 0", "leg length must be positive"},
      {kStable + " --steps 0", "steps must be at least 1 and at most"},
      {kStable + " --every 0", "every must be at least 1"},
      {kStable + " --rules fancy", "unknown rule set 'fancy'"},
      {kStable + " --rules running", "unknown rule set 'running'"},
      {alpha + " --y0 0 --rules flight", "start height y must be positive"},
      {kStable + " --bogus 3", "--bogus"},
      {alpha, "Exactly 1 option from [--y0,--y] is required"},
      {alpha + " --y0 0.995 --y 0.995 --vy 0", "excludes"},
      {alpha + " --y 0.995", "--y requires --vy"},
      {" --alpha 1.068 --y0 0.995", "--energy is required"},
  };
  for (const auto& c : cases) {
    const Run r = run(kWalk + c.args + " --overwrite -o " + sentinel);
    INFO("walk" << c.args << " -> exit " << r.exit_code << ", stderr: " << r.err);
    CHECK(r.exit_code != 0);
    CHECK(lines(r.err) == 1);
    CHECK(r.err.rfind("walk: error: ", 0) == 0);
    CHECK(r.err.find(c.says) != std::string::npos);
    CHECK(r.out.empty());
    CHECK(read_text(sentinel) == "precious");
  }

  SECTION("an existing output without --overwrite") {
    const Run r = run(kWalk + kStable + " -o " + sentinel);
    CHECK(r.exit_code != 0);
    CHECK(lines(r.err) == 1);
    CHECK(r.err.find("exists; pass --overwrite") != std::string::npos);
    CHECK(read_text(sentinel) == "precious");
  }
  SECTION("an output directory that does not exist") {
    const Run r = run(kWalk + kStable + " -o " + (dir / "no/such/dir/walk.h5").string());
    CHECK(r.exit_code != 0);
    CHECK(lines(r.err) == 1);
    CHECK(r.err.find("does not exist") != std::string::npos);
  }
}
