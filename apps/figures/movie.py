#!/usr/bin/python3
"""A movie of a deposition from its snapshots: one frame per /snapshots/NNNNNN group of run.h5,
then the final state, rods to scale as capsules coloured by orientation (as fig_snapshots.py),
the walls in grey, with the time and the number of rods in each frame.

    /usr/bin/python3 apps/figures/movie.py RUN_DIR|RUN.h5 OUT.mp4|OUT.gif [--fps N] [--width PIXELS]

.mp4 needs ffmpeg (Debian's `ffmpeg`), .gif only matplotlib and Pillow. Prints one progress line
(rewritten in place on a terminal)."""
import argparse
import os
import shutil
import sys
sys.dont_write_bytecode = True  # keep the source tree free of __pycache__

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import common  # noqa: E402
import run_schema as rs  # noqa: E402
from common import np, plt  # noqa: E402
from fig_snapshots import stadiums  # noqa: E402
from matplotlib import animation  # noqa: E402
from matplotlib.collections import PolyCollection  # noqa: E402

DPI = 100
MARGIN = 1.0  # in w, around the walls and the highest rod


class Frame:
    def __init__(self, group, name):
        self.name = name
        self.time = float(group.attrs[rs.TIME])
        self.position = np.asarray(group[rs.POSITION][()], float).reshape(-1, 2)
        self.theta = np.asarray(group[rs.THETA][()], float).reshape(-1)
        self.aspect = np.asarray(group[rs.ASPECT_RATIO][()], float).reshape(-1)

    def capsules(self):
        half = 0.5 * (self.aspect - 1.0)
        u = np.stack([np.cos(self.theta), np.sin(self.theta)], axis=1)
        return stadiums(self.position - half[:, None] * u, self.position + half[:, None] * u, 0.5)

    def top(self):
        return float(np.max(self.position[:, 1] + 0.5 * self.aspect)) if len(self.position) else -np.inf


def read_run(path):
    """The frames in time order and the walls (k x 4 endpoints, radii; None before /final)."""
    h5 = os.path.join(path, "run.h5") if os.path.isdir(path) else path
    if not os.path.isfile(h5):
        raise common.FigureError(f"{h5}: no such file (give a run folder or its run.h5)")
    try:
        f = common.h5py.File(h5, "r")
    except OSError as exc:
        raise common.FigureError(f"{h5}: not a readable HDF5 file ({exc})")
    with f:
        frames = [Frame(f[rs.SNAPSHOTS][k], k) for k in sorted(f[rs.SNAPSHOTS])] if rs.SNAPSHOTS in f else []
        walls = None
        if rs.FINAL in f:
            final = Frame(f[rs.FINAL], rs.FINAL)
            if not frames or final.time > frames[-1].time:
                frames.append(final)
            if rs.FINAL_WALLS in f:
                w = f[rs.FINAL_WALLS]
                walls = (np.asarray(w[rs.WALL_ENDPOINTS][()], float).reshape(-1, 4),
                         np.asarray(w[rs.WALL_RADIUS][()], float).reshape(-1))
        scene = {k: common._scalar(v) for k, v in f[rs.SCENE].attrs.items()} if rs.SCENE in f else {}
    if not frames:
        raise common.FigureError(f"{h5} holds no snapshots")
    return frames, walls, scene


def extent(frames, walls):
    """x0, x1, y0, y1 of everything the movie shows: it stays fixed over the frames."""
    xs = [p[:, 0] for fr in frames for p in [fr.position] if len(p)]
    x = np.concatenate(xs) if xs else np.array([0.0, 1.0])
    reach = max(float(fr.aspect.max()) for fr in frames if len(fr.aspect)) / 2 if xs else 0.5
    x0, x1 = x.min() - reach, x.max() + reach
    y0 = min(float(fr.position[:, 1].min()) for fr in frames if len(fr.position)) - reach if xs else 0.0
    y1 = max(fr.top() for fr in frames) if xs else 1.0
    if walls is not None and len(walls[0]):
        ends, r = walls
        x0, x1 = min(x0, ends[:, [0, 2]].min() - r.max()), max(x1, ends[:, [0, 2]].max() + r.max())
        y0 = min(y0, ends[:, [1, 3]].min() - r.max())
    return x0 - MARGIN, x1 + MARGIN, y0 - MARGIN, y1 + MARGIN


