#pragma once
/// \file
/// The gait atlas: families of gaits in one parameter and the curves in two parameters that
/// bound the regions of stable walking.
///
/// Families (families.hpp) are followed from starting fixed points: those found at one map
/// point (fixed_points.hpp's point search), or given (from a fixed_points.h5). For a region of
/// a parameter plane (p1, p2), the starts are the symmetric gaits found by bracketing along
/// vy = 0 at `seed_points` values of p1 on each of `lines` values of p2 (including both ends
/// of its range), and the families are followed in p1; asymmetric and period-two families join
/// them where they are born. Every fold, flip, Neimark-Sacker and branch point located on them
/// that bounds stable gaits, and every end of a family of stable gaits at y* = l0, is then
/// followed in (p1, p2) over the region (boundaries.hpp), unless it lies on a curve followed
/// already: each curve is reported once. Where a curve ends at another bound of stable gaits
/// (it runs into an end of walking, or an end's curve meets a bifurcation), the curve of that
/// bound goes on from its end. The lines run in parallel; the curves one after the
/// other, each with its test function's differences in parallel; every result is the same for
/// any number of threads.
#include <algorithm>
#include <complex>
#include <cstdint>
#include <functional>
#include <mutex>
#include <optional>
#include <vector>

#include <slipwalk/boundaries.hpp>
#include <slipwalk/detail/parallel.hpp>
#include <slipwalk/families.hpp>
#include <slipwalk/fixed_points.hpp>

