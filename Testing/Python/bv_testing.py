"""Shared helpers of BezierVolume's pvpython tests: plugin loading, data lookup, image checks."""
import os
import shutil
import sys

SKIP = 125  # ctest SKIP_RETURN_CODE


def load_plugin(path):
    """Loads BezierVolume.so into paraview.simple (unless PV_PLUGIN_PATH already did)."""
    import paraview.simple as pvs
    from paraview import servermanager
    if hasattr(servermanager.filters, "StructuredGridToBezierHexahedra"):
        pvs._add_functions(vars(pvs))
    else:
        pvs.LoadPlugin(path)
    return pvs


def data_file(name):
    """Path of a dataset in ../shared/data, or exit with ctest's skip code."""
    folder = os.environ.get("BEZIERVOLUME_DATA_DIR", "")
    path = os.path.join(folder, name)
    if not os.path.exists(path):
        print("SKIP: %s not found (the ../shared/data folder is absent)" % path)
        sys.exit(SKIP)
    return path


def compare_images(image, baseline, threshold=0.05):
    """Mean per-pixel error (0..1 of full scale) of image against baseline; fails above threshold.
    A missing baseline fails too, leaving the image beside the test output to review and commit."""
    from vtkmodules.vtkIOImage import vtkPNGReader
    if not os.path.exists(baseline):
        out = os.path.join(os.environ.get("BEZIERVOLUME_TEMP_DIR", "."), "new_" + os.path.basename(baseline))
        shutil.copy(image, out)
        print("FAIL: no baseline %s; the image is in %s" % (baseline, out))
        return False
    readers = []
    for path in (image, baseline):
        r = vtkPNGReader()
        r.SetFileName(path)
        r.Update()
        readers.append(r)
    a, b = (r.GetOutput() for r in readers)
    if a.GetDimensions() != b.GetDimensions():
        print("FAIL: image size %s differs from the baseline's %s" % (a.GetDimensions(), b.GetDimensions()))
        return False
    from vtkmodules.util.numpy_support import vtk_to_numpy
    pa = vtk_to_numpy(a.GetPointData().GetScalars()).astype(float)[:, :3]
    pb = vtk_to_numpy(b.GetPointData().GetScalars()).astype(float)[:, :3]
    err = abs(pa - pb).mean() / 255.0
    print("image error against %s: %.5f (threshold %.3f)" % (os.path.basename(baseline), err, threshold))
    if err > threshold:
        out = os.path.join(os.environ.get("BEZIERVOLUME_TEMP_DIR", "."), "failed_" + os.path.basename(image))
        shutil.copy(image, out)
        return False
    return True
