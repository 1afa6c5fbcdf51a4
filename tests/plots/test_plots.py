"""apps/slipwalk_plot.py as a user runs it, headless: each figure from a tiny scan made with
scan_grid, a short walk made with walk, and small fixed_points.h5 files written here (one with
no fixed points) or by find_fixed_points from the tiny scan, checked by its PNG header's pixel size; what the figures select, checked
against the apps' own counts; and bad input refused in one line with no file written.

Run by ctest (tests/CMakeLists.txt) with the paths of the apps and the script in the
environment: SLIPWALK_SCAN_GRID, SLIPWALK_FIND_FIXED_POINTS, SLIPWALK_WALK, SLIPWALK_PLOT.
"""
import importlib.util
import os
import re
import struct
import subprocess
import sys
import tempfile
import unittest
import warnings

import h5py
import numpy as np

SCAN_GRID = os.environ["SLIPWALK_SCAN_GRID"]
FIND_FIXED_POINTS = os.environ["SLIPWALK_FIND_FIXED_POINTS"]
WALK = os.environ["SLIPWALK_WALK"]
PLOT = os.environ["SLIPWALK_PLOT"]
GAIT_ATLAS = os.environ.get("SLIPWALK_GAIT_ATLAS", "")

TINY_SCAN = ["--energy-min", "810", "--energy-max", "840", "--energy-count", "6", "--alpha-min", "1.1",
             "--alpha-max", "1.3", "--alpha-count", "5", "--y0-count", "4", "--survival-steps", "4", "-q"]


def load_plot_module():
    spec = importlib.util.spec_from_file_location("slipwalk_plot", PLOT)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def png_size(path):
    """(width, height) in pixels from a PNG's IHDR chunk, which the format puts first."""
    with open(path, "rb") as f:
        head = f.read(24)
    if head[:8] != b"\x89PNG\r\n\x1a\n" or head[12:16] != b"IHDR":
        raise AssertionError(f"{path} is not a PNG file")
    return struct.unpack(">II", head[16:24])


def write_fixed_points(path, points, candidates):
    """A fixed_points.h5 in the layout find_fixed_points writes. `points`: dicts with energy,
    alpha, y, vy, stable, eig (two complex numbers); `candidates`: (E, alpha, y0, fixed point
    index or -1)."""
    n = len(points)
    with h5py.File(path, "w") as f:
        f.attrs["slipwalk_file"] = np.bytes_("fixed_points")
        f.attrs["slipwalk_schema"] = np.int64(3)
        f.attrs["rules"] = np.bytes_("physical")
        f.attrs["integrator"] = np.bytes_("rk4")
        for name, value in (("mass", 80.0), ("leg_length", 1.0), ("stiffness", 14000.0), ("gravity", 9.81)):
            f.attrs[name] = value
        for dim, length in (("fixed_point", n), ("eig", 2), ("candidate", len(candidates))):
            f.create_dataset(dim, data=np.arange(length, dtype=np.int32))
            f[dim].make_scale(dim)

        def variable(name, values, dims, dtype=np.float64, units=None):
            f.create_dataset(name, data=np.asarray(values, dtype=dtype).reshape([len(f[d]) for d in dims]))
            for axis, dim in enumerate(dims):
                f[name].dims[axis].attach_scale(f[dim])
            if units:
                f[name].attrs["units"] = np.bytes_(units)

        eig = np.array([p["eig"] for p in points], dtype=complex).reshape(n, 2)
        for name, units in (("energy", "J"), ("alpha", "rad"), ("y", "m"), ("vy", "m s-1")):
            variable(name, [p[name] for p in points], ["fixed_point"], units=units)
        variable("vx", [1.2] * n, ["fixed_point"], units="m s-1")
        variable("stable", [p["stable"] for p in points], ["fixed_point"], dtype=np.int8)
        for name, units in (("step_length", "m"), ("step_time", "s"), ("speed", "m s-1")):
            variable(name, [0.7] * n, ["fixed_point"], units=units)
        variable("newton_iterations", [4] * n, ["fixed_point"], dtype=np.int32)
        variable("residual", [1e-12] * n, ["fixed_point"])
        variable("max_modulus", np.abs(eig).max(axis=1) if n else [], ["fixed_point"])
        variable("eig_re", eig.real, ["fixed_point", "eig"])
        variable("eig_im", eig.imag, ["fixed_point", "eig"])
        for column, name in enumerate(("candidate_energy", "candidate_alpha", "candidate_y0")):
            variable(name, [c[column] for c in candidates], ["candidate"])
        variable("candidate_fixed_point", [c[3] for c in candidates], ["candidate"], dtype=np.int32)


