"""Progress reports and interruption of long insertions."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

import pydelaunay as pdl
from conftest import assert_same_triangulation
from pydelaunay import _core

EVERY = _core.DelaunayCore.progress_every


class Stop(Exception):
    pass


def test_callback_sees_rising_counts_ending_at_the_total() -> None:
    n = 3 * EVERY + 123
    calls: list[tuple[int, int]] = []
    pdl.Delaunay(
        np.random.default_rng(0).random((n, 2)), progress=lambda d, t: calls.append((d, t))
    )
    assert calls == [(k * EVERY, n) for k in (1, 2, 3)] + [(n, n)]


def test_small_inputs_report_only_completion() -> None:
    calls: list[tuple[int, int]] = []
    pdl.Delaunay([[0, 0], [1, 0], [0, 1]], progress=lambda d, t: calls.append((d, t)))
    assert calls == [(3, 3)]


def test_progress_true_reports_on_stderr(capsys: pytest.CaptureFixture[str]) -> None:
    pdl.Delaunay(np.random.default_rng(1).random((EVERY + 1, 2)), progress=True)
    assert "Delaunay" in capsys.readouterr().err


def test_interrupted_insert_leaves_the_object_as_it_was() -> None:
    rng = np.random.default_rng(2)
    first, second = rng.random((1000, 2)), rng.random((2 * EVERY, 2))
    tri = pdl.Delaunay(first)
    reference = pdl.Delaunay(first)

    def stop(done: int, total: int) -> None:
        raise Stop

    with pytest.raises(Stop):
        tri.insert(second, progress=stop)
    assert_same_triangulation(tri, reference)
    assert np.array_equal(tri.find_simplex(second[:500]), reference.find_simplex(second[:500]))
    # And it goes on working: the same as never having been interrupted.
    tri.insert(second[:5000])
    reference.insert(second[:5000])
    assert_same_triangulation(tri, reference)


def run_child(script: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-c", script], capture_output=True, text=True, timeout=300
    )


# Signals that arrive while the core works are handled inside the call: the core checks for
# them every `progress_every` points. Python runs a handler at most once per check however
# often the signal came, and after the call a pending signal is handled once: so a stream of
# signals reaches the handler many times only if the core checks for them while it works.
SIGNALS_DURING_CALL = """
import os, signal, threading, time
import numpy as np, pydelaunay as pdl
points = np.random.default_rng(0).random((4_000_000, 2))
handled = []
signal.signal(signal.SIGINT, lambda *args: handled.append(1))
stop = threading.Event()
def send():
    while not stop.is_set():
        os.kill(os.getpid(), signal.SIGINT)
        time.sleep(0.02)
sender = threading.Thread(target=send)
sender.start()
pdl.Delaunay(points)
stop.set()
sender.join()
print(len(handled))
"""


def test_signals_are_handled_while_the_core_works() -> None:
    result = run_child(SIGNALS_DURING_CALL)
    assert int(result.stdout) >= 5, result.stderr


CTRL_C = """
import os, signal, threading, time
import numpy as np, pydelaunay as pdl
points = np.random.default_rng(0).random((2_000_000, 2))
threading.Thread(target=lambda: (time.sleep(0.2), os.kill(os.getpid(), signal.SIGINT))).start()
try:
    pdl.Delaunay(points)
except KeyboardInterrupt:
    print("interrupted")
"""


def test_ctrl_c_raises_keyboard_interrupt() -> None:
    assert run_child(CTRL_C).stdout.strip() == "interrupted"
