"""A campaign's results per (d, Bo, N), averaged over seeds, as a markdown table: the table of
the campaign's summary.md (`rods campaign` appends it), or on stdout for any analysed runs.

usage: /usr/bin/python3 apps/figures/campaign_table.py [--append OUT.md] RUN.h5 [RUN.h5 ...]

Columns: N (rods per run), seeds; the bulk area fraction; the Janssen fit of the RVE pressure
(sigma_m in rho g W, h_s/W, fits converged) and of the vertical load across lines; the force
balance of the network analysed; how many runs settled.
"""
import math
import sys

sys.dont_write_bytecode = True

import common  # noqa: E402
import run_schema as rs  # noqa: E402

NOTE = (
    "Mean ± sample standard deviation over the seeds. sigma_m and h_s come from the Janssen fit of "
    "each run's `/analysis` (h_s in units of the box width W) and are averaged over the fits that "
    "converged; sigma_m is the RVE pressure's (trace / 2). The load columns fit the vertical load "
    "carried across horizontal lines (sigma_yy, docs/analysis.md), which self-stresses cannot "
    "distort. Bulk area fraction: of the state analysed (the final state time-averaged, or as it is). "
    "Force balance: the median over rods of |sum of contact forces + m g| / m g in the time-averaged "
    "network the stresses were measured on (empty for a network analysed as it is).")

COLUMNS = ["d", "Bo", "N", "seeds", "bulk area fraction", "sigma_m", "h_s/W", "fits", "load sigma_m",
           "load h_s/W", "load fits", "force balance (m g)", "settled"]


def measures(run):
    m = {"rods": int(run.attrs[rs.ANALYSIS_RODS]), "phi": run.attrs[rs.ANALYSIS_BULK_FRACTION]}
    m["sigma_m"], m["h_s"], m["converged"] = common.janssen_fit(run, rs.JANSSEN_PREFIX)
    m["load_sigma_m"], m["load_h_s"], m["load_converged"] = common.janssen_fit(run, rs.JANSSEN_LOAD_PREFIX)
    averaged = run.attrs.get(rs.ANALYSIS_AVERAGE_SECONDS, 0) > 0
    m["residual"] = run.attrs.get(rs.ANALYSIS_FORCE_RESIDUAL_MEDIAN, math.nan) if averaged else math.nan
    m["settled"] = bool(run.final_attrs.get(rs.SETTLED, 1))  # not recorded before rods 0.6.0: settled
    return m


def table_lines(runs):
    lines = ["| " + " | ".join(COLUMNS) + " |", "|" + "---:|" * len(COLUMNS)]
    for (d, bo, _), g in common.table_groups(runs, measures):
        n = len(g)
        count = lambda key: sum(m[key] for m in g)  # noqa: E731
        row = [common.fmt_num(d), common.plain_bo(bo), str(g[0]["rods"]), str(n),
               common.mean_sd([m["phi"] for m in g]), common.mean_sd([m["sigma_m"] for m in g]),
               common.mean_sd([m["h_s"] for m in g]), f"{count('converged')}/{n}",
               common.mean_sd([m["load_sigma_m"] for m in g]), common.mean_sd([m["load_h_s"] for m in g]),
               f"{count('load_converged')}/{n}", common.mean_sd([m["residual"] for m in g]),
               f"{count('settled')}/{n}" + (" **not settled**" if count("settled") < n else "")]
        lines.append("| " + " | ".join(row) + " |")
    return lines


def main(argv):
    append_to = None
    if len(argv) > 2 and argv[1] == "--append":
        append_to, argv = argv[2], [argv[0]] + argv[3:]
    runs = common.table_runs(argv, __doc__)
    if isinstance(runs, int):
        return runs
    text = NOTE + "\n\n" + "\n".join(table_lines(runs)) + "\n"
    if append_to is None:
        sys.stdout.write(text)
    else:
        with open(append_to, "a", encoding="utf-8") as out:
            out.write(text)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
