#include <slipwalk/io/walk_file.hpp>

#include <limits>
#include <numeric>
#include <vector>

#include "file_header.hpp"
#include "h5.hpp"

namespace slipwalk {
namespace {

std::vector<std::int32_t> iota(std::size_t count, int first) {
  std::vector<std::int32_t> v(count);
  std::iota(v.begin(), v.end(), first);
  return v;
}

/// One field of every element of `items`, as a variable's data.
template <class T, class Item, class Field>
std::vector<T> column(const std::vector<Item>& items, Field field) {
  std::vector<T> v;
  v.reserve(items.size());
  for (const Item& item : items) v.push_back(static_cast<T>(field(item)));
  return v;
}

/// One field of each leg of every sample, row-major on (sample, leg).
template <class Field>
std::vector<double> per_leg(const std::vector<TrajectorySample>& samples, Field field) {
  std::vector<double> v;
  v.reserve(2 * samples.size());
  for (const TrajectorySample& s : samples) {
    for (int leg = 0; leg < 2; ++leg) v.push_back(field(s, leg));
  }
  return v;
}

void write_settings(hid_t root, const WalkSpec& spec, const WalkResult& r) {
  h5::write_attribute(root, "rules", std::string(rules_name(spec.rules)));
  h5::write_attribute(root, "integrator", std::string("rk4"));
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

void write_samples(h5::Writer& file, const std::vector<TrajectorySample>& samples) {
  const std::vector<std::string> on_sample{"sample"};
  const std::vector<std::string> on_leg{"sample", "leg"};
  using S = TrajectorySample;
  file.variable<double>("t", on_sample, column<double>(samples, [](const S& s) { return s.t; }), "time", "s");
  file.variable<double>("x", on_sample, column<double>(samples, [](const S& s) { return s.state.x; }),
                        "horizontal position of the mass", "m");
  file.variable<double>("y", on_sample, column<double>(samples, [](const S& s) { return s.state.y; }),
                        "height of the mass", "m");
  file.variable<double>("vx", on_sample, column<double>(samples, [](const S& s) { return s.state.vx; }),
                        "horizontal velocity", "m s-1");
  file.variable<double>("vy", on_sample, column<double>(samples, [](const S& s) { return s.state.vy; }),
                        "vertical velocity", "m s-1");
  {
    const h5::Id ds = file.variable<std::int8_t>(
        "phase", on_sample, column<std::int8_t>(samples, [](const S& s) { return s.phase; }),
        "phase of the walker after the step");
    h5::write_flags(ds.get(), kPhases, phase_name);
  }
  file.variable<double>("toe", on_leg, per_leg(samples, [](const S& s, int leg) { return s.toe[leg]; }),
                        "toe position of each leg (NaN while it swings)", "m");
  file.variable<double>("grf_vertical", on_leg,
                        per_leg(samples, [](const S& s, int leg) { return s.force[leg].vertical; }),
                        "vertical ground reaction force through each leg", "N");
  file.variable<double>("grf_horizontal", on_leg,
                        per_leg(samples, [](const S& s, int leg) { return s.force[leg].horizontal; }),
                        "horizontal ground reaction force through each leg (negative: braking)", "N");
  file.variable<double>("kinetic_energy", on_sample,
                        column<double>(samples, [](const S& s) { return s.energy.kinetic; }),
                        "kinetic energy of the mass", "J");
  file.variable<double>("potential_energy", on_sample,
                        column<double>(samples, [](const S& s) { return s.energy.gravitational; }),
                        "gravitational potential energy m g y", "J");
  file.variable<double>("spring_energy", on_sample,
                        column<double>(samples, [](const S& s) { return s.energy.spring; }),
                        "energy stored in the springs of the legs in contact", "J");
}

void write_events(h5::Writer& file, const std::vector<TrajectoryEvent>& events) {
  const std::vector<std::string> on_event{"event"};
  using E = TrajectoryEvent;
  file.variable<double>("event_time", on_event, column<double>(events, [](const E& e) { return e.event.t; }),
                        "time of the event", "s");
  {
    const h5::Id ds = file.variable<std::int8_t>(
        "event_kind", on_event, column<std::int8_t>(events, [](const E& e) { return e.event.kind; }),
        "kind of the event");
    h5::write_flags(ds.get(), kEventKinds, event_kind_name);
  }
  file.variable<double>("event_x", on_event,
                        column<double>(events, [](const E& e) { return e.event.state.x; }),
                        "horizontal position at the event, after its reset", "m");
  file.variable<double>("event_y", on_event,
                        column<double>(events, [](const E& e) { return e.event.state.y; }),
                        "height at the event", "m");
  file.variable<double>("event_vx", on_event,
                        column<double>(events, [](const E& e) { return e.event.state.vx; }),
                        "horizontal velocity at the event", "m s-1");
  file.variable<double>("event_vy", on_event,
                        column<double>(events, [](const E& e) { return e.event.state.vy; }),
                        "vertical velocity at the event", "m s-1");
  file.variable<double>("event_toe", on_event, column<double>(events, [](const E& e) { return e.event.toe; }),
                        "touchdown: the new toe; take-off: the toe leaving; otherwise the stance toe", "m");
  file.variable<std::int8_t>("event_leg", on_event,
                             column<std::int8_t>(events, [](const E& e) { return e.leg; }),
                             "leg (1 or 2) of event_toe");
  file.variable<std::int32_t>("event_count", on_event,
                              column<std::int32_t>(events, [](const E& e) { return e.event.count; }),
                              "vlo: stride number; touchdown: step number; otherwise 0");
  file.variable<double>("event_step_length", on_event,
                        column<double>(events,
                                       [](const E& e) {
                                         return e.event.kind == EventKind::vlo
                                                    ? e.event.step_length
                                                    : std::numeric_limits<double>::quiet_NaN();
                                       }),
                        "vlo: stance toe minus the previous VLO's (NaN for other events)", "m");
  file.variable<double>("event_energy_error", on_event,
                        column<double>(events, [](const E& e) { return e.energy_error; }),
                        "(E - E0) / E0 at the event", "1");
}

} // namespace

void write_walk_file(const std::string& path, const WalkSpec& spec, const WalkResult& result,
                     const Provenance& provenance) {
  h5::Writer file(path);
  const hid_t root = file.root();
  write_header(root, "walk", kWalkSchemaVersion, "slipwalk: one walk of the bipedal spring-mass walker",
               provenance);
  write_settings(root, spec, result);

  const std::vector<std::int32_t> sample = iota(result.samples.size(), 0);
  const std::vector<std::int32_t> event = iota(result.events.size(), 0);
  const std::vector<std::int32_t> leg = iota(2, 1);
  file.dimension<std::int32_t>("sample", sample, "", "index of the trajectory sample");
  file.dimension<std::int32_t>("event", event, "", "index of the event");
  file.dimension<std::int32_t>("leg", leg, "", "leg, 1 the stance leg of the start");
  write_samples(file, result.samples);
  write_events(file, result.events);
  file.close();
}

} // namespace slipwalk
