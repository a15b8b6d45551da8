#!/usr/bin/python3
"""Polar distributions P(phi) of the principal direction (larger eigenvalue) of the per-particle
stress (the paper's Fig. 5): one rose per run, phi in [0, pi) mirrored onto [pi, 2 pi)."""
import os
import sys
sys.dont_write_bytecode = True  # keep the source tree free of __pycache__

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import common  # noqa: E402
import run_schema as rs  # noqa: E402
from common import np, plt  # noqa: E402


def make(runs, out):
    colours = common.bo_colours(runs)
    runs = sorted(runs, key=lambda r: (r.d, r.bo, r.seed))
    many_seeds = len(runs) != len({(r.d, r.bo) for r in runs})
    fig, axes = common.panel_grid(len(runs), ncols_max=4, size=(3.6, 3.8), projection="polar")
    # One radial scale for every rose, so that the panels compare.
    peaks = [np.nanmax(r.dataset(rs.PRINCIPAL_DENSITY)) for r in runs
             if np.isfinite(r.dataset(rs.PRINCIPAL_DENSITY)).any()]
    rmax = 1.05 * max(peaks + [1 / np.pi])
    for ax, run in zip(axes, runs):
        phi = run.dataset(rs.PRINCIPAL_PHI)
        p = run.dataset(rs.PRINCIPAL_DENSITY)
        ok = np.isfinite(phi) & np.isfinite(p)
        phi, p = phi[ok], p[ok]
        if len(phi):
            width = np.pi / len(phi)
            both = np.concatenate([phi, phi + np.pi])
            ax.bar(both, np.concatenate([p, p]), width=width, color=colours[run.bo], alpha=0.6,
                   edgecolor="k", linewidth=0.3)
            # The isotropic reference: P = 1/pi.
            ring = np.linspace(0, 2 * np.pi, 200)
            ax.plot(ring, np.full_like(ring, 1 / np.pi), "k--", lw=0.7)
        else:
            ax.text(0.5, 0.5, "no stressed particles", transform=ax.transAxes, ha="center")
        ax.set_title(run.label(seed=many_seeds), fontsize=10)
        ax.set_ylim(0, rmax)
        ax.set_yticklabels([])
    common.save(fig, out)


if __name__ == "__main__":
    common.main(make, __doc__)
