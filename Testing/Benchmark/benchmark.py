"""Benchmark of vtkBezierVolumeMapper against VTK's volume mappers on the same grids (pvpython).

    pvpython Testing/Benchmark/benchmark.py [--scenes bluntfin comb post warped32 ...]
        [--contenders ...] [--size 512] [--timeout 600] [--out-dir benchmark-results]

Every (scene, contender) runs in its own pvpython process (clean peak-memory figures; a crash
or timeout costs one cell of the table). Per run: first-frame time including all preprocessing
(tetrahedralization, resampling, control points, sorting), steady-frame time (median of 5
frames, each after a 1 degree camera turn), peak memory added (VmHWM after minus VmRSS before
building the pipeline), and this mapper's render statistics. Writes results.json, results.md
(also printed) and steady_vs_cells.png (log-log) into --out-dir.

The image error against an exact reference integrator (accuracy issue) is not measured yet:
the reference does not exist yet, so that column is absent.
"""
import argparse
import json
import os
import platform
import shutil
import statistics
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
SCENES = {
    "bluntfin": ("bluntfinxyz.bin", "bluntfinq.bin"),
    "comb": ("combxyz.bin", "combq.bin"),
    "post": ("postxyz.bin", "postq.bin"),
    "warped32": 33, "warped64": 65, "warped128": 129,
}
CONTENDERS = ["bezier-tricubic", "bezier-trilinear", "bezier-cells-tricubic",
              "projected-tetra", "zsweep", "raycast", "resample-gpu"]
DEFAULT_CONTENDERS = CONTENDERS


def memory_kb(key):
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith(key + ":"):
                return int(line.split()[1])
    return 0


