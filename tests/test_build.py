"""The build: how CMake finds CGAL (and what it says when it cannot), and what the sdist holds.

Configure-only (no compile): each CMake run takes a few seconds.
"""

from __future__ import annotations

import json
import re
import shutil
import subprocess
import sys
import tarfile
from pathlib import Path

import pytest

pytestmark = pytest.mark.build

ROOT = Path(__file__).resolve().parents[1]
CMAKE = shutil.which("cmake")
SYSTEM_CGAL_INCLUDE = Path("/usr/include/CGAL")
SYSTEM_CGAL_CONFIG = Path("/usr/lib/x86_64-linux-gnu/cmake/CGAL")

needs_cmake = pytest.mark.skipif(CMAKE is None, reason="needs cmake on PATH")
needs_checkout = pytest.mark.skipif(
    not (ROOT / "CMakeLists.txt").is_file(),
    reason="needs the source checkout (CMakeLists.txt beside tests/), not an installed wheel",
)
needs_system_cgal = pytest.mark.skipif(
    not (SYSTEM_CGAL_INCLUDE / "config.h").is_file()
    or not (SYSTEM_CGAL_CONFIG / "CGALConfig.cmake").is_file(),
    reason="needs the system CGAL's files (Debian's libcgal-dev) to copy",
)


def _flat(text: str) -> str:
    """CMake wraps its messages: compare with every run of whitespace made one space."""
    return " ".join(text.split())


def _configure(build: Path, *options: str, full: bool = False) -> subprocess.CompletedProcess[str]:
    """Configure the checkout into `build`; `full` also gives pybind11 and the Python to use."""
    generator = ["-G", "Ninja"] if shutil.which("ninja") else []  # else CMake's default
    args = [str(CMAKE), "-S", str(ROOT), "-B", str(build), *generator, *options]
    if full:
        pybind11 = pytest.importorskip("pybind11")
        args += [
            f"-Dpybind11_DIR={pybind11.get_cmake_dir()}",
            f"-DPython_EXECUTABLE={sys.executable}",
        ]
    return subprocess.run(args, capture_output=True, text=True, timeout=300)


def _status_line(output: str) -> str:
    lines = [line for line in output.splitlines() if line.startswith("-- pydelaunay: CGAL ")]
    assert len(lines) == 1, output
    return lines[0]


def _include_dirs(build: Path) -> list[str]:
    """The include folders (-I, -isystem), in order, of the compile of one cpp/src file."""
    commands = json.loads((build / "compile_commands.json").read_text())
    command = next(c["command"] for c in commands if c["file"].endswith("cpp/src/delaunay.cpp"))
    return re.findall(r"(?:-I|-isystem\s+)(\S+)", command)


