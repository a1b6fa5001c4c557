"""ParaView's colour-map and opacity editors, Scalar Opacity Unit Distance, vector components,
the colour legend, LOD and progress all drive the Bezier Volume representation."""
import sys
import time

from bv_scenes import setup_scene
from bv_testing import load_plugin

plugin = sys.argv[1]
pvs = load_plugin(plugin)
import bezier_volume  # noqa: E402,F401  (the local mapper with its own methods)
from paraview import servermanager  # noqa: E402
from vtkmodules.vtkRenderingCore import vtkWindowToImageFilter  # noqa: E402
from vtkmodules.util.numpy_support import vtk_to_numpy  # noqa: E402

view, display, data = setup_scene(pvs, "torus", size=(160, 160))
renderer = view.GetClientSideObject().GetRenderer()


def mapper():
    volumes = renderer.GetVolumes()
    volumes.InitTraversal()
    return volumes.GetNextVolume().GetMapper()


def image():
    pvs.Render(view)
    grab = vtkWindowToImageFilter()
    grab.SetInput(view.GetRenderWindow())
    grab.ReadFrontBufferOff()
    grab.Update()
    return vtk_to_numpy(grab.GetOutput().GetPointData().GetScalars()).astype(float)


failures = []


def changed(what, before, after, minimum=1.0):
    diff = abs(before - after).mean()
    print("%-40s mean change %.3f" % (what, diff))
    if diff < minimum:
        failures.append(what)


base = image()
assert mapper().GetClassName() == "vtkBezierVolumeMapper"
lut = pvs.GetColorTransferFunction("Scalars")
pwf = pvs.GetOpacityTransferFunction("Scalars")
lut.ApplyPreset("Cool to Warm", True)
changed("colour map preset", base, image())
lut.ApplyPreset("Blue to Red Rainbow", True)
pwf.Points = [pwf.Points[0], 0.0, 0.5, 0.0, pwf.Points[-4], 1.0, 0.5, 0.0]
changed("opacity editor", base, image())
display.ScalarOpacityUnitDistance = 0.05
changed("Scalar Opacity Unit Distance", base, image())
display.ScalarOpacityUnitDistance = 0.5
display.OpacityMode = "None"
changed("Opacity Mode", base, image())
display.OpacityMode = "Physical"
# Colour by a vector's component: the mapper follows the colour map's vector mode.
pvs.ColorBy(display, ("POINTS", "Velocity", "Z"))
display.RescaleTransferFunctionToDataRange(True, False)
image()
m = mapper()
if not (m.GetVectorMode() == m.COMPONENT and m.GetVectorComponent() == 2):
    failures.append("vector component: mode %d component %d" % (m.GetVectorMode(), m.GetVectorComponent()))
pvs.ColorBy(display, ("POINTS", "Velocity", "Magnitude"))
image()
if m.GetVectorMode() != m.MAGNITUDE:
    failures.append("vector magnitude")
# The colour legend of the colour map the representation uses appears over the volume.
before = image()
display.SetScalarBarVisibility(view, True)
bar = pvs.GetScalarBar(pvs.GetColorTransferFunction("Velocity"), view)
if not (display.IsScalarBarVisible(view) and bar.Visibility == 1):
    failures.append("colour legend not shown")
changed("colour legend", before, image())
display.SetScalarBarVisibility(view, False)
# LOD: interactive renders use the interactive image sample distance, still renders not.
view.LODThreshold = 0.0
display.LODImageSampleDistance = 3.0
view.InteractiveRender()
interactive = m.GetImageSampleDistance()
pvs.Render(view)
still = m.GetImageSampleDistance()
print("image sample distance: interactive %.1f, still %.1f" % (interactive, still))
if interactive != 3.0 or still != 1.0:
    failures.append("LOD image sample distance")
# Progress: the mapper's progress reaches ParaView's progress handler.
# The handler passes an event on only when ProgressInterval seconds (clamped to >= 0.01) have
# gone by since the last event it passed, and a 160 x 160 render takes a few milliseconds on a
# fast machine: the previous render's last event can swallow all of this one's. Waiting out
# the interval first makes this render's first event (the mapper's 0 at its start) pass.
handler = servermanager.ActiveConnection.Session.GetProgressHandler()
handler.SetProgressInterval(0.0)
time.sleep(2.0 * handler.GetProgressInterval() + 0.05)
seen = []
tag = handler.AddObserver("ProgressEvent", lambda obj, ev: seen.append(
    (obj.GetLastProgressText(), obj.GetLastProgress())))
display.StepScale = 0.9  # something to render anew
pvs.Render(view)
handler.RemoveObserver(tag)
print("progress events:", len(seen), sorted(set(t for t, _ in seen)))
if not any("Bezier Volume" in (t or "") for t, _ in seen):
    failures.append("no progress from the Bezier Volume representation")
pvs.Delete(display)
pvs.Delete(view)
del display, view
if failures:
    print("FAIL:", failures)
    raise SystemExit(1)
