// step_size_study: RK4's energy and VLO errors against CVODE for a range of steps, with events
// located and taken at the first step past their guards, for the seed's two example gaits.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <slipwalk/io/error.hpp>
#include <slipwalk/io/integrators.hpp>
#include <slipwalk/io/step_size_study.hpp>
#include "cli.hpp"
#include "step_size_study_command.hpp"

namespace {

using namespace slipwalk;

// Where a run completed its strides: its distance to the reference's last VLO; else how it ended.
std::string y_error(const GaitRun& run, const GaitRun& reference) {
  char text[64];
  if (run.status != Status::ok) {
    std::snprintf(text, sizeof text, "%s after %d steps", std::string(status_name(run.status)).c_str(),
                  run.steps);
  } else if (reference.status != Status::ok) {
    std::snprintf(text, sizeof text, "(no reference)");
  } else {
    std::snprintf(text, sizeof text, "%.1e", std::fabs(run.y - reference.y));
  }
  return text;
}

} // namespace

int main(int argc, char** argv) {
  StepSizeStudyCommand command;
  if (const int code = parse_step_size_study_command(argc, argv, command); code >= 0) return code;
  return run_reporting("step_size_study", [&] {
    const WalkSettings& settings = command.settings;
    const Integrator& reference = command.reference;
    const std::vector<double> dts{5e-3, 2e-3, 1e-3, 7.5e-4, 5e-4, 2e-4, 1e-4};
    std::printf("step_size_study: RK4 against %s, %s rules, %d strides from the VLO\n",
                describe(reference, 0.0).c_str(), std::string(rules_name(settings.rules)).c_str(),
                settings.goal.strides);
    for (const StudyGait& gait : kSeedExampleGaits) {
      const StepSizeStudy study = step_size_study(gait, settings, dts, reference.cvode);
      const GaitRun& r = study.reference;
      std::printf(
          "\n%s gait, E = %g J, alpha = %g rad, y0 = %g m. CVODE: %s after %d steps, y = %.12f m, "
          "dE/E = %+.1e (its own error in y, from tolerances ten times tighter: %.0e m)\n\n",
          gait.name, gait.energy, gait.touchdown_angle, gait.y0, std::string(status_name(r.status)).c_str(),
          r.steps, r.y, r.energy_change, study.reference_error);
      std::printf(
          "| dt [s] | located: dE/E | located: \\|y - y_CVODE\\| [m] | unlocated: dE/E | unlocated: "
          "\\|y - y_CVODE\\| [m] |\n| ---: | ---: | ---: | ---: | ---: |\n");
      for (const StepSizeRow& row : study.rows) {
        std::printf("| %g | %+.1e | %s | %+.1e | %s |\n", row.dt, row.located.energy_change,
                    y_error(row.located, r).c_str(), row.unlocated.energy_change,
                    y_error(row.unlocated, r).c_str());
      }
    }
    return 0;
  });
}
