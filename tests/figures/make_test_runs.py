#!/usr/bin/python3
"""Small synthetic run files with the layout of `rods deposit` + `rods analyze` (docs/output.md),
for testing the figure scripts (apps/figures/).

usage: /usr/bin/python3 tests/figures/make_test_runs.py OUT_DIR
writes OUT_DIR/d2_bo0_s1.h5, d2_bo0_s2.h5 (two seeds), d5_bo1e4_s1.h5 (a Janssen fit that did not
converge, NaN bins in Q), d5_bo0_s1.h5, d2_bo0_n80_s3.h5 (d = 2, Bo = 0 with N = 80) and
no_analysis.h5 (a run not yet analysed)."""
import os
import sys

import h5py
import numpy as np


def write_run(path, d, bo, seed, rods=40, analysis=True, converged=True):
    rng = np.random.default_rng(seed * 1000 + int(d * 10) + int(bo))
    width = 20.0 * d
    # Rods in loose rows (no care for overlaps: only the drawing is tested).
    per_row = max(1, int(width // (d + 0.5)))
    i = np.arange(rods)
    x = (i % per_row + 0.5) * (width / per_row) + rng.uniform(-0.2, 0.2, rods)
    y = 0.5 + (i // per_row) * 1.3 * (1 + 0.3 * d / 2) + rng.uniform(0, 0.3, rods)
    theta = np.mod(rng.normal(0.0, 0.5, rods), np.pi)
    y_max = float(y.max() + 0.5)
    height = 3 * width

    with h5py.File(path, "w") as f:
        f.attrs["program"] = "rods"
        f.attrs["version"] = "test"
        scene = f.create_group("scene")
        scene.attrs["particles.aspect_ratio"] = float(d)
        scene.attrs["particles.count"] = np.int64(rods)
        scene.attrs["model.bond_number"] = float(bo)
        scene.attrs["model.friction"] = 0.5
        scene.attrs["box.width"] = 0.0
        scene.attrs["run.seed"] = np.int64(seed)
        scene.attrs["feed.mode"] = "drop"

        fin = f.create_group("final")
        fin.attrs["stop_reason"] = "kinetic energy"
        fin.attrs["wall_seconds"] = 1.0
        fin["position"] = np.stack([x, y], axis=1)
        fin["velocity"] = np.zeros((rods, 2))
        fin["theta"] = theta
        fin["omega"] = np.zeros(rods)
        fin["aspect_ratio"] = np.full(rods, float(d))
        fin["id"] = np.arange(rods, dtype=np.uint32)
        walls = fin.create_group("walls")
        walls["endpoints"] = np.array([[-1.0, -0.5, width + 1.0, -0.5],
                                       [-0.5, 0.0, -0.5, height],
                                       [width + 0.5, 0.0, width + 0.5, height]])
        walls["radius"] = np.full(3, 0.5)
        c = fin.create_group("contacts")
        m = 3
        c["key"] = np.arange(m, dtype=np.uint64)
        c["a"] = np.arange(m, dtype=np.uint32)
        c["b"] = np.arange(1, m + 1, dtype=np.uint32)
        c["normal"] = np.tile([0.0, 1.0], (m, 1))
        c["point"] = np.stack([x[:m], y[:m]], axis=1)
        c["overlap"] = np.full(m, 1e-3)
        c["force"] = np.tile([0.0, 1e-5], (m, 1))

        if not analysis:
            return path
        a = f.create_group("analysis")
        fraction = 0.82 - 0.04 * d / 5 - 0.05 * np.log10(1 + bo) / 4 + 0.01 * rng.normal()
        ints = dict(rods=rods, seed=seed, janssen_converged=int(converged), janssen_points=8)
        for k, v in ints.items():
            a.attrs[k] = np.int64(v)
        sm, hs = (1.9, 2.2) if bo == 0 else (1.0, 1.2)
        reals = dict(aspect_ratio=float(d), bond_number=float(bo), friction=0.5, y_max=y_max,
                     box_width=width, bulk_fraction=fraction, bulk_x0=d, bulk_y0=0.2 * y_max,
                     bulk_x1=width - d, bulk_y1=0.8 * y_max, stress_unit=1e-6 * 10 * width,
                     janssen_sigma_m=sm if converged else np.nan,
                     janssen_sigma_m_error=0.1 if converged else np.nan,
                     janssen_h_s=hs if converged else np.nan,
                     janssen_h_s_error=0.2 if converged else np.nan)
        for k, v in reals.items():
            a.attrs[k] = float(v)

        slabs = 12
        h = (np.arange(slabs) + 0.5) / slabs
        prof = fraction * (1 + 0.03 * rng.normal(size=slabs))
        prof[-1] *= 0.4
        a["density/height"] = h
        a["density/fraction"] = prof

        bins = 18
        th = (np.arange(bins) + 0.5) * np.pi / bins
        amp = 0.6 / (1 + np.log10(1 + bo))
        a["orientation/theta"] = th
        a["orientation/density"] = (1 + amp * np.cos(2 * th)) / np.pi

        r = np.arange(0.25, 3 * d, 0.5)
        q = np.exp(-r / d) * np.cos(2 * np.pi * r / d) / (1 + np.log10(1 + bo))
        pairs = rng.integers(1, 50, size=len(r)).astype(float)
        if not converged:
            q[:2] = np.nan  # bins without pairs
            pairs[:2] = 0
        a["correlation/r"] = r
        a["correlation/q"] = q
        a["correlation/pairs"] = pairs

        ph = (np.arange(bins) + 0.5) * np.pi / bins
        anis = 0.8 if bo == 0 else 0.2
        a["principal/phi"] = ph
        a["principal/density"] = (1 - anis * np.cos(2 * ph)) / np.pi  # peaks at pi/2 (vertical)

        depth = np.linspace(0.1, 2.0, 8)
        if converged:
            p = sm * (1 - np.exp(-depth / hs)) * (1 + 0.05 * rng.normal(size=len(depth)))
        else:
            p = 0.3 * depth + 0.05 * rng.normal(size=len(depth))
        a["pressure/depth"] = depth
        a["pressure/pressure"] = p
        a["pressure/rods"] = rng.integers(5, 30, size=len(depth)).astype(float)
        a["pressure/field"] = p * 0.97
        lines = np.linspace(0.05, 2.0, 20)
        weight = 0.6 * lines
        load = sm * (1 - np.exp(-lines / hs)) if converged else 0.2 * lines
        a["load/depth"] = lines
        a["load/vertical_stress"] = load
        a["load/weight"] = weight
        a["load/wall_support"] = weight - load
        a["load/rods_above"] = np.round(lines * rods / 2.0)
        bands = np.concatenate([lines - 0.025, [2.0125]])
        a["wall/depth"] = bands
        a["wall/normal_stress"] = np.full(len(bands), 0.3)  # mobilised friction 0.1 exactly
        a["wall/shear_stress"] = np.full(len(bands), 0.03)
        a.attrs["janssen_load_converged"] = np.int64(converged)
        a.attrs["janssen_load_points"] = np.int64(len(lines))
        for k, v in dict(janssen_load_sigma_m=sm, janssen_load_sigma_m_error=0.1, janssen_load_h_s=hs,
                         janssen_load_h_s_error=0.2).items():
            a.attrs[k] = float(v) if converged else np.nan

        sig = rng.normal(size=(rods, 4))
        sig[:, 2] = sig[:, 1]
        a["particle_stress/sigma"] = sig
        a["particle_stress/major"] = np.abs(sig).max(axis=1)
        a["particle_stress/minor"] = -np.abs(sig).max(axis=1)
        a["particle_stress/phi"] = rng.uniform(0, np.pi, rods)
    return path


def make_runs(out_dir):
    """Write the test files; returns (analysed paths, path without /analysis)."""
    os.makedirs(out_dir, exist_ok=True)
    j = lambda name: os.path.join(out_dir, name)  # noqa: E731
    runs = [write_run(j("d2_bo0_s1.h5"), 2, 0.0, 1),
            write_run(j("d2_bo0_s2.h5"), 2, 0.0, 2),
            write_run(j("d5_bo1e4_s1.h5"), 5, 1e4, 1, rods=50, converged=False),
            write_run(j("d5_bo0_s1.h5"), 5, 0.0, 1, rods=50),
            write_run(j("d2_bo0_n80_s3.h5"), 2, 0.0, 3, rods=80)]  # another N: another table row
    bare = write_run(j("no_analysis.h5"), 3, 1e3, 1, analysis=False)
    return runs, bare


if __name__ == "__main__":
    if len(sys.argv) != 2:
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    runs, bare = make_runs(sys.argv[1])
    for p in runs + [bare]:
        print(p)
