#!/usr/bin/python3
"""Orientation distributions f(theta), theta from the horizontal in [0, pi) (the paper's Fig. 3):
one panel per d, one curve per Bo (the mean over seeds when there are several)."""
import os
import sys
sys.dont_write_bytecode = True  # keep the source tree free of __pycache__

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import common  # noqa: E402
import run_schema as rs  # noqa: E402
from common import np, plt  # noqa: E402


def plot_group(ax, same, colour, label, x_name, y_name, x_scale=1.0):
    """Draw one (d, Bo) group: the seed mean if the bins agree, else one curve per seed."""
    mean = common.mean_curve(same, x_name, y_name)
    if mean is not None:
        x, y, std, count = mean
        ok = np.isfinite(x) & np.isfinite(y)
        ax.plot(x[ok] * x_scale, y[ok], "-o", ms=3, color=colour,
                label=label + common.seeds_note(same))
        if len(same) > 1:
            band = ok & np.isfinite(std)
            ax.fill_between(x[band] * x_scale, (y - std)[band], (y + std)[band], color=colour,
                            alpha=0.2, lw=0)
        return
    for i, r in enumerate(same):
        x, y = r.dataset(x_name), r.dataset(y_name)
        ok = np.isfinite(x) & np.isfinite(y)
        ax.plot(x[ok] * x_scale, y[ok], "-o", ms=3, color=colour,
                label=f"{label}, seed {r.seed}", alpha=0.8)


def make_panels(runs, out, x_name, y_name, x_scale, style):
    """One panel per d, one plot_group per Bo; x_scale(d) scales the x values, style(ax) sets the
    panel's labels and limits."""
    colours = common.bo_colours(runs)
    by_d = common.group_by(runs, lambda r: r.d)
    fig, axes = common.panel_grid(len(by_d))
    for ax, (d, group) in zip(axes, by_d.items()):
        for bo, same in common.group_by(group, lambda r: r.bo).items():
            plot_group(ax, same, colours[bo], f"Bo={common.fmt_bo(bo)}", x_name, y_name, x_scale=x_scale(d))
        ax.set_title(f"d={common.fmt_num(d)}")
        style(ax)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    common.save(fig, out)


def style(ax):
    ax.set_xlabel(r"$\theta$ (degrees from the horizontal)")
    ax.set_ylabel(r"$f(\theta)$ (1/rad)")
    ax.set_xlim(0, 180)
    ax.set_xticks([0, 45, 90, 135, 180])
    ax.set_ylim(bottom=0)


def make(runs, out):
    make_panels(runs, out, rs.ORIENTATION_THETA, rs.ORIENTATION_DENSITY, lambda d: 180.0 / np.pi, style)


if __name__ == "__main__":
    common.main(make, __doc__)
