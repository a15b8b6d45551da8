#!/usr/bin/python3
"""Test of the figure scripts: makes synthetic run files, runs every apps/figures script and
make_all.py on them, and checks the PNGs and the error for a run without /analysis.

usage: /usr/bin/python3 tests/figures/check_figures.py SOURCE_DIR"""
import math
import os
import subprocess
import sys
sys.dont_write_bytecode = True  # keep the source tree free of __pycache__
import tempfile

PYTHON = "/usr/bin/python3"
PNG_MAGIC = b"\x89PNG\r\n\x1a\n"
SCRIPTS = ["fig_snapshots", "fig_density_profiles", "fig_volume_fraction", "fig_orientation",
           "fig_correlation", "fig_principal_polar", "fig_pressure", "fig_load"]
ALL_PNGS = ["snapshots.png", "density_profiles.png", "volume_fraction.png", "orientation.png",
            "correlation.png", "principal_polar.png", "pressure.png", "load.png"]

failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)


def run(args):
    env = dict(os.environ, MPLBACKEND="Agg")
    env.pop("PYTHONPATH", None)
    p = subprocess.run([PYTHON] + args, capture_output=True, text=True, env=env, timeout=300)
    return p.returncode, p.stdout + p.stderr


def valid_png(path):
    if not os.path.isfile(path) or os.path.getsize(path) < 1000:
        return False
    with open(path, "rb") as f:
        return f.read(8) == PNG_MAGIC


