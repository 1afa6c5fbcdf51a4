#include <slipwalk/io/fixed_points_file.hpp>

#include <cmath>
#include <complex>
#include <cstdio>
#include <numeric>

#include <slipwalk/limits.hpp>

#include <slipwalk/io/error.hpp>
#include "file_header.hpp"
#include "h5.hpp"

namespace slipwalk {
namespace {

std::string format(const char* pattern, auto... values) {
  char buffer[512];
  std::snprintf(buffer, sizeof buffer, pattern, values...);
  return buffer;
}

std::string complex_text(std::complex<double> z) { return format("%9.6f%+9.6fi", z.real(), z.imag()); }

// The fixed-point file's variables: each field written once, here, for the writer and the
// reader. The accessors take a gait by reference; the writer only reads through them.

/// A number of each gait: a variable on (fixed_point).
struct GaitField {
  const char* name;
  const char* long_name;
  const char* units;
  double& (*of)(FixedPoint&);
};
const GaitField kGaitFields[] = {
    {"energy", "total energy", "J", [](FixedPoint& g) -> double& { return g.energy; }},
    {"alpha", "touchdown angle", "rad", [](FixedPoint& g) -> double& { return g.alpha; }},
    {"y", "height at the VLO", "m", [](FixedPoint& g) -> double& { return g.z.y; }},
    {"vy", "vertical velocity at the VLO", "m s-1", [](FixedPoint& g) -> double& { return g.z.vy; }},
    {"vx", "horizontal velocity at the VLO", "m s-1", [](FixedPoint& g) -> double& { return g.vx; }},
    {"max_modulus", "largest eigenvalue modulus of the one-stride map", "1",
     [](FixedPoint& g) -> double& { return g.eig.max_modulus; }},
    {"step_length", "step length", "m", [](FixedPoint& g) -> double& { return g.step_length; }},
    {"step_time", "time from VLO to VLO", "s", [](FixedPoint& g) -> double& { return g.step_time; }},
    {"speed", "mean forward speed, step length over step time", "m s-1",
     [](FixedPoint& g) -> double& { return g.speed; }},
    {"residual", "max |P(z*) - z*| over (y [m], vy [m/s])", "",
     [](FixedPoint& g) -> double& { return g.residual; }},
};

/// A number of each grid configuration that met the seed's criterion: a variable on (candidate).
struct CandidateField {
  const char* name;
  const char* long_name;
  const char* units;
  double& (*of)(Candidate&);
};
const CandidateField kCandidateFields[] = {
    {"candidate_energy", "energy of the configuration", "J",
     [](Candidate& c) -> double& { return c.energy; }},
    {"candidate_alpha", "touchdown angle of the configuration", "rad",
     [](Candidate& c) -> double& { return c.alpha; }},
    {"candidate_y0", "initial height of the configuration", "m",
     [](Candidate& c) -> double& { return c.y0; }},
};

const h5::Flags kStableFlags{{0, 1}, "unstable stable"};
const std::vector<std::string> kOnGait{"fixed_point"};
const std::vector<std::string> kOnEig{"fixed_point", "eig"};
const std::vector<std::string> kOnCandidate{"candidate"};

template <class T, class Item, class Of>
std::vector<T> column(const std::vector<Item>& items, Of of) {
  std::vector<T> v;
  v.reserve(items.size());
  for (const Item& item : items) v.push_back(static_cast<T>(of(const_cast<Item&>(item))));
  return v;
}

std::vector<std::int32_t> index(std::size_t n) {
  std::vector<std::int32_t> v(n);
  std::iota(v.begin(), v.end(), 0);
  return v;
}

double positive_attribute(const h5::Reader& file, const std::string& name) {
  const double v = file.double_attribute(name);
  if (!(v > 0.0 && std::isfinite(v))) throw Error(file.path() + ": attribute " + name + " must be positive");
  return v;
}

} // namespace

void write_fixed_points_file(const std::string& path, const FixedPointsReport& r,
                             const Provenance& provenance) {
  h5::Writer file(path);
  const hid_t root = file.root();
  write_header(root, "fixed_points", kFixedPointsSchemaVersion,
               "fixed points of the stride map of the spring-mass walker", provenance);
  h5::write_attribute(root, "mode", r.mode);
  h5::write_attribute(root, "source", r.source);
  h5::write_attribute(root, "rules", std::string(rules_name(r.rules)));
  write_integrator(root, r.integrator);
  write_model(root, r.model);
  h5::write_attribute(root, "map_dt", r.map_dt);
  h5::write_attribute(root, "difference_step", r.newton.difference_step);
  h5::write_attribute(root, "newton_tolerance", r.newton.tolerance);
  h5::write_attribute(root, "wall_seconds", r.wall_seconds);

  const std::vector<FixedPoint>& g = r.gaits;
  file.dimension<std::int32_t>("fixed_point", index(g.size()), "", "fixed point number");
  file.dimension<std::int32_t>("eig", index(2), "", "eigenvalue number, largest modulus first");
  file.dimension<std::int32_t>("candidate", index(r.candidates.size()), "",
                               "grid configuration meeting the seed's criterion");
  for (const GaitField& f : kGaitFields) {
    file.variable<double>(f.name, kOnGait, column<double>(g, f.of), f.long_name, f.units);
  }
  const h5::Id stable = file.variable<std::int8_t>(
      "stable", kOnGait, column<std::int8_t>(g, [](FixedPoint& x) { return x.stable; }),
      "both eigenvalues inside the unit circle");
  h5::write_flags(stable.get(), kStableFlags);
  file.variable<std::int32_t>("newton_iterations", kOnGait,
                              column<std::int32_t>(g, [](FixedPoint& x) { return x.iterations; }),
                              "Newton iterations");
  std::vector<double> re;
  std::vector<double> im;
  for (const FixedPoint& x : g) {
    for (const auto& v : x.eig.values) {
      re.push_back(v.real());
      im.push_back(v.imag());
    }
  }
  file.variable<double>("eig_re", kOnEig, re, "eigenvalue of dP/dz, real part", "1");
  file.variable<double>("eig_im", kOnEig, im, "eigenvalue of dP/dz, imaginary part", "1");

  for (const CandidateField& f : kCandidateFields) {
    file.variable<double>(f.name, kOnCandidate, column<double>(r.candidates, f.of), f.long_name, f.units);
  }
  file.variable<std::int32_t>("candidate_fixed_point", kOnCandidate,
                              column<std::int32_t>(r.candidates, [](Candidate& c) { return c.gait; }),
                              "fixed point Newton reached from the configuration (-1: none)");
  file.close();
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
  if (const std::string problem = check_time_step(r.map_dt, "map dt"); !problem.empty()) {
    throw Error(path + ": " + problem);
  }
  r.newton.difference_step = positive_attribute(file, "difference_step");
  r.newton.tolerance = positive_attribute(file, "newton_tolerance");
  r.wall_seconds = file.double_attribute("wall_seconds");

  if (file.index_dimension("eig", 0) != 2) throw Error(path + ": eig is not the two eigenvalues");
  const hsize_t n = file.index_dimension("fixed_point", 0);
  r.gaits.resize(n);
  for (const GaitField& field : kGaitFields) {
    const std::vector<double> v = file.read<double>(field.name, {n});
    for (hsize_t i = 0; i < n; ++i) field.of(r.gaits[i]) = v[i];
  }
  const std::vector<std::int8_t> stable = file.read_flags("stable", {n}, kStableFlags);
  const std::vector<std::int32_t> iterations = file.read<std::int32_t>("newton_iterations", {n});
  const std::vector<double> re = file.read<double>("eig_re", {n, 2});
  const std::vector<double> im = file.read<double>("eig_im", {n, 2});
  for (hsize_t i = 0; i < n; ++i) {
    FixedPoint& g = r.gaits[i];
    g.converged = true; // the file holds converged gaits only
    g.status = Status::ok;
    g.stable = stable[i] != 0;
    g.iterations = iterations[i];
    g.eig.ok = true;
    g.eig.values = {std::complex<double>(re[2 * i], im[2 * i]),
                    std::complex<double>(re[2 * i + 1], im[2 * i + 1])};
  }

  const hsize_t m = file.index_dimension("candidate", 0);
  r.candidates.assign(m, Candidate{0.0, 0.0, 0.0, {-1, -1, -1}, -1});
  for (const CandidateField& field : kCandidateFields) {
    const std::vector<double> v = file.read<double>(field.name, {m});
    for (hsize_t i = 0; i < m; ++i) field.of(r.candidates[i]) = v[i];
  }
  const std::vector<std::int32_t> gait = file.read<std::int32_t>("candidate_fixed_point", {m});
  for (hsize_t i = 0; i < m; ++i) {
    if (gait[i] < -1 || gait[i] >= static_cast<std::int64_t>(n)) {
      throw Error(path + ": candidate_fixed_point holds " + std::to_string(gait[i]) + ", not a fixed point");
    }
    r.candidates[i].gait = gait[i];
  }
  return f;
}

std::string fixed_points_table(const FixedPointsReport& r) {
  std::string out = format(
      "%4s %7s %8s %13s %10s  %-20s %-20s %8s %-8s %-20s %-20s %7s %7s %7s %3s %8s  %s\n", "#", "E [J]",
      "alpha", "y* [m]", "vy* [m/s]", "lambda_1", "lambda_2", "|lambda|", "stable", "lambda_1^2 (2 str.)",
      "lambda_2^2", "step[m]", "T [s]", "v [m/s]", "it", "residual", r.mode == "scan" ? "from y0_index" : "");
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
        "%s\n",
        i, g.energy, g.alpha, g.z.y, g.z.vy, complex_text(g.eig.values[0]).c_str(),
        complex_text(g.eig.values[1]).c_str(), g.eig.max_modulus, g.stable ? "stable" : "unstable",
        complex_text(g.eig.values[0] * g.eig.values[0]).c_str(),
        complex_text(g.eig.values[1] * g.eig.values[1]).c_str(), g.step_length, g.step_time, g.speed,
        g.iterations, g.residual, from.c_str());
  }
  return out;
}

