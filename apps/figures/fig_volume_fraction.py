#!/usr/bin/python3
"""Global (bulk) area fraction vs aspect ratio d (the paper's Fig. 2b): one line per Bo, the mean
over runs with the same (d, Bo); error bars: standard deviation over seeds where there are
several."""
import os
import sys
sys.dont_write_bytecode = True  # keep the source tree free of __pycache__

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import common  # noqa: E402
from common import np, plt  # noqa: E402


def make(runs, out):
    colours = common.bo_colours(runs)
    fig, ax = plt.subplots(figsize=(5.5, 4.2))
    for bo, group in common.group_by(runs, lambda r: r.bo).items():
        ds, means, errs, counts = [], [], [], []
        for d, same in common.group_by(group, lambda r: r.d).items():
            values = np.array([float(r.value("bulk_fraction", default=np.nan)) for r in same])
            values = values[np.isfinite(values)]
            if not len(values):
                continue
            ds.append(d)
            means.append(values.mean())
            errs.append(values.std(ddof=1) if len(values) > 1 else 0.0)
            counts.append(len(values))
        if not ds:
            continue
        note = f" (up to {max(counts)} seeds)" if max(counts) > 1 else ""
        ax.errorbar(ds, means, yerr=errs if max(counts) > 1 else None, marker="o", capsize=3,
                    color=colours[bo], label=f"Bo={common.fmt_bo(bo)}{note}")
    ax.set_xlabel("aspect ratio d")
    ax.set_ylabel("bulk area fraction")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=9)
    common.save(fig, out)


if __name__ == "__main__":
    common.main(make, __doc__)
