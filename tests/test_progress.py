"""Progress reports and interruption of long insertions."""

from __future__ import annotations

import numpy as np
import pytest

import pydelaunay as pdl
from conftest import assert_same_triangulation
from pydelaunay import _core
from signal_helpers import interrupted, signals_handled_during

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


# Signals that arrive while the core works are handled inside the call: the core checks for
# them every `progress_every` points (tests/signal_helpers.py says how the child counts them).
DELAUNAY = """
points = np.random.default_rng(0).random(({n}, 2))
def call():
    return pdl.Delaunay(points).simplices
same = np.array_equal
"""


def test_signals_are_handled_while_the_core_works() -> None:
    assert signals_handled_during(DELAUNAY.format(n=4_000_000)) >= 5


def test_ctrl_c_raises_keyboard_interrupt() -> None:
    assert interrupted(DELAUNAY.format(n=2_000_000), delay=0.2)[0] == "interrupted"
