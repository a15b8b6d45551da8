"""Nothing is lost, whatever a user does (new processes, real files): two writers on one run folder
(deposit, resume, analyze, campaign: one refuses with the holder's pid, the other's data is
complete); deposit refuses to replace a run; resume of a finished run changes nothing; kill -9
and SIGINT during analyze leave the previous analysis; a full disk (a file size limit, which makes
write(2) fail as a full disk does; and a real small tmpfs where mounting is allowed) during
deposit, resume and analyze leaves the run file and the last checkpoint intact, exits non-zero
without a crash, and the run resumes to the bit-identical state of an uninterrupted one; kill -9 inside a run file
flush leaves every dataset readable and the resume loses nothing; and the
messages for bad input, by text and exit code.

Usage: check_data_safety.py RODS SCENE WORKDIR"""
import hashlib
import os
import random
import resource
import shutil
import signal
import subprocess
import sys
import tempfile
import time

import h5py
import numpy as np

from cli_checks import checkpoints, final_hash, same_output, wait_for

rods, scene, work = sys.argv[1:4]
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
STALL = dict(os.environ, RODS_CHECKPOINT_STALL_SECONDS="1.0")  # keeps a run alive mid-checkpoint


# The pile is cut at stop.max_steps = 100000, long before its KE falls 12 decades: a deposit or
# resume that ran to that stop exits with 5 (not settled).
CUT = 5


def run(args, check=0, env=None, limit=None, timeout=300):
    """Runs rods; `limit` caps the size of any file it writes (bytes), as a full disk would."""
    def cap():
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)  # EFBIG instead of death
        resource.setrlimit(resource.RLIMIT_FSIZE, (limit, resource.RLIM_INFINITY))
    p = subprocess.run([rods] + args, capture_output=True, text=True, env=env, timeout=timeout,
                       preexec_fn=cap if limit else None)
    if check is not None:
        assert p.returncode == check, (args, p.returncode, p.stdout[-2000:], p.stderr[-2000:])
    return p


def start(args, env=None):
    return subprocess.Popen([rods] + args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)


def md5(path):
    with open(path, "rb") as f:
        return hashlib.md5(f.read()).hexdigest()


def folder_state(d):
    """Every file of a run folder (but the lock's text) with its content hash."""
    out = {}
    for root, _, files in os.walk(d):
        for n in files:
            if n != ".rods.lock":
                p = os.path.join(root, n)
                out[os.path.relpath(p, d)] = md5(p)
    return out


def mid_checkpoint(d):
    return any(n.endswith(".tmp") for n in checkpoints(d))


def busy(p, holder):
    assert p.returncode == 2, (p.returncode, p.stderr)
    assert "is in use by another rods process (pid %d" % holder.pid in p.stderr, p.stderr
    assert "nothing was changed" in p.stderr, p.stderr


# Snapshots every 0.01 s so that a file size limit of a few hundred kB is reached mid-run.
OUT = ["--set", "output.snapshot_interval=0.01"]
whole = os.path.join(work, "whole")
run(["deposit", scene, "--out", whole, "--threads", "1", "--quiet"] + OUT, check=CUT)
reference = final_hash(whole)
assert reference[1] == 100000, reference

# 1. A second process on a live run folder is refused and changes nothing.
d = os.path.join(work, "live")
p = start(["deposit", scene, "--out", d, "--threads", "1", "--quiet"] + OUT, env=STALL)
wait_for(lambda: mid_checkpoint(d), p, "a checkpoint write")
busy(run(["deposit", scene, "--out", d, "--quiet"], check=None), p)
busy(run(["deposit", scene, "--out", d, "--quiet", "--overwrite"], check=None), p)
busy(run(["resume", d, "--quiet"], check=None), p)
busy(run(["analyze", d, "--average", "0"], check=None), p)
out, err = p.communicate(timeout=300)
assert p.returncode == CUT, (out, err)
assert final_hash(d) == reference
same_output(whole, d)
print("1. second deposit, resume, analyze on a live run: refused")

