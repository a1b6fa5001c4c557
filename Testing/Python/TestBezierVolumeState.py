"""Bezier Volume properties survive a state file: save a .pvsm with non-default values, load it
in a fresh session, compare."""
import os
import sys

from bv_testing import load_plugin

plugin, state = sys.argv[1:3]
pvs = load_plugin(plugin)
source = pvs.BezierVolumeSource(registrationName="torus")
view = pvs.CreateView("RenderView")
display = pvs.Show(source, view)
display.SetRepresentationType("Bezier Volume")
pvs.ColorBy(display, ("POINTS", "Scalars"))
values = {"BezierInterpolation": "Trilinear", "Tension": 0.5, "UseMonotoneLimiter": 1,
          "StepScale": 0.5, "OpacityMode": "Per Layer", "UseThicknessCorrection": 1,
          "Gamma": 2.5, "SortMode": "Min Z", "ImageSampleDistance": 2.0,
          "LODImageSampleDistance": 4.0, "NumberOfThreads": 1,
          "ScalarOpacityUnitDistance": 0.123}
for name, value in values.items():
    display.SetPropertyWithName(name, value)
pvs.SaveState(state)
pvs.ResetSession()
pvs = load_plugin(plugin)
pvs.LoadState(state)
source = pvs.FindSource("torus")
view = pvs.GetActiveViewOrCreate("RenderView")
display = pvs.GetDisplayProperties(source, view)
bad = []
assert display.Representation == "Bezier Volume", display.Representation
for name, value in values.items():
    got = display.GetPropertyValue(name)
    if (abs(got - value) > 1e-12) if isinstance(value, float) else got != value:
        bad.append((name, value, got))
print("restored:", {n: display.GetPropertyValue(n) for n in values})
pvs.Render(view)
pvs.Delete(display)
pvs.Delete(view)
del display, view
os.remove(state)
if bad:
    print("FAIL: not restored:", bad)
    raise SystemExit(1)