def worker(scene, contender, size, data_dir):
    sys.path[:0] = [os.path.join(ROOT, "build", "lib", "python3.11", "site-packages")]
    import bezier_volume  # noqa: F401
    from bezier_volume import (vtkBezierVolumeMapper, vtkBezierVolumeSource,
                               vtkStructuredGridToBezierHexahedra)
    import vtkmodules.vtkRenderingOpenGL2  # noqa: F401
    import vtkmodules.vtkRenderingVolumeOpenGL2  # noqa: F401
    from vtkmodules.vtkCommonDataModel import vtkPiecewiseFunction
    from vtkmodules.vtkFiltersCore import vtkResampleToImage
    from vtkmodules.vtkFiltersGeneral import vtkDataSetTriangleFilter
    from vtkmodules.vtkIOParallel import vtkMultiBlockPLOT3DReader
    from vtkmodules.vtkRenderingCore import (vtkColorTransferFunction, vtkRenderer,
                                             vtkRenderWindow, vtkVolume, vtkVolumeProperty)
    from vtkmodules.vtkRenderingVolume import (vtkGPUVolumeRayCastMapper,
                                               vtkProjectedTetrahedraMapper,
                                               vtkUnstructuredGridVolumeRayCastMapper,
                                               vtkUnstructuredGridVolumeZSweepMapper)

    # The input grid (read before timing: all contenders start from the same structured grid).
    if scene in ("bluntfin", "comb", "post"):
        xyz, q = (os.path.join(data_dir, f) for f in SCENES[scene])
        if not os.path.exists(xyz):
            return {"skipped": "%s not found" % xyz}
        reader = vtkMultiBlockPLOT3DReader()
        reader.SetXYZFileName(xyz)
        reader.SetQFileName(q)
        reader.SetScalarFunctionNumber(100)
        reader.Update()
        grid = reader.GetOutput().GetBlock(0)
    else:
        n = SCENES[scene]
        source = vtkBezierVolumeSource()
        source.SetShapeToWarpedGrid()
        source.SetDimensions(n, n, n)
        source.Update()
        grid = source.GetOutput()
    grid.GetPointData().SetActiveScalars(grid.GetPointData().GetArrayName(0)
                                         if scene.startswith("warped") else "Density")
    lo, hi = grid.GetPointData().GetScalars().GetRange()
    b = grid.GetBounds()
    diagonal = ((b[1] - b[0]) ** 2 + (b[3] - b[2]) ** 2 + (b[5] - b[4]) ** 2) ** 0.5
    color = vtkColorTransferFunction()
    color.SetColorSpaceToHSV()
    color.HSVWrapOff()
    color.AddHSVPoint(lo, 0.6667, 1.0, 1.0)
    color.AddHSVPoint(hi, 0.0, 1.0, 1.0)
    opacity = vtkPiecewiseFunction()
    opacity.AddPoint(lo, 0.0)
    opacity.AddPoint(hi, 0.5)
    prop = vtkVolumeProperty()
    prop.SetColor(color)
    prop.SetScalarOpacity(opacity)
    prop.SetScalarOpacityUnitDistance(diagonal / 20.0)
    prop.SetInterpolationTypeToLinear()

    ren = vtkRenderer()
    win = vtkRenderWindow()
    win.SetSize(size, size)
    win.SetMultiSamples(0)
    win.OffScreenRenderingOn()
    win.AddRenderer(ren)
    ren.SetBackground(0, 0, 0)
    win.Render()  # create the context before timing
    rss0 = memory_kb("VmRSS")

    t0 = time.perf_counter()
    ours = None
    if contender.startswith("bezier"):
        ours = vtkBezierVolumeMapper()
        if contender == "bezier-cells-tricubic":
            cells = vtkStructuredGridToBezierHexahedra()
            cells.SetInputData(grid)
            ours.SetInputConnection(cells.GetOutputPort())
        else:
            ours.SetInputData(grid)
        if contender == "bezier-trilinear":
            ours.SetInterpolationModeToTrilinear()
        ours.AutoAdjustSampleDistancesOff()
        mapper = ours
    elif contender == "resample-gpu":
        resample = vtkResampleToImage()
        resample.SetInputDataObject(grid)
        resample.SetSamplingDimensions(128, 128, 128)
        resample.Update()
        image = resample.GetOutput()
        image.GetPointData().SetActiveScalars(grid.GetPointData().GetScalars().GetName())
        mapper = vtkGPUVolumeRayCastMapper()
        mapper.SetInputData(image)
        mapper.AutoAdjustSampleDistancesOff()
    else:
        tets = vtkDataSetTriangleFilter()
        tets.SetInputData(grid)
        tets.Update()
        mapper = {"projected-tetra": vtkProjectedTetrahedraMapper,
                  "zsweep": vtkUnstructuredGridVolumeZSweepMapper,
                  "raycast": vtkUnstructuredGridVolumeRayCastMapper}[contender]()
        mapper.SetInputData(tets.GetOutput())
        if hasattr(mapper, "AutoAdjustSampleDistancesOff"):
            mapper.AutoAdjustSampleDistancesOff()
    volume = vtkVolume()
    volume.SetMapper(mapper)
    volume.SetProperty(prop)
    ren.AddVolume(volume)
    cam = ren.GetActiveCamera()
    centre = [(b[0] + b[1]) / 2, (b[2] + b[3]) / 2, (b[4] + b[5]) / 2]
    cam.SetFocalPoint(*centre)
    cam.SetPosition(centre[0] - diagonal, centre[1] - 0.6 * diagonal, centre[2] + 0.8 * diagonal)
    cam.SetViewUp(0, 0, 1)
    ren.ResetCamera()
    win.Render()
    win.WaitForCompletion()
    first = time.perf_counter() - t0
    stats = {}
    if ours is not None:
        stats = {"cells": ours.GetNumberOfCellsRendered(), "samples": ours.GetNumberOfSamples(),
                 "segments": ours.GetNumberOfSegmentsComposited(),
                 "cycles": ours.GetNumberOfCellsInCycles(),
                 "setup_ms": ours.GetSetupTime(), "sort_ms": ours.GetSortTime(),
                 "composite_ms": ours.GetCompositeTime(), "display_ms": ours.GetDisplayTime(),
                 "state_bytes_per_cell": ours.GetStateMemorySize() / max(1, grid.GetNumberOfCells())}
    def turned_frames(n):
        """Times of n frames, each after a 1 degree camera turn."""
        times = []
        for _ in range(n):
            cam.Azimuth(1.0)
            t = time.perf_counter()
            win.Render()
            win.WaitForCompletion()
            times.append(time.perf_counter() - t)
        return times

    frames = turned_frames(5)
    if ours is not None:
        stats["segments_per_second"] = ours.GetNumberOfSegmentsComposited() / max(frames[-1], 1e-9)
    result = {"first_s": first, "steady_s": statistics.median(frames),
              "peak_mb": max(0, memory_kb("VmHWM") - rss0) / 1024.0,
              "cells": grid.GetNumberOfCells(), "stats": stats}
    if ours is not None and contender == "bezier-tricubic":
        # Thread scaling: one thread against all.
        times = {}
        for threads in (1, 2):
            ours.SetNumberOfThreads(threads)
            times[threads] = statistics.median(turned_frames(3))
        result["threads_1_s"], result["threads_2_s"] = times[1], times[2]
    return result


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenes", nargs="+", default=["bluntfin", "comb", "post", "warped32"])
    parser.add_argument("--contenders", nargs="+", default=DEFAULT_CONTENDERS)
    parser.add_argument("--size", type=int, default=512)
    parser.add_argument("--timeout", type=float, default=600)
    parser.add_argument("--out-dir", default="benchmark-results")
    parser.add_argument("--data-dir", default=os.path.join(ROOT, "..", "shared", "data"))
    parser.add_argument("--worker", nargs=2, metavar=("SCENE", "CONTENDER"), help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.worker:
        print("RESULT " + json.dumps(worker(args.worker[0], args.worker[1], args.size, args.data_dir)))
        return
    os.makedirs(args.out_dir, exist_ok=True)
    results = {}
    for scene in args.scenes:
        for contender in args.contenders:
            # pvpython's sys.executable names a vtkpython that Debian does not ship.
            cmd = [shutil.which("pvpython") or sys.executable, os.path.abspath(__file__), "--worker", scene, contender,
                   "--size", str(args.size), "--data-dir", args.data_dir]
            try:
                run = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL,
                                     timeout=args.timeout)
                lines = [l for l in run.stdout.decode().splitlines() if l.startswith("RESULT ")]
                res = json.loads(lines[-1][7:]) if lines else {"failed": "exit %d" % run.returncode}
            except subprocess.TimeoutExpired:
                res = {"failed": "timeout after %.0f s" % args.timeout}
            results.setdefault(scene, {})[contender] = res
            print(scene, contender, json.dumps(res), flush=True)
    meta = {"date": time.strftime("%Y-%m-%d"), "machine": platform.node(),
            "cpu_count": os.cpu_count(), "size": args.size}
    with open(os.path.join(args.out_dir, "results.json"), "w") as f:
        json.dump({"meta": meta, "results": results}, f, indent=1)
    md = table(results, meta)
    with open(os.path.join(args.out_dir, "results.md"), "w") as f:
        f.write(md)
    print(md)
    plot(results, os.path.join(args.out_dir, "steady_vs_cells.png"))