# 2. Two resumes at once: one refuses, the other completes the run.
d = os.path.join(work, "two-resumes")
p = start(["deposit", scene, "--out", d, "--threads", "1", "--quiet"] + OUT, env=STALL)
wait_for(lambda: len([n for n in checkpoints(d) if n.endswith(".h5")]) >= 1, p, "the first checkpoint")
p.send_signal(signal.SIGINT)
p.communicate(timeout=120)
assert p.returncode == 130
r1 = start(["resume", d, "--threads", "1", "--quiet"], env=STALL)
wait_for(lambda: mid_checkpoint(d), r1, "the resumed run's checkpoint")
busy(run(["resume", d, "--quiet"], check=None), r1)
out, err = r1.communicate(timeout=300)
assert r1.returncode == CUT, (out, err)
assert final_hash(d) == reference
same_output(whole, d)
print("2. two resumes: one refused, the other's run complete")

# 3. Two campaigns on one folder.
camp = os.path.join(work, "campaign.toml")
with open(camp, "w") as f:
    f.write('[campaign]\nname = "c"\nout = "%s"\naspect_ratios = [3.0]\nbond_numbers = [100.0]\n'
            'seeds = [1]\naverage_seconds = 0\n[scene]\n' % os.path.join(work, "camp"))
    for line in open(scene):
        if "=" in line and not line.startswith("#"):
            key, value = (x.strip() for x in line.split("=", 1))
            section = current
            if key not in ("aspect_ratio", "bond_number"):
                f.write('"%s.%s" = %s\n' % (section, key, value))
        elif line.startswith("["):
            current = line.strip()[1:-1]
c1 = start(["campaign", camp, "--quiet"], env=STALL)
wait_for(lambda: mid_checkpoint(os.path.join(work, "camp", "d3_bo100_seed1")), c1, "the campaign's run")
busy(run(["campaign", camp, "--quiet"], check=None), c1)
out, err = c1.communicate(timeout=600)
assert c1.returncode in (0, 1), (c1.returncode, out, err)  # 1 only if the figures could not be made
assert "1 of 1 runs finished and analysed" in out, out
print("3. two campaigns: one refused, the other finished")

# 4. deposit does not replace a run; --overwrite does, old outputs included.
before = folder_state(whole)
p = run(["deposit", scene, "--out", whole, "--quiet"], check=2)
assert "already holds a run" in p.stderr and "rods resume " + whole in p.stderr and "--overwrite" in p.stderr, p.stderr
assert folder_state(whole) == before
d = os.path.join(work, "overwrite")
shutil.copytree(whole, d)
run(["analyze", d, "--average", "0"])
assert os.path.isdir(os.path.join(d, "analysis"))
run(["deposit", scene, "--out", d, "--quiet", "--overwrite", "--set", "stop.max_steps=20000"], check=CUT)
assert not os.path.exists(os.path.join(d, "analysis")), "the old run's CSV files were left"
assert checkpoints(d) == ["step_000000010000.h5", "step_000000020000.h5"], checkpoints(d)  # the new run's only
with h5py.File(os.path.join(d, "run.h5"), "r") as f:
    assert "analysis" not in f and int(f["/final"].attrs["step"]) == 20000
print("4. deposit refuses an existing run; --overwrite replaces all of it")

# 5. Resume of a finished run changes nothing (three times); a step limit below the run's step is refused.
for _ in range(3):  # exit 5 as the deposit's: it is finished, but not settled
    p = run(["resume", whole, "--quiet"], check=CUT)
    assert "is finished" in p.stdout and "not settled" in p.stdout and "nothing was changed" in p.stdout, p.stdout
