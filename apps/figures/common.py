"""Shared helpers for the figure scripts (apps/figures/fig_*.py).

Each script is called as ``/usr/bin/python3 apps/figures/<name>.py OUT.png RUN.h5 [RUN.h5 ...]``
and reads run files written by ``rods deposit`` and completed by ``rods analyze`` (the
``/analysis`` group, see docs/output.md). Runs are grouped by their attributes (d, Bo, seed).
"""
import math
import os
import sys
sys.dont_write_bytecode = True  # keep the source tree free of __pycache__

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import h5py  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import run_schema as rs  # noqa: E402


class FigureError(Exception):
    """A problem with the inputs; reported as 'error: ...' and exit code 1."""


def _scalar(value):
    """HDF5 attribute -> plain Python value (bytes -> str, 1-element arrays -> scalar)."""
    if isinstance(value, bytes):
        return value.decode()
    if isinstance(value, np.ndarray):
        if value.size == 1:
            return _scalar(value.reshape(-1)[0])
        return value
    if isinstance(value, np.generic):
        return value.item()
    return value


class Run:
    """One run file: its /analysis attributes and datasets (or just /scene and /final), and
    /final's attributes."""

    def __init__(self, path, need_analysis=True, need_final=False):
        self.path = path
        if not os.path.isfile(path):
            raise FigureError(f"{path}: no such file")
        try:
            f = h5py.File(path, "r")
        except OSError as exc:
            raise FigureError(f"{path}: not a readable HDF5 file ({exc})")
        with f:
            self.scene = {k: _scalar(v) for k, v in f[rs.SCENE].attrs.items()} if rs.SCENE in f else {}
            self.final_attrs = {k: _scalar(v) for k, v in f[rs.FINAL].attrs.items()} if rs.FINAL in f else {}
            self.has_analysis = rs.ANALYSIS in f
            if need_analysis and not self.has_analysis:
                raise FigureError(
                    f"{path} has no /analysis group; run `rods analyze {path}` first")
            self.attrs = {}
            self.data = {}
            if self.has_analysis:
                group = f[rs.ANALYSIS]
                self.attrs = {k: _scalar(v) for k, v in group.attrs.items()}

                def visit(name, obj):
                    if isinstance(obj, h5py.Dataset):
                        self.data[name] = np.asarray(obj[()], dtype=float)

                group.visititems(visit)
            self.final = None
            if need_final:
                if rs.FINAL not in f:
                    raise FigureError(f"{path}: no {rs.FINAL} group (the run did not finish)")
                g = f[rs.FINAL]
                self.final = {k: np.asarray(g[k][()]) for k in (rs.POSITION, rs.THETA, rs.ASPECT_RATIO)
                              if k in g}
                if rs.POSITION not in self.final or rs.THETA not in self.final:
                    raise FigureError(f"{path}: {rs.FINAL} lacks {rs.POSITION} or {rs.THETA}")
                walls = f.get(rs.FINAL_WALLS)
                if walls is not None and rs.WALL_ENDPOINTS in walls:
                    ends = np.asarray(walls[rs.WALL_ENDPOINTS][()], dtype=float).reshape(-1, 4)
                    if rs.WALL_RADIUS in walls:
                        radius = np.asarray(walls[rs.WALL_RADIUS][()], dtype=float).reshape(-1)
                    else:
                        radius = np.atleast_1d(_scalar(walls.attrs.get(rs.WALL_RADIUS, 0.5)))
                    self.final["walls"] = ends
                    self.final["wall_radius"] = np.broadcast_to(radius, (len(ends),)).copy()

    # Attributes, with the scene as a fallback (so snapshots work before `rods analyze`).
    def value(self, key, scene_key=None, default=None):
        if key in self.attrs:
            return self.attrs[key]
        if scene_key is not None and scene_key in self.scene:
            return self.scene[scene_key]
        return default

    @property
    def d(self):
        return float(self.value(rs.ANALYSIS_ASPECT_RATIO, "particles.aspect_ratio", float("nan")))

    @property
    def bo(self):
        return float(self.value(rs.ANALYSIS_BOND_NUMBER, "model.bond_number", float("nan")))

    @property
    def seed(self):
        return int(self.value(rs.ANALYSIS_SEED, "run.seed", 0))

    def dataset(self, name):
        """An /analysis dataset (relative name like 'density/height'); FigureError if absent."""
        if name not in self.data:
            raise FigureError(f"{self.path}: {rs.path(rs.ANALYSIS, name)} is missing; rerun `rods analyze {self.path}`")
        return self.data[name]

    def label(self, seed=False):
        text = f"d={fmt_num(self.d)}, Bo={fmt_bo(self.bo)}"
        return text + (f", seed {self.seed}" if seed else "")


