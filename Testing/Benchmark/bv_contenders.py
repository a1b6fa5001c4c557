"""Scenes and contenders shared by the benchmark and the accuracy measurement (pvpython).

A scene is a structured grid (a PLOT3D dataset from ../shared/data or a built-in synthetic
grid) with the paper's hue ramp, a linear opacity ramp and a fixed camera; a contender is a
volume mapper set up on it: this mapper (Tricubic or Trilinear, structured input or the
filter's Bezier cells, forward differences or the reference) or one of VTK's paths on the
tetrahedralized grid or on a 128^3 resampling.
"""
import json
import os
import shutil
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path[:0] = [os.path.join(ROOT, "build", "lib", "python3.11", "site-packages")]

PLOT3D = {
    "bluntfin": ("bluntfinxyz.bin", "bluntfinq.bin"),
    "comb": ("combxyz.bin", "combq.bin"),
    "post": ("postxyz.bin", "postq.bin"),
}
# Synthetic scenes: (shape, dimensions).
SYNTHETIC = {
    "torus": ("torus", (2, 2, 4)),      # the paper's three cells
    "torus12": ("torus", (2, 2, 13)),   # the same torus in 12 cells
    "warped16": ("warped", (17, 17, 17)),
    "warped32": ("warped", (33, 33, 33)),
    "warped64": ("warped", (65, 65, 65)),
    "warped128": ("warped", (129, 129, 129)),
}
SCENES = list(PLOT3D) + list(SYNTHETIC)
OURS = ["bezier-tricubic", "bezier-trilinear", "bezier-cells-tricubic"]
# This mapper at a coarser Step Scale than its default 1 ("<contender>-step<scale>"): the speed
# it buys, at the accuracy Testing/Accuracy measures for the same Step Scale.
COARSE = ["bezier-tricubic-step0.5", "bezier-tricubic-step0.25", "bezier-trilinear-step0.25"]
VTK_PATHS = ["projected-tetra", "zsweep", "raycast", "resample-gpu"]


def split_step(contender):
    """(contender, step scale): "bezier-tricubic-step0.25" is bezier-tricubic at Step Scale
    0.25; any other name is itself at no particular Step Scale (None)."""
    base, sep, step = contender.rpartition("-step")
    if sep and base in OURS:
        try:
            return base, float(step)
        except ValueError:
            pass
    return contender, None


def load_grid(scene, data_dir):
    """The scene's vtkStructuredGrid with its scalars active, or a string saying why not."""
    import bezier_volume  # noqa: F401
    from bezier_volume import vtkBezierVolumeSource
    from vtkmodules.vtkIOParallel import vtkMultiBlockPLOT3DReader
    if scene in PLOT3D:
        xyz, q = (os.path.join(data_dir, f) for f in PLOT3D[scene])
        if not os.path.exists(xyz):
            return "%s not found" % xyz
        reader = vtkMultiBlockPLOT3DReader()
        reader.SetXYZFileName(xyz)
        reader.SetQFileName(q)
        reader.SetScalarFunctionNumber(100)
        reader.Update()
        grid = reader.GetOutput().GetBlock(0)
        grid.GetPointData().SetActiveScalars("Density")
        return grid
    shape, dims = SYNTHETIC[scene]
    source = vtkBezierVolumeSource()
    if shape == "warped":
        source.SetShapeToWarpedGrid()
    else:
        source.SetShapeToTorus()
    source.SetDimensions(*dims)
    source.Update()
    grid = source.GetOutput()
    grid.GetPointData().SetActiveScalars("Scalars")
    return grid


def diagonal(grid):
    b = grid.GetBounds()
    return ((b[1] - b[0]) ** 2 + (b[3] - b[2]) ** 2 + (b[5] - b[4]) ** 2) ** 0.5


def make_property(grid, transparent_below=0.0):
    """The paper's hue ramp (blue low -> red high), opacity 0 -> 0.5, unit distance diagonal/20.
    With transparent_below f in (0, 1), the opacity is 0 over the lowest fraction f of the data
    range and rises from there (a transfer function that hides part of the volume)."""
    from vtkmodules.vtkCommonDataModel import vtkPiecewiseFunction
    from vtkmodules.vtkRenderingCore import vtkColorTransferFunction, vtkVolumeProperty
    lo, hi = grid.GetPointData().GetScalars().GetRange()
    color = vtkColorTransferFunction()
    color.SetColorSpaceToHSV()
    color.HSVWrapOff()
    color.AddHSVPoint(lo, 0.6667, 1.0, 1.0)
    color.AddHSVPoint(hi, 0.0, 1.0, 1.0)
    opacity = vtkPiecewiseFunction()
    opacity.AddPoint(lo, 0.0)
    if 0.0 < transparent_below < 1.0:
        opacity.AddPoint(lo + transparent_below * (hi - lo), 0.0)
    opacity.AddPoint(hi, 0.5)
    prop = vtkVolumeProperty()
    prop.SetColor(color)
    prop.SetScalarOpacity(opacity)
    prop.SetScalarOpacityUnitDistance(diagonal(grid) / 20.0)
    prop.SetInterpolationTypeToLinear()
    return prop


