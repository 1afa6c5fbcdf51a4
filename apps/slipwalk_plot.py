#!/usr/bin/python3
"""slipwalk_plot: the figures of slipwalk's files, drawn headless with matplotlib (Agg).

  slipwalk_plot.py scan SCAN.h5 [--fixed-points FIXED_POINTS.h5] [-o scan.png]
      the configurations that survive the survival test in the (E, alpha, y0) box, in 3D and
      as three 2D projections, with the fixed points (stable and unstable marked apart)
  slipwalk_plot.py status SCAN.h5 [--y0-index K] [-o status.png]
      the status of the stride runs over (E, alpha) for one y0 row of the grid
  slipwalk_plot.py walk WALK.h5 [--detail-steps N] [-o walk.png]
      one walk: the path with the legs at touchdown and take-off, y(t), both legs' ground
      reaction forces, and kinetic, potential and spring energy against time
  slipwalk_plot.py fixed-points FIXED_POINTS.h5 [-o fixed_points.png]
      the fixed points over (E, alpha) coloured by their largest eigenvalue modulus, and their
      eigenvalues in the complex plane with the unit circle
  slipwalk_plot.py atlas-region ATLAS.h5 [--fixed-points FIXED_POINTS.h5] [-o atlas_region.png]
      gait_atlas --region: the boundary curves of stable walking in its parameter plane, by
      kind, over the stable and unstable gaits of the families followed on its lines (and the
      grid's fixed points where the plane is (alpha, energy))
  slipwalk_plot.py walking-fraction SCAN.h5 [--x alpha] [--y stiffness] [-o walking_fraction.png]
      a scan of any axes: the fraction of its starts that walk its strides and survive its
      survival test, over two of its axes (the others averaged over)
  slipwalk_plot.py basin SCAN.h5 [--fixed-points FIXED_POINTS.h5] [-o basin.png]
      a scan over (y0, vy0) at one energy and angle: the starts on the VLO section that survive
      the survival test (the basin of attraction of the gait there), and the basin's area
  slipwalk_plot.py atlas-families ATLAS.h5 [-o atlas_families.png]
      gait_atlas families (-o): y* and vy* of each family against its parameter, stable gaits
      and unstable ones apart, bifurcation points marked by kind

Every subcommand takes --dpi (default 100) and --pdf (a PDF beside the PNG). Each figure has a
fixed size in inches (FIGURE_SIZES), so its PNG is exactly width * dpi by height * dpi pixels.
Files are written under a temporary name and renamed into place. Bad input ends with one line,
"slipwalk_plot: error: ...", and exit status 1 (2 for a bad command line).
"""
import argparse
import os
import stat
import sys

import matplotlib

matplotlib.use("Agg", force=True)  # headless whatever the environment says

import h5py  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib import pyplot as plt  # noqa: E402
from matplotlib.colors import ListedColormap, BoundaryNorm, TwoSlopeNorm  # noqa: E402
from matplotlib.patches import Patch  # noqa: E402

PROGRAM = "slipwalk_plot"

#: Figure sizes [in], by subcommand.
FIGURE_SIZES = {
    "scan": (12.0, 9.0),
    "status": (8.0, 6.0),
    "walk": (12.0, 11.0),
    "fixed-points": (12.0, 5.5),
    "atlas-region": (9.0, 6.5),
    "atlas-families": (12.0, 5.5),
    "walking-fraction": (8.0, 6.0),
    "basin": (8.0, 6.5),
}

#: The schema version of each file kind this script reads.
SCHEMAS = {"scan": 1, "walk": 2, "fixed_points": 3, "atlas": 1}

LEG_COLOURS = ("tab:blue", "tab:orange")
STABLE_STYLE = dict(marker="o", color="tab:green", edgecolor="black", linewidth=0.5, s=32, zorder=5)
UNSTABLE_STYLE = dict(marker="X", color="tab:red", edgecolor="black", linewidth=0.5, s=36, zorder=5)


class PlotError(Exception):
    """A problem with the input, reported in one line."""


def text(value):
    """An HDF5 string attribute as str (h5py gives fixed-length strings as bytes)."""
    return value.decode() if isinstance(value, bytes) else str(value)


def open_file(path, kind):
    """Opens `path` as a slipwalk file of `kind` ("scan", "walk", "fixed_points")."""
    if not os.path.isfile(path):
        raise PlotError(f"{path}: no such file")
    try:
        f = h5py.File(path, "r")
    except OSError:
        raise PlotError(f"{path}: not an HDF5 file") from None
    found = text(f.attrs.get("slipwalk_file", b""))
    if found != kind:
        f.close()
        raise PlotError(f"{path}: not a slipwalk {kind} file (slipwalk_file = {found!r})")
    schema = int(f.attrs.get("slipwalk_schema", -1))
    if schema != SCHEMAS[kind]:
        f.close()
        raise PlotError(f"{path}: {kind} schema {schema} is not known here (this script reads {SCHEMAS[kind]})")
    return f


