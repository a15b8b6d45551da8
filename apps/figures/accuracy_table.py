"""Error against run time on the paper's measures: per Bond number and integration setting
(integrator, dt), each measure's mean ± sd over seeds, its difference from the reference
setting with Welch's t-test, and the mean wall time per run; markdown on stdout.

usage: /usr/bin/python3 apps/figures/accuracy_table.py RUN.h5 [RUN.h5 ...]

The reference is Gear at the smallest dt among the runs. A difference is marked "differs" when
Welch's two-sided p < 0.05; with 3 seeds against 3 that detects differences of about 3-4 times
the pooled standard error, so "no difference found" is not "equal". Measures as in
claims_table.py (bulk fraction, profile spread, f flat, f standing, Q near r = d, principal
stress within 30 degrees of vertical).
"""
import math
import sys

sys.dont_write_bytecode = True
import h5py  # noqa: E402
import numpy as np  # noqa: E402

import claims_table  # noqa: E402
import common  # noqa: E402
import run_schema as rs  # noqa: E402

MEASURES = [("phi", "bulk phi"), ("profile_spread", "profile sd/mean"), ("f_flat", "f flat"),
            ("f_stand", "f standing"), ("q_near_d", "Q near r=d"), ("p_vertical", "P(phi) vertical")]


def _betacf(a, b, x):
    """Continued fraction of the regularized incomplete beta function (Lentz's method)."""
    tiny = 1e-300
    c, d = 1.0, 1.0 - (a + b) * x / (a + 1.0)
    d = 1.0 / (d if abs(d) > tiny else tiny)
    h = d
    for m in range(1, 300):
        for num in (m * (b - m) * x / ((a + 2 * m - 1) * (a + 2 * m)),
                    -(a + m) * (a + b + m) * x / ((a + 2 * m) * (a + 2 * m + 1))):
            d = 1.0 + num * d
            d = 1.0 / (d if abs(d) > tiny else tiny)
            c = 1.0 + num / c
            c = c if abs(c) > tiny else tiny
            h *= d * c
        if abs(d * c - 1.0) < 1e-14:
            break
    return h


def incomplete_beta(a, b, x):
    """I_x(a, b), the regularized incomplete beta function."""
    if x <= 0.0:
        return 0.0
    if x >= 1.0:
        return 1.0
    front = math.exp(math.lgamma(a + b) - math.lgamma(a) - math.lgamma(b) + a * math.log(x) + b * math.log(1.0 - x))
    if x < (a + 1.0) / (a + b + 2.0):
        return front * _betacf(a, b, x) / a
    return 1.0 - front * _betacf(b, a, 1.0 - x) / b


def welch(x, y):
    """(t, two-sided p) of Welch's t-test; NaN when either sample has fewer than 2 values or no spread."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    x, y = x[np.isfinite(x)], y[np.isfinite(y)]
    if x.size < 2 or y.size < 2:
        return math.nan, math.nan
    vx, vy = x.var(ddof=1) / x.size, y.var(ddof=1) / y.size
    if vx + vy == 0.0:
        return math.nan, math.nan
    t = (x.mean() - y.mean()) / math.sqrt(vx + vy)
    dof = (vx + vy) ** 2 / (vx ** 2 / (x.size - 1) + vy ** 2 / (y.size - 1))
    p = incomplete_beta(0.5 * dof, 0.5, dof / (dof + t * t))
    return t, p


def setting(run):
    integrator = str(run.scene.get("integration.integrator", "gear"))
    dt = float(run.scene.get("integration.dt", 5e-6))
    return integrator, dt


def wall_seconds(run):
    with h5py.File(run.path, "r") as f:
        final = f.get(rs.FINAL)
        return float(final.attrs.get(rs.WALL_SECONDS, math.nan)) if final is not None else math.nan


def main(argv):
    runs = common.table_runs(argv, __doc__)
    if isinstance(runs, int):
        return runs
    groups = {}
    for run in runs:
        m = claims_table.measures(run)
        m["wall"] = wall_seconds(run)
        groups.setdefault((run.bo, setting(run)), []).append(m)
    gear_dts = [dt for (_, (integ, dt)) in groups if integ == "gear"]
    if not gear_dts:
        print("error: no Gear runs, so no reference setting", file=sys.stderr)
        return 1
    ref_dt = min(gear_dts)
    cols = ["Bo", "integrator", "dt", "seeds"] + [label for _, label in MEASURES] + ["wall s per run", "differs from the reference (p < 0.05)"]
    common.print_table_header(cols)
    # Per Bo: the reference first, then Gear and Verlet by rising dt.
    order = lambda kv: (kv[0][0], kv[0][1] != ("gear", ref_dt), kv[0][1][0] != "gear", kv[0][1][1])  # noqa: E731
    for (bo, (integ, dt)), g in sorted(groups.items(), key=order):
        ref = groups.get((bo, ("gear", ref_dt)))
        row = [common.plain_bo(bo), integ, f"{dt:g}", str(len(g))]
        differs = []
        for key, label in MEASURES:
            cell = common.mean_sd([m[key] for m in g])
            if ref is not None and (integ, dt) != ("gear", ref_dt):
                t, p = welch([m[key] for m in g], [m[key] for m in ref])
                if math.isfinite(p):
                    cell += f" (p = {p:.2g})"
                    if p < 0.05:
                        differs.append(label)
            row.append(cell)
        row.append(common.mean_sd([m["wall"] for m in g]))
        if (integ, dt) == ("gear", ref_dt):
            row.append("(reference)")
        elif ref is None:
            row.append("no reference at this Bo")
        else:
            row.append(", ".join(differs) if differs else "none found")
        print("| " + " | ".join(row) + " |")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