SOME_FIXED_POINTS = [
    dict(energy=820.0, alpha=1.18, y=0.97, vy=0.0, stable=1, eig=[0.6 + 0.5j, 0.6 - 0.5j]),
    dict(energy=830.0, alpha=1.22, y=0.98, vy=0.0, stable=0, eig=[1.7, 0.3]),
    dict(energy=835.0, alpha=1.15, y=0.99, vy=0.05, stable=0, eig=[-1.1, 0.8]),
]
SOME_CANDIDATES = [(820.0, 1.18, 0.97, 0), (830.0, 1.22, 0.98, 1), (835.0, 1.15, 0.99, 2), (815.0, 1.2, 0.96, -1)]


class PlotCase(unittest.TestCase):
    """Shares one tiny scan, one short walk and the fixed_points files of a test class."""

    @classmethod
    def setUpClass(cls):
        cls.folder = tempfile.TemporaryDirectory(prefix="slipwalk-plot-test-")
        cls.dir = cls.folder.name
        cls.scan = os.path.join(cls.dir, "scan.h5")
        made = subprocess.run([SCAN_GRID, *TINY_SCAN, "-o", cls.scan], capture_output=True, text=True, check=True)
        cls.scan_summary = made.stdout
        cls.walk = os.path.join(cls.dir, "walk.h5")
        subprocess.run([WALK, "--energy", "839", "--alpha", "1.068", "--y0", "0.995", "--steps", "5", "-o", cls.walk],
                       capture_output=True, check=True)
        cls.fixed_points = os.path.join(cls.dir, "fixed_points.h5")
        write_fixed_points(cls.fixed_points, SOME_FIXED_POINTS, SOME_CANDIDATES)
        cls.no_fixed_points = os.path.join(cls.dir, "no_fixed_points.h5")
        write_fixed_points(cls.no_fixed_points, [], [(815.0, 1.2, 0.96, -1)])

    @classmethod
    def tearDownClass(cls):
        cls.folder.cleanup()

    def plot(self, *args):
        env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY", "MPLBACKEND")}
        return subprocess.run([sys.executable, PLOT, *args], capture_output=True, text=True, env=env)

    def assert_figure(self, command, name, inches, *args, dpi=40):
        """Runs `command` and checks its PNG: there, non-empty, inches * dpi pixels."""
        out = os.path.join(self.dir, name)
        done = self.plot(command, *args, "--dpi", str(dpi), "-o", out)
        self.assertEqual(done.returncode, 0, done.stderr)
        self.assertEqual(done.stdout.splitlines()[0], f"wrote {out}")
        self.assertGreater(os.path.getsize(out), 1000)
        self.assertEqual(png_size(out), (round(inches[0] * dpi), round(inches[1] * dpi)))
        return out

    def assert_refused(self, says, *args):
        out = os.path.join(self.dir, "refused.png")
        done = self.plot(*args, "-o", out)
        self.assertNotEqual(done.returncode, 0)
        self.assertEqual(done.stderr.count("\n"), 1, done.stderr)
        self.assertTrue(done.stderr.startswith("slipwalk_plot: error: "), done.stderr)
        self.assertIn(says, done.stderr)
        self.assertFalse(os.path.exists(out))
        self.assertEqual([f for f in os.listdir(self.dir) if "partial" in f], [])