#: The variables (and dimensions) the files store as integers: counts, indices, enumerations and
#: flags. Every other variable the figures read is floating-point.
INTEGER_VARIABLES = frozenset((
    "bifurcation", "branch", "branch_kind", "branch_of_point", "branch_parameter", "branch_parent", "candidate",
    "candidate_fixed_point", "curve", "curve_continues", "curve_end", "curve_end_reason", "curve_family",
    "curve_kind", "curve_of_point", "curve_origin", "curve_point", "curve_start_reason", "eig", "end_reason",
    "end_status", "event", "event_count", "event_kind", "event_leg", "family", "fixed_point", "integration_steps",
    "kind", "leg", "near_bifurcation", "newton_iterations", "phase", "point", "sample", "stable", "status", "step",
    "steps_survived", "strides", "survival_status", "vlo", "y0_index"))


def read(f, name):
    """The whole variable `name` of `f` (a path such as "curves/curve_kind" inside a group) as
    an array of the type the file kind stores it as."""
    if name not in f or not isinstance(f[name], h5py.Dataset):
        raise PlotError(f"{f.filename}: has no variable {name}")
    dtype = f[name].dtype
    integer = name.rsplit("/", 1)[-1] in INTEGER_VARIABLES
    if dtype.kind not in ("iu" if integer else "f"):
        expected = "integers" if integer else "floating-point numbers"
        raise PlotError(f"{f.filename}: variable {name} holds {dtype}, not {expected}")
    return f[name][()]


def attribute(f, name, kind):
    """The root attribute `name` of `f` as `kind` (int, float or str)."""
    if name not in f.attrs:
        raise PlotError(f"{f.filename}: has no attribute {name}")
    value = f.attrs[name]
    if kind is str:
        if isinstance(value, (bytes, str, np.bytes_, np.str_)):
            return text(value)
    elif np.ndim(value) == 0 and isinstance(value, (int, float, np.integer, np.floating)):
        if kind is float or isinstance(value, (int, np.integer)):
            return kind(value)
    expected = {int: "an integer", float: "a number", str: "text"}[kind]
    raise PlotError(f"{f.filename}: attribute {name} is not {expected}")


def flag_names(f, name):
    """{value: name} from the CF flag_values and flag_meanings of variable `name`."""
    read(f, name)
    attrs = f[name].attrs
    if "flag_values" not in attrs or "flag_meanings" not in attrs:
        raise PlotError(f"{f.filename}: variable {name} has no flag_values and flag_meanings")
    values = np.atleast_1d(attrs["flag_values"])
    names = text(attrs["flag_meanings"]).split()
    if values.dtype.kind not in "iu" or len(values) != len(names):
        raise PlotError(f"{f.filename}: variable {name} has flag_values that do not match its flag_meanings")
    return dict(zip((int(v) for v in values), names))


def figure(kind):
    return plt.figure(figsize=FIGURE_SIZES[kind], layout="constrained")


def outputs_of(path, pdf):
    """The files a figure writes: the PNG at `path`, and with `pdf` a PDF beside it."""
    return [(path, "png")] + ([(os.path.splitext(path)[0] + ".pdf", "pdf")] if pdf else [])


def check_output(path, inputs):
    """Raises PlotError unless `path` can be written, before the work rather than after it: its
    directory exists, and it is a regular file if anything (not a directory, a device or a FIFO)
    and none of `inputs` (the same file by device and inode, through any link or name)."""
    directory = os.path.dirname(path) or "."
    if not os.path.isdir(directory):
        raise PlotError(f"output directory {directory} does not exist")
    try:
        target = os.stat(path)
    except FileNotFoundError:
        if os.path.islink(path):
            raise PlotError(f"output {path} is a symbolic link to a file that does not exist") from None
        return
    except OSError as e:
        raise PlotError(f"cannot examine output {path}: {e.strerror}") from None
    if stat.S_ISDIR(target.st_mode):
        raise PlotError(f"output {path} is a directory")
    if not stat.S_ISREG(target.st_mode):
        raise PlotError(f"output {path} is not a regular file")
    for name in inputs:
        try:
            source = os.stat(name)
        except OSError:
            continue
        if (source.st_dev, source.st_ino) == (target.st_dev, target.st_ino):
            raise PlotError(f"output {path} is the input {name}; choose another output")


def save(fig, path, dpi, pdf):
    """Writes `fig` to `path` (PNG) and, with `pdf`, beside it as PDF; each whole or not at all,
    by a temporary name and a rename. An output that is a symbolic link names its target: the
    file it points to is replaced, and the link stays."""
    outputs = outputs_of(path, pdf)
    for target, fmt in outputs:
        final = os.path.realpath(target)
        temporary = f"{final}.partial-{os.getpid()}"
        try:
            fig.savefig(temporary, format=fmt, dpi=dpi)
            os.replace(temporary, final)
        finally:
            if os.path.exists(temporary):
                os.remove(temporary)
    plt.close(fig)
    return [target for target, _ in outputs]


# --- fixed points ---------------------------------------------------------------------------


class FixedPoints:
    """The variables of a fixed_points.h5 the figures use; any of them may have length 0."""

    def __init__(self, path):
        with open_file(path, "fixed_points") as f:
            self.path = path
            self.energy = read(f, "energy")
            self.alpha = read(f, "alpha")
            self.y = read(f, "y")
            self.vy = read(f, "vy")
            self.stable = read(f, "stable").astype(bool)
            self.max_modulus = read(f, "max_modulus")
            self.eig_re = read(f, "eig_re").reshape(-1, 2)
            self.eig_im = read(f, "eig_im").reshape(-1, 2)
            self.candidate_energy = read(f, "candidate_energy")
            self.candidate_alpha = read(f, "candidate_alpha")
            self.candidate_fixed_point = read(f, "candidate_fixed_point")

    def __len__(self):
        return len(self.energy)


