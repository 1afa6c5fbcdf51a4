// The CVODE walker against analytic results, and the RK4 walker against CVODE on the seed grid.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include <slipwalk/grid.hpp>
#include <slipwalk/scan.hpp>

#include <slipwalk/io/cvode_walker.hpp>
#include "../numeric/vertical_bounce.hpp"
#include "../regression/reference.hpp"
#include "../regression/same_results.hpp"

using namespace slipwalk;

namespace {

struct FirstTouchdown {
  double t = -1.0;
  void on_event(const CvodeWalker&, const Event& e) {
    if (e.kind == EventKind::touchdown && t < 0.0) t = e.t;
  }
};

struct TouchdownLegs {
  std::vector<double> excess; ///< |l_new - l0| at each touchdown [m]
  std::vector<double> jump;   ///< |E after - E before| / E at each touchdown
  void on_event(const CvodeWalker& w, const Event& e) {
    if (e.kind != EventKind::touchdown) return;
    const ModelParameters& p = w.settings().model;
    const auto length = [&](double toe) { return std::hypot(e.state.x - toe, e.state.y); };
    const double before = mechanical_energy(p, e.state) + spring_energy(p, length(w.trail_toe()));
    excess.push_back(std::fabs(length(w.lead_toe()) - p.leg_length));
    jump.push_back(std::fabs(w.energy() - before) / before);
  }
};

} // namespace

TEST_CASE("The CVODE touchdown on the vertical bounce matches the analytic crossing to its tolerance",
          "[cross][cvode][events]") {
  const testing::VerticalBounce bounce = testing::vertical_bounce();
  const double analytic = bounce.touchdown_time;
  for (double rtol : {1e-8, 1e-10, 1e-12}) {
    CvodeOptions options;
    options.relative_tolerance = rtol;
    options.absolute_tolerance = 1e-2 * rtol;
    CvodeWalker walker(bounce.settings, bounce.energy, {bounce.y0, 0.0}, options);
    FirstTouchdown touchdown;
    CHECK(walker.run(touchdown) == Status::ok);
    INFO("rtol " << rtol << ": located " << touchdown.t << " s, analytic " << analytic << " s");
    CHECK(std::fabs(touchdown.t - analytic) < 10.0 * rtol * analytic);
  }
}

TEST_CASE("CVODE touchdowns place a leg of length l0: no energy jumps", "[cross][cvode][energy]") {
  WalkSettings settings; // the seed's stable example gait
  settings.touchdown_angle = 1.068;
  settings.goal.steps = 10;
  CvodeWalker walker(settings, 839.0, {0.995, 0.0});
  TouchdownLegs legs;
  REQUIRE(walker.run(legs) == Status::ok);
  REQUIRE(legs.excess.size() == 10);
  for (double excess : legs.excess) CHECK(excess < 1e-9);
  for (double jump : legs.jump) CHECK(jump < 1e-14);
  CHECK(walker.max_energy_error() < 1e-8); // to the tolerances, over ten steps
}

TEST_CASE("RK4 at dt = 1 ms and CVODE agree on a spread of the seed grid under both rule sets",
          "[cross][cvode][scan]") {
  // The regression subset: every 97th configuration, fixed before this comparison. The full
  // seed scans differ in a few configurations, all grazing events (README); none is in it.
  for (Rules rules : {Rules::physical, Rules::seed}) {
    ScanSpec spec;
    spec.rules = rules;
    ScanResults rk4(spec);
    ScanResults cvode(spec);
    int completed = 0;
    double largest_y = 0.0;
    double largest_step = 0.0;
    for (std::int64_t n = 0; n < spec.grid.size(); n += regression::kStride) {
      run_configuration(spec, n, rk4);
      run_configuration(spec, n, cvode, CvodeWalkers{});
      INFO("rules " << rules_name(rules) << ", configuration " << n);
      REQUIRE(rk4.status[n] == cvode.status[n]);
      CHECK(rk4.steps_survived[n] == cvode.steps_survived[n]);
      if (rk4.status[n] != Status::ok) continue;
      ++completed;
      for (int k = 1; k <= spec.strides; ++k) {
        const std::int64_t vlo = n * (spec.strides + 1) + k;
        const std::int64_t step = n * spec.strides + k - 1;
        largest_y = std::max(largest_y, std::fabs(rk4.y_vlo[vlo] - cvode.y_vlo[vlo]));
        largest_step = std::max(largest_step, std::fabs(rk4.step_length[step] - cvode.step_length[step]));
      }
    }
    INFO("rules " << rules_name(rules) << ": " << completed << " completed; largest differences: y_vlo "
                  << largest_y << " m, step length " << largest_step << " m");
    CHECK(completed > 50);
    CHECK(largest_y < 1e-5);
    CHECK(largest_step < 1e-5);
  }
}

