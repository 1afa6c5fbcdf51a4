#include <slipwalk/io/walk_file.hpp>

#include <cmath>
#include <cstdint>
#include <string>

#include <slipwalk/io/error.hpp>
#include "file_header.hpp"
#include "h5.hpp"
#include "json.hpp"

namespace slipwalk {
namespace {

int int_in(const h5::Reader& file, const std::string& name, std::int64_t low, std::int64_t high) {
  const std::int64_t v = file.int_attribute(name);
  if (v < low || v > high) {
    throw Error(file.path() + ": attribute " + name + " = " + std::to_string(v) + " lies outside [" +
                std::to_string(low) + ", " + std::to_string(high) + "]");
  }
  return static_cast<int>(v);
}

Status status_named(const h5::Reader& file, const std::string& name) {
  for (Status s : kFileStatuses) {
    if (s != Status::not_run && status_name(s) == name) return s;
  }
  throw Error(file.path() + ": status " + quote(name) + " is not the outcome of a walk");
}

} // namespace

Dataset walk_dataset(const WalkSpec& spec, const WalkResult& r, const Provenance& provenance) {
  Dataset d;
  d.add_attributes(header_attributes("walk", kWalkSchemaVersion,
                                     "slipwalk: one walk of the bipedal spring-mass walker", provenance));
  d.add_attributes({{"rules", std::string(rules_name(spec.rules))}, {"integrator", std::string("rk4")}});
  d.add_attributes(model_attributes(spec.model));
  d.add_attributes({{"energy", spec.energy},
                    {"alpha", spec.touchdown_angle},
                    {"start_y", spec.start.y},
                    {"start_vy", spec.start.vy},
                    {"dt", spec.dt},
                    {"steps", std::int64_t{spec.steps}},
                    {"max_stride_time", spec.max_stride_time},
                    {"every", std::int64_t{spec.sample_every}},
                    {"status", std::string(status_name(r.status))},
                    {"t_end", r.end_time},
                    {"steps_taken", std::int64_t{r.steps}},
                    {"strides", std::int64_t{r.strides}},
                    {"max_energy_error", r.max_energy_error},
                    {"integration_steps", r.integration_steps}});
  d.add_dimension("sample", index_values(r.samples.size()), "", "index of the trajectory sample");
  d.add_dimension("event", index_values(r.events.size()), "", "index of the event");
  d.add_dimension("leg", index_values(2, 1), "", "leg, 1 the stance leg of the start");
  add_fields(d, "sample", kTrajectoryFields, std::span<const TrajectorySample>(r.samples));
  add_fields(d, "event", kEventFields, std::span<const TrajectoryEvent>(r.events));
  return d;
}

void write_walk_file(const std::string& path, const WalkSpec& spec, const WalkResult& result,
                     const Provenance& provenance) {
  write_dataset(path, walk_dataset(spec, result, provenance));
}

std::string walk_json(const WalkResult& r) {
  std::vector<Json> events;
  for (const TrajectoryEvent& e : r.events) add_json(events.emplace_back(Json::object()), e, kEventFields);
  std::vector<Json> samples;
  for (const TrajectorySample& s : r.samples) {
    add_json(samples.emplace_back(Json::object()), s, kTrajectoryFields, 2);
  }
  return json_document({{"events", events}, {"samples", samples}});
}

WalkFile read_walk_file(const std::string& path) {
  const h5::Reader file(path);
  check_header(file, "walk", kWalkSchemaVersion);
  WalkFile w;
  w.provenance = read_provenance(file);
  WalkSpec& spec = w.spec;
  spec.rules = read_rules(file);
  if (read_integrator(file).name != "rk4") throw Error(path + ": a walk file's integrator is rk4");
  spec.model = read_model(file);
  spec.energy = file.double_attribute("energy");
  spec.touchdown_angle = file.double_attribute("alpha");
  spec.start = {file.double_attribute("start_y"), file.double_attribute("start_vy")};
  spec.dt = file.double_attribute("dt");
  spec.steps = int_in(file, "steps", 1, kMaxWalkSteps);
  spec.max_stride_time = file.double_attribute("max_stride_time");
  spec.sample_every = int_in(file, "every", 1, INT32_MAX);
  if (const std::string problem = validate(spec); !problem.empty()) {
    throw Error(path + ": its settings are invalid: " + problem);
  }
  WalkResult& r = w.result;
  r.status = status_named(file, file.string_attribute("status"));
  r.end_time = file.double_attribute("t_end");
  r.steps = int_in(file, "steps_taken", 0, spec.steps);
  r.strides = int_in(file, "strides", 0, INT32_MAX);
  r.max_energy_error = file.double_attribute("max_energy_error");
  r.integration_steps = file.int_attribute("integration_steps");

  if (file.index_dimension("leg", 1) != 2) throw Error(path + ": its legs are not 1 and 2");
  const hsize_t samples = file.index_dimension("sample", 0);
  const hsize_t events = file.index_dimension("event", 0);
  r.samples.resize(samples);
  r.events.resize(events);
  h5::read_fields(file, kTrajectoryFields, r.samples, 2);
  h5::read_fields(file, kEventFields, r.events, 2);
  // The file against itself: times finite and in order, within the walk's end.
  const auto in_order = [&](const char* name, hsize_t count, auto time) {
    double before = 0.0;
    for (hsize_t i = 0; i < count; ++i) {
      const double t = time(i);
      if (!std::isfinite(t) || t < before || t > r.end_time) {
        throw Error(path + ": " + name + " at index " + std::to_string(i) +
                    " is not a time in order within the walk's end, t_end");
      }
      before = t;
    }
  };
  if (!std::isfinite(r.end_time) || r.end_time < 0.0) throw Error(path + ": t_end is not a time");
  in_order("t", samples, [&](hsize_t i) { return r.samples[i].t; });
  in_order("event_time", events, [&](hsize_t i) { return r.events[i].event.t; });
  for (hsize_t i = 0; i < events; ++i) {
    const TrajectoryEvent& e = r.events[i];
    if (e.leg != 1 && e.leg != 2) throw Error(path + ": event_leg holds " + std::to_string(e.leg));
    r.events[i].event.status = e.event.kind == EventKind::end ? r.status : Status::running;
  }
  return w;
}

} // namespace slipwalk