def plot_fixed_points(args):
    fp = FixedPoints(args.file)
    fig = figure("fixed-points")
    left, right = fig.subplots(1, 2, gridspec_kw=dict(width_ratios=(1.25, 1)))
    n_stable = int(fp.stable.sum())
    fig.suptitle(f"{len(fp)} fixed points ({n_stable} stable, {len(fp) - n_stable} unstable): {args.file}")

    failed = fp.candidate_fixed_point < 0
    if failed.any():
        left.scatter(fp.candidate_energy[failed], fp.candidate_alpha[failed], marker=".", s=12, color="0.7",
                     label="candidate, Newton did not converge")
    # Diverging about 1: blue inside the unit circle (stable), red outside.
    top = max(2.0, float(np.max(fp.max_modulus)) * 1.05) if len(fp) else 2.0
    norm = TwoSlopeNorm(vmin=0.0, vcenter=1.0, vmax=top)
    cmap = plt.get_cmap("coolwarm")
    for mask, marker, label in ((fp.stable, "o", "stable"), (~fp.stable, "^", "unstable")):
        if mask.any():
            left.scatter(fp.energy[mask], fp.alpha[mask], c=fp.max_modulus[mask], cmap=cmap, norm=norm,
                         marker=marker, s=70, edgecolor="black", linewidth=0.6, label=label, zorder=3)
    bar = fig.colorbar(plt.cm.ScalarMappable(norm=norm, cmap=cmap), ax=left)
    bar.set_label("largest eigenvalue modulus (black line: 1, the unit circle)")
    bar.ax.axhline(1.0, color="black", linewidth=2)
    left.set_xlabel("energy E [J]")
    left.set_ylabel("touchdown angle alpha [rad]")
    left.set_title("fixed points over (E, alpha)")

    circle = np.linspace(0.0, 2.0 * np.pi, 361)
    right.plot(np.cos(circle), np.sin(circle), color="black", linewidth=1, label="unit circle")
    right.axhline(0.0, color="0.8", linewidth=0.5)
    right.axvline(0.0, color="0.8", linewidth=0.5)
    for mask, marker, label in ((fp.stable, "o", "of a stable fixed point"),
                                (~fp.stable, "^", "of an unstable fixed point")):
        if mask.any():
            modulus = np.repeat(fp.max_modulus[mask], 2)
            right.scatter(fp.eig_re[mask].ravel(), fp.eig_im[mask].ravel(), c=modulus, cmap=cmap, norm=norm,
                          marker=marker, s=40, edgecolor="black", linewidth=0.5, label=label, zorder=3)
    reach = max(1.2, float(np.max(np.hypot(fp.eig_re, fp.eig_im))) * 1.1) if len(fp) else 1.2
    right.set_xlim(-reach, reach)
    right.set_ylim(-reach, reach)
    right.set_aspect("equal")
    right.set_xlabel("Re lambda")
    right.set_ylabel("Im lambda")
    right.set_title("eigenvalues of the stride map's Jacobian")
    if len(fp) == 0:
        for ax in (left, right):
            ax.text(0.5, 0.5, "no fixed points found", transform=ax.transAxes, ha="center", va="center")
    for ax in (left, right):
        if ax.get_legend_handles_labels()[0]:
            ax.legend(loc="best", fontsize=8)
    return fig


# --- scan -----------------------------------------------------------------------------------


class Scan:
    """The variables of a scan.h5 the figures use."""

    def __init__(self, path):
        with open_file(path, "scan") as f:
            self.path = path
            self.energy = read(f, "energy")
            self.alpha = read(f, "alpha")
            self.y0 = read(f, "y0")  # (alpha, y0_index)
            self.y0_fraction = read(f, "y0_fraction")
            self.status = read(f, "status")
            self.status_names = flag_names(f, "status")
            self.steps_survived = read(f, "steps_survived")
            self.survival_steps = attribute(f, "survival_steps", int)
            self.strides = attribute(f, "strides", int)
            self.rules = attribute(f, "rules", str)


def survivors(scan):
    """(E, alpha, y0) of the configurations that survive the survival test, or, where the scan
    made none, that completed their strides; and a phrase saying which."""
    if scan.survival_steps > 0:
        mask = scan.steps_survived >= scan.survival_steps
        what = f"survive {scan.survival_steps} touchdowns"
    else:
        mask = scan.status == 0
        what = f"complete {scan.strides} strides"
    i, j, k = np.nonzero(mask)
    return scan.energy[i], scan.alpha[j], scan.y0[j, k], what


