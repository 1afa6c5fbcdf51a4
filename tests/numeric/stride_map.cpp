// The stride map's fixed points: the defining identities, the Jacobian's independence of its
// difference step, and the dynamics near a stable gait.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include <slipwalk/fixed_points.hpp>

using namespace slipwalk;

namespace {

// A stable gait of the seed grid (E = 807 J, alpha_17 = 1.29852 rad, y* near 0.968) and an
// (E, alpha) with an asymmetric one (812 J, alpha_14).
const Grid kGrid;

WalkSettings map_at(int alpha_index) {
  WalkSettings s;
  s.touchdown_angle = kGrid.alpha.value(alpha_index);
  s.dt = 1e-4;
  return s;
}

const FixedPoint& stable_gait() {
  static const FixedPoint fp = refine_fixed_point(map_at(17), 807.0, {0.968, 0.0});
  return fp;
}

double distance(VloState a, VloState b) { return std::hypot(a.y - b.y, a.vy - b.vy); }

} // namespace

TEST_CASE("A refined fixed point satisfies P(z*) = z* to 1e-10", "[numeric][fixed_points]") {
  const FixedPoint& fp = stable_gait();
  REQUIRE(fp.converged);
  const Stride p = stride(map_at(17), 807.0, fp.z);
  REQUIRE(p.status == Status::ok);
  CHECK(std::fabs(p.next.y - fp.z.y) < 1e-10);
  CHECK(std::fabs(p.next.vy - fp.z.vy) < 1e-10);
  CHECK(fp.residual < 1e-10);
  CHECK(fp.stable);
  CHECK(fp.eig.max_modulus < 1.0);
  CHECK(fp.speed == Approx(fp.step_length / fp.step_time));
}

TEST_CASE("The eigenpairs satisfy J v = lambda v", "[numeric][fixed_points]") {
  const FixedPoint& fp = stable_gait();
  REQUIRE(fp.eig.ok);
  const Eigen::Matrix2cd j = fp.jacobian.cast<std::complex<double>>();
  for (int i = 0; i < 2; ++i) {
    const Eigen::Vector2cd v = fp.eig.vectors.col(i);
    CHECK((j * v - fp.eig.values[i] * v).norm() < 1e-12 * v.norm() * (1.0 + j.norm()));
  }
  CHECK(std::abs(fp.eig.values[0] * fp.eig.values[1] - fp.jacobian.determinant()) < 1e-12);
}

TEST_CASE("The eigenvalues do not move when the difference step changes tenfold", "[numeric][fixed_points]") {
  // The stable gait, and one whose VLO lies 0.18 mm above the touchdown height (800 J,
  // alpha_18), where the map curves so sharply that plain central differences at h = 1e-5 and
  // 1e-6 differ by 8e-4: the eigenvalues come from their Richardson extrapolation.
  const struct {
    double energy;
    int alpha;
    double y;
  } gaits[] = {{807.0, 17, 0.968}, {800.0, 18, 0.96876}};
  for (const auto& g : gaits) {
    NewtonOptions coarse;
    coarse.jacobian = JacobianMethod::differences;
    coarse.difference_step = 1e-5;
    NewtonOptions fine = coarse;
    fine.difference_step = 1e-6;
    const FixedPoint a = refine_fixed_point(map_at(g.alpha), g.energy, {g.y, 0.0}, coarse);
    const FixedPoint b = refine_fixed_point(map_at(g.alpha), g.energy, {g.y, 0.0}, fine);
    REQUIRE(a.converged);
    REQUIRE(b.converged);
    for (int i = 0; i < 2; ++i) {
      INFO("E = " << g.energy << ": h = 1e-5: " << a.eig.values[i] << ", h = 1e-6: " << b.eig.values[i]);
      CHECK(std::abs(a.eig.values[i] - b.eig.values[i]) < 1e-5);
    }
  }
}

