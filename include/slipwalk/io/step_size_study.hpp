#pragma once
/// \file
/// The step-size study behind the seed's first conclusion ("picking the right Runge-Kutta
/// timestep was important, otherwise the system would gain energy"): a gait walked with RK4 at
/// a range of steps, its events located or taken at the first step past their guards, against
/// CVODE at tight tolerances.
#include <array>
#include <vector>

#include <slipwalk/walker.hpp>

#include <slipwalk/io/cvode_walker.hpp>

namespace slipwalk {

/// A start of the study: a VLO of the given energy, touchdown angle and height, vy = 0.
struct StudyGait {
  const char* name;
  double energy;          ///< [J]
  double touchdown_angle; ///< [rad]
  double y0;              ///< [m]
};

/// The seed report's two example gaits.
inline constexpr std::array<StudyGait, 2> kSeedExampleGaits{
    {{"stable", 839.0, 1.068, 0.995}, {"unstable", 812.0, 1.236, 0.953}}};

/// How one walk of a gait ended.
struct GaitRun {
  Status status;
  int strides;          ///< VLOs reached
  int steps;            ///< touchdowns
  double energy_change; ///< (E - E0) / E0 where the run ended: positive for a gain
  double y;             ///< height where the run ended [m]: the last VLO if it completed
};

struct StepSizeRow {
  double dt; ///< [s]
  GaitRun located;
  GaitRun unlocated; ///< events taken at the end of the first step past their guards
};

struct StepSizeStudy {
  GaitRun reference;      ///< CVODE at the reference options
  double reference_error; ///< |y - y with tolerances ten times tighter| [m]: its own error, roughly
  std::vector<StepSizeRow> rows;
};

/// Walks `gait` for `settings.goal` with RK4 at each of `dts` [s], events located and not, and
/// with CVODE at `reference`. `settings` gives the model, rules and goal; its touchdown angle
/// and dt are the gait's and the row's.
StepSizeStudy step_size_study(const StudyGait& gait, WalkSettings settings, const std::vector<double>& dts,
                              const CvodeOptions& reference);

} // namespace slipwalk