def writer_for(out, fps):
    ext = os.path.splitext(out)[1].lower()
    if ext == ".mp4":
        if shutil.which("ffmpeg") is None:
            raise common.FigureError("ffmpeg not found: an .mp4 needs it (apt-get install ffmpeg), or write a .gif")
        return animation.FFMpegWriter(fps=fps, codec="h264", extra_args=["-pix_fmt", "yuv420p"])
    if ext == ".gif":
        return animation.PillowWriter(fps=fps)
    raise common.FigureError(f"{out}: the movie must be .mp4 or .gif, not '{ext or 'no extension'}'")


def make(path, out, fps=10, width=800):
    if not fps > 0:
        raise common.FigureError(f"--fps {fps}: must be > 0")
    if width < 64:
        raise common.FigureError(f"--width {width}: must be at least 64 pixels")
    frames, walls, scene = read_run(path)
    writer = writer_for(out, fps)
    x0, x1, y0, y1 = extent(frames, walls)
    # Even pixel sizes: H.264 in yuv420p needs them. The text sits above the box.
    w_px = width - width % 2
    text_px = 40
    h_px = int(round(w_px * (y1 - y0) / (x1 - x0))) + text_px
    h_px += h_px % 2
    fig = plt.figure(figsize=(w_px / DPI, h_px / DPI), dpi=DPI)
    ax = fig.add_axes([0, 0, 1, 1 - text_px / h_px])
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    ax.set_aspect("equal", adjustable="box")
    ax.set_axis_off()
    if walls is not None and len(walls[0]):
        ends, r = walls
        ax.add_collection(PolyCollection(stadiums(ends[:, 0:2], ends[:, 2:4], r), facecolors="0.55",
                                         edgecolors="0.3", linewidths=0.3))
    rods = PolyCollection([], edgecolors="k", linewidths=0.15)
    ax.add_collection(rods)
    label = ""
    if "particles.aspect_ratio" in scene:
        label = f"d = {float(scene['particles.aspect_ratio']):g}, Bo = {float(scene.get('model.bond_number', 0)):g}   "
    caption = fig.text(0.5, 1 - 0.5 * text_px / h_px, "", ha="center", va="center", fontsize=12)
    cmap = plt.get_cmap("hsv")
    tty = sys.stdout.isatty()
    back = "\r" if tty else ""
    with writer.saving(fig, out, dpi=DPI):
        for k, fr in enumerate(frames):
            rods.set_verts(fr.capsules() if len(fr.position) else [])
            rods.set_facecolor(cmap(np.mod(fr.theta, np.pi) / np.pi))
            caption.set_text(f"{label}t = {fr.time:.2f} s   {len(fr.position)} rods")
            writer.grab_frame()
            if tty or k + 1 == len(frames) or (k + 1) % max(1, len(frames) // 10) == 0:
                print(f"{back}movie: frame {k + 1} of {len(frames)} (t = {fr.time:.2f} s)",
                      end="" if tty and k + 1 < len(frames) else "\n", flush=True)
    plt.close(fig)
    print(f"wrote {out}: {len(frames)} frames of {w_px} x {h_px} pixels at {fps:g} frames/s")
    return len(frames), (w_px, h_px)


def main(argv):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("run", help="run folder or its run.h5")
    p.add_argument("out", help="OUT.mp4 or OUT.gif")
    p.add_argument("--fps", type=float, default=10.0, help="frames per second (default 10)")
    p.add_argument("--width", type=int, default=800, help="frame width in pixels (default 800)")
    a = p.parse_args(argv)
    try:
        make(a.run, a.out, a.fps, a.width)
    except common.FigureError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
