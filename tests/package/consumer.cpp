// A program of another project on the installed slipwalk (see CMakeLists.txt): the core's
// defining identities, its bit-identity promise, and with CONSUMER_IO the I/O library.
#include <cmath>
#include <cstdio>
#include <cstring>

#include <slipwalk/fixed_points.hpp>
#include <slipwalk/scan.hpp>
#include <slipwalk/stride_map.hpp>
#include <slipwalk/trajectory.hpp>
#include <slipwalk/version.hpp>

#ifdef CONSUMER_IO
#include <slipwalk/io/config.hpp>
#include <slipwalk/io/walk_file.hpp>
#endif

static_assert(SLIPWALK_VERSION_AT_LEAST(0, 1, 0));
static_assert(!SLIPWALK_VERSION_AT_LEAST(SLIPWALK_VERSION_MAJOR + 1, 0, 0));
static_assert(!SLIPWALK_VERSION_AT_LEAST(SLIPWALK_VERSION_MAJOR, SLIPWALK_VERSION_MINOR,
                                         SLIPWALK_VERSION_PATCH + 1));

namespace {

using namespace slipwalk;

int failures = 0;

void expect(bool ok, const char* what) {
  std::printf("%s: %s\n", ok ? "ok" : "FAILED", what);
  if (!ok) ++failures;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

} // namespace

int main() {
  std::printf("slipwalk %s, OpenMP %s\n", SLIPWALK_VERSION_STRING,
#ifdef _OPENMP
              "on"
#else
              "off"
#endif
  );

  // The seed's "stable" example gait: the one fixed point at (839 J, 1.068 rad) repeats itself.
  WalkSettings map;
  map.touchdown_angle = 1.068;
  map.dt = 1e-4;
  const std::vector<FixedPoint> gaits = fixed_points_at(map, 839.0, {}, {});
  expect(gaits.size() == 1, "one fixed point at E = 839 J, alpha = 1.068");
  if (!gaits.empty()) {
    const Stride p = stride(map, 839.0, gaits[0].z);
    expect(p.status == Status::ok && std::fabs(p.next.y - gaits[0].z.y) < 1e-10 &&
               std::fabs(p.next.vy - gaits[0].z.vy) < 1e-10,
           "P(z*) = z* to 1e-10");
    expect(!gaits[0].stable && std::fabs(gaits[0].eig.max_modulus - 1.118) < 1e-3,
           "|lambda| = 1.118, unstable");
  }

  // A small scan in lockstep batches against one walker at a time, bit for bit: what
  // -ffp-contract=off on slipwalk::core's interface promises in this project too.
  ScanSpec spec;
  spec.grid.energy = {810.0, 840.0, 6};
  spec.grid.alpha = {1.1, 1.3, 5};
  spec.grid.y0_fraction = {0.0, 1.0, 8};
  ScanResults lockstep(spec);
  run_scan(spec, 0, spec.grid.size(), lockstep);
  ScanResults single(spec);
  for (std::int64_t n = 0; n < spec.grid.size(); ++n) run_configuration(spec, n, single);
  bool same = lockstep.status == single.status && lockstep.steps_survived == single.steps_survived;
  for (std::size_t i = 0; i < lockstep.y_vlo.size(); ++i) {
    same = same && same_bits(lockstep.y_vlo[i], single.y_vlo[i]) &&
           same_bits(lockstep.vy_vlo[i], single.vy_vlo[i]);
  }
  const ScanSummary summary = summarize(spec, lockstep);
  std::printf("scan: %lld configurations, %lld completed\n", static_cast<long long>(summary.configurations),
              static_cast<long long>(summary.completed));
  expect(summary.completed > 0 && same, "lockstep scan bit-identical to one walker at a time");

#ifdef CONSUMER_IO
  // The I/O library: an experiment file round trip, and a walk file's content.
  const ScanSpec back = parse_scan_config(to_toml(spec), "consumer");
  expect(to_toml(back) == to_toml(spec) && back.grid.alpha.count == 5, "TOML round trip of a scan spec");
  const WalkSpec walk{};
  const Dataset d = walk_dataset(walk, run_walk(walk, true), Provenance{"consumer", "", "", "", ""});
  expect(
      d.variables.size() == kTrajectoryFields.size() + kEventFields.size() && d.dimension_size("sample") > 0,
      "walk_dataset: every field of the walk file");
  write_walk_file("consumer_walk.h5", walk, run_walk(walk, true), Provenance{"consumer", "", "", "", ""});
  char signature[8] = {};
  std::FILE* file = std::fopen("consumer_walk.h5", "rb");
  const bool read = file && std::fread(signature, 1, sizeof signature, file) == sizeof signature;
  if (file) std::fclose(file);
  expect(read && std::memcmp(signature, "\x89HDF\r\n\x1a\n", 8) == 0, "write_walk_file: an HDF5 file");
#endif
  return failures == 0 ? 0 : 1;
}