def fmt_num(x):
    return f"{x:g}"


def fmt_bo(bo):
    """0 -> '0', 10000 -> '$10^{4}$', 2500 -> '2500'."""
    if bo > 0 and math.isfinite(bo):
        e = math.log10(bo)
        if abs(e - round(e)) < 1e-9:
            return f"$10^{{{int(round(e))}}}$"
    return f"{bo:g}"


def parse_args(argv, doc):
    """OUT.png RUN.h5 [RUN.h5 ...] -> (out, [paths]); prints usage and exits 2 when wrong."""
    if len(argv) < 3 or argv[1] in ("-h", "--help"):
        name = os.path.basename(argv[0])
        print(f"usage: /usr/bin/python3 apps/figures/{name} OUT.png RUN.h5 [RUN.h5 ...]\n{doc}",
              file=sys.stderr)
        sys.exit(0 if len(argv) > 1 and argv[1] in ("-h", "--help") else 2)
    return argv[1], argv[2:]


def load_runs(paths, need_analysis=True, need_final=False):
    return [Run(p, need_analysis=need_analysis, need_final=need_final) for p in paths]


def table_runs(argv, doc):
    """Entry point of the table scripts: the analysed runs named in argv, or an exit code (usage: 2,
    a bad input: 1, reported on stderr)."""
    if len(argv) < 2:
        print(doc, file=sys.stderr)
        return 2
    try:
        return load_runs(argv[1:])
    except FigureError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 1


def table_groups(runs, measures):
    """The table scripts' rows: [((d, Bo, N), [measures(run), ...])] sorted; runs of another N
    are another row."""
    groups = {}
    for run in runs:
        groups.setdefault((run.d, run.bo, int(run.attrs[rs.ANALYSIS_RODS])), []).append(measures(run))
    return sorted(groups.items())


def plain_bo(bo):
    """A Bond number for a table: 0, 1e4, 2.5e3."""
    return "0" if bo == 0 else f"{bo:.0e}".replace("e+0", "e").replace("e+", "e")


def mean_sd(values):
    """'mean ± sample sd' of the finite values (just the mean for one; 'n/a' for none)."""
    v = np.array([x for x in values if np.isfinite(x)], dtype=float)
    if v.size == 0:
        return "n/a"
    if v.size == 1:
        return f"{v[0]:.3g}"
    return f"{v.mean():.3g} ± {v.std(ddof=1):.2g}"


def janssen_fit(run, prefix):
    """A run's Janssen fit (prefix rs.JANSSEN_PREFIX: the RVE pressure's, rs.JANSSEN_LOAD_PREFIX:
    the vertical load's) as (sigma_m, h_s, converged); NaN unless it converged (or when the
    analysis predates it)."""
    conv = bool(run.attrs.get(prefix + rs.FIT_CONVERGED, 0))
    if not conv:
        return math.nan, math.nan, False
    return run.attrs[prefix + rs.FIT_SIGMA_M], run.attrs[prefix + rs.FIT_HS], True


def fit_label(run, prefix):
    """(converged, legend text) of a run's Janssen fit (prefix as in janssen_fit)."""
    sm, hs, converged = janssen_fit(run, prefix)
    if not (converged and np.isfinite(sm) and np.isfinite(hs)):
        return False, "fit did not converge"
    sme, hse = run.attrs.get(prefix + rs.FIT_SIGMA_M_ERROR, np.nan), run.attrs.get(prefix + rs.FIT_HS_ERROR, np.nan)
    return True, rf"$\sigma_m$={sm:.3g}$\pm${sme:.2g}, $h_s/W$={hs:.3g}$\pm${hse:.2g}"


