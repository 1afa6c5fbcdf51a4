#include <slipwalk/io/scan_file.hpp>

#include <numeric>
#include <vector>

#include <slipwalk/io/config.hpp>
#include <slipwalk/io/error.hpp>
#include "file_header.hpp"
#include "h5.hpp"

namespace slipwalk {
namespace {

const std::vector<std::string> kGridDims{"energy", "alpha", "y0_index"};

std::vector<std::string> with(std::vector<std::string> dims, const std::string& last) {
  dims.push_back(last);
  return dims;
}

std::vector<std::int32_t> iota(int count, int first) {
  std::vector<std::int32_t> v(count);
  std::iota(v.begin(), v.end(), first);
  return v;
}

std::vector<double> axis_values(const Axis& a) {
  std::vector<double> v(a.count);
  for (int i = 0; i < a.count; ++i) v[i] = a.value(i);
  return v;
}

std::span<const std::int8_t> as_int8(const std::vector<Status>& s) {
  return {reinterpret_cast<const std::int8_t*>(s.data()), s.size()};
}

void write_status_flags(hid_t dataset) { h5::write_flags(dataset, kFileStatuses, status_name); }

} // namespace

void write_scan_file(const std::string& path, const ScanRun& run, const ScanResults& r,
                     const Provenance& provenance) {
  const ScanSpec& spec = run.spec;
  h5::Writer file(path);
  const hid_t root = file.root();
  write_header(root, "scan", kScanSchemaVersion, "slipwalk scan of the bipedal spring-mass walker",
               provenance);
  h5::write_attribute(root, "rules", std::string(rules_name(spec.rules)));
  write_integrator(root, run.integrator);
  write_model(root, spec.model);
  h5::write_attribute(root, "dt", spec.dt);
  h5::write_attribute(root, "strides", std::int64_t{spec.strides});
  h5::write_attribute(root, "survival_dt", spec.survival_dt);
  h5::write_attribute(root, "survival_steps", std::int64_t{spec.survival_steps});
  h5::write_attribute(root, "max_stride_time", spec.max_stride_time);
  h5::write_attribute(root, "locate_events", std::int64_t{spec.locate_events});
  h5::write_attribute(root, "index_begin", run.begin);
  h5::write_attribute(root, "index_end", run.end);
  h5::write_attribute(root, "threads", std::int64_t{run.threads});
  h5::write_attribute(root, "wall_seconds", run.wall_seconds);
  h5::write_attribute(root, "configuration", to_toml(spec));

  const std::vector<double> energy = axis_values(spec.grid.energy);
  const std::vector<double> alpha = axis_values(spec.grid.alpha);
  const std::vector<std::int32_t> y0_index = iota(spec.grid.y0_fraction.count, 0);
  const std::vector<std::int32_t> vlo = iota(spec.strides + 1, 0);
  const std::vector<std::int32_t> step = iota(spec.strides, 1);
  file.dimension<double>("energy", energy, "J", "total mechanical energy");
  file.dimension<double>("alpha", alpha, "rad", "leg angle at touchdown from the horizontal");
  file.dimension<std::int32_t>("y0_index", y0_index, "", "index of the initial height");
  file.dimension<std::int32_t>("vlo", vlo, "", "VLO number, 0 the start");
  file.dimension<std::int32_t>("step", step, "", "stride number");

  file.variable<double>("y0_fraction", {"y0_index"}, axis_values(spec.grid.y0_fraction),
                        "initial height as a fraction of [l0 sin(alpha), l0]", "1");
  std::vector<double> y0(alpha.size() * y0_index.size());
  for (int j = 0; j < spec.grid.alpha.count; ++j) {
    for (int k = 0; k < spec.grid.y0_fraction.count; ++k) {
      y0[j * spec.grid.y0_fraction.count + k] = spec.grid.y0(j, k, spec.model.leg_length);
    }
  }
  file.variable<double>("y0", {"alpha", "y0_index"}, y0, "initial height at the start VLO", "m");

  const auto on_grid = [&](h5::Id dataset) {
    h5::write_attribute(dataset.get(), "coordinates", std::string("y0"));
  };
  {
    h5::Id ds =
        file.variable<std::int8_t>("status", kGridDims, as_int8(r.status), "outcome of the stride run");
    write_status_flags(ds.get());
    on_grid(std::move(ds));
  }
  on_grid(
      file.variable<std::int8_t>("strides", kGridDims, r.strides_completed, "VLOs reached after the start"));
  on_grid(file.variable<double>("y_vlo", with(kGridDims, "vlo"), r.y_vlo, "height at each VLO", "m"));
  on_grid(file.variable<double>("vy_vlo", with(kGridDims, "vlo"), r.vy_vlo, "vertical velocity at each VLO",
                                "m s-1"));
  on_grid(file.variable<double>("t_vlo", with(kGridDims, "vlo"), r.t_vlo, "time of each VLO", "s"));
  on_grid(file.variable<double>("step_length", with(kGridDims, "step"), r.step_length,
                                "stance toe at the VLO minus the previous VLO's", "m"));
  on_grid(file.variable<double>("energy_error", kGridDims, r.energy_error,
                                "largest |E(t) - E0| / E0 over the stride run", "1"));
  on_grid(file.variable<double>("t_end", kGridDims, r.t_end, "time the stride run ended", "s"));
  on_grid(file.variable<std::int32_t>("integration_steps", kGridDims, r.integration_steps,
                                      "integrator steps of both runs (RK4 or CVODE)"));
  on_grid(file.variable<std::int8_t>("steps_survived", kGridDims, r.steps_survived,
                                     "touchdowns survived in the survival test (-1: not tested)"));
  {
    h5::Id ds = file.variable<std::int8_t>("survival_status", kGridDims, as_int8(r.survival_status),
                                           "outcome of the survival test");
    write_status_flags(ds.get());
    on_grid(std::move(ds));
  }
  file.close();
}

ScanFile read_scan_file(const std::string& path) {
  const h5::Reader file(path);
  if (!file.has_attribute("slipwalk_file") || file.string_attribute("slipwalk_file") != "scan") {
    throw Error(path + ": not a slipwalk scan file (no slipwalk_file = \"scan\" attribute)");
  }
  const std::int64_t schema = file.int_attribute("slipwalk_schema");
  if (schema != kScanSchemaVersion) {
    throw Error(path + ": scan schema version " + std::to_string(schema) +
                " is not known to this build (it reads " + std::to_string(kScanSchemaVersion) + ")");
  }
  const std::string configuration = file.string_attribute("configuration");
  ScanRun run;
  run.spec = parse_scan_config(configuration, path + " (configuration attribute)");
  if (const std::string problem = validate(run.spec); !problem.empty()) {
    throw Error(path + ": its configuration is invalid: " + problem);
  }
  run.integrator = read_integrator(file);
  run.begin = file.int_attribute("index_begin");
  run.end = file.int_attribute("index_end");
  run.threads = static_cast<int>(file.int_attribute("threads"));
  run.wall_seconds = file.double_attribute("wall_seconds");

  const Grid& g = run.spec.grid;
  const std::vector<hsize_t> grid{hsize_t(g.energy.count), hsize_t(g.alpha.count),
                                  hsize_t(g.y0_fraction.count)};
  const auto extended = [&](int last) {
    std::vector<hsize_t> shape = grid;
    shape.push_back(hsize_t(last));
    return shape;
  };
  const int strides = run.spec.strides;
  ScanResults r(run.spec);
  const auto statuses = [&](const std::string& name) {
    return file.read_enum(name, grid, kFileStatuses, status_name);
  };
  r.status = statuses("status");
  r.strides_completed = file.read<std::int8_t>("strides", grid);
  r.y_vlo = file.read<double>("y_vlo", extended(strides + 1));
  r.vy_vlo = file.read<double>("vy_vlo", extended(strides + 1));
  r.t_vlo = file.read<double>("t_vlo", extended(strides + 1));
  r.step_length = file.read<double>("step_length", extended(strides));
  r.energy_error = file.read<double>("energy_error", grid);
  r.t_end = file.read<double>("t_end", grid);
  r.integration_steps = file.read<std::int32_t>("integration_steps", grid);
  r.steps_survived = file.read<std::int8_t>("steps_survived", grid);
  r.survival_status = statuses("survival_status");
  return {run, std::move(r), configuration};
}

} // namespace slipwalk
