// step_size_study: RK4's energy and VLO errors against CVODE for a range of steps, with events
// located and taken at the first step past their guards, for the seed's two example gaits.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <slipwalk/io/config.hpp>
#include <slipwalk/io/error.hpp>
#include <slipwalk/io/integrators.hpp>
#include <slipwalk/io/step_size_study.hpp>
#include "cli.hpp"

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
  CLI::App app{
      "RK4's error against CVODE at tight tolerances, for dt from 5 ms to 0.1 ms, with events "
      "located and taken at the first step past their guards (the seed's way): the relative "
      "energy change and the error of the height at the last VLO, for the seed's stable and "
      "unstable example gaits. Prints markdown tables.",
      "step_size_study"};
  configure_app(app);
  std::string rules = "physical";
  WalkSettings settings;
  settings.goal.strides = 10;
  Integrator reference{"cvode", {1e-12, 1e-14, 0.01}};
  app.add_option("--rules", rules, "rule set: physical or seed")->capture_default_str();
  app.add_option("--strides", settings.goal.strides, "VLOs to walk to")->capture_default_str();
  app.add_option("--rtol", reference.cvode.relative_tolerance, "the reference's relative tolerance")
      ->capture_default_str();
  app.add_option("--atol", reference.cvode.absolute_tolerance, "the reference's absolute tolerance [m, m/s]")
      ->capture_default_str();
  app.add_option("--max-step", reference.cvode.max_step, "the reference's largest step [s], 0 for none")
      ->capture_default_str();
  if (const int code = parse_command_line(app, argc, argv); code >= 0) return code;
  try {
    settings.rules = parse_rules(rules);
    if (const std::string problem = validate(reference); !problem.empty()) throw Error(problem);
    if (settings.goal.strides < 1 || settings.goal.strides > 100)
      throw Error("strides must be between 1 and 100");
    const std::vector<double> dts{5e-3, 2e-3, 1e-3, 7.5e-4, 5e-4, 2e-4, 1e-4};
    std::printf("step_size_study: RK4 against %s, %s rules, %d strides from the VLO\n",
                describe(reference, 0.0).c_str(), rules.c_str(), settings.goal.strides);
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
  } catch (const Error& e) {
    std::fprintf(stderr, "step_size_study: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
