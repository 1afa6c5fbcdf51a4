#pragma once
/// \file
/// Where to look for fixed points of the stride map, and how to tell one gait from another.
///
/// From a scan: the seed's criterion picks configurations whose two strides nearly repeat
/// (|dx2 - dx1|, |y1 - y0|, |y2 - y1| all below 1 mm); Newton refines each from its start
/// (y0, 0). At one (E, alpha): symmetric gaits (vy* = 0) by bracketing y1 - y0 along vy = 0
/// over y in (l0 sin(alpha), l0), asymmetric ones by Newton from a coarse grid of starts, and
/// any guesses the user gives. Either way starts that reach the same gait are merged, with a
/// distance that widens near a bifurcation, where Newton's points of one gait spread out.
#include <Eigen/Dense>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <deque>
#include <functional>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <slipwalk/bifurcations.hpp>
#include <slipwalk/detail/parallel.hpp>
#include <slipwalk/limits.hpp>
#include <slipwalk/scan.hpp>
#include <slipwalk/stride_map.hpp>

namespace slipwalk {

/// The seed's tolerances: a configuration is a candidate when its first two strides repeat
/// to within these.
struct SeedCriterion {
  double step_length = 1e-3; ///< on |dx2 - dx1| [m]
  double height = 1e-3;      ///< on |y1 - y0| and |y2 - y1| [m]
};

/// Whether configuration n of a scan of at least two strides meets the criterion.
inline bool meets_seed_criterion(const ScanResults& r, std::int64_t n, const SeedCriterion& c = {}) {
  if (r.status[n] != Status::ok || r.strides < 2) return false;
  const double* y = &r.y_vlo[n * (r.strides + 1)];
  const double* dx = &r.step_length[n * r.strides];
  return std::fabs(dx[1] - dx[0]) < c.step_length && std::fabs(y[1] - y[0]) < c.height &&
         std::fabs(y[2] - y[1]) < c.height;
}

/// Two converged fixed points at one (E, alpha) are the same gait when their z* agree to within
/// kSameGait plus the uncertainty of each (merge_uncertainty).
inline constexpr double kSameGait = 1e-7; ///< [m, m/s]

/// How far a converged Newton point may lie from the fixed point it approximates: to first
/// order |(J - I)^-1 (P(z) - z)| <= sqrt(2) max|P(z) - z| / sigma_min(J - I) [m, m/s]. Near an
/// eigenvalue of +1 (a fold, a branch point) sigma_min is small, the residual is flat along the
/// eigenvector, and Newton may stop anywhere in that valley below its tolerance: this is the
/// valley's width.
inline double merge_uncertainty(const FixedPoint& g) {
  const Eigen::JacobiSVD<Eigen::Matrix2d> svd(g.jacobian - Eigen::Matrix2d::Identity());
  const double sigma = svd.singularValues()(1);
  return sigma > 0.0 ? std::sqrt(2.0) * g.residual / sigma : std::numeric_limits<double>::infinity();
}

/// Asked from any thread between starts; once it returns true, the searches skip what is left
/// (the caller discards their partial result). Empty: never.
using StopRequest = std::function<bool()>;
inline bool same_gait(const FixedPoint& a, const FixedPoint& b) {
  const double d = kSameGait + merge_uncertainty(a) + merge_uncertainty(b);
  return a.energy == b.energy && a.alpha == b.alpha && std::fabs(a.z.y - b.z.y) < d &&
         std::fabs(a.z.vy - b.z.vy) < d;
}

/// Whether a gait lies near a bifurcation: an eigenvalue within kNearBifurcation of +1, -1, or
/// for a complex pair of the unit circle (bifurcations.hpp). Its stability may then change, or
/// it may meet another gait, within a small change of the parameters.
inline bool near_bifurcation(const FixedPoint& g) {
  return bifurcation_distance(g.eig.values) < kNearBifurcation;
}

/// The residual Newton polishes a gait near a bifurcation to (see refine_and_merge) [m, m/s].
inline constexpr double kPolishTolerance = 1e-13;

namespace detail {

/// A stride of a Newton run in a lockstep lane: which run, which of its steps and halvings.
struct NewtonJob : VariationalJob<0> {
  NewtonJob(const WalkSettings& settings, double energy, VloState z, std::int64_t run, int generation,
            int halving)
      : VariationalJob<0>(settings, energy, z, kNoParameters),
        run(run),
        generation(generation),
        halving(halving) {}
  static constexpr std::array<Parameter, 0> kNoParameters{};
  std::int64_t run;
  int generation;
  int halving;
};

/// A Newton run of refine_all and the trials of its current step asked for ahead of it.
struct NewtonSearch {
  NewtonRun run;
  std::uint32_t issued = 0; ///< the halvings of the current step given to a lane, by bit
  std::array<std::optional<StrideDerivatives>, NewtonRun::kHalvings> ahead{}; ///< arrived early
};

/// Newton (NewtonRun) from each start i at (settings_of(i), energies[i]) with `newton`; the
/// starts skipped on a stop request come back unconverged and are discarded by the caller.
///
/// Lockstep walkers (supports_lockstep) with the variational Jacobian run the strides of many Newton runs in
/// lockstep lanes, a batch a thread, each thread taking starts as its lanes free; a run's next stride takes
/// the lane of its last at once. When no run waits for a lane (the last starts have been taken), an idle lane
/// computes a trial some run will ask for should its current trial fail (the step halved once more): the line
/// searches of the last runs, which would otherwise leave the lanes idle, then cost a stride a step instead
/// of one a halving. A run takes only the strides it asks for, in its own order, so each computes exactly
/// what refine_fixed_point does from its start, and the result is the same for any thread and lane count.
/// Other walkers refine each start with refine_fixed_point, in parallel.
template <class Walkers, class SettingsOf>
std::vector<FixedPoint> refine_all(const std::vector<VloState>& starts, const std::vector<double>& energies,
                                   SettingsOf settings_of, const NewtonOptions& newton,
                                   const Walkers& walkers, const StopRequest& stop) {
  const auto n = static_cast<std::int64_t>(starts.size());
  std::vector<FixedPoint> refined(n);
  if (variational_newton<Walkers>(newton)) {
    std::atomic<std::int64_t> next_start{0};
    detail::parallel_team(0, [&] {
      std::deque<std::int64_t> ready;             // this thread's runs waiting for a lane
      std::map<std::int64_t, NewtonSearch> going; // and all of its runs not yet done (a few a lane)
      std::int64_t turn = -1;                     // whose trial a lane computed ahead last
      const auto take_start = [&] {
        const std::int64_t i = next_start++;
        if (i >= n || (stop && stop())) return false;
        going.emplace(i, NewtonSearch{NewtonRun(settings_of(i), energies[i], starts[i], newton, true)});
        ready.push_back(i);
        return true;
      };
      // Gives lane `job` run i's trial k halvings past the one it asks for.
      const auto issue = [&](std::optional<NewtonJob>& job, std::int64_t i, int k, VloState z) {
        NewtonSearch& s = going.at(i);
        const int h = s.run.halving() + k;
        s.issued |= 1u << h;
        job.emplace(settings_of(i), energies[i], z, i, s.run.generation(), h);
      };
      const auto source = [&](std::optional<NewtonJob>& job) {
        if (ready.empty()) take_start();
        if (!ready.empty()) {
          const std::int64_t i = ready.front();
          ready.pop_front();
          issue(job, i, 0, going.at(i).run.point());
          return true;
        }
        // The runs in turn, from the one after the last that had a trial computed ahead.
        auto it = going.upper_bound(turn);
        for (std::size_t tried = 0; tried < going.size(); ++tried, ++it) {
          if (it == going.end()) it = going.begin();
          const auto& [i, s] = *it;
          for (int k = 1; const std::optional<VloState> z = s.run.lookahead(k); ++k) {
            const int h = s.run.halving() + k;
            if ((s.issued >> h & 1u) == 0 && !s.ahead[h]) {
              turn = i;
              issue(job, i, k, *z);
              return true;
            }
          }
        }
        return false;
      };
      // Hands run i the stride it asked for, and then any it asks for next that arrived early.
      const auto deliver = [&](std::int64_t i, StrideDerivatives d) {
        NewtonSearch& s = going.at(i);
        for (;;) {
          const int generation = s.run.generation();
          s.run.take_stride(d);
          if (s.run.need() != NewtonRun::Need::stride) {
            refined[i] = s.run.result();
            going.erase(i);
            return;
          }
          if (s.run.generation() != generation) { // a new step: the trials of the last are moot
            s.issued = 0;
            s.ahead = {};
          }
          std::optional<StrideDerivatives>& early = s.ahead[s.run.halving()];
          if (!early) break;
          d = *early;
          early.reset();
        }
        if ((s.issued >> s.run.halving() & 1u) == 0) ready.push_front(i); // else it is in a lane
      };
      const auto sink = [&](NewtonJob& job) {
        const StrideDerivatives& d = job.finish();
        const auto it = going.find(job.run);
        if (it == going.end()) return; // the run ended while this trial was in a lane
        NewtonSearch& s = it->second;
        if (job.generation != s.run.generation()) return; // a trial of a step already taken
        if (job.halving == s.run.halving()) return deliver(job.run, d);
        s.ahead[job.halving] = d;
      };
      Lockstep<kLanes, NewtonJob>::run(source, sink);
    });
    return refined;
  }
  detail::parallel_for(std::int64_t{0}, n, {}, [&](std::int64_t i) {
    if (stop && stop()) return;
    refined[i] = refine_fixed_point(settings_of(i), energies[i], starts[i], newton, walkers);
  });
  return refined;
}

} // namespace detail

/// Refines each start (in parallel, OpenMP) and returns for each the index of its gait in
/// `gaits` (appended in the order of their first start, so the result is the same for any
/// thread count), or -1.
///
/// One answer per gait, also near a bifurcation: a converged point near one (near_bifurcation)
/// is refined on to kPolishTolerance, which narrows its merge_uncertainty by that factor, so
/// that two gaits close to a branch point or fold (1e-5 apart at 1e-6 from it) are told apart
/// while the many points Newton leaves in one flat valley are not. Points are then merged by
/// same_gait, the most certain first: each joins the first gait it is the same as, so a point
/// of a wide valley cannot join two gaits into one.
template <class Walkers, class SettingsOf>
std::vector<int> refine_and_merge(const std::vector<VloState>& starts, const std::vector<double>& energies,
                                  SettingsOf settings_of, const NewtonOptions& newton, const Walkers& walkers,
                                  std::vector<FixedPoint>& gaits, const StopRequest& stop = {}) {
  const auto n = static_cast<std::int64_t>(starts.size());
  std::vector<FixedPoint> refined = detail::refine_all(starts, energies, settings_of, newton, walkers, stop);
  NewtonOptions polish = newton;
  polish.tolerance = std::min(newton.tolerance, kPolishTolerance);
  std::vector<std::int64_t> near;
  std::vector<VloState> near_z;
  std::vector<double> near_energies;
  for (std::int64_t i = 0; i < n; ++i) {
    if (!refined[i].converged || !near_bifurcation(refined[i])) continue;
    near.push_back(i);
    near_z.push_back(refined[i].z);
    near_energies.push_back(energies[i]);
  }
  const std::vector<FixedPoint> finer = detail::refine_all(
      near_z, near_energies, [&](std::int64_t k) { return settings_of(near[k]); }, polish, walkers, stop);
  for (std::size_t k = 0; k < near.size(); ++k) {
    // Where P's own rounding keeps the residual above the polish tolerance, the first stays.
    if (finer[k].converged) refined[near[k]] = finer[k];
  }
  // Candidates in order of certainty (then of their start), the gaits given first of all.
  std::vector<const FixedPoint*> points;
  std::vector<std::int64_t> first_start;
  for (const FixedPoint& g : gaits) {
    points.push_back(&g);
    first_start.push_back(-1);
  }
  std::vector<std::int64_t> order;
  std::vector<double> uncertainty(n, 0.0);
  for (std::int64_t i = 0; i < n; ++i) {
    if (!refined[i].converged) continue;
    uncertainty[i] = merge_uncertainty(refined[i]);
    order.push_back(i);
  }
  std::stable_sort(order.begin(), order.end(),
                   [&](std::int64_t a, std::int64_t b) { return uncertainty[a] < uncertainty[b]; });
  std::vector<int> cluster(n, -1);
  for (std::int64_t i : order) {
    const auto same = std::find_if(points.begin(), points.end(),
                                   [&](const FixedPoint* g) { return same_gait(*g, refined[i]); });
    cluster[i] = static_cast<int>(same - points.begin());
    if (same == points.end()) {
      points.push_back(&refined[i]);
      first_start.push_back(i);
    } else if (first_start[cluster[i]] > i) {
      first_start[cluster[i]] = i;
    }
  }
  // New gaits in the order of their first start; each is its most certain point.
  std::vector<int> renumber(points.size());
  std::vector<int> fresh;
  for (std::size_t c = 0; c < points.size(); ++c) {
    if (first_start[c] < 0)
      renumber[c] = static_cast<int>(c);
    else
      fresh.push_back(static_cast<int>(c));
  }
  std::stable_sort(fresh.begin(), fresh.end(), [&](int a, int b) { return first_start[a] < first_start[b]; });
  std::vector<FixedPoint> added;
  for (int c : fresh) {
    renumber[c] = static_cast<int>(gaits.size() + added.size());
    added.push_back(*points[c]);
  }
  gaits.insert(gaits.end(), added.begin(), added.end());
  std::vector<int> which(n, -1);
  for (std::int64_t i = 0; i < n; ++i) {
    if (cluster[i] >= 0) which[i] = renumber[cluster[i]];
  }
  return which;
}

/// The fixed points a scan leads to.
struct ScanFixedPoints {
  std::vector<std::int64_t> candidates; ///< flat indices meeting the seed's criterion
  std::vector<int> candidate_gait;      ///< per candidate: index into gaits, or -1
  std::vector<FixedPoint> gaits;        ///< distinct fixed points
};

/// The configurations of a scan that meet the seed's criterion, gathered a range of
/// configurations at a time (a scan read chunk by chunk): their flat indices and start heights.
struct SeedCandidates {
  std::vector<std::int64_t> index;
  std::vector<double> y0; ///< [m]

