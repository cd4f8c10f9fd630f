"""Render one frame of a run's particle snapshots with ParaView: every ball a sphere of its true radius.

Usage (headless, ParaView's pvbatch under a virtual X server; both installed by scripts/setup.sh):

    xvfb-run -a pvbatch tools/render_snapshot.py RUN_DIR [--frame K] [--colour FIELD] [--out PNG]
        [--size W H] [--range MIN MAX] [--log MIN] [--zmax Z] [--title TEXT]

e.g. docs/figures/king_bed_mid_wave.png:
    xvfb-run -a pvbatch tools/render_snapshot.py RUN_DIR --zmax 0.012 --log 0.001 --out king_bed_mid_wave.png

Opens RUN_DIR/snapshots.xdmf (written beside snapshots.h5, or beside snapshots.h5.partial while a run is going
or after it stopped) with ParaView's legacy XDMF reader, XDMFReader. The default reader for .xdmf files,
Xdmf3ReaderS, loads no points from this file: VTK's Xdmf3 wrapper asks each array for its number type before
reading it, and Xdmf3 gives a HyperSlab DataItem (how each frame points into the growing [frames, balls, 3]
datasets) no type until it is read, so geometry and velocity are skipped ("Skipping unrecognized array type
[None]"). In the ParaView GUI, open the file with "XDMF Reader" for the same reason.

Xvfb resets when its last client disconnects and refuses connections meanwhile; pvbatch connects, disconnects
and connects again, so under a bare `xvfb-run` it sometimes aborts with "bad X server connection". The script
holds an X connection of its own from its start, which avoids that (`xvfb-run -a -s "-screen 0 1280x1024x24
-noreset" pvbatch ...` does too).

Goes to frame K (from 0; negative from the end; default -1, the last), draws every ball as a sphere (Glyph
filter, Sphere source of radius 0.5 scaled by 2 x radius_m, so its radius is the ball's), coloured by FIELD:
  velocity (default)      speed |v| of the ball centre, m/s (velocity_m_per_s: v + omega x r of its body),
                          viridis from 0 to the largest speed
  velocity_x, velocity_y, velocity_z   one component of it, m/s, cool-to-warm symmetric about 0
  radius_m, body, shape_index          the static point fields, viridis over their range
--range MIN MAX fixes the colour range (e.g. to compare frames); --log MIN makes the scale logarithmic from MIN
(speeds in a sheet-flow bed span 1 mm/s to 1 m/s). Balls of fixed bodies are drawn grey and left out of the
colour range. The camera looks along +y at the x-z plane (side view of the bed: flow direction x to the right,
z up; every ball of the periodic y extent, nearest in front), with an orthographic projection; the grey frame
is the periodic box's x extent from the floor z = lo to just above the highest ball (or to --zmax Z, in m;
then a note in the lower right counts the balls above the view), with axes in mm. The title is the run's
title, the frame's time and, with a fluid, the free-stream velocity U_inf of the frame. Saves a PNG (default
RUN_DIR/snapshot_paraview.png, W x H pixels, default 1200 x 500) and prints
  points: N             the number of points (balls) the reader loaded for the frame
  balls: N (F fixed)    the number of balls in the HDF5 file (from /balls/radius), if h5py is available
  time: T s             the frame's time
  above the view ...    with --zmax, the number of balls above the view
  wrote: PATH           the PNG written
"""
import argparse
import os
import sys

