"""The build: a missing CGAL stops CMake with a message that names the package to install."""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


@pytest.mark.skipif(shutil.which("cmake") is None, reason="needs cmake on PATH")
def test_missing_cgal_names_the_package(tmp_path: Path) -> None:
    result = subprocess.run(
        ["cmake", "-S", str(ROOT), "-B", str(tmp_path), "-DCMAKE_DISABLE_FIND_PACKAGE_CGAL=ON"],
        capture_output=True,
        text=True,
    )
    assert result.returncode != 0
    assert "CGAL" in result.stderr and "apt-get install libcgal-dev" in result.stderr
