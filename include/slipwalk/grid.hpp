#pragma once
/// \file
/// The scan's grid over (energy, touchdown angle, initial height) and its flat index.
///
/// Each axis takes the left ends of `count` equal subdivisions of [min, max], as the seed's two
/// example gaits pin its grid down (E_i = 800 + i J over [800, 840] with 40 subdivisions). The
/// initial height is scanned over [l0 sin(alpha), l0], the heights at which a VLO can touch
/// down, as fractions of that interval: y0 = l0 sin(alpha) + f (l0 - l0 sin(alpha)).
#include <cmath>
#include <cstdint>
#include <numbers>

namespace slipwalk {

/// `count` points min + i (max - min) / count, i = 0 .. count-1.
struct Axis {
  double min = 0.0;
  double max = 1.0;
  int count = 1;

  double value(int i) const { return min + i * ((max - min) / count); }
};

/// Position of one configuration on the grid.
struct GridIndex {
  int energy; ///< i
  int alpha;  ///< j
  int y0;     ///< k
};

struct Grid {
  Axis energy{800.0, 840.0, 40};                                                     ///< [J]
  Axis alpha{std::numbers::pi / 2 - std::numbers::pi / 5, std::numbers::pi / 2, 30}; ///< [rad]
  Axis y0_fraction{0.0, 1.0, 25}; ///< of [l0 sin(alpha), l0], dimensionless

  std::int64_t size() const { return std::int64_t{energy.count} * alpha.count * y0_fraction.count; }

  /// Flat index in C order over (energy, alpha, y0_index), the files' layout.
  std::int64_t flat(GridIndex g) const {
    return (std::int64_t{g.energy} * alpha.count + g.alpha) * y0_fraction.count + g.y0;
  }

  GridIndex unflat(std::int64_t n) const {
    const int k = static_cast<int>(n % y0_fraction.count);
    n /= y0_fraction.count;
    return {static_cast<int>(n / alpha.count), static_cast<int>(n % alpha.count), k};
  }

  /// Initial height y0 [m] at touchdown angle index j and height index k, for rest length l0 [m].
  /// At fraction 0 it equals l0 sin(alpha) exactly, the touchdown height.
  double y0(int j, int k, double leg_length) const {
    const double touchdown_height = leg_length * std::sin(alpha.value(j));
    return touchdown_height + y0_fraction.value(k) * (leg_length - touchdown_height);
  }
};

} // namespace slipwalk