assert run(["resume", whole, "--set", "stop.max_steps=100000"], check=CUT).stdout.count("is finished") == 1
p = run(["resume", whole, "--set", "stop.max_steps=50000"], check=2)
assert "stop.max_steps = 50000 is below the step the run has reached, 100000" in p.stderr, p.stderr
assert folder_state(whole) == before
print("5. resume of a finished run: a no-op; cutting it back: refused")

# 6. kill -9 during analyze, at random moments: the previous analysis (or none) stays whole.
d = os.path.join(work, "kill-analyze")
shutil.copytree(whole, d)
t0 = time.time()
run(["analyze", d, "--average", "0"])
took = time.time() - t0
rng = random.Random(3)
kills = mid_write = 0
rewrite = os.path.join(d, "run.h5.rewrite")
while mid_write < 3 and kills < 60:  # until three kills landed while the new file was being written
    if os.path.exists(rewrite):
        os.remove(rewrite)  # so that one found after the kill was this kill's (analyze removes stale ones too)
    a = start(["analyze", d, "--average", "0"])
    time.sleep(rng.uniform(0.2, 1.0) * took)
    a.kill()
    a.wait()
    kills += 1
    mid_write += os.path.exists(rewrite)
    with h5py.File(os.path.join(d, "run.h5"), "r") as f:
        assert f["/final"].attrs["state_hash"] == reference[0]
        assert int(f["/analysis"].attrs["rods"]) == 40
        assert len(f["/analysis/particle_stress/phi"]) == 40
assert mid_write >= 1, "no kill landed during the write (%d kills)" % kills
run(["analyze", d, "--average", "0"])
assert not os.path.exists(os.path.join(d, "run.h5.rewrite"))
# SIGINT while averaging: a prompt stop (130), the file as it was.
state = md5(os.path.join(d, "run.h5"))
a = start(["analyze", d, "--average", "20", "--threads", "1"])
time.sleep(1.5)
a.send_signal(signal.SIGINT)
out, err = a.communicate(timeout=30)
assert a.returncode == 130, (a.returncode, out, err)
assert "interrupted (signal 2)" in err and "nothing was written" in err, err
assert md5(os.path.join(d, "run.h5")) == state
print("6. kill -9 during analyze (%d kills, %d during the write) and SIGINT: the previous analysis intact"
      % (kills, mid_write))

# 7. A full disk, as a file size limit (no privileges needed). The deposit sees the run file near
# the limit and stops with a checkpoint while both still fit (write failures themselves are
# tested in-process by test_durable_writes).
d = os.path.join(work, "full-limit")
p = run(["deposit", scene, "--out", d, "--threads", "1", "--quiet"] + OUT, check=None, limit=400_000)
assert p.returncode == 1, (p.returncode, p.stderr)  # an error, never a crash (-11) or signal
assert "is near this process's file size limit (ulimit -f)" in p.stderr and "rods resume " + d in p.stderr, p.stderr
newest = os.path.join(d, "checkpoints", checkpoints(d)[-1])
assert "continue from it with" in run(["info", newest]).stdout
with h5py.File(os.path.join(d, "run.h5"), "r") as f:
    assert len(f["/series/time"]) > 0
