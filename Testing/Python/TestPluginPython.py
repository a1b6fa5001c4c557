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
from bezier_volume import vtkStructuredGridToBezierHexahedra, vtkBezierVolumeSource  # noqa: E402

s = vtkBezierVolumeSource()
f = vtkStructuredGridToBezierHexahedra()
f.SetInputConnection(s.GetOutputPort())
f.SetTension(5.0)  # clamped to [0, 2]
assert f.GetTension() == 2.0
f.Update()
assert f.GetOutput().GetNumberOfCells() == 3
print("plugin and bezier_volume OK:", [n for n in dir(bezier_volume) if n.startswith("vtk")])
