"""Image error of every mode of vtkBezierVolumeMapper and of VTK's paths against the reference
renderer (pvpython).

    pvpython Testing/Accuracy/accuracy.py [--scenes torus warped16 bluntfin comb post]
        [--size 512] [--steps 0.25 0.5 1 2] [--no-perlayer] [--timeout 1800]
        [--out-dir accuracy-results] [--data-dir ../shared/data] [--reuse-references]

Per scene (Testing/Benchmark/bv_contenders.py: grid, hue ramp, camera) every image is rendered
in its own pvpython process into a black off-screen window and saved as PNG:
- the reference (RenderMethod REFERENCE, tolerance 1e-4) for Tricubic and Trilinear, in Physical
  and (unless --no-perlayer) PerLayer opacity;
- this mapper's forward differences for both interpolations, both opacity modes and each
  --steps Step Scale;
- VTK's paths on the same grid: the tetrahedralized grid (vtkDataSetTriangleFilter) through
  vtkProjectedTetrahedraMapper, vtkUnstructuredGridVolumeZSweepMapper and
  vtkUnstructuredGridVolumeRayCastMapper, and ResampleToImage 128^3 + the GPU ray caster; they
  interpolate linearly, so they are compared with the Trilinear Physical reference.
Each image is compared with its reference on the 8-bit RGB the window shows: RMSE and maximum
error in 8-bit levels, PSNR in dB (peak 255). Error maps (|difference| x 8, the largest channel)
are saved beside the images. Writes results.json and results.md (also printed) to --out-dir.
"""
import argparse
import json
import math
import os
import platform
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(ROOT, "Testing", "Benchmark"))
import bv_contenders as bc  # noqa: E402


def jobs(steps, perlayer):
    """(name, contender, options, reference name) of every image of a scene."""
    opacities = ["physical", "perlayer"] if perlayer else ["physical"]
    out = []
    for interp in ("tricubic", "trilinear"):
        for op in opacities:
            out.append(("reference-%s-%s" % (interp, op), "bezier-" + interp,
                        {"opacity": op, "reference": True}, None))
    for interp in ("tricubic", "trilinear"):
        for op in opacities:
            for step in steps:
                out.append(("bezier-%s-%s-step%g" % (interp, op, step), "bezier-" + interp,
                            {"opacity": op, "step_scale": step},
                            "reference-%s-%s" % (interp, op)))
    for path in bc.VTK_PATHS:
        out.append((path, path, {}, "reference-trilinear-physical"))
    return out


def worker(scene, name, contender, options, size, data_dir, out_dir):
    from vtkmodules.vtkIOImage import vtkPNGWriter
    from vtkmodules.vtkRenderingCore import vtkWindowToImageFilter
    grid = bc.load_grid(scene, data_dir)
    if isinstance(grid, str):
        return {"skipped": grid}
    win, ren = bc.make_window(size)
    t0 = time.perf_counter()
    mapper, ours = bc.make_mapper(contender, grid, **options)
    bc.add_volume(ren, mapper, bc.make_property(grid), grid)
    win.Render()
    win.WaitForCompletion()
    seconds = time.perf_counter() - t0
    grab = vtkWindowToImageFilter()
    grab.SetInput(win)
    grab.ReadFrontBufferOff()
    grab.Update()
    writer = vtkPNGWriter()
    writer.SetFileName(os.path.join(out_dir, name + ".png"))
    writer.SetInputConnection(grab.GetOutputPort())
    writer.Write()
    result = {"seconds": seconds, "cells": grid.GetNumberOfCells()}
    if ours is not None:
        result["samples"] = ours.GetNumberOfSamples()
        result["segments"] = ours.GetNumberOfSegmentsComposited()
    return result


def load_rgb(path):
    from vtkmodules.vtkIOImage import vtkPNGReader
    from vtkmodules.util.numpy_support import vtk_to_numpy
    reader = vtkPNGReader()
    reader.SetFileName(path)
    reader.Update()
    img = reader.GetOutput()
    w, h, _ = img.GetDimensions()
    a = vtk_to_numpy(img.GetPointData().GetScalars()).reshape(h, w, -1)[:, :, :3]
    return a.astype("float64"), img