def plot_scan(args):
    scan = Scan(args.file)
    fp = FixedPoints(args.fixed_points) if args.fixed_points else None
    energy, alpha, y0, what = survivors(scan)
    fig = figure("scan")
    grid = fig.add_gridspec(2, 2)
    ax3d = fig.add_subplot(grid[0, 0], projection="3d")
    projections = [fig.add_subplot(grid[0, 1]), fig.add_subplot(grid[1, 0]), fig.add_subplot(grid[1, 1])]
    title = (f"{len(energy)} of {scan.status.size} configurations {what} "
             f"({scan.rules} rules): {os.path.basename(args.file)}")
    fig.suptitle(title)
    points = dict(s=4, color="tab:blue", alpha=0.35, linewidths=0)
    ax3d.scatter(energy, alpha, y0, **points)
    labels = {"E": "energy E [J]", "alpha": "touchdown angle alpha [rad]", "y0": "initial height y0 [m]"}
    ax3d.set_xlabel(labels["E"], fontsize=8)
    ax3d.set_ylabel(labels["alpha"], fontsize=8)
    ax3d.set_zlabel(labels["y0"], fontsize=8)
    ax3d.tick_params(labelsize=7)
    values = {"E": energy, "alpha": alpha, "y0": y0}
    for ax, (u, v) in zip(projections, (("E", "alpha"), ("E", "y0"), ("alpha", "y0"))):
        ax.scatter(values[u], values[v], **points)
        ax.set_xlabel(labels[u])
        ax.set_ylabel(labels[v])
    legend = [Patch(color="tab:blue", alpha=0.5, label=f"configurations that {what}")]
    if fp is not None:
        fixed = {"E": fp.energy, "alpha": fp.alpha, "y0": fp.y}
        for mask, style, name in ((fp.stable, STABLE_STYLE, "stable"), (~fp.stable, UNSTABLE_STYLE, "unstable")):
            if not mask.any():
                continue
            ax3d.scatter(fp.energy[mask], fp.alpha[mask], fp.y[mask], **style)
            for ax, (u, v) in zip(projections, (("E", "alpha"), ("E", "y0"), ("alpha", "y0"))):
                ax.scatter(fixed[u][mask], fixed[v][mask], **style)
            legend.append(plt.Line2D([], [], linestyle="", marker=style["marker"], color=style["color"],
                                     markeredgecolor="black", markersize=6,
                                     label=f"{int(mask.sum())} {name} fixed points (y0 = y*)"))
        if len(fp) == 0:
            legend.append(Patch(color="none", label="no fixed points found"))
    projections[0].legend(handles=legend, loc="best", fontsize=8)
    return fig


def cell_edges(values):
    """Edges of cells whose left ends are `values` (the grid's convention), for pcolormesh."""
    step = float(values[1] - values[0]) if len(values) > 1 else 1.0
    return np.append(values, values[-1] + step)


def plot_status(args):
    scan = Scan(args.file)
    rows = scan.status.shape[2]
    if not 0 <= args.y0_index < rows:
        raise PlotError(f"--y0-index {args.y0_index} is outside the grid's y0 rows 0..{rows - 1}")
    k = args.y0_index
    status = scan.status[:, :, k]
    codes = sorted(scan.status_names)
    palette = {"not_run": "white", "ok": "tab:green", "invalid_energy": "0.35", "backward": "tab:purple",
               "fell": "tab:brown", "jumped": "tab:pink", "flight": "tab:orange",
               "vlo_in_double_support": "tab:cyan", "timeout": "tab:olive"}
    colours = [palette.get(scan.status_names[c], "black") for c in codes]
    cmap = ListedColormap(colours)
    norm = BoundaryNorm(np.append(codes, codes[-1] + 1) - 0.5, cmap.N)
    fig = figure("status")
    ax = fig.subplots()
    ax.pcolormesh(cell_edges(scan.energy), cell_edges(scan.alpha), status.T, cmap=cmap, norm=norm)
    handles = [Patch(facecolor=colours[n], edgecolor="black", linewidth=0.5,
                     label=f"{scan.status_names[c]} ({int(np.sum(status == c))})")
               for n, c in enumerate(codes) if np.any(status == c)]
    if scan.survival_steps > 0:
        i, j = np.nonzero(scan.steps_survived[:, :, k] >= scan.survival_steps)
        step_e = cell_edges(scan.energy)[1] - scan.energy[0]
        step_a = cell_edges(scan.alpha)[1] - scan.alpha[0]
        ax.scatter(scan.energy[i] + step_e / 2, scan.alpha[j] + step_a / 2, marker=".", s=10, color="black")
        handles.append(plt.Line2D([], [], linestyle="", marker=".", color="black",
                                  label=f"survives {scan.survival_steps} touchdowns ({len(i)})"))
    ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8)
    ax.set_xlabel("energy E [J]")
    ax.set_ylabel("touchdown angle alpha [rad]")
    fraction = scan.y0_fraction[k]
    ax.set_title(f"status of the {scan.strides}-stride runs, y0 row {k}: "
                 f"y0 = l0 sin(alpha) + {fraction:.3g} (l0 - l0 sin(alpha))", fontsize=10)
    return fig


# --- scans of any axes ----------------------------------------------------------------------


class Axes:
    """A scan's configurations on their axes: status and survival with the names of their
    dimensions (in the file's order) and each axis' coordinate values."""

    def __init__(self, path):
        with open_file(path, "scan") as f:
            read(f, "status")
            status = f["status"]
            self.dims = [d[0].name.lstrip("/") for d in status.dims]
            self.coords = {d: read(f, d) for d in self.dims}
            self.y0 = read(f, "y0")  # (alpha, y0_index[, leg_length])
            self.y0_absolute = int(f.attrs.get("y0_absolute", 0)) == 1
            self.survival_steps = attribute(f, "survival_steps", int)
            self.strides = attribute(f, "strides", int)
            self.walks = (read(f, "status") == 0) & (read(f, "steps_survived") >= self.survival_steps)
            self.attrs = {k: f.attrs[k] for k in f.attrs}

    def axis(self, name):
        if name not in self.dims:
            raise PlotError(f"the scan has no axis {name} (its axes: {', '.join(self.dims)})")
        return self.dims.index(name)


