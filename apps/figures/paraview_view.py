"""A run's final state in ParaView as the paper's Figure 1 panel: rods as capsules coloured by
orientation (the Tube filter on their cores, spheres at the core vertices), the walls in grey and
the final contact network as lines whose width grows with the normal force (black: pushing, blue:
cohesive, pulling). Reads the run folder's run.xmf (docs/output.md).

    xvfb-run -a pvbatch apps/figures/paraview_view.py RUN_DIR|RUN.xmf OUT.png [--frames DIR]
                 [--width PIXELS]

(pvpython works too; xvfb-run only where there is no display.) --frames DIR also writes every
time step to DIR/frame_NNNN.png, without the network, which exists for the final state only.
"""
import argparse
import os
import sys

sys.dont_write_bytecode = True  # keep the source tree free of __pycache__

from paraview import simple as pv  # noqa: E402

ORIENTATION_HUES = [(0.0, (1, 0, 0)), (1 / 6, (1, 1, 0)), (2 / 6, (0, 1, 0)), (3 / 6, (0, 1, 1)),
                    (4 / 6, (0, 0, 1)), (5 / 6, (1, 0, 1)), (1.0, (1, 0, 0))]
WALL_GREY = [0.55, 0.55, 0.55]
MAX_LINE_RADIUS = 0.3  # in w: the strongest contact's line is 0.6 rod widths wide
CAP_RESOLUTION = 24
MAX_ASPECT = 4.0  # picture width / height at most
HEADROOM = 0.22  # of the picture's height, above the deposit, for the title and colour bar


def parse_args(argv):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("run", help="run folder (with run.xmf) or an .xmf file")
    p.add_argument("out", help="PNG of the final state")
    p.add_argument("--frames", metavar="DIR", help="also write every time step to DIR/frame_NNNN.png")
    p.add_argument("--width", type=int, default=1200, help="picture width in pixels (default 1200)")
    a = p.parse_args(argv)
    xmf = os.path.join(a.run, "run.xmf") if os.path.isdir(a.run) else a.run
    if not os.path.isfile(xmf):
        p.error(f"{xmf}: no such file (give a run folder written by `rods deposit` or its run.xmf)")
    if a.width < 16:
        p.error(f"--width {a.width}: must be at least 16 pixels")
    a.xmf = os.path.abspath(xmf)
    return a


def block(reader, name):
    """One top-level grid of run.xmf as a single unstructured grid."""
    return pv.MergeBlocks(Input=pv.ExtractBlock(Input=reader, Selectors=[f"/Root/{name}"]))


def swept(source, view, color_by=None, solid=None):
    """Shows a grid of cores swept by their radius: tubes on the lines and polygon edges,
    spheres at the vertices (a rod's caps, a disk), the polygons filled."""
    shown = []
    points = pv.CellDatatoPointData(Input=source, PassCellData=1)
    # The lines themselves (ExtractEdges gives none for a line cell) and the polygons' edges.
    lines = pv.AppendGeometry(Input=[pv.ExtractSurface(Input=points), pv.ExtractEdges(Input=points)])
    tubes = pv.Tube(Input=lines, Scalars=["POINTS", "radius"], VaryRadius="By Absolute Scalar",
                    NumberofSides=CAP_RESOLUTION, Capping=0)
    caps = pv.Glyph(Input=points, GlyphType="Sphere", ScaleArray=["POINTS", "radius"], ScaleFactor=2.0,
                    GlyphMode="All Points", OrientationArray=["POINTS", "No orientation array"])
    caps.GlyphType.ThetaResolution = CAP_RESOLUTION
    caps.GlyphType.PhiResolution = CAP_RESOLUTION // 2
    for item in (tubes, caps, points):
        d = pv.Show(item, view)
        d.Ambient, d.Diffuse = 1.0, 0.0  # flat colours, as in the paper's figure
        if color_by:
            pv.ColorBy(d, ("POINTS", color_by))
        else:
            d.ColorArrayName = ["POINTS", ""]
            d.AmbientColor = d.DiffuseColor = solid
        shown.append(d)
    return shown


def orientation_colors():
    lut = pv.GetColorTransferFunction("orientation")
    pi = 3.141592653589793
    lut.RGBPoints = [v for x, rgb in ORIENTATION_HUES for v in (x * pi, *rgb)]
    lut.ColorSpace = "RGB"
    lut.AutomaticRescaleRangeMode = "Never"
    lut.RescaleTransferFunction(0.0, pi)
    return lut


def network(reader, view):
    """The final contact network: lines centre -> contact point -> centre, radius ~ normal force,
    lifted above the rods (their tubes reach z = r)."""
    source = block(reader, "contacts")
    source.UpdatePipeline(max(reader.TimestepValues or [0.0]))
    f_range = source.CellData["normal_force"].GetRange() if "normal_force" in source.CellData.keys() else (0, 0)
    if not f_range[1] > 0:
        return []
    carrying = pv.Threshold(Input=source, Scalars=["CELLS", "normal_force"], LowerThreshold=1e-12 * f_range[1],
                            UpperThreshold=f_range[1], ThresholdMethod="Between")
    points = pv.CellDatatoPointData(Input=carrying, PassCellData=1)
    width = pv.Calculator(Input=points, AttributeType="Point Data", ResultArrayName="line_radius",
                          Function=f"{MAX_LINE_RADIUS}*normal_force/{f_range[1]!r}")
    tubes = pv.Tube(Input=pv.ExtractSurface(Input=width), Scalars=["POINTS", "line_radius"], VaryRadius="By Absolute Scalar",
                    NumberofSides=8, Capping=1)
    lifted = pv.Transform(Input=tubes)
    lifted.Transform.Translate = [0.0, 0.0, 2.0]
    d = pv.Show(lifted, view)
    d.Ambient, d.Diffuse = 1.0, 0.0
    pv.ColorBy(d, ("CELLS", "cohesive"))
    lut = pv.GetColorTransferFunction("cohesive")
    lut.RGBPoints = [0.0, 0.0, 0.0, 0.0, 1.0, 0.1, 0.35, 1.0]
    lut.AutomaticRescaleRangeMode = "Never"
    lut.RescaleTransferFunction(0.0, 1.0)
    return [d]


