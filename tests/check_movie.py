"""apps/figures/movie.py on a tiny run: an .mp4 (read back with ffprobe) and a .gif (read back
with Pillow) with one frame per snapshot plus the final state, of the size it reports; bad
arguments are refused by name. The .mp4 part skips (exit 77) without ffmpeg/ffprobe.
Usage: check_movie.py RODS SCENE SRC_DIR WORKDIR"""
import os
import re
import shutil
import subprocess
import sys

import h5py
from PIL import Image

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from cli_checks import viewer_run  # noqa: E402

SKIP = 77
rods, scene, src, work = sys.argv[1:5]
shutil.rmtree(work, ignore_errors=True)
run = viewer_run(rods, scene, os.path.join(work, "run"))
script = os.path.join(src, "apps", "figures", "movie.py")
with h5py.File(os.path.join(run, "run.h5"), "r") as f:
    times = [float(f["snapshots"][k].attrs["time"]) for k in sorted(f["snapshots"])]
    final_time = float(f["final"].attrs["time"])
frames = len(times) + (final_time > times[-1])


def movie(out, *args):
    r = subprocess.run(["/usr/bin/python3", script, run, out, *args], capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, (r.returncode, r.stdout, r.stderr)
    m = re.search(r"(\d+) frames of (\d+) x (\d+) pixels", r.stdout)
    assert m, r.stdout
    assert f"movie: frame {frames} of {frames}" in r.stdout, r.stdout  # the progress line
    return int(m.group(1)), (int(m.group(2)), int(m.group(3)))


# GIF: every frame read back.
gif = os.path.join(work, "deposition.gif")
n, size = movie(gif, "--fps", "4", "--width", "320")
assert n == frames, (n, frames)
with Image.open(gif) as im:
    assert im.n_frames == frames and im.size == size and size[0] == 320, (im.n_frames, im.size, size)
    first = im.convert("RGB").tobytes()
    im.seek(im.n_frames - 1)
    assert im.convert("RGB").tobytes() != first, "the rods do not move between the first and last frame"

for bad, message in ((["--fps", "0"], "--fps 0"), (["--width", "10"], "--width 10")):
    r = subprocess.run(["/usr/bin/python3", script, run, gif, *bad], capture_output=True, text=True)
    assert r.returncode == 1 and message in r.stderr, (bad, r.returncode, r.stderr)
r = subprocess.run(["/usr/bin/python3", script, run, os.path.join(work, "movie.avi")], capture_output=True, text=True)
assert r.returncode == 1 and ".mp4 or .gif" in r.stderr, r.stderr

# MP4 through ffmpeg: frame count and size as ffprobe decodes them.
if shutil.which("ffmpeg") is None or shutil.which("ffprobe") is None:
    print(f"gif ok ({frames} frames); SKIPPED the .mp4: ffmpeg/ffprobe not found (apt-get install ffmpeg)")
    sys.exit(SKIP)
mp4 = os.path.join(work, "deposition.mp4")
n, size = movie(mp4, "--fps", "5")
r = subprocess.run(["ffprobe", "-v", "error", "-count_frames", "-select_streams", "v:0", "-show_entries",
                    "stream=nb_read_frames,width,height,codec_name", "-of", "csv=p=0", mp4],
                   capture_output=True, text=True, check=True)
codec, width, height, decoded = r.stdout.strip().split(",")
assert codec == "h264" and (int(width), int(height)) == size and int(decoded) == frames == n, r.stdout
print(f"ok: gif and mp4 of {frames} frames, mp4 {width} x {height} {codec}")
