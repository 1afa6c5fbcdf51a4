#include <slipwalk/io/scan_compare.hpp>

#include <algorithm>
#include <cmath>
#include <string>

#include <slipwalk/io/error.hpp>

namespace slipwalk {
namespace {

bool same(const Axis& a, const Axis& b) { return a.min == b.min && a.max == b.max && a.count == b.count; }

/// What makes configuration n of one scan the same configuration as n of the other.
std::string difference_in_kind(const ScanSpec& a, const ScanSpec& b) {
  if (!same(a.grid.energy, b.grid.energy)) return "energy axes";
  if (!same(a.grid.alpha, b.grid.alpha)) return "alpha axes";
  if (!same(a.grid.y0_fraction, b.grid.y0_fraction)) return "y0 axes";
  if (a.model.mass != b.model.mass || a.model.leg_length != b.model.leg_length ||
      a.model.stiffness != b.model.stiffness || a.model.gravity != b.model.gravity) {
    return "model parameters";
  }
  if (a.strides != b.strides) return "numbers of strides";
  return {};
}

/// The row of `s` in ScanComparison::statuses (kFileStatuses starts at not_run = -1); throws
/// for a status no scan file holds, which a hand-made ScanFile may have.
std::size_t status_row(Status s, std::int64_t n, const char* scan) {
  const int row = static_cast<int>(s) + 1;
  if (row < 0 || row >= static_cast<int>(kFileStatuses.size())) {
    throw Error("configuration " + std::to_string(n) + " of scan " + scan + " has status " +
                std::to_string(static_cast<int>(s)) + ", which no scan file holds");
  }
  return static_cast<std::size_t>(row);
}

/// Takes record entries [first, last] of slot i, configuration n, into `largest`.
void compare_records(const std::vector<double>& a, const std::vector<double>& b, std::int64_t i,
                     std::int64_t n, int per_configuration, int first, int last, LargestDifference& largest) {
  for (int k = first; k <= last; ++k) {
    const std::int64_t at = i * per_configuration + k;
    const double difference = std::fabs(b[at] - a[at]);
    if (largest.index < 0 || difference > largest.difference) {
      largest.difference = difference;
      largest.index = n;
      largest.entry = k;
      largest.a = a[at];
      largest.b = b[at];
    }
  }
}

void locate(const ScanSpec& spec, LargestDifference& d) {
  if (d.index < 0) return;
  const GridIndex g = spec.grid.unflat(d.index);
  d.energy = spec.grid.energy.value(g.energy);
  d.alpha = spec.grid.alpha.value(g.alpha);
  d.y0 = spec.grid.y0(g.alpha, g.y0, spec.model.leg_length);
}

} // namespace

ScanComparer::ScanComparer(const ScanSpec& a, const ScanSpec& b) : spec_(a) {
  if (const std::string what = difference_in_kind(a, b); !what.empty()) {
    throw Error("the scans are not of the same configurations: their " + what + " differ");
  }
}

void ScanComparer::add(const ScanResults& ra, const ScanResults& rb) {
  const int strides = spec_.strides;
  ScanComparison& c = c_;
  c.configurations += ra.size;
  for (std::int64_t i = 0; i < ra.size; ++i) {
    const std::int64_t n = ra.first + i;
    ++c.statuses[status_row(ra.status[i], n, "A")][status_row(rb.status[i], n, "B")];
    if (ra.status[i] != rb.status[i]) ++c.status_differs;
    if (ra.status[i] != Status::ok || rb.status[i] != Status::ok) continue;
    ++c.both_completed;
    if (ra.steps_survived[i] != rb.steps_survived[i]) ++c.survival_differs;
    compare_records(ra.y_vlo, rb.y_vlo, i, n, strides + 1, 1, strides, c.y_vlo);
    compare_records(ra.vy_vlo, rb.vy_vlo, i, n, strides + 1, 1, strides, c.vy_vlo);
    compare_records(ra.t_vlo, rb.t_vlo, i, n, strides + 1, 1, strides, c.t_vlo);
    compare_records(ra.step_length, rb.step_length, i, n, strides, 0, strides - 1, c.step_length);
  }
}

ScanComparison ScanComparer::result() const {
  ScanComparison c = c_;
  for (LargestDifference* d : {&c.y_vlo, &c.vy_vlo, &c.t_vlo, &c.step_length}) locate(spec_, *d);
  if (c.step_length.index >= 0) ++c.step_length.entry; // stride numbers count from 1
  return c;
}

ScanComparison compare_scans(const ScanFile& a, const ScanFile& b) {
  ScanComparer c(a.run.spec, b.run.spec);
  c.add(a.results, b.results);
  return c.result();
}

ScanComparison compare_scans(const ScanFileReader& a, const ScanFileReader& b) {
  ScanComparer c(a.run().spec, b.run().spec);
  for (std::int64_t first = 0; first < a.size(); first += kScanReadChunk) {
    const std::int64_t count = std::min(kScanReadChunk, a.size() - first);
    c.add(a.read(first, count), b.read(first, count));
  }
  return c.result();
}

} // namespace slipwalk
