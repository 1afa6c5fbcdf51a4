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
#include <cmath>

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
#if defined(__FMA__) || defined(__AVX512F__)
#include <immintrin.h>
#endif
#endif

namespace slipwalk::detail {

/// The number and mask types of L lanes: the native vector of L doubles where the machine has
/// one (2 with SSE2, 4 with AVX, 8 with AVX-512), else libstdc++'s fixed_size emulation.
template <int L>
struct Lanes;

template <>
struct Lanes<1> {
  using Pack = double;
  using Mask = bool;
};

/// The mask type of a number type: bool for double, a pack's mask for a pack.
template <class T>
struct MaskOf {
  using type = bool;
};

SLIPWALK_INLINE bool any_of(bool m) { return m; }
SLIPWALK_INLINE bool all_of(bool m) { return m; }
SLIPWALK_INLINE bool none_of(bool m) { return !m; }
SLIPWALK_INLINE double select(bool m, double a, double b) { return m ? a : b; }
/// a b + c, rounded once.
SLIPWALK_INLINE double multiply_add(double a, double b, double c) { return std::fma(a, b, c); }
SLIPWALK_INLINE double lane(double p, int) { return p; }
SLIPWALK_INLINE bool lane(bool m, int) { return m; }
SLIPWALK_INLINE void set_lane(double& p, int, double v) { p = v; }
SLIPWALK_INLINE void set_lane(bool& m, int, bool v) { m = v; }

#if SLIPWALK_SIMD
namespace stdx = std::experimental;

template <int L>
struct Lanes {
  using Abi = stdx::simd_abi::deduce_t<double, L>;
  using Pack = stdx::simd<double, Abi>;
  using Mask = stdx::simd_mask<double, Abi>;
};

template <class Abi>
struct MaskOf<stdx::simd<double, Abi>> {
  using type = stdx::simd_mask<double, Abi>;
};

template <class Abi>
SLIPWALK_INLINE bool any_of(const stdx::simd_mask<double, Abi>& m) {
  return stdx::any_of(m);
}
template <class Abi>
SLIPWALK_INLINE bool all_of(const stdx::simd_mask<double, Abi>& m) {
  return stdx::all_of(m);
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
/// a b + c, rounded once: the FMA instruction of the pack's width where the machine has it.
/// (libstdc++ 12's stdx::fma is written lane by lane, and in the tangent's step GCC does not
/// turn it back into one instruction: eight scalar FMAs and their shuffles.)
template <class Abi>
SLIPWALK_INLINE stdx::simd<double, Abi> multiply_add(const stdx::simd<double, Abi>& a,
                                                     const stdx::simd<double, Abi>& b,
                                                     const stdx::simd<double, Abi>& c) {
  using P = stdx::simd<double, Abi>;
#if defined(__AVX512F__)
  if constexpr (requires { static_cast<__m512d>(a); })
    return P(_mm512_fmadd_pd(static_cast<__m512d>(a), static_cast<__m512d>(b), static_cast<__m512d>(c)));
#endif
#if defined(__FMA__)
  if constexpr (requires { static_cast<__m256d>(a); })
    return P(_mm256_fmadd_pd(static_cast<__m256d>(a), static_cast<__m256d>(b), static_cast<__m256d>(c)));
  if constexpr (requires { static_cast<__m128d>(a); })
    return P(_mm_fmadd_pd(static_cast<__m128d>(a), static_cast<__m128d>(b), static_cast<__m128d>(c)));
#endif
  return stdx::fma(a, b, c);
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

/// Lanes of a lockstep batch: as many as the widest native vector of doubles holds, chosen at
/// build time (the Release build compiles for this machine, -march=native). A step is bound by
/// the latency of its chain of square roots and divisions, which more lanes in one instruction
/// share; wider than native (emulated by fixed_size) GCC 12 no longer inlines the packs'
/// operations. The benchmark prints the figures per lane count (docs/performance.md).
#if SLIPWALK_SIMD
inline constexpr int kLanes = int(detail::stdx::native_simd<double>::size());
#else
inline constexpr int kLanes = 1;
#endif

} // namespace slipwalk
