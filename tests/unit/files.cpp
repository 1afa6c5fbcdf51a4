// Every file kind written and read back to the bit, and the readers' refusals of files that a
// careless script or a hostile hand made: wrong types, values outside an enumeration, strings
// padded another way, attributes that are arrays, data kept elsewhere, sizes the file cannot hold.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include <slipwalk/fixed_points.hpp>
#include <slipwalk/scan.hpp>
#include <slipwalk/trajectory.hpp>

#include <slipwalk/io/config.hpp>
#include <slipwalk/io/error.hpp>
#include <slipwalk/io/fixed_points_file.hpp>
#include <slipwalk/io/scan_file.hpp>
#include <slipwalk/io/walk_file.hpp>
#include "../apps/process.hpp"
#include "../regression/same_results.hpp"
#include "h5.hpp"

using namespace slipwalk;
using namespace slipwalk::testing;

namespace {

const Provenance kProvenance{"files_test", "0", "test", "files_test --round-trip", "2024-01-01T00:00:00Z"};

/// Equal, or both NaN.
bool same(double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); }

ScanFile small_scan_file(const std::string& path) {
  ScanSpec spec;
  spec.grid.energy = {820.0, 840.0, 2};
  spec.grid.alpha = {1.0, 1.3, 3};
  spec.grid.y0_fraction = {0.0, 1.0, 4};
  spec.survival_steps = 3;
  const ScanRun run{spec, {}, 0, spec.grid.size(), 0.25, 2};
  ScanFile f{run, ScanResults(spec), to_toml(spec)};
  run_scan(spec, 0, spec.grid.size(), f.results);
  write_scan_file(path, run, f.results, kProvenance);
  return f;
}

std::string error_reading(const std::string& path) {
  try {
    read_scan_file(path);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

/// HDF5 itself on a file, for the edits a script could make (our writer builds files in memory).
class Edit {
 public:
  explicit Edit(const std::string& path) : file_(H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT)) {
    REQUIRE(file_ >= 0);
  }
  ~Edit() { H5Fclose(file_); }
  hid_t file() const { return file_; }

  /// Replaces variable `name` by `values` stored as `file_type`, of shape `dims`.
  template <class T>
  void replace(const std::string& name, hid_t file_type, const std::vector<hsize_t>& dims,
               const std::vector<T>& values) {
    REQUIRE(H5Ldelete(file_, name.c_str(), H5P_DEFAULT) >= 0);
    const hid_t space = H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr);
    const hid_t ds = H5Dcreate2(file_, name.c_str(), file_type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    REQUIRE(H5Dwrite(ds, h5::native_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) >= 0);
    H5Dclose(ds);
    H5Sclose(space);
  }

  /// Overwrites the values of variable `name`, keeping its type and attributes.
  template <class T>
  void overwrite(const std::string& name, const std::vector<T>& values) {
    const hid_t ds = H5Dopen2(file_, name.c_str(), H5P_DEFAULT);
    REQUIRE(H5Dwrite(ds, h5::native_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) >= 0);
    H5Dclose(ds);
  }

  /// A root string attribute as h5py writes numpy bytes: fixed length, NUL-padded, exactly full.
  void nul_padded(const std::string& name, const std::string& value) {
    H5Adelete(file_, name.c_str());
    const hid_t type = H5Tcopy(H5T_C_S1);
    H5Tset_size(type, value.size());
    H5Tset_strpad(type, H5T_STR_NULLPAD);
    write(name, type, value.data());
    H5Tclose(type);
  }

  /// A root string attribute as h5py writes a Python str: variable length, UTF-8.
  void variable_length(const std::string& name, const std::string& value) {
    H5Adelete(file_, name.c_str());
    const hid_t type = H5Tcopy(H5T_C_S1);
    H5Tset_size(type, H5T_VARIABLE);
    H5Tset_cset(type, H5T_CSET_UTF8);
    const char* text = value.c_str();
    write(name, type, &text);
    H5Tclose(type);
  }

  /// A root attribute holding `count` int64 values where one is expected.
  void int_array(const std::string& name, hsize_t count) {
    H5Adelete(file_, name.c_str());
    const std::vector<std::int64_t> values(count, 1);
    const hid_t space = H5Screate_simple(1, &count, nullptr);
    const hid_t a = H5Acreate2(file_, name.c_str(), H5T_STD_I64LE, space, H5P_DEFAULT, H5P_DEFAULT);
    H5Awrite(a, H5T_NATIVE_INT64, values.data());
    H5Aclose(a);
    H5Sclose(space);
  }

 private:
  void write(const std::string& name, hid_t type, const void* data) {
    const hid_t space = H5Screate(H5S_SCALAR);
    const hid_t a = H5Acreate2(file_, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT);
    REQUIRE(H5Awrite(a, type, data) >= 0);
    H5Aclose(a);
    H5Sclose(space);
  }

  hid_t file_;
};

} // namespace

