"""Benchmark of vtkBezierVolumeMapper against VTK's volume mappers on the same grids (pvpython).

    pvpython Testing/Benchmark/benchmark.py [--scenes bluntfin comb post warped32 ...]
        [--contenders ...] [--size 512] [--timeout 600] [--out-dir benchmark-results]
        [--accuracy accuracy-results/results.json] [--transparent-below 0.3]
        [--interleaved-rounds 7]

Every (scene, contender) runs in its own pvpython process (clean peak-memory figures; a crash
or timeout costs one cell of the table). Per run: first-frame time including all preprocessing
(tetrahedralization, resampling, control points, sorting), steady-frame time (median of 5
frames, each after a 1 degree camera turn), peak memory added (VmHWM after minus VmRSS before
building the pipeline), and this mapper's render statistics (the phase times of its first and
of its last steady frame). Writes results.json, results.md
(also printed) and steady_vs_cells.png (log-log) into --out-dir.

The ratios to projected tetrahedra are also measured in one process with the frames in turn
(--interleaved-rounds rounds, each turning every camera by 1 degree and rendering this mapper
Tricubic, Trilinear, at the coarser Step Scales named among the contenders
("bezier-tricubic-step0.25": bv_contenders.COARSE), and projected tetrahedra, the order
rotating from round to round): the
separate runs above are minutes apart, and this machine's speed drifts by more than the
margins the goals are judged by.

The image error of every contender against the reference renderer is measured by
Testing/Accuracy/accuracy.py (it takes minutes per image, too long to repeat here); pass its
results.json with --accuracy to add a PSNR column.
"""
import argparse
import json
import os
import platform
import statistics
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, HERE)
import bv_contenders  # noqa: E402

CONTENDERS = bv_contenders.OURS + bv_contenders.COARSE + bv_contenders.VTK_PATHS
# This mapper's contenders in the one-process ratio rounds, where named.
INTERLEAVED = ["bezier-tricubic", "bezier-trilinear"] + bv_contenders.COARSE
DEFAULT_CONTENDERS = CONTENDERS


def memory_kb(key):
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith(key + ":"):
                return int(line.split()[1])
    return 0


def turned_frame(win, cam):
    """The time of one frame of win after turning cam by 1 degree."""
    cam.Azimuth(1.0)
    t = time.perf_counter()
    win.Render()
    win.WaitForCompletion()
    return time.perf_counter() - t


def worker(scene, contender, size, data_dir, transparent_below=0.0):
    import bv_contenders as bc

    # The input grid (read before timing: all contenders start from the same structured grid).
    grid = bc.load_grid(scene, data_dir)
    if isinstance(grid, str):
        return {"skipped": grid}
    prop = bc.make_property(grid, transparent_below)
    win, ren = bc.make_window(size)  # the context exists before timing
    rss0 = memory_kb("VmRSS")

    t0 = time.perf_counter()
    mapper, ours = bc.make_mapper(contender, grid)
    cam = bc.add_volume(ren, mapper, prop, grid)
    win.Render()
    win.WaitForCompletion()
    first = time.perf_counter() - t0
    stats = {}
    if ours is not None:
        stats = {"cells": ours.GetNumberOfCellsRendered(), "samples": ours.GetNumberOfSamples(),
                 "segments": ours.GetNumberOfSegmentsComposited(),
                 "cycles": ours.GetNumberOfCellsInCycles(),
                 "transparent": ours.GetNumberOfCellsTransparent(),
                 "setup_ms": ours.GetSetupTime(), "sort_ms": ours.GetSortTime(),
                 "composite_ms": ours.GetCompositeTime(), "display_ms": ours.GetDisplayTime(),
                 "state_bytes_per_cell": ours.GetStateMemorySize() / max(1, grid.GetNumberOfCells()),
                 "scratch_mb": ours.GetScratchMemorySize() / 2.0**20}
    def turned_frames(n):
        """Times of n frames, each after a 1 degree camera turn."""
        return [turned_frame(win, cam) for _ in range(n)]

    frames = turned_frames(5)
    if ours is not None:
        stats["segments_per_second"] = ours.GetNumberOfSegmentsComposited() / max(frames[-1], 1e-9)
        # The phases above are the first frame's (its display compiles llvmpipe's shader,
        # about 50 ms); these the last steady frame's.
        stats["steady_phases_ms"] = {"setup": ours.GetSetupTime(), "sort": ours.GetSortTime(),
                                     "composite": ours.GetCompositeTime(),
                                     "display": ours.GetDisplayTime()}
    result = {"first_s": first, "steady_s": statistics.median(frames),
              "peak_mb": max(0, memory_kb("VmHWM") - rss0) / 1024.0,
              "cells": grid.GetNumberOfCells(), "stats": stats}
    if ours is not None and contender == "bezier-tricubic":
        # Thread scaling: one thread against two, frame by frame in turn (this machine's speed
        # drifts over seconds: measured one after the other, a slow spell favoured one count).
        # Nine pairs (five on grids of a million cells and more, whose frames take seconds):
        # five scattered the ratio by 10% and more from run to run.
        times = {1: [], 2: []}
        pairs = 9 if grid.GetNumberOfCells() < 1000000 else 5
        result["thread_pairs"] = pairs
        for _ in range(pairs):
            for threads in (1, 2):
                ours.SetNumberOfThreads(threads)
                times[threads] += turned_frames(1)
        result["threads_1_s"] = statistics.median(times[1])
        result["threads_2_s"] = statistics.median(times[2])
    return result


