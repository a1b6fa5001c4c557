"""Volume-render BezierVolume's built-in dataset (or the blunt fin) to a PNG and print the timing.

    pvpython Examples/render_builtin.py [--plugin PATH/BezierVolume.so]
                                        [--shape torus|warped|bluntfin] [--data-dir ../shared/data]
                                        [--input structured|bezier] [--output image.png]
                                        [--size 512] [--interpolation tricubic|trilinear]

The built-in curvilinear grid (the paper's three-quarter torus, or a warped grid with a smooth
field) goes straight into vtkBezierVolumeMapper (--input structured, control points built on the
fly) or through vtkStructuredGridToBezierHexahedra first (--input bezier). --shape bluntfin reads
NASA's blunt fin (PLOT3D, density) from --data-dir instead. The classes come from
the `bezier_volume` Python package next to the plugin (or on PYTHONPATH).
"""
import argparse
import glob
import os
import sys
import time

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--plugin", help="path of BezierVolume.so (its build or install tree holds "
                    "the bezier_volume package); default: ./build")
parser.add_argument("--shape", choices=["torus", "warped", "bluntfin"], default="torus")
parser.add_argument("--data-dir", default=os.path.join(os.path.dirname(os.path.abspath(__file__)),
                                                       "..", "..", "shared", "data"))
parser.add_argument("--input", choices=["structured", "bezier"], default="structured")
parser.add_argument("--interpolation", choices=["tricubic", "trilinear"], default="tricubic")
parser.add_argument("--output", default="bezier_volume.png")
parser.add_argument("--size", type=int, default=512)
args = parser.parse_args()

try:
    import bezier_volume  # noqa: F401
except ImportError:
    plugin = args.plugin or next(iter(glob.glob(os.path.join(
        "build", "lib", "paraview-*", "plugins", "BezierVolume", "BezierVolume.so"))), None)
    if not plugin:
        raise SystemExit("bezier_volume not found: pass --plugin or set PYTHONPATH")
    lib = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(plugin)))))
    sys.path[:0] = glob.glob(os.path.join(lib, "python3*", "site-packages"))
from bezier_volume import (vtkBezierVolumeMapper, vtkBezierVolumeSource,  # noqa: E402
                           vtkStructuredGridToBezierHexahedra)
from vtkmodules.vtkIOImage import vtkPNGWriter  # noqa: E402
from vtkmodules.vtkRenderingCore import (vtkColorTransferFunction, vtkRenderer,  # noqa: E402
                                         vtkRenderWindow, vtkVolume, vtkVolumeProperty,
                                         vtkWindowToImageFilter)
from vtkmodules.vtkCommonDataModel import vtkPiecewiseFunction  # noqa: E402
import vtkmodules.vtkRenderingOpenGL2  # noqa: E402,F401
import vtkmodules.vtkRenderingVolumeOpenGL2  # noqa: E402,F401

t0 = time.perf_counter()
if args.shape == "bluntfin":
    from vtkmodules.vtkIOParallel import vtkMultiBlockPLOT3DReader
    from vtkmodules.vtkCommonExecutionModel import vtkTrivialProducer
    xyz = os.path.join(args.data_dir, "bluntfinxyz.bin")
    if not os.path.exists(xyz):
        raise SystemExit("blunt fin not found in %s (pass --data-dir)" % args.data_dir)
    reader = vtkMultiBlockPLOT3DReader()
    reader.SetXYZFileName(xyz)
    reader.SetQFileName(os.path.join(args.data_dir, "bluntfinq.bin"))
    reader.SetScalarFunctionNumber(100)
    reader.Update()
    source = vtkTrivialProducer()
    source.SetOutput(reader.GetOutput().GetBlock(0))
    source.Update()
    grid = reader.GetOutput().GetBlock(0)
else:
    source = vtkBezierVolumeSource()
    if args.shape == "warped":
        source.SetShapeToWarpedGrid()
        source.SetDimensions(17, 17, 17)
    source.Update()
    grid = source.GetOutput()