class ScanPlots(PlotCase):
    def test_scan_figure(self):
        self.assert_figure("scan", "scan.png", (12, 9), self.scan)

    def test_scan_figure_with_fixed_points_and_pdf(self):
        out = self.assert_figure("scan", "scan_fp.png", (12, 9), self.scan, "--fixed-points", self.fixed_points,
                                 "--pdf", dpi=30)
        with open(out[:-4] + ".pdf", "rb") as f:
            self.assertEqual(f.read(5), b"%PDF-")

    def test_scan_figure_with_no_fixed_points(self):
        self.assert_figure("scan", "scan_nofp.png", (12, 9), self.scan, "--fixed-points", self.no_fixed_points)

    def test_survivors_are_the_scan_grid_count_inside_the_box(self):
        plot = load_plot_module()
        scan = plot.Scan(self.scan)
        energy, alpha, y0, what = plot.survivors(scan)
        # scan_grid's summary: "configurations by touchdowns survived: ... 4:N"
        survived = int(re.search(r" 4:(\d+)", self.scan_summary).group(1))
        self.assertGreater(survived, 0)
        self.assertEqual(len(energy), survived)
        self.assertEqual(what, "survive 4 touchdowns")
        self.assertTrue(np.all((810 <= energy) & (energy < 840)))
        self.assertTrue(np.all((1.1 <= alpha) & (alpha < 1.3)))
        # Every y0 lies between the touchdown height and the leg length.
        self.assertTrue(np.all((np.sin(alpha) - 1e-12 <= y0) & (y0 <= 1.0)))


class StatusPlots(PlotCase):
    def test_status_map(self):
        self.assert_figure("status", "status.png", (8, 6), self.scan, "--y0-index", "3")

    def test_status_row_outside_the_grid(self):
        self.assert_refused("--y0-index 4 is outside the grid's y0 rows 0..3", "status", self.scan,
                            "--y0-index", "4")


class WalkPlots(PlotCase):
    def test_walk_figure(self):
        self.assert_figure("walk", "walk.png", (12, 11), self.walk)
        self.assert_figure("walk", "walk_long_detail.png", (12, 11), self.walk, "--detail-steps", "50", dpi=20)

    def test_walk_file_reads_in_xarray_with_named_dimensions(self):
        with warnings.catch_warnings():
            # Debian 12's netCDF4 module was built against another numpy and says so on import.
            warnings.filterwarnings("ignore", "numpy.ndarray size changed")
            import xarray
        with xarray.open_dataset(self.walk) as ds:
            self.assertEqual(set(ds.grf_vertical.dims), {"sample", "leg"})
            self.assertEqual(ds.event_kind.dims, ("event",))
            self.assertEqual(ds.y.attrs["units"], "m")
            self.assertEqual(list(ds.leg.values), [1, 2])
            kinds = dict(zip(ds.event_kind.attrs["flag_values"], ds.event_kind.attrs["flag_meanings"].split()))
            self.assertEqual([kinds[k] for k in ds.event_kind.values[:4]], ["start", "touchdown", "takeoff", "vlo"])


class FixedPointPlots(PlotCase):
    def test_fixed_points_figure(self):
        self.assert_figure("fixed-points", "fixed_points.png", (12, 5.5), self.fixed_points)

    def test_no_fixed_points(self):
        self.assert_figure("fixed-points", "no_fixed_points.png", (12, 5.5), self.no_fixed_points)

    def test_the_fixed_points_find_fixed_points_writes(self):
        path = os.path.join(self.dir, "found.h5")
        found = subprocess.run([FIND_FIXED_POINTS, self.scan, "-o", path], capture_output=True, text=True,
                               check=True)
        # Its summary: "N fixed points: S stable, U unstable (...)"
        count, stable = map(int, re.search(r"(\d+) fixed points: (\d+) stable", found.stdout).groups())
        fp = load_plot_module().FixedPoints(path)
        self.assertEqual(len(fp), count)
        self.assertEqual(int(fp.stable.sum()), stable)
        self.assertTrue(np.all(fp.stable == (fp.max_modulus < 1.0)))
        self.assert_figure("fixed-points", "found.png", (12, 5.5), path)
        self.assert_figure("scan", "scan_found.png", (12, 9), self.scan, "--fixed-points", path)


