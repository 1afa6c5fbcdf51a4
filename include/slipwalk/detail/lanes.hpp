#pragma once
/// \file
/// Numbers and masks of one walker or of a pack of lanes, behind one set of operations, so that
/// the rules of the model (its right-hand side, guards and energy) are written once as templates
/// and serve the single walker (T = double, M = bool) and the lockstep lanes (T a pack of
/// doubles, M its mask) with the same IEEE operations in the same order.
///
/// Packs are std::experimental::simd (libstdc++): its sqrt and division are the correctly
/// rounded vector instructions. Where the library is missing, or CMake's configure-time check
/// (cmake/SlipwalkSimd.cmake) found that it computes wrong results with this compiler, the build
/// defines SLIPWALK_SIMD=0 and every walker runs in a lane of its own (kLanes = 1).
#include <slipwalk/detail/inline.hpp>

#ifndef SLIPWALK_SIMD
#if __has_include(<experimental/simd>)
#define SLIPWALK_SIMD 1
#else
#define SLIPWALK_SIMD 0
#endif
#endif

#if SLIPWALK_SIMD
#include <experimental/simd>
#endif

namespace slipwalk::detail {

/// The number and mask types of L lanes.
template <int L>
struct Lanes;

template <>
struct Lanes<1> {
  using Pack = double;
  using Mask = bool;
};

SLIPWALK_INLINE bool any_of(bool m) { return m; }
SLIPWALK_INLINE bool none_of(bool m) { return !m; }
SLIPWALK_INLINE double select(bool m, double a, double b) { return m ? a : b; }
SLIPWALK_INLINE double lane(double p, int) { return p; }
SLIPWALK_INLINE bool lane(bool m, int) { return m; }
SLIPWALK_INLINE void set_lane(double& p, int, double v) { p = v; }
SLIPWALK_INLINE void set_lane(bool& m, int, bool v) { m = v; }

#if SLIPWALK_SIMD
namespace stdx = std::experimental;

template <int L>
struct Lanes {
  using Pack = stdx::fixed_size_simd<double, L>;
  using Mask = stdx::fixed_size_simd_mask<double, L>;
};

template <class Abi>
SLIPWALK_INLINE bool any_of(const stdx::simd_mask<double, Abi>& m) {
  return stdx::any_of(m);
}
template <class Abi>
SLIPWALK_INLINE bool none_of(const stdx::simd_mask<double, Abi>& m) {
  return stdx::none_of(m);
}
/// a where m, else b.
template <class Abi>
SLIPWALK_INLINE stdx::simd<double, Abi> select(const stdx::simd_mask<double, Abi>& m,
                                               const stdx::simd<double, Abi>& a,
                                               const stdx::simd<double, Abi>& b) {
  stdx::simd<double, Abi> r = b;
  where(m, r) = a;
  return r;
}
template <class Abi>
SLIPWALK_INLINE double lane(const stdx::simd<double, Abi>& p, int i) {
  return p[i];
}
template <class Abi>
SLIPWALK_INLINE bool lane(const stdx::simd_mask<double, Abi>& m, int i) {
  return m[i];
}
template <class Abi>
SLIPWALK_INLINE void set_lane(stdx::simd<double, Abi>& p, int i, double v) {
  p[i] = v;
}
template <class Abi>
SLIPWALK_INLINE void set_lane(stdx::simd_mask<double, Abi>& m, int i, bool v) {
  m[i] = v;
}
#endif

} // namespace slipwalk::detail

namespace slipwalk {

/// Lanes of a lockstep batch. Measured on AVX-512 (Sapphire Rapids), ns per RK4 step in the
/// same run: 4 lanes 18.5, 8 lanes 27, 16 lanes 75 (a step's 16-lane packs no longer fit the
/// registers), one walker alone 52. The square root and the division dominate; four lanes in a
/// 256-bit register keep them busy with the fewest lanes left waiting for a double-support lane.
inline constexpr int kLanes = SLIPWALK_SIMD ? 4 : 1;

} // namespace slipwalk
