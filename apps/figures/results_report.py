#!/usr/bin/python3
"""Every table and figure of docs/results.md from the compact results, without simulating.

usage: /usr/bin/python3 apps/figures/results_report.py RESULTS_DIR OUT_DIR [--figures all|none|GROUP,...]

RESULTS_DIR holds one folder per group of runs (results/README.md): GROUP/*.h5, or for a study
of settings STUDY/SETTING/*.h5 (results/accuracy/). For each group OUT_DIR/GROUP/ gets
  claims.md   the measures behind the paper's claims (claims_table.py), one row per (d, Bo, N)
  janssen.md  the load across lines and the walls (janssen_table.py), where /analysis/load exists
  verdicts.md the strict verdicts on the six claims (verdicts_table.py), for a group that is a
              grid: one N, at least 2 values of d and 2 of Bo
  figures/    the eight figures of make_all.py (figures/log.txt: what each script said), for
              the groups --figures names (default all; 1-5 MB a group)
and each study OUT_DIR/STUDY/table.md (accuracy_table.py: every setting against the reference).
OUT_DIR/index.md lists what was made from which files. A script that fails is reported there
and in the exit code (1), and the rest is still made."""
import glob
import os
import subprocess
import sys
sys.dont_write_bytecode = True  # keep the source tree free of __pycache__

HERE = os.path.dirname(os.path.abspath(__file__))
PYTHON = "/usr/bin/python3"


def run_script(name, args):
    """Runs apps/figures/NAME with args; returns (exit code, stdout, stderr)."""
    env = dict(os.environ, MPLBACKEND="Agg")
    env.pop("PYTHONPATH", None)
    p = subprocess.run([PYTHON, os.path.join(HERE, name)] + args, capture_output=True, text=True, env=env)
    return p.returncode, p.stdout, p.stderr


def find_groups(results_dir):
    """(groups, studies): groups map a name ("protocol_drop", "accuracy/gear_1e-5") to its runs;
    studies map a folder of setting folders ("accuracy") to all of its runs."""
    groups, studies = {}, {}
    for entry in sorted(os.listdir(results_dir)):
        folder = os.path.join(results_dir, entry)
        if not os.path.isdir(folder):
            continue
        runs = sorted(glob.glob(os.path.join(folder, "*.h5")))
        if runs:
            groups[entry] = runs
        settings = [s for s in sorted(os.listdir(folder)) if glob.glob(os.path.join(folder, s, "*.h5"))]
        for s in settings:
            groups[f"{entry}/{s}"] = sorted(glob.glob(os.path.join(folder, s, "*.h5")))
        if settings:
            studies[entry] = [r for s in settings for r in groups[f"{entry}/{s}"]]
    return groups, studies


def write_table(out_dir, path, title, script, runs, index, failures):
    """Writes the table SCRIPT prints for RUNS into PATH and lists it in INDEX."""
    rc, out, err = run_script(script, runs)
    if rc != 0:
        failures.append(f"{script} on {os.path.dirname(path)}: exit {rc}: {err.strip()[-300:]}")
        return
    with open(path, "w") as f:
        f.write(f"# {title}\n\n`/usr/bin/python3 apps/figures/{script}` on {len(runs)} runs\n\n{out}")
    index.append(f"- `{os.path.relpath(path, out_dir)}`: {title} ({len(runs)} runs)")


def has_load(run):
    import h5py
    with h5py.File(run, "r") as f:
        return "analysis/load" in f


def is_grid(runs):
    """One N, at least two aspect ratios and two Bond numbers among the runs' /analysis attributes."""
    import h5py
    sys.path.insert(0, HERE)
    import run_schema as rs
    keys = (rs.ANALYSIS_ASPECT_RATIO, rs.ANALYSIS_BOND_NUMBER, rs.ANALYSIS_RODS)
    cells = set()
    for run in runs:
        with h5py.File(run, "r") as f:
            a = f[rs.ANALYSIS].attrs if rs.ANALYSIS in f else {}
            if not all(k in a for k in keys):
                return False
            cells.add((float(a[keys[0]]), float(a[keys[1]]), int(a[keys[2]])))
    return (len({n for _, _, n in cells}) == 1 and len({d for d, _, _ in cells}) >= 2
            and len({bo for _, bo, _ in cells}) >= 2)