def fmt(v, unit=""):
    return "%.2f%s" % (v, unit) if isinstance(v, (int, float)) else str(v)


def table(results, meta):
    lines = ["Benchmark %s, %s, %d cores, %d² image. Times in seconds, memory in MB." % (
        meta["date"], meta["machine"], meta["cpu_count"], meta["size"]), "",
        "| scene | contender | first frame | steady frame | peak memory added | notes |",
        "|---|---|---|---|---|---|"]
    for scene, row in results.items():
        for contender, r in row.items():
            if "first_s" not in r:
                lines.append("| %s | %s | – | – | – | %s |" % (scene, contender,
                                                            r.get("failed", r.get("skipped"))))
                continue
            note = ""
            if "threads_1_s" in r:
                note = "1 thread %.2f s, 2 threads %.2f s (×%.2f)" % (
                    r["threads_1_s"], r["threads_2_s"], r["threads_1_s"] / r["threads_2_s"])
            if r["stats"]:
                note += "%s%.0f B/cell state, %.1f M segments/s" % (
                    "; " if note else "", r["stats"]["state_bytes_per_cell"],
                    r["stats"]["segments_per_second"] / 1e6)
            lines.append("| %s | %s | %s | %s | %s | %s |" % (
                scene, contender, fmt(r["first_s"]), fmt(r["steady_s"]), fmt(r["peak_mb"]), note))
    lines += ["", "Ratios (this mapper / projected tetrahedra; goals: tricubic steady ≤ 0.5, "
              "trilinear steady ≤ 0.25, first frame ≤ 1):", ""]
    for scene, row in results.items():
        pt = row.get("projected-tetra", {})
        if "steady_s" not in pt:
            continue
        parts = []
        for c in ("bezier-tricubic", "bezier-trilinear"):
            r = row.get(c, {})
            if "steady_s" in r:
                parts.append("%s steady %.2f, first %.2f" % (c, r["steady_s"] / pt["steady_s"],
                                                            r["first_s"] / pt["first_s"]))
        lines.append("- %s: %s" % (scene, "; ".join(parts)))
    return "\n".join(lines) + "\n"


def plot(results, path):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return
    fig, ax = plt.subplots(figsize=(7, 5))
    contenders = sorted({c for row in results.values() for c in row})
    for c in contenders:
        pts = sorted((r["cells"], r["steady_s"]) for row in results.values()
                     for cc, r in row.items() if cc == c and "steady_s" in r)
        if pts:
            ax.loglog([p[0] for p in pts], [p[1] for p in pts], "o-", label=c)
    ax.set_xlabel("cells")
    ax.set_ylabel("steady frame (s)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=100)


if __name__ == "__main__":
    main()
