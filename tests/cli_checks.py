"""Helpers shared by the command-line tests that compare run folders (check_resume.py,
check_data_safety.py): the final state, the run file's data, the checkpoints, waiting for a run."""
import os
import time

import h5py
import numpy as np


def final_hash(d):
    with h5py.File(os.path.join(d, "run.h5"), "r") as f:
        return f["/final"].attrs["state_hash"], int(f["/final"].attrs["step"])


def same_output(a, b):
    """The run files of folders a and b hold the same series, snapshots and final state."""
    with h5py.File(os.path.join(a, "run.h5"), "r") as fa, h5py.File(os.path.join(b, "run.h5"), "r") as fb:
        for s in ("time", "inserted", "kinetic_energy", "contacts", "max_overlap"):
            assert np.array_equal(fa["series"][s][:], fb["series"][s][:]), s
        assert sorted(fa["snapshots"]) == sorted(fb["snapshots"])
        for s in fa["snapshots"]:
            for k in ("position", "velocity", "theta", "omega", "id"):
                assert np.array_equal(fa["snapshots"][s][k][:], fb["snapshots"][s][k][:]), (s, k)
        for k in ("position", "theta", "contacts/force"):
            assert np.array_equal(fa["final"][k][:], fb["final"][k][:]), k


def checkpoints(d):
    c = os.path.join(d, "checkpoints")
    return sorted(os.listdir(c)) if os.path.isdir(c) else []


def wait_for(pred, proc, what, timeout=120):
    t0 = time.time()
    while not pred():
        assert proc.poll() is None, f"the run ended before {what}: {proc.communicate()}"
        assert time.time() - t0 < timeout, f"timed out waiting for {what}"
        time.sleep(0.01)


def viewer_run(rods, scene, out):
    """A short run of the tiny scene for the viewer tests (run.xmf, the movie): 12 cohesive rods on
    the floor, relaxed for 0.3 s only (so exit status 5, not settled, is expected)."""
    import subprocess
    r = subprocess.run([rods, "deposit", scene, "--out", out, "--overwrite", "--quiet",
                        "--set", "stop.max_relax_time=0.3", "--set", "model.bond_number=100"],
                       capture_output=True, text=True, timeout=600)
    assert r.returncode in (0, 5), (r.returncode, r.stdout, r.stderr)
    return out