TEST_CASE("A scan file reads back to the bit", "[files][scan]") {
  const ScratchDir dir;
  const std::string path = (dir / "scan.h5").string();
  const ScanFile written = small_scan_file(path);
  const ScanFile read = read_scan_file(path);
  check_same_results(read.results, written.results);
  CHECK(read.configuration == written.configuration);
  CHECK(to_toml(read.run.spec) == to_toml(written.run.spec));
  CHECK(read.run.integrator.name == "rk4");
  CHECK(read.run.begin == 0);
  CHECK(read.run.end == written.run.spec.grid.size());
  CHECK(read.run.threads == 2);
  CHECK(read.run.wall_seconds == 0.25);
}

TEST_CASE("A walk file reads back to the bit", "[files][walk]") {
  const ScratchDir dir;
  const std::string path = (dir / "walk.h5").string();
  WalkSpec spec;
  spec.steps = 4;
  spec.sample_every = 3;
  spec.rules = Rules::seed;
  const WalkResult written = run_walk(spec, true);
  REQUIRE(written.samples.size() > 100);
  write_walk_file(path, spec, written, kProvenance);
  const WalkFile read = read_walk_file(path);

  CHECK(read.provenance.command_line == kProvenance.command_line);
  CHECK(read.provenance.program == kProvenance.program);
  const WalkSpec& s = read.spec;
  CHECK(s.rules == Rules::seed);
  CHECK((s.model.mass == spec.model.mass && s.model.leg_length == spec.model.leg_length &&
         s.model.stiffness == spec.model.stiffness && s.model.gravity == spec.model.gravity));
  CHECK((s.energy == spec.energy && s.touchdown_angle == spec.touchdown_angle && s.start.y == spec.start.y &&
         s.start.vy == spec.start.vy));
  CHECK((s.dt == spec.dt && s.steps == spec.steps && s.max_stride_time == spec.max_stride_time &&
         s.sample_every == spec.sample_every));
  const WalkResult& r = read.result;
  CHECK(r.status == written.status);
  CHECK(r.end_time == written.end_time);
  CHECK(r.steps == written.steps);
  CHECK(r.strides == written.strides);
  CHECK(r.max_energy_error == written.max_energy_error);
  CHECK(r.integration_steps == written.integration_steps);
  REQUIRE(r.samples.size() == written.samples.size());
  std::size_t differing = 0;
  for (std::size_t i = 0; i < r.samples.size(); ++i) {
    const TrajectorySample& a = r.samples[i];
    const TrajectorySample& b = written.samples[i];
    bool equal = a.t == b.t && a.state.x == b.state.x && a.state.y == b.state.y && a.state.vx == b.state.vx &&
                 a.state.vy == b.state.vy && a.phase == b.phase && a.energy.kinetic == b.energy.kinetic &&
                 a.energy.gravitational == b.energy.gravitational && a.energy.spring == b.energy.spring;
    for (int leg = 0; leg < 2; ++leg) {
      equal = equal && same(a.toe[leg], b.toe[leg]) && a.force[leg].vertical == b.force[leg].vertical &&
              a.force[leg].horizontal == b.force[leg].horizontal;
    }
    differing += !equal;
  }
  CHECK(differing == 0);
  REQUIRE(r.events.size() == written.events.size());
  for (std::size_t i = 0; i < r.events.size(); ++i) {
    const TrajectoryEvent& a = r.events[i];
    const TrajectoryEvent& b = written.events[i];
    INFO("event " << i);
    CHECK(a.event.kind == b.event.kind);
    CHECK((a.event.t == b.event.t && a.event.state.x == b.event.state.x &&
           a.event.state.y == b.event.state.y && a.event.state.vx == b.event.state.vx &&
           a.event.state.vy == b.event.state.vy));
    CHECK(a.event.toe == b.event.toe);
    CHECK(a.event.step_length == b.event.step_length);
    CHECK(a.event.count == b.event.count);
    CHECK(a.event.status == b.event.status);
    CHECK(a.leg == b.leg);
    CHECK(a.energy_error == b.energy_error);
  }
}