def plot_walking_fraction(args):
    scan = Axes(args.file)
    x, y = scan.axis(args.x), scan.axis(args.y)
    if x == y:
        raise PlotError("--x and --y name the same axis")
    others = tuple(i for i in range(len(scan.dims)) if i not in (x, y))
    fraction = scan.walks.mean(axis=others)  # on (x, y) in the file's order
    if x > y:
        fraction = fraction.T
    fig = figure("walking-fraction")
    ax = fig.subplots()
    mesh = ax.pcolormesh(cell_edges(scan.coords[args.x]), cell_edges(scan.coords[args.y]), fraction.T,
                         cmap="viridis", shading="flat")
    fig.colorbar(mesh, ax=ax, label="fraction of starts")
    ax.set_xlabel(axis_label(args.x))
    ax.set_ylabel(axis_label(args.y))
    averaged = ", ".join(scan.dims[i] for i in others)
    ax.set_title(f"starts that walk {scan.strides} strides and survive {scan.survival_steps} touchdowns "
                 f"({scan.walks.sum()} of {scan.walks.size}),\naveraged over {averaged}", fontsize=10)
    return fig


def plot_basin(args):
    scan = Axes(args.file)
    if "vy0" not in scan.dims:
        raise PlotError(f"{args.file}: has no vy0 axis: a basin is a scan over (y0, vy0)")
    for name in scan.dims:
        if name not in ("y0_index", "vy0") and len(scan.coords[name]) != 1:
            raise PlotError(f"{args.file}: its {name} axis has {len(scan.coords[name])} values: a basin has one "
                            "energy and angle")
    if not scan.y0_absolute:
        raise PlotError(f"{args.file}: its y0 are fractions; scan with --y0-absolute for a basin in heights")
    basin = scan.walks.reshape(len(scan.coords["y0_index"]), len(scan.coords["vy0"]))
    heights = scan.y0.reshape(-1)[: basin.shape[0]]
    vy0 = scan.coords["vy0"]
    y_edges, v_edges = cell_edges(heights), cell_edges(vy0)
    cell = (y_edges[1] - y_edges[0]) * (v_edges[1] - v_edges[0])
    area = basin.sum() * cell
    fig = figure("basin")
    ax = fig.subplots()
    ax.pcolormesh(y_edges, v_edges, basin.T, cmap=ListedColormap(["white", "tab:green"]), shading="flat")
    ax.set_xlabel("height at the VLO y0 [m]")
    ax.set_ylabel("vertical velocity at the VLO vy0 [m/s]")
    energy, alpha = float(scan.coords["energy"][0]), float(scan.coords["alpha"][0])
    ax.set_title(f"E = {energy:g} J, alpha = {alpha:g} rad: starts that survive {scan.survival_steps} touchdowns\n"
                 f"basin area {area:.4g} m^2/s ({basin.sum()} of {basin.size} cells of {cell:.3g} m^2/s)", fontsize=10)
    if args.fixed_points:
        fp = FixedPoints(args.fixed_points)
        here = (abs(fp.energy - energy) < 1e-9) & (abs(fp.alpha - alpha) < 1e-9)
        for on, style, said in ((here & fp.stable, STABLE_STYLE, "stable"), (here & ~fp.stable, UNSTABLE_STYLE, "unstable")):
            if on.any():
                ax.scatter(fp.y[on], fp.vy[on], **style, label=f"{said} gait (fixed point)")
        if here.any():
            ax.legend(loc="best", fontsize=8)
    print(f"basin area {area:.6g} m^2/s: {basin.sum()} of {basin.size} starts")
    return fig


# --- walk -----------------------------------------------------------------------------------


