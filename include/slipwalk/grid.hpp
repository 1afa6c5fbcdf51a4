#pragma once
/// \file
/// The scan's grid: energy, touchdown angle and initial height, and optionally the start's
/// vertical speed and any model parameter, each a fixed value or an axis; and its flat index.
///
/// Each axis takes the left ends of `count` equal subdivisions of [min, max], as the seed's two
/// example gaits pin its grid down (E_i = 800 + i J over [800, 840] with 40 subdivisions). The
/// initial height is scanned over [l0 sin(alpha), l0], the heights at which a VLO can touch
/// down, as fractions of that interval: y0 = l0 sin(alpha) + f (l0 - l0 sin(alpha)); or, with
/// `y0_absolute`, as heights [m].
///
/// Energy, alpha and y0 are always the first three axes, the seed's (a fixed value is an axis of
/// one value there, so that every scan file has the seed's dimensions); vy0, stiffness, mass,
/// leg length and gravity follow, in that order, where they are axes: kScanParameters, the rows
/// of the parameter registry with a scan axis, which the command line, the experiment file and
/// the scan file read.
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <optional>
#include <string_view>

#include <slipwalk/parameters.hpp>

namespace slipwalk {

/// `count` points min + i (max - min) / count, i = 0 .. count-1.
struct Axis {
  double min = 0.0;
  double max = 1.0;
  int count = 1;

  double value(int i) const { return min + i * ((max - min) / count); }
};

/// The axes after (energy, alpha, y0): vy0 and the model's parameters.
inline constexpr int kExtraAxes = kScanAxes - 3;

/// Whether `p` is one of the scan's axes.
constexpr bool is_scan_axis(Parameter p) { return info(p).scan_axis >= 0; }

/// The place of the scan axis `p` among the extra axes (Grid::extra), or -1 for the three
/// axes every grid has.
constexpr int extra_index(Parameter p) { return info(p).scan_axis - 3; }

/// The scan file's dimension of the axis `p`: its name, but for y0, whose heights depend on
/// alpha and leave an index as the dimension.
constexpr std::string_view scan_dimension(Parameter p) {
  return p == Parameter::y0 ? "y0_index" : info(p).name;
}

/// Position of one configuration on the grid.
struct GridIndex {
  int energy;                          ///< i
  int alpha;                           ///< j
  int y0;                              ///< k
  std::array<int, kExtraAxes> extra{}; ///< on the extra axes (0 where a parameter is fixed)
};

/// The largest grid [configurations]: far beyond what any machine runs, and small enough that
/// a flat index times a record's width stays in 64 bits.
inline constexpr std::int64_t kMaxGridSize = std::int64_t{1} << 50;

struct Grid {
  Axis energy{800.0, 840.0, 40};                                                     ///< [J]
  Axis alpha{std::numbers::pi / 2 - std::numbers::pi / 5, std::numbers::pi / 2, 30}; ///< [rad]
  Axis y0_fraction{0.0, 1.0, 25}; ///< of [l0 sin(alpha), l0], dimensionless; [m] if y0_absolute
  bool y0_absolute = false;       ///< y0_fraction holds heights [m], not fractions
  double vy0 = 0.0;               ///< the start's vertical velocity where it is no axis [m/s]
  /// The axes of vy0, stiffness, mass, leg length and gravity (by extra_index), each absent
  /// where its parameter is fixed: at `vy0` above, or at the model's value.
  std::array<std::optional<Axis>, kExtraAxes> extra{};

  /// The axis of the scan axis `p`, or nullptr where it is fixed.
  const Axis* axis(Parameter p) const {
    switch (p) {
    case Parameter::energy: return &energy;
    case Parameter::alpha: return &alpha;
    case Parameter::y0: return &y0_fraction;
    default: {
      const auto& a = extra.at(std::size_t(extra_index(p)));
      return a ? &*a : nullptr;
    }
    }
  }

  Axis* axis(Parameter p) { return const_cast<Axis*>(static_cast<const Grid&>(*this).axis(p)); }

  /// The optional axis of vy0 or a model parameter `p`: absent where it is fixed (for any other
  /// `p`, std::out_of_range).
  std::optional<Axis>& extra_axis(Parameter p) { return extra.at(std::size_t(extra_index(p))); }
  const std::optional<Axis>& extra_axis(Parameter p) const { return extra.at(std::size_t(extra_index(p))); }

  /// The number of configurations, or nullopt where it exceeds kMaxGridSize (or a count is not
  /// positive).
  std::optional<std::int64_t> checked_size() const {
    std::int64_t n = 1;
    for (Parameter p : kScanParameters) {
      const Axis* a = axis(p);
      if (a == nullptr) continue;
      if (a->count <= 0 || n > kMaxGridSize / a->count) return std::nullopt;
      n *= a->count;
    }
    return n;
  }

  /// The number of configurations, for a grid that passed validate (see checked_size).
  std::int64_t size() const { return checked_size().value_or(0); }

  /// Flat index in C order over (energy, alpha, y0_index, then the extra axes in their order),
  /// the files' layout.
  std::int64_t flat(GridIndex g) const {
    std::int64_t n = (std::int64_t{g.energy} * alpha.count + g.alpha) * y0_fraction.count + g.y0;
    for (int e = 0; e < kExtraAxes; ++e) {
      if (extra[e]) n = n * extra[e]->count + g.extra[e];
    }
    return n;
  }

  GridIndex unflat(std::int64_t n) const {
    GridIndex g{0, 0, 0, {}};
    for (int e = kExtraAxes - 1; e >= 0; --e) {
      if (!extra[e]) continue;
      g.extra[e] = static_cast<int>(n % extra[e]->count);
      n /= extra[e]->count;
    }
    g.y0 = static_cast<int>(n % y0_fraction.count);
    n /= y0_fraction.count;
    g.alpha = static_cast<int>(n % alpha.count);
    g.energy = static_cast<int>(n / alpha.count);
    return g;
  }

  /// Initial height y0 [m] at touchdown angle index j and height index k, for rest length l0 [m].
  /// At fraction 0 it equals l0 sin(alpha) exactly, the touchdown height.
  double y0(int j, int k, double leg_length) const {
    if (y0_absolute) return y0_fraction.value(k);
    const double touchdown_height = leg_length * std::sin(alpha.value(j));
    return touchdown_height + y0_fraction.value(k) * (leg_length - touchdown_height);
  }

  /// The start's vertical velocity [m/s] at `g`.
  double vy0_at(const GridIndex& g) const {
    const std::optional<Axis>& a = extra_axis(Parameter::vy0);
    return a ? a->value(g.extra[std::size_t(extra_index(Parameter::vy0))]) : vy0;
  }

  /// `model` with the model parameters that are axes set to their values at `g`.
  ModelParameters model_at(const GridIndex& g, ModelParameters model) const {
    for (Parameter p : kScanParameters) {
      if (info(p).kind != ParameterKind::model) continue;
      const std::size_t e = std::size_t(extra_index(p));
      if (extra[e]) model_field(model, p) = extra[e]->value(g.extra[e]);
    }
    return model;
  }

  /// Whether any model parameter is an axis.
  bool varies_model() const {
    for (Parameter p : kScanParameters) {
      if (info(p).kind == ParameterKind::model && extra_axis(p)) return true;
    }
    return false;
  }
};

} // namespace slipwalk
