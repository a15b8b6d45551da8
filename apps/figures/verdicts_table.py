"""Strict verdicts on the paper's six claims (model.md) from one grid of runs, as markdown on stdout.

usage: /usr/bin/python3 apps/figures/verdicts_table.py RUN.h5 [RUN.h5 ...]

Each claim is split into parts, and each part into comparisons of one measure between cells
(d, Bo), or of one cell against a fixed value, over the cell's seeds (measures of claims_table.py
and janssen_table.py). A comparison is
  for       the difference has the claimed sign and Welch's two-sided p < 0.05
  against   the opposite sign with p < 0.05
  open      p >= 0.05: not resolved by these seeds
  untested  a cell has fewer than 2 seeds with a value
A part is reproduced when every one of its comparisons is for; not tested when none was tested;
not reproduced when none is for; partly otherwise. A claim is reproduced when all its parts are,
not tested when all are not tested, not reproduced when every tested part is not reproduced, and
partly otherwise; parts marked "beyond the paper" (the vertical load's fits) are reported and
left out of the verdict. With 2 seeds per cell (Welch dof about 1-2) a difference must exceed about 4.3
times the seed sd to be resolved; with 3 seeds about 2.3 times.

"Rising Bo" compares Bo = 0 with the largest Bo of the grid (the paper's two cases), except in
claim 1, where every step of Bo is a comparison. f(theta) is folded onto 0-90 degrees from the
horizontal and averaged in bands (flat 0-15, 15-45, 45-75, standing 75-90), in units of the
isotropic 1/pi. A Janssen fit's sigma_m or h_s counts only when the fit converged and that value is positive with
a relative error below 1. Claim 6 also compares the RVE pressure 1-2 W below the surface, which
needs no fit (every deposit of the N = 6000 grid is over 2 W deep).
"""
import math
import sys

sys.dont_write_bytecode = True
import numpy as np  # noqa: E402

import accuracy_table  # noqa: E402
import claims_table  # noqa: E402
import common  # noqa: E402
import janssen_table  # noqa: E402
import run_schema as rs  # noqa: E402

ALPHA = 0.05
UNIFORM_SPREAD = 0.10  # claim 2: "quite uniform" read as slab fractions within 10 % (sd / mean)
BEYOND = "beyond the paper"  # parts so named are reported but do not enter the claim's verdict
BANDS = {"f_0_15": (0, 15), "f_15_45": (15, 45), "f_45_75": (45, 75), "f_75_90": (75, 90.01)}


def folded_bands(run):
    """Mean f(theta) over each band of BANDS, theta folded to 0-90 degrees from flat."""
    th, f = run.dataset(rs.ORIENTATION_THETA), run.dataset(rs.ORIENTATION_DENSITY)
    deg = np.degrees(th)
    folded = np.minimum(deg, 180.0 - deg)
    out = {}
    for key, (lo, hi) in BANDS.items():
        inside = (folded >= lo) & (folded < hi)
        out[key] = float(np.mean(f[inside])) * math.pi if np.any(inside) else math.nan
    return out


def determined_fit(run, prefix):
    """(sigma_m, h_s) of a fit that converged, each NaN unless positive with a relative error below 1."""
    sm, hs, converged = common.janssen_fit(run, prefix)
    if not converged:
        return math.nan, math.nan
    sme = run.attrs.get(prefix + rs.FIT_SIGMA_M_ERROR, math.nan)
    hse = run.attrs.get(prefix + rs.FIT_HS_ERROR, math.nan)
    return (sm if sm > 0 and abs(sme / sm) < 1 else math.nan,
            hs if hs > 0 and abs(hse / hs) < 1 else math.nan)


def pressure_band(run, lo, hi):
    """Mean RVE pressure (rho g W) of the rows whose centre lies lo-hi W below the surface."""
    x, p = run.dataset(rs.PRESSURE_DEPTH), run.dataset(rs.PRESSURE_PRESSURE)
    inside = (x >= lo) & (x < hi) & np.isfinite(p)
    return float(np.mean(p[inside])) if np.any(inside) else math.nan


