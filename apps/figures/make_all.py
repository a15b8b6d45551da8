#!/usr/bin/python3
"""Write all eight figures into OUT_DIR:
  snapshots.png density_profiles.png volume_fraction.png orientation.png correlation.png
  principal_polar.png pressure.png load.png
Each is drawn even if another fails; the exit code is 1 if any failed (errors are listed)."""
import os
import sys
sys.dont_write_bytecode = True  # keep the source tree free of __pycache__

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import common  # noqa: E402
import fig_correlation  # noqa: E402
import fig_density_profiles  # noqa: E402
import fig_load  # noqa: E402
import fig_orientation  # noqa: E402
import fig_pressure  # noqa: E402
import fig_principal_polar  # noqa: E402
import fig_snapshots  # noqa: E402
import fig_volume_fraction  # noqa: E402

FIGURES = [  # (file name, module, needs /analysis)
    ("snapshots.png", fig_snapshots, False),
    ("density_profiles.png", fig_density_profiles, True),
    ("volume_fraction.png", fig_volume_fraction, True),
    ("orientation.png", fig_orientation, True),
    ("correlation.png", fig_correlation, True),
    ("principal_polar.png", fig_principal_polar, True),
    ("pressure.png", fig_pressure, True),
    ("load.png", fig_load, True),
]


def main():
    if len(sys.argv) < 3 or sys.argv[1] in ("-h", "--help"):
        print(f"usage: /usr/bin/python3 apps/figures/make_all.py OUT_DIR RUN.h5 [RUN.h5 ...]\n{__doc__}",
              file=sys.stderr)
        return 0 if len(sys.argv) > 1 and sys.argv[1] in ("-h", "--help") else 2
    out_dir, paths = sys.argv[1], sys.argv[2:]
    os.makedirs(out_dir, exist_ok=True)
    failures = []
    try:
        with_final = common.load_runs(paths, need_analysis=False, need_final=True)
    except common.FigureError as exc:
        with_final, failures = None, [f"snapshots.png: {exc}"]
    analysed = None
    analysis_error = None
    try:
        analysed = common.load_runs(paths, need_analysis=True)
    except common.FigureError as exc:
        analysis_error = str(exc)
    for name, module, needs_analysis in FIGURES:
        runs = analysed if needs_analysis else with_final
        if runs is None:
            if needs_analysis:
                failures.append(f"{name}: {analysis_error}")
            continue
        out = os.path.join(out_dir, name)
        try:
            module.make(runs, out)
            print(f"wrote {out}")
        except common.FigureError as exc:
            failures.append(f"{name}: {exc}")
        except Exception as exc:  # a bug in one figure must not stop the others
            failures.append(f"{name}: {type(exc).__name__}: {exc}")
    for f in failures:
        print(f"error: {f}", file=sys.stderr)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