def plot_walk(args):
    with open_file(args.file, "walk") as f:
        w = {name: read(f, name) for name in (
            "t", "x", "y", "phase", "toe", "grf_vertical", "grf_horizontal", "kinetic_energy",
            "potential_energy", "spring_energy", "event_time", "event_kind", "event_x", "event_y", "event_toe",
            "event_leg")}
        kinds = {name: value for value, name in flag_names(f, "event_kind").items()}
        a = {name: attribute(f, name, float) for name in (
            "energy", "alpha", "start_y", "start_vy", "dt", "mass", "gravity", "leg_length", "t_end")}
        a.update({name: attribute(f, name, int) for name in ("steps_taken", "strides")})
        status = attribute(f, "status", str)
        rules = attribute(f, "rules", str)
    t = w["t"]
    kind = w["event_kind"]
    touchdowns = w["event_time"][kind == kinds["touchdown"]]
    takeoffs = w["event_time"][kind == kinds["takeoff"]]
    # The detail panels show the start up to the N-th touchdown: a few strides, readable.
    shown = min(args.detail_steps, len(touchdowns))
    t_detail = touchdowns[shown - 1] if shown > 0 else t[-1]
    detail = t <= t_detail
    # Double support runs from each touchdown to the next take-off, or to the end of the walk.
    double_support = list(zip(touchdowns, np.append(takeoffs, t[-1])[:len(touchdowns)]))

    fig = figure("walk")
    grid = fig.add_gridspec(4, 2, height_ratios=(1.3, 1.0, 1.0, 1.0))
    path_ax = fig.add_subplot(grid[0, :])
    y_ax = fig.add_subplot(grid[1, :])
    vertical_ax = fig.add_subplot(grid[2, 0])
    horizontal_ax = fig.add_subplot(grid[2, 1], sharex=vertical_ax)
    energy_ax = fig.add_subplot(grid[3, :], sharex=vertical_ax)
    vy_text = f", vy = {a['start_vy']:g} m/s" if a["start_vy"] != 0 else ""
    fig.suptitle(f"E = {a['energy']:g} J, alpha = {a['alpha']:g} rad, y0 = {a['start_y']:g} m{vy_text} "
                 f"({rules} rules, dt = {a['dt']:g} s): {status} at t = {a['t_end']:.3f} s after "
                 f"{a['steps_taken']} steps, {a['strides']} strides")

    # The path, with each leg drawn from its toe to the mass when it lands and when it leaves.
    path_ax.plot(w["x"][detail], w["y"][detail], color="black", linewidth=1.2, label="mass")
    path_ax.axhline(0.0, color="0.4", linewidth=1)
    in_detail = w["event_time"] <= t_detail
    for event, style in (("touchdown", "-"), ("takeoff", "--")):
        for n in np.nonzero((kind == kinds[event]) & in_detail)[0]:
            leg = int(w["event_leg"][n]) - 1
            path_ax.plot([w["event_toe"][n], w["event_x"][n]], [0.0, w["event_y"][n]], style,
                         color=LEG_COLOURS[leg], linewidth=1.5)
            path_ax.plot(w["event_toe"][n], 0.0, "^", color=LEG_COLOURS[leg], markersize=6)
    path_ax.set_aspect("equal")
    path_ax.set_ylim(-0.05, 1.1 * a["leg_length"])
    path_ax.set_xlabel("x [m]")
    path_ax.set_ylabel("y [m]")
    path_ax.set_title(f"path of the mass to touchdown {shown}, legs at touchdown (solid) and take-off (dashed)",
                      fontsize=10)
    path_ax.legend(handles=[plt.Line2D([], [], color=c, label=f"leg {n + 1}") for n, c in enumerate(LEG_COLOURS)]
                   + [plt.Line2D([], [], color="black", label="mass")], loc="lower right", fontsize=8, ncol=3)

    # Height over the whole walk, double support shaded.
    y_ax.plot(t, w["y"], color="black", linewidth=0.8)
    for start, end in double_support:
        y_ax.axvspan(start, end, color="tab:gray", alpha=0.25, linewidth=0)
    y_ax.axhline(a["leg_length"] * np.sin(a["alpha"]), color="tab:red", linewidth=0.8, linestyle=":",
                 label="touchdown height l0 sin(alpha)")
    y_ax.set_xlim(0.0, t[-1])
    y_ax.set_xlabel("t [s]")
    y_ax.set_ylabel("y [m]")
    y_ax.set_title("height of the mass over the whole walk (double support shaded)", fontsize=10)
    y_ax.legend(loc="lower left", fontsize=8)

    td = t[detail]
    weight = a["mass"] * a["gravity"]
    for leg in range(2):
        vertical_ax.plot(td, w["grf_vertical"][detail, leg], color=LEG_COLOURS[leg], label=f"leg {leg + 1}")
        horizontal_ax.plot(td, w["grf_horizontal"][detail, leg], color=LEG_COLOURS[leg], label=f"leg {leg + 1}")
    vertical_ax.plot(td, w["grf_vertical"][detail].sum(axis=1), color="black", linewidth=0.8, linestyle="--",
                     label="both")
    vertical_ax.axhline(weight, color="0.5", linewidth=0.8, linestyle=":", label="body weight m g")
    horizontal_ax.axhline(0.0, color="0.5", linewidth=0.8)
    vertical_ax.set_ylabel("vertical GRF [N]")
    horizontal_ax.set_ylabel("horizontal GRF [N]")
    vertical_ax.set_title("vertical ground reaction force", fontsize=10)
    horizontal_ax.set_title("horizontal ground reaction force (< 0 braking)", fontsize=10)
    for ax in (vertical_ax, horizontal_ax):
        ax.set_xlabel("t [s]")
        ax.set_xlim(0.0, t_detail)
        low, high = ax.get_ylim()
        ax.set_ylim(low, high + 0.3 * (high - low))  # room for the legend above the curves
        ax.legend(loc="upper center", fontsize=8, ncol=4)

    # Energy by kind as changes from the start: kinetic and potential swing against each other.
    total = w["kinetic_energy"] + w["potential_energy"] + w["spring_energy"]
    for name, values, colour in (("kinetic", w["kinetic_energy"], "tab:red"),
                                 ("potential m g y", w["potential_energy"], "tab:blue"),
                                 ("spring", w["spring_energy"], "tab:green"),
                                 ("total", total, "black")):
        energy_ax.plot(td, values[detail] - values[0], color=colour, label=name)
    energy_ax.set_xlabel("t [s]")
    energy_ax.set_ylabel("change since the start [J]")
    energy_ax.set_title("energy by kind", fontsize=10)
    low, high = energy_ax.get_ylim()
    energy_ax.set_ylim(low, high + 0.25 * (high - low))
    energy_ax.legend(loc="upper center", fontsize=8, ncol=4)
    for ax in (vertical_ax, horizontal_ax, energy_ax):
        for start, end in double_support:
            if start <= t_detail:
                ax.axvspan(start, end, color="tab:gray", alpha=0.2, linewidth=0)
    return fig


