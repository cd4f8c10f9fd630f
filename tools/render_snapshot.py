"""Render one frame of a run's particle snapshots with ParaView: every ball a sphere of its true radius.

Usage (headless, ParaView's pvbatch under a virtual X server; both installed by scripts/setup.sh):

    xvfb-run -a pvbatch tools/render_snapshot.py RUN_DIR [--frame K] [--colour FIELD] [--out PNG]
                                                 [--size W H] [--range MIN MAX] [--title TEXT]

Opens RUN_DIR/snapshots.xdmf (written beside snapshots.h5, or beside snapshots.h5.partial while a run is going
or after it stopped) with ParaView's legacy XDMF reader, XDMFReader. The default reader for .xdmf files,
Xdmf3ReaderS, loads no points from this file: VTK's Xdmf3 wrapper asks each array for its number type before
reading it, and Xdmf3 gives a HyperSlab DataItem (how each frame points into the growing [frames, balls, 3]
datasets) no type until it is read, so geometry and velocity are skipped ("Skipping unrecognized array type
[None]"). In the ParaView GUI, open the file with "XDMF Reader" for the same reason.

Goes to frame K (from 0; negative from the end; default -1, the last), draws every ball as a sphere (Glyph
filter, Sphere source of radius 0.5 scaled by 2 x radius_m, so its radius is the ball's), coloured by FIELD:
  velocity (default)      |v| of the ball centre, m/s (velocity_m_per_s: v + omega x r of its body)
  velocity_x, velocity_y, velocity_z   one component of it, m/s
  radius_m, body, shape_index          the static point fields
Balls of fixed bodies are drawn grey and left out of the colour range. The camera looks along +y at the x-z
plane (side view of the bed: flow direction x to the right, z up), with an orthographic projection; the grey
frame is the periodic box's x extent from the floor z = lo to just above the highest ball, with axes in mm.
Saves a PNG (default RUN_DIR/snapshot_paraview.png, W x H pixels, default 1200 x 500) and prints
  points: N             the number of points (balls) the reader loaded for the frame
  balls: N (F fixed)    the number of balls in the HDF5 file (from /balls/radius), if h5py is available
  time: T s             the frame's time
  wrote: PATH           the PNG written
"""
import argparse
import os
import sys

# ParaView's Python runs the script with sys.argv = [script, args...].
FIELDS = {
    "velocity": ("velocity_m_per_s", "Magnitude", "speed (m/s)"),
    "velocity_x": ("velocity_m_per_s", "X", "x velocity (m/s)"),
    "velocity_y": ("velocity_m_per_s", "Y", "y velocity (m/s)"),
    "velocity_z": ("velocity_m_per_s", "Z", "z velocity (m/s)"),
    "radius_m": ("radius_m", None, "ball radius (m)"),
    "body": ("body", None, "body index"),
    "shape_index": ("shape_index", None, "shape index"),
}
MM = 1000.0  # the scene is drawn in mm so that the axes read in mm


def parse(argv):
    p = argparse.ArgumentParser(prog="render_snapshot.py", description=__doc__.split("\n\n")[0])
    p.add_argument("run_dir", help="run folder holding snapshots.xdmf")
    p.add_argument("--frame", type=int, default=-1, help="frame from 0; negative from the end (default -1: last)")
    p.add_argument("--colour", "--color", dest="colour", default="velocity", choices=sorted(FIELDS),
                   help="point field to colour by (default velocity: |v|)")
    p.add_argument("--out", help="PNG to write (default RUN_DIR/snapshot_paraview.png)")
    p.add_argument("--size", type=int, nargs=2, default=[1200, 500], metavar=("W", "H"), help="pixels")
    p.add_argument("--range", type=float, nargs=2, metavar=("MIN", "MAX"),
                   help="colour range (default: the range over the mobile balls of the frame)")
    p.add_argument("--title", help="title text before the time (default: the run's title from snapshots.h5)")
    return p.parse_args(argv)


def h5_info(run_dir):
    """Ball count, fixed-ball count, box (lo, hi) and title from the HDF5 file, or None without h5py."""
    try:
        import h5py
    except ImportError:
        return None
    for name in ("snapshots.h5", "snapshots.h5.partial"):
        path = os.path.join(run_dir, name)
        if not os.path.exists(path):
            continue
        try:
            f = h5py.File(path, "r", swmr=name.endswith(".partial"))
        except OSError:
            f = h5py.File(path, "r")
        with f:
            title = f.attrs.get("title", "")
            title = title.decode() if isinstance(title, bytes) else str(title)
            box = (list(f["box/lo"][...]), list(f["box/hi"][...])) if "box" in f else None
            return {"balls": int(f["balls/radius"].shape[0]), "fixed": int(f["balls/fixed"][...].sum()),
                    "box": box, "title": title}
    return None


