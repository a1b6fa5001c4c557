"""The Bezier Volume representation scenes shared by the pvpython, pvbatch, MPI and GUI tests."""
from bv_testing import data_file


def make_view(pvs, size=(400, 400), background=(0.1, 0.1, 0.15), view=None):
    """A render view of the tests: fixed size and background, no orientation axes."""
    if view is None:
        view = pvs.CreateView("RenderView")
    view.ViewSize = list(size)
    view.OrientationAxesVisibility = 0
    view.Background = list(background)
    try:
        view.UseColorPaletteForBackground = 0
    except AttributeError:
        pass
    return view


def setup_scene(pvs, case, view=None, size=(400, 400)):
    """Builds one scene and returns (view, display, data proxy).

    case: "bluntfin" (PLOT3D Reader -> Bezier Volume), "bluntfin-cells" (PLOT3D Reader ->
    Structured Grid To Bezier Hexahedra -> Bezier Volume), "warped" (the built-in warped grid,
    which splits into pieces with ghost cells under MPI), "warped-blocks" (the same grid cut
    into two point-matched blocks, i in [0, 6] and [6, 12], by Extract Subset and grouped: a
    multiblock of two structured grids), "warped-pvts" (the same grid written as a .pvts, one
    piece per rank, and read back by ParaView's reader, which splits it by extents and gives
    each piece its ghost layer), "warped-d3" (the warped grid's Bezier cells, from the
    filter, redistributed by ParaView's Redistribute DataSet, the D3 successor, as it balances
    them over MPI ranks) or "torus" (the built-in torus).
    The colour map is the paper's hue ramp (blue low -> red high), the opacity a linear ramp.
    """
    if case.startswith("bluntfin"):
        xyz, q = data_file("bluntfinxyz.bin"), data_file("bluntfinq.bin")
        data = pvs.PLOT3DReader(registrationName="bluntfin", FileName=xyz, QFileName=[q])
        array, eye, focus, unit = "Density", [-10.0, -20.0, 12.0], [3.0, 3.0, 4.0], 1.5
        if case == "bluntfin-cells":
            data = pvs.StructuredGridToBezierHexahedra(Input=data)
    else:
        data = pvs.BezierVolumeSource(registrationName=case)
        if case.startswith("warped"):
            data.Shape = "Warped Grid"
            data.Dimensions = [13, 13, 13]
            eye, focus, unit = [2.2, -1.6, 2.4], [0.5, 0.5, 0.5], 0.25
            if case == "warped-blocks":
                halves = [pvs.ExtractSubset(Input=data, VOI=voi)
                          for voi in ([0, 6, 0, 12, 0, 12], [6, 12, 0, 12, 0, 12])]
                data = pvs.GroupDatasets(registrationName=case, Input=halves)
            elif case == "warped-pvts":
                import os
                path = os.path.join(os.environ.get("BEZIERVOLUME_TEMP_DIR", "."), "warped.pvts")
                pvs.SaveData(path, proxy=data)  # one piece per rank
                pvs.Delete(data)
                data = pvs.XMLPartitionedStructuredGridReader(registrationName=case,
                                                              FileName=[path])
            elif case == "warped-d3":
                cells = pvs.StructuredGridToBezierHexahedra(Input=data)
                data = pvs.RedistributeDataSet(registrationName=case, Input=cells)
        else:
            eye, focus, unit = [3.5, -5.0, 4.5], [0.0, 0.0, 0.0], 0.5
        array = "Scalars"
    view = make_view(pvs, size, view=view)
    display = pvs.Show(data, view)
    display.SetRepresentationType("Bezier Volume")
    pvs.ColorBy(display, ("POINTS", array))
    display.RescaleTransferFunctionToDataRange(True, False)
    lut = pvs.GetColorTransferFunction(array)
    lut.ApplyPreset("Blue to Red Rainbow", True)
    lo, hi = lut.RGBPoints[0], lut.RGBPoints[-4]
    pwf = pvs.GetOpacityTransferFunction(array)
    pwf.Points = [lo, 0.0, 0.5, 0.0, hi, 0.6, 0.5, 0.0]
    display.ScalarOpacityUnitDistance = unit
    view.CameraPosition = eye
    view.CameraFocalPoint = focus
    view.CameraViewUp = [0, 0, 1]
    view.ResetCamera()
    return view, display, data
