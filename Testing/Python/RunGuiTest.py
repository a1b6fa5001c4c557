"""Runs the ParaView GUI under the X server of the environment with the plugin from
PV_PLUGIN_PATH and a Python script that opens the built-in torus, switches it to Bezier Volume
and saves a screenshot; compares the screenshot with a baseline. Then, with the GUI still up
and its event loop running, captures its main window from the X server (xwd) and checks that
the render view on screen shows the volume: a screenshot renders off screen and would pass
even when the GUI's own view stays empty (it did, once: Qt repainting the progress bar in the
middle of a render moved the OpenGL state under the mapper). The capture is kept as
OUTPUT-window.png.

    pvpython RunGuiTest.py PARAVIEW PLUGIN_DIR BASELINE OUTPUT
"""
import os
import shutil
import signal
import struct
import subprocess
import sys
import tempfile
import time

import numpy

from bv_testing import compare_images

paraview, plugin_dir, baseline, output = sys.argv[1:5]
here = os.path.dirname(os.path.abspath(__file__))
BACKGROUND = (0.1, 0.1, 0.15)  # bv_scenes.make_view


def read_xwd(path):
    """An XWD file of a 24/32-bit TrueColor window as an (h, w, 3) uint8 RGB array."""
    with open(path, "rb") as f:
        data = f.read()
    header = struct.unpack(">25I", data[:100])
    header_size, width, height = header[0], header[4], header[5]
    byte_order, bits_per_pixel, bytes_per_line, ncolors = header[7], header[11], header[12], header[19]
    if bits_per_pixel != 32:
        raise ValueError("xwd: %d bits per pixel, 32 expected" % bits_per_pixel)
    offset = header_size + 12 * ncolors
    pixels = numpy.frombuffer(data, numpy.uint8, bytes_per_line * height, offset)
    pixels = pixels.reshape(height, bytes_per_line // 4, 4)[:, :width]
    return pixels[:, :, [2, 1, 0]] if byte_order == 0 else pixels[:, :, [1, 2, 3]]


def write_png(rgb, path):
    from vtkmodules.vtkCommonDataModel import vtkImageData
    from vtkmodules.vtkIOImage import vtkPNGWriter
    from vtkmodules.util.numpy_support import numpy_to_vtk
    h, w, _ = rgb.shape
    image = vtkImageData()
    image.SetDimensions(w, h, 1)
    image.GetPointData().SetScalars(numpy_to_vtk(rgb[::-1].reshape(-1, 3).copy()))
    writer = vtkPNGWriter()
    writer.SetFileName(path)
    writer.SetInputData(image)
    writer.Write()


def on_screen_coverage(rgb):
    """Fraction of the render view's pixels (the region of the view's background colour) that
    show something else, and the region's size."""
    bg = numpy.array([round(255 * c) for c in BACKGROUND])
    is_bg = numpy.abs(rgb.astype(int) - bg).max(axis=2) <= 2
    rows, cols = numpy.nonzero(is_bg)
    if rows.size == 0:
        return 0.0, (0, 0)
    view = rgb[rows.min():rows.max() + 1, cols.min():cols.max() + 1].astype(int)
    lit = numpy.abs(view - bg).max(axis=2) > 20
    return float(lit.mean()), view.shape[:2]


def capture_main_window(path):
    tree = subprocess.run(["xwininfo", "-root", "-tree"], stdout=subprocess.PIPE,
                          text=True).stdout
    ids = [line.split()[0] for line in tree.splitlines() if '"ParaView 5' in line]
    if not ids:
        raise RuntimeError("no ParaView main window on the X server")
    with open(path, "wb") as f:
        subprocess.run(["xwd", "-id", ids[0], "-silent"], stdout=f, check=True)


with tempfile.TemporaryDirectory() as tmp:
    script = os.path.join(tmp, "gui.py")
    done = os.path.join(tmp, "done")
    with open(script, "w") as f:
        f.write("import sys\nsys.path.insert(0, %r)\n" % here)
        f.write("from bv_testing import load_plugin\nfrom bv_scenes import setup_scene\n")
        f.write("pvs = load_plugin('')\n")
        f.write("view, display, data = setup_scene(pvs, 'torus', "
                "view=pvs.GetActiveViewOrCreate('RenderView'))\n")
        f.write("assert display.Representation == 'Bezier Volume'\n")
        f.write("pvs.SaveScreenshot(%r, view, ImageResolution=[400, 400])\n" % output)
        f.write("pvs.Render(view)\n")
        f.write("open(%r, 'w').write('ok')\n" % done)
    if os.path.exists(output):
        os.remove(output)
    env = dict(os.environ, PV_PLUGIN_PATH=plugin_dir)
    # --dr: default settings (no welcome dialog, nothing from the user's registry).
    gui = subprocess.Popen([paraview, "--dr", "--script=" + script], env=env)
    coverage = None
    try:
        deadline = time.time() + 240
        while time.time() < deadline and gui.poll() is None and not os.path.exists(done):
            time.sleep(0.5)
        if not os.path.exists(done) or not os.path.exists(output):
            print("FAIL: the GUI did not run the script to the end")
            raise SystemExit(1)
        if shutil.which("xwd") and shutil.which("xwininfo"):
            time.sleep(4)  # the event loop repaints the view
            capture = os.path.join(tmp, "window.xwd")
            capture_main_window(capture)
            rgb = read_xwd(capture)
            write_png(rgb, os.path.splitext(output)[0] + "-window.png")
            coverage, size = on_screen_coverage(rgb)
        else:
            print("on-screen check skipped: xwd / xwininfo not installed (x11-apps, x11-utils)")
    finally:
        gui.send_signal(signal.SIGTERM)
        try:
            gui.wait(timeout=20)
        except subprocess.TimeoutExpired:
            gui.kill()
            gui.wait()
if coverage is not None:
    print("on-screen view (%d x %d): %.1f%% of its pixels show the volume"
          % (size[1], size[0], 100 * coverage))
    # The torus covers about 8% of the view; an empty view shows its background only.
    if coverage < 0.03:
        print("FAIL: the GUI's own view shows no volume")
        raise SystemExit(1)
if not compare_images(output, baseline, 0.02):
    raise SystemExit(1)
