#!/usr/bin/python3
"""What the Python module costs over C++: one stride through slipwalk.stride_map against the
same compiled function (python/functions.cpp) called from C++, and the seed scan through
slipwalk.scan against the scan_grid executable (and against the core's run_scan alone). Not a test: it measures. Each figure is the median of
the repeats, the Python and C++ runs interleaved, and the ratios are within this one run.

    PYTHONPATH=build/python /usr/bin/python3 python/benchmark.py build/apps/scan_grid [--repeats N]
"""
import argparse
import os
import statistics
import subprocess
import tempfile
import time

import slipwalk
import _slipwalk_timing as cpp

# The seed's "stable" example at find_fixed_points' map step: one stride is some 5600 RK4 steps.
E, ALPHA, Y, VY, DT = 839.0, 1.068, 0.995, 0.0, 1e-4


def seconds(f):
    start = time.perf_counter()
    f()
    return time.perf_counter() - start


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scan_grid", help="the scan_grid executable of the same build")
    parser.add_argument("--repeats", type=int, default=7)
    parser.add_argument("--calls", type=int, default=200, help="strides per timing")
    args = parser.parse_args()
    threads = os.cpu_count()
    print(f"benchmark.py: slipwalk {slipwalk.__version__}, {threads} threads, "
          f"load average at start {' '.join(f'{x:.2f}' for x in os.getloadavg())}")

    python_stride, cpp_stride = [], []
    for _ in range(args.repeats):
        python_stride.append(seconds(lambda: [slipwalk.stride_map(E, ALPHA, Y, VY, dt=DT)
                                              for _ in range(args.calls)]) / args.calls)
        cpp_stride.append(cpp.stride_seconds(args.calls, E, ALPHA, Y, VY, DT)[0] / args.calls)
    p, c = statistics.median(python_stride), statistics.median(cpp_stride)
    print(f"\none stride (E = {E} J, alpha = {ALPHA}, y = {Y} m, dt = {DT} s), median of {args.repeats} x "
          f"{args.calls} calls:")
    print(f"  slipwalk.stride_map   {p * 1e6:9.1f} us")
    print(f"  the same from C++     {c * 1e6:9.1f} us")
    print(f"  Python / C++: {p / c:.3f}")

    python_scan, app_scan, bare_scan = [], [], []
    with tempfile.TemporaryDirectory() as directory:
        output = os.path.join(directory, "scan.h5")
        for _ in range(args.repeats):
            python_scan.append(seconds(lambda: slipwalk.scan(threads=threads)))
            app_scan.append(seconds(lambda: subprocess.run(
                [args.scan_grid, "-q", "--overwrite", "--threads", str(threads), "-o", output],
                check=True, stdout=subprocess.DEVNULL)))
            bare_scan.append(cpp.seed_scan_seconds(threads))
    p, a, b = (statistics.median(x) for x in (python_scan, app_scan, bare_scan))
    print(f"\nseed scan (30000 configurations, survival test), {threads} threads, median of {args.repeats}:")
    print(f"  slipwalk.scan() to an xarray.Dataset   {p:7.3f} s")
    print(f"  scan_grid to scan.h5 (the process)     {a:7.3f} s")
    print(f"  run_scan alone, from C++               {b:7.3f} s")
    print(f"  Python / scan_grid: {p / a:.3f}; Python / run_scan: {p / b:.3f}")
    print(f"\nload average at end {' '.join(f'{x:.2f}' for x in os.getloadavg())}")


if __name__ == "__main__":
    main()
