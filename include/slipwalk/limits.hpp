#pragma once
/// \file
/// The ranges every run's steps and stride-time limit must lie in, so that no run is endless.
///
/// A stride of the walker lasts 0.5 to 1 s. At the smallest step, 1e-6 s, it is about a million
/// RK4 steps (some 20 ms of one core); below it a walk, a scan or a stride map would run for
/// hours or forever. Above the largest, 1e-2 s, fewer than 50 steps make a stride and RK4's error
/// swamps the gait. A run with no VLO for the stride-time limit ends in `timeout`: below 0.1 s
/// no stride could complete, far above a stride's length it only makes failing runs slower.
#include <cmath>
#include <cstdio>
#include <string>
#include <string_view>

namespace slipwalk {

inline constexpr double kMinTimeStep = 1e-6;    ///< smallest integration step [s]
inline constexpr double kMaxTimeStep = 1e-2;    ///< largest RK4 step [s]
inline constexpr double kMinStrideTime = 0.1;   ///< smallest max_stride_time [s]
inline constexpr double kMaxStrideTime = 100.0; ///< largest max_stride_time [s]
/// The most OpenMP threads a run starts: far more than today's machines have cores, and few
/// enough that libgomp can start them (it crashes at 100000).
inline constexpr int kMaxThreads = 1024;

/// "<what> must lie in [low, high] <units>, got <value>" if `value` is outside [low, high],
/// "<what> must be positive and finite" if it is not, or an empty string.
inline std::string check_range(double value, double low, double high, std::string_view what,
                               std::string_view units) {
  if (!(value > 0.0 && std::isfinite(value))) return std::string(what) + " must be positive and finite";
  if (value >= low && value <= high) return {};
  char text[160];
  std::snprintf(text, sizeof text, "%.*s must lie in [%g, %g]%s%.*s, got %g", static_cast<int>(what.size()),
                what.data(), low, high, units.empty() ? "" : " ", static_cast<int>(units.size()),
                units.data(), value);
  return text;
}

} // namespace slipwalk