TEST_CASE("Near a stable gait a walk approaches it at the rate of the largest eigenvalue modulus",
          "[numeric][fixed_points]") {
  const FixedPoint& fp = stable_gait();
  REQUIRE(fp.stable);
  // One walk of 24 strides from a VLO 1 mm above the gait's, recording each VLO.
  WalkSettings settings = map_at(17);
  settings.goal.strides = 24;
  struct Vlos {
    std::vector<VloState> z;
    void on_event(const Walker&, const Event& e) {
      if (e.kind == EventKind::vlo) z.push_back({e.state.y, e.state.vy});
    }
  } vlos;
  Walker walker(settings, 807.0, {fp.z.y + 1e-3, fp.z.vy});
  REQUIRE(walker.run(vlos) == Status::ok);
  // log |z_n - z*| against n: least squares over strides 4..24, slope = log of the rate.
  double sn = 0, sl = 0, snn = 0, snl = 0;
  int count = 0;
  for (std::size_t n = 4; n <= vlos.z.size(); ++n) {
    const double l = std::log(distance(vlos.z[n - 1], fp.z));
    sn += n;
    sl += l;
    snn += double(n) * n;
    snl += n * l;
    ++count;
  }
  const double rate = std::exp((count * snl - sn * sl) / (count * snn - sn * sn));
  INFO("observed contraction per stride " << rate << ", largest |lambda| " << fp.eig.max_modulus);
  CHECK(rate == Approx(fp.eig.max_modulus).margin(0.03));
  CHECK(distance(vlos.z.back(), fp.z) < 0.05 * 1e-3);
}

TEST_CASE("Point mode finds symmetric and asymmetric gaits and each is a fixed point",
          "[numeric][fixed_points][heavy]") {
  const WalkSettings settings = map_at(14);
  const std::vector<FixedPoint> gaits = fixed_points_at(settings, 812.0);
  REQUIRE(gaits.size() >= 2);
  int asymmetric = 0;
  for (const FixedPoint& g : gaits) {
    const Stride p = stride(settings, 812.0, g.z);
    CHECK(distance(p.next, g.z) < 2e-10);
    asymmetric += std::fabs(g.z.vy) > 1e-3;
  }
  CHECK(asymmetric >= 1);
  for (std::size_t i = 1; i < gaits.size(); ++i) CHECK(!same_gait(gaits[i - 1], gaits[i]));
}

TEST_CASE("A fixed point found in point mode is found from a scan with a nearby configuration",
          "[numeric][fixed_points][heavy]") {
  const FixedPoint& fp = stable_gait();
  const std::vector<FixedPoint> at_point = fixed_points_at(map_at(17), 807.0);
  const auto same_z = [&](const FixedPoint& g) { return distance(g.z, fp.z) < 1e-8; };
  REQUIRE(std::count_if(at_point.begin(), at_point.end(), same_z) == 1);

  ScanSpec spec;
  spec.grid.energy = {807.0, 808.0, 1};
  spec.grid.alpha = {kGrid.alpha.value(17), kGrid.alpha.value(18), 1};
  spec.grid.y0_fraction = {0.0, 0.4, 40}; // y* is at a fraction 0.14 of [l0 sin(alpha), l0]
  spec.survival_steps = 0;
  ScanResults r(spec);
  REQUIRE(run_scan(spec, 0, spec.grid.size(), r));
  const ScanFixedPoints from_scan = fixed_points_from_scan(spec, r, 1e-4);
  CHECK(!from_scan.candidates.empty());
  CHECK(std::count_if(from_scan.gaits.begin(), from_scan.gaits.end(), same_z) == 1);
}

TEST_CASE("Each column of dP/dp predicts P at a parameter moved well beyond the difference step",
          "[numeric][stride_map]") {
  // First-order Taylor: |P(p + delta) - P(p) - dP/dp delta| = O(delta^2). At delta = 1e-4 of
  // each parameter's scale, a hundred times the difference step, a wrong column (a sign, a
  // factor, another parameter's) misses by about the change itself, a right one by 0.3 % of it
  // (the map curves most in E, m and g, through vx = sqrt(2 (E - V) / m)).
  const WalkSettings settings = map_at(17);
  const double energy = 807.0;
  const VloState z = stable_gait().z;
  ParameterSet all;
  all.set();
  const StrideDerivatives d = stride_derivatives(settings, energy, z, all);
  REQUIRE(d.ok);
  for (Parameter p : kParameters) {
    const double delta = 1e-4 * std::max(std::fabs(parameter_value(settings, energy, p)), 1.0);
    WalkSettings moved = settings;
    double moved_energy = energy;
    set_parameter(moved, moved_energy, p, parameter_value(settings, energy, p) + delta);
    const Stride q = stride(moved, moved_energy, z);
    REQUIRE(q.status == Status::ok);
    const Eigen::Vector2d predicted =
        Eigen::Vector2d(d.stride.next.y, d.stride.next.vy) + d.dp.col(index_of(p)) * delta;
    const double error = (Eigen::Vector2d(q.next.y, q.next.vy) - predicted).norm();
    const double change =
        (Eigen::Vector2d(q.next.y, q.next.vy) - Eigen::Vector2d(d.stride.next.y, d.stride.next.vy)).norm();
    INFO(parameter_name(p) << ": dP/dp " << d.dp.col(index_of(p)).transpose() << ", change " << change
                           << ", Taylor error " << error);
    CHECK(change > 0.0);
    CHECK(error < 1e-2 * change);
  }
}

