"""apps/figures/export_results.py on a real tiny run: the compact file holds the analysis, the
final packing and the series exactly, no snapshots, is much smaller, and the figure scripts read it.
Usage: check_export.py RODS SCENE SRC_DIR WORKDIR"""
import os
import shutil
import subprocess
import sys

import h5py
import numpy as np

rods, scene, src, work = sys.argv[1:5]
shutil.rmtree(work, ignore_errors=True)
run = os.path.join(work, "campaign", "tiny")
r = subprocess.run([rods, "deposit", scene, "--out", run, "--quiet"], capture_output=True, text=True, timeout=600)
assert r.returncode in (0, 5), r.stderr  # 5: cut by stop.max_steps, still a final state
script = os.path.join(src, "apps", "figures", "export_results.py")
results = os.path.join(work, "results")

# Not analysed yet: refused, nothing written.
r = subprocess.run(["/usr/bin/python3", script, results, run], capture_output=True, text=True)
assert r.returncode == 1 and "rods analyze" in r.stderr, (r.returncode, r.stderr)
assert not os.path.exists(os.path.join(results, "campaign", "tiny.h5"))

r = subprocess.run([rods, "analyze", run, "--average", "0"], capture_output=True, text=True, timeout=600)
assert r.returncode == 0, r.stderr
r = subprocess.run(["/usr/bin/python3", script, results, run], capture_output=True, text=True)
assert r.returncode == 0, r.stderr
out = os.path.join(results, "campaign", "tiny.h5")
assert os.path.getsize(out) < 0.5 * os.path.getsize(os.path.join(run, "run.h5")), r.stdout
assert not os.path.exists(out + ".tmp")

with h5py.File(os.path.join(run, "run.h5"), "r") as a, h5py.File(out, "r") as b:
    assert "snapshots" not in b and "averaged_packing" not in b
    assert dict(a.attrs)["version"] == dict(b.attrs)["version"]
    assert dict(a["scene"].attrs).keys() == dict(b["scene"].attrs).keys()
    names = []
    a["analysis"].visit(names.append)
    for n in names:
        if isinstance(a["analysis"][n], h5py.Dataset):
            x, y = a["analysis"][n][()], b["analysis"][n][()]
            assert np.array_equal(x, y, equal_nan=True), n
    for k, v in a["analysis"].attrs.items():
        w = b["analysis"].attrs[k]
        assert (v == w) or (isinstance(v, float) and np.isnan(v) and np.isnan(w)), k
    for k in ("position", "theta", "id", "aspect_ratio", "contacts/a", "contacts/b", "contacts/force",
              "contacts/point", "walls/endpoints"):
        assert np.array_equal(a["final"][k][()], b["final"][k][()]), k
    assert b["final"].attrs["state_hash"] == a["final"].attrs["state_hash"]
    for k in ("time", "inserted", "kinetic_energy", "contacts"):
        assert np.array_equal(a["series"][k][()], b["series"][k][()]), k

# The figure scripts read the compact file as a run file.
figs = os.path.join(work, "figures")
r = subprocess.run(["/usr/bin/python3", os.path.join(src, "apps", "figures", "make_all.py"), figs, out],
                   capture_output=True, text=True, timeout=600)
assert r.returncode == 0, r.stderr
assert os.path.getsize(os.path.join(figs, "snapshots.png")) > 1000
print("export: analysis, final packing and series kept exactly; figures drawn from the compact file")
