#pragma once
/// \file
/// The walk file (`walk.h5`): one walk's trajectory and events with provenance, in one HDF5
/// file that h5py and xarray (netCDF-4) read with named dimensions. See README.md for its
/// layout. Its variables are the fields below, on the dimensions `sample` and `event` (and
/// `leg`: 1, the stance leg of the start, and 2); walk_dataset gives the whole file's content,
/// which write_walk_file writes and the Python module's `walk` returns.
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include <slipwalk/trajectory.hpp>

#include <slipwalk/io/dataset.hpp>
#include <slipwalk/io/provenance.hpp>

namespace slipwalk {

/// The layout version this build writes and reads (root attribute `slipwalk_schema`).
inline constexpr std::int64_t kWalkSchemaVersion = 2; // 2: event_gait, the flight phases and apex

/// The variables on `sample`: the trajectory, one sample after every `every`-th RK4 step, after
/// every step that ends at an event, and at the start.
inline constexpr std::array<Field<TrajectorySample>, 12> kTrajectoryFields{{
    {"t", "s", "time", FieldType::float64, [](const TrajectorySample& s, int) { return s.t; },
     [](TrajectorySample& s, int, double v) { s.t = v; }},
    {"x", "m", "horizontal position of the mass", FieldType::float64,
     [](const TrajectorySample& s, int) { return s.state.x; },
     [](TrajectorySample& s, int, double v) { s.state.x = v; }},
    {"y", "m", "height of the mass", FieldType::float64,
     [](const TrajectorySample& s, int) { return s.state.y; },
     [](TrajectorySample& s, int, double v) { s.state.y = v; }},
    {"vx", "m s-1", "horizontal velocity", FieldType::float64,
     [](const TrajectorySample& s, int) { return s.state.vx; },
     [](TrajectorySample& s, int, double v) { s.state.vx = v; }},
    {"vy", "m s-1", "vertical velocity", FieldType::float64,
     [](const TrajectorySample& s, int) { return s.state.vy; },
     [](TrajectorySample& s, int, double v) { s.state.vy = v; }},
    {"phase", "", "phase of the walker after the step", FieldType::int8,
     [](const TrajectorySample& s, int) { return double(s.phase); },
     [](TrajectorySample& s, int, double v) { s.phase = Phase(int(v)); }, nullptr,
     [] { return flag_set(kPhaseNames); }},
    {"toe", "m", "toe position of each leg (NaN while it swings)", FieldType::float64,
     [](const TrajectorySample& s, int leg) { return s.toe[leg]; },
     [](TrajectorySample& s, int leg, double v) { s.toe[leg] = v; }, "leg"},
    {"grf_vertical", "N", "vertical ground reaction force through each leg", FieldType::float64,
     [](const TrajectorySample& s, int leg) { return s.force[leg].vertical; },
     [](TrajectorySample& s, int leg, double v) { s.force[leg].vertical = v; }, "leg"},
    {"grf_horizontal", "N", "horizontal ground reaction force through each leg (negative: braking)",
     FieldType::float64, [](const TrajectorySample& s, int leg) { return s.force[leg].horizontal; },
     [](TrajectorySample& s, int leg, double v) { s.force[leg].horizontal = v; }, "leg"},
    {"kinetic_energy", "J", "kinetic energy of the mass", FieldType::float64,
     [](const TrajectorySample& s, int) { return s.energy.kinetic; },
     [](TrajectorySample& s, int, double v) { s.energy.kinetic = v; }},
    {"potential_energy", "J", "gravitational potential energy m g y", FieldType::float64,
     [](const TrajectorySample& s, int) { return s.energy.gravitational; },
     [](TrajectorySample& s, int, double v) { s.energy.gravitational = v; }},
    {"spring_energy", "J", "energy stored in the springs of the legs in contact", FieldType::float64,
     [](const TrajectorySample& s, int) { return s.energy.spring; },
     [](TrajectorySample& s, int, double v) { s.energy.spring = v; }},
}};

/// The variables on `event`: every event of the walk, the start first and the end last.
inline constexpr std::array<Field<TrajectoryEvent>, 12> kEventFields{{
    {"event_time", "s", "time of the event", FieldType::float64,
     [](const TrajectoryEvent& e, int) { return e.event.t; },
     [](TrajectoryEvent& e, int, double v) { e.event.t = v; }},
    {"event_kind", "", "kind of the event", FieldType::int8,
     [](const TrajectoryEvent& e, int) { return double(e.event.kind); },
     [](TrajectoryEvent& e, int, double v) { e.event.kind = EventKind(int(v)); }, nullptr,
     [] { return flag_set(kEventKindNames); }},
    {"event_x", "m", "horizontal position at the event, after its reset", FieldType::float64,
     [](const TrajectoryEvent& e, int) { return e.event.state.x; },
     [](TrajectoryEvent& e, int, double v) { e.event.state.x = v; }},
    {"event_y", "m", "height at the event", FieldType::float64,
     [](const TrajectoryEvent& e, int) { return e.event.state.y; },
     [](TrajectoryEvent& e, int, double v) { e.event.state.y = v; }},
    {"event_vx", "m s-1", "horizontal velocity at the event", FieldType::float64,
     [](const TrajectoryEvent& e, int) { return e.event.state.vx; },
     [](TrajectoryEvent& e, int, double v) { e.event.state.vx = v; }},
    {"event_vy", "m s-1", "vertical velocity at the event", FieldType::float64,
     [](const TrajectoryEvent& e, int) { return e.event.state.vy; },
     [](TrajectoryEvent& e, int, double v) { e.event.state.vy = v; }},
    {"event_toe", "m", "touchdown: the new toe; take-off: the toe leaving; otherwise the stance toe",
     FieldType::float64, [](const TrajectoryEvent& e, int) { return e.event.toe; },
     [](TrajectoryEvent& e, int, double v) { e.event.toe = v; }},
    {"event_leg", "", "leg (1 or 2) of event_toe", FieldType::int8,
     [](const TrajectoryEvent& e, int) { return double(e.leg); },
     [](TrajectoryEvent& e, int, double v) { e.leg = int(v); }},
    {"event_count", "", "vlo: stride number; touchdown: step number; otherwise 0", FieldType::int32,
     [](const TrajectoryEvent& e, int) { return double(e.event.count); },
     [](TrajectoryEvent& e, int, double v) { e.event.count = int(v); }},
    {"event_step_length", "m", "vlo: stance toe minus the previous VLO's (NaN for other events)",
     FieldType::float64,
     [](const TrajectoryEvent& e, int) {
       return e.event.kind == EventKind::vlo ? e.event.step_length : std::numeric_limits<double>::quiet_NaN();
     },
     [](TrajectoryEvent& e, int, double v) {
       e.event.step_length = e.event.kind == EventKind::vlo ? v : 0.0;
     }},
    {"event_energy_error", "1", "(E - E0) / E0 at the event", FieldType::float64,
     [](const TrajectoryEvent& e, int) { return e.energy_error; },
     [](TrajectoryEvent& e, int, double v) { e.energy_error = v; }},
    {"event_gait", "", "vlo: the gait of the stride that ends there, by its contact sequence; else none",
     FieldType::int8, [](const TrajectoryEvent& e, int) { return double(e.gait); },
     [](TrajectoryEvent& e, int, double v) { e.gait = Gait(int(v)); }, nullptr,
     [] { return flag_set(kGaitNames); }},
}};

/// The walk file's whole content for the walk `result` of `spec`: the root attributes (the
/// header with `provenance`, the settings and the outcome), the dimensions and the variables.
Dataset walk_dataset(const WalkSpec& spec, const WalkResult& result, const Provenance& provenance);

/// Writes walk_dataset(spec, result, provenance) to `path` (a temporary name: see PendingOutput).
void write_walk_file(const std::string& path, const WalkSpec& spec, const WalkResult& result,
                     const Provenance& provenance);

/// {"events": [...], "samples": [...]}: the variables on `event` and `sample` of walk_dataset, a
/// record each (a leg's values as a pair, NaN as null).
std::string walk_json(const WalkResult& result);

/// A walk file read back.
struct WalkFile {
  WalkSpec spec;     ///< the walk's settings, validated
  WalkResult result; ///< its outcome, events and samples
  Provenance provenance;
};

/// Reads a walk file written by write_walk_file; throws Error naming the problem if `path` is
/// not one (missing, not HDF5, truncated, a schema this build does not know, a missing or
/// ill-typed variable, invalid settings, an unknown phase or event kind).
WalkFile read_walk_file(const std::string& path);

} // namespace slipwalk
