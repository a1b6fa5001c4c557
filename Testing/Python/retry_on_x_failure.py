"""Runs a command; if it fails because a process could not connect to the X server ("bad X
server connection", or, for pvserver, the server then reporting that it cannot render: seen
when Xvfb ran without -noreset and reset as its last client left, or when two test suites start
X clients at once), runs it once more. Any other failure is reported as it is.

    python3 retry_on_x_failure.py COMMAND [ARGS...]
"""
import subprocess
import sys

for attempt in (1, 2):
    run = subprocess.run(sys.argv[1:], stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
    text = run.stdout.decode(errors="replace")
    sys.stdout.write(text)
    sys.stdout.flush()
    x_failed = ("bad X server connection" in text or
                "require remote rendering which, however, is not available" in text)
    if run.returncode == 0 or not x_failed or attempt == 2:
        sys.exit(run.returncode)
    print("retry_on_x_failure: an X connection failed (infrastructure, not the test); retrying once")
