"""Runs the ParaView GUI under the X server of the environment with the plugin from
PV_PLUGIN_PATH, a Python script that opens the built-in torus, switches it to Bezier Volume and
saves a screenshot; then compares the screenshot with a baseline.

    pvpython RunGuiTest.py PARAVIEW PLUGIN_DIR BASELINE OUTPUT
"""
import os
import subprocess
import sys
import tempfile

from bv_testing import compare_images

paraview, plugin_dir, baseline, output = sys.argv[1:5]
here = os.path.dirname(os.path.abspath(__file__))
with tempfile.TemporaryDirectory() as tmp:
    script = os.path.join(tmp, "gui.py")
    with open(script, "w") as f:
        f.write("import sys\nsys.path.insert(0, %r)\n" % here)
        f.write("from bv_testing import load_plugin\nfrom bv_scenes import setup_scene\n")
        f.write("pvs = load_plugin('')\n")
        f.write("view, display, data = setup_scene(pvs, 'torus', "
                "view=pvs.GetActiveViewOrCreate('RenderView'))\n")
        f.write("assert display.Representation == 'Bezier Volume'\n")
        f.write("pvs.SaveScreenshot(%r, view, ImageResolution=[400, 400])\n" % output)
    events = os.path.join(tmp, "noop.xml")
    with open(events, "w") as f:
        f.write('<?xml version="1.0" ?>\n<pqevents>\n</pqevents>\n')
    if os.path.exists(output):
        os.remove(output)
    env = dict(os.environ, PV_PLUGIN_PATH=plugin_dir)
    # --dr: default settings (no welcome dialog, nothing from the user's registry).
    run = subprocess.run([paraview, "--dr", "--script=" + script, "--test-script=" + events,
                          "--exit"], env=env, timeout=300)
    print("paraview exited with", run.returncode)
    if run.returncode != 0 or not os.path.exists(output):
        print("FAIL: the GUI did not run the script to the end")
        raise SystemExit(1)
if not compare_images(output, baseline, 0.02):
    raise SystemExit(1)
