"""The measures behind the paper's six claims (model.md), per (d, Bo, N), averaged over seeds,
as a markdown table on stdout.

usage: /usr/bin/python3 apps/figures/claims_table.py RUN.h5 [RUN.h5 ...]

Columns: N (rods per run), seeds; bulk area fraction (claim 1); the spread of the slab area
fractions between 0.1 and 0.9 of the height, sd / mean (claim 2, "roughly uniform"); f(theta)
averaged within 15 degrees of flat (0, pi) and of standing (pi/2), in units of the isotropic
1/pi, and the angle of the largest bin from the horizontal (claim 3); Q(r) at its first maximum and the maximum of Q within 0.7 d < r < 1.3 d (claim 4);
the share of principal stress directions within 30 degrees of vertical, 1/3 if isotropic
(claim 5); the Janssen sigma_m (rho g W) and h_s/W with the fits that converged (claim 6).
"""
import math
import sys

sys.dont_write_bytecode = True
import numpy as np  # noqa: E402

import common  # noqa: E402
import run_schema as rs  # noqa: E402


def measures(run):
    m = {}
    m["phi"] = run.attrs[rs.ANALYSIS_BULK_FRACTION]
    h, frac = run.dataset(rs.DENSITY_HEIGHT), run.dataset(rs.DENSITY_FRACTION)
    inner = frac[(h > 0.1) & (h < 0.9)]
    m["profile_spread"] = float(np.std(inner) / np.mean(inner)) if inner.size and np.mean(inner) > 0 else math.nan
    th, f = run.dataset(rs.ORIENTATION_THETA), run.dataset(rs.ORIENTATION_DENSITY)
    flat = (th < math.radians(15)) | (th > math.pi - math.radians(15))
    stand = abs(th - math.pi / 2) < math.radians(15)
    m["f_flat"] = float(np.mean(f[flat])) * math.pi  # in units of the isotropic 1/pi
    m["f_stand"] = float(np.mean(f[stand])) * math.pi
    peak = math.degrees(float(th[int(np.argmax(f))]))
    m["theta_peak"] = min(peak, 180.0 - peak)  # from the horizontal: 5 and 175 degrees are alike
    r, q = run.dataset(rs.CORRELATION_R), run.dataset(rs.CORRELATION_Q)
    ok = np.isfinite(q)
    m["q_first"] = float(np.nanmax(q[ok & (r < 1.5)])) if np.any(ok & (r < 1.5)) else math.nan
    d = run.d
    near_d = ok & (r > 0.7 * d) & (r < 1.3 * d)
    m["q_near_d"] = float(np.max(q[near_d])) if np.any(near_d) else math.nan
    phi, p = run.dataset(rs.PRINCIPAL_PHI), run.dataset(rs.PRINCIPAL_DENSITY)
    vertical = abs(phi - math.pi / 2) < math.radians(30)
    width = phi[1] - phi[0] if phi.size > 1 else math.pi
    m["p_vertical"] = float(np.sum(p[vertical]) * width)
    m["sigma_m"], m["h_s"], m["converged"] = common.janssen_fit(run, rs.JANSSEN_PREFIX)
    m["rods"] = int(run.attrs[rs.ANALYSIS_RODS])
    return m


def main(argv):
    runs = common.table_runs(argv, __doc__)
    if isinstance(runs, int):
        return runs
    cols = ["d", "Bo", "N", "seeds", "bulk phi", "profile sd/mean", "f flat", "f standing",
            "f peak (deg from flat)", "Q first max", "Q max near r=d", "P(phi) vertical", "sigma_m", "h_s/W", "fits"]
    common.print_table_header(cols)
    for (d, bo, _), g in common.table_groups(runs, measures):
        row = [common.fmt_num(d), common.plain_bo(bo), str(g[0]["rods"]), str(len(g))]
        for key in ("phi", "profile_spread", "f_flat", "f_stand", "theta_peak", "q_first", "q_near_d",
                    "p_vertical", "sigma_m", "h_s"):
            row.append(common.mean_sd([m[key] for m in g]))
        row.append(f"{sum(m['converged'] for m in g)}/{len(g)}")
        print("| " + " | ".join(row) + " |")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
