#pragma once
/// \file
/// What the Python module's functions do, in C++ (module.cpp binds them). No logic of their
/// own: each checks its arguments with the core's validate functions (so a bad one throws
/// Error with the executables' message, which Python sees as a ValueError), calls what the
/// executable calls with the GIL released, and converts the result with the file layout the
/// executable writes (dataset.hpp), so that both give the same fields.
#include <pybind11/pybind11.h>

#include <Eigen/Core>
#include <array>
#include <map>

#include <locale.h>
#include <optional>
#include <string>
#include <tuple>
#include <utility>
#include <variant>
#include <vector>

#include <slipwalk/grid.hpp>
#include <slipwalk/model.hpp>
#include <slipwalk/stride_map.hpp>

namespace slipwalk::python {

/// Throws Error(problem) unless it is empty: for the results of the validate functions.
void check(const std::string& problem);

/// The calling thread in the "C" locale while it lives, so that the module formats and parses
/// numbers as the executables do (0.5, never 0,5) whatever locale the interpreter has set:
/// Python's locale.setlocale sets the C library's, which printf and strtod follow.
class CLocale {
 public:
  CLocale();
  ~CLocale();
  CLocale(const CLocale&) = delete;
  CLocale& operator=(const CLocale&) = delete;

 private:
  locale_t c_;
  locale_t before_;
};

/// `F` called in the C locale (CLocale), with F's own signature: what module.cpp binds.
template <auto F>
struct InCLocale;
template <class R, class... A, R (*F)(A...)>
struct InCLocale<F> {
  static R call(A... a) {
    const CLocale c;
    return F(std::forward<A>(a)...);
  }
};

/// `walk` (apps/walk.cpp): the Dataset of walk.h5.
pybind11::object walk(double energy, double alpha, double y0, double vy0, int steps, double dt,
                      const std::string& rules, const ModelParameters& model, double max_stride_time,
                      bool trajectory, int every);

/// P(z) and, when asked for, its derivatives.
struct StrideResult {
  Stride stride;
  std::optional<Eigen::Matrix2d> jacobian;                           ///< dP/dz
  std::vector<std::pair<std::string, Eigen::Vector2d>> by_parameter; ///< dP/dp by name
};

/// One stride, with dP/dz if `jacobian` and dP/dp for the named `parameters`, by
/// `jacobian_method` (find_fixed_points' --jacobian and --difference-step; unset: its defaults).
StrideResult stride_map(double energy, double alpha, double y, double vy, double dt, const std::string& rules,
                        const ModelParameters& model, double max_stride_time, bool jacobian,
                        const std::vector<std::string>& parameters,
                        const std::optional<std::string>& jacobian_method,
                        std::optional<double> difference_step);

/// `find_fixed_points --energy E --alpha A`: the Dataset of fixed_points.h5, or with `records`
/// a list of dicts of its fields.
pybind11::object fixed_points(double energy, double alpha, double dt, const std::string& rules,
                              const ModelParameters& model, double tolerance,
                              const std::optional<std::string>& jacobian_method,
                              std::optional<double> difference_step,
                              const std::vector<std::pair<double, double>>& guesses,
                              std::optional<int> threads, bool records);

/// One of scan()'s axes: (min, max, count), or a fixed value.
using ScanAxis = std::variant<std::tuple<double, double, int>, double>;

/// `scan_grid`: the Dataset of scan.h5; `axes` in kScanParameters' order, each unset one at its
/// default (the model's value, vy0 0). Ctrl-C raises KeyboardInterrupt.
pybind11::object scan(const std::array<std::optional<ScanAxis>, kScanAxes>& axes, int strides, double dt,
                      int survival_steps, double survival_dt, double max_stride_time,
                      const std::string& rules, const ModelParameters& model, bool locate_events,
                      std::optional<int> threads);

/// A scan file, checked as find_fixed_points checks it, read into a Dataset.
pybind11::object open_scan(const std::string& path);

/// `gait_atlas` (apps/gait_atlas.cpp) on the experiment `config` (TOML text; empty: its
/// defaults) with the given settings over it: the groups of atlas.h5 (to_xarray_groups).
pybind11::dict gait_atlas(const std::string& config, std::optional<double> energy,
                          std::optional<double> alpha, const std::optional<ModelParameters>& model,
                          const std::optional<std::string>& vary,
                          const std::optional<std::pair<std::string, std::string>>& region,
                          const std::map<std::string, std::pair<double, double>>& ranges,
                          const std::optional<std::pair<double, double>>& start, std::optional<int> threads);

/// An atlas file written by gait_atlas (or this module), checked (check_atlas_file) and read
/// whole: its groups as gait_atlas returns them.
pybind11::dict open_atlas(const std::string& path);

} // namespace slipwalk::python
