#!/usr/bin/python3
"""Pressure (trace of the mean stress in 5d x 5d RVE rows, units rho g W) vs depth x = h / W with
the fitted Janssen curve sigma_m (1 - exp(-x / h_s)) (the paper's Fig. 6): one panel per d, one
colour per Bo; runs whose fit did not converge show their points only."""
import os
import sys
sys.dont_write_bytecode = True  # keep the source tree free of __pycache__

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import common  # noqa: E402
import run_schema as rs  # noqa: E402
from common import np, plt  # noqa: E402

MARKERS = "os^vD<>ph*"


def make(runs, out):
    colours = common.bo_colours(runs)
    by_d = common.group_by(runs, lambda r: r.d)
    fig, axes = common.panel_grid(len(by_d), ncols_max=2, size=(5.6, 4.4))
    for ax, (d, group) in zip(axes, by_d.items()):
        xmax = 0.0
        for bo, same in common.group_by(group, lambda r: r.bo).items():
            for i, run in enumerate(sorted(same, key=lambda r: r.seed)):
                x = run.dataset(rs.PRESSURE_DEPTH)
                p = run.dataset(rs.PRESSURE_PRESSURE)
                ok = np.isfinite(x) & np.isfinite(p)
                if ok.any():
                    xmax = max(xmax, float(x[ok].max()))
                converged, text = common.fit_label(run, rs.JANSSEN_PREFIX)
                name = f"Bo={common.fmt_bo(bo)}" + (f", seed {run.seed}" if len(same) > 1 else "")
                ax.plot(x[ok], p[ok], MARKERS[i % len(MARKERS)], ms=4, color=colours[bo],
                        mfc="none", label=f"{name}: {text}")
                if converged:
                    sm, hs = run.attrs[rs.JANSSEN_PREFIX + rs.FIT_SIGMA_M], run.attrs[rs.JANSSEN_PREFIX + rs.FIT_HS]
                    xs = np.linspace(0, max(float(x[ok].max()) if ok.any() else 1.0, 1e-9), 200)
                    ax.plot(xs, sm * (1 - np.exp(-xs / hs)), "-", color=colours[bo], lw=1.2)
        ax.set_title(f"d={common.fmt_num(d)}")
        ax.set_xlabel("depth x = h / W")
        ax.set_ylabel(r"pressure / ($\rho g W$)")
        ax.set_xlim(0, xmax * 1.05 if xmax > 0 else 1)
        ax.set_ylim(bottom=0)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc="lower right",
                  title=r"points: RVE rows; lines: $\sigma_m(1-e^{-x/h_s})$", title_fontsize=7)
    common.save(fig, out)


if __name__ == "__main__":
    common.main(make, __doc__)
