#include <slipwalk/io/atlas_file.hpp>

#include <chrono>
#include <complex>
#include <cstdint>

#include <slipwalk/io/error.hpp>
#include <slipwalk/io/output_file.hpp>

#include "file_header.hpp"
#include "h5.hpp"
#include "json.hpp"
#include "text.hpp"

namespace slipwalk {
namespace {

Parameter family_parameter(const AtlasSpec& s) { return s.mode == "region" ? s.region[0] : s.vary; }

/// A variable for each parameter of the map point at `points`, named and with units as
/// parameters.hpp names them.
void add_parameter_variables(Dataset& d, const std::string& dimension, std::span<const GaitSample> points) {
  for (Parameter p : kParameters) {
    std::vector<double> v;
    v.reserve(points.size());
    for (const GaitSample& g : points) v.push_back(g.parameter(p));
    d.add_variable(std::string(parameter_name(p)), {dimension}, std::move(v),
                   "parameter " + std::string(parameter_name(p)) + " of the map point",
                   std::string(parameter_units(p)));
  }
}

/// A point's parameters, its VLO state, eigenvalues and stability on `dimension` of `d`.
void add_gait_variables(Dataset& d, const std::string& dimension, std::span<const GaitSample> points) {
  add_parameter_variables(d, dimension, points);
  add_fields(d, dimension, kGaitFields, points);
}

/// The points of `items`, in order, with the index of the item each belongs to.
template <class Item, class Point, class Points>
std::pair<std::vector<Point>, std::vector<std::int32_t>> flattened(const std::vector<Item>& items,
                                                                   Points points_of) {
  std::pair<std::vector<Point>, std::vector<std::int32_t>> out;
  for (std::size_t i = 0; i < items.size(); ++i) {
    for (const Point& p : points_of(items[i])) {
      out.first.push_back(p);
      out.second.push_back(static_cast<std::int32_t>(i));
    }
  }
  return out;
}

/// A point of a family, a bifurcation or a curve in the JSON: the map point's energy, alpha,
/// stiffness and `extra` parameter, then what kGaitFields and kFamilyPointFields show.
Json gait_json(const GaitSample& g, Parameter extra) {
  Json out;
  for (Parameter p : {Parameter::energy, Parameter::alpha, Parameter::stiffness, extra}) {
    out[std::string(parameter_name(p))] = json_number(g.parameter(p));
  }
  add_json(out, g, kGaitFields, 2);
  add_json(out, g, kFamilyPointFields);
  return out;
}

} // namespace

AtlasReport make_atlas_report(const AtlasSpec& spec, const std::optional<VloState>& start,
                              const AtlasStages& stages) {
  const auto begin = std::chrono::steady_clock::now();
  AtlasReport report;
  report.spec = spec;
  const AtlasOptions options = atlas_options(spec);
  std::vector<AtlasSeed> seeds;
  if (spec.mode == "region") {
    seeds = region_seeds(spec.settings, spec.energy, region_box(spec), options);
  } else {
    if (const std::string problem = validate_point_search(spec.settings, spec.energy, NewtonOptions{});
        !problem.empty()) {
      throw Error(problem);
    }
    if (start) {
      const FixedPoint fp = refine_fixed_point(spec.settings, spec.energy, *start);
      if (!fp.converged) {
        throw Error(
            format("the start y = %.10g m, vy = %.10g m/s is not near a fixed point: Newton from it does "
                   "not converge (stride %s, residual %g)",
                   start->y, start->vy, std::string(status_name(fp.status)).c_str(), fp.residual));
      }
      seeds.push_back({spec.settings, spec.energy, fp.z});
    } else {
      for (const FixedPoint& g : fixed_points_at(spec.settings, spec.energy))
        seeds.push_back({spec.settings, spec.energy, g.z});
    }
    if (seeds.empty()) {
      throw Error("no fixed point at energy " + std::to_string(spec.energy) + " J, alpha " +
                  std::to_string(spec.settings.touchdown_angle) + " rad: no family to follow");
    }
  }
  report.seeds = seeds.size();
  const auto stage = [&](const char* label) { return stages ? stages(label) : AtlasProgress{}; };
  report.atlas.families = follow_families(seeds, options, stage("families"));
  if (spec.mode == "region" && !interrupted()) {
    report.atlas.curves = follow_boundaries(report.atlas.families, spec.settings, region_box(spec),
                                            options.curve, stage("curves"));
  }
  report.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  return report;
}

Dataset atlas_dataset(const AtlasReport& r, const Provenance& provenance) {
  Dataset d;
  const AtlasSpec& s = r.spec;
  d.add_attributes(header_attributes(
      "atlas", kAtlasSchemaVersion,
      "families of periodic gaits of the spring-mass walker and the curves bounding stable walking",
      provenance));
  d.add_attributes({{"mode", s.mode},
                    {"rules", std::string(rules_name(s.settings.rules))},
                    {"integrator", std::string("rk4")}});
  d.add_attributes(model_attributes(s.settings.model));
  d.add_attributes({{"energy", s.energy},
                    {"alpha", s.settings.touchdown_angle},
                    {"map_dt", s.settings.dt},
                    {"jacobian", std::string(jacobian_name(s.derivatives.method))},
                    {"difference_step", s.derivatives.difference_step},
                    {"family_parameter", std::string(parameter_name(family_parameter(s)))}});
  if (s.mode == "region") {
    d.add_attributes({{"region", std::string(parameter_name(s.region[0])) + "," +
                                     std::string(parameter_name(s.region[1]))}});
  }
  d.add_attributes({{"seeds", static_cast<std::int64_t>(r.seeds)},
                    {"wall_seconds", r.wall_seconds},
                    {"configuration", to_toml(s)}});
  const std::string eig_name = "eigenvalue number, largest modulus first";

  const Families& f = r.atlas.families;
  {
    const auto [points, owner] =
        flattened<Branch, GaitSample>(f.branches, [](const Branch& b) { return b.points; });
    Dataset& g = d.add_group(kAtlasGroups[0]);
    g.add_dimension("point", index_values(points.size()), "", "point of a family");
    g.add_dimension("eig", index_values(2), "", eig_name);
    g.add_dimension("branch", index_values(f.branches.size()), "", "family of gaits");
    g.add_variable("branch_of_point", {"point"}, owner, "the family the point belongs to");
    add_gait_variables(g, "point", points);
    add_fields(g, "point", kFamilyPointFields, std::span<const GaitSample>(points));
    add_fields(g, "branch", kBranchFields, std::span<const Branch>(f.branches));
  }
  {
    std::vector<GaitSample> at;
    for (const Bifurcation& b : f.bifurcations) at.push_back(b.at);
    Dataset& g = d.add_group(kAtlasGroups[1]);
    g.add_dimension("bifurcation", index_values(f.bifurcations.size()), "", "located bifurcation or end");
    g.add_dimension("eig", index_values(2), "", eig_name);
    add_fields(g, "bifurcation", kBifurcationFields, std::span<const Bifurcation>(f.bifurcations));
    add_gait_variables(g, "bifurcation", at);
    add_fields(g, "bifurcation", kBifurcationTestFields, std::span<const Bifurcation>(f.bifurcations));
  }
  {
    const std::vector<BoundaryCurve>& c = r.atlas.curves;
    const auto [points, owner] =
        flattened<BoundaryCurve, CurveSample>(c, [](const BoundaryCurve& x) { return x.points; });
    std::vector<GaitSample> gaits;
    for (const CurveSample& p : points) gaits.push_back(p.gait);
    Dataset& g = d.add_group(kAtlasGroups[2]);
    g.add_dimension("curve_point", index_values(points.size()), "", "point of a bifurcation curve");
    g.add_dimension("eig", index_values(2), "", eig_name);
    g.add_dimension("curve", index_values(c.size()), "", "bifurcation curve in the region's plane");
    g.add_variable("curve_of_point", {"curve_point"}, owner, "the curve the point belongs to");
    add_gait_variables(g, "curve_point", gaits);
    add_fields(g, "curve_point", kCurvePointFields, std::span<const CurveSample>(points));
    add_fields(g, "curve", kCurveFields, std::span<const BoundaryCurve>(c));
  }
  return d;
}

void write_atlas_file(const std::string& path, const AtlasReport& r, const Provenance& provenance) {
  write_dataset(path, atlas_dataset(r, provenance));
}

namespace {

/// The group `name` of `file`, with its `eig` dimension checked.
h5::Reader atlas_group(const h5::Reader& file, const char* name) {
  h5::Reader g(file, name);
  if (g.index_dimension("eig", 0) != 2) throw Error(g.path() + ": eig is not the two eigenvalues");
  return g;
}

/// `n` points' map parameters and kGaitFields (add_gait_variables), read from `g`.
std::vector<GaitSample> read_gait_variables(const h5::Reader& g, hsize_t n) {
  for (Parameter p : kParameters) g.read<double>(std::string(parameter_name(p)), {n});
  std::vector<GaitSample> points(n);
  h5::read_fields(g, kGaitFields, points, 2);
  return points;
}

/// Throws unless each of `values` (the variable `name` of `g`) lies in [low, count).
template <class Values>
void check_indices(const h5::Reader& g, const std::string& name, const Values& values, std::int64_t low,
                   std::size_t count) {
  for (const auto v : values) {
    if (v < low || v >= static_cast<std::int64_t>(count)) {
      throw Error(g.path() + ": " + name + " holds " + std::to_string(v) + ", not an index below " +
                  std::to_string(count));
    }
  }
}

} // namespace

void check_atlas_file(const std::string& path) {
  const h5::Reader file(path);
  check_header(file, "atlas", kAtlasSchemaVersion);
  std::size_t branch_count = 0;
  std::size_t bifurcation_count = 0;
  {
    const h5::Reader g = atlas_group(file, kAtlasGroups[0]);
    const hsize_t n = g.index_dimension("point", 0);
    std::vector<Branch> branches(g.index_dimension("branch", 0));
    branch_count = branches.size();
    check_indices(g, "branch_of_point", g.read<std::int32_t>("branch_of_point", {n}), 0, branch_count);
    std::vector<GaitSample> points = read_gait_variables(g, n);
    h5::read_fields(g, kFamilyPointFields, points, 2);
    h5::read_fields(g, kBranchFields, branches, 2);
    std::vector<int> parents;
    for (const Branch& b : branches) parents.push_back(b.parent);
    check_indices(g, "branch_parent", parents, -1, branch_count);
  }
  {
    const h5::Reader g = atlas_group(file, kAtlasGroups[1]);
    std::vector<Bifurcation> found(g.index_dimension("bifurcation", 0));
    bifurcation_count = found.size();
    h5::read_fields(g, kBifurcationFields, found, 2);
    read_gait_variables(g, found.size());
    h5::read_fields(g, kBifurcationTestFields, found, 2);
    std::vector<int> families;
    for (const Bifurcation& b : found) families.push_back(b.branch);
    check_indices(g, "branch", families, -1, branch_count);
  }
  {
    const h5::Reader g = atlas_group(file, kAtlasGroups[2]);
    const hsize_t n = g.index_dimension("curve_point", 0);
    std::vector<BoundaryCurve> curves(g.index_dimension("curve", 0));
    check_indices(g, "curve_of_point", g.read<std::int32_t>("curve_of_point", {n}), 0, curves.size());
    std::vector<CurveSample> points(n);
    read_gait_variables(g, n);
    h5::read_fields(g, kCurvePointFields, points, 2);
    h5::read_fields(g, kCurveFields, curves, 2);
    std::vector<int> origins, continues;
    for (const BoundaryCurve& c : curves) {
      origins.push_back(c.origin);
      continues.push_back(c.continues);
    }
    check_indices(g, "curve_origin", origins, -1, bifurcation_count);
    check_indices(g, "curve_continues", continues, -1, curves.size());
  }
}

std::string atlas_summary(const AtlasReport& r) {
  const Families& f = r.atlas.families;
  const Parameter p = family_parameter(r.spec);
  const std::string name(parameter_name(p));
  std::string out =
      format("%zu famil%s from %zu starting gait%s; %zu bifurcations and ends; %zu curves; %.2f s\n",
             f.branches.size(), f.branches.size() == 1 ? "y" : "ies", r.seeds, r.seeds == 1 ? "" : "s",
             f.bifurcations.size(), r.atlas.curves.size(), r.wall_seconds);
  out += format("%4s %-11s %6s %5s %14s %14s %s\n", "#", "family", "parent", "pts", (name + " from").c_str(),
                "to", "stable stretches");
  for (std::size_t i = 0; i < f.branches.size(); ++i) {
    const Branch& b = f.branches[i];
    std::string stable;
    for (std::size_t k = 0; k < b.points.size(); ++k) {
      if (!b.points[k].stable || (k > 0 && b.points[k - 1].stable)) continue;
      std::size_t e = k;
      while (e + 1 < b.points.size() && b.points[e + 1].stable) ++e;
      stable += format("%s[%.5f, %.5f]", stable.empty() ? "" : " ", b.points[k].parameter(p),
                       b.points[e].parameter(p));
    }
    out += format("%4zu %-11s %6d %5zu %14.6f %14.6f %s\n", i, std::string(family_kind_name(b.kind)).c_str(),
                  b.parent, b.points.size(), b.points.front().parameter(p), b.points.back().parameter(p),
                  stable.empty() ? "-" : stable.c_str());
  }
  out += format("%4s %-14s %6s %9s %13s %8s %13s %10s  %-20s %-20s %s\n", "#", "kind", "family", "energy",
                "alpha", "k [N/m]", "y* [m]", "vy* [m/s]", "lambda_1", "lambda_2", "what");
  for (std::size_t i = 0; i < f.bifurcations.size(); ++i) {
    const Bifurcation& b = f.bifurcations[i];
    out += format("%4zu %-14s %6d %9.4f %13.10f %8.1f %13.10f %+10.3e  %-20s %-20s %s\n", i,
                  std::string(bifurcation_kind_name(b.kind)).c_str(), b.branch,
                  b.at.parameter(Parameter::energy), b.at.parameter(Parameter::alpha),
                  b.at.parameter(Parameter::stiffness), b.at.z.y, b.at.z.vy,
                  complex_text(b.at.eigenvalues[0]).c_str(), complex_text(b.at.eigenvalues[1]).c_str(),
                  b.reason.c_str());
  }
  for (std::size_t i = 0; i < r.atlas.curves.size(); ++i) {
    const BoundaryCurve& c = r.atlas.curves[i];
    double worst = 0.0;
    for (const CurveSample& s : c.points) worst = std::max(worst, s.residual);
    const std::string kind = c.kind == BifurcationKind::end
                                 ? format("end (%s)", std::string(end_reason_name(c.end)).c_str())
                                 : std::string(bifurcation_kind_name(c.kind));
    const std::string from = c.continues >= 0 ? format("from curve %d's end", c.continues)
                                              : format("from bifurcation %d", c.origin);
    out += format("curve %zu: %s of the %s family (%s), %zu points, largest residual %.1e; ends: %s | %s\n",
                  i, kind.c_str(), std::string(family_kind_name(c.family)).c_str(), from.c_str(),
                  c.points.size(), worst, std::string(end_reason_name(c.ends[0])).c_str(),
                  std::string(end_reason_name(c.ends[1])).c_str());
  }
  return out;
}

std::string atlas_json(const AtlasReport& r) {
  const Families& f = r.atlas.families;
  const Parameter extra = r.spec.mode == "region" ? r.spec.region[1] : family_parameter(r.spec);
  std::vector<Json> branches;
  for (const Branch& b : f.branches) {
    Json j;
    add_json(j, b, kBranchFields);
    j["points"] = Json::array();
    for (const GaitSample& p : b.points) {
      Json point = gait_json(p, extra);
      point["arclength"] = json_number(p.arclength); // along the family: the JSON's families only
      j["points"].push_back(std::move(point));
    }
    branches.push_back(std::move(j));
  }
  std::vector<Json> bifurcations;
  for (const Bifurcation& b : f.bifurcations) {
    Json j = gait_json(b.at, extra);
    add_json(j, b, kBifurcationFields);
    add_json(j, b, kBifurcationTestFields);
    j["reason"] = b.reason; // the words of the summary: the JSON's only
    bifurcations.push_back(std::move(j));
  }
  std::vector<Json> curves;
  for (const BoundaryCurve& c : r.atlas.curves) {
    Json j;
    add_json(j, c, kCurveFields);
    j["parameters"] = {parameter_name(c.parameters[0]), parameter_name(c.parameters[1])};
    j["points"] = Json::array();
    for (const CurveSample& p : c.points) {
      Json point = gait_json(p.gait, extra);
      add_json(point, p, kCurvePointFields);
      j["points"].push_back(std::move(point));
    }
    curves.push_back(std::move(j));
  }
  return json_document({{"branches", branches}, {"bifurcations", bifurcations}, {"curves", curves}});
}

} // namespace slipwalk
