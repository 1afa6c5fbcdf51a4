// The step-size study: located events converge at RK4's order to CVODE; unlocated ones gain
// energy at every step size, the seed's first conclusion.
#include <catch2/catch.hpp>

#include <cmath>

#include <slipwalk/io/step_size_study.hpp>

using namespace slipwalk;

TEST_CASE("Step-size study: located RK4 converges to CVODE and unlocated RK4 gains energy",
          "[cross][cvode][study]") {
  WalkSettings settings;
  settings.goal.strides = 10;
  const CvodeOptions reference{1e-12, 1e-14, 0.01};
  for (const StudyGait& gait : kSeedExampleGaits) {
    const StepSizeStudy study = step_size_study(gait, settings, {2e-3, 1e-3, 5e-4}, reference);
    INFO(gait.name << " gait");
    REQUIRE(study.reference.status == Status::ok);
    CHECK(study.reference_error < 1e-10);
    double error[3];
    for (int i = 0; i < 3; ++i) {
      const StepSizeRow& row = study.rows[i];
      REQUIRE(row.located.status == Status::ok);
      REQUIRE(row.unlocated.status == Status::ok);
      error[i] = std::fabs(row.located.y - study.reference.y);
      const double unlocated_error = std::fabs(row.unlocated.y - study.reference.y);
      INFO("dt " << row.dt << ": located error " << error[i] << " m, dE/E " << row.located.energy_change
                 << "; unlocated error " << unlocated_error << " m, dE/E " << row.unlocated.energy_change);
      CHECK(row.unlocated.energy_change > 1e-7);                                       // a gain, always
      CHECK(row.unlocated.energy_change > 1e3 * std::fabs(row.located.energy_change)); // and no accident
      CHECK(unlocated_error > 100.0 * error[i]);
    }
    // Halving dt cuts the located error by more than 2^3 while it stays above the reference's.
    CHECK(std::log2(error[0] / error[1]) > 3.0);
    CHECK(error[2] < error[1]);
  }
}
