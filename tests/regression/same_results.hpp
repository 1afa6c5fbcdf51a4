#pragma once
// Two scans' results compared bit for bit, each field its own check (a failure names it).
#include <catch2/catch.hpp>

#include <cstring>

#include <slipwalk/scan.hpp>

namespace slipwalk::testing {

template <class V>
bool same_bits(const V& a, const V& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(a[0])) == 0;
}

inline void check_same_results(const ScanResults& a, const ScanResults& b) {
  CHECK(same_bits(a.status, b.status));
  CHECK(same_bits(a.strides_completed, b.strides_completed));
  CHECK(same_bits(a.y_vlo, b.y_vlo));
  CHECK(same_bits(a.vy_vlo, b.vy_vlo));
  CHECK(same_bits(a.t_vlo, b.t_vlo));
  CHECK(same_bits(a.step_length, b.step_length));
  CHECK(same_bits(a.energy_error, b.energy_error));
  CHECK(same_bits(a.t_end, b.t_end));
  CHECK(same_bits(a.integration_steps, b.integration_steps));
  CHECK(same_bits(a.steps_survived, b.steps_survived));
  CHECK(same_bits(a.survival_status, b.survival_status));
}

} // namespace slipwalk::testing