@pytest.fixture(scope="module")
def cgal_copy(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The system CGAL copied in the layout of an unpacked release: include/CGAL, lib/cmake/CGAL."""
    if not (SYSTEM_CGAL_INCLUDE / "config.h").is_file():
        pytest.skip("needs the system CGAL's files (Debian's libcgal-dev) to copy")
    root = tmp_path_factory.mktemp("cgal-release") / "cgal"
    shutil.copytree(SYSTEM_CGAL_INCLUDE, root / "include" / "CGAL", symlinks=True)
    shutil.copytree(SYSTEM_CGAL_CONFIG, root / "lib" / "cmake" / "CGAL", symlinks=True)
    return root


def _assert_uses_copy(result: subprocess.CompletedProcess[str], build: Path, copy: Path) -> None:
    assert result.returncode == 0, result.stdout + result.stderr
    status = _status_line(result.stdout)
    assert re.search(r"CGAL 5\.5(\.\d+)? from ", status), status
    assert status.endswith(f"include: {copy / 'include'}"), status
    assert "fetching" not in result.stdout
    dirs = _include_dirs(build)
    assert str(copy / "include") in dirs, dirs
    # The copy comes before any system folder that also holds CGAL's headers.
    first_system = [i for i, d in enumerate(dirs) if d.startswith("/usr/include")]
    assert all(dirs.index(str(copy / "include")) < i for i in first_system), dirs


@needs_cmake
@needs_checkout
def test_missing_cgal_names_the_package(tmp_path: Path) -> None:
    result = subprocess.run(
        ["cmake", "-S", str(ROOT), "-B", str(tmp_path), "-DCMAKE_DISABLE_FIND_PACKAGE_CGAL=ON"],
        capture_output=True,
        text=True,
    )
    assert result.returncode != 0
    assert "CGAL" in result.stderr and "apt-get install libcgal-dev" in result.stderr


@needs_cmake
@needs_checkout
@needs_system_cgal
def test_system_cgal_is_found_and_nothing_fetched(tmp_path: Path) -> None:
    build = tmp_path / "b"
    result = _configure(build, "-DCMAKE_EXPORT_COMPILE_COMMANDS=ON", full=True)
    assert result.returncode == 0, result.stdout + result.stderr
    status = _status_line(result.stdout)
    assert "from the system package" in status and "include: /usr/include" in status, status
    # With the system CGAL present the fetch is never reached: no download, no FetchContent.
    assert "fetching" not in result.stdout
    assert not (build / "_deps").exists()


@needs_cmake
@needs_checkout
def test_cgal_source_option_is_used_first(tmp_path: Path, cgal_copy: Path) -> None:
    build = tmp_path / "b"
    result = _configure(
        build,
        f"-DPYDELAUNAY_CGAL_SOURCE={cgal_copy}",
        "-DPYDELAUNAY_FETCH_CGAL=OFF",
        "-DCMAKE_EXPORT_COMPILE_COMMANDS=ON",
        full=True,
    )
    _assert_uses_copy(result, build, cgal_copy)
    assert f"from PYDELAUNAY_CGAL_SOURCE={cgal_copy};" in _status_line(result.stdout)


@needs_cmake
@needs_checkout
def test_cgal_dir_is_used_before_the_system(tmp_path: Path, cgal_copy: Path) -> None:
    build = tmp_path / "b"
    config = cgal_copy / "lib" / "cmake" / "CGAL"
    result = _configure(
        build,
        f"-DCGAL_DIR={config}",
        "-DPYDELAUNAY_FETCH_CGAL=OFF",
        "-DCMAKE_EXPORT_COMPILE_COMMANDS=ON",
        full=True,
    )
    _assert_uses_copy(result, build, cgal_copy)
    assert f"from CGAL_DIR={config};" in _status_line(result.stdout)


@needs_cmake
@needs_checkout
def test_cgal_source_that_is_no_release_says_so(tmp_path: Path) -> None:
    (tmp_path / "not-cgal").mkdir()
    result = _configure(tmp_path / "b", f"-DPYDELAUNAY_CGAL_SOURCE={tmp_path / 'not-cgal'}")
    assert result.returncode != 0
    message = _flat(result.stderr)
    assert f"PYDELAUNAY_CGAL_SOURCE={tmp_path / 'not-cgal'} is not an unpacked CGAL release" in (
        message
    )


@needs_cmake
@needs_checkout
def test_empty_cgal_dir_without_system_cgal_or_fetch_names_the_package(tmp_path: Path) -> None:
    """A CGAL_DIR without CGALConfig.cmake is ignored by find_package, which then searches the
    system: CMAKE_IGNORE_PATH with the system package's folder hides it (while Boost, beside it,
    is still found). -DCMAKE_DISABLE_FIND_PACKAGE_CGAL would hide CGAL_DIR too."""
    (tmp_path / "empty").mkdir()
    hidden = ";".join([str(SYSTEM_CGAL_CONFIG), "/lib/x86_64-linux-gnu/cmake/CGAL"])
    result = _configure(
        tmp_path / "b",
        f"-DCGAL_DIR={tmp_path / 'empty'}",
        "-DPYDELAUNAY_FETCH_CGAL=OFF",
        f"-DCMAKE_IGNORE_PATH={hidden}",
    )
    assert result.returncode != 0, result.stdout
    message = _flat(result.stderr)
    assert "pydelaunay needs CGAL (>= 5.5) and it was not found" in message
    assert "apt-get install libcgal-dev" in message
    assert "-DPYDELAUNAY_CGAL_SOURCE=" in message and "-DCGAL_DIR=" in message
    assert "fetching" not in result.stdout


@needs_cmake
@needs_checkout
def test_missing_boost_names_the_package(tmp_path: Path) -> None:
    result = _configure(tmp_path / "b", "-DCMAKE_DISABLE_FIND_PACKAGE_Boost=ON")
    assert result.returncode != 0
    message = _flat(result.stderr)
    assert "CGAL needs the Boost headers" in message
    assert "apt-get install libboost-dev" in message and "-DBoost_ROOT=" in message


def _exact_line(output: str) -> str:
    lines = [line for line in output.splitlines() if "-- pydelaunay: exact arithmetic: " in line]
    assert len(lines) == 1, output
    return lines[0]


def _compile_command(build: Path) -> str:
    commands = json.loads((build / "compile_commands.json").read_text())
    return next(c["command"] for c in commands if c["file"].endswith("cpp/src/snap_rounding.cpp"))


def _links_gmp(build: Path) -> bool:
    """Whether the extension's link line names libgmp or libmpfr (Ninja's or Make's files)."""
    files = [build / "build.ninja", build / "CMakeFiles" / "_core.dir" / "link.txt"]
    text = "".join(f.read_text() for f in files if f.is_file())
    assert text, f"no build file in {build}"
    return re.search(r"lib(gmp|mpfr)\b", text) is not None


