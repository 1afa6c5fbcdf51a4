#pragma once
/// \file
/// What gait_atlas computes, as an experiment file: TOML read strictly (an unknown key, a
/// wrong type or a malformed file is an error naming its line) and written back canonically,
/// so that atlas.h5's `configuration` attribute reruns it.
///
///   rules = "physical"           map_dt = 1e-4 [s]        jacobian = "differences"
///   mode = "families"            (families through the gaits at one map point, in `vary`)
///   mode = "region"              (the curves bounding stable walking over region = [p1, p2])
///   energy = 839.0 [J]           alpha = 1.15 [rad]        (the start, or the region's fixed ones)
///   vary = "alpha"               region = ["alpha", "energy"]
///   lines = 5                    seed_points = 8          difference_step = 1e-6
///   [model] mass, leg_length, stiffness, gravity
///   [range.<parameter>] min, max (defaults: alpha the seed's [pi/2 - pi/5, pi/2], energy
///                               [800, 840] J, stiffness [5000, 30000] N/m, the others
///                               half to twice their default)
#include <array>
#include <string>
#include <string_view>

#include <slipwalk/atlas.hpp>
#include <slipwalk/parameters.hpp>

#include <slipwalk/io/integrators.hpp>

namespace slipwalk {

/// A parameter's range [its units].
struct ParameterRange {
  double min = 0.0;
  double max = 0.0;
};

/// The default range of each parameter, by index_of.
std::array<ParameterRange, kParameterCount> default_ranges();

/// Everything gait_atlas is asked.
struct AtlasSpec {
  std::string mode = "families"; ///< "families" or "region"
  WalkSettings settings;         ///< model, rules, map dt (dt), and the start's touchdown angle
  double energy = 816.0;         ///< [J]
  Parameter vary = Parameter::alpha;
  std::array<Parameter, 2> region{Parameter::alpha, Parameter::energy};
  std::array<ParameterRange, kParameterCount> ranges = default_ranges();
  int lines = int(info(Parameter::lines).default_value);
  int seed_points = int(info(Parameter::seed_points).default_value);
  DerivativeOptions derivatives;
};

/// The spec's map point with the defaults gait_atlas starts from (map dt 1e-4 s, alpha 1.15).
AtlasSpec default_atlas_spec();

/// A problem with the spec in one line, or an empty string.
std::string validate(const AtlasSpec& spec);

/// Applies the settings in the TOML file `path` on top of `spec`; throws Error on any problem.
AtlasSpec read_atlas_config(const std::string& path, AtlasSpec spec = default_atlas_spec());

/// As read_atlas_config, from text; `source` names it in messages.
AtlasSpec parse_atlas_config(std::string_view text, const std::string& source,
                             AtlasSpec spec = default_atlas_spec());

/// The whole of `spec` as TOML that parse_atlas_config reads back exactly.
std::string to_toml(const AtlasSpec& spec);

/// The options of the continuation that `spec` asks for.
AtlasOptions atlas_options(const AtlasSpec& spec);

/// The region's box of `spec`.
ParameterBox region_box(const AtlasSpec& spec);

} // namespace slipwalk