def parse_figures(argv):
    """(argv without --figures X, the groups to draw: None for all)."""
    rest, wanted = [], None
    it = iter(argv)
    for a in it:
        value = a[len("--figures="):] if a.startswith("--figures=") else next(it, None) if a == "--figures" else None
        if value is None and a != "--figures":
            rest.append(a)
            continue
        if not value:
            raise ValueError("--figures needs a value: all, none or a comma-separated list of groups")
        wanted = None if value == "all" else set() if value == "none" else set(value.split(","))
    return rest, wanted


def main(argv):
    if len(argv) > 1 and argv[1] in ("-h", "--help"):
        print(__doc__)
        return 0
    try:
        argv, wanted = parse_figures(argv)
    except ValueError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    if len(argv) != 3:
        print(__doc__, file=sys.stderr)
        return 2
    results_dir, out_dir = argv[1], argv[2]
    if not os.path.isdir(results_dir):
        print(f"error: results folder '{results_dir}' does not exist", file=sys.stderr)
        return 2
    groups, studies = find_groups(results_dir)
    if not groups:
        print(f"error: no GROUP/*.h5 or STUDY/SETTING/*.h5 under '{results_dir}'", file=sys.stderr)
        return 2
    unknown = sorted((wanted or set()) - set(groups))
    if unknown:
        print(f"error: --figures names {', '.join(unknown)}, not a group of '{results_dir}'; the groups are "
              f"{', '.join(groups)}", file=sys.stderr)
        return 2
    index, failures = [f"# Tables and figures from {results_dir}", ""], []
    for name, runs in groups.items():
        folder = os.path.join(out_dir, name)
        os.makedirs(folder, exist_ok=True)
        index.append(f"## {name}: {len(runs)} runs ({', '.join(os.path.basename(r) for r in runs)})")
        write_table(out_dir, os.path.join(folder, "claims.md"), f"{name}: the measures behind the claims",
                    "claims_table.py", runs, index, failures)
        loaded = [r for r in runs if has_load(r)]
        if loaded:
            write_table(out_dir, os.path.join(folder, "janssen.md"), f"{name}: the load across lines and the walls",
                        "janssen_table.py", loaded, index, failures)
        if is_grid(runs):
            write_table(out_dir, os.path.join(folder, "verdicts.md"), f"{name}: strict verdicts on the paper's claims",
                        "verdicts_table.py", runs, index, failures)
        if wanted is not None and name not in wanted:
            index.append("")
            continue
        figures = os.path.join(folder, "figures")
        rc, out, err = run_script("make_all.py", [figures] + runs)
        with open(os.path.join(figures, "log.txt"), "w") as f:
            f.write(out + err)
        if rc != 0:
            failures.append(f"make_all.py on {name}: exit {rc} (see {figures}/log.txt)")
        pngs = sorted(p for p in os.listdir(figures) if p.endswith(".png"))
        index.append(f"- `{os.path.relpath(figures, out_dir)}/`: {', '.join(pngs)}")
        index.append("")
    for study, runs in studies.items():
        os.makedirs(os.path.join(out_dir, study), exist_ok=True)
        index.append(f"## {study}: every setting against the reference")
        write_table(out_dir, os.path.join(out_dir, study, "table.md"), f"{study}: each setting against the reference",
                    "accuracy_table.py", runs, index, failures)
        index.append("")
    if failures:
        index += ["## Failures", ""] + [f"- {f}" for f in failures]
    with open(os.path.join(out_dir, "index.md"), "w") as f:
        f.write("\n".join(index) + "\n")
    print(f"wrote {out_dir}/index.md: {len(groups)} groups, {len(studies)} studies, {len(failures)} failures")
    for f in failures:
        print("error: " + f, file=sys.stderr)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