size = os.path.getsize(os.path.join(d, "run.h5"))
before = folder_state(d)
p = run(["resume", d, "--quiet"], check=None, limit=size // 2)  # the rebuild's copy cannot fit
assert p.returncode == 1 and "file size limit (ulimit -f)" in p.stderr and "nothing was changed" in p.stderr, p.stderr
assert folder_state(d) == before
run(["resume", d, "--threads", "1", "--quiet"], check=CUT)
assert final_hash(d) == reference
same_output(whole, d)
before = folder_state(d)
p = run(["analyze", d, "--average", "0"], check=None, limit=os.path.getsize(os.path.join(d, "run.h5")) // 2)
assert p.returncode == 1 and "file size limit" in p.stderr, (p.returncode, p.stderr)
assert folder_state(d) == before
print("7. file size limit during deposit, resume and analyze: files intact, run resumed bit-identical")

# 7b. A snapshot damaged inside the run file: resume keeps the old file under a name of its own
# (never replacing an earlier one), says what was lost, and the run still ends bit-identical.
def damage_snapshot(path, k):
    with h5py.File(path, "r") as f:
        ds = f["snapshots/%06d/position" % k]
        offset, size = ds.id.get_chunk_info(0).byte_offset, ds.id.get_chunk_info(0).size
    with open(path, "r+b") as f:
        f.seek(offset)
        f.write(b"\xff" * size)  # the chunk no longer inflates


d = os.path.join(work, "damaged-snapshot")
p = start(["deposit", scene, "--out", d, "--threads", "1", "--quiet"] + OUT, env=STALL)
wait_for(lambda: len([n for n in checkpoints(d) if n.endswith(".h5")]) >= 2, p, "two checkpoints")
p.send_signal(signal.SIGINT)
p.communicate(timeout=120)
damage_snapshot(os.path.join(d, "run.h5"), 3)
p = run(["resume", d, "--threads", "1", "--quiet"], check=CUT)
assert "not recovered: snapshots from /snapshots/000003 on" in p.stderr, p.stderr
assert "kept as " + os.path.join(d, "run.h5.damaged") in p.stderr, p.stderr
assert final_hash(d) == reference
first = md5(os.path.join(d, "run.h5.damaged"))
damage_snapshot(os.path.join(d, "run.h5"), 1)
p = run(["resume", d, "--threads", "1", "--quiet", "--set", "stop.max_steps=101000"], check=CUT)
assert "kept as " + os.path.join(d, "run.h5.damaged.2") in p.stderr, p.stderr
assert md5(os.path.join(d, "run.h5.damaged")) == first, "an earlier damaged file was replaced"
print("7b. damaged snapshots: kept as run.h5.damaged and .damaged.2, the loss named, the run bit-identical")

# 7c. kill -9 inside a run file flush, after its data are written and before HDF5 writes its
# index of them (the hook holds the flush there). With HDF5's default file space strategy the
# bytes of a series chunk just moved were taken by the next column's new chunk, and the index on
# disk still pointed at them: 13 of 17 such kills left a series unreadable. The run file
# reuses no freed space, so the last flushed state stays whole and the resume loses nothing.
def every_dataset_readable(path):
    bad = []
    with h5py.File(path, "r") as f:
        def visit(name, obj):
            if isinstance(obj, h5py.Dataset):
                try:
                    obj[()]
                except Exception as e:  # h5py raises OSError or RuntimeError for damaged chunks
                    bad.append("%s (%s)" % (name, e))
        f.visititems(visit)
    return bad


HOLD = dict(os.environ, RODS_RUN_FILE_STALL_SECONDS="1.0")
for flushes in (12, 16):  # the first checkpoint is at step 10000, about the 11th flush
    d = os.path.join(work, "kill-in-flush-%d" % flushes)
    p = start(["deposit", scene, "--out", d, "--threads", "1", "--quiet"] + OUT, env=HOLD)
    held = 0
    for line in p.stderr:
        held += "rods: test hook: run file flush held" in line
        if held == flushes:
            break
    p.kill()
    p.wait()
    assert held == flushes, "the run ended after %d held flushes" % held
    assert checkpoints(d), "no checkpoint before the kill"
    bad = every_dataset_readable(os.path.join(d, "run.h5"))
    assert not bad, "killed in flush %d: unreadable %s" % (flushes, bad)
    p = run(["resume", d, "--threads", "1", "--quiet"], check=CUT)
    assert "not recovered" not in p.stderr and "damaged" not in p.stderr, p.stderr
    assert final_hash(d) == reference
    same_output(whole, d)
print("7c. kill -9 inside run file flushes 12 and 16: every dataset readable, resume lost nothing, bit-identical")

# 8. A real full disk: a small tmpfs, where this process may mount one (root, CAP_SYS_ADMIN).
mnt = tempfile.mkdtemp(dir=work)
mounted = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=1m", "tmpfs", mnt], capture_output=True).returncode == 0
if not mounted:
    print("8. real tmpfs: not run (mounting a tmpfs is not allowed here); 7 covered the same paths")
else:
    try:
        d = os.path.join(mnt, "r")
        p = run(["deposit", scene, "--out", d, "--threads", "1", "--quiet"] + OUT, check=None)
        assert p.returncode in (1, 3), (p.returncode, p.stderr)
        assert "nearly full" in p.stderr or "no space left" in p.stderr, p.stderr
        before = folder_state(d)
        with open(os.path.join(mnt, "fill"), "wb") as f:  # leave almost nothing
            try:
                f.write(b"\0" * (1 << 20))
            except OSError:
                pass
        p = run(["resume", d, "--quiet"], check=None)
        assert p.returncode in (1, 3) and "no space left" in p.stderr, (p.returncode, p.stderr)
        assert folder_state(d) == before
        os.remove(os.path.join(mnt, "fill"))
        subprocess.run(["mount", "-o", "remount,size=64m", mnt], check=True)
        run(["resume", d, "--threads", "1", "--quiet"], check=CUT)
        assert final_hash(d) == reference
        same_output(whole, d)
        print("8. real 1 MB tmpfs: stopped with a checkpoint, resume refused while full, then bit-identical")
    finally:
        subprocess.run(["umount", mnt])

# 9. Messages for bad input: the key or the problem named, exit status 2.
big = os.path.join(work, "big.toml")
with open(big, "w") as f:
    f.write("# " + "x" * (1 << 20) + "\n")
foreign = os.path.join(work, "foreign.h5")
with h5py.File(foreign, "w") as f:
    f["x"] = np.arange(3)
ckpt = os.path.join(whole, "checkpoints", checkpoints(whole)[-1])
o = ["--out", os.path.join(work, "never")]
cases = [
    (["deposit", ""] + o, "scene file '': an empty name"),
    (["deposit", work] + o, "not a regular file (a folder)"),
    (["deposit", "/dev/zero"] + o, "not a regular file (a device"),
    (["deposit", big] + o, "more than the 1048576 a scene file may have"),
    (["deposit", "--set", "box.width=1e300"] + o, "box.width = 1e+300"),
    (["deposit", "--set", "box.height=1e300"] + o, "box.height = 1e+300"),
    (["deposit", "--set", "feed.drop_height=1e300"] + o, "feed.drop_height = 1e+300"),
    (["deposit", "--set", "particles.count=16000000"] + o, "particles.count = 16000000"),
    (["deposit", "--set", "model.density=1e300"] + o, "above stop.max_overlap"),
    (["deposit", "--set", "feed.max_speed=1e200", "--dt", "auto"] + o, "--dt auto: this scene's safe time step"),
    (["deposit", "--set", "particles.aspect_ratio=3", "--set", "box.width=3.001"] + o, "must be at least d + 0.01 = 3.01"),
    (["deposit", "--threads", "abc"] + o, "--threads"),
    (["deposit", "--no-such-option"] + o, "no-such-option"),
    (["resume"], "run is required"),
    (["analyze", foreign], "is not a rods run file"),
    (["analyze", ckpt], "is a rods checkpoint, not a run file"),
    (["analyze", whole, "--average", "1e300"], "to 100 (the longest window)"),
    (["info", foreign], "not a rods run file or checkpoint"),
]
for args, text in cases:
    p = run(args, check=None, timeout=60)
    assert p.returncode == 2 and text in p.stderr, (args, p.returncode, p.stderr[-600:])
assert not os.path.exists(os.path.join(work, "never")), "a refused deposit created its folder"
p = run(["info", ckpt])
assert "rods checkpoint" in p.stdout and "step 100000" in p.stdout, p.stdout
print("9. bad input: %d messages checked" % len(cases))
print("data safety checks passed")