# ParaView's Python runs the script with sys.argv = [script, args...].
# --colour: (calculator expression on the reader's point fields, name of the result, colour-legend title)
FIELDS = {
    "velocity": ("mag(velocity_m_per_s)", "speed_m_per_s", "speed (m/s)"),
    "velocity_x": ("velocity_m_per_s_X", "velocity_x_m_per_s", "x velocity (m/s)"),
    "velocity_y": ("velocity_m_per_s_Y", "velocity_y_m_per_s", "y velocity (m/s)"),
    "velocity_z": ("velocity_m_per_s_Z", "velocity_z_m_per_s", "z velocity (m/s)"),
    "radius_m": ("radius_m", "ball_radius_m", "ball radius (m)"),
    "body": ("body", "body_index", "body index"),
    "shape_index": ("shape_index", "shape", "shape index"),
}
_X_CONNECTION = None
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
    p.add_argument("--log", type=float, metavar="MIN",
                   help="logarithmic colour scale from MIN (e.g. 0.001 m/s for speed) to the top of the range; "
                        "lower values take the lowest colour")
    p.add_argument("--zmax", type=float, metavar="Z",
                   help="top of the view, m (default: just above the highest ball); balls above it are "
                        "counted in a note")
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
            u_inf = [float(u) for u in f["fluid/free_stream_velocity"][...]] if "fluid" in f else None
            return {"u_inf": u_inf, "balls": int(f["balls/radius"].shape[0]), "fixed": int(f["balls/fixed"][...].sum()),
                    "rmax": float(f["balls/radius"][...].max()) if f["balls/radius"].shape[0] else 0.0,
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
    global _X_CONNECTION
    _X_CONNECTION = hold_x_display()  # kept open until the process exits
    run_dir = os.path.abspath(args.run_dir)
    xdmf = os.path.join(run_dir, "snapshots.xdmf")
    if not os.path.exists(xdmf):
        sys.exit(f"render_snapshot.py: {xdmf} does not exist (was the run's [output] snapshot_interval_s set?)")
    if not os.path.exists(os.path.join(run_dir, "snapshots.h5")):
        # A run still writing (or stopped): its single-writer file is read without HDF5's file lock.
        os.environ.setdefault("HDF5_USE_FILE_LOCKING", "FALSE")
    info = h5_info(run_dir)
    out = os.path.abspath(args.out or os.path.join(run_dir, "snapshot_paraview.png"))

    import importlib.util
    if importlib.util.find_spec("paraview") is None:
        sys.exit("render_snapshot.py: no ParaView here; run it with pvbatch: "
                 "xvfb-run -a pvbatch tools/render_snapshot.py RUN_DIR (scripts/setup.sh installs both)")
    if not os.environ.get("DISPLAY"):
        sys.exit("render_snapshot.py: no X display (DISPLAY is unset) to render in; run it under a virtual one: "
                 "xvfb-run -a pvbatch tools/render_snapshot.py RUN_DIR (scripts/setup.sh installs both)")
    from paraview.simple import (GetActiveViewOrCreate, Box, Calculator, Glyph, GetColorTransferFunction, GetScalarBar,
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

    expression, array, legend_title = FIELDS[args.colour]
    # The colour field as a scalar, computed before the scene is scaled to mm (which scales vectors too).
    field = Calculator(Input=reader)
    field.AttributeType = "Point Data"
    field.ResultArrayName = array
    field.Function = expression
    mm = Transform(Input=field)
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
    grey = 0.40 if args.colour in ("velocity_x", "velocity_y", "velocity_z") else 0.62  # apart from the map's 0
    fixed_display.AmbientColor = fixed_display.DiffuseColor = [grey, grey, grey]

    mobile_display.ColorArrayName = ["POINTS", array]
    lut = GetColorTransferFunction(array)
    signed = args.colour in ("velocity_x", "velocity_y", "velocity_z")
    lut.ApplyPreset("Cool to Warm" if signed else "Viridis (matplotlib)", True)
    mobile_display.LookupTable = lut
    mobile.UpdatePipeline(t)
    if args.range:
        lo_v, hi_v = args.range
    else:
        arr = mobile.GetDataInformation().GetPointDataInformation().GetArrayInformation(array)
        lo_v, hi_v = arr.GetComponentRange(0) if arr else (0.0, 1.0)
        if args.colour == "velocity":
            lo_v = 0.0
        elif signed:  # a diverging map centred on 0
            lo_v, hi_v = -max(abs(lo_v), abs(hi_v)), max(abs(lo_v), abs(hi_v))
    if args.log is not None:
        if not args.log > 0.0 or signed:
            sys.exit("render_snapshot.py: --log needs MIN > 0 and a field that is not signed")
        lo_v = args.log if not args.range else max(args.range[0], args.log)
    if not hi_v > lo_v:
        hi_v = lo_v + 1e-12 if args.log is None else 10.0 * lo_v
    lut.RescaleTransferFunction(lo_v, hi_v)
    if args.log is not None:
        lut.MapControlPointsToLogSpace()  # the preset's colours evenly in log(value), then log mapping
        lut.UseLogScale = 1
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
    bar.ScalarBarThickness = 16
    bar.RangeLabelFormat = "%.3g"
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
    above = 0
    if args.zmax is not None:
        top = MM * args.zmax
        from paraview import servermanager
        from vtkmodules.util.numpy_support import vtk_to_numpy
        data = servermanager.Fetch(reader)
        z = vtk_to_numpy(data.GetPoints().GetData())[:, 2] if data.GetPoints() else []
        above = int((z > args.zmax).sum())
        print(f"above the view (z > {args.zmax:g} m): {above} balls")
    frame = Box(XLength=hi[0] - lo[0], YLength=hi[1] - lo[1], ZLength=top - lo[2],
                Center=[0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), 0.5 * (lo[2] + top)])
    frame_display = Show(frame, view)
    frame_display.Representation = "Outline"
    frame_display.AmbientColor = frame_display.DiffuseColor = [0.35, 0.35, 0.35]
    # The axes: on an invisible box wider than the frame by the largest radius, so that the z labels stand
    # left of the balls across the periodic side (the grid is drawn behind the data).
    rmax = MM * (info["rmax"] if info else 0.0)
    if not rmax:
        rmax = 0.05 * (hi[0] - lo[0])
    axes = Box(XLength=hi[0] - lo[0] + 2.0 * rmax, YLength=hi[1] - lo[1], ZLength=top - lo[2],
               Center=[0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), 0.5 * (lo[2] + top)])
    axes_display = Show(axes, view)
    axes_display.Representation = "Outline"
    axes_display.Opacity = 0.0
    grid = axes_display.DataAxesGrid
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

    # Side view: looking along +y, z up, x to the right. Laid out in pixels: the title above, the x axis
    # below, the z axis labels to the left, then the scene (as large as fits), then the colour bar; the whole
    # centred across the image.
    W, H = args.size
    top_px, bottom_px, label_px, legend_px = 50.0, 62.0, 80.0, 150.0
    width, height = hi[0] - lo[0] + 2.0 * rmax, top - lo[2]
    ppu = min((H - top_px - bottom_px) / height, (W - label_px - legend_px - 20.0) / width)  # pixels per mm
    half_h = 0.5 * H / ppu
    sw, sh = width * ppu, height * ppu
    left0 = max(0.0, 0.5 * (W - (label_px + sw + legend_px)))
    x_centre_px = left0 + label_px + 0.5 * sw
    bottom0 = bottom_px + 0.5 * ((H - top_px - bottom_px) - sh)
    z_centre_px = bottom0 + 0.5 * sh
    cx = 0.5 * (lo[0] + hi[0]) + (0.5 * W - x_centre_px) / ppu
    cz = 0.5 * (lo[2] + top) + (0.5 * H - z_centre_px) / ppu
    cy = 0.5 * (lo[1] + hi[1])
    bar.Position = [min((left0 + label_px + sw + 40.0) / W, 1.0 - 120.0 / W), bottom0 / H]
    bar.ScalarBarLength = max(0.3, sh / H)
    Render(view)  # the first render resets the camera: set it after
    view.CameraFocalPoint = [cx, cy, cz]
    view.CameraPosition = [cx, cy - 10.0 * (hi[1] - lo[1] + width), cz]
    view.CameraViewUp = [0.0, 0.0, 1.0]
    view.CameraParallelScale = half_h

    title = args.title if args.title is not None else (info["title"] if info else "")
    when = f"t = {t:.3f} s"
    if info and info["u_inf"] and k < len(info["u_inf"]):
        when += f", free stream {info['u_inf'][k]:.2f} m/s"  # the XDMF's frame k is row k of the file
    text = Text(Text=(title + "    " if title else "") + when)
    text_display = Show(text, view)
    text_display.Color = [0.0, 0.0, 0.0]
    text_display.FontSize = 20
    text_display.WindowLocation = "Upper Center"
    if above:
        note = Text(Text=f"{above} of {points} balls are above the view (z > {MM * args.zmax:g} mm)")
        note_display = Show(note, view)
        note_display.Color = [0.3, 0.3, 0.3]
        note_display.FontSize = 15
        note_display.WindowLocation = "Lower Right Corner"

    Render(view)
    SaveScreenshot(out, view, ImageResolution=list(args.size), TransparentBackground=0)
    print(f"wrote: {out}")


if __name__ == "__main__":
    main()
