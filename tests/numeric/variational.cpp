// The variational Jacobian of the stride map against Richardson-extrapolated central
// differences: at every fixed point of the seed scan for dP/dz, and for dP/dp in every
// parameter at gaits of both kinds.
#include <catch2/catch.hpp>

#include <cmath>

#include <slipwalk/fixed_points.hpp>

using namespace slipwalk;

namespace {

const ScanFixedPoints& seed_scan_gaits() {
  static const ScanFixedPoints found = [] {
    const ScanSpec spec;
    ScanResults r(spec);
    run_scan(spec, 0, spec.grid.size(), r);
    return fixed_points_from_scan(spec, r, 1e-4);
  }();
  return found;
}

WalkSettings map_at(double alpha) {
  WalkSettings s;
  s.touchdown_angle = alpha;
  s.dt = 1e-4;
  return s;
}

} // namespace

TEST_CASE("dP/dz by the variational equations equals the differences' at every seed-scan gait",
          "[numeric][variational][heavy]") {
  const ScanFixedPoints& found = seed_scan_gaits();
  REQUIRE(found.gaits.size() > 100);
  double largest = 0.0;
  for (const FixedPoint& g : found.gaits) {
    const WalkSettings settings = map_at(g.alpha);
    const StrideDerivatives exact = stride_derivatives(settings, g.energy, g.z);
    const StrideDerivatives differences =
        stride_derivatives(settings, g.energy, g.z, {}, {JacobianMethod::differences, 1e-6});
    REQUIRE(exact.ok);
    REQUIRE(differences.ok);
    // The same stride: the tangent does not touch the state's arithmetic.
    CHECK(exact.stride.next.y == differences.stride.next.y);
    CHECK(exact.stride.next.vy == differences.stride.next.vy);
    const double error = (exact.dz - differences.dz).cwiseAbs().maxCoeff();
    largest = std::max(largest, error);
    INFO("E = " << g.energy << ", alpha = " << g.alpha << ", y* = " << g.z.y << ": variational\n"
                << exact.dz << "\ndifferences\n"
                << differences.dz);
    CHECK(error < 1e-6);
  }
  INFO("largest difference " << largest);
  CHECK(largest > 0.0); // two computations, not one
}

TEST_CASE("dP/dp by the variational equations equals the differences' for every parameter",
          "[numeric][variational][heavy]") {
  // A stable symmetric gait (807 J, alpha_17) and an asymmetric one (812 J, alpha_14), found
  // from the seed scan, at which every column of dP/dp is compared.
  const ScanFixedPoints& found = seed_scan_gaits();
  int symmetric = 0;
  int asymmetric = 0;
  ParameterSet all;
  all.set();
  for (const FixedPoint& g : found.gaits) {
    const bool is_symmetric = std::fabs(g.z.vy) < 1e-9;
    if ((is_symmetric ? symmetric : asymmetric) >= 3) continue;
    ++(is_symmetric ? symmetric : asymmetric);
    const WalkSettings settings = map_at(g.alpha);
    const StrideDerivatives exact = stride_derivatives(settings, g.energy, g.z, all);
    const StrideDerivatives differences =
        stride_derivatives(settings, g.energy, g.z, all, {JacobianMethod::differences, 1e-6});
    REQUIRE(exact.ok);
    REQUIRE(differences.ok);
    for (Parameter p : kParameters) {
      const Eigen::Vector2d a = exact.dp.col(index_of(p));
      const Eigen::Vector2d b = differences.dp.col(index_of(p));
      INFO(parameter_name(p) << " at E = " << g.energy << ", alpha = " << g.alpha << ": variational "
                             << a.transpose() << ", differences " << b.transpose());
      CHECK((a - b).cwiseAbs().maxCoeff() < 1e-6 * std::max(1.0, b.cwiseAbs().maxCoeff()));
    }
    // One parameter alone gives the same column as all of them.
    ParameterSet alpha;
    alpha.set(index_of(Parameter::alpha));
    const StrideDerivatives one = stride_derivatives(settings, g.energy, g.z, alpha);
    CHECK(one.dp.col(index_of(Parameter::alpha)).isApprox(exact.dp.col(index_of(Parameter::alpha)), 1e-12));
    CHECK(one.dp.col(index_of(Parameter::energy)).isZero());
  }
  CHECK(symmetric == 3);
  CHECK(asymmetric >= 1);
}