def compare(image, reference, error_map):
    """RMSE and max error (8-bit levels), PSNR (dB); writes the error map."""
    import numpy as np
    from vtkmodules.vtkIOImage import vtkPNGWriter
    from vtkmodules.util.numpy_support import numpy_to_vtk
    a, img = load_rgb(image)
    b, _ = load_rgb(reference)
    diff = np.abs(a - b)
    mse = float(np.mean(diff ** 2))
    err = np.clip(diff.max(axis=2) * 8.0, 0, 255).astype("uint8")
    out = type(img)()
    out.SetDimensions(err.shape[1], err.shape[0], 1)
    out.GetPointData().SetScalars(numpy_to_vtk(err.reshape(-1), deep=1))
    writer = vtkPNGWriter()
    writer.SetFileName(error_map)
    writer.SetInputData(out)
    writer.Write()
    return {"rmse": math.sqrt(mse), "psnr": 10 * math.log10(255.0 ** 2 / mse) if mse > 0 else 99.0,
            "max": float(diff.max())}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenes", nargs="+",
                        default=["torus", "warped16", "bluntfin", "comb", "post"])
    parser.add_argument("--size", type=int, default=512)
    parser.add_argument("--steps", nargs="+", type=float, default=[0.25, 0.5, 1.0, 2.0])
    parser.add_argument("--no-perlayer", action="store_true")
    parser.add_argument("--timeout", type=float, default=1800)
    parser.add_argument("--out-dir", default="accuracy-results")
    parser.add_argument("--data-dir", default=os.path.join(ROOT, "..", "shared", "data"))
    parser.add_argument("--reuse-references", action="store_true",
                        help="keep the reference images and timings already in --out-dir "
                             "(re-measure the other images only) and the scenes not named")
    parser.add_argument("--worker", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.worker:
        w = json.loads(args.worker)
        print("RESULT " + json.dumps(worker(w["scene"], w["name"], w["contender"], w["options"],
                                            args.size, args.data_dir, w["out"])))
        return
    results, previous = {}, {}
    if args.reuse_references and os.path.exists(os.path.join(args.out_dir, "results.json")):
        with open(os.path.join(args.out_dir, "results.json")) as f:
            previous = json.load(f)["results"]
        # Scenes not re-run this time stay as they were.
        results = {s: r for s, r in previous.items() if s not in args.scenes}
    for scene in args.scenes:
        scene_dir = os.path.join(args.out_dir, scene)
        os.makedirs(scene_dir, exist_ok=True)
        for name, contender, options, ref in jobs(args.steps, not args.no_perlayer):
            kept = previous.get(scene, {}).get(name)
            if (ref is None and kept and "seconds" in kept
                    and os.path.exists(os.path.join(scene_dir, name + ".png"))):
                results.setdefault(scene, {})[name] = kept
                print(scene, name, "(kept)", json.dumps(kept), flush=True)
                continue
            spec = json.dumps({"scene": scene, "name": name, "contender": contender,
                               "options": options, "out": scene_dir})
            res = bc.run_worker(__file__, ["--worker", spec, "--size", str(args.size),
                                           "--data-dir", args.data_dir], args.timeout)
            if ref and "seconds" in res:
                ref_png = os.path.join(scene_dir, ref + ".png")
                if os.path.exists(ref_png):
                    res["reference"] = ref
                    res.update(compare(os.path.join(scene_dir, name + ".png"), ref_png,
                                       os.path.join(scene_dir, name + "-error.png")))
            results.setdefault(scene, {})[name] = res
            print(scene, name, json.dumps(res), flush=True)
    order = [s for s in previous if s in results] + [s for s in results if s not in previous]
    results = {s: results[s] for s in order}
    meta = {"date": time.strftime("%Y-%m-%d"), "machine": platform.node(),
            "cpu_count": os.cpu_count(), "size": args.size}
    os.makedirs(args.out_dir, exist_ok=True)
    with open(os.path.join(args.out_dir, "results.json"), "w") as f:
        json.dump({"meta": meta, "results": results}, f, indent=1)
    md = table(results, meta)
    with open(os.path.join(args.out_dir, "results.md"), "w") as f:
        f.write(md)
    print(md)


def table(results, meta):
    lines = ["Accuracy %s, %s, %d² image, 8-bit RGB over black; errors in 8-bit levels." % (
        meta["date"], meta["machine"], meta["size"]), "",
        "| scene | image | against | RMSE | PSNR (dB) | max error | render time (s) |",
        "|---|---|---|---|---|---|---|"]
    for scene, row in results.items():
        for name, r in row.items():
            if "seconds" not in r:
                lines.append("| %s | %s | | | | | %s |" % (scene, name,
                                                          r.get("failed", r.get("skipped"))))
            elif "rmse" in r:
                lines.append("| %s | %s | %s | %.2f | %.1f | %.0f | %.1f |" % (
                    scene, name, r["reference"], r["rmse"], r["psnr"], r["max"], r["seconds"]))
            else:
                lines.append("| %s | %s | (reference) | | | | %.1f |" % (scene, name,
                                                                         r["seconds"]))
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    main()
