"""run.xmf in a real ParaView (pvbatch): on a tiny run, every grid has the cells, arrays and bounds
that run.h5 says it should, and apps/figures/paraview_view.py renders a picture (and a frame per
time step) that is not blank. Skips (exit 77) when paraview, python3-paraview or, without a
display, xvfb are missing. Usage: check_paraview_view.py RODS SCENE SRC_DIR WORKDIR"""
import atexit
import importlib.util
import json
import os
import random
import shutil
import subprocess
import sys
import time

import h5py
import numpy as np
from matplotlib import image

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from cli_checks import viewer_run  # noqa: E402

SKIP = 77
VTK_POLY_LINE = 4
here = os.path.dirname(os.path.abspath(__file__))


def skip(why):
    print(f"SKIPPED: {why}")
    sys.exit(SKIP)


def pvbatch_command():
    pvbatch = shutil.which("pvbatch")
    if pvbatch is None:
        skip("pvbatch not found (apt-get install paraview python3-paraview)")
    if importlib.util.find_spec("paraview") is None:
        skip("ParaView's Python modules are missing (apt-get install python3-paraview)")
    if not os.environ.get("DISPLAY") and shutil.which("Xvfb") is None:
        skip("no DISPLAY and Xvfb not found (apt-get install xvfb)")
    return [pvbatch]