class AtlasPlots(PlotCase):
    """The atlas figures of files gait_atlas writes: the families at 839 J, and a small region."""

    @classmethod
    def setUpClass(cls):
        super().setUpClass()
        cls.families = os.path.join(cls.dir, "families.h5")
        subprocess.run([GAIT_ATLAS, "--energy", "839", "--alpha", "1.15", "--vary", "alpha", "-q", "-o", cls.families],
                       capture_output=True, check=True)
        cls.region = os.path.join(cls.dir, "region.h5")
        subprocess.run([GAIT_ATLAS, "--region", "alpha,energy", "--range", "alpha=1.10,1.125", "--range",
                        "energy=836,840", "--lines", "2", "--seed-points", "1", "-q", "-o", cls.region],
                       capture_output=True, check=True)

    def test_families_figure(self):
        self.assert_figure("atlas-families", "families.png", (12, 5.5), self.families)

    def test_region_figure(self):
        self.assert_figure("atlas-region", "region.png", (9, 6.5), self.region)

    def test_a_families_file_is_no_region(self):
        self.assert_refused("families mode, not --region", "atlas-region", self.families)
        self.assert_refused("not a slipwalk atlas file", "atlas-families", self.walk)

    def test_each_group_reads_in_xarray(self):
        with warnings.catch_warnings():
            warnings.filterwarnings("ignore", "numpy.ndarray size changed")
            import xarray
        with xarray.open_dataset(self.families, group="branches") as ds:
            self.assertEqual(ds.y.dims, ("point",))
            self.assertEqual(ds.eig_re.dims, ("point", "eig"))
            self.assertEqual(ds.y.attrs["units"], "m")
            kinds = dict(zip(ds.branch_kind.attrs["flag_values"], ds.branch_kind.attrs["flag_meanings"].split()))
            self.assertEqual(sorted(kinds[k] for k in ds.branch_kind.values), ["period_two", "symmetric"])
        with xarray.open_dataset(self.families, group="bifurcations") as ds:
            kinds = dict(zip(ds.kind.attrs["flag_values"], ds.kind.attrs["flag_meanings"].split()))
            found = [kinds[k] for k in ds.kind.values]
            self.assertIn("flip", found)
            self.assertIn("neimark_sacker", found)
        with xarray.open_dataset(self.region, group="curves") as ds:
            self.assertIn("curve_point", ds.dims)