def print_table_header(cols):
    print("| " + " | ".join(cols) + " |")
    print("|" + "---|" * len(cols))


def main(make, doc, need_analysis=True, need_final=False):
    """Standard entry point: parse arguments, load runs, call make(runs, out), report errors."""
    out, paths = parse_args(sys.argv, doc)
    try:
        runs = load_runs(paths, need_analysis=need_analysis, need_final=need_final)
        make(runs, out)
    except FigureError as exc:
        print(f"error: {exc}", file=sys.stderr)
        sys.exit(1)
    print(f"wrote {out}")


def bo_colours(runs):
    """One colour per bond number, the same in every panel (sorted, tab10)."""
    cmap = plt.get_cmap("tab10")
    return {bo: cmap(i % 10) for i, bo in enumerate(sorted({r.bo for r in runs}))}


def group_by(runs, key):
    """dict key(run) -> [runs], keys sorted."""
    groups = {}
    for r in runs:
        groups.setdefault(key(r), []).append(r)
    return dict(sorted(groups.items()))


def panel_grid(n, ncols_max=3, size=(4.2, 3.4), layout=None, **subplot_kw):
    """A figure with n panels (axes list of length n, extra axes hidden)."""
    ncols = min(n, ncols_max)
    nrows = int(math.ceil(n / ncols))
    fig, axes = plt.subplots(nrows, ncols, figsize=(size[0] * ncols, size[1] * nrows),
                             squeeze=False, subplot_kw=subplot_kw or None, layout=layout)
    axes = list(axes.reshape(-1))
    for ax in axes[n:]:
        ax.set_visible(False)
    return fig, axes[:n]


def mean_curve(runs, x_name, y_name):
    """Average y over runs (seeds) when all share the same x bins; else None.

    Returns (x, mean, std, count) with NaN-aware statistics (std is NaN where count < 2).
    """
    xs = [r.dataset(x_name) for r in runs]
    ys = [r.dataset(y_name) for r in runs]
    if any(x.shape != xs[0].shape or y.shape != x.shape for x, y in zip(xs, ys)):
        return None
    if any(not np.allclose(x, xs[0], equal_nan=True) for x in xs):
        return None
    stack = np.vstack(ys)
    count = np.sum(np.isfinite(stack), axis=0)
    with np.errstate(invalid="ignore", divide="ignore"):
        total = np.nansum(stack, axis=0)
        mean = np.where(count > 0, total / np.maximum(count, 1), np.nan)
        dev = np.where(np.isfinite(stack), stack - mean, 0.0)
        std = np.where(count > 1, np.sqrt(np.sum(dev ** 2, axis=0) / np.maximum(count - 1, 1)),
                       np.nan)
    return xs[0], mean, std, count


def seeds_note(runs):
    n = len(runs)
    return f" ({n} seeds)" if n > 1 else ""


def save(fig, out, tight=True):
    directory = os.path.dirname(os.path.abspath(out))
    os.makedirs(directory, exist_ok=True)
    if tight:
        fig.tight_layout()
    fig.savefig(out, dpi=130, bbox_inches="tight" if not tight else None)
    plt.close(fig)
    # A packing of thousands of antialiased rods makes a PNG of several MB; 256 colours keep the
    # picture and cut the file several times (docs keep such figures in git).
    if os.path.getsize(out) > 1_000_000:
        from PIL import Image
        with Image.open(out) as im:
            rgb = im.convert("RGB")
        rgb.quantize(256).save(out, optimize=True)
        # Still large (a tall grid of packings): fewer pixels, in proportion, to about 1.2 MB.
        size = os.path.getsize(out)
        if size > 1_500_000:
            scale = (1_200_000 / size) ** 0.5
            shape = (max(1, int(rgb.width * scale)), max(1, int(rgb.height * scale)))
            rgb.resize(shape, Image.LANCZOS).quantize(256).save(out, optimize=True)