def hold_x_display():
    """Opens and keeps an X connection for the life of the process; returns it (or None).

    An X server such as Xvfb resets when its last client disconnects and refuses connections while it does.
    pvbatch connects, disconnects, then connects again to make its window: under xvfb-run the second connection
    is often refused and pvbatch aborts with "bad X server connection". Holding one connection open from the
    start (retried until the server accepts it) means the server never resets under ParaView.
    """
    if not os.environ.get("DISPLAY"):
        return None
    try:
        import ctypes
        import time
        x11 = ctypes.cdll.LoadLibrary("libX11.so.6")
    except OSError:
        return None
    x11.XOpenDisplay.restype = ctypes.c_void_p
    x11.XOpenDisplay.argtypes = [ctypes.c_char_p]
    for _ in range(100):
        display = x11.XOpenDisplay(None)
        if display:
            return display
        time.sleep(0.05)
    return None


def main():
    args = parse(sys.argv[1:])
    x_connection = hold_x_display()  # noqa: F841 (kept open until the process exits)
    run_dir = os.path.abspath(args.run_dir)
    xdmf = os.path.join(run_dir, "snapshots.xdmf")
    if not os.path.exists(xdmf):
        sys.exit(f"render_snapshot.py: {xdmf} does not exist (was the run's [output] snapshot_interval_s set?)")
    if not os.path.exists(os.path.join(run_dir, "snapshots.h5")):
        # A run still writing (or stopped): its single-writer file is read without HDF5's file lock.
        os.environ.setdefault("HDF5_USE_FILE_LOCKING", "FALSE")
    info = h5_info(run_dir)
    out = os.path.abspath(args.out or os.path.join(run_dir, "snapshot_paraview.png"))

    from paraview import servermanager
    from paraview.simple import (GetActiveViewOrCreate, Box, Glyph, GetColorTransferFunction, GetScalarBar,
                                 Render, SaveScreenshot, Show, Text, Threshold, Transform, XDMFReader)

    reader = XDMFReader(FileNames=[xdmf])
    reader.UpdatePipelineInformation()
    times = reader.TimestepValues
    times = [] if times is None else (list(times) if hasattr(times, "__len__") else [times])
    if not times:
        times = [0.0]
    k = args.frame if args.frame >= 0 else len(times) + args.frame
    if not 0 <= k < len(times):
        sys.exit(f"render_snapshot.py: --frame {args.frame} is out of range: {xdmf} has {len(times)} frames")
    t = float(times[k])

    reader.UpdatePipeline(t)
    points = reader.GetDataInformation().GetNumberOfPoints()
    print(f"points: {points}")
    if info:
        print(f"balls: {info['balls']} ({info['fixed']} fixed)")
    print(f"time: {t:.6g} s (frame {k} of {len(times)})")
    if points == 0:
        sys.exit(f"render_snapshot.py: the reader loaded no points from {xdmf} at t = {t} s")

    array, component, legend_title = FIELDS[args.colour]
    mm = Transform(Input=reader)
    mm.Transform = "Transform"
    mm.Transform.Scale = [MM, MM, MM]

    view = GetActiveViewOrCreate("RenderView")
    view.ViewSize = list(args.size)
    view.ViewTime = t
    view.OrientationAxesVisibility = 0
    if hasattr(view, "UseColorPaletteForBackground"):
        view.UseColorPaletteForBackground = 0
    view.Background = [1.0, 1.0, 1.0]
    view.CameraParallelProjection = 1

    def spheres(source, lower, upper):
        part = Threshold(Input=source)
        part.Scalars = ["POINTS", "fixed"]
        if hasattr(part, "LowerThreshold"):
            part.LowerThreshold, part.UpperThreshold = lower, upper
            if hasattr(part, "ThresholdMethod"):
                part.ThresholdMethod = "Between"
        else:
            part.ThresholdRange = [lower, upper]
        g = Glyph(Input=part, GlyphType="Sphere")
        g.OrientationArray = ["POINTS", "No orientation array"]
        g.ScaleArray = ["POINTS", "radius_m"]
        g.ScaleFactor = 2.0 * MM  # the glyph sphere has radius 0.5: radius = 0.5 * 2 * radius_m (in mm)
        g.GlyphMode = "All Points"
        g.GlyphType.ThetaResolution = 24
        g.GlyphType.PhiResolution = 16
        return g

    mobile, fixed = spheres(mm, -0.5, 0.5), spheres(mm, 0.5, 1.5)
    mobile_display = Show(mobile, view)
    fixed_display = Show(fixed, view)
    for d in (mobile_display, fixed_display):
        d.Specular = 0.25
        d.SpecularPower = 40.0
    fixed_display.ColorArrayName = [None, ""]
    fixed_display.AmbientColor = fixed_display.DiffuseColor = [0.62, 0.62, 0.62]

    mobile_display.ColorArrayName = ["POINTS", array]
    lut = GetColorTransferFunction(array)
    lut.ApplyPreset("Viridis (matplotlib)", True)
    if component is not None:
        lut.VectorMode = "Magnitude" if component == "Magnitude" else "Component"
        lut.VectorComponent = {"Magnitude": 0, "X": 0, "Y": 1, "Z": 2}[component]
    mobile_display.LookupTable = lut
    mobile.UpdatePipeline(t)
    if args.range:
        lo_v, hi_v = args.range
    else:
        arr = mobile.GetDataInformation().GetPointDataInformation().GetArrayInformation(array)
        comp = -1 if component in (None, "Magnitude") else {"X": 0, "Y": 1, "Z": 2}[component]
        lo_v, hi_v = arr.GetComponentRange(comp) if arr else (0.0, 1.0)
        if component == "Magnitude":
            lo_v = 0.0
    if not hi_v > lo_v:
        hi_v = lo_v + 1e-12
    lut.RescaleTransferFunction(lo_v, hi_v)
    if hasattr(lut, "AutomaticRescaleRangeMode"):
        lut.AutomaticRescaleRangeMode = "Never"

    bar = GetScalarBar(lut, view)
    bar.Title = legend_title
    bar.ComponentTitle = ""
    bar.TitleColor = bar.LabelColor = [0.0, 0.0, 0.0]
    bar.TitleFontSize, bar.LabelFontSize = 18, 16
    bar.TitleBold = 0
    bar.Orientation = "Vertical"
    bar.WindowLocation = "Any Location"
    bar.Position = [0.90, 0.12]
    bar.ScalarBarLength = 0.76
    bar.ScalarBarThickness = 16
    bar.RangeLabelFormat = "%-#.3g"
    bar.AddRangeLabels = 1
    bar.DrawTickLabels = 1
    bar.AutomaticLabelFormat = 1
    mobile_display.SetScalarBarVisibility(view, True)

    # The frame: the box's x extent, from the floor to a little above the highest ball.
    mm.UpdatePipeline(t)
    b = list(fixed.GetDataInformation().GetBounds())
    bm = list(mobile.GetDataInformation().GetBounds())
    if bm[0] <= bm[1]:
        b = [min(b[i], bm[i]) if i % 2 == 0 else max(b[i], bm[i]) for i in range(6)] if b[0] <= b[1] else bm
    if info and info["box"]:
        lo, hi = [v * MM for v in info["box"][0]], [v * MM for v in info["box"][1]]
    else:
        lo, hi = [b[0], b[2], b[4]], [b[1], b[3], b[5]]
    top = min(hi[2], b[5] + 0.05 * (b[5] - lo[2]))
    frame = Box(XLength=hi[0] - lo[0], YLength=hi[1] - lo[1], ZLength=top - lo[2],
                Center=[0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), 0.5 * (lo[2] + top)])
    frame_display = Show(frame, view)
    frame_display.Representation = "Outline"
    frame_display.AmbientColor = frame_display.DiffuseColor = [0.35, 0.35, 0.35]
    frame_display.Opacity = 1.0
    grid = frame_display.DataAxesGrid
    grid.GridAxesVisibility = 1
    grid.XTitle, grid.YTitle, grid.ZTitle = "x (mm)", "y (mm)", "z (mm)"
    for side in ("X", "Y", "Z"):
        setattr(grid, side + "TitleColor", [0.0, 0.0, 0.0])
        setattr(grid, side + "LabelColor", [0.0, 0.0, 0.0])
        setattr(grid, side + "TitleFontSize", 18)
        setattr(grid, side + "LabelFontSize", 15)
    grid.GridColor = [0.35, 0.35, 0.35]
    grid.ShowGrid = 0
    grid.ShowEdges = 0
    grid.ShowTicks = 1
    grid.FacesToRender = 0x10  # the max-y (z-x) face: ParaView draws only faces behind the data
    grid.AxesToLabel = 0x01 | 0x04  # z labels on its min-x edge, x labels on its min-z edge

    # Side view: looking along +y, z up, x to the right; the scene fills the space left of the colour bar.
    width, height = hi[0] - lo[0], top - lo[2]
    aspect = args.size[0] / float(args.size[1])
    usable = 0.80  # fraction of the width left of the colour bar
    half_h = 1.30 * max(0.5 * height, 0.5 * width / (aspect * usable))
    cx = 0.5 * (lo[0] + hi[0]) + half_h * aspect * (1.0 - usable) * 0.92
    cz = 0.5 * (lo[2] + top) + 0.06 * half_h
    cy = 0.5 * (lo[1] + hi[1])
    Render(view)  # the first render resets the camera: set it after
    view.CameraFocalPoint = [cx, cy, cz]
    view.CameraPosition = [cx, cy - 10.0 * (hi[1] - lo[1] + width), cz]
    view.CameraViewUp = [0.0, 0.0, 1.0]
    view.CameraParallelScale = half_h

    title = args.title if args.title is not None else (info["title"] if info else "")
    text = Text(Text=(title + "    " if title else "") + f"t = {t:.3f} s")
    text_display = Show(text, view)
    text_display.Color = [0.0, 0.0, 0.0]
    text_display.FontSize = 20
    text_display.WindowLocation = "Upper Center"

    Render(view)
    SaveScreenshot(out, view, ImageResolution=list(args.size), TransparentBackground=0)
    print(f"wrote: {out}")


if __name__ == "__main__":
    main()