std::string fixed_points_json(const FixedPointsReport& r) {
  std::string out = "{\"fixed_points\": [";
  for (std::size_t i = 0; i < r.gaits.size(); ++i) {
    const FixedPoint& g = r.gaits[i];
    out += i ? ",\n  " : "\n  ";
    out += format("{\"energy\": %.17g, \"alpha\": %.17g, \"y\": %.17g, \"vy\": %.17g, \"vx\": %.17g, ",
                  g.energy, g.alpha, g.z.y, g.z.vy, g.vx);
    out += format("\"eigenvalues\": [{\"re\": %.17g, \"im\": %.17g}, {\"re\": %.17g, \"im\": %.17g}], ",
                  g.eig.values[0].real(), g.eig.values[0].imag(), g.eig.values[1].real(),
                  g.eig.values[1].imag());
    out += format(
        "\"max_modulus\": %.17g, \"stable\": %s, \"step_length\": %.17g, \"step_time\": %.17g, "
        "\"speed\": %.17g, \"newton_iterations\": %d, \"residual\": %.3g}",
        g.eig.max_modulus, g.stable ? "true" : "false", g.step_length, g.step_time, g.speed, g.iterations,
        g.residual);
  }
  out += r.gaits.empty() ? "]}\n" : "\n]}\n";
  return out;
}

} // namespace slipwalk
