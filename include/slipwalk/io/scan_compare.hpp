#pragma once
/// \file
/// Comparing two scans of the same grid, as made by two integrators or two rule sets: how their
/// outcomes agree, and how far apart their VLO records are where both complete their strides.
#include <array>
#include <cstdint>
#include <limits>

#include <slipwalk/scan.hpp>

#include <slipwalk/io/scan_file.hpp>

namespace slipwalk {

/// The largest difference of one VLO record between two scans, and where it is.
struct LargestDifference {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  double difference = 0.0; ///< |b - a| [the record's unit]
  std::int64_t index = -1; ///< flat index of its configuration; -1 where none was compared
  int entry = 0;           ///< its VLO number (1..strides), or stride number for step lengths
  double energy = kNaN;    ///< E of its configuration [J]
  double alpha = kNaN;     ///< [rad]
  double y0 = kNaN;        ///< [m]
  double a = kNaN;         ///< the value in scan A
  double b = kNaN;         ///< the value in scan B
};

struct ScanComparison {
  using StatusCounts = std::array<std::int64_t, kFileStatuses.size()>;
  /// statuses[i][j]: configurations with status kFileStatuses[i] in A and kFileStatuses[j] in B.
  std::array<StatusCounts, kFileStatuses.size()> statuses{};
  std::int64_t configurations = 0;
  std::int64_t status_differs = 0;
  std::int64_t both_completed = 0;   ///< status ok in both
  std::int64_t survival_differs = 0; ///< of those, touchdowns survived differ
  LargestDifference y_vlo;           ///< [m]
  LargestDifference vy_vlo;          ///< [m/s]
  LargestDifference step_length;     ///< [m]
  LargestDifference t_vlo;           ///< [s]
};

/// A comparison of scan B against scan A made a range of configurations at a time, so that
/// neither scan need be in memory whole.
class ScanComparer {
 public:
  /// Throws Error unless both have the same grid, model and number of strides (their rules,
  /// integrators and steps may differ).
  ScanComparer(const ScanSpec& a, const ScanSpec& b);
  /// Takes in the same configurations of both (a.first == b.first, a.size == b.size).
  void add(const ScanResults& a, const ScanResults& b);
  /// The comparison of what add() took in.
  ScanComparison result() const;

 private:
  ScanSpec spec_;
  ScanComparison c_;
};

/// Compares scan B against scan A, both in memory (ScanComparer).
ScanComparison compare_scans(const ScanFile& a, const ScanFile& b);

/// Compares scan file B against scan file A, a chunk of configurations at a time (ScanComparer).
ScanComparison compare_scans(const ScanFileReader& a, const ScanFileReader& b);

} // namespace slipwalk