def main():
    source = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..", "..")
    apps = os.path.join(source, "apps", "figures")
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    import make_test_runs

    with tempfile.TemporaryDirectory(prefix="rods_figures_") as tmp:
        runs, bare = make_test_runs.make_runs(os.path.join(tmp, "runs"))
        for name in SCRIPTS:
            script = os.path.join(apps, name + ".py")
            # All runs, then a single run.
            for tag, inputs in (("all", runs), ("single", runs[:1])):
                out = os.path.join(tmp, f"{name}_{tag}.png")
                rc, log = run([script, out] + inputs)
                check(rc == 0 and valid_png(out), f"{name} ({tag} runs) writes a PNG"
                      + ("" if rc == 0 else f": rc {rc}\n{log}"))
            if name == "fig_snapshots":
                continue  # needs only /final: works before `rods analyze`
            out = os.path.join(tmp, f"{name}_bare.png")
            rc, log = run([script, out, runs[0], bare])
            check(rc != 0 and "rods analyze" in log and "no_analysis.h5" in log,
                  f"{name} without /analysis fails naming the file and `rods analyze`"
                  + ("" if rc != 0 else " (it exited 0)") + f": {log.strip()[-300:]}")
        rc, log = run([os.path.join(apps, "fig_orientation.py")])
        check(rc == 2 and "usage" in log, "no arguments: usage and exit code 2")

        out_dir = os.path.join(tmp, "all")
        rc, log = run([os.path.join(apps, "make_all.py"), out_dir] + runs)
        check(rc == 0, "make_all.py exits 0" + ("" if rc == 0 else f": {log}"))
        for png in ALL_PNGS:
            check(valid_png(os.path.join(out_dir, png)), f"make_all.py writes {png}")
        rc, log = run([os.path.join(apps, "make_all.py"), os.path.join(tmp, "bare"), bare])
        check(rc != 0 and "rods analyze" in log, "make_all.py without /analysis fails")
        check(valid_png(os.path.join(tmp, "bare", "snapshots.png")),
              "make_all.py still draws the snapshot of an unanalysed run")

        # The tables behind docs/results.md: one row per (d, Bo, N) (the N = 80 run is its own
        # row). The synthetic d = 2, Bo = 0, N = 40 runs have the Janssen fit sigma_m = 1.9,
        # h_s/W = 2.2 (both seeds), a load at the deepest line x = 2 of 1.9 (1 - exp(-2 / 2.2)) =
        # 1.134 against a weight of 1.2 (the walls carry 0.0546 of it), and walls with sigma_w = 0.3
        # and tau_w = 0.03 everywhere: mu_w = 0.1; over the lower half (x > y_max / 2W = 0.06:
        # every band but the first) K = 0.3 / (mean load there).
        rc, log = run([os.path.join(apps, "claims_table.py")] + runs)
        rows = [line for line in log.splitlines() if line.startswith("| ")]
        check(rc == 0 and len(rows) == 5, f"claims_table.py prints a header and 4 rows: {log[-500:]}")
        check(any(r.startswith("| 2 | 0 | 40 | 2 |") and r.endswith("| 1.9 ± 0 | 2.2 ± 0 | 2/2 |") for r in rows),
              "claims_table.py: the d = 2 fit is averaged over both seeds")
        check(any(r.startswith("| 2 | 0 | 80 | 1 |") for r in rows), "claims_table.py: N = 80 is its own row")
        rc, log = run([os.path.join(apps, "janssen_table.py")] + runs)
        rows = [line for line in log.splitlines() if line.startswith("| ")]
        check(rc == 0 and len(rows) == 5, f"janssen_table.py prints a header and 4 rows: {log[-500:]}")
        import numpy as np
        lines = np.linspace(0.05, 2.0, 20)
        bands = np.concatenate([lines - 0.025, [2.0125]])[1:]
        K = 0.3 / np.mean(np.interp(bands, lines, 1.9 * (1 - np.exp(-lines / 2.2))))
        expected = (f"| 1.13 ± 0 | 1.2 ± 0 | 0.0546 ± 0 | 1.9 ± 0 | 2.2 ± 0 | 2/2 | 0.3 ± 0 | {K:.3g} ± 0 | 0.1 ± 0 | "
                    f"{1 / (2 * 0.1 * K):.3g} ± 0 |")
        check(any(r.startswith("| 2 | 0 | 40 | 2 |") and r.endswith(expected) for r in rows),
              f"janssen_table.py: load, fit, wall stress, K, mu_w and 1/(2 mu_w K): expected {expected} in {rows}")
        rc, log = run([os.path.join(apps, "janssen_table.py"), bare])
        check(rc != 0 and "rods analyze" in log, "janssen_table.py without /analysis fails")
        # The campaign's summary.md table: the same fits (both seeds converged), one row per
        # (d, Bo, N), appended to the file the campaign wrote its header into.
        md = os.path.join(tmp, "summary.md")
        with open(md, "w") as f:
            f.write("# Campaign test\n\n")
        rc, log = run([os.path.join(apps, "campaign_table.py"), "--append", md] + runs)
        with open(md) as f:
            text = f.read()
        rows = [line for line in text.splitlines() if line.startswith("| ")]
        check(rc == 0 and text.startswith("# Campaign test") and len(rows) == 5,
              f"campaign_table.py --append adds a header and 4 rows: {log[-500:]} {text[-800:]}")
        check(any(r.startswith("| 2 | 0 | 40 | 2 |") and "| 1.9 ± 0 | 2.2 ± 0 | 2/2 | 1.9 ± 0 | 2.2 ± 0 | 2/2 |" in r
                  for r in rows), f"campaign_table.py: both fits of d = 2 averaged over both seeds: {rows}")
        rc, log = run([os.path.join(apps, "campaign_table.py"), bare])
        check(rc != 0 and "rods analyze" in log, "campaign_table.py without /analysis fails")

        # The run-time study's table: three settings of d = 5, Bo = 0, seeds 1-3. Gear 5e-6 (the
        # reference, 4 s per run) and Verlet 2e-5 (1 s) hold the same analyses, so nothing
        # differs; Gear 2e-5 (1 s) has its bulk fraction raised by 0.1 (spread 0 across seeds
        # in both: a certain difference).
        import h5py
        settings = [("gear", 5e-6, 0.0, 4.0), ("verlet", 2e-5, 0.0, 1.0), ("gear", 2e-5, 0.1, 1.0)]
        accuracy = []
        for integ, dt, shift, wall in settings:
            for seed in (1, 2, 3):
                path = make_test_runs.write_run(os.path.join(tmp, f"acc_{integ}_{dt:g}_s{seed}.h5"), 5, 0.0, seed)
                with h5py.File(path, "r+") as f:
                    f["scene"].attrs["integration.integrator"] = integ
                    f["scene"].attrs["integration.dt"] = dt
                    f["analysis"].attrs["bulk_fraction"] = 0.7 + 0.01 * seed + shift
                    f["final"].attrs["wall_seconds"] = wall
                accuracy.append(path)
        rc, log = run([os.path.join(apps, "accuracy_table.py")] + accuracy)
        rows = [line for line in log.splitlines() if line.startswith("| ")]
        check(rc == 0 and len(rows) == 4, f"accuracy_table.py prints a header and 3 rows: {log[-800:]}")
        check(len(rows) == 4 and rows[1].startswith("| 0 | gear | 5e-06 | 3 | 0.72 ± 0.01 |")
              and rows[1].endswith("| 4 ± 0 | (reference) |"), f"accuracy_table.py: the reference row first: {rows}")
        check(len(rows) == 4 and rows[2].startswith("| 0 | gear | 2e-05 | 3 | 0.82 ± 0.01 (p = ")
              and rows[2].endswith("| 1 ± 0 | bulk phi |"), f"accuracy_table.py: the shifted fraction differs: {rows}")
        check(len(rows) == 4 and rows[3].startswith("| 0 | verlet | 2e-05 | 3 |") and rows[3].endswith("| none found |"),
              f"accuracy_table.py: equal analyses do not differ: {rows}")

        # The strict verdicts: a grid of d = 2, 10 x Bo = 0, 1e4 x 3 seeds (N = 40) whose bulk
        # fractions are set: 0.80, 0.60 (d = 2) and 0.70, 0.50 (d = 10) plus 0.01 per seed, so
        # every claim-1 comparison is a difference of 0.1 or 0.2 against a seed sd of 0.01
        # (Welch t = 0.2 / (0.01 sqrt(2/3)) = 24.5 for the Bo steps). The synthetic f(theta) =
        # (1 + a cos 2 theta) / pi peaks at flat, so the small-d intermediate peak is "against".
        import h5py
        grid_phi = {(2, 0.0): 0.80, (2, 1e4): 0.60, (10, 0.0): 0.70, (10, 1e4): 0.50}
        grid = []
        for (d, bo), phi in grid_phi.items():
            for seed in (1, 2, 3):
                path = make_test_runs.write_run(os.path.join(tmp, f"grid_d{d}_bo{bo:g}_s{seed}.h5"), d, bo, seed)
                with h5py.File(path, "r+") as f:
                    f["analysis"].attrs["bulk_fraction"] = phi + 0.01 * (seed - 2)
                grid.append(path)
        rc, log = run([os.path.join(apps, "verdicts_table.py")] + grid)
        rows = [line for line in log.splitlines() if line.startswith("| ")]
        check(rc == 0 and "N = 40, 12 runs in 4 cells" in log, f"verdicts_table.py runs on the grid: {log[-800:]}")
        check(any(r.startswith("| 1 | Volume fraction") and "**reproduced**" in r and "(2 for)" in r for r in rows),
              f"verdicts_table.py: claim 1 reproduced, 2 comparisons for in each part: {rows[:3]}")
        check(any("phi: Bo = 0 > Bo = 1e4, d = 2 |" in r and "| 24.5 |" in r and r.endswith("| for |") for r in rows),
              f"verdicts_table.py: Welch t = 24.5 for d = 2's Bo step: {[r for r in rows if 'Bo = 0 > Bo = 1e4, d = 2' in r]}")
        check(any("f flat: Bo = 0 > Bo = 1e4, d = 2 |" in r and r.endswith("| inf | 0 | for |") for r in rows),
              "verdicts_table.py: seeds of no spread and different means differ for certain")
        check(any("f(15-45) > f(0-15), d = 2, Bo = 0" in r and r.endswith("| against |") for r in rows),
              "verdicts_table.py: a peak at flat is against the small-d intermediate peak")
        check(any(r.startswith("| 3 |") and "**partly reproduced**" in r for r in rows),
              "verdicts_table.py: claim 3 partly reproduced (its d = 10 part holds, its small-d part does not)")
        with h5py.File(grid[-1], "r+") as f:  # d = 10, Bo = 1e4 now denser than d = 2, Bo = 1e4
            f["analysis"].attrs["bulk_fraction"] = 0.95
        for path in grid[-3:-1]:
            with h5py.File(path, "r+") as f:
                f["analysis"].attrs["bulk_fraction"] = 0.95 + 0.001 * len(path)
        rc, log = run([os.path.join(apps, "verdicts_table.py")] + grid)
        rows = [line for line in log.splitlines() if line.startswith("| ")]
        check(any("phi: d = 2 > d = 10, Bo = 1e4 |" in r and r.endswith("| against |") for r in rows)
              and any(r.startswith("| 1 |") and "**partly reproduced**" in r for r in rows),
              f"verdicts_table.py: a reversed pair is against and claim 1 only partly reproduced: {rows[:3]}")
        rc, log = run([os.path.join(apps, "verdicts_table.py")] + grid[:3] + grid[6:])  # d = 2, Bo = 1e4 left out
        rows = [line for line in log.splitlines() if line.startswith("| ")]
        check(any("phi: Bo = 0 > Bo = 1e4, d = 2 |" in r and r.endswith("| untested |") for r in rows),
              "verdicts_table.py: a missing cell leaves its comparisons untested")
        rc, log = run([os.path.join(apps, "verdicts_table.py")] + grid + [runs[-1]])
        check(rc == 1 and "sizes N" in log and "40" in log and "80" in log,
              f"verdicts_table.py refuses runs of two N: {log[-300:]}")
        sys.path.insert(0, apps)
        import verdicts_table
        t, p = verdicts_table.one_sample([1.0, 2.0, 3.0], 0.0)
        check(abs(t - 2 * math.sqrt(3)) < 1e-12 and abs(p - (1 - t / math.sqrt(2 + t * t))) < 1e-9,
              f"one-sample t-test of [1, 2, 3] against 0: t = 2 sqrt 3, p = 1 - t / sqrt(2 + t^2) (dof 2): {t}, {p}")

        # The one command behind docs/results.md: a group of runs and a study of two settings.
        import shutil
        results = os.path.join(tmp, "results")
        os.makedirs(os.path.join(results, "grid"))
        for r in runs:
            shutil.copy(r, os.path.join(results, "grid"))
        os.makedirs(os.path.join(results, "paper"))
        for r in grid:
            shutil.copy(r, os.path.join(results, "paper"))
        for path in accuracy[:6]:  # gear 5e-6 and verlet 2e-5
            setting = os.path.join(results, "study", "_".join(os.path.basename(path).split("_")[1:3]))
            os.makedirs(setting, exist_ok=True)
            shutil.copy(path, setting)
        report = os.path.join(tmp, "report")
        rc, log = run([os.path.join(apps, "results_report.py"), results, report, "--figures", "grid"])
        check(rc == 0 and "4 groups, 1 studies, 0 failures" in log, f"results_report.py runs: {log[-800:]}")
        with open(os.path.join(report, "grid", "claims.md")) as f:
            rows = [line for line in f.read().splitlines() if line.startswith("| ")]
        check(len(rows) == 5 and any(r.startswith("| 2 | 0 | 40 | 2 |") for r in rows),
              f"results_report.py: grid/claims.md holds claims_table.py's header and 4 rows: {rows}")
        check(os.path.isfile(os.path.join(report, "grid", "janssen.md")), "results_report.py: grid/janssen.md")
        check(not os.path.exists(os.path.join(report, "grid", "verdicts.md")),
              "results_report.py: no verdicts for a group of several N")
        verdicts = os.path.join(report, "paper", "verdicts.md")
        check(os.path.isfile(verdicts) and "N = 40, 12 runs in 4 cells" in open(verdicts).read(),
              "results_report.py: paper/verdicts.md for a grid (one N, 2 d x 2 Bo)")
        for png in ALL_PNGS:
            check(valid_png(os.path.join(report, "grid", "figures", png)), f"results_report.py draws grid/{png}")
        check(not os.path.exists(os.path.join(report, "study", "gear_5e-06", "figures")),
              "results_report.py: no figures for a group --figures leaves out")
        with open(os.path.join(report, "study", "table.md")) as f:
            rows = [line for line in f.read().splitlines() if line.startswith("| ")]
        check(len(rows) == 3 and rows[1].endswith("| (reference) |") and rows[2].endswith("| none found |"),
              f"results_report.py: study/table.md compares the settings: {rows}")
        with open(os.path.join(report, "index.md")) as f:
            index = f.read()
        check("## grid: 5 runs" in index and "grid/figures/" in index, f"results_report.py: index.md: {index[:600]}")
        rc, log = run([os.path.join(apps, "results_report.py"), results, report, "--figures", "nosuch"])
        check(rc == 2 and "nosuch" in log and "grid" in log, f"results_report.py: an unknown group is refused: {log}")
        rc, log = run([os.path.join(apps, "results_report.py"), os.path.join(tmp, "none"), report])
        check(rc == 2 and "does not exist" in log, f"results_report.py: a missing folder is refused: {log}")

        if os.environ.get("RODS_FIGURES_KEEP"):
            import shutil
            keep = os.environ["RODS_FIGURES_KEEP"]
            shutil.rmtree(keep, ignore_errors=True)
            shutil.copytree(tmp, keep)

    if failures:
        print(f"{len(failures)} check(s) failed", file=sys.stderr)
        return 1
    print("all figure checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
