#include <slipwalk/io/scan_file.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <vector>

#include <slipwalk/io/config.hpp>
#include <slipwalk/io/error.hpp>
#include <slipwalk/io/scan_journal.hpp>
#include "dataset_writer.hpp"
#include "file_header.hpp"
#include "h5.hpp"

namespace slipwalk {
namespace {

std::vector<std::string> with(std::vector<std::string> dims, const std::string& last) {
  dims.push_back(last);
  return dims;
}

std::vector<double> axis_values(const Axis& a) {
  std::vector<double> v(a.count);
  for (int i = 0; i < a.count; ++i) v[i] = a.value(i);
  return v;
}

/// The dimensions of the configurations' variables: the free axes in kScanParameters' order.
std::vector<std::string> grid_dims(const Grid& g) {
  std::vector<std::string> dims;
  for (Parameter p : kScanParameters) {
    if (g.axis(p) != nullptr) dims.emplace_back(scan_dimension(p));
  }
  return dims;
}

std::vector<hsize_t> grid_shape(const Grid& g) {
  std::vector<hsize_t> shape;
  for (Parameter p : kScanParameters) {
    if (const Axis* a = g.axis(p)) shape.push_back(hsize_t(a->count));
  }
  return shape;
}

/// The extra dimension of `f`: "vlo", "step", or none.
const char* extra_dimension(const ResultField& f) {
  return f.per == ResultField::Per::vlo ? "vlo" : f.per == ResultField::Per::step ? "step" : nullptr;
}

std::vector<std::string> field_dims(const ResultField& f, const Grid& g) {
  const char* extra = extra_dimension(f);
  return extra ? with(grid_dims(g), extra) : grid_dims(g);
}

/// `count` values of `f` from slot `first` of `r`, as the Values of a Dataset.
Values field_values(const ResultField& f, const ScanResults& r, std::int64_t first, std::int64_t count) {
  const std::int64_t width = f.width(r.strides);
  const void* data = f.data(const_cast<ScanResults&>(r));
  const std::size_t offset = std::size_t(first * width);
  const std::size_t n = std::size_t(count * width);
  switch (f.type) {
  case FieldType::float64: return std::span<const double>(static_cast<const double*>(data) + offset, n);
  case FieldType::int8:
    return std::span<const std::int8_t>(static_cast<const std::int8_t*>(data) + offset, n);
  case FieldType::int32: break;
  }
  return std::span<const std::int32_t>(static_cast<const std::int32_t*>(data) + offset, n);
}

void add_field_attributes(const ResultField& f, std::vector<Attribute>& attributes) {
  attributes.push_back({"coordinates", std::string("y0")});
  if (f.status) {
    FlagSet flags = flag_set(kFileStatuses, kStatusNames);
    attributes.push_back({"flag_values", std::move(flags.values)});
    attributes.push_back({"flag_meanings", std::move(flags.meanings)});
  }
}

} // namespace

std::int64_t ResultField::width(int strides) const {
  return per == Per::vlo ? strides + 1 : per == Per::step ? strides : 1;
}

std::size_t ResultField::element_size() const {
  return type == FieldType::float64 ? sizeof(double) : type == FieldType::int8 ? 1 : sizeof(std::int32_t);
}

const std::array<ResultField, 11> kResultFields{{
    {"status", "outcome of the stride run", "", FieldType::int8, ResultField::Per::configuration, true,
     [](ScanResults& r) -> void* { return r.status.data(); }},
    {"strides", "VLOs reached after the start", "", FieldType::int8, ResultField::Per::configuration, false,
     [](ScanResults& r) -> void* { return r.strides_completed.data(); }},
    {"y_vlo", "height at each VLO", "m", FieldType::float64, ResultField::Per::vlo, false,
     [](ScanResults& r) -> void* { return r.y_vlo.data(); }},
    {"vy_vlo", "vertical velocity at each VLO", "m s-1", FieldType::float64, ResultField::Per::vlo, false,
     [](ScanResults& r) -> void* { return r.vy_vlo.data(); }},
    {"t_vlo", "time of each VLO", "s", FieldType::float64, ResultField::Per::vlo, false,
     [](ScanResults& r) -> void* { return r.t_vlo.data(); }},
    {"step_length", "stance toe at the VLO minus the previous VLO's", "m", FieldType::float64,
     ResultField::Per::step, false, [](ScanResults& r) -> void* { return r.step_length.data(); }},
    {"energy_error", "largest |E(t) - E0| / E0 over the stride run", "1", FieldType::float64,
     ResultField::Per::configuration, false, [](ScanResults& r) -> void* { return r.energy_error.data(); }},
    {"t_end", "time the stride run ended", "s", FieldType::float64, ResultField::Per::configuration, false,
     [](ScanResults& r) -> void* { return r.t_end.data(); }},
    {"integration_steps", "integrator steps of both runs (RK4 or CVODE)", "", FieldType::int32,
     ResultField::Per::configuration, false,
     [](ScanResults& r) -> void* { return r.integration_steps.data(); }},
    {"steps_survived", "touchdowns survived in the survival test (-1: not tested)", "", FieldType::int8,
     ResultField::Per::configuration, false, [](ScanResults& r) -> void* { return r.steps_survived.data(); }},
    {"survival_status", "outcome of the survival test", "", FieldType::int8, ResultField::Per::configuration,
     true, [](ScanResults& r) -> void* { return r.survival_status.data(); }},
}};

std::size_t record_bytes(int strides) {
  std::size_t bytes = 0;
  for (const ResultField& f : kResultFields) bytes += f.element_size() * std::size_t(f.width(strides));
  return bytes;
}

void append_result_bytes(const ScanResults& r, std::string& out) {
  for (const ResultField& f : kResultFields) {
    const char* data = static_cast<const char*>(f.data(const_cast<ScanResults&>(r)));
    out.append(data, f.element_size() * std::size_t(f.width(r.strides) * r.size));
  }
}

bool set_from_result_bytes(ScanResults& r, const char* bytes, std::size_t size) {
  if (size != record_bytes(r.strides) * std::size_t(r.size)) return false;
  for (const ResultField& f : kResultFields) {
    const std::size_t n = f.element_size() * std::size_t(f.width(r.strides) * r.size);
    std::memcpy(f.data(r), bytes, n);
    bytes += n;
  }
  // The statuses as the scan file's reader checks them: only values of their enumeration.
  const auto known = [](Status s) {
    return std::find(kFileStatuses.begin(), kFileStatuses.end(), s) != kFileStatuses.end();
  };
  return std::all_of(r.status.begin(), r.status.end(), known) &&
         std::all_of(r.survival_status.begin(), r.survival_status.end(), known);
}

Dataset scan_layout(const ScanRun& run, const Provenance& provenance) {
  const ScanSpec& spec = run.spec;
  const Grid& grid = spec.grid;
  Dataset d;
  d.add_attributes(header_attributes("scan", kScanSchemaVersion,
                                     "slipwalk scan of the bipedal spring-mass walker", provenance));
  d.add_attributes({{"rules", std::string(rules_name(spec.rules))}});
  d.add_attributes(integrator_attributes(run.integrator));
  // The model's parameters that are fixed; those on an axis are its coordinates.
  for (const Attribute& a : model_attributes(spec.model)) {
    const auto p = std::find_if(kScanParameters.begin(), kScanParameters.end(),
                                [&](Parameter i) { return parameter_name(i) == a.name; });
    if (p == kScanParameters.end() || grid.axis(*p) == nullptr) d.add_attributes({a});
  }
  if (!grid.extra_axis(Parameter::vy0)) d.add_attributes({{"vy0", grid.vy0}});
  if (grid.y0_absolute) d.add_attributes({{"y0_absolute", std::int64_t{1}}});
  d.add_attributes({{"dt", spec.dt},
                    {"strides", std::int64_t{spec.strides}},
                    {"survival_dt", spec.survival_dt},
                    {"survival_steps", std::int64_t{spec.survival_steps}},
                    {"max_stride_time", spec.max_stride_time},
                    {"locate_events", std::int64_t{spec.locate_events}},
                    {"index_begin", run.begin},
                    {"index_end", run.end},
                    {"threads", std::int64_t{run.threads}},
                    {"processes", std::int64_t{run.processes}},
                    {"wall_seconds", run.wall_seconds},
                    {"configuration", to_toml(spec)}});

  for (Parameter p : kScanParameters) {
    const Axis* a = grid.axis(p);
    if (a == nullptr) continue;
    if (p == Parameter::y0) {
      d.add_dimension(std::string(scan_dimension(p)), index_values(a->count), "",
                      "index of the initial height");
    } else {
      d.add_dimension(std::string(scan_dimension(p)), axis_values(*a), std::string(parameter_units(p)),
                      std::string(info(p).long_name));
    }
  }
  d.add_dimension("vlo", index_values(spec.strides + 1), "", "VLO number, 0 the start");
  d.add_dimension("step", index_values(spec.strides, 1), "", "stride number");

  if (!grid.y0_absolute) {
    d.add_variable("y0_fraction", {"y0_index"}, axis_values(grid.y0_fraction),
                   "initial height as a fraction of [l0 sin(alpha), l0]", "1");
  }
  // y0 on (alpha, y0_index), and on leg_length too where that is an axis.
  const std::optional<Axis>& l0 = grid.extra_axis(Parameter::leg_length);
  const int lengths = l0 ? l0->count : 1;
  std::vector<double> y0(std::size_t(grid.alpha.count) * grid.y0_fraction.count * lengths);
  std::size_t i = 0;
  for (int j = 0; j < grid.alpha.count; ++j) {
    for (int k = 0; k < grid.y0_fraction.count; ++k) {
      for (int l = 0; l < lengths; ++l) y0[i++] = grid.y0(j, k, l0 ? l0->value(l) : spec.model.leg_length);
    }
  }
  std::vector<std::string> y0_dims{"alpha", "y0_index"};
  if (l0) y0_dims.emplace_back("leg_length");
  d.add_variable("y0", y0_dims, std::move(y0), "initial height at the start VLO", "m");
  return d;
}

Dataset scan_dataset(const ScanRun& run, const ScanResults& r, const Provenance& provenance) {
  Dataset d = scan_layout(run, provenance);
  for (const ResultField& f : kResultFields) {
    Variable& v = d.add_variable(f.name, field_dims(f, run.spec.grid), field_values(f, r, 0, r.size),
                                 f.long_name, f.units);
    add_field_attributes(f, v.attributes);
  }
  return d;
}

struct ScanFileWriter::Streams {
  h5::Writer file;
  std::vector<h5::Id> variables; ///< in kResultFields' order
};

ScanFileWriter::ScanFileWriter(const std::string& path, const ScanRun& run, const Provenance& provenance,
                               bool compressed)
    : strides_(run.spec.strides) {
  streams_ = std::make_unique<Streams>(Streams{h5::Writer(path, h5::Storage::disk), {}});
  write_into(streams_->file, scan_layout(run, provenance));
  for (const ResultField& f : kResultFields) {
    std::vector<Attribute> attributes;
    add_field_attributes(f, attributes);
    const std::vector<std::string> dims = field_dims(f, run.spec.grid);
    const h5::Compression compression = compressed ? h5::Compression::deflate : h5::Compression::none;
    h5::Id v;
    switch (f.type) {
    case FieldType::float64:
      v = streams_->file.streamed_variable<double>(f.name, dims, f.long_name, f.units, compression);
      break;
    case FieldType::int8:
      v = streams_->file.streamed_variable<std::int8_t>(f.name, dims, f.long_name, f.units, compression);
      break;
    case FieldType::int32:
      v = streams_->file.streamed_variable<std::int32_t>(f.name, dims, f.long_name, f.units, compression);
      break;
    }
    write_attributes(v.get(), attributes);
    streams_->variables.push_back(std::move(v));
  }
}

ScanFileWriter::~ScanFileWriter() = default;

void ScanFileWriter::write(const ScanResults& r) {
  for (std::size_t i = 0; i < kResultFields.size(); ++i) {
    const ResultField& f = kResultFields[i];
    const hsize_t first = hsize_t(r.first * f.width(strides_));
    std::visit(
        [&](const auto& values) {
          using T = typename std::decay_t<decltype(values)>::value_type;
          streams_->file.write_range(streams_->variables[i].get(), first,
                                     std::span<const std::remove_const_t<T>>(values.data(), values.size()));
        },
        field_values(f, r, 0, r.size));
  }
}

void ScanFileWriter::close() {
  streams_->variables.clear();
  streams_->file.close();
}

void write_scan_file(const std::string& path, const ScanRun& run, const ScanResults& r,
                     const Provenance& provenance) {
  write_dataset(path, scan_dataset(run, r, provenance));
}

namespace {

/// The root attributes that say how and when a scan was run, not what it is: not compared with
/// its configuration.
std::vector<std::string> run_attributes() {
  std::vector<std::string> names{"index_begin", "index_end",    "threads",
                                 "processes",   "wall_seconds", "configuration"};
  for (const Attribute& a : header_attributes("scan", kScanSchemaVersion, "", Provenance{})) {
    names.push_back(a.name);
  }
  return names;
}

std::string shown(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", v);
  return text;
}

/// Throws unless the root attribute `a` of `file` holds the value its configuration gives.
void check_attribute(const h5::Reader& file, const Attribute& a) {
  const std::string where = file.path() + ": ";
  if (!file.has_attribute(a.name)) throw Error(where + "has no attribute " + a.name);
  const std::string said =
      where + "its configuration attribute disagrees with its attribute " + a.name + " (";
  if (const auto* text = std::get_if<std::string>(&a.value)) {
    const std::string stored = file.string_attribute(a.name);
    if (stored != *text) throw Error(said + excerpt(stored, 60) + " in the file, " + *text + " configured)");
  } else if (const auto* number = std::get_if<double>(&a.value)) {
    const double stored = file.double_attribute(a.name);
    if (!(stored == *number))
      throw Error(said + shown(stored) + " in the file, " + shown(*number) + " configured)");
  } else if (const auto* integer = std::get_if<std::int64_t>(&a.value)) {
    const std::int64_t stored = file.int_attribute(a.name);
    if (stored != *integer) {
      throw Error(said + std::to_string(stored) + " in the file, " + std::to_string(*integer) +
                  " configured)");
    }
  }
}

/// Throws unless the coordinate or variable `v` of the file holds what its configuration gives:
/// the same shape, and values finite, monotonic along a dimension, and equal to the layout's.
void check_coordinate(const h5::Reader& file, const Dataset& layout, const Variable& v, bool dimension) {
  const std::string where = file.path() + ": " + (dimension ? "coordinate " : "variable ") + v.name;
  std::vector<hsize_t> shape;
  for (const std::string& d : v.dims) shape.push_back(layout.dimension_size(d));
  if (!file.has(v.name)) throw Error(file.path() + ": has no variable " + v.name);
  if (file.shape(v.name) != shape) {
    throw Error(where + " does not have the shape its configuration attribute gives it");
  }
  if (const auto* indices = std::get_if<std::vector<std::int32_t>>(&v.values)) {
    const std::int32_t first = indices->empty() ? 0 : indices->front();
    file.index_dimension(v.name, first);
    return;
  }
  const std::vector<double>& expected = std::get<std::vector<double>>(v.values);
  const std::vector<double> stored = file.read<double>(v.name, shape);
  for (std::size_t i = 0; i < stored.size(); ++i) {
    if (!std::isfinite(stored[i])) throw Error(where + " is not finite at index " + std::to_string(i));
  }
  if (dimension) {
    for (std::size_t i = 2; i < stored.size(); ++i) {
      if ((stored[i] - stored[i - 1] > 0.0) != (stored[1] - stored[0] > 0.0) || stored[i] == stored[i - 1]) {
        throw Error(where + " is not monotonic at index " + std::to_string(i));
      }
    }
  }
  for (std::size_t i = 0; i < stored.size(); ++i) {
    if (stored[i] != expected[i]) {
      throw Error(file.path() + ": its configuration attribute disagrees with " +
                  (dimension ? "coordinate " : "variable ") + v.name + " at index " + std::to_string(i) +
                  " (" + shown(stored[i]) + " in the file, " + shown(expected[i]) + " configured)");
    }
  }
}

/// Throws unless the attributes of the run (not of the configuration) are possible.
void check_run(const std::string& path, const ScanRun& run, std::int64_t size) {
  const auto refuse = [&](const std::string& what) { throw Error(path + ": " + what); };
  if (run.begin < 0 || run.end < run.begin || run.end > size) {
    refuse("index_begin " + std::to_string(run.begin) + " and index_end " + std::to_string(run.end) +
           " are not a range of its " + std::to_string(size) + " configurations");
  }
  if (run.threads < 1) refuse("threads " + std::to_string(run.threads) + " is not at least 1");
  if (run.processes < 1) refuse("processes " + std::to_string(run.processes) + " is not at least 1");
  if (!(run.wall_seconds >= 0.0) || !std::isfinite(run.wall_seconds)) {
    refuse("wall_seconds " + shown(run.wall_seconds) + " is not a finite time");
  }
}

} // namespace

ScanFileReader::ScanFileReader(const std::string& path) {
  if (is_scan_journal(path)) {
    throw Error(path +
                ": a partial scan (an unfinished scan_grid's journal), not a scan file; finish it with "
                "scan_grid --resume");
  }
  file_ = std::make_unique<const h5::Reader>(path);
  const h5::Reader& file = *file_;
  if (!file.has_attribute("slipwalk_file") || file.string_attribute("slipwalk_file") != "scan") {
    throw Error(path + ": not a slipwalk scan file (no slipwalk_file = \"scan\" attribute)");
  }
  const std::int64_t schema = file.int_attribute("slipwalk_schema");
  if (schema != kScanSchemaVersion) {
    throw Error(path + ": scan schema version " + std::to_string(schema) +
                " is not known to this build (it reads " + std::to_string(kScanSchemaVersion) + ")");
  }
  configuration_ = file.string_attribute("configuration");
  run_.spec = parse_scan_config(configuration_, path + " (configuration attribute)");
  if (const std::string problem = validate(run_.spec); !problem.empty()) {
    throw Error(path + ": its configuration is invalid: " + problem);
  }
  run_.integrator = read_integrator(file);
  run_.begin = file.int_attribute("index_begin");
  run_.end = file.int_attribute("index_end");
  const auto count = [&](const char* name) {
    const std::int64_t v = file.int_attribute(name);
    return static_cast<int>(std::clamp<std::int64_t>(v, -1, std::numeric_limits<int>::max()));
  };
  run_.threads = count("threads");
  // Files from before MPI have no `processes`: one.
  run_.processes = file.has_attribute("processes") ? count("processes") : 1;
  run_.wall_seconds = file.double_attribute("wall_seconds");
  check_run(path, run_, size());

  // The file against itself: what the writer derives from the configuration, derived again.
  const Dataset layout = scan_layout(run_, Provenance{});
  const std::vector<std::string> skipped = run_attributes();
  for (const Attribute& a : layout.attributes) {
    if (std::find(skipped.begin(), skipped.end(), a.name) == skipped.end()) check_attribute(file, a);
  }
  for (const Variable& v : layout.dimensions) check_coordinate(file, layout, v, true);
  for (const Variable& v : layout.variables) check_coordinate(file, layout, v, false);
  for (const ResultField& f : kResultFields) {
    std::vector<hsize_t> shape = grid_shape(run_.spec.grid);
    if (f.per != ResultField::Per::configuration) shape.push_back(hsize_t(f.width(run_.spec.strides)));
    if (file.shape(f.name) != shape) throw Error(path + ": " + f.name + " does not have the expected shape");
  }
}

ScanFileReader::~ScanFileReader() = default;

const std::string& ScanFileReader::path() const { return file_->path(); }

ScanResults ScanFileReader::read(std::int64_t first, std::int64_t count) const {
  const ScanSpec& spec = run_.spec;
  const std::vector<hsize_t> grid = grid_shape(spec.grid);
  ScanResults r(spec, first, count);
  for (const ResultField& f : kResultFields) {
    std::vector<hsize_t> shape = grid;
    if (f.per != ResultField::Per::configuration) shape.push_back(hsize_t(f.width(spec.strides)));
    const hsize_t width = hsize_t(f.width(spec.strides));
    const h5::Range range{hsize_t(first) * width, hsize_t(count) * width};
    void* data = f.data(r);
    const auto copy = [&](const auto& values) {
      std::copy(values.begin(), values.end(), static_cast<std::decay_t<decltype(values[0])>*>(data));
    };
    switch (f.type) {
    case FieldType::float64: copy(file_->read<double>(f.name, shape, range)); break;
    case FieldType::int32: copy(file_->read<std::int32_t>(f.name, shape, range)); break;
    case FieldType::int8:
      if (f.status) {
        copy(file_->read_flags(f.name, shape, flag_set(kFileStatuses, kStatusNames), range));
      } else {
        copy(file_->read<std::int8_t>(f.name, shape, range));
      }
      break;
    }
  }
  const int strides = spec.strides;
  for (std::int64_t n = 0; n < count; ++n) {
    const auto refuse = [&](const std::string& what) {
      throw Error(path() + ": configuration " + std::to_string(first + n) + " " + what);
    };
    const int done = r.strides_completed[n];
    if (done < 0 || done > strides) {
      refuse("has strides " + std::to_string(done) + ", outside 0 to the scan's " + std::to_string(strides));
    }
    if (r.status[n] == Status::ok && done != strides) {
      refuse("has status ok but strides " + std::to_string(done) + " of " + std::to_string(strides));
    }
    const int survived = r.steps_survived[n];
    if (survived < -1 || survived > spec.survival_steps) {
      refuse("has steps_survived " + std::to_string(survived) + ", outside -1 to the survival test's " +
             std::to_string(spec.survival_steps));
    }
    if (r.integration_steps[n] < 0) {
      refuse("has integration_steps " + std::to_string(r.integration_steps[n]) + ", below 0");
    }
    if (r.status[n] != Status::ok) continue;
    for (int k = 0; k <= strides; ++k) {
      const std::int64_t at = n * (strides + 1) + k;
      if (!std::isfinite(r.y_vlo[at]) || !std::isfinite(r.vy_vlo[at]) || !std::isfinite(r.t_vlo[at])) {
        refuse("completed its strides but its VLO " + std::to_string(k) + " is not finite");
      }
    }
  }
  return r;
}

ScanFile read_scan_file(const std::string& path) {
  const ScanFileReader file(path);
  return {file.run(), file.read(0, file.size()), file.configuration()};
}

} // namespace slipwalk