TEST_CASE("A fixed-point file reads back to the bit", "[files][fixed_points]") {
  const ScratchDir dir;
  const std::string path = (dir / "fixed_points.h5").string();
  WalkSettings map;
  map.touchdown_angle = 1.236;
  map.dt = 1e-4;
  FixedPointsReport report{"point", map.model, map.rules, {}, map.dt, {}, "", {}, {}, 1.5};
  // The three symmetric gaits at 812 J from the bracketing alone: the Newton starts off vy = 0
  // would cost most of the test (minutes under the sanitizers) and find no other gait here.
  PointSearch symmetric;
  symmetric.start_heights = 0;
  report.gaits = fixed_points_at(map, 812.0, symmetric);
  REQUIRE(report.gaits.size() == 3);
  report.candidates = {{812.0, 1.236, 0.95, {0, 0, 3}, 2}, {812.0, 1.236, 0.97, {0, 0, 5}, -1}};
  write_fixed_points_file(path, report, kProvenance);
  const FixedPointsFile read = read_fixed_points_file(path);
  const FixedPointsReport& r = read.report;
  CHECK(r.mode == "point");
  CHECK(r.rules == report.rules);
  CHECK(r.integrator.name == "rk4");
  CHECK(r.map_dt == report.map_dt);
  CHECK(r.newton.difference_step == report.newton.difference_step);
  CHECK(r.newton.tolerance == report.newton.tolerance);
  CHECK(r.wall_seconds == 1.5);
  CHECK(read.provenance.created_utc == kProvenance.created_utc);
  REQUIRE(r.gaits.size() == report.gaits.size());
  for (std::size_t i = 0; i < r.gaits.size(); ++i) {
    const FixedPoint& a = r.gaits[i];
    const FixedPoint& b = report.gaits[i];
    INFO("gait " << i);
    CHECK(a.converged);
    CHECK((a.energy == b.energy && a.alpha == b.alpha && a.z.y == b.z.y && a.z.vy == b.z.vy && a.vx == b.vx));
    CHECK(a.eig.values == b.eig.values);
    CHECK(a.eig.max_modulus == b.eig.max_modulus);
    CHECK(a.stable == b.stable);
    CHECK((a.step_length == b.step_length && a.step_time == b.step_time && a.speed == b.speed));
    CHECK((a.iterations == b.iterations && a.residual == b.residual));
  }
  REQUIRE(r.candidates.size() == 2);
  CHECK((r.candidates[0].energy == 812.0 && r.candidates[0].alpha == 1.236 && r.candidates[0].y0 == 0.95));
  CHECK(r.candidates[0].gait == 2);
  CHECK(r.candidates[1].gait == -1);
}

TEST_CASE("A scan file's strings are read whatever their padding or length", "[files][scan][strings]") {
  const ScratchDir dir;
  const std::string path = (dir / "scan.h5").string();
  small_scan_file(path);
  {
    Edit edit(path);
    edit.nul_padded("slipwalk_file", "scan"); // h5py's np.bytes_: 4 bytes, no terminator
    edit.variable_length("integrator", "rk4");
  }
  CHECK(error_reading(path).empty());
  CHECK(h5::Reader(path).string_attribute("slipwalk_file") == "scan");
  CHECK(h5::Reader(path).string_attribute("integrator") == "rk4");
}

