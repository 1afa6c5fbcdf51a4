#include <slipwalk/io/walk_file.hpp>

#include <cmath>
#include <limits>
#include <numeric>
#include <vector>

#include <slipwalk/io/error.hpp>
#include "file_header.hpp"
#include "h5.hpp"

namespace slipwalk {
namespace {

using Sample = TrajectorySample;
using Step = TrajectoryEvent;

// The walk file's variables: each field written once, here, for the writer and the reader.

/// A number of each sample: a variable on (sample).
struct SampleField {
  const char* name;
  const char* long_name;
  const char* units;
  double& (*of)(Sample&);
};
const SampleField kSampleFields[] = {
    {"t", "time", "s", [](Sample& s) -> double& { return s.t; }},
    {"x", "horizontal position of the mass", "m", [](Sample& s) -> double& { return s.state.x; }},
    {"y", "height of the mass", "m", [](Sample& s) -> double& { return s.state.y; }},
    {"vx", "horizontal velocity", "m s-1", [](Sample& s) -> double& { return s.state.vx; }},
    {"vy", "vertical velocity", "m s-1", [](Sample& s) -> double& { return s.state.vy; }},
    {"kinetic_energy", "kinetic energy of the mass", "J",
     [](Sample& s) -> double& { return s.energy.kinetic; }},
    {"potential_energy", "gravitational potential energy m g y", "J",
     [](Sample& s) -> double& { return s.energy.gravitational; }},
    {"spring_energy", "energy stored in the springs of the legs in contact", "J",
     [](Sample& s) -> double& { return s.energy.spring; }},
};

/// A number of each leg (0: leg 1) of each sample: a variable on (sample, leg).
struct LegField {
  const char* name;
  const char* long_name;
  const char* units;
  double& (*of)(Sample&, int leg);
};
const LegField kLegFields[] = {
    {"toe", "toe position of each leg (NaN while it swings)", "m",
     [](Sample& s, int leg) -> double& { return s.toe[leg]; }},
    {"grf_vertical", "vertical ground reaction force through each leg", "N",
     [](Sample& s, int leg) -> double& { return s.force[leg].vertical; }},
    {"grf_horizontal", "horizontal ground reaction force through each leg (negative: braking)", "N",
     [](Sample& s, int leg) -> double& { return s.force[leg].horizontal; }},
};

/// A number of each event: a variable on (event). The step length is apart: NaN in the file
/// where the event is not a VLO (0 in memory).
struct EventField {
  const char* name;
  const char* long_name;
  const char* units;
  double& (*of)(Step&);
};
const EventField kEventFields[] = {
    {"event_time", "time of the event", "s", [](Step& e) -> double& { return e.event.t; }},
    {"event_x", "horizontal position at the event, after its reset", "m",
     [](Step& e) -> double& { return e.event.state.x; }},
    {"event_y", "height at the event", "m", [](Step& e) -> double& { return e.event.state.y; }},
    {"event_vx", "horizontal velocity at the event", "m s-1",
     [](Step& e) -> double& { return e.event.state.vx; }},
    {"event_vy", "vertical velocity at the event", "m s-1",
     [](Step& e) -> double& { return e.event.state.vy; }},
    {"event_toe", "touchdown: the new toe; take-off: the toe leaving; otherwise the stance toe", "m",
     [](Step& e) -> double& { return e.event.toe; }},
    {"event_energy_error", "(E - E0) / E0 at the event", "1",
     [](Step& e) -> double& { return e.energy_error; }},
};
constexpr const char* kStepLength = "event_step_length";

const std::vector<std::string> kOnSample{"sample"};
const std::vector<std::string> kOnLeg{"sample", "leg"};
const std::vector<std::string> kOnEvent{"event"};

std::vector<std::int32_t> iota(std::size_t count, int first) {
  std::vector<std::int32_t> v(count);
  std::iota(v.begin(), v.end(), first);
  return v;
}

/// `of` of every item, as a variable's data. The fields' accessors serve the reader and the
/// writer, so they take the item by reference; the writer only reads through them.
template <class T, class Item, class Of>
std::vector<T> column(const std::vector<Item>& items, Of of) {
  std::vector<T> v;
  v.reserve(items.size());
  for (const Item& item : items) v.push_back(static_cast<T>(of(const_cast<Item&>(item))));
  return v;
}

void write_settings(hid_t root, const WalkSpec& spec, const WalkResult& r) {
  h5::write_attribute(root, "rules", std::string(rules_name(spec.rules)));
  write_integrator(root, Integrator{});
  write_model(root, spec.model);
  h5::write_attribute(root, "energy", spec.energy);
  h5::write_attribute(root, "alpha", spec.touchdown_angle);
  h5::write_attribute(root, "start_y", spec.start.y);
  h5::write_attribute(root, "start_vy", spec.start.vy);
  h5::write_attribute(root, "dt", spec.dt);
  h5::write_attribute(root, "steps", std::int64_t{spec.steps});
  h5::write_attribute(root, "max_stride_time", spec.max_stride_time);
  h5::write_attribute(root, "every", std::int64_t{spec.sample_every});
  h5::write_attribute(root, "status", std::string(status_name(r.status)));
  h5::write_attribute(root, "t_end", r.end_time);
  h5::write_attribute(root, "steps_taken", std::int64_t{r.steps});
  h5::write_attribute(root, "strides", std::int64_t{r.strides});
  h5::write_attribute(root, "max_energy_error", r.max_energy_error);
  h5::write_attribute(root, "integration_steps", r.integration_steps);
}

void write_samples(h5::Writer& file, const std::vector<Sample>& samples) {
  for (const SampleField& f : kSampleFields) {
    file.variable<double>(f.name, kOnSample, column<double>(samples, f.of), f.long_name, f.units);
  }
  {
    const h5::Id ds = file.variable<std::int8_t>(
        "phase", kOnSample, column<std::int8_t>(samples, [](Sample& s) { return s.phase; }),
        "phase of the walker after the step");
    h5::write_flags(ds.get(), kPhases, phase_name);
  }
  for (const LegField& f : kLegFields) {
    std::vector<double> v;
    v.reserve(2 * samples.size());
    for (const Sample& s : samples) {
      for (int leg = 0; leg < 2; ++leg) v.push_back(f.of(const_cast<Sample&>(s), leg));
    }
    file.variable<double>(f.name, kOnLeg, v, f.long_name, f.units);
  }
}

void write_events(h5::Writer& file, const std::vector<Step>& events) {
  for (const EventField& f : kEventFields) {
    file.variable<double>(f.name, kOnEvent, column<double>(events, f.of), f.long_name, f.units);
  }
  {
    const h5::Id ds = file.variable<std::int8_t>(
        "event_kind", kOnEvent, column<std::int8_t>(events, [](Step& e) { return e.event.kind; }),
        "kind of the event");
    h5::write_flags(ds.get(), kEventKinds, event_kind_name);
  }
  file.variable<std::int8_t>("event_leg", kOnEvent,
                             column<std::int8_t>(events, [](Step& e) { return e.leg; }),
                             "leg (1 or 2) of event_toe");
  file.variable<std::int32_t>("event_count", kOnEvent,
                              column<std::int32_t>(events, [](Step& e) { return e.event.count; }),
                              "vlo: stride number; touchdown: step number; otherwise 0");
  file.variable<double>(kStepLength, kOnEvent,
                        column<double>(events,
                                       [](Step& e) {
                                         return e.event.kind == EventKind::vlo
                                                    ? e.event.step_length
                                                    : std::numeric_limits<double>::quiet_NaN();
                                       }),
                        "vlo: stance toe minus the previous VLO's (NaN for other events)", "m");
}

/// An integer root attribute that must lie in [low, high].
int int_in(const h5::Reader& file, const std::string& name, std::int64_t low, std::int64_t high) {
  const std::int64_t v = file.int_attribute(name);
  if (v < low || v > high) {
    throw Error(file.path() + ": attribute " + name + " = " + std::to_string(v) + " lies outside [" +
                std::to_string(low) + ", " + std::to_string(high) + "]");
  }
  return static_cast<int>(v);
}

/// The status a finished walk records by name: one of a file's statuses but not_run.
Status status_named(const h5::Reader& file, const std::string& name) {
  for (Status s : kFileStatuses) {
    if (s != Status::not_run && status_name(s) == name) return s;
  }
  throw Error(file.path() + ": status " + quote(name) + " is not the outcome of a walk");
}

} // namespace

void write_walk_file(const std::string& path, const WalkSpec& spec, const WalkResult& result,
                     const Provenance& provenance) {
  h5::Writer file(path);
  const hid_t root = file.root();
  write_header(root, "walk", kWalkSchemaVersion, "slipwalk: one walk of the bipedal spring-mass walker",
               provenance);
  write_settings(root, spec, result);

  file.dimension<std::int32_t>("sample", iota(result.samples.size(), 0), "",
                               "index of the trajectory sample");
  file.dimension<std::int32_t>("event", iota(result.events.size(), 0), "", "index of the event");
  file.dimension<std::int32_t>("leg", iota(2, 1), "", "leg, 1 the stance leg of the start");
  write_samples(file, result.samples);
  write_events(file, result.events);
  file.close();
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
  for (const SampleField& f : kSampleFields) {
    const std::vector<double> v = file.read<double>(f.name, {samples});
    for (hsize_t i = 0; i < samples; ++i) f.of(r.samples[i]) = v[i];
  }
  const std::vector<Phase> phases = file.read_enum("phase", {samples}, kPhases, phase_name);
  for (hsize_t i = 0; i < samples; ++i) r.samples[i].phase = phases[i];
  for (const LegField& f : kLegFields) {
    const std::vector<double> v = file.read<double>(f.name, {samples, 2});
    for (hsize_t i = 0; i < samples; ++i) {
      for (int leg = 0; leg < 2; ++leg) f.of(r.samples[i], leg) = v[2 * i + leg];
    }
  }

  for (const EventField& f : kEventFields) {
    const std::vector<double> v = file.read<double>(f.name, {events});
    for (hsize_t i = 0; i < events; ++i) f.of(r.events[i]) = v[i];
  }
  const std::vector<EventKind> kinds = file.read_enum("event_kind", {events}, kEventKinds, event_kind_name);
  const std::vector<std::int8_t> legs = file.read<std::int8_t>("event_leg", {events});
  const std::vector<std::int32_t> counts = file.read<std::int32_t>("event_count", {events});
  const std::vector<double> step_lengths = file.read<double>(kStepLength, {events});
  for (hsize_t i = 0; i < events; ++i) {
    if (legs[i] != 1 && legs[i] != 2) throw Error(path + ": event_leg holds " + std::to_string(legs[i]));
    Event& e = r.events[i].event;
    e.kind = kinds[i];
    e.count = counts[i];
    e.step_length = kinds[i] == EventKind::vlo ? step_lengths[i] : 0.0;
    e.status = kinds[i] == EventKind::end ? r.status : Status::running;
    r.events[i].leg = legs[i];
  }
  return w;
}

} // namespace slipwalk
