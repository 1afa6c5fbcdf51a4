#include "step_size_study_command.hpp"

#include <string>

#include <slipwalk/io/config.hpp>
#include "cli.hpp"

namespace slipwalk {

int parse_step_size_study_command(int argc, const char* const* argv, StepSizeStudyCommand& c) {
  CLI::App app{
      "RK4's error against CVODE at tight tolerances, for dt from 5 ms to 0.1 ms, with events "
      "located and taken at the first step past their guards (the seed's way): the relative "
      "energy change and the error of the height at the last VLO, for the seed's stable and "
      "unstable example gaits. Prints markdown tables.",
      "step_size_study"};
  configure_app(app);
  std::string rules = "physical";
  c.settings.goal.strides = 10;
  app.add_option("--rules", rules, "rule set: physical or seed")->capture_default_str();
  app.add_option("--strides", c.settings.goal.strides, "VLOs to walk to, 1 to 100")->capture_default_str();
  app.add_option("--rtol", c.reference.cvode.relative_tolerance, "the reference's relative tolerance")
      ->capture_default_str();
  app.add_option("--atol", c.reference.cvode.absolute_tolerance,
                 "the reference's absolute tolerance [m, m/s]")
      ->capture_default_str();
  app.add_option("--max-step", c.reference.cvode.max_step, "the reference's largest step [s], 0 for none")
      ->capture_default_str();
  if (const int code = parse_command_line(app, argc, argv); code >= 0) return code;
  return run_reporting("step_size_study", [&] {
    c.settings.rules = parse_rules(rules);
    // The study compares located events with the seed's unlocated ones, which flight has not.
    if (c.settings.rules == Rules::flight) throw Error("step_size_study does not run the flight rules");
    if (const std::string problem = validate(c.reference); !problem.empty()) throw Error(problem);
    if (c.settings.goal.strides < 1 || c.settings.goal.strides > 100) {
      throw Error("strides must be between 1 and 100");
    }
    return -1;
  });
}

} // namespace slipwalk
