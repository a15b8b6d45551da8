"""rods bench end to end on a tiny bed: the table, the JSON, the bed cache, bad input.
Usage: check_bench.py RODS WORKDIR"""
import json
import os
import re
import shutil
import subprocess
import sys

rods, work = sys.argv[1], sys.argv[2]
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
cache, out = os.path.join(work, "beds"), os.path.join(work, "bench.json")


def bench(*extra):
    return subprocess.run([rods, "bench", "--n", "150", "--d", "3", "--seconds", "0.05", "--cache", cache, *extra],
                          capture_output=True, text=True, timeout=600)


r = bench("--threads", "1,2", "--json", out)
assert r.returncode == 0, r.stderr
print(r.stdout)
assert "built now" in r.stdout, r.stdout                      # the first call builds the bed
assert os.path.exists(os.path.join(cache, "pile_n150_d3_bo0_mu0.5_v2.bin"))  # the deposited bed by default
assert "settled deposited bed: 150 rods" in r.stdout, r.stdout
assert re.search(r"machine: \d+ cores, load average [0-9.]+ before the run", r.stdout), r.stdout
assert "rods bench: 2 threads:" in r.stderr, r.stderr          # a progress line per thread count
rows = [l.split() for l in r.stdout.splitlines() if re.match(r"^\s+\d+\s+[0-9.]+\s+[0-9.]+\s+[0-9.]+\s+\d+ %$", l)]
assert [int(x[0]) for x in rows] == [1, 2], r.stdout
for row in rows:
    assert float(row[1]) > 0 and float(row[2]) > 0, row
assert float(rows[0][3]) == 1.0 and rows[0][4] == "100", rows[0]

with open(out) as f:
    j = json.load(f)
assert j["bed"] == "deposited" and j["rods"] == 150 and j["aspect_ratio"] == 3 and j["bond_number"] == 0, j
assert [p["threads"] for p in j["points"]] == [1, 2], j
p1, p2 = j["points"]
assert p1["speedup"] == 1 and p1["efficiency"] == 1, p1
for p in j["points"]:
    assert p["steps"] >= 10 and p["seconds"] >= 0.05, p
    assert abs(p["particle_steps_per_s"] - p["steps"] * 150 / p["seconds"]) < 1e-6 * p["particle_steps_per_s"], p
assert abs(p2["speedup"] - p2["particle_steps_per_s"] / p1["particle_steps_per_s"]) < 1e-9, p2
assert abs(p2["efficiency"] - p2["speedup"] / 2) < 1e-9, p2
assert j["busy"] == (j["load_average"] >= 0.5), j
assert ("warning: the machine is busy" in r.stdout) == j["busy"], r.stdout
# The round trip of a cache line between the first two allowed CPUs, before and after (null with
# one CPU, or where pinning is not allowed), in the table as in the JSON.
rt = j["round_trip_ns"]
line = re.search(r"a cache line's round trip between CPUs (\d+) and (\d+): (\d+) ns before, (\d+) ns after", r.stdout)
if len(os.sched_getaffinity(0)) < 2:
    assert rt is None and line is None, (rt, r.stdout)
if rt is not None:
    assert line, r.stdout
    assert len(rt["cpus"]) == 2 and rt["cpus"][0] != rt["cpus"][1], rt
    assert [int(line.group(1)), int(line.group(2))] == rt["cpus"], (rt, line.group(0))
    assert rt["before"] > 0 and rt["after"] > 0, rt
    assert abs(int(line.group(3)) - rt["before"]) <= 1 and abs(int(line.group(4)) - rt["after"]) <= 1, (rt, line.group(0))
else:
    assert line is None, r.stdout

# The second call loads the cached bed, and the default thread list starts at 1.
r = bench("--quiet")
assert r.returncode == 0 and "built now" not in r.stdout and r.stderr == "", (r.stdout, r.stderr)
assert re.search(r"^\s+1\s", r.stdout, re.M), r.stdout

# Rounds: the median round of each thread count, the spread in the table, every round in the JSON.
r = bench("--quiet", "--threads", "1,2", "--rounds", "3", "--json", out)
assert r.returncode == 0, r.stderr
assert "rounds: min - max" in r.stdout and "(medians of 3 rounds" in r.stdout, r.stdout
rows = [l.split() for l in r.stdout.splitlines() if re.match(r"^\s+\d+\s+[0-9.]+\s+[0-9.]+\s+[0-9.]+\s+\d+ %\s+[0-9.]+ - [0-9.]+$", l)]
assert [int(x[0]) for x in rows] == [1, 2], r.stdout
with open(out) as f:
    j = json.load(f)
for p in j["points"]:
    assert len(p["rounds"]) == 3 and p["particle_steps_per_s"] == sorted(p["rounds"])[1], p
for p, row in zip(j["points"], rows):
    assert abs(float(row[6]) - min(p["rounds"]) / 1e6) < 1e-3 and abs(float(row[8]) - max(p["rounds"]) / 1e6) < 1e-3, (p, row)

# The brick lattice on request: its own cache file, named in the table and the JSON.
r = bench("--quiet", "--threads", "1", "--bed", "brick", "--json", out)
assert r.returncode == 0 and "settled brick bed: 150 rods" in r.stdout and "built now" in r.stdout, r.stdout
assert os.path.exists(os.path.join(cache, "bed_n150_d3_bo0_mu0.5_v1.bin"))
with open(out) as f:
    assert json.load(f)["bed"] == "brick"

# Bad input: usage errors (exit 2) that name the option.
for args, word in ((["--threads", "0"], "--threads"), (["--n", "0"], "--n"), (["--seconds", "-1"], "--seconds"),
                   (["--bed", "lattice"], "--bed"), (["--rounds", "0"], "--rounds")):
    r = subprocess.run([rods, "bench", "--cache", cache, *args], capture_output=True, text=True, timeout=60)
    assert r.returncode == 2 and word in r.stderr, (args, r.returncode, r.stderr)
print("rods bench: table, JSON, cache and refusals checked")
