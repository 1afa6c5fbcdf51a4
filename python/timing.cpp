// _slipwalk_timing: the C++ side of python/benchmark.py (not installed, not part of the module):
// the calls slipwalk.stride_map and slipwalk.scan make, timed in C++ with no Python in between.
#include <pybind11/pybind11.h>

#include <chrono>

#include <slipwalk/scan.hpp>
#include <slipwalk/stride_map.hpp>

namespace py = pybind11;
using namespace slipwalk;

PYBIND11_MODULE(_slipwalk_timing, m) {
  m.def(
      "stride_seconds",
      [](int calls, double energy, double alpha, double y, double vy, double dt) {
        WalkSettings settings;
        settings.touchdown_angle = alpha;
        settings.dt = dt;
        double sink = 0.0;
        double seconds = 0.0;
        {
          const py::gil_scoped_release unlocked;
          const auto start = std::chrono::steady_clock::now();
          for (int i = 0; i < calls; ++i) sink += stride(settings, energy, {y, vy}).next.y;
          seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        }
        return py::make_tuple(seconds, sink);
      },
      py::arg("calls"), py::arg("energy"), py::arg("alpha"), py::arg("y"), py::arg("vy"), py::arg("dt"),
      "Seconds for `calls` calls of the core's stride() (and the sum of their heights, so that none is "
      "optimised away).");
  m.def(
      "seed_scan_seconds",
      [](int threads) {
        const ScanSpec spec;
        ScanResults results(spec);
        const py::gil_scoped_release unlocked;
        const auto start = std::chrono::steady_clock::now();
        run_scan(spec, 0, spec.grid.size(), results, {threads, {}});
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      },
      py::arg("threads"), "Seconds of run_scan over the seed's scan on `threads` threads.");
}
