#include <slipwalk/io/atlas_file.hpp>

#include <complex>

#include "file_header.hpp"
#include "h5.hpp"
#include "text.hpp"

namespace slipwalk {
namespace {

template <class T, class Item, class F>
std::vector<T> each(const std::vector<Item>& items, F f) {
  std::vector<T> v;
  v.reserve(items.size());
  for (const Item& x : items) v.push_back(static_cast<T>(f(x)));
  return v;
}

void flags_of_families(hid_t ds) { h5::write_flags(ds, kFamilyKinds, family_kind_name); }
void flags_of_kinds(hid_t ds) { h5::write_flags(ds, kBifurcationKinds, bifurcation_kind_name); }
void flags_of_reasons(hid_t ds) { h5::write_flags(ds, kEndReasons, end_reason_name); }
void flags_of_parameters(hid_t ds) { h5::write_flags(ds, kParameters, parameter_name); }
void flags_of_statuses(hid_t ds) {
  std::array<Status, kFileStatuses.size() + 1> all{};
  std::copy(kFileStatuses.begin(), kFileStatuses.end(), all.begin());
  all.back() = Status::running; // "no stride failed" in end_status
  h5::write_flags(ds, all, status_name);
}

void yes_no(hid_t ds, const char* meanings) {
  const std::int8_t flags[] = {0, 1};
  h5::write_attribute(ds, "flag_values", std::span<const std::int8_t>(flags));
  h5::write_attribute(ds, "flag_meanings", std::string(meanings));
}

/// The columns every point of a family, a bifurcation and a curve has, on dimension `dim` of
/// `group`: the map point's parameters, the VLO state and the eigenvalues.
void write_gait_columns(h5::Writer& file, const std::string& group, const std::string& dim,
                        const std::vector<GaitSample>& g) {
  const std::vector<std::string> d{group + "/" + dim};
  for (Parameter p : kParameters) {
    file.variable<double>(group + "/" + std::string(parameter_name(p)), d,
                          each<double>(g, [p](const GaitSample& x) { return x.parameter(p); }),
                          "parameter " + std::string(parameter_name(p)) + " of the map point",
                          std::string(parameter_units(p)));
  }
  file.variable<double>(group + "/y", d, each<double>(g, [](const GaitSample& x) { return x.z.y; }),
                        "height at the VLO", "m");
  file.variable<double>(group + "/vy", d, each<double>(g, [](const GaitSample& x) { return x.z.vy; }),
                        "vertical velocity at the VLO", "m s-1");
  std::vector<double> re;
  std::vector<double> im;
  for (const GaitSample& x : g) {
    for (const std::complex<double>& l : x.eigenvalues) {
      re.push_back(l.real());
      im.push_back(l.imag());
    }
  }
  const std::vector<std::string> de{group + "/" + dim, group + "/eig"};
  file.variable<double>(group + "/eig_re", de, re, "eigenvalue of d(P^period)/dz, real part", "1");
  file.variable<double>(group + "/eig_im", de, im, "eigenvalue of d(P^period)/dz, imaginary part", "1");
  file.variable<double>(group + "/max_modulus", d,
                        each<double>(g, [](const GaitSample& x) { return x.max_modulus; }),
                        "largest eigenvalue modulus", "1");
  h5::Id stable = file.variable<std::int8_t>(
      group + "/stable", d, each<std::int8_t>(g, [](const GaitSample& x) { return x.stable; }),
      "both eigenvalues inside the unit circle");
  yes_no(stable.get(), "unstable stable");
  file.variable<double>(group + "/arclength", d,
                        each<double>(g, [](const GaitSample& x) { return x.arclength; }),
                        "arclength along the family or curve, in the continuation's scaled unknowns", "1");
}

std::string gait_json(const GaitSample& g, Parameter extra) {
  std::string out =
      format("\"energy\": %.17g, \"alpha\": %.17g, \"stiffness\": %.17g, ", g.parameter(Parameter::energy),
             g.parameter(Parameter::alpha), g.parameter(Parameter::stiffness));
  if (extra != Parameter::energy && extra != Parameter::alpha && extra != Parameter::stiffness) {
    out += format("\"%s\": %.17g, ", std::string(parameter_name(extra)).c_str(), g.parameter(extra));
  }
  out += format("\"y\": %.17g, \"vy\": %.17g, ", g.z.y, g.z.vy);
  out += format("\"eigenvalues\": [{\"re\": %.17g, \"im\": %.17g}, {\"re\": %.17g, \"im\": %.17g}], ",
                g.eigenvalues[0].real(), g.eigenvalues[0].imag(), g.eigenvalues[1].real(),
                g.eigenvalues[1].imag());
  out += format("\"stable\": %s, \"near_bifurcation\": %s", g.stable ? "true" : "false",
                g.near_bifurcation ? "true" : "false");
  return out;
}

std::string json_text(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

Parameter family_parameter(const AtlasSpec& s) { return s.mode == "region" ? s.region[0] : s.vary; }

} // namespace

void write_atlas_file(const std::string& path, const AtlasReport& r, const Provenance& provenance) {
  h5::Writer file(path);
  const hid_t root = file.root();
  write_header(root, "atlas", kAtlasSchemaVersion,
               "families of periodic gaits of the spring-mass walker and the curves bounding stable walking",
               provenance);
  const AtlasSpec& s = r.spec;
  h5::write_attribute(root, "mode", s.mode);
  h5::write_attribute(root, "rules", std::string(rules_name(s.settings.rules)));
  h5::write_attribute(root, "integrator", std::string("rk4"));
  write_model(root, s.settings.model);
  h5::write_attribute(root, "energy", s.energy);
  h5::write_attribute(root, "alpha", s.settings.touchdown_angle);
  h5::write_attribute(root, "map_dt", s.settings.dt);
  h5::write_attribute(root, "jacobian", std::string(jacobian_name(s.derivatives.method)));
  h5::write_attribute(root, "difference_step", s.derivatives.difference_step);
  h5::write_attribute(root, "family_parameter", std::string(parameter_name(family_parameter(s))));
  if (s.mode == "region") {
    h5::write_attribute(
        root, "region",
        std::string(parameter_name(s.region[0])) + "," + std::string(parameter_name(s.region[1])));
  }
  h5::write_attribute(root, "seeds", static_cast<std::int64_t>(r.seeds));
  h5::write_attribute(root, "wall_seconds", r.wall_seconds);
  h5::write_attribute(root, "configuration", to_toml(s));

  const Families& f = r.atlas.families;
  // branches: every point of every family, flat.
  {
    std::vector<GaitSample> points;
    std::vector<std::int32_t> owner;
    for (std::size_t b = 0; b < f.branches.size(); ++b) {
      for (const GaitSample& p : f.branches[b].points) {
        points.push_back(p);
        owner.push_back(static_cast<std::int32_t>(b));
      }
    }
    file.group("branches");
    file.dimension<std::int32_t>("branches/point", index_values(points.size()), "", "point of a family");
    file.dimension<std::int32_t>("branches/eig", index_values(2), "",
                                 "eigenvalue number, largest modulus first");
    file.dimension<std::int32_t>("branches/branch", index_values(f.branches.size()), "", "family of gaits");
    const std::vector<std::string> d{"branches/point"};
    file.variable<std::int32_t>("branches/branch_of_point", d, owner, "the family the point belongs to");
    write_gait_columns(file, "branches", "point", points);
    h5::Id near = file.variable<std::int8_t>(
        "branches/near_bifurcation", d,
        each<std::int8_t>(points, [](const GaitSample& x) { return x.near_bifurcation; }),
        "an eigenvalue within 1e-3 of +1 or -1, or of modulus within 1e-3 of 1 (complex)");
    yes_no(near.get(), "no yes");
    file.variable<double>("branches/step_length", d,
                          each<double>(points, [](const GaitSample& x) { return x.step_length; }),
                          "step length of the first stride", "m");
    file.variable<double>("branches/step_time", d,
                          each<double>(points, [](const GaitSample& x) { return x.step_time; }),
                          "time from VLO to VLO of the first stride", "s");
    const std::vector<std::string> db{"branches/branch"};
    flags_of_families(
        file.variable<std::int8_t>("branches/branch_kind", db,
                                   each<std::int8_t>(f.branches, [](const Branch& b) { return b.kind; }),
                                   "which fixed points the family is made of")
            .get());
    flags_of_parameters(
        file.variable<std::int8_t>("branches/branch_parameter", db,
                                   each<std::int8_t>(f.branches, [](const Branch& b) { return b.parameter; }),
                                   "the parameter along the family")
            .get());
    file.variable<std::int32_t>(
        "branches/branch_parent", db,
        each<std::int32_t>(f.branches, [](const Branch& b) { return b.parent; }),
        "the family it was born from at a branch point or flip (-1: a starting gait's)");
  }
  // bifurcations.
  {
    const std::vector<Bifurcation>& b = f.bifurcations;
    file.group("bifurcations");
    file.dimension<std::int32_t>("bifurcations/bifurcation", index_values(b.size()), "",
                                 "located bifurcation or end");
    file.dimension<std::int32_t>("bifurcations/eig", index_values(2), "",
                                 "eigenvalue number, largest modulus first");
    const std::vector<std::string> d{"bifurcations/bifurcation"};
    flags_of_kinds(
        file.variable<std::int8_t>("bifurcations/kind", d,
                                   each<std::int8_t>(b, [](const Bifurcation& x) { return x.kind; }),
                                   "what happens there")
            .get());
    flags_of_reasons(
        file.variable<std::int8_t>("bifurcations/end_reason", d,
                                   each<std::int8_t>(b, [](const Bifurcation& x) { return x.end; }),
                                   "why the family ends there (kind end)")
            .get());
    flags_of_statuses(
        file.variable<std::int8_t>("bifurcations/end_status", d,
                                   each<std::int8_t>(b, [](const Bifurcation& x) { return x.status; }),
                                   "the status of the stride that fails there (end_reason stride_fails)")
            .get());
    flags_of_families(
        file.variable<std::int8_t>("bifurcations/family", d,
                                   each<std::int8_t>(b, [](const Bifurcation& x) { return x.family; }),
                                   "the kind of family it lies on")
            .get());
    file.variable<std::int32_t>("bifurcations/branch", d,
                                each<std::int32_t>(b, [](const Bifurcation& x) { return x.branch; }),
                                "the family it lies on");
    write_gait_columns(file, "bifurcations", "bifurcation",
                       each<GaitSample>(b, [](const Bifurcation& x) { return x.at; }));
    file.variable<double>(
        "bifurcations/test_value", d, each<double>(b, [](const Bifurcation& x) { return x.test_value; }),
        "its determinant there: det(J - I) (fold, branch point), det(J + I) (flip), det(J) - 1 "
        "(Neimark-Sacker)",
        "1");
  }
  // curves.
  {
    const std::vector<BoundaryCurve>& c = r.atlas.curves;
    std::vector<GaitSample> points;
    std::vector<double> test;
    std::vector<double> residual;
    std::vector<std::int32_t> owner;
    for (std::size_t i = 0; i < c.size(); ++i) {
      for (const CurveSample& p : c[i].points) {
        points.push_back(p.gait);
        test.push_back(p.test);
        residual.push_back(p.residual);
        owner.push_back(static_cast<std::int32_t>(i));
      }
    }
    file.group("curves");
    file.dimension<std::int32_t>("curves/curve_point", index_values(points.size()), "",
                                 "point of a bifurcation curve");
    file.dimension<std::int32_t>("curves/eig", index_values(2), "",
                                 "eigenvalue number, largest modulus first");
    file.dimension<std::int32_t>("curves/curve", index_values(c.size()), "",
                                 "bifurcation curve in the region's plane");
    const std::vector<std::string> d{"curves/curve_point"};
    file.variable<std::int32_t>("curves/curve_of_point", d, owner, "the curve the point belongs to");
    write_gait_columns(file, "curves", "curve_point", points);
    file.variable<double>("curves/test_value", d, test, "the test function of the curve's defining system",
                          "1");
    file.variable<double>(
        "curves/residual", d, residual,
        "max |F| of the defining system (P(z) - z, both components, and the test function)");
    const std::vector<std::string> dc{"curves/curve"};
    flags_of_kinds(
        file.variable<std::int8_t>("curves/curve_kind", dc,
                                   each<std::int8_t>(c, [](const BoundaryCurve& x) { return x.kind; }),
                                   "the bifurcation the curve continues")
            .get());
    flags_of_families(
        file.variable<std::int8_t>("curves/curve_family", dc,
                                   each<std::int8_t>(c, [](const BoundaryCurve& x) { return x.family; }),
                                   "the kind of family whose bifurcation it is")
            .get());
    flags_of_reasons(
        file.variable<std::int8_t>("curves/curve_end", dc,
                                   each<std::int8_t>(c, [](const BoundaryCurve& x) { return x.end; }),
                                   "for an end's curve (curve_kind end), which end; none for the others")
            .get());
    file.variable<std::int32_t>("curves/curve_origin", dc,
                                each<std::int32_t>(c, [](const BoundaryCurve& x) { return x.origin; }),
                                "the bifurcation (in the bifurcations group) it was started from, or -1");
    file.variable<std::int32_t>(
        "curves/curve_continues", dc,
        each<std::int32_t>(c, [](const BoundaryCurve& x) { return x.continues; }),
        "the curve at whose end it was started (it goes on with that curve's bound of stable gaits), or -1");
    flags_of_reasons(
        file.variable<std::int8_t>("curves/curve_start_reason", dc,
                                   each<std::int8_t>(c, [](const BoundaryCurve& x) { return x.ends[0]; }),
                                   "why the curve ends before its first point")
            .get());
    flags_of_reasons(
        file.variable<std::int8_t>("curves/curve_end_reason", dc,
                                   each<std::int8_t>(c, [](const BoundaryCurve& x) { return x.ends[1]; }),
                                   "why the curve ends after its last point")
            .get());
  }
  file.close();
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
  const Parameter p = family_parameter(r.spec);
  const Parameter extra = r.spec.mode == "region" ? r.spec.region[1] : p;
  std::string out = "{\"branches\": [";
  for (std::size_t i = 0; i < f.branches.size(); ++i) {
    const Branch& b = f.branches[i];
    out += i ? ",\n  " : "\n  ";
    out += format("{\"kind\": \"%s\", \"parameter\": \"%s\", \"parent\": %d, \"points\": [",
                  std::string(family_kind_name(b.kind)).c_str(),
                  std::string(parameter_name(b.parameter)).c_str(), b.parent);
    for (std::size_t k = 0; k < b.points.size(); ++k) {
      out += k ? ", " : "";
      out += '{';
      out += gait_json(b.points[k], extra);
      out += format(", \"arclength\": %.17g}", b.points[k].arclength);
    }
    out += "]}";
  }
  out += f.branches.empty() ? "],\n" : "\n],\n";
  out += "\"bifurcations\": [";
  for (std::size_t i = 0; i < f.bifurcations.size(); ++i) {
    const Bifurcation& b = f.bifurcations[i];
    out += i ? ",\n  " : "\n  ";
    out += format("{\"kind\": \"%s\", \"reason\": %s, ", std::string(bifurcation_kind_name(b.kind)).c_str(),
                  json_text(b.reason).c_str());
    if (b.kind == BifurcationKind::end) {
      out += format("\"end_reason\": \"%s\", ", std::string(end_reason_name(b.end)).c_str());
    }
    out += format("\"family\": \"%s\", \"branch\": %d, ", std::string(family_kind_name(b.family)).c_str(),
                  b.branch);
    out += gait_json(b.at, extra) + format(", \"test_value\": %.3g}", b.test_value);
  }
  out += f.bifurcations.empty() ? "],\n" : "\n],\n";
  out += "\"curves\": [";
  for (std::size_t i = 0; i < r.atlas.curves.size(); ++i) {
    const BoundaryCurve& c = r.atlas.curves[i];
    out += i ? ",\n  " : "\n  ";
    out += format("{\"kind\": \"%s\", ", std::string(bifurcation_kind_name(c.kind)).c_str());
    if (c.kind == BifurcationKind::end) {
      out += format("\"end_reason\": \"%s\", ", std::string(end_reason_name(c.end)).c_str());
    }
    out += format(
        "\"family\": \"%s\", \"parameters\": [\"%s\", \"%s\"], \"origin\": %d, \"continues\": %d, "
        "\"ends\": [\"%s\", \"%s\"], \"points\": [",
        std::string(family_kind_name(c.family)).c_str(), std::string(parameter_name(c.parameters[0])).c_str(),
        std::string(parameter_name(c.parameters[1])).c_str(), c.origin, c.continues,
        std::string(end_reason_name(c.ends[0])).c_str(), std::string(end_reason_name(c.ends[1])).c_str());
    for (std::size_t k = 0; k < c.points.size(); ++k) {
      out += k ? ", " : "";
      out += '{';
      out += gait_json(c.points[k].gait, extra);
      out += format(", \"residual\": %.3g}", c.points[k].residual);
    }
    out += "]}";
  }
  out += r.atlas.curves.empty() ? "]}\n" : "\n]}\n";
  return out;
}

} // namespace slipwalk
