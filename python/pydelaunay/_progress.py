"""Progress reports for long work: a tqdm bar, a plain line on stderr, or the caller's callback."""

from __future__ import annotations

import sys
import threading
import time
from typing import Any, Callable, Union

import numpy as np

__all__ = ["Progress", "ProgressArg", "on_main_thread"]

#: ``progress=`` takes False (silent), True (a tqdm bar, or a line on stderr without tqdm), or a
#: callable ``f(done, total)``.
ProgressArg = Union[bool, Callable[[int, int], Any], None]


def on_main_thread() -> bool:
    """Whether Ctrl-C can reach this thread (Python delivers signals to the main thread only)."""
    return threading.current_thread() is threading.main_thread()


class Progress:
    """Reports ``done`` of ``total`` items; use as a context manager, call with counts."""

    def __init__(
        self,
        progress: ProgressArg,
        total: int,
        desc: str,
        unit: str = "points",
        *,
        rising: bool = False,
    ) -> None:
        # rising: pass on only counts above the last one (the core also calls between counts,
        # to see a Ctrl-C while it sorts or numbers, with the count it reported last).
        self.total, self.desc, self.unit, self._rising, self._done = total, desc, unit, rising, 0
        self._callback: Callable[[int, int], Any] | None = None
        self._bar: Any = None
        self._last_line = 0.0
        if not (progress is None or isinstance(progress, (bool, np.bool_)) or callable(progress)):
            raise TypeError(
                "progress must be True, False or a callable f(done, total), got "
                f"{type(progress).__name__}"
            )
        if callable(progress):
            self._callback = progress
        elif progress:
            try:
                from tqdm.auto import tqdm
            except ImportError:
                self._callback = self._print
            else:
                self._bar = tqdm(
                    total=total, desc=desc, unit="pt" if unit == "points" else unit, unit_scale=True
                )

    @property
    def enabled(self) -> bool:
        return self._callback is not None or self._bar is not None

    def __call__(self, done: int, total: int | None = None) -> None:
        """Report ``done``; work whose size is an estimate also gives its current ``total``."""
        if self._rising and done <= self._done:
            return
        self._done = done
        if total is not None and total != self.total:
            self.total = total
            if self._bar is not None:
                self._bar.total = total
        if self._bar is not None:
            self._bar.update(done - self._bar.n)
        elif self._callback is not None:
            self._callback(done, self.total)

    def _print(self, done: int, total: int) -> None:
        now = time.monotonic()
        if done < total and now - self._last_line < 0.5:
            return
        self._last_line = now
        end = "\n" if done >= total else "\r"
        print(
            f"{self.desc}: {done:,} / {total:,} {self.unit}", end=end, file=sys.stderr, flush=True
        )

    def __enter__(self) -> Progress:
        return self

    def __exit__(self, exc_type: object, *rest: object) -> None:
        if exc_type is None and self.enabled:
            self(self.total)
        if self._bar is not None:
            self._bar.close()
