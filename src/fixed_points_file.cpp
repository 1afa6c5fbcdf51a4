#include <slipwalk/io/fixed_points_file.hpp>

#include <cmath>
#include <complex>
#include <numbers>

#include <slipwalk/limits.hpp>

#include <slipwalk/io/error.hpp>
#include "file_header.hpp"
#include "h5.hpp"
#include "json.hpp"
#include "text.hpp"

namespace slipwalk {
namespace {

double positive_attribute(const h5::Reader& file, const std::string& name) {
  const double v = file.double_attribute(name);
  if (!(v > 0.0 && std::isfinite(v))) throw Error(file.path() + ": attribute " + name + " must be positive");
  return v;
}

} // namespace

Dataset fixed_points_dataset(const FixedPointsReport& r, const Provenance& provenance) {
  Dataset d;
  d.add_attributes(header_attributes("fixed_points", kFixedPointsSchemaVersion,
                                     "fixed points of the stride map of the spring-mass walker", provenance));
  d.add_attributes({{"mode", r.mode}, {"source", r.source}, {"rules", std::string(rules_name(r.rules))}});
  d.add_attributes(integrator_attributes(r.integrator));
  d.add_attributes(model_attributes(r.model));
  d.add_attributes({{"map_dt", r.map_dt},
                    {"jacobian", std::string(jacobian_name(r.newton.jacobian))},
                    {"difference_step", r.newton.difference_step},
                    {"newton_tolerance", r.newton.tolerance},
                    {"wall_seconds", r.wall_seconds}});
  d.add_dimension("fixed_point", index_values(r.gaits.size()), "", "fixed point number");
  d.add_dimension("eig", index_values(2), "", "eigenvalue number, largest modulus first");
  d.add_dimension("candidate", index_values(r.candidates.size()), "",
                  "grid configuration meeting the seed's criterion");
  add_fields(d, "fixed_point", kFixedPointFields, std::span<const FixedPoint>(r.gaits));
  add_fields(d, "candidate", kCandidateFields, std::span<const Candidate>(r.candidates));
  return d;
}

void write_fixed_points_file(const std::string& path, const FixedPointsReport& r,
                             const Provenance& provenance) {
  write_dataset(path, fixed_points_dataset(r, provenance));
}

FixedPointsFile read_fixed_points_file(const std::string& path) {
  const h5::Reader file(path);
  check_header(file, "fixed_points", kFixedPointsSchemaVersion);
  FixedPointsFile f;
  f.provenance = read_provenance(file);
  FixedPointsReport& r = f.report;
  r.mode = file.string_attribute("mode");
  if (r.mode != "scan" && r.mode != "point")
    throw Error(path + ": mode " + quote(r.mode) + " is not scan or point");
  r.source = file.string_attribute("source");
  r.rules = read_rules(file);
  r.integrator = read_integrator(file);
  r.model = read_model(file);
  r.map_dt = file.double_attribute("map_dt");
  if (const std::string problem = check_parameter(Parameter::map_dt, r.map_dt); !problem.empty()) {
    throw Error(path + ": " + problem);
  }
  try {
    r.newton.jacobian = parse_jacobian(file.string_attribute("jacobian"));
  } catch (const Error& e) {
    throw Error(path + ": " + e.what());
  }
  r.newton.difference_step = positive_attribute(file, "difference_step");
  r.newton.tolerance = positive_attribute(file, "newton_tolerance");
  r.wall_seconds = file.double_attribute("wall_seconds");

  if (file.index_dimension("eig", 0) != 2) throw Error(path + ": eig is not the two eigenvalues");
  const hsize_t n = file.index_dimension("fixed_point", 0);
  r.gaits.resize(n);
  h5::read_fields(file, kFixedPointFields, r.gaits, 2);
  for (hsize_t i = 0; i < n; ++i) {
    FixedPoint& g = r.gaits[i];
    g.converged = true; // the file holds converged gaits only
    g.status = Status::ok;
    g.eig.ok = true;
    // The file against itself: a converged gait's values are finite, its angle a touchdown
    // angle, and its stability what its eigenvalues say.
    const std::string which = path + ": fixed point " + std::to_string(i);
    for (const double v :
         {g.energy, g.alpha, g.z.y, g.z.vy, g.vx, g.eig.max_modulus, g.eig.values[0].real(),
          g.eig.values[0].imag(), g.eig.values[1].real(), g.eig.values[1].imag(), g.residual}) {
      if (!std::isfinite(v)) throw Error(which + " has a value that is not finite");
    }
    if (!(g.alpha > 0.0 && g.alpha <= std::numbers::pi / 2)) {
      throw Error(which + " has alpha " + std::to_string(g.alpha) + ", outside (0, pi/2] rad");
    }
    if (g.stable != (g.eig.max_modulus < 1.0)) {
      throw Error(which + " is marked " + (g.stable ? "stable" : "unstable") + " but its max_modulus is " +
                  std::to_string(g.eig.max_modulus));
    }
  }

  const hsize_t m = file.index_dimension("candidate", 0);
  r.candidates.assign(m, Candidate{0.0, 0.0, 0.0, {-1, -1, -1}, -1});
  h5::read_fields(file, kCandidateFields, r.candidates, 0);
  for (hsize_t i = 0; i < m; ++i) {
    const int gait = r.candidates[i].gait;
    if (gait < -1 || gait >= static_cast<std::int64_t>(n)) {
      throw Error(path + ": candidate_fixed_point holds " + std::to_string(gait) + ", not a fixed point");
    }
  }
  return f;
}

std::string fixed_points_table(const FixedPointsReport& r) {
  std::string out =
      format("%4s %7s %8s %13s %10s  %-20s %-20s %8s %-8s %-20s %-20s %7s %7s %7s %3s %8s  %-7s  %s\n", "#",
             "E [J]", "alpha", "y* [m]", "vy* [m/s]", "lambda_1", "lambda_2", "|lambda|", "stable",
             "lambda_1^2 (2 str.)", "lambda_2^2", "step[m]", "T [s]", "v [m/s]", "it", "residual", "gait",
             r.mode == "scan" ? "from y0_index" : "");
  for (std::size_t i = 0; i < r.gaits.size(); ++i) {
    const FixedPoint& g = r.gaits[i];
    std::string from;
    for (const Candidate& c : r.candidates) {
      if (c.gait != static_cast<int>(i)) continue;
      if (!from.empty()) from += ',';
      from += std::to_string(c.index.y0);
    }
    out += format(
        "%4zu %7.2f %8.5f %13.10f %+10.2e  %-20s %-20s %8.5f %-8s %-20s %-20s %7.4f %7.4f %7.4f %3d %8.1e  "
        "%-7s  %s\n",
        i, g.energy, g.alpha, g.z.y, g.z.vy, complex_text(g.eig.values[0]).c_str(),
        complex_text(g.eig.values[1]).c_str(), g.eig.max_modulus, g.stable ? "stable" : "unstable",
        complex_text(g.eig.values[0] * g.eig.values[0]).c_str(),
        complex_text(g.eig.values[1] * g.eig.values[1]).c_str(), g.step_length, g.step_time, g.speed,
        g.iterations, g.residual, std::string(gait_name(g.gait)).c_str(), from.c_str());
  }
  std::string near;
  for (std::size_t i = 0; i < r.gaits.size(); ++i) {
    if (near_bifurcation(r.gaits[i])) near += (near.empty() ? "" : ", ") + std::to_string(i);
  }
  if (!near.empty()) {
    out +=
        "near a bifurcation (an eigenvalue within 1e-3 of +1, -1 or the unit circle; a small change of the "
        "parameters can change its stability or the number of gaits): " +
        near + "\n";
  }
  return out;
}

std::string fixed_points_json(const FixedPointsReport& r) {
  std::vector<Json> gaits;
  for (const FixedPoint& g : r.gaits) {
    Json j;
    add_json(j, g, kFixedPointFields, 2);
    gaits.push_back(std::move(j));
  }
  return json_document({{"fixed_points", gaits}});
}

} // namespace slipwalk
