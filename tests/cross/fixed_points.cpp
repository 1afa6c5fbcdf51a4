// Fixed points and their eigenvalues by the two integrators: RK4 at the map's dt = 1e-4 s
// against CVODE at tight tolerances.
#include <catch2/catch.hpp>

#include <cmath>

#include <slipwalk/fixed_points.hpp>

#include <slipwalk/io/cvode_walker.hpp>

using namespace slipwalk;

TEST_CASE("RK4 and CVODE find the same fixed points with eigenvalues equal to 1e-5",
          "[cross][cvode][fixed_points]") {
  const Grid grid;
  const CvodeWalkers cvode{{1e-13, 1e-15, 0.01}}; // find_fixed_points' CVODE defaults
  // A stable focus (807 J, alpha_17), an unstable focus (839 J, alpha_6, the seed's "stable"
  // example), an unstable node (812 J, alpha_14, the seed's unstable example), and a node whose
  // VLO lies 0.18 mm above the touchdown height, where the map curves sharply (800 J, alpha_18).
  const struct {
    double energy;
    int alpha;
    double y;
    bool stable;
  } gaits[] = {{807.0, 17, 0.968, true},
               {839.0, 6, 0.994, false},
               {812.0, 14, 0.9557, false},
               {800.0, 18, 0.96876, false}};
  for (const auto& g : gaits) {
    WalkSettings map;
    map.touchdown_angle = grid.alpha.value(g.alpha);
    map.dt = 1e-4;
    const FixedPoint rk4 = refine_fixed_point(map, g.energy, {g.y, 0.0});
    // CVODE's map is smooth only to its tolerance: a larger difference step keeps that noise
    // below the eigenvalues' 1e-5.
    NewtonOptions wide;
    wide.difference_step = 1e-5;
    const FixedPoint cv = refine_fixed_point(map, g.energy, {g.y, 0.0}, wide, cvode);
    INFO("E = " << g.energy << ", alpha_" << g.alpha << ": RK4 y* = " << rk4.z.y << ", lambda "
                << rk4.eig.values[0] << ", " << rk4.eig.values[1] << "; CVODE y* = " << cv.z.y << ", lambda "
                << cv.eig.values[0] << ", " << cv.eig.values[1]);
    REQUIRE(rk4.converged);
    REQUIRE(cv.converged);
    CHECK(std::fabs(rk4.z.y - cv.z.y) < 1e-9);
    CHECK(std::fabs(rk4.z.vy - cv.z.vy) < 1e-9);
    CHECK(rk4.stable == g.stable);
    CHECK(cv.stable == g.stable);
    for (int i = 0; i < 2; ++i) CHECK(std::abs(rk4.eig.values[i] - cv.eig.values[i]) < 1e-5);
  }
}