@needs_cmake
@needs_checkout
@needs_system_cgal
def test_exact_arithmetic_is_gmp_where_it_is_found(tmp_path: Path) -> None:
    build = tmp_path / "b"
    result = _configure(build, "-DCMAKE_EXPORT_COMPILE_COMMANDS=ON", full=True)
    assert result.returncode == 0, result.stdout + result.stderr
    assert "exact arithmetic: GMP and MPFR" in _exact_line(result.stdout)
    assert "CGAL_DISABLE_GMP" not in _compile_command(build)
    assert _links_gmp(build)


@needs_cmake
@needs_checkout
@needs_system_cgal
def test_exact_arithmetic_boost_when_asked_for_is_header_only(tmp_path: Path) -> None:
    build = tmp_path / "b"
    result = _configure(
        build, "-DCMAKE_EXPORT_COMPILE_COMMANDS=ON", "-DPYDELAUNAY_EXACT=boost", full=True
    )
    assert result.returncode == 0, result.stdout + result.stderr
    assert "exact arithmetic: Boost.Multiprecision" in _exact_line(result.stdout)
    assert "-DCGAL_DISABLE_GMP=1" in _compile_command(build)
    assert not _links_gmp(build)


@needs_cmake
@needs_checkout
@pytest.mark.parametrize("asked", ["auto", "gmp"])
def test_missing_gmp_stops_the_build_naming_the_packages(tmp_path: Path, asked: str) -> None:
    """No silent fallback to the slower backend, which fails on the smallest doubles."""
    result = _configure(
        tmp_path / "b", f"-DPYDELAUNAY_EXACT={asked}", "-DCMAKE_DISABLE_FIND_PACKAGE_GMP=ON"
    )
    assert result.returncode != 0, result.stdout
    message = _flat(result.stderr)
    assert "pydelaunay needs GMP and MPFR for its exact arithmetic" in message
    assert "apt-get install libgmp-dev libmpfr-dev" in message
    assert "-DPYDELAUNAY_EXACT=boost" in message