def measures(run):
    m = claims_table.measures(run)
    m.update(folded_bands(run))
    m["rve_sigma_m"], m["rve_h_s"] = determined_fit(run, rs.JANSSEN_PREFIX)
    m["rve_rows"] = int(run.dataset(rs.PRESSURE_DEPTH).size)
    m["p_0_1"], m["p_1_2"] = pressure_band(run, 0.0, 1.0), pressure_band(run, 1.0, 2.0)
    if rs.LOAD_DEPTH in run.data:
        m["depth"] = janssen_table.measures(run)["depth"]
        m["load_sigma_m"], m["load_h_s"] = determined_fit(run, rs.JANSSEN_LOAD_PREFIX)
    else:
        m["depth"] = m["load_sigma_m"] = m["load_h_s"] = math.nan
    return m


def one_sample(x, c):
    """(t, two-sided p) of the one-sample t-test of mean(x) against c; NaN for fewer than 2 values."""
    x = np.asarray([v for v in x if np.isfinite(v)], float)
    if x.size < 2:
        return math.nan, math.nan
    se = x.std(ddof=1) / math.sqrt(x.size)
    if se == 0.0:
        return (math.inf, 0.0) if x.mean() > c else (-math.inf, 0.0) if x.mean() < c else (math.nan, 1.0)
    t = (x.mean() - c) / se
    dof = x.size - 1
    return t, accuracy_table.incomplete_beta(0.5 * dof, 0.5, dof / (dof + t * t))


def welch(x, y):
    """accuracy_table.welch, with samples of no spread decided: p = 0 when their means differ."""
    t, p = accuracy_table.welch(x, y)
    if len(x) >= 2 and len(y) >= 2 and not np.isfinite(p):
        diff = float(np.mean(x) - np.mean(y))
        return (math.copysign(math.inf, diff), 0.0) if diff != 0 else (math.nan, 1.0)
    return t, p


def finite(values):
    return [v for v in values if np.isfinite(v)]


def describe(values):
    v = finite(values)
    if not v:
        return "n/a"
    return f"{common.mean_sd(v)} ({len(v)})"


def outcome(diff, p, tested):
    """for / against / open / untested of a comparison whose claimed sign makes diff > 0."""
    if not tested or not np.isfinite(p):
        return "untested"
    if p < ALPHA and diff > 0:
        return "for"
    if p < ALPHA and diff < 0:
        return "against"
    return "open"


class Comparisons:
    """The comparisons of one part of a claim."""

    def __init__(self, cells):
        self.cells, self.rows = cells, []

    def values(self, cell, key):
        return finite(m[key] for m in self.cells.get(cell, []))

    def greater(self, key, big, small, label):
        """Claimed: key of cell big > key of cell small."""
        x, y = self.values(big, key), self.values(small, key)
        t, p = welch(x, y) if len(x) >= 2 and len(y) >= 2 else (math.nan, math.nan)
        diff = (np.mean(x) - np.mean(y)) if x and y else math.nan
        self.rows.append((label, f"{describe(x)} vs {describe(y)}", t, p,
                          outcome(diff, p, len(x) >= 2 and len(y) >= 2)))

    def band_greater(self, cell, big_key, small_key, label):
        """Claimed: in one cell, measure big_key > small_key (paired over seeds)."""
        pairs = [(m[big_key], m[small_key]) for m in self.cells.get(cell, [])
                 if np.isfinite(m[big_key]) and np.isfinite(m[small_key])]
        diffs = [a - b for a, b in pairs]
        t, p = one_sample(diffs, 0.0)
        text = f"{describe([a for a, _ in pairs])} vs {describe([b for _, b in pairs])}, paired"
        self.rows.append((label, text, t, p, outcome(np.mean(diffs) if diffs else math.nan, p, len(diffs) >= 2)))

    def above(self, key, cell, c, label, below=False):
        """Claimed: key of cell > c (or < c with below)."""
        x = self.values(cell, key)
        t, p = one_sample(x, c)
        diff = (np.mean(x) - c) * (-1 if below else 1) if x else math.nan
        self.rows.append((label, f"{describe(x)} vs {c:g}", t, p, outcome(diff, p, len(x) >= 2)))

    def verdict(self):
        kinds = [r[4] for r in self.rows]
        tested = [k for k in kinds if k != "untested"]
        if not tested:
            return "not tested"
        if all(k == "for" for k in kinds):
            return "reproduced"
        if "for" not in kinds:
            return "not reproduced"
        return "partly reproduced"

    def tally(self):
        kinds = [r[4] for r in self.rows]
        return ", ".join(f"{kinds.count(k)} {k}" for k in ("for", "against", "open", "untested") if kinds.count(k))


