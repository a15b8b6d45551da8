"""`rods campaign --scheduler slurm` on a real one-node Slurm cluster started here (Debian's
slurmctld, slurmd, slurm-client and munge, as root, all state under WORKDIR, stopped by pid at
the end). The 2-run tiny campaign is submitted from a folder whose name has a space; task 0 is
requeued mid-run with `scontrol requeue`; the tasks run under a one-minute time limit, which
task 0 outlasts: it checkpoints on the time limit signal and requeues itself; both finish, the summary
job follows them, and both final state hashes equal those of the same campaign run locally.
Usage: check_slurm.py RODS CAMPAIGN_TOML WORKDIR. Exit 77 (ctest: skipped) without Slurm or root."""
import os
import shutil
import signal
import socket
import subprocess
import sys
import time

from cli_checks import final_hash

SKIP = 77
rods, campaign_src, work = sys.argv[1:4]

missing = [t for t in ("munged", "mungekey", "slurmctld", "slurmd", "sbatch", "scontrol", "squeue", "setsid")
           if shutil.which(t) is None and not os.path.exists("/usr/sbin/" + t)]
if missing:
    print("SKIP: Slurm is not installed (missing %s; apt-get install slurmctld slurmd slurm-client munge)"
          % ", ".join(missing))
    sys.exit(SKIP)
if os.geteuid() != 0:
    print("SKIP: the one-node Slurm cluster of this test runs as root (munged --force, SlurmUser=root)")
    sys.exit(SKIP)

shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
daemons = []  # (name, Popen), stopped in reverse order


def sbin(name):
    return shutil.which(name) or "/usr/sbin/" + name


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def wait_until(pred, what, timeout=300, every=0.5, during=None):
    t0 = time.time()
    while True:
        got = pred()
        if got:
            return got
        for name, p in daemons:
            assert p.poll() is None, "%s died (exit %s), see %s" % (name, p.returncode, logs)
        assert time.time() - t0 < timeout, "timed out waiting for " + what
        if during:
            during()
        time.sleep(every)


def out(args):
    return subprocess.run(args, capture_output=True, text=True, env=env).stdout


def stop_cluster():
    for job in out(["squeue", "-h", "-o", "%A"]).split():
        subprocess.run(["scancel", job], env=env)
    for name, p in reversed(daemons):
        if p.poll() is None:
            p.send_signal(signal.SIGTERM)
            try:
                p.wait(timeout=60)
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait()


# The tiny campaign with a checkpoint every 40000 steps, so that a run is requeued mid-run.
with open(campaign_src) as f:
    text = f.read()
text += '"checkpoint.every_steps" = 40000\n'
tiny = os.path.join(work, "campaign tiny.toml")
with open(tiny, "w") as f:
    f.write(text)

# 1. The reference: the same campaign run locally.
local = os.path.join(work, "local")
os.makedirs(local)
p = subprocess.run([rods, "campaign", tiny, "--quiet"], cwd=local, capture_output=True, text=True)
assert p.returncode == 0, (p.returncode, p.stdout, p.stderr)
runs = ["d3_bo0_seed1", "d3_bo1e3_seed1"]
reference = {r: final_hash(os.path.join(local, "campaign-tiny", r)) for r in runs}

# 2. The cluster: munge with its own key and socket, slurmctld and slurmd on free ports.
state, logs = os.path.join(work, "state"), os.path.join(work, "log")
for d in ("munge", "state", "spool", "log"):
    os.makedirs(os.path.join(work, d))
sock = os.path.join(work, "munge", "munge.sock")
key = os.path.join(work, "munge", "munge.key")
subprocess.run([sbin("mungekey"), "--create", "--keyfile=" + key], check=True)
os.chmod(key, 0o600)
host = socket.gethostname().split(".")[0]
conf = os.path.join(work, "slurm.conf")
with open(conf, "w") as f:
    f.write("""ClusterName=rodstest
SlurmctldHost={host}(127.0.0.1)
SlurmctldPort={ctld_port}
SlurmdPort={d_port}
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket={sock}
CredType=cred/munge
StateSaveLocation={work}/state
SlurmdSpoolDir={work}/spool
SlurmctldPidFile={work}/slurmctld.pid
SlurmdPidFile={work}/slurmd.pid
SlurmctldLogFile={work}/log/slurmctld.log
SlurmdLogFile={work}/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
NodeName={host} NodeAddr=127.0.0.1 CPUs=2 State=UNKNOWN
PartitionName=debug Nodes=ALL Default=YES MaxTime=INFINITE State=UP
""".format(host=host, ctld_port=free_port(), d_port=free_port(), sock=sock, work=work))
env = dict(os.environ, SLURM_CONF=conf)
# Every checkpoint write stalls, so that run 0 is alive when the test requeues it and then
# outlasts its time limit's signal (Slurm checks every 30 s: 10 to 40 s after a start; its
# 15 checkpoints of 4 s leave at least 50 s after the first).
env["RODS_CHECKPOINT_STALL_SECONDS"] = "4"


def start(name, args):
    log = open(os.path.join(logs, name + ".out"), "w")
    daemons.append((name, subprocess.Popen(args, stdout=log, stderr=subprocess.STDOUT, env=env)))


