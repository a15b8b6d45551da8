#!/usr/bin/python3
"""Vertical load and wall stresses against depth (beyond the paper; docs/analysis.md, "Load
profile"). Left, per d: the mean vertical stress T/W carried across horizontal lines (points),
the weight above per width (dashed: what the lines would carry without wall support) and the
Janssen fit of T/W (solid). Right: the mean normal stress on the side walls per band
(compression positive; cohesive walls can pull; symmetric log scale, linear within +-0.05). Units rho g W, depth x = h / W; one colour per Bo."""
import os
import sys
sys.dont_write_bytecode = True  # keep the source tree free of __pycache__

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import common  # noqa: E402
import run_schema as rs  # noqa: E402
from common import np, plt  # noqa: E402

MARKERS = "os^vD<>ph*"


def make(runs, out):
    with_load = [r for r in runs if rs.LOAD_DEPTH in r.data]
    if not with_load:
        raise common.FigureError("no run has /analysis/load (analyses before rods 0.5.0); rerun "
                                 "`rods analyze RUN --average stored` or `--average auto`")
    colours = common.bo_colours(with_load)
    by_d = common.group_by(with_load, lambda r: r.d)
    fig, axes = plt.subplots(len(by_d), 2, figsize=(11.2, 4.4 * len(by_d)), squeeze=False)
    for (load_ax, wall_ax), (d, group) in zip(axes, by_d.items()):
        for bo, same in common.group_by(group, lambda r: r.bo).items():
            for i, run in enumerate(sorted(same, key=lambda r: r.seed)):
                name = f"Bo={common.fmt_bo(bo)}" + (f", seed {run.seed}" if len(same) > 1 else "")
                x, t = run.dataset(rs.LOAD_DEPTH), run.dataset(rs.LOAD_VERTICAL_STRESS)
                converged, text = common.fit_label(run, rs.JANSSEN_LOAD_PREFIX)
                load_ax.plot(x, t, MARKERS[i % len(MARKERS)], ms=3.5, mfc="none", color=colours[bo],
                             label=f"{name}: {text}")
                load_ax.plot(x, run.dataset(rs.LOAD_WEIGHT), "--", lw=0.9, color=colours[bo])
                if converged and len(x):
                    sm, hs = run.attrs[rs.JANSSEN_LOAD_PREFIX + rs.FIT_SIGMA_M], run.attrs[rs.JANSSEN_LOAD_PREFIX + rs.FIT_HS]
                    xs = np.linspace(0, float(np.max(x)), 200)
                    load_ax.plot(xs, sm * (1 - np.exp(-xs / hs)), "-", lw=1.2, color=colours[bo])
                xw, sw = run.dataset(rs.WALL_DEPTH), run.dataset(rs.WALL_NORMAL_STRESS)
                keep = np.isfinite(sw)
                wall_ax.plot(xw[keep], sw[keep], MARKERS[i % len(MARKERS)] + "-", ms=3, lw=0.6,
                             mfc="none", color=colours[bo], label=name)
        load_ax.axhline(0, color="k", lw=0.5)
        load_ax.set_title(f"d={common.fmt_num(d)}: vertical load across lines")
        load_ax.set_xlabel("depth x = h / W")
        load_ax.set_ylabel(r"$T/W$ / ($\rho g W$)")
        load_ax.grid(alpha=0.3)
        load_ax.legend(fontsize=7, loc="upper left",
                       title=r"points: $T/W$; dashed: weight above / W; lines: Janssen fit",
                       title_fontsize=7)
        wall_ax.set_yscale("symlog", linthresh=0.05)
        wall_ax.axhline(0, color="k", lw=0.5)
        wall_ax.set_title(f"d={common.fmt_num(d)}: normal stress on the side walls")
        wall_ax.set_xlabel("depth x = h / W")
        wall_ax.set_ylabel(r"$\sigma_w$ / ($\rho g W$)")
        wall_ax.grid(alpha=0.3, which="both")
        wall_ax.legend(fontsize=7, loc="lower right")
    common.save(fig, out)


if __name__ == "__main__":
    common.main(make, __doc__)
