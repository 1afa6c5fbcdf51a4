#pragma once
/// \file
/// The scan driver: every configuration of a grid walked for a number of strides, then the
/// seed's survival test on those that completed them. Threads over configurations (detail/parallel.hpp); each
/// writes only its own slots, so results are bit-identical for any thread count and any index range.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <mutex>
#include <numbers>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <slipwalk/detail/parallel.hpp>
#include <slipwalk/grid.hpp>
#include <slipwalk/limits.hpp>
#include <slipwalk/lockstep.hpp>
#include <slipwalk/walker.hpp>

namespace slipwalk {

/// What a scan computes; defaults are the seed's scan.
struct ScanSpec {
  ModelParameters model;
  Grid grid;
  Rules rules = Rules::physical;
  int strides = 2;              ///< VLOs each configuration must reach
  double dt = 1e-3;             ///< RK4 step of the stride runs [s]
  int survival_steps = 10;      ///< touchdowns the survival test counts up to; 0 skips it
  double survival_dt = 7.5e-4;  ///< RK4 step of the survival test [s]
  double max_stride_time = 5.0; ///< [s], see WalkSettings
  /// RK4 locates events inside their steps; false takes them at the end of the first step past
  /// their guard, as the seed did (see WalkSettings::locate_events), to compare with its counts.
  bool locate_events = true;
};

/// A problem with the spec in one line, or an empty string when it is valid.
inline std::string validate(const ScanSpec& s) {
  const auto axis = [](const Axis& a, std::string_view name) -> std::string {
    const std::string n(name);
    if (!std::isfinite(a.min) || !std::isfinite(a.max)) return n + " range is not finite";
    if (a.count <= 0) return n + " count must be positive, got " + std::to_string(a.count);
    if (a.max < a.min) return n + " range is inverted (max < min)";
    return {};
  };
  if (std::string problem = validate(s.model); !problem.empty()) return problem;
  // Unlocated events are the seed's way, for comparisons with its counts; flight has none.
  if (s.rules == Rules::flight && !s.locate_events)
    return "the flight rules locate every event (no unlocated events)";
  for (Parameter p : kScanParameters) {
    if (const Axis* a = s.grid.axis(p)) {
      if (std::string problem = axis(*a, parameter_name(p)); !problem.empty()) return problem;
    }
  }
  if (!s.grid.checked_size()) {
    return "the grid has more than " + std::to_string(kMaxGridSize) + " configurations (the counts' product)";
  }
  if (!(s.grid.alpha.min > 0.0) || s.grid.alpha.max > std::numbers::pi / 2) {
    return "alpha must lie in (0, pi/2] rad";
  }
  if (s.grid.y0_absolute) {
    if (!(s.grid.y0_fraction.min > 0.0)) return "absolute y0 heights must be positive";
  } else if (s.grid.y0_fraction.min < 0.0 || s.grid.y0_fraction.max > 1.0) {
    return "y0 fractions must lie in [0, 1] (of the interval [l0 sin(alpha), l0])";
  }
  if (!std::isfinite(s.grid.vy0)) return "vy0 must be finite";
  // The model's parameters at the ends of their axes: validate(ModelParameters) on each.
  for (const bool last : {false, true}) {
    ModelParameters m = s.model;
    GridIndex g{0, 0, 0, {}};
    for (int e = 0; e < kExtraAxes; ++e) {
      if (s.grid.extra[e]) g.extra[e] = last ? s.grid.extra[e]->count - 1 : 0;
    }
    m = s.grid.model_at(g, m);
    if (std::string problem = validate(m); !problem.empty()) return problem + " (on an axis of the grid)";
  }
  for (const auto& [p, v] : {std::pair{Parameter::dt, s.dt}, std::pair{Parameter::survival_dt, s.survival_dt},
                             std::pair{Parameter::max_stride_time, s.max_stride_time},
                             std::pair{Parameter::strides, double(s.strides)},
                             std::pair{Parameter::survival_steps, double(s.survival_steps)}}) {
    if (std::string problem = check_parameter(p, v); !problem.empty()) return problem;
  }
  return {};
}

/// Per-configuration results of the configurations [first, first + size) in flat grid order
/// (see Grid::flat): the whole grid, or a chunk of it; VLO records have `strides + 1` entries a
/// configuration (index 0 the start), step lengths `strides`. Slot i holds configuration
/// first + i.
struct ScanResults {
  /// The whole grid.
  explicit ScanResults(const ScanSpec& spec) : ScanResults(spec, 0, spec.grid.size()) {}
  /// Configurations [first, first + count).
  ScanResults(const ScanSpec& spec, std::int64_t first, std::int64_t count)
      : first(first),
        size(count),
        strides(spec.strides),
        status(size, Status::not_run),
        strides_completed(size, 0),
        y_vlo(size * (strides + 1), kNaN),
        vy_vlo(y_vlo.size(), kNaN),
        t_vlo(y_vlo.size(), kNaN),
        step_length(size * strides, kNaN),
        energy_error(size, kNaN),
        t_end(size, kNaN),
        integration_steps(size, 0),
        steps_survived(size, -1),
        survival_status(size, Status::not_run) {}

  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

