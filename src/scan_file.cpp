#include <slipwalk/io/scan_file.hpp>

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

std::vector<double> axis_values(const Axis& a) {
  std::vector<double> v(a.count);
  for (int i = 0; i < a.count; ++i) v[i] = a.value(i);
  return v;
}

std::span<const std::int8_t> as_int8(const std::vector<Status>& s) {
  return {reinterpret_cast<const std::int8_t*>(s.data()), s.size()};
}

} // namespace

Dataset scan_dataset(const ScanRun& run, const ScanResults& r, const Provenance& provenance) {
  const ScanSpec& spec = run.spec;
  Dataset d;
  d.add_attributes(header_attributes("scan", kScanSchemaVersion,
                                     "slipwalk scan of the bipedal spring-mass walker", provenance));
  d.add_attributes({{"rules", std::string(rules_name(spec.rules))}});
  d.add_attributes(integrator_attributes(run.integrator));
  d.add_attributes(model_attributes(spec.model));
  d.add_attributes({{"dt", spec.dt},
                    {"strides", std::int64_t{spec.strides}},
                    {"survival_dt", spec.survival_dt},
                    {"survival_steps", std::int64_t{spec.survival_steps}},
                    {"max_stride_time", spec.max_stride_time},
                    {"locate_events", std::int64_t{spec.locate_events}},
                    {"index_begin", run.begin},
                    {"index_end", run.end},
                    {"threads", std::int64_t{run.threads}},
                    {"wall_seconds", run.wall_seconds},
                    {"configuration", to_toml(spec)}});

  d.add_dimension("energy", axis_values(spec.grid.energy), "J", "total mechanical energy");
  d.add_dimension("alpha", axis_values(spec.grid.alpha), "rad", "leg angle at touchdown from the horizontal");
  d.add_dimension("y0_index", index_values(spec.grid.y0_fraction.count), "", "index of the initial height");
  d.add_dimension("vlo", index_values(spec.strides + 1), "", "VLO number, 0 the start");
  d.add_dimension("step", index_values(spec.strides, 1), "", "stride number");

  d.add_variable("y0_fraction", {"y0_index"}, axis_values(spec.grid.y0_fraction),
                 "initial height as a fraction of [l0 sin(alpha), l0]", "1");
  std::vector<double> y0(std::size_t(spec.grid.alpha.count) * spec.grid.y0_fraction.count);
  for (int j = 0; j < spec.grid.alpha.count; ++j) {
    for (int k = 0; k < spec.grid.y0_fraction.count; ++k) {
      y0[j * spec.grid.y0_fraction.count + k] = spec.grid.y0(j, k, spec.model.leg_length);
    }
  }
  d.add_variable("y0", {"alpha", "y0_index"}, std::move(y0), "initial height at the start VLO", "m");

  // Every per-configuration variable refers to `r` and has y0 as a coordinate.
  const auto on_grid = [&](std::string name, std::vector<std::string> dims, Values values,
                           std::string long_name, std::string units = "") -> Variable& {
    Variable& v = d.add_variable(std::move(name), std::move(dims), std::move(values), std::move(long_name),
                                 std::move(units));
    v.attributes.push_back({"coordinates", std::string("y0")});
    return v;
  };
  const auto status_flags = [](Variable& v) {
    FlagSet flags = flag_set(kFileStatuses, status_name);
    v.attributes.push_back({"flag_values", std::move(flags.values)});
    v.attributes.push_back({"flag_meanings", std::move(flags.meanings)});
  };
  status_flags(on_grid("status", kGridDims, as_int8(r.status), "outcome of the stride run"));
  on_grid("strides", kGridDims, std::span<const std::int8_t>(r.strides_completed),
          "VLOs reached after the start");
  on_grid("y_vlo", with(kGridDims, "vlo"), std::span<const double>(r.y_vlo), "height at each VLO", "m");
  on_grid("vy_vlo", with(kGridDims, "vlo"), std::span<const double>(r.vy_vlo),
          "vertical velocity at each VLO", "m s-1");
  on_grid("t_vlo", with(kGridDims, "vlo"), std::span<const double>(r.t_vlo), "time of each VLO", "s");
  on_grid("step_length", with(kGridDims, "step"), std::span<const double>(r.step_length),
          "stance toe at the VLO minus the previous VLO's", "m");
  on_grid("energy_error", kGridDims, std::span<const double>(r.energy_error),
          "largest |E(t) - E0| / E0 over the stride run", "1");
  on_grid("t_end", kGridDims, std::span<const double>(r.t_end), "time the stride run ended", "s");
  on_grid("integration_steps", kGridDims, std::span<const std::int32_t>(r.integration_steps),
          "integrator steps of both runs (RK4 or CVODE)");
  on_grid("steps_survived", kGridDims, std::span<const std::int8_t>(r.steps_survived),
          "touchdowns survived in the survival test (-1: not tested)");
  status_flags(
      on_grid("survival_status", kGridDims, as_int8(r.survival_status), "outcome of the survival test"));
  return d;
}

void write_scan_file(const std::string& path, const ScanRun& run, const ScanResults& r,
                     const Provenance& provenance) {
  write_dataset(path, scan_dataset(run, r, provenance));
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
