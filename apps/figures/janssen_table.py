"""Janssen's picture checked against the walls, per (d, Bo, N), averaged over seeds, as a markdown
table on stdout (docs/analysis.md, "Load profile"; runs analysed by rods >= 0.5.0).

usage: /usr/bin/python3 apps/figures/janssen_table.py RUN.h5 [RUN.h5 ...]

Columns: N, seeds; the deposit depth y_max / W; at the deepest load line: the load T/W, the
weight above G/W and the share of that weight the walls carry, S/G; the Janssen fit of T/W
(sigma_m in rho g W, h_s/W, fits converged); over the lower half of the deposit: the mean side-wall
normal stress sigma_w, Janssen's ratio K = sigma_w / (T/W) and the mobilised wall friction
mu_w = tau_w / sigma_w (the sums over the bands), and Janssen's prediction h_s/W = 1 / (2 mu_w K),
given only where both are positive.
"""
import math
import sys

sys.dont_write_bytecode = True
import numpy as np  # noqa: E402

import common  # noqa: E402
import run_schema as rs  # noqa: E402


def measures(run):
    a = run.attrs
    x, t = run.dataset(rs.LOAD_DEPTH), run.dataset(rs.LOAD_VERTICAL_STRESS)
    g, s = run.dataset(rs.LOAD_WEIGHT), run.dataset(rs.LOAD_WALL_SUPPORT)
    xw, sw, tw = run.dataset(rs.WALL_DEPTH), run.dataset(rs.WALL_NORMAL_STRESS), run.dataset(rs.WALL_SHEAR_STRESS)
    m = {"rods": int(a["rods"]), "depth": a["y_max"] / a["box_width"]}
    nan = math.nan
    if x.size:
        m.update(load=t[-1], weight=g[-1], wall_share=s[-1] / g[-1] if g[-1] > 0 else nan)
    else:
        m.update(load=nan, weight=nan, wall_share=nan)
    m["sigma_m"], m["h_s"], m["converged"] = common.janssen_fit(run, rs.JANSSEN_LOAD_PREFIX)
    lower = xw > 0.5 * m["depth"]
    if np.any(lower) and x.size:
        load_at_bands = np.interp(xw[lower], x, t)
        m["sigma_w"] = float(np.mean(sw[lower]))
        mean_load = float(np.mean(load_at_bands))
        m["K"] = m["sigma_w"] / mean_load if mean_load > 0 else nan
        m["mu_w"] = float(np.sum(tw[lower]) / np.sum(sw[lower])) if np.sum(sw[lower]) > 0 else nan
    else:
        m["sigma_w"] = m["K"] = m["mu_w"] = nan
    m["h_s_janssen"] = (1.0 / (2.0 * m["mu_w"] * m["K"])
                        if m["mu_w"] > 0 and m["K"] > 0 else nan)
    return m


def main(argv):
    runs = common.table_runs(argv, __doc__)
    if isinstance(runs, int):
        return runs
    missing = [r.path for r in runs if rs.LOAD_DEPTH not in r.data]
    if missing:
        print(f"error: no /analysis/load in {', '.join(missing)}; rerun `rods analyze RUN --average stored` "
              "(or --average auto for analyses before rods 0.5.0)", file=sys.stderr)
        return 1
    cols = ["d", "Bo", "N", "seeds", "depth y_max/W", "T/W deepest", "G/W deepest", "walls carry S/G",
            "load sigma_m", "load h_s/W", "fits", "sigma_w lower half", "K", "mu_w", "1/(2 mu_w K)"]
    common.print_table_header(cols)
    for (d, bo, _), g in common.table_groups(runs, measures):
        row = [common.fmt_num(d), common.plain_bo(bo), str(g[0]["rods"]), str(len(g))]
        for key in ("depth", "load", "weight", "wall_share", "sigma_m", "h_s"):
            row.append(common.mean_sd([m[key] for m in g]))
        row.append(f"{sum(m['converged'] for m in g)}/{len(g)}")
        for key in ("sigma_w", "K", "mu_w", "h_s_janssen"):
            row.append(common.mean_sd([m[key] for m in g]))
        print("| " + " | ".join(row) + " |")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
