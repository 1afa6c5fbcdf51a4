#pragma once
/// \file
/// The parameters of the stride map besides its state z = (y, vy): what the map is
/// differentiated by and what continuation varies, by name.
///
/// A map is taken at a point (settings, energy): the energy E [J] of the run, the touchdown
/// angle alpha [rad] of its settings and the model parameters (stiffness k [N/m], mass m [kg],
/// leg length l0 [m], gravity g [m/s^2]). These functions read and set one of them by its
/// Parameter, so that code that varies "a parameter" is written once for all of them.
#include <array>
#include <bitset>
#include <cstdint>
#include <optional>
#include <string_view>

#include <slipwalk/walker.hpp>

namespace slipwalk {

enum class Parameter : std::int8_t { energy, alpha, stiffness, mass, leg_length, gravity };

inline constexpr int kParameterCount = 6;

/// Every parameter, in value order: the columns of dP/dp.
inline constexpr std::array<Parameter, kParameterCount> kParameters{
    Parameter::energy, Parameter::alpha,      Parameter::stiffness,
    Parameter::mass,   Parameter::leg_length, Parameter::gravity};

/// A set of parameters, indexed by their value.
using ParameterSet = std::bitset<kParameterCount>;

constexpr int index_of(Parameter p) { return static_cast<int>(p); }

/// The name used on command lines, in files and in JSON.
constexpr std::string_view parameter_name(Parameter p) {
  switch (p) {
  case Parameter::energy: return "energy";
  case Parameter::alpha: return "alpha";
  case Parameter::stiffness: return "stiffness";
  case Parameter::mass: return "mass";
  case Parameter::leg_length: return "leg_length";
  case Parameter::gravity: return "gravity";
  }
  return "unknown";
}

/// Units in the files' (UDUNITS) spelling.
constexpr std::string_view parameter_units(Parameter p) {
  switch (p) {
  case Parameter::energy: return "J";
  case Parameter::alpha: return "rad";
  case Parameter::stiffness: return "N m-1";
  case Parameter::mass: return "kg";
  case Parameter::leg_length: return "m";
  case Parameter::gravity: return "m s-2";
  }
  return "";
}

/// The parameter called `name`, if there is one.
constexpr std::optional<Parameter> parse_parameter(std::string_view name) {
  for (Parameter p : kParameters) {
    if (parameter_name(p) == name) return p;
  }
  return std::nullopt;
}

/// The value of `p` at the map point (settings, energy).
inline double parameter_value(const WalkSettings& settings, double energy, Parameter p) {
  switch (p) {
  case Parameter::energy: return energy;
  case Parameter::alpha: return settings.touchdown_angle;
  case Parameter::stiffness: return settings.model.stiffness;
  case Parameter::mass: return settings.model.mass;
  case Parameter::leg_length: return settings.model.leg_length;
  case Parameter::gravity: return settings.model.gravity;
  }
  return 0.0;
}

/// Sets `p` of the map point (settings, energy) to `value`.
inline void set_parameter(WalkSettings& settings, double& energy, Parameter p, double value) {
  switch (p) {
  case Parameter::energy: energy = value; return;
  case Parameter::alpha: settings.touchdown_angle = value; return;
  case Parameter::stiffness: settings.model.stiffness = value; return;
  case Parameter::mass: settings.model.mass = value; return;
  case Parameter::leg_length: settings.model.leg_length = value; return;
  case Parameter::gravity: settings.model.gravity = value; return;
  }
}

} // namespace slipwalk