class VirtualDisplay:
    """An Xvfb of our own on a free display, used only once its socket is there. (xvfb-run -a lost
    its display to parallel jobs, and on a loaded machine its Xvfb could be gone or not ready when
    pvbatch opened its window: pvbatch then aborts with "bad X server connection".)"""

    def __init__(self):
        self.proc = None
        self.display = os.environ.get("DISPLAY")

    def start(self, settle=0.5):
        self.stop()
        for _ in range(20):
            n = random.randint(100, 30000)
            socket = f"/tmp/.X11-unix/X{n}"
            if os.path.exists(socket) or os.path.exists(f"/tmp/.X{n}-lock"):
                continue
            self.proc = subprocess.Popen(["Xvfb", f":{n}", "-screen", "0", "1280x1024x24", "-nolisten", "tcp"],
                                         stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
            deadline = time.monotonic() + 60
            while time.monotonic() < deadline and self.proc.poll() is None and not os.path.exists(socket):
                time.sleep(0.1)
            if self.proc.poll() is None and os.path.exists(socket):
                time.sleep(settle)  # the socket is bound before the server accepts; a moment more
                self.display = f":{n}"
                return
            self.stop()
        raise AssertionError("could not start Xvfb on a free display")

    def stop(self):
        if self.proc is not None:
            self.proc.terminate()
            try:
                self.proc.wait(timeout=10)
            except subprocess.TimeoutExpired:
                self.proc.kill()
            self.proc = None


X_FAILURES = ("bad X server connection", "cannot open display", "Could not open display")
screen = VirtualDisplay()
atexit.register(screen.stop)


def pvbatch(args):
    own = not os.environ.get("DISPLAY")
    for attempt in range(5):
        if own and (screen.proc is None or screen.proc.poll() is not None):
            # Longer each time: on a loaded machine (CI beside simulations) the new server took
            # more than half a second to accept, three times running.
            screen.start(settle=0.5 * 2 ** attempt)
        env = dict(os.environ, DISPLAY=screen.display)
        r = subprocess.run(cmd + args, capture_output=True, text=True, timeout=600, env=env)
        said = r.stdout + r.stderr
        if r.returncode == 0 or not own or not any(m in said for m in X_FAILURES):
            break
        # The X server failed, not ParaView: a new one, on another display.
        print(f"pvbatch: the X server failed (exit {r.returncode}), trying a new one", file=sys.stderr)
        screen.stop()
    assert r.returncode == 0, (args, r.returncode, r.stdout[-3000:], r.stderr[-3000:])
    return r


def bounds_of(points):
    p = np.asarray(points, float).reshape(-1, 2)
    return [p[:, 0].min(), p[:, 0].max(), p[:, 1].min(), p[:, 1].max()]


def check_bounds(got, points, what):
    want = bounds_of(points)
    assert np.allclose(got[:4], want, atol=1e-5), (what, got, want)
    assert got[4] == got[5] == 0.0, (what, got)


cmd = pvbatch_command()
rods, scene, src, work = sys.argv[1:5]
shutil.rmtree(work, ignore_errors=True)
run = viewer_run(rods, scene, os.path.join(work, "run"))

# What the XDMF reader makes of run.xmf, at every time step.
probe = os.path.join(work, "probe.json")
pvbatch([os.path.join(here, "paraview_probe.py"), os.path.join(run, "run.xmf"), probe])
with open(probe) as f:
    seen = json.load(f)

with h5py.File(os.path.join(run, "run.h5"), "r") as h5:
    groups = [h5["snapshots"][k] for k in sorted(h5["snapshots"])] + [h5["final"]]
    groups = [g for g in groups if int(g.attrs["count"]) > 0]  # empty snapshots are left out
    assert np.allclose(seen["times"], [g.attrs["time"] for g in groups]), seen["times"]
    walls = h5["final/walls/core"]
    contacts = h5["final/contacts"]
    m = contacts["key"].shape[0]
    assert m > 0, "the tiny run should end with contacts"
    for step, g in zip(seen["steps"], groups):
        blocks = step["blocks"]
        assert set(blocks) == {"particles", "walls", "contacts"}, blocks.keys()
        rod_grid, n = blocks["particles"], int(g.attrs["count"])
        assert rod_grid["cells"] == n and rod_grid["points"] == 2 * n, (g.name, rod_grid)
        assert rod_grid["cell_types"] == [VTK_POLY_LINE], rod_grid["cell_types"]
        assert rod_grid["point_arrays"] == ["radius"], rod_grid["point_arrays"]
        assert rod_grid["cell_arrays"] == sorted(["orientation", "theta", "omega", "aspect_ratio", "id",
                                                  "velocity"]), rod_grid["cell_arrays"]
        lo, hi = rod_grid["cell_ranges"]["orientation"]
        assert 0 <= lo <= hi < np.pi, (lo, hi)
        check_bounds(rod_grid["bounds"], g["core/points"][()], g.name)
        # The rods' cores lie inside their capsules: each end half a core length from the centre.
        ends = g["core/points"][()].reshape(-1, 2, 2)
        assert np.allclose(ends.mean(axis=1), g["position"][()], atol=1e-4), g.name
        wall_grid = blocks["walls"]
        assert wall_grid["cells"] == 3 and wall_grid["points"] == 6, wall_grid
        assert wall_grid["cell_types"] == [VTK_POLY_LINE] and wall_grid["point_arrays"] == ["radius"]
        check_bounds(wall_grid["bounds"], walls["points"][()], "walls")
        net = blocks["contacts"]
        assert net["cells"] == m and net["points"] == 3 * m, net
        assert net["cell_types"] == [VTK_POLY_LINE], net["cell_types"]
        assert net["cell_arrays"] == sorted(["normal_force", "tangential_force", "cohesive", "overlap", "a", "b",
                                             "force"]), net["cell_arrays"]
        check_bounds(net["bounds"], contacts["network_points"][()], "contacts")
        # Every contact line passes through its contact point.
        assert np.array_equal(contacts["network_points"][()][1::3], contacts["point"][()])
        f = contacts["force"][()]
        assert np.allclose(np.hypot(contacts["normal_force"][()], contacts["tangential_force"][()]),
                           np.hypot(f[:, 0], f[:, 1]))

# The picture and the frames: not blank, the rods in colour, the walls grey, the network dark.
png = os.path.join(work, "final.png")
frames = os.path.join(work, "frames")
pvbatch([os.path.join(src, "apps", "figures", "paraview_view.py"), run, png, "--frames", frames, "--width", "800"])
pixels = image.imread(png)[:, :, :3]
assert pixels.shape[1] == 800, pixels.shape
background = np.all(pixels > 0.98, axis=2)
assert background.mean() < 0.97, f"picture nearly blank: {background.mean():.3f} background"
assert background.mean() > 0.3, f"picture nearly filled: {background.mean():.3f} background"
saturation = pixels.max(axis=2) - pixels.min(axis=2)
grey = (saturation < 0.05) & (pixels.mean(axis=2) > 0.4) & (pixels.mean(axis=2) < 0.7)
dark = np.all(pixels < 0.1, axis=2)
assert (saturation > 0.5).mean() > 0.005, "no coloured rods in the picture"
assert grey.mean() > 0.005, "no grey walls in the picture"
assert dark.mean() > 0.001, "no dark contact lines (or text) in the picture"
names = sorted(os.listdir(frames))
assert names == [f"frame_{k:04d}.png" for k in range(len(seen["times"]))], names
first, last = image.imread(os.path.join(frames, names[0])), image.imread(os.path.join(frames, names[-1]))
assert not np.array_equal(first, last), "the first and last frames are the same picture"
print(f"ok: {len(seen['times'])} time steps with particles, walls and {m} contacts as ParaView reads them; "
      f"picture {pixels.shape[1]} x {pixels.shape[0]}, {1 - background.mean():.1%} drawn; {len(names)} frames")
