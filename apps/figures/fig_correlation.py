#!/usr/bin/python3
"""Orientation correlation Q(r) = <cos 2(theta_i - theta_j)> vs centre distance r / d (the paper's
Fig. 4): one panel per d, one curve per Bo (seed mean). Bins without pairs (NaN) are skipped."""
import os
import sys
sys.dont_write_bytecode = True  # keep the source tree free of __pycache__

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import common  # noqa: E402
import run_schema as rs  # noqa: E402
from common import np, plt  # noqa: E402
from fig_orientation import plot_group  # noqa: E402


def make(runs, out):
    colours = common.bo_colours(runs)
    by_d = common.group_by(runs, lambda r: r.d)
    fig, axes = common.panel_grid(len(by_d))
    for ax, (d, group) in zip(axes, by_d.items()):
        for bo, same in common.group_by(group, lambda r: r.bo).items():
            plot_group(ax, same, colours[bo], f"Bo={common.fmt_bo(bo)}",
                       rs.CORRELATION_R, rs.CORRELATION_Q, x_scale=1.0 / d)
        ax.axhline(0, color="k", lw=0.6)
        ax.set_title(f"d={common.fmt_num(d)}")
        ax.set_xlabel("r / d")
        ax.set_ylabel("Q(r)")
        ax.set_xlim(left=0)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    common.save(fig, out)


if __name__ == "__main__":
    common.main(make, __doc__)
