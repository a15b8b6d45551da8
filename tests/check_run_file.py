"""Reads a rods run file with h5py and checks the documented layout (docs/output.md)."""
import sys

import h5py
import numpy as np

f = h5py.File(sys.argv[1], "r")
assert f.attrs["program"] == "rods", f.attrs["program"]
assert "[particles]" in f.attrs["scene_toml"]
n = int(f["/scene"].attrs["particles.count"])
snaps = sorted(f["/snapshots"].keys())
assert len(snaps) >= 2, snaps
for name in snaps + ["../final"]:
    g = f["/snapshots/" + name] if name != "../final" else f["/final"]
    c = int(g.attrs["count"])
    assert g["position"].shape == (c, 2), g["position"].shape
    assert g["velocity"].shape == (c, 2)
    for key in ("theta", "omega", "aspect_ratio", "id"):
        assert g[key].shape == (c,), (key, g[key].shape)
    assert np.all(np.isfinite(g["position"][:]))
    # The cores for viewers (run.xmf): a rod's two ends, its radius, the wrapped orientation.
    assert g["core/points"].shape == (2 * c, 2) and g["core/radius"].shape == (2 * c,)
    assert g["core/cells"].shape == (4 * c,) and g["core/orientation"].shape == (c,)
    assert np.allclose(g["core/points"][:].reshape(-1, 2, 2).mean(axis=1), g["position"][:], atol=1e-4)
    o = g["core/orientation"][:]
    assert np.all((o >= 0) & (o < np.pi)), o
final = f["/final"]
assert final["position"].shape == (n, 2)
assert final["position"].compression == "gzip"
assert np.all(final["position"][:, 1] > 0), "rods below the floor"
contacts = final["contacts"]
m = contacts["key"].shape[0]
assert contacts["force"].shape == (m, 2) and contacts["a"].shape == (m,)
assert contacts["network_points"].shape == (3 * m, 2) and contacts["network_cells"].shape == (m, 3)
for key in ("normal_force", "tangential_force", "cohesive"):
    assert contacts[key].shape == (m,), key
t = f["/series/time"][:]
assert np.all(np.diff(t) > 0), "series time must increase"
assert f["/series/inserted"][-1] == n
print(f"ok: {n} rods, {len(snaps)} snapshots, {m} contacts, {len(t)} series rows")
