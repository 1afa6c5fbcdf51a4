#include <slipwalk/io/fixed_points_file.hpp>

#include <complex>
#include <cstdio>
#include <numeric>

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

template <class T, class F>
std::vector<T> each(const std::vector<FixedPoint>& gaits, F f) {
  std::vector<T> v;
  for (const FixedPoint& g : gaits) v.push_back(static_cast<T>(f(g)));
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

  const auto index = [](std::size_t n) {
    std::vector<std::int32_t> v(n);
    std::iota(v.begin(), v.end(), 0);
    return v;
  };
  const std::vector<FixedPoint>& g = r.gaits;
  file.dimension<std::int32_t>("fixed_point", index(g.size()), "", "fixed point number");
  file.dimension<std::int32_t>("eig", index(2), "", "eigenvalue number, largest modulus first");
  file.dimension<std::int32_t>("candidate", index(r.candidates.size()), "",
                               "grid configuration meeting the seed's criterion");
  const std::vector<std::string> fp{"fixed_point"};
  file.variable<double>("energy", fp, each<double>(g, [](auto& x) { return x.energy; }), "total energy", "J");
  file.variable<double>("alpha", fp, each<double>(g, [](auto& x) { return x.alpha; }), "touchdown angle",
                        "rad");
  file.variable<double>("y", fp, each<double>(g, [](auto& x) { return x.z.y; }), "height at the VLO", "m");
  file.variable<double>("vy", fp, each<double>(g, [](auto& x) { return x.z.vy; }),
                        "vertical velocity at the VLO", "m s-1");
  file.variable<double>("vx", fp, each<double>(g, [](auto& x) { return x.vx; }),
                        "horizontal velocity at the VLO", "m s-1");
  h5::Id stable =
      file.variable<std::int8_t>("stable", fp, each<std::int8_t>(g, [](auto& x) { return x.stable; }),
                                 "both eigenvalues inside the unit circle");
  const std::int8_t flags[] = {0, 1};
  h5::write_attribute(stable.get(), "flag_values", std::span<const std::int8_t>(flags));
  h5::write_attribute(stable.get(), "flag_meanings", std::string("unstable stable"));
  h5::Id near = file.variable<std::int8_t>(
      "near_bifurcation", fp, each<std::int8_t>(g, [](auto& x) { return near_bifurcation(x); }),
      "an eigenvalue within 1e-3 of +1 or -1, or of modulus within 1e-3 of 1 (a complex pair)");
  h5::write_attribute(near.get(), "flag_values", std::span<const std::int8_t>(flags));
  h5::write_attribute(near.get(), "flag_meanings", std::string("far near"));
  file.variable<double>("max_modulus", fp, each<double>(g, [](auto& x) { return x.eig.max_modulus; }),
                        "largest eigenvalue modulus of the one-stride map", "1");
  file.variable<double>("step_length", fp, each<double>(g, [](auto& x) { return x.step_length; }),
                        "step length", "m");
  file.variable<double>("step_time", fp, each<double>(g, [](auto& x) { return x.step_time; }),
                        "time from VLO to VLO", "s");
  file.variable<double>("speed", fp, each<double>(g, [](auto& x) { return x.speed; }),
                        "mean forward speed, step length over step time", "m s-1");
  file.variable<std::int32_t>("newton_iterations", fp,
                              each<std::int32_t>(g, [](auto& x) { return x.iterations; }),
                              "Newton iterations");
  file.variable<double>("residual", fp, each<double>(g, [](auto& x) { return x.residual; }),
                        "max |P(z*) - z*| over (y [m], vy [m/s])");
  std::vector<double> re;
  std::vector<double> im;
  for (const FixedPoint& x : g) {
    for (const auto& v : x.eig.values) {
      re.push_back(v.real());
      im.push_back(v.imag());
    }
  }
  file.variable<double>("eig_re", {"fixed_point", "eig"}, re, "eigenvalue of dP/dz, real part", "1");
  file.variable<double>("eig_im", {"fixed_point", "eig"}, im, "eigenvalue of dP/dz, imaginary part", "1");

  const std::vector<std::string> cd{"candidate"};
  std::vector<double> ce, ca, cy;
  std::vector<std::int32_t> cg;
  for (const Candidate& c : r.candidates) {
    ce.push_back(c.energy);
    ca.push_back(c.alpha);
    cy.push_back(c.y0);
    cg.push_back(c.gait);
  }
  file.variable<double>("candidate_energy", cd, ce, "energy of the configuration", "J");
  file.variable<double>("candidate_alpha", cd, ca, "touchdown angle of the configuration", "rad");
  file.variable<double>("candidate_y0", cd, cy, "initial height of the configuration", "m");
  file.variable<std::int32_t>("candidate_fixed_point", cd, cg,
                              "fixed point Newton reached from the configuration (-1: none)");
  file.close();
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
        "\"speed\": %.17g, \"newton_iterations\": %d, \"residual\": %.3g, \"near_bifurcation\": %s}",
        g.eig.max_modulus, g.stable ? "true" : "false", g.step_length, g.step_time, g.speed, g.iterations,
        g.residual, near_bifurcation(g) ? "true" : "false");
  }
  out += r.gaits.empty() ? "]}\n" : "\n]}\n";
  return out;
}

} // namespace slipwalk
