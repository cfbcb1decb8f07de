"""Child processes that check how long calls handle signals: a SIGINT flood (the handler runs
many times only if the compiled work polls for signals) and one Ctrl-C (KeyboardInterrupt, the
threads released, the object intact)."""

from __future__ import annotations

import subprocess
import sys
import textwrap


def run_child(script: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-c", script], capture_output=True, text=True, timeout=600
    )


# The child builds `setup` (which defines `call`, a function of no arguments), then runs `call()`
# while another thread sends SIGINT every 20 ms to a handler that counts. Python runs a handler
# at most once per check however often the signal came, and after the call a pending signal is
# handled once: so the handler runs many times only if the core checks for signals while it works.
FLOOD = """
import os, signal, threading, time
import numpy as np, pydelaunay as pdl
{setup}
call()  # warm: the counted call runs the same code with its caches filled
handled = []
signal.signal(signal.SIGINT, lambda *args: handled.append(1))
stop = threading.Event()
def send():
    while not stop.is_set():
        os.kill(os.getpid(), signal.SIGINT)
        time.sleep(0.02)
sender = threading.Thread(target=send)
sender.start()
call()
stop.set()
sender.join()
print(len(handled))
"""


def signals_handled_during(setup: str) -> int:
    """How often a SIGINT handler ran during ``call()`` (defined by ``setup``) in a child flooded
    with SIGINT: more than once only if the call checks for signals while it works."""
    result = run_child(FLOOD.format(setup=textwrap.dedent(setup)))
    assert result.returncode == 0, result.stderr
    return int(result.stdout)


# One SIGINT `delay` seconds into `call()`; then `call()` again must give what it gave before
# (`same(a, b)` decides), and the process must have as many threads as before.
CTRL_C = """
import os, signal, threading, time
import numpy as np, pydelaunay as pdl
{setup}
before = call()
threads = len(os.listdir("/proc/self/task"))
timer = threading.Timer({delay}, lambda: os.kill(os.getpid(), signal.SIGINT))
timer.start()
try:
    call()
except KeyboardInterrupt:
    print("interrupted")
timer.join()
# No thread left behind. (A joined thread can stay listed for a moment after pthread_join
# returns, here or in the count before: wait up to 1 s.)
for _ in range(100):
    if len(os.listdir("/proc/self/task")) <= threads:
        break
    time.sleep(0.01)
print("threads", len(os.listdir("/proc/self/task")) <= threads)
print("same", same(before, call()))
"""


def interrupted(setup: str, delay: float = 0.1) -> list[str]:
    """The child's lines after a Ctrl-C ``delay`` seconds into ``call()``: "interrupted" if it
    raised KeyboardInterrupt, then whether the threads were released and whether ``call()``
    then gives the same as before (``setup`` defines ``call`` and ``same``)."""
    result = run_child(CTRL_C.format(setup=textwrap.dedent(setup), delay=delay))
    assert result.returncode == 0, result.stderr
    return result.stdout.split("\n")[:3]


INTERRUPTED = ["interrupted", "threads True", "same True"]