TEST_CASE("The scan reader refuses wrong types, unknown statuses and foreign flags",
          "[files][scan][bad-input]") {
  const ScratchDir dir;
  const std::string path = (dir / "scan.h5").string();
  const ScanFile good = small_scan_file(path);
  const Grid& g = good.run.spec.grid;
  const std::vector<hsize_t> grid{hsize_t(g.energy.count), hsize_t(g.alpha.count),
                                  hsize_t(g.y0_fraction.count)};
  const std::size_t size = static_cast<std::size_t>(g.size());
  const auto edited = [&](auto edit) {
    small_scan_file(path);
    {
      Edit e(path);
      edit(e);
    }
    return error_reading(path);
  };
  // A float status of 0.7 would convert to 0, "ok".
  CHECK_THAT(
      edited([&](Edit& e) { e.replace("status", H5T_IEEE_F64LE, grid, std::vector<double>(size, 0.7)); }),
      Catch::Contains("status is float64, not int8"));
  CHECK_THAT(edited([&](Edit& e) {
               std::vector<hsize_t> vlo = grid;
               vlo.push_back(3);
               e.replace("y_vlo", H5T_STD_I8LE, vlo, std::vector<std::int8_t>(3 * size, 1));
             }),
             Catch::Contains("y_vlo is int8, not float64"));
  CHECK_THAT(edited([&](Edit& e) {
               std::vector<std::int8_t> status(size, 0);
               status[3] = 100;
               e.overwrite("status", status);
             }),
             Catch::Contains("status holds 100 at index 3, which is not one of its flag_values"));
  CHECK_THAT(edited([&](Edit& e) {
               std::vector<std::int8_t> status(size, 0);
               status[5] = 9; // running: never a file's
               e.overwrite("survival_status", status);
             }),
             Catch::Contains("survival_status holds 9 at index 5"));
  CHECK_THAT(edited([&](Edit& e) {
               const hid_t ds = H5Dopen2(e.file(), "status", H5P_DEFAULT);
               const std::int8_t values[] = {0, 1};
               h5::write_attribute(ds, "flag_values", std::span<const std::int8_t>(values));
               H5Dclose(ds);
             }),
             Catch::Contains("status has flags other than this build's"));
  // A variable that is a link to another file (here a FIFO, which would block the read).
  CHECK_THAT(edited([&](Edit& e) {
               H5Ldelete(e.file(), "t_end", H5P_DEFAULT);
               H5Lcreate_external("/dev/stdin", "t_end", e.file(), "t_end", H5P_DEFAULT, H5P_DEFAULT);
             }),
             Catch::Contains("t_end is a link, not a variable of this file"));
  CHECK_THAT(edited([&](Edit& e) { h5::write_attribute(e.file(), "integrator", std::string("fancy")); }),
             Catch::Contains("unknown integrator 'fancy'"));
  // An array where one value belongs would overrun the reader's single int64.
  CHECK_THAT(edited([&](Edit& e) { e.int_array("slipwalk_schema", 1000); }),
             Catch::Contains("attribute slipwalk_schema is not a single value"));
  CHECK_THAT(edited([&](Edit& e) { h5::write_attribute(e.file(), "slipwalk_schema", 1.0); }),
             Catch::Contains("attribute slipwalk_schema is not an integer"));
}

TEST_CASE("The scan reader refuses a configuration nested too deeply for the TOML parser",
          "[files][scan][bad-input]") {
  const ScratchDir dir;
  const std::string path = (dir / "scan.h5").string();
  small_scan_file(path);
  std::string header = "[a";
  for (int i = 0; i < 50000; ++i) header += ".a";
  {
    Edit e(path);
    h5::write_attribute(e.file(), "configuration", header + "]\n");
  }
  CHECK_THAT(error_reading(path), Catch::Contains("(configuration attribute):1: nested too deeply"));
}

