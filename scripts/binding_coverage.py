"""A pytest plugin that lists the bindings of ``pydelaunay._core`` a test run never called.

    python -m pytest -p binding_coverage tests/test_a.py ...   # with scripts/ on PYTHONPATH

Every function of the module and every method and property of its classes (what
``cpp/bindings/*.cpp`` defines) is wrapped to record its name when called; at the end of the
session the plugin prints the ones no test reached and fails the run if there are any.
``scripts/check.sh sanitizers`` runs its test subset under it, so that the subset keeps
reaching every binding as bindings are added.
"""

from __future__ import annotations

import functools
import inspect
from typing import Any

import pytest

import pydelaunay._core as core

# Bound for Python's protocols or for pickling, not called by pydelaunay's Python layer.
IGNORED = {"__init__", "__new__", "__repr__", "__getstate__", "__setstate__"}
# Bound and typed in _core.pyi, but read by nothing in python/pydelaunay, so that no test of the
# public API reaches them (reported; a binding added unused fails the run).
UNUSED = {"DelaunayCore.number_of_vertices", "Crossings.sites", "VoronoiTopology.triangle_vertex"}

called: set[str] = set()
bindings: list[str] = []


def _recording(name: str, function: Any) -> Any:
    @functools.wraps(function)
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        called.add(name)
        return function(*args, **kwargs)

    return wrapper


def _wrap_class(cls: type) -> None:
    enum = hasattr(cls, "__members__")  # pybind11's py::enum_: name and value are its own
    for attr, value in list(vars(cls).items()):
        if attr in IGNORED or (attr.startswith("_") and attr != "__call__"):
            continue
        if enum and attr in ("name", "value"):
            continue
        name = f"{cls.__name__}.{attr}"
        if type(value) is property:
            getter = _recording(name, value.fget)
            setattr(cls, attr, property(getter, value.fset, value.fdel, value.__doc__))
        elif callable(value) and not inspect.isclass(value):
            setattr(cls, attr, _recording(name, value))
        else:
            # a static property (pybind11's def_property_readonly_static) or a constant
            called.add(name)
        bindings.append(name)


def pytest_configure(config: pytest.Config) -> None:
    for name, value in list(vars(core).items()):
        if name.startswith("_"):
            continue
        if inspect.isclass(value):
            if issubclass(value, BaseException):
                continue
            _wrap_class(value)
        elif callable(value):
            setattr(core, name, _recording(name, value))
            bindings.append(name)


def pytest_sessionfinish(session: pytest.Session, exitstatus: int) -> None:
    missed = [name for name in bindings if name not in called and name not in UNUSED]
    reporter = session.config.pluginmanager.get_plugin("terminalreporter")
    if reporter is not None:
        reporter.write_line(
            f"binding coverage: {len(bindings) - len(missed)} of {len(bindings)} bindings called"
        )
        for name in missed:
            reporter.write_line(f"binding coverage: never called: {name}")
    if missed and session.exitstatus == 0:
        session.exitstatus = pytest.ExitCode.TESTS_FAILED
