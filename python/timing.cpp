// _slipwalk_timing: the C++ side of python/benchmark.py (not installed, not part of the module).
// It calls the module's own compiled functions (functions.cpp) from C++, with no Python in
// between, so that what a Python call adds is the difference.
#include <pybind11/pybind11.h>

#include <chrono>

#include <slipwalk/scan.hpp>
#include <slipwalk/trajectory.hpp>

#include "functions.hpp"

namespace py = pybind11;
using namespace slipwalk;

namespace {

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

} // namespace

PYBIND11_MODULE(_slipwalk_timing, m) {
  m.def(
      "stride_seconds",
      [](int calls, double energy, double alpha, double y, double vy, double dt) {
        const WalkSpec defaults;
        double sink = 0.0; // the heights' sum, so that no call can be left out
        const auto start = std::chrono::steady_clock::now();
        for (int i = 0; i < calls; ++i) {
          sink += python::stride_map(energy, alpha, y, vy, dt, "physical", defaults.model,
                                     defaults.max_stride_time, false, {}, {}, {})
                      .stride.next.y;
        }
        return py::make_tuple(seconds_since(start), sink);
      },
      py::arg("calls"), py::arg("energy"), py::arg("alpha"), py::arg("y"), py::arg("vy"), py::arg("dt"),
      "Seconds for `calls` calls from C++ of the function slipwalk.stride_map calls (with its defaults), and "
      "the sum of the heights it gave.");
  m.def(
      "seed_scan_seconds",
      [](int threads) {
        const ScanSpec spec;
        ScanResults results(spec);
        const py::gil_scoped_release unlocked;
        const auto start = std::chrono::steady_clock::now();
        run_scan(spec, 0, spec.grid.size(), results, {threads, {}});
        return seconds_since(start);
      },
      py::arg("threads"), "Seconds of the core's run_scan over the seed's scan on `threads` threads.");
}