TEST_CASE("Readers refuse data kept outside the file and sizes its storage cannot hold",
          "[files][walk][bad-input]") {
  const ScratchDir dir;
  const std::string path = (dir / "walk.h5").string();
  const std::string other = (dir / "other.h5").string();
  WalkSpec spec;
  spec.steps = 2;
  const WalkResult walk = run_walk(spec, true);
  const auto error_of = [&](auto edit) {
    write_walk_file(path, spec, walk, kProvenance);
    {
      Edit e(path);
      edit(e);
    }
    try {
      read_walk_file(path);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  write_walk_file(other, spec, walk, kProvenance);
  CHECK(error_of([](Edit&) {}).empty());
  CHECK_THAT(error_of([&](Edit& e) {
               H5Ldelete(e.file(), "t", H5P_DEFAULT);
               H5Lcreate_external(other.c_str(), "t", e.file(), "t", H5P_DEFAULT, H5P_DEFAULT);
             }),
             Catch::Contains("t is a link, not a variable of this file"));
  // A trillion samples declared, none stored: refused before anything is allocated for them.
  CHECK_THAT(error_of([&](Edit& e) {
               H5Ldelete(e.file(), "sample", H5P_DEFAULT);
               const hsize_t n = hsize_t{1} << 40;
               const hsize_t chunk = 1 << 16;
               const hid_t space = H5Screate_simple(1, &n, nullptr);
               const hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
               H5Pset_chunk(dcpl, 1, &chunk);
               const hid_t ds =
                   H5Dcreate2(e.file(), "sample", H5T_STD_I32LE, space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
               H5Dclose(ds);
               H5Pclose(dcpl);
               H5Sclose(space);
             }),
             Catch::Contains("sample claims 1099511627776 values but stores only 0 bytes"));
  CHECK_THAT(error_of([&](Edit& e) {
               std::vector<std::int8_t> kinds(walk.events.size(), 1);
               kinds[1] = 7;
               e.overwrite("event_kind", kinds);
             }),
             Catch::Contains("event_kind holds 7 at index 1"));
  CHECK_THAT(error_of([&](Edit& e) {
               std::vector<std::int8_t> phases(walk.samples.size(), 0);
               phases.back() = -3;
               e.overwrite("phase", phases);
             }),
             Catch::Contains("phase holds -3 at index"));
  CHECK_THAT(error_of([&](Edit& e) { h5::write_attribute(e.file(), "dt", 1e-308); }),
             Catch::Contains("dt must lie in [1e-06, 0.01] s"));
  CHECK_THAT(error_of([&](Edit& e) { h5::write_attribute(e.file(), "status", std::string("running")); }),
             Catch::Contains("status 'running' is not the outcome of a walk"));
}

TEST_CASE("The fixed-point reader refuses a candidate's gait that is not in the file",
          "[files][fixed_points][bad-input]") {
  const ScratchDir dir;
  const std::string path = (dir / "fixed_points.h5").string();
  FixedPointsReport report{"scan", {}, Rules::physical, {}, 1e-4, {}, "scan.h5", {}, {}, 0.0};
  report.candidates = {{812.0, 1.236, 0.95, {0, 0, 3}, -1}};
  write_fixed_points_file(path, report, kProvenance);
  CHECK(read_fixed_points_file(path).report.candidates.size() == 1);
  {
    Edit e(path);
    e.overwrite("candidate_fixed_point", std::vector<std::int32_t>{0});
  }
  CHECK_THROWS_WITH(read_fixed_points_file(path),
                    Catch::Contains("candidate_fixed_point holds 0, not a fixed point"));
}

TEST_CASE("The scan reader checks a file against itself", "[files][scan][bad-input]") {
  const ScratchDir dir;
  const std::string path = (dir / "scan.h5").string();
  const ScanFile good = small_scan_file(path);
  const ScanSpec& spec = good.run.spec;
  const std::size_t size = static_cast<std::size_t>(spec.grid.size());
  const auto edited = [&](auto edit) {
    small_scan_file(path);
    {
      Edit e(path);
      edit(e);
    }
    return error_reading(path);
  };
  REQUIRE(error_reading(path).empty());
  // A configuration edited to another grid would have its gaits reported at the wrong energies.
  ScanSpec moved = spec;
  moved.grid.energy = {850.0, 870.0, 2};
  CHECK(edited([&](Edit& e) { h5::write_attribute(e.file(), "configuration", to_toml(moved)); }) ==
        path +
            ": its configuration attribute disagrees with coordinate energy at index 0 (820 in the file, 850 "
            "configured)");
  ScanSpec heavier = spec;
  heavier.model.mass = 81.0;
  CHECK(
      edited([&](Edit& e) { h5::write_attribute(e.file(), "configuration", to_toml(heavier)); }) ==
      path +
          ": its configuration attribute disagrees with its attribute mass (80 in the file, 81 configured)");
  CHECK_THAT(edited([&](Edit& e) { h5::write_attribute(e.file(), "rules", std::string("seed")); }),
             Catch::Contains("disagrees with its attribute rules (seed in the file, physical configured)"));
  CHECK_THAT(edited([&](Edit& e) { h5::write_attribute(e.file(), "dt", 0.002); }),
             Catch::Contains("disagrees with its attribute dt (0.002 in the file, 0.001 configured)"));
  CHECK_THAT(edited([&](Edit& e) { h5::write_attribute(e.file(), "survival_steps", std::int64_t{127}); }),
             Catch::Contains("disagrees with its attribute survival_steps (127 in the file, 3 configured)"));
  // Coordinates: finite, monotonic, and the configuration's.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  CHECK(edited([&](Edit& e) {
          e.overwrite("energy", std::vector<double>{820.0, nan});
        }) == path + ": coordinate energy is not finite at index 1");
  CHECK(edited([&](Edit& e) {
          e.overwrite("alpha", std::vector<double>{1.0, 1.2, 1.1});
        }) == path + ": coordinate alpha is not monotonic at index 2");
  CHECK_THAT(
      edited([&](Edit& e) {
        e.overwrite("alpha", std::vector<double>{1.0, 1.2, 1.3});
      }),
      Catch::Contains("disagrees with coordinate alpha at index 1 (1.2 in the file, 1.1000000000000001 "
                      "configured)"));
  CHECK_THAT(edited([&](Edit& e) { e.overwrite("y0", std::vector<double>(12, 0.9)); }),
             Catch::Contains("its configuration attribute disagrees with variable y0 at index 0"));
  CHECK_THAT(edited([&](Edit& e) { h5::write_attribute(e.file(), "index_end", std::int64_t{25}); }),
             Catch::Contains("index_begin 0 and index_end 25 are not a range of its 24 configurations"));
  // Values within the scan's own bounds.
  const auto with = [&](std::size_t at, std::int8_t value) {
    std::vector<std::int8_t> v(size, 0);
    v[at] = value;
    return v;
  };
  CHECK(edited([&](Edit& e) { e.overwrite("steps_survived", with(7, 127)); }) ==
        path + ": configuration 7 has steps_survived 127, outside -1 to the survival test's 3");
  CHECK(edited([&](Edit& e) { e.overwrite("steps_survived", with(7, -2)); }) ==
        path + ": configuration 7 has steps_survived -2, outside -1 to the survival test's 3");
  std::vector<std::int8_t> strides = good.results.strides_completed;
  strides[9] = 3;
  CHECK(edited([&](Edit& e) { e.overwrite("strides", strides); }) ==
        path + ": configuration 9 has strides 3, outside 0 to the scan's 2");
  // A configuration that completed its strides (status ok) marked as having done one.
  const auto ok = std::find(good.results.status.begin(), good.results.status.end(), Status::ok);
  REQUIRE(ok != good.results.status.end());
  const auto first_ok = static_cast<std::size_t>(ok - good.results.status.begin());
  strides = good.results.strides_completed;
  strides[first_ok] = 1;
  CHECK(edited([&](Edit& e) { e.overwrite("strides", strides); }) ==
        path + ": configuration " + std::to_string(first_ok) + " has status ok but strides 1 of 2");
}

