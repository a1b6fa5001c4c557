"""Render BezierVolume's built-in dataset to a PNG and print the timing (pvpython / pvbatch).

    pvpython Examples/render_builtin.py [--plugin PATH/BezierVolume.so] [--shape torus|warped]
                                        [--output image.png] [--size 512]

Without --plugin the plugin is taken from PV_PLUGIN_PATH (auto-loaded) or from ./build.
Until the volume mapper lands this renders the filter's tricubic Bezier cells as a surface.
"""
import argparse
import glob
import os
import time

import paraview.simple as pvs
from paraview.simple import (ColorBy, CreateView, GetColorTransferFunction, LoadPlugin,
                             SaveScreenshot, Show, servermanager)

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--plugin", help="path of BezierVolume.so (default: PV_PLUGIN_PATH or ./build)")
parser.add_argument("--shape", choices=["torus", "warped"], default="torus")
parser.add_argument("--output", default="bezier_volume.png")
parser.add_argument("--size", type=int, default=512)
args = parser.parse_args()

if hasattr(servermanager.filters, "StructuredGridToBezierHexahedra"):
    if not hasattr(pvs, "StructuredGridToBezierHexahedra"):  # auto-loaded from PV_PLUGIN_PATH
        pvs._add_functions(vars(pvs))
else:
    plugin = args.plugin
    if not plugin:
        found = glob.glob(os.path.join("build", "lib", "paraview-*", "plugins", "BezierVolume",
                                       "BezierVolume.so"))
        plugin = found[0] if found else None
    if not plugin:
        raise SystemExit("BezierVolume.so not found: pass --plugin or set PV_PLUGIN_PATH")
    LoadPlugin(plugin)  # adds the plugin's proxies to paraview.simple
BezierVolumeSource = pvs.BezierVolumeSource
StructuredGridToBezierHexahedra = pvs.StructuredGridToBezierHexahedra

t0 = time.perf_counter()
source = BezierVolumeSource()
if args.shape == "warped":
    source.Shape = "Warped Grid"
    source.Dimensions = [17, 17, 17]
cells = StructuredGridToBezierHexahedra(Input=source)
cells.UpdatePipeline()
t1 = time.perf_counter()

view = CreateView("RenderView")
view.ViewSize = [args.size, args.size]
view.OrientationAxesVisibility = 0
view.Background = [0.1, 0.1, 0.15]
try:
    view.UseColorPaletteForBackground = 0
except AttributeError:
    pass
display = Show(cells, view)
display.SetRepresentationType("Surface")
display.NonlinearSubdivisionLevel = 3
ColorBy(display, ("POINTS", "Scalars"))
lut = GetColorTransferFunction("Scalars")
lut.ApplyPreset("Blue to Red Rainbow", True)
display.RescaleTransferFunctionToDataRange(True, False)
view.CameraPosition = [4.0, -6.0, 7.0] if args.shape == "torus" else [2.2, -1.6, 2.4]
view.CameraFocalPoint = [0.0, 0.0, 0.0] if args.shape == "torus" else [0.5, 0.5, 0.5]
view.CameraViewUp = [0, 0, 1]
view.ResetCamera()
SaveScreenshot(args.output, view, ImageResolution=[args.size, args.size])
t2 = time.perf_counter()
info = cells.GetDataInformation()
if info.GetNumberOfCells() == 0 or not os.path.exists(args.output):
    raise SystemExit("BezierVolume: no cells converted or no image written")
print("BezierVolume: %s, %d Bezier cells, %d control points" % (
    args.shape, info.GetNumberOfCells(), info.GetNumberOfPoints()))
print("timing: convert %.3f s, render + save %.3f s, total %.3f s -> %s" % (
    t1 - t0, t2 - t1, t2 - t0, os.path.abspath(args.output)))