try:
    start("munged", [sbin("munged"), "--foreground", "--force", "--socket=" + sock, "--key-file=" + key,
                     "--log-file=" + os.path.join(logs, "munged.log"),
                     "--pid-file=" + os.path.join(work, "munge", "munged.pid"),
                     "--seed-file=" + os.path.join(work, "munge", "seed")])
    wait_until(lambda: os.path.exists(sock), "munged's socket", timeout=60)
    start("slurmctld", [sbin("slurmctld"), "-D", "-i", "-f", conf])
    start("slurmd", [sbin("slurmd"), "-D", "-f", conf, "-N", host])
    wait_until(lambda: "idle" in out(["sinfo", "-h", "-o", "%T"]), "the node to be idle", timeout=120)
    print("1. one-node Slurm cluster up (%s)" % host)

    # 3. The campaign from a folder with a space in its name.
    side = os.path.join(work, "slurm side")
    os.makedirs(side)
    campaign = os.path.join(side, "campaign tiny.toml")
    shutil.copy(tiny, campaign)
    p = subprocess.run([rods, "campaign", campaign, "--scheduler", "slurm", "--submit", "--sbatch-option=--time=1",
                        "--signal-before", "50"],
                       cwd=side, capture_output=True, text=True, env=env)
    assert p.returncode == 0, (p.returncode, p.stdout, p.stderr)
    assert "submitted: array job" in p.stdout, p.stdout
    camp = os.path.join(side, "campaign-tiny")
    with open(os.path.join(camp, "slurm", "jobs.txt")) as f:
        jobs = dict(line.split() for line in f)
    array, summary = jobs["array"], jobs["summary"]
    print("2. submitted: array %s, summary %s" % (array, summary))

    def queue():
        return dict(line.split()[:2] for line in out(["squeue", "-h", "-r", "-o", "%i %T %r"]).splitlines())

    # 4. Task 0 requeued after its first checkpoint.
    run0 = os.path.join(camp, runs[0])
    wait_until(lambda: queue().get(array + "_0") == "RUNNING" and os.path.isdir(os.path.join(run0, "checkpoints"))
               and any(n.endswith(".h5") for n in os.listdir(os.path.join(run0, "checkpoints"))),
               "task 0's first checkpoint")
    subprocess.run(["scontrol", "requeue", array + "_0"], check=True, env=env)
    wait_until(lambda: queue().get(array + "_0") == "PENDING", "task 0 back in the queue")
    st = subprocess.run([rods, "campaign", campaign, "--status"], cwd=side, capture_output=True, text=True, env=env)
    assert st.returncode == 0, st
    print(st.stdout)
    line0 = [l for l in st.stdout.splitlines() if runs[0] in l][0]
    assert "waiting" in line0 and array + "_0" in line0, st.stdout
    print("3. task 0 requeued mid-run; --status says: " + line0.strip())

    # 5. Slurm holds a requeued job back for 2 minutes (BeginTime): the test lets it start after
    # 10 s. Not at once: a start before slurmd has finished with the job's last run is refused
    # ("Job credential revoked") and ends the job.
    held_since = {}

    def hurry():
        for line in out(["squeue", "-h", "-r", "-o", "%i %r"]).splitlines():
            job, reason = line.split()[:2]
            if reason != "BeginTime":
                held_since.pop(job, None)
                continue
            held_since.setdefault(job, time.time())
            if time.time() - held_since[job] > 10:
                subprocess.run(["scontrol", "update", "JobId=" + job, "StartTime=now"], env=env)
                del held_since[job]

    wait_until(lambda: not out(["squeue", "-h", "-o", "%i"]).strip(), "the array and the summary job to end",
               timeout=600, every=1, during=hurry)

    # 6. Both runs finished; task 0 resumed; hashes as local; the summary job ran after them.
    for r in runs:
        got = final_hash(os.path.join(camp, r))
        assert got == reference[r], (r, got, reference[r])
    with open(os.path.join(run0, "log.txt")) as f:
        log0 = f.read()
    assert "rods campaign" in log0 and " resume " in log0, log0
    with open(os.path.join(camp, "slurm", "task_0.out")) as f:
        task0 = f.read()
    assert "REQUEUE" in task0, task0
    # The time limit signal came and task 0 requeued itself after its checkpoint.
    with open(os.path.join(camp, "slurm", "task_1.out")) as f:
        task1 = f.read()
    assert "stopped with a checkpoint before the time limit: requeueing task %s_0" % array in task0, task0
    assert "TIME LIMIT" not in task0 + task1, "a task was killed at its time limit"
    with open(os.path.join(camp, "summary.csv")) as f:
        assert len(f.read().splitlines()) == 3, "summary.csv: a header and 2 runs"
    assert os.path.exists(os.path.join(camp, "slurm", "summary_%s.out" % summary))
    st = subprocess.run([rods, "campaign", campaign, "--status"], cwd=side, capture_output=True, text=True, env=env)
    assert "2 done, 0 running" in st.stdout, st.stdout
    print("4. both tasks finished (task 0 resumed after its requeue and after checkpointing on its "
          "time limit), final state hashes equal the local campaign's:", {r: reference[r][0] for r in runs})
finally:
    stop_cluster()
print("slurm campaign: OK")