  std::int64_t first; ///< the flat index of slot 0
  std::int64_t size;
  int strides;
  std::vector<Status> status; ///< of the stride run; ok = completed all strides
  std::vector<std::int8_t> strides_completed;
  std::vector<double> y_vlo;                   ///< [m]
  std::vector<double> vy_vlo;                  ///< [m/s]
  std::vector<double> t_vlo;                   ///< [s]
  std::vector<double> step_length;             ///< stance toe minus the previous VLO's [m]
  std::vector<double> energy_error;            ///< largest |E(t) - E0| / E0 of the stride run
  std::vector<double> t_end;                   ///< when the stride run ended [s]
  std::vector<std::int32_t> integration_steps; ///< of both runs: RK4 steps, or CVODE steps
  std::vector<std::int8_t> steps_survived;     ///< touchdowns in the survival test; -1 not tested
  std::vector<Status> survival_status;
};

struct ScanOptions {
  int threads = 0; ///< 0: detail::max_threads()
  /// Called from one thread now and then with the number of configurations done; returning
  /// false cancels the scan (configurations not yet started stay `not_run`).
  std::function<bool(std::int64_t done)> progress;
};

namespace detail {

/// Records the VLOs of a stride run into a configuration's slots.
struct VloRecorder {
  double* y;
  double* vy;
  double* t;
  double* step_length;