def make_mapper(contender, grid, step_scale=1.0, opacity="physical", reference=False):
    """(mapper, ours): the contender's volume mapper on grid; ours is the vtkBezierVolumeMapper
    or None. Preprocessing (tetrahedralization, resampling) runs here. A contender named with
    its Step Scale (split_step) takes that one instead of step_scale."""
    import bezier_volume  # noqa: F401
    from bezier_volume import vtkBezierVolumeMapper, vtkStructuredGridToBezierHexahedra
    import vtkmodules.vtkRenderingOpenGL2  # noqa: F401
    import vtkmodules.vtkRenderingVolumeOpenGL2  # noqa: F401
    from vtkmodules.vtkFiltersCore import vtkResampleToImage
    from vtkmodules.vtkFiltersGeneral import vtkDataSetTriangleFilter
    from vtkmodules.vtkRenderingVolume import (vtkGPUVolumeRayCastMapper,
                                               vtkProjectedTetrahedraMapper,
                                               vtkUnstructuredGridVolumeRayCastMapper,
                                               vtkUnstructuredGridVolumeZSweepMapper)
    contender, step = split_step(contender)
    if step is not None:
        step_scale = step
    if contender in OURS:
        ours = vtkBezierVolumeMapper()
        if contender == "bezier-cells-tricubic":
            cells = vtkStructuredGridToBezierHexahedra()
            cells.SetInputData(grid)
            ours.SetInputConnection(cells.GetOutputPort())
        else:
            ours.SetInputData(grid)
        if contender == "bezier-trilinear":
            ours.SetInterpolationModeToTrilinear()
        ours.SetStepScale(step_scale)
        if opacity == "perlayer":
            ours.SetOpacityModeToPerLayer()
        if reference:
            ours.SetRenderMethodToReference()
        ours.AutoAdjustSampleDistancesOff()
        return ours, ours
    if contender == "resample-gpu":
        resample = vtkResampleToImage()
        resample.SetInputDataObject(grid)
        resample.SetSamplingDimensions(128, 128, 128)
        resample.Update()
        image = resample.GetOutput()
        image.GetPointData().SetActiveScalars(grid.GetPointData().GetScalars().GetName())
        mapper = vtkGPUVolumeRayCastMapper()
        mapper.SetInputData(image)
        mapper.AutoAdjustSampleDistancesOff()
        return mapper, None
    tets = vtkDataSetTriangleFilter()
    tets.SetInputData(grid)
    tets.Update()
    mapper = {"projected-tetra": vtkProjectedTetrahedraMapper,
              "zsweep": vtkUnstructuredGridVolumeZSweepMapper,
              "raycast": vtkUnstructuredGridVolumeRayCastMapper}[contender]()
    mapper.SetInputData(tets.GetOutput())
    if hasattr(mapper, "AutoAdjustSampleDistancesOff"):
        mapper.AutoAdjustSampleDistancesOff()
    return mapper, None


def make_window(size):
    """An off-screen size x size window with one black renderer, its context created."""
    from vtkmodules.vtkRenderingCore import vtkRenderer, vtkRenderWindow
    ren = vtkRenderer()
    win = vtkRenderWindow()
    win.SetSize(size, size)
    win.SetMultiSamples(0)
    win.OffScreenRenderingOn()
    win.AddRenderer(ren)
    ren.SetBackground(0, 0, 0)
    win.Render()
    return win, ren


def add_volume(ren, mapper, prop, grid):
    """Adds a vtkVolume of mapper and prop to ren and places the fixed camera; returns it."""
    from vtkmodules.vtkRenderingCore import vtkVolume
    volume = vtkVolume()
    volume.SetMapper(mapper)
    volume.SetProperty(prop)
    ren.AddVolume(volume)
    return place_camera(ren, grid)


def place_camera(ren, grid):
    """The fixed view: from (-1, -0.6, 0.8) diagonals off the centre, z up, reset to fit."""
    b = grid.GetBounds()
    d = diagonal(grid)
    centre = [(b[0] + b[1]) / 2, (b[2] + b[3]) / 2, (b[4] + b[5]) / 2]
    cam = ren.GetActiveCamera()
    cam.SetFocalPoint(*centre)
    cam.SetPosition(centre[0] - d, centre[1] - 0.6 * d, centre[2] + 0.8 * d)
    cam.SetViewUp(0, 0, 1)
    ren.ResetCamera()
    return cam


def run_worker(script, args, timeout):
    """Runs `pvpython script args...` (a worker that prints one line "RESULT <json>") and returns
    that JSON, or {"failed": why} on a crash, a missing result or a timeout."""
    # pvpython's sys.executable names a vtkpython that Debian does not ship.
    cmd = [shutil.which("pvpython") or sys.executable, os.path.abspath(script)] + list(args)
    try:
        run = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL,
                             timeout=timeout)
    except subprocess.TimeoutExpired:
        return {"failed": "timeout after %.0f s" % timeout}
    lines = [l for l in run.stdout.decode().splitlines() if l.startswith("RESULT ")]
    return json.loads(lines[-1][7:]) if lines else {"failed": "exit %d" % run.returncode}
