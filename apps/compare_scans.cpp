// compare_scans: how two scans of the same grid agree, made by two integrators or rule sets.
#include <cstdio>
#include <string>
#include <vector>

#include <slipwalk/io/error.hpp>
#include <slipwalk/io/scan_compare.hpp>
#include <slipwalk/io/scan_file.hpp>
#include "cli.hpp"
#include "compare_scans_command.hpp"

namespace {

using namespace slipwalk;

std::string describe(const ScanRun& run) {
  return describe(run.integrator, run.spec.dt) + ", " + std::string(rules_name(run.spec.rules)) + " rules";
}

// Statuses against each other as a markdown table, with the statuses neither scan has left out.
void print_statuses(const ScanComparison& c) {
  std::vector<std::size_t> shown;
  for (std::size_t i = 0; i < kFileStatuses.size(); ++i) {
    std::int64_t count = 0;
    for (std::size_t j = 0; j < kFileStatuses.size(); ++j) count += c.statuses[i][j] + c.statuses[j][i];
    if (count > 0) shown.push_back(i);
  }
  std::printf("\n| A \\ B |");
  for (std::size_t j : shown) std::printf(" %s |", std::string(status_name(kFileStatuses[j])).c_str());
  std::printf("\n| --- |");
  for (std::size_t j = 0; j < shown.size(); ++j) std::printf(" ---: |");
  for (std::size_t i : shown) {
    std::printf("\n| %s |", std::string(status_name(kFileStatuses[i])).c_str());
    for (std::size_t j : shown) std::printf(" %lld |", static_cast<long long>(c.statuses[i][j]));
  }
  std::printf("\n");
}

void print_difference(const char* record, const LargestDifference& d) {
  if (d.index < 0) return;
  std::printf("| %s | %.3g | %g | %.6g | %.6g | %d | %.12g | %.12g |\n", record, d.difference, d.energy,
              d.alpha, d.y0, d.entry, d.a, d.b);
}

} // namespace

int main(int argc, char** argv) {
  CompareScansCommand command;
  if (const int code = parse_compare_scans_command(argc, argv, command); code >= 0) return code;
  return run_reporting("compare_scans", [&] {
    const std::string& path_a = command.a;
    const std::string& path_b = command.b;
    const ScanFileReader a(path_a);
    const ScanFileReader b(path_b);
    ScanComparison c;
    try {
      c = compare_scans(a, b);
    } catch (const Error& e) {
      throw Error(path_a + " and " + path_b + ": " + e.what());
    }
    std::printf("compare_scans: A = %s (%s), B = %s (%s)\n", path_a.c_str(), describe(a.run()).c_str(),
                path_b.c_str(), describe(b.run()).c_str());
    std::printf(
        "%lld configurations; status differs in %lld; %lld complete their %d strides in both, and of "
        "those %lld differ in touchdowns survived\n",
        static_cast<long long>(c.configurations), static_cast<long long>(c.status_differs),
        static_cast<long long>(c.both_completed), a.run().spec.strides,
        static_cast<long long>(c.survival_differs));
    print_statuses(c);
    if (c.both_completed == 0) return 0;
    std::printf("\nLargest differences where both complete (entry: VLO, or stride of a step length):\n\n");
    std::printf("| record | largest \\|B - A\\| | E [J] | alpha [rad] | y0 [m] | entry | A | B |\n");
    std::printf("| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n");
    print_difference("y_vlo [m]", c.y_vlo);
    print_difference("vy_vlo [m/s]", c.vy_vlo);
    print_difference("step_length [m]", c.step_length);
    print_difference("t_vlo [s]", c.t_vlo);
    return 0;
  });
}