class AxesPlots(PlotCase):
    """The figures of scans over other axes: a 4-axis scan's walking fraction over (alpha,
    stiffness), and a basin over (y0, vy0) at one energy and angle."""

    @classmethod
    def setUpClass(cls):
        super().setUpClass()
        cls.four = os.path.join(cls.dir, "four.h5")
        cls.four_summary = subprocess.run(
            [SCAN_GRID, *TINY_SCAN, "--stiffness-min", "12000", "--stiffness-max", "20000", "--stiffness-count", "3",
             "-o", cls.four], capture_output=True, text=True, check=True).stdout
        cls.basin = os.path.join(cls.dir, "basin.h5")
        cls.basin_summary = subprocess.run(
            [SCAN_GRID, "--energy", "839", "--alpha", "1.15", "--y0-absolute", "--y0-min", "0.98", "--y0-max", "1.0",
             "--y0-count", "10", "--vy0-min", "-0.5", "--vy0-max", "0.3", "--vy0-count", "8", "--survival-steps", "10",
             "-q", "-o", cls.basin], capture_output=True, text=True, check=True).stdout

    def test_walking_fraction(self):
        self.assert_figure("walking-fraction", "fraction.png", (8, 6), self.four)

    def test_walking_fraction_counts_scan_grids_survivors(self):
        scan = load_plot_module().Axes(self.four)
        self.assertEqual(scan.dims, ["energy", "alpha", "y0_index", "stiffness"])
        survived = int(re.search(r" 4:(\d+)", self.four_summary).group(1))
        self.assertGreater(survived, 0)
        self.assertEqual(int(scan.walks.sum()), survived)

    def test_basin_area_is_its_survivors_cells(self):
        out = os.path.join(self.dir, "basin.png")
        done = self.plot("basin", self.basin, "--dpi", "40", "-o", out)
        self.assertEqual(done.returncode, 0, done.stderr)
        self.assertEqual(png_size(out), (320, 260))
        survived = int(re.search(r" 10:(\d+)", self.basin_summary).group(1))
        self.assertGreater(survived, 0)
        area = float(re.search(r"basin area ([0-9.e+-]+) m\^2/s", done.stdout).group(1))
        cell = (0.02 / 10) * (0.8 / 8)  # [m] x [m/s]
        self.assertAlmostEqual(area, survived * cell, delta=1e-5 * area)

    def test_basin_needs_a_vy0_axis(self):
        self.assert_refused("has no vy0 axis", "basin", self.four)


