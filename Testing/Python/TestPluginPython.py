"""pvpython loads BezierVolume.so, finds its proxies, and imports the bezier_volume package."""
import sys

from bv_testing import load_plugin

pvs = load_plugin(sys.argv[1])
source = pvs.BezierVolumeSource(Shape="Warped Grid", Dimensions=[5, 4, 3])
cells = pvs.StructuredGridToBezierHexahedra(Input=source, Tension=0.5)
cells.UpdatePipeline()
info = cells.GetDataInformation()
expected_points = (3 * 4 + 1) * (3 * 3 + 1) * (3 * 2 + 1)
assert info.GetNumberOfCells() == 4 * 3 * 2, info.GetNumberOfCells()
assert info.GetNumberOfPoints() == expected_points, info.GetNumberOfPoints()
assert cells.PointData["Velocity"].GetNumberOfComponents() == 3
# Array selection: deselecting Velocity drops it from the output.
cells.PointArrays = ["Scalars"]
cells.UpdatePipeline()
assert "Velocity" not in cells.PointData.keys(), cells.PointData.keys()
assert "Scalars" in cells.PointData.keys()

import bezier_volume  # noqa: E402
from bezier_volume import (vtkBezierVolumeMapper, vtkBezierVolumeSource,  # noqa: E402
                           vtkStructuredGridToBezierHexahedra)

s = vtkBezierVolumeSource()
f = vtkStructuredGridToBezierHexahedra()
f.SetInputConnection(s.GetOutputPort())
f.SetTension(5.0)  # clamped to [0, 2]
assert f.GetTension() == 2.0
f.Update()
assert f.GetOutput().GetNumberOfCells() == 3
# Both modules' classes: the mapper renders without a window in pvpython too.
from vtkmodules.vtkRenderingCore import vtkCamera, vtkVolumeProperty  # noqa: E402
from vtkmodules.vtkCommonDataModel import vtkPiecewiseFunction  # noqa: E402
from vtkmodules.vtkCommonCore import vtkFloatArray  # noqa: E402
m = vtkBezierVolumeMapper()
m.SetInputConnection(f.GetOutputPort())
m.Update()
opacity = vtkPiecewiseFunction()
opacity.AddPoint(-10, 0.5)
opacity.AddPoint(10, 0.5)
prop = vtkVolumeProperty()
prop.SetScalarOpacity(opacity)
cam = vtkCamera()
cam.SetPosition(3, -6, 5)
cam.SetClippingRange(1, 20)
rgba, depth = vtkFloatArray(), vtkFloatArray()
assert m.RenderImage(prop, cam.GetModelViewTransformMatrix(),
                     cam.GetProjectionTransformMatrix(1.0, -1, 1), 32, 32, rgba, depth) == 1
assert m.GetNumberOfCellsRendered() == 3 and max(rgba.GetRange(3)) > 0.1, m.GetNumberOfCellsRendered()
print("plugin and bezier_volume OK:", [n for n in dir(bezier_volume) if n.startswith("vtk")])