TEST_CASE("Newton's strides in lockstep lanes give each start exactly its own run's result",
          "[numeric][fixed_points][lockstep]") {
  // Starts over the grid of point mode at (812 J, alpha_14): some converge to its symmetric and
  // asymmetric gaits, some leave the walking region at once, some stall; batched, each must
  // end where refine_fixed_point ends from it alone, bit for bit.
  const WalkSettings map = map_at(14);
  PointSearch grid;
  grid.start_heights = 6;
  grid.start_velocities = 5;
  grid.max_vy = 0.4;
  const std::vector<VloState> starts = grid_starts(map, grid);
  const std::vector<double> energies(starts.size(), 812.0);
  const std::vector<FixedPoint> batched = detail::refine_all(
      starts, energies, [&](std::int64_t) { return map; }, NewtonOptions{}, Rk4Walkers{}, {});
  int converged = 0;
  int failed = 0;
  for (std::size_t i = 0; i < starts.size(); ++i) {
    INFO("start " << i << ": (" << starts[i].y << ", " << starts[i].vy << ")");
    const FixedPoint alone = refine_fixed_point(map, 812.0, starts[i]);
    CHECK(batched[i].converged == alone.converged);
    CHECK(batched[i].status == alone.status);
    CHECK(batched[i].iterations == alone.iterations);
    CHECK(batched[i].z.y == alone.z.y);
    CHECK(batched[i].z.vy == alone.z.vy);
    CHECK(batched[i].residual == alone.residual);
    CHECK(batched[i].jacobian == alone.jacobian);
    converged += alone.converged;
    failed += alone.status != Status::ok;
  }
  // The starts exercise every way a run can end.
  CHECK(converged > 0);
  CHECK(failed > 0);
  CHECK(converged + failed < static_cast<int>(starts.size()));
}

namespace {
/// The stance leg's longest at the ends of the steps of a run before its first touchdown (after
/// it, the new leg starts l0 long).
struct LongestBeforeTouchdown {
  double longest = 0.0;
  bool touched_down = false;
  void on_event(const Walker&, const Event& e) {
    touched_down = touched_down || e.kind == EventKind::touchdown;
  }
  void on_step(const Walker& w) {
    const State<>& s = w.state();
    if (!touched_down) longest = std::max(longest, std::hypot(s.x - w.lead_toe(), s.y));
  }
};
} // namespace

TEST_CASE("The leading leg's longest within a stride is located between step ends to O(dt^4)",
          "[numeric][stride_map]") {
  // At 830 J the asymmetric gaits rise fast through the VLO (vy* = 0.63 m/s), and the stance
  // leg grows to within 1e-10 m of l0 about 0.1 s later, before the touchdown, at the end of
  // their family (alpha = 1.2975358, y* = 0.9611149): a little higher, the stride fails with
  // flight. From 1e-5 m lower, the leg stays some 3e-6 m short of l0.
  WalkSettings s;
  s.touchdown_angle = 1.297535787;
  s.dt = 1e-4;
  const VloState z{0.9611049305, 0.6340786083};
  const double located = longest_lead(s, 830.0, z);
  // Step ends of a run with dt = 1e-6 sample the maximum, which lies before the touchdown, to
  // about (1e-6)^2 |l''| / 8, some 1e-12.
  WalkSettings fine = s;
  fine.dt = 1e-6;
  fine.goal = {1, 0};
  LongestBeforeTouchdown sampled;
  Walker w(fine, 830.0, z);
  REQUIRE(w.run(sampled) == Status::ok);
  INFO("located " << located << ", sampled at dt = 1e-6 " << sampled.longest);
  CHECK(std::fabs(located - sampled.longest) < 1e-10);
  CHECK(located < 1.0);
  CHECK(located > 1.0 - 1e-5);
  // The guard it approaches: 1e-4 m higher at the VLO, the leg passes l0 and the stride fails.
  CHECK(stride(s, 830.0, z).status == Status::ok);
  CHECK(stride(s, 830.0, {z.y + 1e-4, z.vy}).status == Status::flight);
  // The stable symmetric gait at 807 J: its leg is longest at its VLO, y* long (a maximum
  // located just before the next VLO, where vy is 0 to rounding, is that one).
  const double y = stable_gait().z.y;
  INFO("y* = " << y);
  CHECK(std::max(longest_lead(map_at(17), 807.0, stable_gait().z), y) - y < 1e-9);
}