@needs_cmake
@needs_checkout
def test_boost_without_multiprecision_stops_the_build(tmp_path: Path) -> None:
    """Boost headers without Boost.Multiprecision: no build without exact arithmetic."""
    include = tmp_path / "boost-headers"
    (include / "boost").mkdir(parents=True)
    shutil.copy2("/usr/include/boost/version.hpp", include / "boost")
    result = _configure(
        tmp_path / "b",
        "-DPYDELAUNAY_EXACT=boost",
        f"-DBoost_INCLUDE_DIR={include}",
        "-DBoost_NO_SYSTEM_PATHS=ON",
        "-DBoost_NO_BOOST_CMAKE=ON",
    )
    assert result.returncode != 0, result.stdout
    message = _flat(result.stderr)
    assert "have no Boost.Multiprecision (boost/multiprecision/cpp_int.hpp)" in message, message
    assert str(include) in message
    assert "-DPYDELAUNAY_EXACT=gmp" in message


@needs_cmake
@needs_checkout
def test_an_unknown_exact_arithmetic_is_refused(tmp_path: Path) -> None:
    result = _configure(tmp_path / "b", "-DPYDELAUNAY_EXACT=mpir")
    assert result.returncode != 0
    assert "PYDELAUNAY_EXACT=mpir: give auto, gmp or boost" in _flat(result.stderr)


@needs_checkout
def test_sdist_holds_the_sources_and_tests_and_nothing_built(tmp_path: Path) -> None:
    """The sdist (scikit-build-core's, as `python -m build --sdist` makes it; no compile)."""
    pytest.importorskip("scikit_build_core")
    script = "import sys\nfrom scikit_build_core.build import build_sdist\nbuild_sdist(sys.argv[1])"
    result = subprocess.run(
        [sys.executable, "-c", script, str(tmp_path)],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert result.returncode == 0, result.stdout + result.stderr
    (archive,) = tmp_path.glob("pydelaunay-*.tar.gz")
    with tarfile.open(archive) as sdist:
        names = sdist.getnames()
    top = {name.split("/", 1)[0] for name in names}
    assert len(top) == 1, top
    members = {name.split("/", 1)[1] for name in names if "/" in name}

    needed = {"CMakeLists.txt", "cmake/PydelaunayCGAL.cmake", "pyproject.toml", "README.md"}
    needed |= {"LICENSE", "PKG-INFO", "python/pydelaunay/__init__.py", "tests/conftest.py"}
    # The licences of the libraries a wheel grafts (GMP, MPFR: licenses/README.md), which a
    # wheel built from the sdist must carry.
    needed |= {f"licenses/{name}" for name in ("GMP-NOTICE.txt", "MPFR-NOTICE.txt", "LGPL-3.0.txt")}
    # Every source file CMakeLists.txt compiles, every header, the package's files and the tests.
    cmake_lists = (ROOT / "CMakeLists.txt").read_text()
    needed |= set(re.findall(r"cpp/(?:src|bindings)/\w+\.cpp", cmake_lists))
    for folder, pattern in [
        ("cpp/include", "**/*.hpp"),
        ("python/pydelaunay", "**/*.py"),
        ("python/pydelaunay", "*.pyi"),
        ("tests", "**/*.py"),
    ]:
        needed |= {
            path.relative_to(ROOT).as_posix()
            for path in (ROOT / folder).glob(pattern)
            if "__pycache__" not in path.parts
        }
    assert needed <= members, sorted(needed - members)

    excluded = [
        name
        for name in members
        if name.split("/", 1)[0] in {"build", ".venv", "dist", ".ci", ".hypothesis"}
        or name.endswith((".so", ".pyc", ".whl"))
        or "__pycache__" in name.split("/")
        or re.fullmatch(r"benchmarks/results.*\.json", name)
        or (name.startswith("tests/fuzz/") and not name.endswith(".py"))
    ]
    assert not excluded, excluded