def worker_interleaved(scene, size, data_dir, rounds, transparent_below=0.0, contenders=None):
    """Steady frames of this mapper (Tricubic, Trilinear and the coarser Step Scales among
    contenders) and of projected tetrahedra on the same scene in one process, frame by frame in
    turn: per contender the frame times, and per round this mapper's frame over projected
    tetrahedra's (their medians are the ratios)."""
    import bv_contenders as bc

    grid = bc.load_grid(scene, data_dir)
    if isinstance(grid, str):
        return {"skipped": grid}
    prop = bc.make_property(grid, transparent_below)
    names = [c for c in INTERLEAVED if c in (contenders or INTERLEAVED[:2])] + ["projected-tetra"]
    views = []
    for name in names:
        win, ren = bc.make_window(size)
        mapper, _ = bc.make_mapper(name, grid)
        cam = bc.add_volume(ren, mapper, prop, grid)
        win.Render()  # the first frame: preprocessing, not timed here
        win.WaitForCompletion()
        views.append((name, win, cam, mapper))
    times = {name: [] for name in names}
    for r in range(rounds):
        for i in range(len(views)):
            name, win, cam, _ = views[(i + r) % len(views)]
            times[name].append(turned_frame(win, cam))
    result = {"rounds": rounds, "times": times}
    for name in names[:-1]:
        result[name + "_ratio"] = statistics.median(
            a / b for a, b in zip(times[name], times["projected-tetra"]))
    return result


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenes", nargs="+", default=["bluntfin", "comb", "post", "warped32"])
    parser.add_argument("--contenders", nargs="+", default=DEFAULT_CONTENDERS)
    parser.add_argument("--size", type=int, default=512)
    parser.add_argument("--timeout", type=float, default=600)
    parser.add_argument("--out-dir", default="benchmark-results")
    parser.add_argument("--data-dir", default=os.path.join(ROOT, "..", "shared", "data"))
    parser.add_argument("--accuracy", metavar="RESULTS_JSON",
                        help="results.json of Testing/Accuracy/accuracy.py on the same scenes and "
                             "size: adds each contender's PSNR against the reference")
    parser.add_argument("--transparent-below", type=float, default=0.0, metavar="F",
                        help="opacity 0 over the lowest fraction F of the data range (default 0: "
                             "the paper's transfer function, as the accuracy script)")
    parser.add_argument("--interleaved-rounds", type=int, default=7, metavar="N",
                        help="rounds of the one-process ratio measurement (default 7; 0: none)")
    parser.add_argument("--worker", nargs=2, metavar=("SCENE", "CONTENDER"), help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.worker:
        if args.worker[1] == "interleaved":
            res = worker_interleaved(args.worker[0], args.size, args.data_dir,
                                     args.interleaved_rounds, args.transparent_below,
                                     args.contenders)
        else:
            res = worker(args.worker[0], args.worker[1], args.size, args.data_dir,
                         args.transparent_below)
        print("RESULT " + json.dumps(res))
        return
    os.makedirs(args.out_dir, exist_ok=True)
    results = {}
    for scene in args.scenes:
        for contender in args.contenders:
            res = bv_contenders.run_worker(
                __file__, ["--worker", scene, contender, "--size", str(args.size),
                           "--data-dir", args.data_dir,
                           "--transparent-below", str(args.transparent_below)], args.timeout)
            results.setdefault(scene, {})[contender] = res
            print(scene, contender, json.dumps(res), flush=True)
    # The one-process ratios, where the table has both sides of them.
    interleaved = {}
    if args.interleaved_rounds > 0 and "projected-tetra" in args.contenders and (
            "bezier-tricubic" in args.contenders or "bezier-trilinear" in args.contenders):
        for scene in args.scenes:
            res = bv_contenders.run_worker(
                __file__, ["--worker", scene, "interleaved", "--size", str(args.size),
                           "--data-dir", args.data_dir,
                           "--interleaved-rounds", str(args.interleaved_rounds),
                           "--transparent-below", str(args.transparent_below),
                           "--contenders"] + args.contenders,
                args.timeout * max(1, args.interleaved_rounds) / 2)
            interleaved[scene] = res
            print(scene, "interleaved", json.dumps(res), flush=True)
    meta = {"date": time.strftime("%Y-%m-%d"), "machine": platform.node(),
            "cpu_count": os.cpu_count(), "size": args.size,
            "transparent_below": args.transparent_below}
    with open(os.path.join(args.out_dir, "results.json"), "w") as f:
        json.dump({"meta": meta, "results": results, "interleaved": interleaved}, f, indent=1)
    accuracy = {}
    if args.accuracy:
        with open(args.accuracy) as f:
            accuracy = json.load(f)["results"]
    md = table(results, meta, accuracy, interleaved)
    with open(os.path.join(args.out_dir, "results.md"), "w") as f:
        f.write(md)
    print(md)
    plot(results, os.path.join(args.out_dir, "steady_vs_cells.png"))


def fmt(v, unit=""):
    return "%.2f%s" % (v, unit) if isinstance(v, (int, float)) else str(v)


def accuracy_image(contender):
    """The accuracy script's image for a benchmark contender: this mapper's at its Step Scale
    (the filter's cells render the structured grid's image), VTK's paths under their names."""
    base, step = bv_contenders.split_step(contender)
    if base not in bv_contenders.OURS:
        return contender
    interp = "trilinear" if base == "bezier-trilinear" else "tricubic"
    return "bezier-%s-physical-step%g" % (interp, 1.0 if step is None else step)


def table(results, meta, accuracy=None, interleaved=None):
    accuracy = accuracy or {}
    interleaved = interleaved or {}
    lines = ["Benchmark %s, %s, %d cores, %d² image. Times in seconds, memory in MB; PSNR (dB) "
             "against the reference renderer (Testing/Accuracy), where measured." % (
                 meta["date"], meta["machine"], meta["cpu_count"], meta["size"]) + (
                 " Opacity 0 over the lowest %g of the data range." % meta["transparent_below"]
                 if meta.get("transparent_below") else ""), "",
             "| scene | contender | first frame | steady frame | peak memory added | PSNR | notes |",
             "|---|---|---|---|---|---|---|"]
    for scene, row in results.items():
        for contender, r in row.items():
            if "first_s" not in r:
                lines.append("| %s | %s | – | – | – | – | %s |" % (
                    scene, contender, r.get("failed", r.get("skipped"))))
                continue
            acc = accuracy.get(scene, {}).get(accuracy_image(contender), {})
            psnr = "%.1f" % acc["psnr"] if "psnr" in acc else "–"
            note = ""
            if "threads_1_s" in r:
                note = "1 thread %.2f s, 2 threads %.2f s (×%.2f, %d pairs)" % (
                    r["threads_1_s"], r["threads_2_s"], r["threads_1_s"] / r["threads_2_s"],
                    r.get("thread_pairs", 5))
            if r["stats"]:
                note += "%s%.0f B/cell state%s, %.1f M segments/s" % (
                    "; " if note else "", r["stats"]["state_bytes_per_cell"],
                    " + %.0f MB scratch" % r["stats"]["scratch_mb"]
                    if "scratch_mb" in r["stats"] else "",
                    r["stats"]["segments_per_second"] / 1e6)
                if r["stats"].get("transparent"):
                    note += "; %d cells skipped as transparent" % r["stats"]["transparent"]
            lines.append("| %s | %s | %s | %s | %s | %s | %s |" % (
                scene, contender, fmt(r["first_s"]), fmt(r["steady_s"]), fmt(r["peak_mb"]), psnr,
                note))
    lines += ["", "Ratios (this mapper / projected tetrahedra; goals: tricubic steady ≤ 0.5, "
              "trilinear steady ≤ 0.25, first frame ≤ 1):", ""]
    for scene, row in results.items():
        pt = row.get("projected-tetra", {})
        if "steady_s" not in pt:
            continue
        parts = []
        for c in INTERLEAVED:
            r = row.get(c, {})
            if "steady_s" in r:
                parts.append("%s steady %.2f, first %.2f" % (c, r["steady_s"] / pt["steady_s"],
                                                            r["first_s"] / pt["first_s"]))
        lines.append("- %s: %s" % (scene, "; ".join(parts)))
    rows = [(scene, r) for scene, r in interleaved.items() if "times" in r]
    if rows:
        lines += ["", "The same ratios in one process, frames in turn (median over the rounds of "
                  "this mapper's frame / projected tetrahedra's in the same round; in brackets "
                  "the median frames, s):", ""]
        for scene, r in rows:
            med = {c: statistics.median(t) for c, t in r["times"].items()}
            ours = [c for c in r["times"] if c != "projected-tetra"]
            lines.append("- %s, %d rounds: %s (%s)" % (
                scene, r["rounds"], ", ".join("%s %.2f" % (c, r[c + "_ratio"]) for c in ours),
                " / ".join("%.3f" % med[c] for c in ours + ["projected-tetra"])))
    for scene, r in interleaved.items():
        if "times" not in r:
            lines.append("- %s, in one process: %s" % (scene, r.get("failed", r.get("skipped"))))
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