lo, hi = grid.GetPointData().GetScalars().GetRange()
b = grid.GetBounds()
diagonal = ((b[1] - b[0]) ** 2 + (b[3] - b[2]) ** 2 + (b[5] - b[4]) ** 2) ** 0.5
mapper = vtkBezierVolumeMapper()
if args.input == "bezier":
    cells = vtkStructuredGridToBezierHexahedra()
    cells.SetInputConnection(source.GetOutputPort())
    mapper.SetInputConnection(cells.GetOutputPort())
else:
    mapper.SetInputConnection(source.GetOutputPort())
if args.interpolation == "trilinear":
    mapper.SetInterpolationModeToTrilinear()

# The paper's hue ramp (blue low -> red high) and a linear opacity ramp.
color = vtkColorTransferFunction()
color.SetColorSpaceToHSV()
color.HSVWrapOff()
color.AddHSVPoint(lo, 0.6667, 1.0, 1.0)
color.AddHSVPoint(hi, 0.0, 1.0, 1.0)
opacity = vtkPiecewiseFunction()
opacity.AddPoint(lo, 0.0)
opacity.AddPoint(hi, 0.5 if args.shape == "bluntfin" else 0.9)
prop = vtkVolumeProperty()
prop.SetColor(color)
prop.SetScalarOpacity(opacity)
prop.SetScalarOpacityUnitDistance(diagonal / 20.0 if args.shape == "bluntfin" else
                                  (0.5 if args.shape == "torus" else 0.25))
volume = vtkVolume()
volume.SetMapper(mapper)
volume.SetProperty(prop)

ren = vtkRenderer()
ren.SetBackground(0.1, 0.1, 0.15)
ren.AddVolume(volume)
win = vtkRenderWindow()
win.SetSize(args.size, args.size)
win.SetMultiSamples(0)
win.OffScreenRenderingOn()
win.AddRenderer(ren)
cam = ren.GetActiveCamera()
eye = {"torus": [3.5, -5.0, 4.5], "warped": [2.2, -1.6, 2.4], "bluntfin": [-1.0, -0.6, 0.8]}
focus = {"torus": [0.0, 0.0, 0.0], "warped": [0.5, 0.5, 0.5], "bluntfin": [0.0, 0.0, 0.0]}
cam.SetPosition(*eye[args.shape])
cam.SetFocalPoint(*focus[args.shape])
cam.SetViewUp(0, 0, 1)
ren.ResetCamera()
t1 = time.perf_counter()
win.Render()
t2 = time.perf_counter()
first = dict(setup=mapper.GetSetupTime(), sort=mapper.GetSortTime(),
             composite=mapper.GetCompositeTime(), display=mapper.GetDisplayTime())
cells_rendered = mapper.GetNumberOfCellsRendered()
segments = mapper.GetNumberOfSegmentsComposited()
grab = vtkWindowToImageFilter()
grab.SetInput(win)
grab.ReadFrontBufferOff()
grab.Update()
writer = vtkPNGWriter()
writer.SetFileName(args.output)
writer.SetInputConnection(grab.GetOutputPort())
writer.Write()
# A steady frame: the camera turned by 1 degree.
cam.Azimuth(1.0)
t3 = time.perf_counter()
win.Render()
t4 = time.perf_counter()
if cells_rendered == 0 or segments == 0 or not os.path.exists(args.output):
    raise SystemExit("BezierVolume: nothing rendered or no image written")
print("BezierVolume: %s (%s input, %s), %d cells rendered, %d segments composited, %d samples"
      % (args.shape, args.input, args.interpolation, cells_rendered, segments,
         mapper.GetNumberOfSamples()))
print("timing: first frame %.3f s (setup %.0f ms, sort %.0f ms, composite %.0f ms, display "
      "%.0f ms), steady frame %.3f s, pipeline %.3f s -> %s"
      % (t2 - t1, first["setup"], first["sort"], first["composite"], first["display"],
         t4 - t3, t1 - t0, os.path.abspath(args.output)))