namespace slipwalk {

/// A starting gait at its map point.
struct AtlasSeed {
  WalkSettings settings;
  double energy = 0.0; ///< [J]
  VloState z;          ///< [m, m/s]
};

/// Families followed and the curves that bound their stable parts.
struct Atlas {
  Families families;
  std::vector<BoundaryCurve> curves;
};

struct AtlasOptions {
  FamilyOptions family;
  CurveOptions curve;
  int lines = 5;          ///< region: values of p2 at which families are followed
  int seed_points = 8;    ///< region: values of p1 on each line where symmetric gaits are sought
  int seed_samples = 200; ///< heights of the bracketing along vy = 0 at each
};

/// Called with (work done, total) while an atlas is made; returns false to stop it.
using AtlasProgress = std::function<bool(std::int64_t, std::int64_t)>;

namespace detail {

/// Appends `more` to `all`, renumbering its branches.
inline void append_families(Families& all, Families more) {
  const int offset = static_cast<int>(all.branches.size());
  for (Branch& b : more.branches) {
    if (b.parent >= 0) b.parent += offset;
    all.branches.push_back(std::move(b));
  }
  for (Bifurcation& b : more.bifurcations) {
    b.branch += offset;
    all.bifurcations.push_back(std::move(b));
  }
}

/// Whether two seeds differ only in the parameter `free` and z: one tracer follows both.
inline bool same_map_point_but(const AtlasSeed& a, const AtlasSeed& b, Parameter free) {
  for (Parameter p : kParameters) {
    if (p != free && parameter_value(a.settings, a.energy, p) != parameter_value(b.settings, b.energy, p))
      return false;
  }
  return a.settings.rules == b.settings.rules && a.settings.dt == b.settings.dt &&
         a.settings.max_stride_time == b.settings.max_stride_time &&
         a.settings.locate_events == b.settings.locate_events;
}

} // namespace detail

/// The families in `o.family.parameter` through the seeds: seeds that differ only in that
/// parameter share a tracer (so a family through several of them is followed once), tracers
/// run in parallel, and their families are numbered in the order of their first seeds.
/// `progress` gets the tracers done of all.
template <class Walkers = Rk4Walkers>
Families follow_families(const std::vector<AtlasSeed>& seeds, const AtlasOptions& o,
                         const AtlasProgress& progress = {}, const Walkers& walkers = {}) {
  std::vector<std::vector<const AtlasSeed*>> groups;
  for (const AtlasSeed& s : seeds) {
    const auto g = std::find_if(groups.begin(), groups.end(), [&](const auto& group) {
      return detail::same_map_point_but(*group.front(), s, o.family.parameter);
    });
    if (g == groups.end()) {
      groups.push_back({&s});
    } else {
      g->push_back(&s);
    }
  }
  const auto n = static_cast<std::int64_t>(groups.size());
  std::vector<Families> found(groups.size());
  std::int64_t done = 0;
  bool cancelled = false;
  std::mutex progressing; // guards done, cancelled and the calls of progress
  detail::parallel_for(std::int64_t{0}, n, {}, [&](std::int64_t i) {
    {
      const std::scoped_lock lock(progressing);
      if (cancelled) return;
    }
    const AtlasSeed& first = *groups[i].front();
    FamilyTracer<Walkers> tracer(first.settings, first.energy, o.family, walkers);
    for (const AtlasSeed* s : groups[i])
      tracer.follow(s->z, parameter_value(s->settings, s->energy, o.family.parameter));
    if (o.family.switch_branches) tracer.switch_branches();
    found[i] = tracer.families();
    const std::scoped_lock lock(progressing);
    ++done;
    if (progress && !progress(done, n)) cancelled = true;
  });
  Families all;
  for (Families& f : found) detail::append_families(all, std::move(f));
  return all;
}

/// The map point of a located bifurcation: `base` (rules, map dt, ...) with every parameter
/// as located, and its energy.
inline std::pair<WalkSettings, double> map_point_of(const WalkSettings& base, const GaitSample& at) {
  WalkSettings s = base;
  double e = 0.0;
  for (Parameter p : kParameters) set_parameter(s, e, p, at.parameter(p));
  return {s, e};
}

/// Whether a curve is followed from bifurcation b: it bounds stable gaits (a Neimark-Sacker
/// point, a fold, branch point or flip whose other eigenvalue lies inside the unit circle, or
/// the end at y* = l0 of a family of stable gaits), on a family of period one (the curves of
/// period-two families are not followed).
inline bool starts_boundary(const Bifurcation& b) {
  if (b.family == FamilyKind::period_two) return false;
  if (b.kind == BifurcationKind::end && b.end != EndReason::reaches_l0) return false;
  return bounds_stable_gaits(b);
}

/// The starts of the curves that go on with curve c's bound of stable gaits beyond its end
/// `side` (0 before its first point, 1 after its last), at that end's point, as bifurcations
/// of c's family: where c runs into an end of walking (y* at l0, a tangential touchdown) while
/// it bounds stable gaits (else it would have ended for that first), that end's curve; where
/// the gaits on an end's curve stop being stable, the curve of the bifurcation there, which
/// its eigenvalues tell: a complex pair on the unit circle, a Neimark-Sacker point; -1, a flip;
/// +1, a fold, or on the symmetric family a branch point (the first whose system solves), as
/// where an asymmetric gait meets the symmetric family; where a Neimark-Sacker pair becomes
/// real (a strong resonance: both eigenvalues at +1 or at -1), the fold's, branch point's or
/// flip's curve that passes there.
inline std::vector<Bifurcation> continuing_starts(const BoundaryCurve& c, int side) {
  const EndReason why = c.ends[static_cast<std::size_t>(side)];
  if (c.points.empty()) return {};
  Bifurcation b;
  b.family = c.family;
  b.at = side == 0 ? c.points.front().gait : c.points.back().gait;
  const auto as = [&](BifurcationKind kind, EndReason end = EndReason::none) {
    Bifurcation k = b;
    k.kind = kind;
    k.end = end;
    return k;
  };
  if ((why == EndReason::tangential_touchdown || why == EndReason::reaches_l0) && c.end != why)
    return {as(BifurcationKind::end, why)};
  const bool unstable_end = c.kind == BifurcationKind::end && why == EndReason::end_becomes_unstable;
  const bool resonance = c.kind == BifurcationKind::neimark_sacker && why == EndReason::strong_resonance;
  if (!unstable_end && !resonance) return {};
  const std::complex<double> l = b.at.eigenvalues[0]; // the largest: the one on the unit circle
  // At a located resonance the pair is real to the end's tolerance: its sign tells 1:1 or 1:2.
  if (unstable_end && l.imag() != 0.0) return {as(BifurcationKind::neimark_sacker)};
  if (l.real() < 0.0) return {as(BifurcationKind::flip)};
  if (c.family == FamilyKind::asymmetric && std::fabs(b.at.z.vy) < kNearFamily) {
    // An asymmetric gait at +1 next to vy = 0 is where its family meets the symmetric one: a
    // branch point of that family.
    Bifurcation branch = as(BifurcationKind::branch_point);
    branch.family = FamilyKind::symmetric;
    branch.at.z.vy = 0.0;
    return {branch};
  }
  if (c.family == FamilyKind::symmetric)
    return {as(BifurcationKind::fold), as(BifurcationKind::branch_point)};
  return {as(BifurcationKind::fold)};
}

/// The curves over `box` of the bifurcations of `families` (located with map points `base`)
/// that bound stable gaits, each followed by the curves that go on from its ends
/// (continuing_starts); each curve once.
template <class Walkers = Rk4Walkers>
std::vector<BoundaryCurve> follow_boundaries(const Families& families, const WalkSettings& base,
                                             const ParameterBox& box, const CurveOptions& o,
                                             const AtlasProgress& progress = {},
                                             const Walkers& walkers = {}) {
  std::vector<BoundaryCurve> curves;
  enum class Followed { added, known, unsolved };
  // Follows b's curve unless it lies on one followed already.
  const auto follow = [&](const Bifurcation& b, int origin, int continues) {
    const auto [settings, energy] = map_point_of(base, b.at);
    const std::optional<BifurcationSystem<Walkers>> probe =
        curve_system(settings, energy, b, box, o, walkers);
    if (!probe) return Followed::unsolved;
    // b's point corrected onto its curve with p2 fixed, as follow_curve starts: a point that
    // was located on another bound (a curve's end) lies on the curve only to that bound's
    // tolerance.
    Eigen::VectorXd x = curve_unknowns(*probe, b);
    Eigen::VectorXd fix = Eigen::VectorXd::Zero(x.size());
    fix(x.size() - 1) = 1.0;
    const auto start = correct(*probe, x, x, fix, o.continuation);
    if (!start) return Followed::unsolved;
    x = start->first;
    if (std::any_of(curves.begin(), curves.end(), [&](const BoundaryCurve& c) {
          return on_boundary_curve(c, *probe, x, o.continuation);
        })) {
      return Followed::known;
    }
    // From the corrected point, where follow_curve's own correction has nothing left to do.
    Bifurcation on = b;
    WalkSettings s;
    double e = 0.0;
    probe->gait.map_point(x, s, e, on.at.z);
    for (Parameter p : kParameters) on.at.parameters[index_of(p)] = parameter_value(s, e, p);
    std::optional<BoundaryCurve> c = follow_curve(settings, energy, on, box, o, walkers);
    if (!c) return Followed::unsolved;
    c->origin = origin;
    c->continues = continues;
    curves.push_back(std::move(*c));
    return Followed::added;
  };
  const auto n = static_cast<std::int64_t>(families.bifurcations.size());
  for (std::int64_t i = 0; i < n; ++i) {
    if (progress && !progress(i, n)) break;
    const Bifurcation& b = families.bifurcations[i];
    if (!starts_boundary(b) || follow(b, static_cast<int>(i), -1) != Followed::added) continue;
    // The bound goes on from the curve's ends, and from theirs (each curve once, so this ends).
    for (std::size_t k = curves.size() - 1; k < curves.size(); ++k) {
      for (int side = 0; side < 2; ++side) {
        for (const Bifurcation& t : continuing_starts(curves[k], side)) {
          if (follow(t, -1, static_cast<int>(k)) != Followed::unsolved) break;
        }
      }
    }
  }
  return curves;
}

/// The starts of a region's families: the symmetric gaits at `o.seed_points` values of p1 (the
/// centres of equal subdivisions of its range) on each of `o.lines` values of p2 (its range
/// divided evenly, both ends included), from `base` (its other parameters, rules and map dt).
template <class Walkers = Rk4Walkers>
std::vector<AtlasSeed> region_seeds(const WalkSettings& base, double energy, const ParameterBox& box,
                                    const AtlasOptions& o, const Walkers& walkers = {}) {
  const int lines = std::max(o.lines, 1);
  const int points = std::max(o.seed_points, 1);
  std::vector<std::vector<AtlasSeed>> found(static_cast<std::size_t>(lines) * points);
  PointSearch symmetric_only;
  symmetric_only.symmetric_samples = o.seed_samples;
  symmetric_only.start_heights = 0;
  symmetric_only.start_velocities = 0;
  detail::parallel_for(0, lines * points, {}, [&](int k) {
    const int line = k / points;
    const int point = k % points;
    WalkSettings s = base;
    double e = energy;
    const double p2 = lines == 1 ? box.min[1] : box.min[1] + (box.max[1] - box.min[1]) * line / (lines - 1);
    const double p1 = box.min[0] + (box.max[0] - box.min[0]) * (point + 0.5) / points;
    set_parameter(s, e, box.parameters[1], p2);
    set_parameter(s, e, box.parameters[0], p1);
    if (validate(s.model).empty() && e >= minimum_vlo_energy(s.model, s.touchdown_angle)) {
      for (const FixedPoint& g : fixed_points_at(s, e, symmetric_only, NewtonOptions{}, walkers)) {
        found[k].push_back({s, e, g.z});
      }
    }
  });
  std::vector<AtlasSeed> seeds;
  for (auto& f : found) seeds.insert(seeds.end(), f.begin(), f.end());
  return seeds;
}

/// Families from `seeds` in box's first parameter, and the curves bounding their stable gaits
/// over `box` (p1 = o.family.parameter).
template <class Walkers = Rk4Walkers>
Atlas make_atlas(const std::vector<AtlasSeed>& seeds, const WalkSettings& base, const ParameterBox& box,
                 const AtlasOptions& o, const Walkers& walkers = {}) {
  Atlas atlas;
  atlas.families = follow_families(seeds, o, {}, walkers);
  atlas.curves = follow_boundaries(atlas.families, base, box, o.curve, {}, walkers);
  return atlas;
}

} // namespace slipwalk
