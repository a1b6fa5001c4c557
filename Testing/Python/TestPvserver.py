"""The Bezier Volume representation through ParaView's client-server engine: `mpirun -np 2
pvserver` with a pvpython client; the warped grid is split across the two server ranks and the
image compared with the serial baseline.

Each server rank gets an X server of its own (Xvfb, when it is installed): with both ranks on
one X server, one run in about four lost a rank's X connection while ParaView probed the
server's rendering capabilities, and the server then reported that it cannot render.

    pvpython TestPvserver.py PLUGIN BASELINE OUTPUT
"""
import os
import shutil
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


def start_xvfb():
    """An Xvfb on a free display number: (process, ":N"), or (None, None) without Xvfb."""
    xvfb = shutil.which("Xvfb")
    if not xvfb:
        return None, None
    read, write = os.pipe()
    proc = subprocess.Popen([xvfb, "-displayfd", str(write), "-ac", "-noreset", "-nolisten", "tcp",
                             "-screen", "0", "1024x768x24"], pass_fds=(write,),
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    os.close(write)
    with os.fdopen(read) as f:
        number = f.readline().strip()
    if not number:
        proc.kill()
        return None, None
    return proc, ":" + number


displays = [start_xvfb() for rank in range(2)]
command = ["mpirun", "--allow-run-as-root"]
for rank, (_, display) in enumerate(displays):
    if rank:
        command.append(":")
    command += ["-np", "1"] + (["-x", "DISPLAY=" + display] if display else [])
    command += ["stdbuf", "-oL", "pvserver", "--server-port=%d" % port]
server = subprocess.Popen(command, stdout=log, stderr=subprocess.STDOUT, env=env)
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
    for proc, _ in displays:
        if proc:
            proc.terminate()
            proc.wait()
    with open(log_path) as f:
        sys.stdout.write(f.read())
if not ok:
    raise SystemExit(1)
