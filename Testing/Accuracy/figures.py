"""README figures from an accuracy.py results folder (pvpython or python3 with VTK and numpy).

    pvpython Testing/Accuracy/figures.py accuracy-results Documentation/accuracy

- figure4-<scene>.png: the paper's Figure 4 artefact, before and after. Left, the paper's
  per-layer opacity (PerLayer, eq. 8: every cell gets its layers whatever its thickness, so
  thin cells glow); middle, Physical opacity (1 - (1 - a)^(ds/u)); right, the Physical
  reference. Below each, its error against that reference (x 8).
- errors-<scene>.png: Tricubic and Trilinear forward differences (Step Scale 1), projected
  tetrahedra and the 128^3 GPU ray caster, each above its error map against the reference.
"""
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from accuracy import load_rgb  # noqa: E402


def error(a, b):
    import numpy as np
    e = np.clip(np.abs(a - b).max(axis=2) * 8.0, 0, 255)
    return np.repeat(e[:, :, None], 3, axis=2)


def save(rows, path):
    import numpy as np
    from vtkmodules.vtkCommonDataModel import vtkImageData
    from vtkmodules.vtkIOImage import vtkPNGWriter
    from vtkmodules.util.numpy_support import numpy_to_vtk
    # VTK images run bottom to top: the first row of panels goes last.
    img = np.concatenate([np.concatenate(r, axis=1) for r in rows[::-1]], axis=0).astype("uint8")
    out = vtkImageData()
    out.SetDimensions(img.shape[1], img.shape[0], 1)
    out.GetPointData().SetScalars(numpy_to_vtk(img.reshape(-1, 3), deep=1))
    w = vtkPNGWriter()
    w.SetFileName(path)
    w.SetInputData(out)
    w.Write()
    print("wrote", path)


def main():
    src, dst = sys.argv[1], sys.argv[2]
    os.makedirs(dst, exist_ok=True)
    for scene in sorted(os.listdir(src)):
        d = os.path.join(src, scene)
        if not os.path.isdir(d):
            continue
        p = lambda name: os.path.join(d, name + ".png")  # noqa: E731
        if all(os.path.exists(p(n)) for n in ("bezier-tricubic-perlayer-step1",
                                               "bezier-tricubic-physical-step1",
                                               "reference-tricubic-physical")):
            before, _ = load_rgb(p("bezier-tricubic-perlayer-step1"))
            after, _ = load_rgb(p("bezier-tricubic-physical-step1"))
            ref, _ = load_rgb(p("reference-tricubic-physical"))
            save([[before, after, ref], [error(before, ref), error(after, ref), 0 * ref]],
                 os.path.join(dst, "figure4-%s.png" % scene))
        names = [("bezier-tricubic-physical-step1", "reference-tricubic-physical"),
                 ("bezier-trilinear-physical-step1", "reference-trilinear-physical"),
                 ("projected-tetra", "reference-trilinear-physical"),
                 ("resample-gpu", "reference-trilinear-physical")]
        if all(os.path.exists(p(n)) and os.path.exists(p(r)) for n, r in names):
            top, bottom = [], []
            for n, r in names:
                a, _ = load_rgb(p(n))
                b, _ = load_rgb(p(r))
                top.append(a)
                bottom.append(error(a, b))
            save([top, bottom], os.path.join(dst, "errors-%s.png" % scene))


if __name__ == "__main__":
    main()