def frame_camera(view, rods, walls, time):
    """Parallel projection from +z on the deposit: the walls' width, the floor to the top rod.
    Returns the picture's width / height (a flat deposit gets a picture at most MAX_ASPECT times
    wider than high)."""
    rods.UpdatePipeline(time)
    b = list(rods.GetDataInformation().GetBounds())
    if walls is not None:
        wb = walls.GetDataInformation().GetBounds()
        b[0], b[1], b[2] = min(b[0], wb[0]), max(b[1], wb[1]), min(b[2], wb[2])
        if b[3] < b[2]:  # no rods yet
            b[3] = wb[3]
    margin = 1.0
    x0, x1, y0, y1 = b[0] - margin, b[1] + margin, b[2] - margin, b[3] + margin
    aspect = min((x1 - x0) * (1 - HEADROOM) / (y1 - y0), MAX_ASPECT)
    half_height = (x1 - x0) / aspect / 2
    cx, cy = (x0 + x1) / 2, y0 + half_height  # the room to spare, the title's, is above
    view.CameraPosition = [cx, cy, 1000.0]
    view.CameraFocalPoint = [cx, cy, 0.0]
    view.CameraViewUp = [0.0, 1.0, 0.0]
    view.CameraParallelProjection = 1
    view.CameraParallelScale = half_height
    return aspect


def title_text(run_xmf, rods, time):
    count = rods.GetDataInformation().GetNumberOfCells()
    label = ""
    try:  # the scene from run.h5, when h5py is there (Debian's python3-h5py)
        import h5py
        sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
        import run_schema as rs
        with h5py.File(os.path.join(os.path.dirname(run_xmf), "run.h5"), "r") as f:
            s = f[rs.SCENE].attrs
            label = f"d = {float(s['particles.aspect_ratio']):g}, Bo = {float(s['model.bond_number']):g}, "
    except Exception:  # noqa: BLE001 - a title without the scene is still a title
        pass
    return f"{label}{count} rods, t = {time:.2f} s"


def render(view, aspect, width, path):
    height = max(16, int(round(width / max(aspect, 0.05))))
    size = [width, height + height % 2]
    view.ViewSize = size  # the camera's frame is the picture's, fonts in picture pixels
    pv.SaveScreenshot(path, view, ImageResolution=size, TransparentBackground=0)


def main(argv):
    a = parse_args(argv)
    reader = pv.XDMFReader(FileNames=[a.xmf])
    reader.UpdatePipelineInformation()
    times = list(reader.TimestepValues or [0.0])
    final_time = times[-1]

    view = pv.CreateView("RenderView")
    view.OrientationAxesVisibility = 0
    view.Background = [1.0, 1.0, 1.0]
    if hasattr(view, "UseColorPaletteForBackground"):
        view.UseColorPaletteForBackground = 0

    rods = block(reader, "particles")
    swept(rods, view, color_by="orientation")
    lut = orientation_colors()  # after ColorBy, which would rescale it to the data
    walls = block(reader, "walls")  # empty for a run file without walls
    walls.UpdatePipeline(final_time)
    if walls.GetDataInformation().GetNumberOfCells() > 0:
        swept(walls, view, solid=WALL_GREY)
    else:
        walls = None
    font = max(8, a.width // 70)
    bar = pv.GetScalarBar(lut, view)
    bar.Title, bar.ComponentTitle = "orientation (rad)", ""
    bar.TitleColor = bar.LabelColor = [0.0, 0.0, 0.0]
    bar.TitleFontSize = bar.LabelFontSize = font
    bar.Orientation = "Horizontal"
    bar.WindowLocation = "Upper Right Corner"
    bar.ScalarBarLength = 0.2
    bar.RangeLabelFormat = "%.2f"
    bar.Visibility = 1
    title = pv.Text(Text="")
    title_display = pv.Show(title, view)
    title_display.Color = [0.0, 0.0, 0.0]
    title_display.WindowLocation = "Upper Left Corner"
    title_display.FontSize = font

    if a.frames:
        os.makedirs(a.frames, exist_ok=True)
        for k, t in enumerate(times):
            view.ViewTime = t
            aspect = frame_camera(view, rods, walls, t)
            title.Text = title_text(a.xmf, rods, t)
            render(view, aspect, a.width, os.path.join(a.frames, f"frame_{k:04d}.png"))
            print(f"\rframe {k + 1} of {len(times)} (t = {t:.2f} s)", end="", flush=True)
        print()

    view.ViewTime = final_time
    network(reader, view)
    aspect = frame_camera(view, rods, walls, final_time)
    title.Text = title_text(a.xmf, rods, final_time) + " (lines: contact forces)"
    render(view, aspect, a.width, a.out)
    print(f"wrote {a.out}")
    # pvbatch crashes at exit (GLXBadContext) if a Text source outlives its view.
    pv.Delete(title)
    pv.Delete(view)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
