#!/usr/bin/python3
"""Compact results of finished runs, for the repository (results/): per run one HDF5 file with the
run file's root attributes, /scene, /analysis (every measurement), the series (time, inserted,
kinetic_energy, contacts) and the final packing: positions, angles, ids, aspect ratios, walls and
the contacts (a, b, force, point). Snapshots, velocities and the averaged packing are left out;
everything is gzip-compressed (level 9, shuffled). The figure and table scripts read these files
like run files.

usage: /usr/bin/python3 apps/figures/export_results.py OUT_DIR RUN [RUN ...]
RUN: a run folder (its run.h5) or a run file. Each goes to OUT_DIR/<folder above the run>/<run>.h5
(for a campaign: OUT_DIR/<campaign folder>/<run name>.h5), written to a temporary name first.
Runs without /analysis are refused (run `rods analyze` first)."""
import os
import sys

import h5py
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import run_schema as rs  # noqa: E402

FINAL = (rs.POSITION, rs.THETA, rs.ID, rs.ASPECT_RATIO)
CONTACTS = (rs.CONTACT_A, rs.CONTACT_B, rs.CONTACT_FORCE, rs.CONTACT_POINT)
SERIES = (rs.SERIES_TIME, rs.SERIES_INSERTED, rs.SERIES_KINETIC_ENERGY, rs.SERIES_CONTACTS)


def copy_attrs(src, dst):
    for k, v in src.attrs.items():
        dst.attrs[k] = v


def copy_dataset(src, dst_group, name):
    data = np.asarray(src[()])
    if data.ndim == 0 or data.size < 16:
        dst_group.create_dataset(name, data=data)
    else:
        dst_group.create_dataset(name, data=data, compression="gzip", compression_opts=9, shuffle=True)
    copy_attrs(src, dst_group[name])


def copy_tree(src, dst):
    copy_attrs(src, dst)
    for name, obj in src.items():
        if isinstance(obj, h5py.Dataset):
            copy_dataset(obj, dst, name)
        else:
            copy_tree(obj, dst.create_group(name))


def run_file_of(path):
    return os.path.join(path, "run.h5") if os.path.isdir(path) else path


def target_of(out_dir, path):
    path = os.path.abspath(path)
    run_dir = path if os.path.isdir(path) else os.path.dirname(path)
    name = os.path.basename(run_dir)
    group = os.path.basename(os.path.dirname(run_dir))
    return os.path.join(out_dir, group, name + ".h5")


def export(path, target):
    src_path = run_file_of(path)
    with h5py.File(src_path, "r") as src:
        for g in (rs.SCENE, rs.ANALYSIS, rs.FINAL):
            if g not in src:
                raise ValueError(f"{src_path} has no {g}" + ("; run `rods analyze` first" if g == rs.ANALYSIS else ""))
        os.makedirs(os.path.dirname(target), exist_ok=True)
        tmp = target + ".tmp"
        with h5py.File(tmp, "w") as dst:
            copy_attrs(src, dst)
            dst.attrs["exported_from"] = os.path.abspath(src_path)
            copy_tree(src[rs.SCENE], dst.create_group(rs.SCENE))
            copy_tree(src[rs.ANALYSIS], dst.create_group(rs.ANALYSIS))
            series = dst.create_group(rs.SERIES)
            for k in SERIES:
                if k in src[rs.SERIES]:
                    copy_dataset(src[rs.SERIES][k], series, k)
            final = dst.create_group(rs.FINAL)
            copy_attrs(src[rs.FINAL], final)
            for k in FINAL:
                copy_dataset(src[rs.FINAL][k], final, k)
            if rs.FINAL_WALLS in src:
                copy_tree(src[rs.FINAL_WALLS], dst.create_group(rs.FINAL_WALLS))
            contacts = dst.create_group(rs.FINAL_CONTACTS)
            for k in CONTACTS:
                copy_dataset(src[rs.FINAL_CONTACTS][k], contacts, k)
        os.replace(tmp, target)
    return os.path.getsize(target), os.path.getsize(src_path)


def main():
    if len(sys.argv) < 3 or sys.argv[1] in ("-h", "--help"):
        print(__doc__, file=sys.stderr)
        return 0 if len(sys.argv) > 1 and sys.argv[1] in ("-h", "--help") else 2
    out_dir, failures = sys.argv[1], 0
    for path in sys.argv[2:]:
        target = target_of(out_dir, path)
        try:
            size, original = export(path, target)
            print(f"wrote {target}: {size / 1e6:.2f} MB (run file {original / 1e6:.2f} MB)")
        except (OSError, KeyError, ValueError) as exc:
            print(f"error: {path}: {exc}", file=sys.stderr)
            failures += 1
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
