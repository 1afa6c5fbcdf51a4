#include "compare_scans_command.hpp"

#include "cli.hpp"

namespace slipwalk {

int parse_compare_scans_command(int argc, const char* const* argv, CompareScansCommand& command) {
  CLI::App app{
      "Compare two scan files of the same grid (from scan_grid with two integrators, rule sets or "
      "steps): their statuses against each other, and the largest differences of the VLO records "
      "where both complete their strides.",
      "compare_scans"};
  configure_app(app);
  app.add_option("A", command.a, "the first scan file")->required();
  app.add_option("B", command.b, "the second scan file")->required();
  return parse_command_line(app, argc, argv);
}

} // namespace slipwalk