def claim_verdict(parts):
    verdicts = [c.verdict() for name, c in parts if not name.startswith(BEYOND)]
    if all(v == "reproduced" for v in verdicts):
        return "reproduced"
    if all(v == "not tested" for v in verdicts):
        return "not tested"
    if all(v in ("not reproduced", "not tested") for v in verdicts):
        return "not reproduced"
    return "partly reproduced"


def build_claims(cells):
    ds = sorted({d for d, _ in cells})
    bos = sorted({bo for _, bo in cells})
    top = bos[-1] if bos else 0.0
    b = common.plain_bo
    claims = []

    def part(name):
        c = Comparisons(cells)
        parts.append((name, c))
        return c

    def smaller_at_top(name, key, label):
        """A part claiming key at Bo = 0 > key at the largest Bo, at every d."""
        c = part(name)
        for d in ds:
            c.greater(key, (d, 0.0), (d, top), f"{label}: Bo = 0 > Bo = {b(top)}, d = {d:g}")

    parts = []
    c = part("falls with d at every Bo")
    for bo in bos:
        for lo, hi in zip(ds, ds[1:]):
            c.greater("phi", (lo, bo), (hi, bo), f"phi: d = {lo:g} > d = {hi:g}, Bo = {b(bo)}")
    c = part("falls with Bo at every d")
    for d in ds:
        for lo, hi in zip(bos, bos[1:]):
            c.greater("phi", (d, lo), (d, hi), f"phi: Bo = {b(lo)} > Bo = {b(hi)}, d = {d:g}")
    claims.append(("1", "Volume fraction falls with d for every Bo, and with Bo at fixed d", parts))

    parts = []
    c = part(f"slab fractions within {UNIFORM_SPREAD:.0%} (sd / mean) at every (d, Bo)")
    for d in ds:
        for bo in bos:
            c.above("profile_spread", (d, bo), UNIFORM_SPREAD, f"profile sd/mean < {UNIFORM_SPREAD:g}: d = {d:g}, Bo = {b(bo)}",
                    below=True)
    claims.append(("2", "Density profiles are quite uniform with depth", parts))

    parts = []
    big = ds[-1] if ds else 10.0
    c = part(f"d = {big:g}, Bo = 0: peak at flat, standing least likely")
    c.band_greater((big, 0.0), "f_0_15", "f_15_45", f"f(0-15) > f(15-45), d = {big:g}, Bo = 0")
    c.band_greater((big, 0.0), "f_45_75", "f_75_90", f"f(45-75) > f(75-90), d = {big:g}, Bo = 0")
    c = part("small d, Bo = 0: peak at an intermediate angle")
    for d in [d for d in ds if d <= 3]:
        c.band_greater((d, 0.0), "f_15_45", "f_0_15", f"f(15-45) > f(0-15), d = {d:g}, Bo = 0")
    c = part(f"rising Bo (0 to {b(top)}) flattens f and makes standing rods likely")
    for d in ds:
        c.greater("f_flat", (d, 0.0), (d, top), f"f flat: Bo = 0 > Bo = {b(top)}, d = {d:g}")
        c.greater("f_stand", (d, top), (d, 0.0), f"f standing: Bo = {b(top)} > Bo = 0, d = {d:g}")
    claims.append(("3", "Bo = 0, d = 10: f peaks at flat, standing least likely; small d: intermediate peak; "
                   "rising Bo flattens f, standing likely", parts))

    parts = []
    smaller_at_top(f"the maximum of Q near r = d weakens from Bo = 0 to {b(top)}", "q_near_d", "Q max near r = d")
    c = part(f"d = 5, Bo = {b(top)}: a peak at contact and one near r = d survive")
    c.above("q_first", (5.0, top), 0.0, f"Q first max > 0, d = 5, Bo = {b(top)}")
    c.above("q_near_d", (5.0, top), 0.0, f"Q max near r = d > 0, d = 5, Bo = {b(top)}")
    claims.append(("4", "Q(r)'s maxima weaken with Bo; at d = 5 a peak at contact and one near r = d survive "
                   "strong cohesion", parts))

    parts = []
    c = part("Bo = 0: principal directions mostly vertical (share within 30 deg above isotropic 1/3)")
    for d in ds:
        c.above("p_vertical", (d, 0.0), 1.0 / 3.0, f"P(vertical) > 1/3, d = {d:g}, Bo = 0")
    smaller_at_top(f"Bo = {b(top)}: more uniform than at Bo = 0", "p_vertical", "P(vertical)")
    claims.append(("5", "Bo = 0: principal stress mostly vertical; strong cohesion: more uniform", parts))

    parts = []
    for name, key, label in ((f"RVE pressure: sigma_m smaller at Bo = {b(top)}", "rve_sigma_m", "RVE sigma_m"),
                             (f"RVE pressure: h_s smaller at Bo = {b(top)}", "rve_h_s", "RVE h_s/W"),
                             (f"model-free: RVE pressure 1-2 W below the surface smaller at Bo = {b(top)}", "p_1_2",
                              "RVE pressure at 1-2 W"),
                             (f"{BEYOND}: the vertical load's fitted sigma_m smaller at Bo = {b(top)}", "load_sigma_m",
                              "load sigma_m"),
                             (f"{BEYOND}: the vertical load's fitted h_s smaller at Bo = {b(top)}", "load_h_s",
                              "load h_s/W")):
        smaller_at_top(name, key, label)
    claims.append(("6", "Pressure saturates faster under cohesion (smaller h_s and sigma_m)", parts))
    return claims