TEST_CASE("The scan reader reads any range of configurations as the whole file holds them", "[files][scan]") {
  const ScratchDir dir;
  const std::string path = (dir / "scan.h5").string();
  const ScanFile whole = small_scan_file(path);
  const ScanFileReader reader(path);
  // Ranges that start and end inside rows of the grid's dimensions, and the whole.
  for (const auto& [first, count] :
       std::vector<std::pair<std::int64_t, std::int64_t>>{{0, 24}, {5, 13}, {11, 1}, {23, 1}}) {
    const ScanResults part = reader.read(first, count);
    CHECK(part.first == first);
    CHECK(part.size == count);
    const int s = whole.results.strides;
    for (std::int64_t n = 0; n < count; ++n) {
      const std::int64_t at = first + n;
      CHECK(part.status[n] == whole.results.status[at]);
      CHECK(part.steps_survived[n] == whole.results.steps_survived[at]);
      CHECK(part.integration_steps[n] == whole.results.integration_steps[at]);
      for (int k = 0; k <= s; ++k)
        CHECK(same(part.y_vlo[n * (s + 1) + k], whole.results.y_vlo[at * (s + 1) + k]));
      for (int k = 0; k < s; ++k)
        CHECK(same(part.step_length[n * s + k], whole.results.step_length[at * s + k]));
    }
  }
}
