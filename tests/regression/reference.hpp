#pragma once
// The regression subset: every 97th configuration of the seed grid (310 of 30000), both rule
// sets; data/regression_seed_subset.csv holds what make_regression_reference printed for it.
#include <cstdint>
#include <cstdio>
#include <string>

#include <slipwalk/scan.hpp>

namespace slipwalk::regression {

inline constexpr std::int64_t kStride = 97;

inline const char* kHeader =
    "rules,index,status,strides,y1,y2,vy1,vy2,t1,t2,step1,step2,energy_error,steps_survived,survival_status";

/// One CSV row of configuration n of a scan with the seed's grid and spec.
inline std::string row(const ScanSpec& spec, const ScanResults& r, std::int64_t n) {
  const double* y = &r.y_vlo[n * 3];
  const double* vy = &r.vy_vlo[n * 3];
  const double* t = &r.t_vlo[n * 3];
  const double* dx = &r.step_length[n * 2];
  char line[512];
  std::snprintf(line, sizeof line,
                "%s,%lld,%d,%d,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%d,%d",
                std::string(rules_name(spec.rules)).c_str(), static_cast<long long>(n), int(r.status[n]),
                int(r.strides_completed[n]), y[1], y[2], vy[1], vy[2], t[1], t[2], dx[0], dx[1],
                r.energy_error[n], int(r.steps_survived[n]), int(r.survival_status[n]));
  return line;
}

} // namespace slipwalk::regression
