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
#include <array>
#include <functional>
#include <optional>
#include <string>

#include <slipwalk/atlas.hpp>

#include <slipwalk/io/atlas_config.hpp>
#include <slipwalk/io/dataset.hpp>
#include <slipwalk/io/provenance.hpp>

namespace slipwalk {

inline constexpr std::int64_t kAtlasSchemaVersion = 1;

/// The atlas file's groups, in the order they are written.
inline constexpr std::array<const char*, 3> kAtlasGroups{"branches", "bifurcations", "curves"};

/// Everything gait_atlas reports.
struct AtlasReport {
  AtlasSpec spec;
  Atlas atlas;
  std::size_t seeds = 0; ///< starting gaits
  double wall_seconds = 0.0;
};

/// The progress callback of each stage of an atlas ("families", "curves"), by its label.
using AtlasStages = std::function<AtlasProgress(const char* label)>;

/// What gait_atlas computes for `spec` (validated): the starting gaits (region mode: the
/// region's seeds; families mode: Newton from `start` where given, else every fixed point at
/// the map point), the families from them and, in region mode, the curves bounding their
/// stable gaits. Stops early where a stage's progress returns false. Throws Error naming the
/// problem where there is no family to follow.
AtlasReport make_atlas_report(const AtlasSpec& spec, const std::optional<VloState>& start = {},
                              const AtlasStages& stages = {});

/// The variables every point of a family, a bifurcation and a curve has (after the map point's
/// parameters, a variable each, named and with units as parameters.hpp names them): the VLO
/// state, the eigenvalues and their stability.
inline constexpr std::array<Field<GaitSample>, 7> kGaitFields{{
    {"y", "m", "height at the VLO", FieldType::float64, [](const GaitSample& g, int) { return g.z.y; },
     [](GaitSample& g, int, double v) { g.z.y = v; }},
    {"vy", "m s-1", "vertical velocity at the VLO", FieldType::float64,
     [](const GaitSample& g, int) { return g.z.vy; }, [](GaitSample& g, int, double v) { g.z.vy = v; }},
    {"eig_re", "1", "eigenvalue of d(P^period)/dz, real part", FieldType::float64,
     [](const GaitSample& g, int i) { return g.eigenvalues[i].real(); },
     [](GaitSample& g, int i, double v) { g.eigenvalues[i].real(v); }, "eig", nullptr, "/eigenvalues/#/re"},
    {"eig_im", "1", "eigenvalue of d(P^period)/dz, imaginary part", FieldType::float64,
     [](const GaitSample& g, int i) { return g.eigenvalues[i].imag(); },
     [](GaitSample& g, int i, double v) { g.eigenvalues[i].imag(v); }, "eig", nullptr, "/eigenvalues/#/im"},
    {"max_modulus", "1", "largest eigenvalue modulus", FieldType::float64,
     [](const GaitSample& g, int) { return g.max_modulus; },
     [](GaitSample& g, int, double v) { g.max_modulus = v; }, nullptr, nullptr, ""},
    {"stable", "", "both eigenvalues inside the unit circle", FieldType::int8,
     [](const GaitSample& g, int) { return double(g.stable); },
     [](GaitSample& g, int, double v) { g.stable = v != 0.0; }, nullptr,
     [] { return yes_no("unstable", "stable"); }},
    {"arclength", "1", "arclength along the family or curve, in the continuation's scaled unknowns",
     FieldType::float64, [](const GaitSample& g, int) { return g.arclength; },
     [](GaitSample& g, int, double v) { g.arclength = v; }, nullptr, nullptr, ""},
}};

/// What a point of a family has besides kGaitFields (near_bifurcation is also in the JSON of
/// the bifurcations' and curves' points).
inline constexpr std::array<Field<GaitSample>, 3> kFamilyPointFields{{
    {"near_bifurcation", "",
     "an eigenvalue within 1e-3 of +1 or -1, or of modulus within 1e-3 of 1 (complex)", FieldType::int8,
     [](const GaitSample& g, int) { return double(g.near_bifurcation); },
     [](GaitSample& g, int, double v) { g.near_bifurcation = v != 0.0; }, nullptr,
     [] { return yes_no("no", "yes"); }},
    {"step_length", "m", "step length of the first stride", FieldType::float64,
     [](const GaitSample& g, int) { return g.step_length; },
     [](GaitSample& g, int, double v) { g.step_length = v; }, nullptr, nullptr, ""},
    {"step_time", "s", "time from VLO to VLO of the first stride", FieldType::float64,
     [](const GaitSample& g, int) { return g.step_time; },
     [](GaitSample& g, int, double v) { g.step_time = v; }, nullptr, nullptr, ""},
}};

/// The variables on `branch`: one family each.
inline constexpr std::array<Field<Branch>, 3> kBranchFields{{
    {"branch_kind", "", "which fixed points the family is made of", FieldType::int8,
     [](const Branch& b, int) { return double(b.kind); },
     [](Branch& b, int, double v) { b.kind = FamilyKind(int(v)); }, nullptr,
     [] { return flag_set(kFamilyKindNames); }, "/kind"},
    {"branch_parameter", "", "the parameter along the family", FieldType::int8,
     [](const Branch& b, int) { return double(b.parameter); },
     [](Branch& b, int, double v) { b.parameter = Parameter(int(v)); }, nullptr,
     [] { return flag_set(kParameters, parameter_name); }, "/parameter"},
    {"branch_parent", "", "the family it was born from at a branch point or flip (-1: a starting gait's)",
     FieldType::int32, [](const Branch& b, int) { return double(b.parent); },
     [](Branch& b, int, double v) { b.parent = int(v); }, nullptr, nullptr, "/parent"},
}};

/// The flags of `end_status`: a finished run's statuses, and running for "no stride failed".
inline FlagSet end_status_flags() { return flag_set(kStatusNames); }

/// The variables on `bifurcation` before the point's own (kGaitFields) ...
inline constexpr std::array<Field<Bifurcation>, 5> kBifurcationFields{{
    {"kind", "", "what happens there", FieldType::int8,
     [](const Bifurcation& b, int) { return double(b.kind); },
     [](Bifurcation& b, int, double v) { b.kind = BifurcationKind(int(v)); }, nullptr,
     [] { return flag_set(kBifurcationKindNames); }},
    {"end_reason", "", "why the family ends there (kind end)", FieldType::int8,
     [](const Bifurcation& b, int) { return double(b.end); },
     [](Bifurcation& b, int, double v) { b.end = EndReason(int(v)); }, nullptr,
     [] { return flag_set(kEndReasonNames); }},
    {"end_status", "", "the status of the stride that fails there (end_reason stride_fails)", FieldType::int8,
     [](const Bifurcation& b, int) { return double(b.status); },
     [](Bifurcation& b, int, double v) { b.status = Status(int(v)); }, nullptr, end_status_flags, ""},
    {"family", "", "the kind of family it lies on", FieldType::int8,
     [](const Bifurcation& b, int) { return double(b.family); },
     [](Bifurcation& b, int, double v) { b.family = FamilyKind(int(v)); }, nullptr,
     [] { return flag_set(kFamilyKindNames); }},
    {"branch", "", "the family it lies on", FieldType::int32,
     [](const Bifurcation& b, int) { return double(b.branch); },
     [](Bifurcation& b, int, double v) { b.branch = int(v); }},
}};

/// ... and after them.
inline constexpr std::array<Field<Bifurcation>, 1> kBifurcationTestFields{{
    {"test_value", "1",
     "its determinant there: det(J - I) (fold, branch point), det(J + I) (flip), det(J) - 1 (Neimark-Sacker)",
     FieldType::float64, [](const Bifurcation& b, int) { return b.test_value; },
     [](Bifurcation& b, int, double v) { b.test_value = v; }, nullptr, nullptr, nullptr, 3},
}};

/// What a point of a curve has besides kGaitFields.
inline constexpr std::array<Field<CurveSample>, 2> kCurvePointFields{{
    {"test_value", "1", "the test function of the curve's defining system", FieldType::float64,
     [](const CurveSample& c, int) { return c.test; }, [](CurveSample& c, int, double v) { c.test = v; },
     nullptr, nullptr, ""},
    {"residual", "", "max |F| of the defining system (P(z) - z, both components, and the test function)",
     FieldType::float64, [](const CurveSample& c, int) { return c.residual; },
     [](CurveSample& c, int, double v) { c.residual = v; }, nullptr, nullptr, nullptr, 3},
}};

/// The variables on `curve`: one bifurcation curve each.
inline constexpr std::array<Field<BoundaryCurve>, 7> kCurveFields{{
    {"curve_kind", "", "the bifurcation the curve continues", FieldType::int8,
     [](const BoundaryCurve& c, int) { return double(c.kind); },
     [](BoundaryCurve& c, int, double v) { c.kind = BifurcationKind(int(v)); }, nullptr,
     [] { return flag_set(kBifurcationKindNames); }, "/kind"},
    {"curve_family", "", "the kind of family whose bifurcation it is", FieldType::int8,
     [](const BoundaryCurve& c, int) { return double(c.family); },
     [](BoundaryCurve& c, int, double v) { c.family = FamilyKind(int(v)); }, nullptr,
     [] { return flag_set(kFamilyKindNames); }, "/family"},
    {"curve_end", "", "for an end's curve (curve_kind end), which end; none for the others", FieldType::int8,
     [](const BoundaryCurve& c, int) { return double(c.end); },
     [](BoundaryCurve& c, int, double v) { c.end = EndReason(int(v)); }, nullptr,
     [] { return flag_set(kEndReasonNames); }, "/end_reason"},
    {"curve_origin", "", "the bifurcation (in the bifurcations group) it was started from, or -1",
     FieldType::int32, [](const BoundaryCurve& c, int) { return double(c.origin); },
     [](BoundaryCurve& c, int, double v) { c.origin = int(v); }, nullptr, nullptr, "/origin"},
    {"curve_continues", "",
     "the curve at whose end it was started (it goes on with that curve's bound of stable gaits), or -1",
     FieldType::int32, [](const BoundaryCurve& c, int) { return double(c.continues); },
     [](BoundaryCurve& c, int, double v) { c.continues = int(v); }, nullptr, nullptr, "/continues"},
    {"curve_start_reason", "", "why the curve ends before its first point", FieldType::int8,
     [](const BoundaryCurve& c, int) { return double(c.ends[0]); },
     [](BoundaryCurve& c, int, double v) { c.ends[0] = EndReason(int(v)); }, nullptr,
     [] { return flag_set(kEndReasonNames); }, "/ends/0"},
    {"curve_end_reason", "", "why the curve ends after its last point", FieldType::int8,
     [](const BoundaryCurve& c, int) { return double(c.ends[1]); },
     [](BoundaryCurve& c, int, double v) { c.ends[1] = EndReason(int(v)); }, nullptr,
     [] { return flag_set(kEndReasonNames); }, "/ends/1"},
}};

/// The atlas file's whole content for `report`: the root attributes (the header with
/// `provenance`, the mode, the experiment's settings and its TOML text) and the three groups.
Dataset atlas_dataset(const AtlasReport& report, const Provenance& provenance);

/// Writes atlas_dataset(report, p) to `path` (a temporary name: see PendingOutput).
void write_atlas_file(const std::string& path, const AtlasReport& report, const Provenance& p);

/// Throws Error naming the problem unless `path` is an atlas file of the schema this build
/// writes: its three groups, each variable of their field tables there with its type and shape,
/// every enumeration within its flags and every index of a family or curve within the file's.
void check_atlas_file(const std::string& path);

/// The families, their bifurcations and the curves, in words and tables.
std::string atlas_summary(const AtlasReport& report);

/// {"branches": [...], "bifurcations": [...], "curves": [...]}
std::string atlas_json(const AtlasReport& report);

} // namespace slipwalk