# --- command line ---------------------------------------------------------------------------


class Parser(argparse.ArgumentParser):
    def error(self, message):
        """One line on stderr and exit status 2, like the C++ apps."""
        self.exit(2, f"{PROGRAM}: error: {message}\n")


# --- atlas ---------------------------------------------------------------------------------

#: Colour and marker of each bifurcation kind.
KIND_STYLE = {
    "fold": ("tab:blue", "s"),
    "flip": ("tab:purple", "D"),
    "neimark_sacker": ("tab:orange", "o"),
    "branch_point": ("tab:red", "^"),
    "end": ("grey", "x"),
    # an end's curve, named by its end (curve_end)
    "reaches_l0": ("grey", "x"),
    "tangential_touchdown": ("tab:brown", "v"),
}
#: The seed report's two example gaits, (E [J], alpha [rad]), the first called stable, the second unstable.
SEED_EXAMPLES = ((839.0, 1.068), (812.0, 1.236))
UNITS = {"energy": "J", "alpha": "rad", "stiffness": "N/m", "mass": "kg", "leg_length": "m", "gravity": "m/s^2"}


def atlas_group(f, group, names):
    """{variable: array} of the variables `names` of one group of an atlas file."""
    if group not in f or not isinstance(f[group], h5py.Group):
        raise PlotError(f"{f.filename}: has no group {group}")
    return {name: read(f, f"{group}/{name}") for name in names}


def axis_label(name):
    return f"{name} [{UNITS.get(name, '')}]"


def plot_atlas_region(args):
    with open_file(args.file, "atlas") as f:
        if text(f.attrs.get("mode", b"")) != "region":
            raise PlotError(f"{args.file}: made by gait_atlas in families mode, not --region")
        region = attribute(f, "region", str).split(",")
        if len(region) != 2:
            raise PlotError(f"{args.file}: attribute region is not two parameter names P1,P2")
        p1, p2 = region
        branches = atlas_group(f, "branches", (p1, p2, "stable"))
        curves = atlas_group(f, "curves", (p1, p2, "curve_kind", "curve_end", "curve_of_point"))
        kind_names = flag_names(f, "curves/curve_kind")
        end_names = flag_names(f, "curves/curve_end")
    fig = figure("atlas-region")
    ax = fig.add_subplot()
    stable = branches["stable"].astype(bool)
    ax.scatter(branches[p1][~stable], branches[p2][~stable], s=4, color="lightgrey", label="unstable gaits on the lines")
    ax.scatter(branches[p1][stable], branches[p2][stable], s=6, color="tab:green", label="stable gaits on the lines")
    seen = set()
    for c, kind in enumerate(curves["curve_kind"]):
        name = kind_names[int(kind)]
        if name == "end":
            name = end_names[int(curves["curve_end"][c])]
        on = curves["curve_of_point"] == c
        colour, _ = KIND_STYLE.get(name, ("black", "."))
        ax.plot(curves[p1][on], curves[p2][on], "-", color=colour, linewidth=1.8,
                label=None if name in seen else f"{name} curve")
        seen.add(name)
    if args.fixed_points and {p1, p2} == {"alpha", "energy"}:
        fp = FixedPoints(args.fixed_points)
        values = {"alpha": fp.alpha, "energy": fp.energy}
        ax.scatter(values[p1][fp.stable], values[p2][fp.stable], **STABLE_STYLE, label="grid fixed points, stable")
        ax.scatter(values[p1][~fp.stable], values[p2][~fp.stable], **UNSTABLE_STYLE, label="grid fixed points, unstable")
    if {p1, p2} == {"alpha", "energy"}:
        for (energy, alpha), said in zip(SEED_EXAMPLES, ("stable", "unstable")):
            at = {"alpha": alpha, "energy": energy}
            ax.scatter(at[p1], at[p2], marker="*", s=220, color="gold", edgecolor="black", zorder=6)
            ax.annotate(f"seed's {said} example", (at[p1], at[p2]), xytext=(6, 6), textcoords="offset points",
                        fontsize="small")
    ax.set_xlabel(axis_label(p1))
    ax.set_ylabel(axis_label(p2))
    ax.set_title(f"{args.file}: boundaries of stable walking in ({p1}, {p2})")
    ax.legend(fontsize="small", loc="best")
    return fig