TEST_CASE("RK4 and CVODE agree on running strides of the flight rules, flights solved alike",
          "[cross][cvode][flight]") {
  // Near the running gait of 5 m/s at alpha = 68 deg, k = 20 kN/m: the stances integrated by
  // each, the flights between them by the same exact solution.
  WalkSettings s;
  s.model.stiffness = 20000.0;
  s.touchdown_angle = 1.18682;
  s.rules = Rules::flight;
  s.dt = 1e-4;
  s.goal = {4, 0};
  const double energy = 1784.8;
  for (const VloState z : {VloState{0.9, 0.0}, VloState{0.88, 0.05}}) {
    Walker rk4(s, energy, z);
    CvodeWalker cvode(s, energy, z, CvodeOptions{1e-12, 1e-12, 0.01});
    REQUIRE(rk4.run() == Status::ok);
    REQUIRE(cvode.run() == Status::ok);
    CHECK(rk4.steps() == cvode.steps());
    CHECK(std::fabs(rk4.time() - cvode.time()) < 1e-8);
    CHECK(std::fabs(rk4.state().y - cvode.state().y) < 1e-8);
    CHECK(std::fabs(rk4.state().vy - cvode.state().vy) < 1e-8);
    CHECK(std::fabs(rk4.state().x - cvode.state().x) < 1e-8);
  }
}

TEST_CASE("A grazing flight that default CVODE steps pass over is seen with the RK4 step",
          "[cross][cvode][grazing]") {
  // E = 822 J, alpha_11, y0_7 of the seed grid: the stance leg extends past l0 by about 7 um for
  // 2.4 ms before the first touchdown of the second stride. RK4 sees it at any dt; CVODE's 4.6 ms
  // step there passes over it unless its step is capped at RK4's.
  const Grid grid;
  WalkSettings settings;
  settings.touchdown_angle = grid.alpha.value(11);
  settings.goal.strides = 2;
  const double energy = grid.energy.value(22);
  const double y0 = grid.y0(11, 7, settings.model.leg_length);
  for (double dt : {1e-3, 1e-4, 1e-5}) {
    settings.dt = dt;
    Walker rk4(settings, energy, {y0, 0.0});
    CHECK(rk4.run() == Status::flight);
  }
  CvodeOptions capped;
  capped.max_step = 1e-3;
  CvodeWalker cvode(settings, energy, {y0, 0.0}, capped);
  CHECK(cvode.run() == Status::flight);
}

TEST_CASE("CVODE scan results are bitwise equal for 1 and 2 threads", "[cross][cvode][threads]") {
  // Each thread has its own SUNDIALS context; a walker's result must not depend on which.
  ScanSpec spec;
  spec.grid.energy = {805.0, 835.0, 4};
  spec.grid.alpha = {1.0, 1.3, 6};
  spec.grid.y0_fraction = {0.0, 1.0, 5};
  ScanResults one(spec);
  ScanResults two(spec);
  REQUIRE(run_scan(spec, 0, spec.grid.size(), one, {1, {}}, CvodeWalkers{}));
  REQUIRE(run_scan(spec, 0, spec.grid.size(), two, {2, {}}, CvodeWalkers{}));
  testing::check_same_results(one, two);
  CHECK(summarize(spec, one).completed > 0);
}
