"""README.md's code: every ```python block runs as written, in order, in one namespace."""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any

import pytest

README = Path(__file__).resolve().parents[1] / "README.md"
BLOCKS = re.findall(r"^```python\n(.*?)^```$", README.read_text(encoding="utf-8"), re.S | re.M)


def test_readme_has_python_blocks() -> None:
    assert len(BLOCKS) >= 5


def test_readme_blocks_run_in_order(monkeypatch: pytest.MonkeyPatch) -> None:
    matplotlib = pytest.importorskip("matplotlib")
    matplotlib.use("Agg")  # the blocks draw; nothing is shown
    import matplotlib.pyplot as plt

    monkeypatch.setattr(plt, "show", lambda *args, **kwargs: None)
    namespace: dict[str, Any] = {"__name__": "readme"}
    try:
        for number, block in enumerate(BLOCKS, start=1):
            code = compile(block, f"README.md, python block {number}", "exec")
            exec(code, namespace)
    finally:
        plt.close("all")