def plot_atlas_families(args):
    with open_file(args.file, "atlas") as f:
        parameter = attribute(f, "family_parameter", str)
        branches = atlas_group(f, "branches", (parameter, "y", "vy", "stable", "branch_of_point"))
        bifurcations = atlas_group(f, "bifurcations", (parameter, "y", "vy", "kind"))
        kinds = flag_names(f, "bifurcations/kind")
    fig = figure("atlas-families")
    axes = fig.subplots(1, 2)
    stable = branches["stable"].astype(bool)
    for ax, variable, unit in zip(axes, ("y", "vy"), ("m", "m/s")):
        for b in np.unique(branches["branch_of_point"]):
            on = branches["branch_of_point"] == b
            ax.plot(branches[parameter][on], branches[variable][on], "-", color="lightgrey", linewidth=0.8, zorder=1)
        ax.scatter(branches[parameter][~stable], branches[variable][~stable], s=5, color="tab:red", label="unstable", zorder=2)
        ax.scatter(branches[parameter][stable], branches[variable][stable], s=5, color="tab:green", label="stable", zorder=2)
        for value, name in kinds.items():
            on = bifurcations["kind"] == value
            if not on.any() or name == "end":
                continue
            colour, marker = KIND_STYLE[name]
            ax.scatter(bifurcations[parameter][on], bifurcations[variable][on], s=50, color=colour, marker=marker,
                       edgecolor="black", linewidth=0.5, zorder=4, label=name)
        ax.set_xlabel(axis_label(parameter))
        ax.set_ylabel(f"{variable}* [{unit}]")
    axes[0].legend(fontsize="small", loc="best")
    fig.suptitle(f"{args.file}: families of gaits in {parameter}")
    return fig


def parser():
    p = Parser(prog=PROGRAM, description=__doc__.split("\n\n")[0])
    sub = p.add_subparsers(dest="command", required=True, parser_class=Parser)

    def common(command, help_text, default_output):
        s = sub.add_parser(command, help=help_text)
        s.add_argument("-o", "--output", default=default_output, help=f"PNG file (default {default_output})")
        s.add_argument("--dpi", type=int, default=100, help="resolution [dots per inch] (default 100)")
        s.add_argument("--pdf", action="store_true", help="also write a PDF beside the PNG")
        return s

    s = common("scan", "configurations that survive, with fixed points, in (E, alpha, y0)", "scan.png")
    s.add_argument("file", help="scan.h5 from scan_grid")
    s.add_argument("--fixed-points", help="fixed_points.h5 from find_fixed_points")
    s.set_defaults(plot=plot_scan)
    s = common("status", "status over (E, alpha) for one y0 row", "status.png")
    s.add_argument("file", help="scan.h5 from scan_grid")
    s.add_argument("--y0-index", type=int, default=0, help="y0 row of the grid (default 0)")
    s.set_defaults(plot=plot_status)
    s = common("walk", "one walk over time", "walk.png")
    s.add_argument("file", help="trajectory file from walk -o")
    s.add_argument("--detail-steps", type=int, default=4,
                   help="the path, forces and energies are shown up to this touchdown (default 4)")
    s.set_defaults(plot=plot_walk)
    s = common("fixed-points", "fixed points and their eigenvalues", "fixed_points.png")
    s.add_argument("file", help="fixed_points.h5 from find_fixed_points")
    s.set_defaults(plot=plot_fixed_points)
    s = common("atlas-region", "boundaries of stable walking from gait_atlas --region", "atlas_region.png")
    s.add_argument("file", help="atlas.h5 from gait_atlas --region")
    s.add_argument("--fixed-points", help="fixed_points.h5 from find_fixed_points (alpha, energy planes)")
    s.set_defaults(plot=plot_atlas_region)
    s = common("walking-fraction", "fraction of starts that walk and survive, over two axes", "walking_fraction.png")
    s.add_argument("file", help="scan.h5 from scan_grid, of any axes")
    s.add_argument("--x", default="alpha", help="the axis across (default alpha)")
    s.add_argument("--y", default="stiffness", help="the axis up (default stiffness)")
    s.set_defaults(plot=plot_walking_fraction)
    s = common("basin", "basin of attraction over (y0, vy0) at one energy and angle", "basin.png")
    s.add_argument("file", help="scan.h5 from scan_grid over y0 (--y0-absolute) and vy0")
    s.add_argument("--fixed-points", help="fixed_points.h5 from find_fixed_points at the scan's energy and angle")
    s.set_defaults(plot=plot_basin)
    s = common("atlas-families", "families of gaits from gait_atlas -o", "atlas_families.png")
    s.add_argument("file", help="atlas file from gait_atlas (families mode) -o")
    s.set_defaults(plot=plot_atlas_families)
    return p


def main(argv=None):
    args = parser().parse_args(argv)
    try:
        if args.dpi < 10 or args.dpi > 1000:
            raise PlotError(f"--dpi must be between 10 and 1000, got {args.dpi}")
        if getattr(args, "detail_steps", 1) < 1:
            raise PlotError(f"--detail-steps must be at least 1, got {args.detail_steps}")
        inputs = [name for name in (args.file, getattr(args, "fixed_points", None)) if name]
        for output, _ in outputs_of(args.output, args.pdf):
            check_output(output, inputs)
        written = save(args.plot(args), args.output, args.dpi, args.pdf)
    except PlotError as e:
        print(f"{PROGRAM}: error: {e}", file=sys.stderr)
        return 1
    except (KeyError, IndexError, ValueError, TypeError, OSError) as e:
        # What the checks above do not foresee in a malformed file (an enumeration value outside
        # its flags, variables of mismatched lengths) still ends in one line, with no figure.
        print(f"{PROGRAM}: error: {args.file}: cannot draw it: {type(e).__name__}: {e}".splitlines()[0],
              file=sys.stderr)
        return 1
    for path in written:
        print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