def load_fit_rows(cells):
    """Beyond the paper: the vertical load's fits and the deposits' depth, per cell."""
    lines = ["| d | Bo | seeds | depth y_max/W | RVE rows | RVE p 0-1 W | RVE p 1-2 W | RVE sigma_m | RVE h_s/W | load sigma_m | load h_s/W |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    for (d, bo), g in sorted(cells.items()):
        lines.append(f"| {d:g} | {common.plain_bo(bo)} | {len(g)} | {describe([m['depth'] for m in g])} | "
                     f"{'-'.join(str(v) for v in sorted({m['rve_rows'] for m in g}))} | "
                     f"{describe([m['p_0_1'] for m in g])} | {describe([m['p_1_2'] for m in g])} | "
                     f"{describe([m['rve_sigma_m'] for m in g])} | {describe([m['rve_h_s'] for m in g])} | "
                     f"{describe([m['load_sigma_m'] for m in g])} | {describe([m['load_h_s'] for m in g])} |")
    return lines


def fmt_stat(x, digits=3):
    if math.isnan(x):
        return "n/a"
    return ("inf" if x > 0 else "-inf") if math.isinf(x) else f"{x:.{digits}g}"


def main(argv):
    runs = common.table_runs(argv, __doc__)
    if isinstance(runs, int):
        return runs
    sizes = sorted({int(r.attrs[rs.ANALYSIS_RODS]) for r in runs})
    if len(sizes) != 1:
        print(f"error: the runs have {len(sizes)} sizes N ({', '.join(map(str, sizes))}); verdicts compare one grid "
              "of one N: pass the runs of one N", file=sys.stderr)
        return 1
    cells = {}
    for run in runs:
        cells.setdefault((run.d, run.bo), []).append(measures(run))
    claims = build_claims(cells)
    seeds = sorted({len(g) for g in cells.values()})
    print(f"N = {sizes[0]}, {len(runs)} runs in {len(cells)} cells (d, Bo), "
          f"{'-'.join(map(str, seeds))} seeds per cell; p < {ALPHA:g} resolves a comparison.\n")
    print("| # | claim | verdict | parts: verdict (comparisons) |")
    print("|---|---|---|---|")
    for number, text, parts in claims:
        summary = "; ".join(f"{name}: {c.verdict()} ({c.tally()})" for name, c in parts)
        print(f"| {number} | {text} | **{claim_verdict(parts)}** | {summary} |")
    print("\n## Every comparison\n")
    print("| # | part | comparison | mean ± sd (seeds) | t | p | outcome |")
    print("|---|---|---|---|---|---|---|")
    for number, _, parts in claims:
        for name, c in parts:
            for label, values, t, p, kind in c.rows:
                print(f"| {number} | {name} | {label} | {values} | {fmt_stat(t)} | {fmt_stat(p, 2)} | {kind} |")
    print("\n## The pressure and the Janssen fits that count (converged, relative error below 1), and the deposits' depth\n")
    print("\n".join(load_fit_rows(cells)))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