class BadInput(PlotCase):
    @classmethod
    def setUpClass(cls):
        super().setUpClass()
        cls.families = os.path.join(cls.dir, "families.h5")
        subprocess.run([GAIT_ATLAS, "--energy", "839", "--alpha", "1.15", "--vary", "alpha", "-q", "-o", cls.families],
                       capture_output=True, check=True)

    def edited_atlas(self, name, edit):
        """A copy of the families file, `edit(f)` applied to it open for writing."""
        path = os.path.join(self.dir, name)
        with open(self.families, "rb") as source, open(path, "wb") as copy:
            copy.write(source.read())
        with h5py.File(path, "r+") as f:
            edit(f)
        return path

    def assert_output_refused(self, says, output, *args):
        """`args` with -o `output` end in one line saying `says`, leaving `output` as it was."""
        def content():
            with open(output, "rb") as f:
                return f.read()

        before = content() if os.path.isfile(output) else None
        done = self.plot(*args, "-o", output)
        self.assertNotEqual(done.returncode, 0)
        self.assertEqual(done.stderr.count("\n"), 1, done.stderr)
        self.assertTrue(done.stderr.startswith("slipwalk_plot: error: "), done.stderr)
        self.assertIn(says, done.stderr)
        if before is not None:
            self.assertEqual(content(), before)
        self.assertEqual([f for f in os.listdir(self.dir) if "partial" in f], [])

    def test_an_atlas_missing_a_variable_or_attribute(self):
        def drop_stable(f):
            del f["branches/stable"]

        def drop_parameter(f):
            del f.attrs["family_parameter"]

        def drop_flags(f):
            del f["bifurcations/kind"].attrs["flag_meanings"]

        self.assert_refused("has no variable branches/stable", "atlas-families",
                            self.edited_atlas("no_stable.h5", drop_stable))
        self.assert_refused("has no attribute family_parameter", "atlas-families",
                            self.edited_atlas("no_parameter.h5", drop_parameter))
        self.assert_refused("variable bifurcations/kind has no flag_values and flag_meanings", "atlas-families",
                            self.edited_atlas("no_flags.h5", drop_flags))

    def test_an_atlas_variable_of_the_wrong_type(self):
        def replace(name, values):
            def edit(f):
                del f[name]
                f[name] = values(len(f["branches/branch_of_point"]))
            return edit

        self.assert_refused("variable branches/stable holds float64, not integers", "atlas-families",
                            self.edited_atlas("float_stable.h5", replace("branches/stable", lambda n: np.full(n, 0.5))))
        self.assert_refused("variable branches/y holds |S4, not floating-point numbers", "atlas-families",
                            self.edited_atlas("text_y.h5", replace("branches/y", lambda n: np.full(n, b"0.99"))))

        def text_parameter(f):
            f.attrs["family_parameter"] = np.float64(1.0)

        self.assert_refused("attribute family_parameter is not text", "atlas-families",
                            self.edited_atlas("number_parameter.h5", text_parameter))

    def test_a_scan_attribute_of_the_wrong_type(self):
        path = os.path.join(self.dir, "text_survival.h5")
        with open(self.scan, "rb") as source, open(path, "wb") as copy:
            copy.write(source.read())
        with h5py.File(path, "r+") as f:
            f.attrs["survival_steps"] = np.bytes_("four")
        self.assert_refused("attribute survival_steps is not an integer", "scan", path)

    def test_an_output_over_its_input(self):
        self.assert_output_refused(f"is the input {self.walk}", self.walk, "walk", self.walk)
        link = os.path.join(self.dir, "walk_link.h5")
        os.symlink(self.walk, link)
        self.assert_output_refused(f"is the input {self.walk}", link, "walk", self.walk)
        hard = os.path.join(self.dir, "walk_hard.h5")
        os.link(self.walk, hard)
        self.assert_output_refused(f"is the input {self.walk}", hard, "walk", self.walk)
        self.assert_output_refused(f"is the input {self.fixed_points}", self.fixed_points, "scan", self.scan,
                                   "--fixed-points", self.fixed_points)
        # The PDF beside the PNG is an output too.
        beside = os.path.join(self.dir, "scan_as.png")
        os.symlink(self.scan, os.path.join(self.dir, "scan_as.pdf"))
        self.assert_output_refused(f"is the input {self.scan}", beside, "scan", self.scan, "--pdf")
        self.assertFalse(os.path.exists(beside))

    def test_an_output_that_is_no_regular_file(self):
        fifo = os.path.join(self.dir, "fifo.png")
        os.mkfifo(fifo)
        self.assert_output_refused("is not a regular file", fifo, "walk", self.walk)
        self.assert_output_refused("is not a regular file", os.devnull, "walk", self.walk)
        self.assert_output_refused("is a directory", self.dir, "walk", self.walk)
        dangling = os.path.join(self.dir, "dangling.png")
        os.symlink(os.path.join(self.dir, "nowhere.png"), dangling)
        self.assert_output_refused("symbolic link to a file that does not exist", dangling, "walk", self.walk)

    def test_a_file_of_another_kind(self):
        self.assert_refused("not a slipwalk scan file (slipwalk_file = 'walk')", "scan", self.walk)
        self.assert_refused("not a slipwalk walk file", "walk", self.scan)
        self.assert_refused("not a slipwalk fixed_points file", "scan", self.scan, "--fixed-points", self.scan)

    def test_missing_and_non_hdf5_files(self):
        self.assert_refused("no such file", "walk", os.path.join(self.dir, "missing.h5"))
        text = os.path.join(self.dir, "text.h5")
        with open(text, "w") as f:
            f.write("not hdf5\n")
        self.assert_refused("not an HDF5 file", "fixed-points", text)

    def test_missing_output_directory_and_bad_options(self):
        done = self.plot("walk", self.walk, "-o", os.path.join(self.dir, "no", "such", "walk.png"))
        self.assertEqual(done.returncode, 1)
        self.assertIn("does not exist", done.stderr)
        self.assert_refused("--dpi must be between", "walk", self.walk, "--dpi", "0")
        self.assert_refused("invalid choice", "histogram", self.scan)
        self.assert_refused("invalid int value", "status", self.scan, "--y0-index", "two")


if __name__ == "__main__":
    unittest.main()
