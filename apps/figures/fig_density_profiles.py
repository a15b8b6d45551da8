#!/usr/bin/python3
"""Density profiles (the paper's Fig. 2a): area fraction per slab vs height / y_max, one curve per
run, labelled (d, Bo); marker shape by d, line colour by Bo."""
import os
import sys
sys.dont_write_bytecode = True  # keep the source tree free of __pycache__

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import common  # noqa: E402
import run_schema as rs  # noqa: E402
from common import np, plt  # noqa: E402

MARKERS = "osv^D<>ph*"


def make(runs, out):
    colours = common.bo_colours(runs)
    ds = sorted({r.d for r in runs})
    many_seeds = len(runs) != len({(r.d, r.bo) for r in runs})
    fig, ax = plt.subplots(figsize=(6.0, 4.5))
    for run in sorted(runs, key=lambda r: (r.d, r.bo, r.seed)):
        h = run.dataset(rs.DENSITY_HEIGHT)
        phi = run.dataset(rs.DENSITY_FRACTION)
        ok = np.isfinite(h) & np.isfinite(phi)
        ax.plot(h[ok], phi[ok], marker=MARKERS[ds.index(run.d) % len(MARKERS)], ms=4,
                color=colours[run.bo], lw=1, label=run.label(seed=many_seeds))
    ax.set_xlabel(r"height $y / y_{max}$")
    ax.set_ylabel("area fraction")
    ax.set_xlim(0, 1.05)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, ncol=2 if len(runs) > 6 else 1)
    common.save(fig, out)


if __name__ == "__main__":
    common.main(make, __doc__)