  /// Adds those of `r` (configurations r.first, r.first + 1, ...).
  void add(const ScanResults& r, const SeedCriterion& c = {}) {
    for (std::int64_t n = 0; n < r.size; ++n) {
      if (!meets_seed_criterion(r, n, c)) continue;
      index.push_back(r.first + n);
      y0.push_back(r.y_vlo[n * (r.strides + 1)]);
    }
  }
};

/// Refines each candidate from (y0, 0) with the map of `map_dt` (model, rules and angle are
/// the scan's), and merges them into distinct gaits.
template <class Walkers = Rk4Walkers>
ScanFixedPoints fixed_points_from_candidates(const ScanSpec& spec, const SeedCandidates& found, double map_dt,
                                             const NewtonOptions& newton = {}, const Walkers& walkers = {},
                                             const StopRequest& stop = {}) {
  ScanFixedPoints out;
  out.candidates = found.index;
  std::vector<VloState> starts;
  std::vector<double> energies;
  std::vector<double> alphas;
  for (std::size_t i = 0; i < found.index.size(); ++i) {
    const GridIndex g = spec.grid.unflat(found.index[i]);
    starts.push_back({found.y0[i], 0.0});
    energies.push_back(spec.grid.energy.value(g.energy));
    alphas.push_back(spec.grid.alpha.value(g.alpha));
  }
  const auto settings_of = [&](std::int64_t i) {
    return WalkSettings{spec.model, alphas[i], spec.rules, map_dt, spec.max_stride_time, {}};
  };
  out.candidate_gait = refine_and_merge(starts, energies, settings_of, newton, walkers, out.gaits, stop);
  return out;
}

/// Applies the seed's criterion to a scan's results in memory and refines each candidate
/// (fixed_points_from_candidates).
template <class Walkers = Rk4Walkers>
ScanFixedPoints fixed_points_from_scan(const ScanSpec& spec, const ScanResults& r, double map_dt,
                                       const NewtonOptions& newton = {}, const SeedCriterion& c = {},
                                       const Walkers& walkers = {}, const StopRequest& stop = {}) {
  SeedCandidates found;
  found.add(r, c);
  return fixed_points_from_candidates(spec, found, map_dt, newton, walkers, stop);
}

/// Where point mode starts Newton at one (E, alpha).
struct PointSearch {
  int symmetric_samples = 200;   ///< y samples along vy = 0 for bracketing y1 - y0
  int start_heights = 12;        ///< the coarse grid of starts: heights in (l0 sin(alpha), l0)
  int start_velocities = 11;     ///< and vertical velocities in [-max_vy, max_vy]
  double max_vy = 0.5;           ///< [m/s]
  std::vector<VloState> guesses; ///< more starts
};

/// The lowest energy [J] at which some VLO height in [l0 sin(alpha), l0] can start at rest
/// horizontally: below it there is no stride map at all.
inline double minimum_vlo_energy(const ModelParameters& p, double alpha) {
  const double low = p.leg_length * std::sin(alpha);
  // The potential m g y + k (l0 - y)^2 / 2 is a parabola with its minimum at l0 - m g / k.
  const double y = std::clamp(p.leg_length - p.mass * p.gravity / p.stiffness, low, p.leg_length);
  return vlo_potential(p, y);
}

/// A problem with a point search at (energy [J], alpha [rad]) with `map` (its model and dt) and
/// `newton`, in one line, or an empty string.
inline std::string validate_point_search(const WalkSettings& map, double energy,
                                         const NewtonOptions& newton) {
  if (std::string problem = validate(map.model); !problem.empty()) return problem;
  const double alpha = map.touchdown_angle;
  if (!(alpha > 0.0 && alpha <= std::numbers::pi / 2)) return "alpha must lie in (0, pi/2] rad";
  if (!std::isfinite(energy)) return "energy must be finite";
  if (const double least = minimum_vlo_energy(map.model, alpha); energy < least) {
    return "energy " + std::to_string(energy) + " J is below the potential energy of every VLO height in " +
           "[l0 sin(alpha), l0] (at least " + std::to_string(least) + " J)";
  }
  for (const auto& [p, v] :
       {std::pair{Parameter::map_dt, map.dt}, std::pair{Parameter::difference_step, newton.difference_step},
        std::pair{Parameter::tolerance, newton.tolerance}}) {
    if (std::string problem = check_parameter(p, v); !problem.empty()) return problem;
  }
  return {};
}

/// Point mode's coarse grid of Newton starts with `settings` (its angle and leg length):
/// heights in (l0 sin(alpha), l0), vertical velocities in [-max_vy, max_vy].
inline std::vector<VloState> grid_starts(const WalkSettings& settings, const PointSearch& search) {
  const double l0 = settings.model.leg_length;
  const double low = l0 * std::sin(settings.touchdown_angle);
  std::vector<VloState> starts;
  for (int a = 0; a < search.start_heights; ++a) {
    for (int b = 0; b < search.start_velocities; ++b) {
      const double y = low + (a + 0.5) * (l0 - low) / search.start_heights;
      const double vy = search.start_velocities == 1
                            ? 0.0
                            : -search.max_vy + 2.0 * search.max_vy * b / (search.start_velocities - 1);
      starts.push_back({y, vy});
    }
  }
  return starts;
}

/// All fixed points found at energy `energy` [J] with `settings` (angle, model, rules, map dt).
template <class Walkers = Rk4Walkers>
std::vector<FixedPoint> fixed_points_at(const WalkSettings& settings, double energy,
                                        const PointSearch& search = {}, const NewtonOptions& newton = {},
                                        const Walkers& walkers = {}, const StopRequest& stop = {}) {
  const double l0 = settings.model.leg_length;
  const double low = l0 * std::sin(settings.touchdown_angle);
  std::vector<VloState> starts;

  // Symmetric gaits: sign changes of g(y) = P_y(y, 0) - y between neighbouring samples whose
  // strides both complete, each narrowed by Illinois on g while its strides keep completing.
  const int n = search.symmetric_samples;
  std::vector<double> ys(n);
  std::vector<VloState> zs(n);
  std::vector<Stride> ps(n);
  for (int i = 0; i < n; ++i) {
    ys[i] = low + (i + 0.5) * (l0 - low) / n;
    zs[i] = {ys[i], 0.0};
  }
  // In chunks of a few lockstep batches, so that both threads and lanes have work.
  const int chunk = 4 * kLanes;
  detail::parallel_for(0, (n + chunk - 1) / chunk, {}, [&](int c) {
    if (stop && stop()) return;
    const int first = c * chunk;
    const auto count = static_cast<std::size_t>(std::min(chunk, n - first));
    strides(settings, energy, std::span<const VloState>(zs).subspan(first, count),
            std::span<Stride>(ps).subspan(first, count), walkers);
  });
  for (int i = 0; i + 1 < n; ++i) {
    if (ps[i].status != Status::ok || ps[i + 1].status != Status::ok) continue;
    const double ga = ps[i].next.y - ys[i];
    const double gb = ps[i + 1].next.y - ys[i + 1];
    if ((ga > 0.0) == (gb > 0.0)) continue;
    bool defined = true;
    const auto g = [&](double y) {
      const Stride p = stride(settings, energy, {y, 0.0}, walkers);
      defined = defined && p.status == Status::ok;
      return defined ? (ga > 0.0 ? 1.0 : -1.0) * (p.next.y - y) : 0.0;
    };
    const double root = find_crossing(g, ys[i], std::fabs(ga), ys[i + 1], -std::fabs(gb));
    starts.push_back({defined ? root : 0.5 * (ys[i] + ys[i + 1]), 0.0});
  }
  // Asymmetric gaits, and any others the bracketing missed.
  const std::vector<VloState> grid = grid_starts(settings, search);
  starts.insert(starts.end(), grid.begin(), grid.end());
  starts.insert(starts.end(), search.guesses.begin(), search.guesses.end());

  std::vector<FixedPoint> gaits;
  const std::vector<double> energies(starts.size(), energy);
  refine_and_merge(
      starts, energies, [&](std::int64_t) { return settings; }, newton, walkers, gaits, stop);
  std::sort(gaits.begin(), gaits.end(),
            [](const FixedPoint& a, const FixedPoint& b) { return a.z.y < b.z.y; });
  return gaits;
}

} // namespace slipwalk
