#!/usr/bin/python3
"""Final packings like the paper's Figure 1: one panel per run, rods to scale as spheropolygons
(a segment of length d-1 swept by a disk of diameter 1), coloured by orientation theta in [0, pi)
(cyclic hue), walls in grey. Needs only /scene and /final (works before `rods analyze`)."""
import os
import sys
sys.dont_write_bytecode = True  # keep the source tree free of __pycache__

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import common  # noqa: E402
from common import np, plt  # noqa: E402
from matplotlib.collections import PolyCollection  # noqa: E402

CAP_POINTS = 8  # vertices per semicircular cap


def stadiums(p0, p1, radius, cap_points=CAP_POINTS):
    """Polygons (n, 2*cap_points, 2) of segments p0 -> p1 (n x 2) swept by disks of radius (n)."""
    p0, p1 = np.asarray(p0, float), np.asarray(p1, float)
    radius = np.broadcast_to(np.asarray(radius, float), (len(p0),))
    axis = p1 - p0
    length = np.hypot(axis[:, 0], axis[:, 1])
    angle = np.where(length > 0, np.arctan2(axis[:, 1], axis[:, 0]), 0.0)
    half = np.linspace(-np.pi / 2, np.pi / 2, cap_points)
    phis = np.concatenate([half, half + np.pi])              # cap at p1, then cap at p0
    along = np.concatenate([np.ones(cap_points), np.zeros(cap_points)])  # 1: p1 end, 0: p0 end
    a = angle[:, None] + phis[None, :]
    x = p0[:, 0:1] + along[None, :] * axis[:, 0:1] + radius[:, None] * np.cos(a)
    y = p0[:, 1:2] + along[None, :] * axis[:, 1:2] + radius[:, None] * np.sin(a)
    return np.stack([x, y], axis=-1)


def draw_run(ax, run, cmap, seed=False):
    fin = run.final
    pos = np.asarray(fin["position"], float).reshape(-1, 2)
    theta = np.asarray(fin["theta"], float).reshape(-1)
    d = np.asarray(fin.get("aspect_ratio", np.full(len(pos), run.d)), float).reshape(-1)
    half = 0.5 * (d - 1.0)
    u = np.stack([np.cos(theta), np.sin(theta)], axis=1)
    polys = stadiums(pos - half[:, None] * u, pos + half[:, None] * u, 0.5)
    hue = np.mod(theta, np.pi) / np.pi
    ax.add_collection(PolyCollection(polys, facecolors=cmap(hue), edgecolors="k",
                                     linewidths=0.15))
    if len(pos):
        xlo, xhi = pos[:, 0].min() - d.max(), pos[:, 0].max() + d.max()
        ylo, yhi = pos[:, 1].min() - d.max(), pos[:, 1].max() + d.max()
    else:
        xlo, xhi, ylo, yhi = 0.0, 1.0, 0.0, 1.0
    if "walls" in fin and len(fin["walls"]):
        ends = fin["walls"]
        r = fin["wall_radius"]
        ax.add_collection(PolyCollection(stadiums(ends[:, 0:2], ends[:, 2:4], r),
                                         facecolors="0.55", edgecolors="0.3", linewidths=0.3))
        xlo = min(xlo, np.min(ends[:, [0, 2]]) - r.max())
        xhi = max(xhi, np.max(ends[:, [0, 2]]) + r.max())
        ylo = min(ylo, np.min(ends[:, [1, 3]]) - r.max())
        # Walls may be much taller than the deposit: show the deposit plus a margin only.
    ax.set_xlim(xlo, xhi)
    ax.set_ylim(ylo, yhi)
    ax.set_aspect("equal")
    ax.set_title(f"{run.label(seed=seed)}  ({len(pos)} rods)", fontsize=10)
    ax.set_xlabel("x / w")
    ax.set_ylabel("y / w")


def make(runs, out):
    cmap = plt.get_cmap("hsv")
    runs = sorted(runs, key=lambda r: (r.bo, r.d, r.seed))
    # Panel size follows the packings' shape (tall narrow boxes get tall panels).
    aspects = []
    for r in runs:
        p = np.asarray(r.final["position"], float).reshape(-1, 2)
        if len(p) > 1 and np.ptp(p[:, 0]) > 0:
            aspects.append(np.clip(np.ptp(p[:, 1]) / np.ptp(p[:, 0]), 0.15, 4.0))
    aspect = float(np.median(aspects)) if aspects else 1.0
    many_seeds = len(runs) != len({(r.d, r.bo) for r in runs})
    fig, axes = common.panel_grid(len(runs), ncols_max=4, size=(4.0, 4.0 * aspect + 0.8),
                                  layout="constrained")
    for ax, run in zip(axes, runs):
        draw_run(ax, run, cmap, seed=many_seeds)
    sm = plt.cm.ScalarMappable(cmap=cmap, norm=plt.Normalize(0, 180))
    fig.colorbar(sm, ax=axes, label=r"orientation $\theta$ (degrees)", shrink=0.8,
                 ticks=[0, 45, 90, 135, 180])
    common.save(fig, out, tight=False)


if __name__ == "__main__":
    common.main(make, __doc__, need_analysis=False, need_final=True)
