"""The "Bezier Volume" representation in pvpython / pvbatch (also under MPI), against a baseline.

    TestBezierVolumeRepresentation.py PLUGIN CASE BASELINE OUTPUT [THRESHOLD]

CASE as in bv_scenes.setup_scene. Checks that the representation's properties reach the mapper
and that the screenshot matches the baseline (mean error below THRESHOLD, default 0.02). Run
with `pvbatch --symmetric` under MPI, every rank also checks that it rendered only its own
piece: its share of the cells, with the ghost layer it received skipped. The "warped-blocks"
case (two blocks of the warped grid) also checks that both blocks were drawn together: all
cells, the 144 faces between the blocks joined (serial), a part of the cells on each rank (MPI,
as for "warped-d3", the redistributed Bezier cells, and "warped-pvts", the grid read back from
a .pvts, whose pieces must also bring their ghost layer).
"""
import sys

from bv_scenes import setup_scene
from bv_testing import compare_images, load_plugin

plugin, case, baseline, output = sys.argv[1:5]
threshold = float(sys.argv[5]) if len(sys.argv) > 5 else 0.02
pvs = load_plugin(plugin)
from paraview import servermanager  # noqa: E402

pm = servermanager.vtkProcessModule.GetProcessModule()
rank, ranks = pm.GetPartitionId(), pm.GetNumberOfLocalPartitions()
view, display, data = setup_scene(pvs, case)
assert display.Representation == "Bezier Volume", display.Representation
for name, value in (("BezierInterpolation", "Tricubic"), ("OpacityMode", "Physical"),
                    ("SortMode", "Topological"), ("StepScale", 1.0), ("Tension", 1.0)):
    assert display.GetPropertyValue(name) == value, (name, display.GetPropertyValue(name))
pvs.SaveScreenshot(output, view, ImageResolution=[400, 400])


def local_mapper(view):
    """This process's vtkBezierVolumeMapper of the view, with its statistics of the last render."""
    import bezier_volume  # noqa: F401  (so the local mapper is seen with its own methods)
    volumes = view.GetClientSideObject().GetRenderer().GetVolumes()
    volumes.InitTraversal()
    return volumes.GetNextVolume().GetMapper()


ok = True
if ranks > 1 and case in ("warped", "torus"):
    mapper = local_mapper(view)
    dims = data.Dimensions  # the built-in grids (MPI runs use them): cells of the whole grid
    total = (dims[0] - 1) * (dims[1] - 1) * (dims[2] - 1)
    mine = mapper.GetNumberOfCellsRendered()
    ghosts = mapper.GetNumberOfCellsSkipped()
    print("rank %d of %d: %d of %d cells rendered, %d ghost cells skipped"
          % (rank, ranks, mine, total, ghosts))
    if not (0 < mine < total and abs(mine - total / ranks) <= total / ranks / 2 and ghosts > 0):
        print("FAIL: rank %d did not render just its own piece" % rank)
        ok = False
if case in ("warped-blocks", "warped-d3", "warped-pvts"):
    mapper = local_mapper(view)
    drawn = mapper.GetNumberOfCellsRendered() + mapper.GetNumberOfCellsCulled()
    joined = mapper.GetNumberOfJoinedFaces()
    skipped = mapper.GetNumberOfCellsSkipped()
    print("%s, rank %d of %d: %d cells drawn or culled, %d skipped (ghosts), %d faces joined"
          % (case, rank, ranks, drawn, skipped, joined))
    if ranks == 1 and case == "warped-blocks" and (drawn != 12 ** 3 or joined != 144):
        print("FAIL: the two blocks were not drawn together (1728 cells, 144 joined faces)")
        ok = False
    if ranks > 1 and not 0 < drawn < 12 ** 3:
        print("FAIL: rank %d did not render just its own piece" % rank)
        ok = False
    if ranks > 1 and case == "warped-pvts" and skipped == 0:
        print("FAIL: rank %d got no ghost layer from the .pvts reader" % rank)
        ok = False
if rank == 0:
    ok = compare_images(output, baseline, threshold) and ok
pvs.Delete(display)
pvs.Delete(view)
del display, view
if not ok:
    raise SystemExit(1)
