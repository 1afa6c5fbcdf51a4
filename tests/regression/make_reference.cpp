// Prints the regression subset's reference values (data/regression_seed_subset.csv) to stdout.
// Regenerate only for a deliberate change of results, and say why in the commit.
#include <cstdio>

#include "reference.hpp"

int main() {
  using namespace slipwalk;
  std::puts(regression::kHeader);
  for (Rules rules : {Rules::physical, Rules::seed}) {
    ScanSpec spec;
    spec.rules = rules;
    ScanResults r(spec);
    for (std::int64_t n = 0; n < spec.grid.size(); n += regression::kStride) {
      run_configuration(spec, n, r);
      std::puts(regression::row(spec, r, n).c_str());
    }
  }
}