  template <class AnyWalker>
  void on_event(const AnyWalker&, const Event& e) {
    if (e.kind != EventKind::vlo) return;
    y[e.count] = e.state.y;
    vy[e.count] = e.state.vy;
    t[e.count] = e.t;
    step_length[e.count - 1] = e.step_length;
  }
};

inline WalkSettings walk_settings(const ScanSpec& spec, double alpha, double dt, Goal goal) {
  return {spec.model, alpha, spec.rules, dt, spec.max_stride_time, goal, spec.locate_events};
}

} // namespace detail

namespace detail {

/// Configuration n's start and the settings of its two runs.
struct Configuration {
  double energy;
  VloState start;
  WalkSettings strides;
  WalkSettings survival;
};

inline Configuration configuration(const ScanSpec& spec, std::int64_t n) {
  const GridIndex g = spec.grid.unflat(n);
  const double alpha = spec.grid.alpha.value(g.alpha);
  Configuration c{spec.grid.energy.value(g.energy),
                  {0.0, spec.grid.vy0_at(g)},
                  walk_settings(spec, alpha, spec.dt, {spec.strides, 0}),
                  walk_settings(spec, alpha, spec.survival_dt, {0, spec.survival_steps})};
  c.strides.model = c.survival.model = spec.grid.model_at(g, spec.model);
  c.start.y = spec.grid.y0(g.alpha, g.y0, c.strides.model.leg_length);
  return c;
}

/// The recorder of configuration n's stride run; writes the start's VLO slot (index 0).
inline VloRecorder vlo_recorder(std::int64_t n, VloState start, ScanResults& r) {
  n -= r.first;
  const std::int64_t vlo = n * (r.strides + 1);
  r.y_vlo[vlo] = start.y;
  r.vy_vlo[vlo] = start.vy;
  r.t_vlo[vlo] = 0.0;
  return {&r.y_vlo[vlo], &r.vy_vlo[vlo], &r.t_vlo[vlo], &r.step_length[n * r.strides]};
}

inline std::int32_t saturated(std::int64_t steps) {
  return static_cast<std::int32_t>(std::min<std::int64_t>(steps, INT32_MAX));
}

template <class AnyWalker>
void record_strides(const AnyWalker& walk, std::int64_t n, ScanResults& r) {
  n -= r.first;
  r.status[n] = walk.status();
  r.strides_completed[n] = static_cast<std::int8_t>(walk.strides());
  if (r.status[n] != Status::invalid_energy) r.energy_error[n] = walk.max_energy_error();
  r.t_end[n] = walk.time();
  r.integration_steps[n] = saturated(walk.integration_steps());
}

template <class AnyWalker>
void record_survival(const AnyWalker& walk, std::int64_t n, ScanResults& r) {
  n -= r.first;
  r.survival_status[n] = walk.status();
  r.steps_survived[n] = static_cast<std::int8_t>(walk.steps());
  r.integration_steps[n] = saturated(r.integration_steps[n] + walk.integration_steps());
}

/// Whether configuration `n` (flat index) gets the survival test.
inline bool tests_survival(const ScanSpec& spec, const ScanResults& r, std::int64_t n) {
  return r.status[n - r.first] == Status::ok && spec.survival_steps > 0;
}

struct StrideJob {
  Walker walker;
  VloRecorder observer;
  std::int64_t n;
};

struct SurvivalJob {
  Walker walker;
  NoObserver observer;
  std::int64_t n;
};

/// run_scan with RK4 walkers: each thread runs lockstep batches of L lanes, first of stride runs,
/// then of the survival tests of the configurations that completed them. Configurations go to
/// lanes in whatever order the threads take them; each one's results do not depend on it. With
/// `use`, adds what the lanes did to it.
template <int L = kLanes>
bool run_scan_lockstep(const ScanSpec& spec, std::int64_t begin, std::int64_t end, ScanResults& r,
                       const ScanOptions& options, int threads, LaneUse* use = nullptr) {
  std::atomic<std::int64_t> next_stride{begin};
  std::atomic<std::int64_t> next_survival{begin};
  std::atomic<std::int64_t> done{0};
  std::atomic<bool> cancelled{false};
  // A configuration is done when its last run has ended.
  const auto finished = [&] {
    const std::int64_t count = done.fetch_add(1, std::memory_order_relaxed) + 1;
    if (options.progress && thread_number() == 0 && !options.progress(count)) cancelled = true;
  };
  std::mutex adding_use;
  parallel_team(threads, [&] {
    const LaneUse strides = Lockstep<L, StrideJob>::run(
        [&](std::optional<StrideJob>& job) {
          const std::int64_t n = next_stride.fetch_add(1, std::memory_order_relaxed);
          if (n >= end || cancelled.load(std::memory_order_relaxed)) return false;
          const Configuration c = configuration(spec, n);
          job.emplace(StrideJob{Walker(c.strides, c.energy, c.start), vlo_recorder(n, c.start, r), n});
          return true;
        },
        [&](StrideJob& job) {
          record_strides(job.walker, job.n, r);
          if (!tests_survival(spec, r, job.n)) finished();
        });
    team_barrier();
    const LaneUse survival = Lockstep<L, SurvivalJob>::run(
        [&](std::optional<SurvivalJob>& job) {
          std::int64_t n = next_survival.fetch_add(1, std::memory_order_relaxed);
          while (n < end && !tests_survival(spec, r, n))
            n = next_survival.fetch_add(1, std::memory_order_relaxed);
          if (n >= end || cancelled.load(std::memory_order_relaxed)) return false;
          const Configuration c = configuration(spec, n);
          job.emplace(SurvivalJob{Walker(c.survival, c.energy, c.start), NoObserver{}, n});
          return true;
        },
        [&](SurvivalJob& job) {
          record_survival(job.walker, job.n, r);
          finished();
        });
    if (use != nullptr) {
      const std::scoped_lock lock(adding_use);
      use->pack_steps += strides.pack_steps + survival.pack_steps;
      use->lane_steps += strides.lane_steps + survival.lane_steps;
    }
  });
  return !cancelled.load();
}

} // namespace detail

/// Runs configuration `n` (flat index) and writes its slots of `r`: the reference that the
/// lockstep path of run_scan reproduces bit for bit.
template <class Walkers = Rk4Walkers>
void run_configuration(const ScanSpec& spec, std::int64_t n, ScanResults& r, const Walkers& walkers = {}) {
  const detail::Configuration c = detail::configuration(spec, n);
  auto walk = walkers(c.strides, c.energy, c.start);
  detail::VloRecorder recorder = detail::vlo_recorder(n, c.start, r);
  walk.run(recorder);
  detail::record_strides(walk, n, r);
  if (detail::tests_survival(spec, r, n)) {
    auto survival = walkers(c.survival, c.energy, c.start);
    survival.run();
    detail::record_survival(survival, n, r);
  }
}

/// Runs configurations [begin, end) of `spec` into `r`, which must hold them (r.first <= begin,
/// end <= r.first + r.size); returns false if cancelled. `walkers` is called from several
/// threads at once. A lockstep factory's walkers (supports_lockstep) run in lockstep batches
/// (lockstep.hpp); others one configuration at a time.
template <class Walkers = Rk4Walkers>
bool run_scan(const ScanSpec& spec, std::int64_t begin, std::int64_t end, ScanResults& r,
              const ScanOptions& options = {}, const Walkers& walkers = {}) {
  const int threads = options.threads > 0 ? options.threads : detail::max_threads();
  if constexpr (supports_lockstep<Walkers>) {
    return detail::run_scan_lockstep(spec, begin, end, r, options, threads);
  } else {
    std::atomic<std::int64_t> done{0};
    std::atomic<bool> cancelled{false};
    // Dynamic scheduling in small chunks: a configuration that fails at once costs microseconds,
    // one that walks its strides a thousand times more, and they cluster on the grid.
    detail::parallel_for(begin, end, {.chunk = 16, .threads = threads}, [&](std::int64_t n) {
      if (cancelled.load(std::memory_order_relaxed)) return;
      run_configuration(spec, n, r, walkers);
      const std::int64_t finished = done.fetch_add(1, std::memory_order_relaxed) + 1;
      if (options.progress && detail::thread_number() == 0 && !options.progress(finished)) {
        cancelled.store(true, std::memory_order_relaxed);
      }
    });
    return !cancelled.load();
  }
}

/// Counts over a scan's results, for its report.
struct ScanSummary {
  std::int64_t configurations = 0;
  std::int64_t completed = 0;                                  ///< status ok: all strides walked
  std::array<std::int64_t, kFileStatuses.size()> per_status{}; ///< in kFileStatuses order
  std::vector<std::int64_t> survival;                          ///< [s]: configurations surviving s touchdowns
  double max_energy_error_completed = 0.0;                     ///< over the runs that completed their strides
  double max_energy_error = 0.0;                               ///< over all runs
  std::int64_t integration_steps = 0;
};

/// Adds the results `r` (the whole grid or a chunk of it) to `s`, which summarize() began.
inline void add_to_summary(ScanSummary& s, const ScanResults& r) {
  for (std::int64_t n = 0; n < r.size; ++n) {
    if (r.status[n] == Status::not_run) {
      ++s.per_status[0];
      continue;
    }
    ++s.configurations;
    ++s.per_status[static_cast<int>(r.status[n]) + 1];
    s.integration_steps += r.integration_steps[n];
    if (std::isfinite(r.energy_error[n]))
      s.max_energy_error = std::max(s.max_energy_error, r.energy_error[n]);
    if (r.status[n] != Status::ok) continue;
    ++s.completed;
    s.max_energy_error_completed = std::max(s.max_energy_error_completed, r.energy_error[n]);
    if (r.steps_survived[n] >= 0) ++s.survival[r.steps_survived[n]];
  }
}

/// The summary of `r`, or with `r` empty, of no results yet (see add_to_summary).
inline ScanSummary summarize(const ScanSpec& spec, const ScanResults& r) {
  ScanSummary s;
  s.survival.assign(spec.survival_steps + 1, 0);
  add_to_summary(s, r);
  return s;
}

} // namespace slipwalk
