"""PLOT3D Reader (blunt fin) -> Structured Grid To Bezier Hexahedra -> Surface, against a baseline."""
import os
import sys

from bv_scenes import make_view
from bv_testing import compare_images, data_file, load_plugin

plugin, baseline, output = sys.argv[1:4]
pvs = load_plugin(plugin)
xyz, q = data_file("bluntfinxyz.bin"), data_file("bluntfinq.bin")
reader = pvs.PLOT3DReader(registrationName="bluntfin", FileName=xyz, QFileName=[q])
cells = pvs.StructuredGridToBezierHexahedra(Input=reader)
view = make_view(pvs, background=(0.2, 0.2, 0.25))
display = pvs.Show(cells, view)
display.SetRepresentationType("Surface")
pvs.ColorBy(display, ("POINTS", "Density"))
lut = pvs.GetColorTransferFunction("Density")
lut.ApplyPreset("Blue to Red Rainbow", True)
display.RescaleTransferFunctionToDataRange(True, False)
view.CameraPosition = [-10.0, -20.0, 12.0]
view.CameraFocalPoint = [3.0, 3.0, 4.0]
view.CameraViewUp = [0, 0, 1]
view.ResetCamera()
pvs.SaveScreenshot(output, view, ImageResolution=[400, 400])
info = cells.GetDataInformation()
assert info.GetNumberOfCells() == 37479, info.GetNumberOfCells()
ok = compare_images(output, baseline)
# Release the view before the interpreter exits (an exit with a live view fails in GLX teardown).
pvs.Delete(display)
pvs.Delete(view)
del display, view
if not ok:
    raise SystemExit(1)
