"""The benchmark script end to end on the built-in warped 16^3 grid (the README's benchmark
command, shrunk to a 128^2 image, three contenders and two one-process rounds): every contender
gets its times, this mapper its statistics and thread pairs, the coarser Step Scale fewer
samples than the default, its ratio in the rounds and its PSNR from an accuracy results file;
the Markdown table names them all. Also the contender names' Step Scale (split_step) and the
accuracy image each contender is compared by."""
import json
import os
import shutil
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BENCH = os.path.join(ROOT, "Testing", "Benchmark")
sys.path.insert(0, BENCH)
import benchmark  # noqa: E402
import bv_contenders  # noqa: E402

split = bv_contenders.split_step
assert split("bezier-tricubic-step0.25") == ("bezier-tricubic", 0.25)
assert split("bezier-trilinear-step2") == ("bezier-trilinear", 2.0)
assert split("bezier-tricubic") == ("bezier-tricubic", None)
assert split("bezier-tricubic-stepx") == ("bezier-tricubic-stepx", None)
assert split("projected-tetra-step2") == ("projected-tetra-step2", None)
assert all(split(c)[0] in bv_contenders.OURS for c in bv_contenders.COARSE)
image = benchmark.accuracy_image
assert image("bezier-tricubic") == "bezier-tricubic-physical-step1"
assert image("bezier-cells-tricubic") == "bezier-tricubic-physical-step1"
assert image("bezier-trilinear-step0.25") == "bezier-trilinear-physical-step0.25"
assert image("bezier-tricubic-step0.5") == "bezier-tricubic-physical-step0.5"
assert image("raycast") == "raycast"

base = os.environ.get("BEZIERVOLUME_TEMP_DIR") or tempfile.gettempdir()
os.makedirs(base, exist_ok=True)
out = tempfile.mkdtemp(prefix="benchmark-", dir=base)
accuracy = os.path.join(out, "accuracy.json")
with open(accuracy, "w") as f:
    json.dump({"meta": {}, "results": {"warped16": {
        "bezier-tricubic-physical-step1": {"psnr": 61.31},
        "bezier-tricubic-physical-step0.25": {"psnr": 52.74},
        "projected-tetra": {"psnr": 39.46}}}}, f)
contenders = ["bezier-tricubic", "bezier-tricubic-step0.25", "projected-tetra"]
cmd = [shutil.which("pvpython") or sys.executable, os.path.join(BENCH, "benchmark.py"),
       "--size", "128", "--scenes", "warped16", "--contenders"] + contenders + [
       "--interleaved-rounds", "2", "--timeout", "300", "--out-dir", out,
       "--accuracy", accuracy]
subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)

with open(os.path.join(out, "results.json")) as f:
    results = json.load(f)
row = results["results"]["warped16"]
assert list(row) == contenders, list(row)
for c in contenders:
    assert row[c].get("first_s", 0) > 0 and row[c].get("steady_s", 0) > 0, (c, row[c])
    assert row[c]["cells"] == 16 ** 3, (c, row[c]["cells"])
ours, coarse = row["bezier-tricubic"], row["bezier-tricubic-step0.25"]
assert ours["stats"]["cells"] > 0 and ours["stats"]["segments"] > 0, ours["stats"]
assert ours["threads_1_s"] > 0 and ours["threads_2_s"] > 0 and ours["thread_pairs"] == 9
assert "threads_1_s" not in coarse
# A quarter of the steps: fewer forward-difference samples (35138 against 880 when written).
assert coarse["stats"]["samples"] < ours["stats"]["samples"], (coarse["stats"], ours["stats"])
assert row["projected-tetra"]["stats"] == {}
rounds = results["interleaved"]["warped16"]
assert set(rounds["times"]) == set(contenders), rounds
assert all(len(t) == 2 and min(t) > 0 for t in rounds["times"].values()), rounds
for c in contenders[:2]:
    assert rounds[c + "_ratio"] > 0, rounds

with open(os.path.join(out, "results.md")) as f:
    md = f.read()
for c, psnr in zip(contenders, ("61.3", "52.7", "39.5")):
    line = next((l for l in md.splitlines() if l.startswith("| warped16 | %s |" % c)), None)
    assert line is not None and "| %s |" % psnr in line, (c, line)
assert "bezier-tricubic-step0.25 steady %.2f" % (
    coarse["steady_s"] / row["projected-tetra"]["steady_s"]) in md, md
assert "bezier-tricubic-step0.25 %.2f" % rounds["bezier-tricubic-step0.25_ratio"] in md, md
shutil.rmtree(out)
print("ok")
