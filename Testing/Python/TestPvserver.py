"""The Bezier Volume representation through ParaView's client-server engine: `mpirun -np 2
pvserver` with a pvpython client; the warped grid is split across the two server ranks and the
image compared with the serial baseline.

    pvpython TestPvserver.py PLUGIN BASELINE OUTPUT
"""
import os
import socket
import subprocess
import sys
import time

from bv_scenes import setup_scene
from bv_testing import compare_images

plugin, baseline, output = sys.argv[1:4]
with socket.socket() as s:
    s.bind(("localhost", 0))
    port = s.getsockname()[1]
log_path = os.path.join(os.environ.get("BEZIERVOLUME_TEMP_DIR", "."), "pvserver-%d.log" % port)
log = open(log_path, "w")
# pvpython is an MPI singleton: its OpenMPI/PMIx variables would make mpirun refuse to start.
env = {k: v for k, v in os.environ.items() if not k.startswith(("OMPI_", "PMIX_", "OPAL_"))}
server = subprocess.Popen(["mpirun", "--allow-run-as-root", "-np", "2", "stdbuf", "-oL", "pvserver",
                           "--server-port=%d" % port], stdout=log, stderr=subprocess.STDOUT,
                          env=env)
ok = False
try:
    deadline = time.time() + 60
    ready = False
    while time.time() < deadline and server.poll() is None:
        time.sleep(0.5)
        with open(log_path) as f:
            if "Accepting connection" in f.read():
                ready = True
                break
    if not ready:
        print("FAIL: pvserver did not start")
        raise SystemExit(1)
    import paraview.simple as pvs
    pvs.Connect("localhost", port)
    pvs.LoadPlugin(plugin, remote=True)  # on the server ranks
    pvs.LoadPlugin(plugin, remote=False)  # and the client's proxy definitions
    view, display, data = setup_scene(pvs, "warped")
    assert display.Representation == "Bezier Volume"
    pvs.SaveScreenshot(output, view, ImageResolution=[400, 400])
    ok = compare_images(output, baseline, 0.02)
    pvs.Delete(display)
    pvs.Delete(view)
    del display, view
    pvs.Disconnect()
finally:
    try:
        server.wait(timeout=20)  # pvserver exits when its client disconnects
    except subprocess.TimeoutExpired:
        server.terminate()
        try:
            server.wait(timeout=20)
        except subprocess.TimeoutExpired:
            server.kill()
    log.close()
    with open(log_path) as f:
        sys.stdout.write(f.read())
if not ok:
    raise SystemExit(1)
