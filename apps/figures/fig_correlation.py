#!/usr/bin/python3
"""Orientation correlation Q(r) = <cos 2(theta_i - theta_j)> vs centre distance r / d (the paper's
Fig. 4): one panel per d, one curve per Bo (seed mean). Bins without pairs (NaN) are skipped."""
import os
import sys
sys.dont_write_bytecode = True  # keep the source tree free of __pycache__

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import common  # noqa: E402
import run_schema as rs  # noqa: E402
from fig_orientation import make_panels  # noqa: E402


def style(ax):
    ax.axhline(0, color="k", lw=0.6)
    ax.set_xlabel("r / d")
    ax.set_ylabel("Q(r)")
    ax.set_xlim(left=0)


def make(runs, out):
    make_panels(runs, out, rs.CORRELATION_R, rs.CORRELATION_Q, lambda d: 1.0 / d, style)


if __name__ == "__main__":
    common.main(make, __doc__)
