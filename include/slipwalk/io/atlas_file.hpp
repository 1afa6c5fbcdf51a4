#pragma once
/// \file
/// Reporting a gait atlas: the `atlas.h5` file, the summary on stdout and the JSON.
///
/// atlas.h5 has three groups, each a dataset that xarray opens on its own
/// (`xr.open_dataset("atlas.h5", group="branches")`), with flat point dimensions and an index
/// of the family or curve each point belongs to:
///
///   branches       dimension `point` (every point of every family) with `branch` (its family),
///                  the map point's parameters (energy, alpha, stiffness, mass, leg_length,
///                  gravity), y, vy, eig_re and eig_im on (point, eig), max_modulus, stable,
///                  near_bifurcation, arclength, step_length, step_time; dimension `branch`
///                  with branch_kind, branch_parameter, branch_parent
///   bifurcations   dimension `bifurcation`: kind, end_reason, end_status, family, branch, the
///                  parameters, y, vy, eig_re, eig_im, max_modulus, stable, test_value, arclength
///   curves         dimension `curve_point` with `curve`, the parameters, y, vy, eig_re, eig_im,
///                  test_value, residual, arclength; dimension `curve` with curve_kind,
///                  curve_family, curve_origin (its bifurcation), curve_start_reason,
///                  curve_end_reason
///
/// Enumerations are int8 with CF flag_values and flag_meanings. Root attributes: the provenance,
/// `mode`, the experiment's settings and its TOML text (`configuration`).
#include <string>

#include <slipwalk/atlas.hpp>

#include <slipwalk/io/atlas_config.hpp>
#include <slipwalk/io/provenance.hpp>

namespace slipwalk {

inline constexpr std::int64_t kAtlasSchemaVersion = 1;

/// Everything gait_atlas reports.
struct AtlasReport {
  AtlasSpec spec;
  Atlas atlas;
  std::size_t seeds = 0; ///< starting gaits
  double wall_seconds = 0.0;
};

/// Writes the report to `path` (a temporary name: see PendingOutput).
void write_atlas_file(const std::string& path, const AtlasReport& report, const Provenance& p);

/// The families, their bifurcations and the curves, in words and tables.
std::string atlas_summary(const AtlasReport& report);

/// {"branches": [...], "bifurcations": [...], "curves": [...]}
std::string atlas_json(const AtlasReport& report);

} // namespace slipwalk
