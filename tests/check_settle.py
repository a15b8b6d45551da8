"""A deposition ends only when it has settled (rods 0.6.0): rods inserted at the top of a tall box
fall for over a second, and the run does not stop while they are in the air; a relaxation cap too
short, or a step limit mid-fall, ends a run that is marked not settled (with the rods in flight
and the KE decades reached), exits with status 5, and `rods analyze` warns on it; raising the cap
on resume lets it settle. Usage: check_settle.py RODS SCENE WORKDIR"""
import os
import re
import shutil
import subprocess
import sys

import h5py

rods, scene, work = sys.argv[1:4]
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
FALL = (2 * (30.0 - 3.0) / 40.0) ** 0.5  # seconds from the insertion line (box height - d) to the floor


def run(args, check):
    p = subprocess.run([rods] + args, capture_output=True, text=True, timeout=600)
    assert p.returncode == check, (args, p.returncode, p.stdout[-3000:], p.stderr[-3000:])
    return p


def final(d):
    with h5py.File(os.path.join(d, "run.h5"), "r") as f:
        a = f["/final"].attrs
        return {k: a[k] for k in ("time", "settled", "rods_in_flight", "ke_decades", "ke_orders", "stop_reason")}


# 1. The default protocol waits for the landing, then the KE rule ends it: settled, exit 0.
d = os.path.join(work, "settles")
p = run(["deposit", scene, "--out", d, "--threads", "1", "--set", "output.progress_interval=0.05"], 0)
f = final(d)
assert f["settled"] == 1 and f["rods_in_flight"] == 0, f
assert f["stop_reason"].startswith("kinetic energy fell 3 decades below its peak after the last rod landed"), f
assert f["time"] > FALL + 0.1, f  # not before the rods have even reached the floor
assert "NOT SETTLED" not in p.stdout
assert re.search(r"the deadline is [0-9.]+ s after the last insertion", p.stdout), p.stdout
assert re.search(r"landing: \d+ of 20 rods in flight", p.stdout) or re.search(r"\(\d+ in flight\)", p.stdout), p.stdout
print("1. settled at t = %.2f s (fall %.2f s): %s" % (f["time"], FALL, f["stop_reason"]))

# 2. A cap too short: not settled, exit 5, with the count in flight; analyze warns.
d = os.path.join(work, "short-cap")
p = run(["deposit", scene, "--out", d, "--threads", "1", "--quiet", "--set", "stop.max_relax_time=0.02"], 5)
f = final(d)
assert f["settled"] == 0 and f["ke_orders"] == 3.0 and f["ke_decades"] < 1.5, f
# The cap counts from the landing: no run ends before its rods have reached the floor (the rule
# before rods 0.6.0 counted it from the last insertion, at t = 0.02 s: mid-air).
assert f["time"] >= FALL and "after the last rod landed" in f["stop_reason"], f
m = re.search(r"NOT SETTLED: (\d+) rods in flight, KE fell ([0-9.]+) of 3 decades", p.stdout)
assert m and int(m.group(1)) == f["rods_in_flight"], p.stdout
a = run(["analyze", d, "--average", "0"], 0)
assert "did not settle (not settled: %d rods in flight" % f["rods_in_flight"] in a.stderr, a.stderr
# Raising the cap on resume continues the run until it settles.
run(["resume", d, "--threads", "1", "--quiet", "--set", "stop.max_relax_time=8"], 0)
assert final(d)["settled"] == 1
print("2. short cap: not settled (%d rods in flight, KE fell %.2f of 3 decades), exit 5, analyze warned; "
      "resumed with a longer cap: settled" % (f["rods_in_flight"], f["ke_decades"]))

# 3. A step limit in mid-fall (t = 0.5 s, before any rod can reach the floor): rods in flight, but
# for those that slide along a side wall (touching a wall counts as landed).
d = os.path.join(work, "mid-fall")
p = run(["deposit", scene, "--out", d, "--threads", "1", "--quiet", "--set", "stop.max_steps=100000"], 5)
f = final(d)
assert f["time"] < FALL and f["settled"] == 0 and f["rods_in_flight"] >= 10, f
assert "NOT SETTLED: %d rods in flight" % f["rods_in_flight"] in p.stdout, p.stdout
print("3. step limit at t = 0.5 s: not settled, %d of 20 rods in flight" % f["rods_in_flight"])
print("settle checks passed")
