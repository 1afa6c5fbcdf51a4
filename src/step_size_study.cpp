#include <slipwalk/io/step_size_study.hpp>

#include <cmath>

namespace slipwalk {
namespace {

template <class AnyWalker>
GaitRun walk(AnyWalker& walker, double energy) {
  const Status status = walker.run();
  return {status, walker.strides(), walker.steps(), (walker.energy() - energy) / energy, walker.state().y};
}

GaitRun walk_cvode(const WalkSettings& settings, const StudyGait& gait, const CvodeOptions& options) {
  CvodeWalker walker(settings, gait.energy, {gait.y0, 0.0}, options);
  return walk(walker, gait.energy);
}

} // namespace

StepSizeStudy step_size_study(const StudyGait& gait, WalkSettings settings, const std::vector<double>& dts,
                              const CvodeOptions& reference) {
  settings.touchdown_angle = gait.touchdown_angle;
  StepSizeStudy study;
  study.reference = walk_cvode(settings, gait, reference);
  CvodeOptions tighter = reference;
  tighter.relative_tolerance /= 10.0;
  tighter.absolute_tolerance /= 10.0;
  study.reference_error = std::fabs(walk_cvode(settings, gait, tighter).y - study.reference.y);
  for (double dt : dts) {
    settings.dt = dt;
    StepSizeRow row{dt, {}, {}};
    settings.locate_events = true;
    Walker located(settings, gait.energy, {gait.y0, 0.0});
    row.located = walk(located, gait.energy);
    settings.locate_events = false;
    Walker unlocated(settings, gait.energy, {gait.y0, 0.0});
    row.unlocated = walk(unlocated, gait.energy);
    study.rows.push_back(row);
  }
  return study;
}

} // namespace slipwalk
