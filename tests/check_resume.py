"""`rods resume` across processes: SIGINT, kill -9 during a run and kill -9 during a checkpoint
write all leave a run that resumes to the bit-identical final state of an uninterrupted run, and
the resumed run file holds the same data. Usage: check_resume.py RODS SCENE WORKDIR"""
import os
import shutil
import signal
import subprocess
import sys
import time

import h5py

from cli_checks import checkpoints, final_hash, same_output, wait_for

rods, scene, work = sys.argv[1:4]
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)


# The pile is cut at stop.max_steps = 100000, long before its KE falls 12 decades: rods reports
# it as not settled, with exit status 5.
CUT = 5


def run(args, env=None, check=CUT):
    p = subprocess.run([rods] + args, capture_output=True, text=True, env=env)
    assert p.returncode == check, (args, p.returncode, p.stdout, p.stderr)
    return p


whole = os.path.join(work, "whole")
run(["deposit", scene, "--out", whole, "--threads", "1", "--quiet"])
reference = final_hash(whole)
assert reference[1] == 100000, reference

# Every checkpoint write stalls 0.3 s with its temporary file open, so the runs below are alive
# (and mid-write at known moments) when the signals arrive.
stall = dict(os.environ, RODS_CHECKPOINT_STALL_SECONDS="0.3")

# 1. SIGINT: a clean stop with a checkpoint, exit code 130 and the resume command.
d = os.path.join(work, "sigint")
p = subprocess.Popen([rods, "deposit", scene, "--out", d, "--threads", "2", "--quiet"],
                     stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=stall)
wait_for(lambda: any(n.endswith(".h5") for n in checkpoints(d)), p, "the first checkpoint")
p.send_signal(signal.SIGINT)
out, err = p.communicate(timeout=120)
assert p.returncode == 130, (p.returncode, out, err)
assert "interrupted (signal 2)" in out and "rods resume " + d in out, out
with h5py.File(os.path.join(d, "run.h5"), "r") as f:
    assert "final" not in f, "an interrupted run has no final state"
run(["resume", d, "--threads", "2", "--quiet"])
assert final_hash(d) == reference, (final_hash(d), reference)
same_output(whole, d)

# 2. kill -9 between checkpoints (after the second one is in place).
d = os.path.join(work, "kill-run")
p = subprocess.Popen([rods, "deposit", scene, "--out", d, "--threads", "2", "--quiet"],
                     stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=stall)
wait_for(lambda: sum(n.endswith(".h5") for n in checkpoints(d)) >= 2, p, "two checkpoints")
time.sleep(0.05)
p.kill()
p.wait()
run(["resume", d, "--threads", "1", "--quiet"])
assert final_hash(d) == reference
same_output(whole, d)

# 3. kill -9 while a checkpoint is being written: the .tmp is left behind, never used.
d = os.path.join(work, "kill-write")
p = subprocess.Popen([rods, "deposit", scene, "--out", d, "--threads", "2", "--quiet"],
                     stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=stall)
wait_for(lambda: sum(n.endswith(".h5") for n in checkpoints(d)) >= 1 and
         any(n.endswith(".tmp") for n in checkpoints(d)), p, "a checkpoint write in progress")
p.kill()
p.wait()
assert any(n.endswith(".tmp") for n in checkpoints(d)), checkpoints(d)
r = run(["resume", d, "--threads", "2", "--quiet"])
assert final_hash(d) == reference
same_output(whole, d)
assert not any(n.endswith(".tmp") for n in checkpoints(d)), checkpoints(d)

# 4. Physics may not change on resume (exit code 2, the key named); a finished run extends.
p = run(["resume", d, "--set", "model.friction=0.1"], check=2)
assert "model.friction: 0.5 -> 0.1" in p.stderr, p.stderr
run(["resume", d, "--set", "stop.max_steps=110000", "--quiet"])
assert final_hash(d)[1] == 110000

# 5. A run started by another version of rods resumes with a warning naming both versions.
with h5py.File(os.path.join(d, "run.h5"), "r+") as f:
    f.attrs["version"] = "0.0.1"
p = run(["resume", d, "--set", "stop.max_steps=111000", "--quiet"])
assert "started by rods 0.0.1 and is continued by rods" in p.stderr, p.stderr
assert final_hash(d)[1] == 111000
print("resume checks passed")
