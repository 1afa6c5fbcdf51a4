// Configure-time check (cmake/SlipwalkSimd.cmake): does std::experimental::simd compute what the
// lockstep lanes need, bit for bit, with this compiler and these flags? Exit 0 if it does.
// (clang 14 with libstdc++ 12 and -march=native on AVX-512: `where(mask, pack) = x` does nothing.)
#include <experimental/simd>

#include <cmath>

namespace stdx = std::experimental;

template <int L>
bool lanes_work(int seed) {
  // The lanes' types (include/slipwalk/detail/lanes.hpp): native where the machine has L doubles.
  using Abi = stdx::simd_abi::deduce_t<double, L>;
  using Pack = stdx::simd<double, Abi>;
  using Mask = stdx::simd_mask<double, Abi>;
  // The inputs depend on argc, so that nothing is folded at compile time.
  const Pack a([&](int i) { return seed + 0.37 * i; });
  const Pack b([&](int i) { return 10.0 * (i + 1) - seed; });
  const Mask m = a > seed + 0.5;
  Pack r = b;
  where(m, r) = a;
  const Pack q = sqrt(a * a + b * b) / (a - 0.1 * b);
  const Pack c = max(a - 2.0, Pack(0.0));
  const Mask n = (m && (b < 25.0)) || !m;
  Mask w(false);
  w[L - 1] = true;
  Pack p(0.0);
  p[L - 1] = 5.0;
  for (int i = 0; i < L; ++i) {
    const double ai = seed + 0.37 * i;
    const double bi = 10.0 * (i + 1) - seed;
    const bool mi = ai > seed + 0.5;
    if (bool(m[i]) != mi) return false;
    if (double(r[i]) != (mi ? ai : bi)) return false;
    if (double(q[i]) != std::sqrt(ai * ai + bi * bi) / (ai - 0.1 * bi)) return false;
    if (double(c[i]) != std::max(ai - 2.0, 0.0)) return false;
    if (bool(n[i]) != ((mi && bi < 25.0) || !mi)) return false;
    if (bool(w[i]) != (i == L - 1) || double(p[i]) != (i == L - 1 ? 5.0 : 0.0)) return false;
  }
  return stdx::any_of(m) && !stdx::none_of(m) && stdx::none_of(m && !m) && !stdx::all_of(m);
}

int main(int argc, char**) {
  // The scan's lanes (the native width) and the 4 and 8 of the tests and the benchmark.
  constexpr int native = int(stdx::native_simd<double>::size());
  return lanes_work<native>(argc) && lanes_work<4>(argc) && lanes_work<8>(argc) ? 0 : 1;
}
