"""Triangle's own files: ``.node``, ``.poly``, ``.ele``, ``.edge``, ``.neigh`` and ``.area``, read
and written.

The formats are those Triangle documents (https://www.cs.cmu.edu/~quake/triangle.html), so that a
Triangle user's input files and outputs work unchanged:

- ``#`` starts a comment anywhere on a line; blank lines are skipped; fields are separated by any
  whitespace.
- The objects of a file are numbered consecutively from 0 or 1. A ``.node`` or ``.poly`` file
  says which by the number of its first vertex (as Triangle reads it), and every other section
  follows the same numbering. In the arrays here every index is 0-based; ``first_index`` keeps
  the file's base, and the writers take one.
- A header line may leave out its trailing fields, which then take Triangle's defaults (a
  dimension of 2, no attributes, no boundary markers, 3 nodes per triangle).
- A region line may hold one value after its coordinates instead of two: Triangle uses it as
  both the regional attribute and the maximum area, and so does :func:`read_poly`. A maximum
  area of zero or less means none (Triangle's convention) and reads as NaN; so does one in an
  ``.area`` file (the per-triangle bounds of ``-r -a``), and NaN is written as -1.
- Voronoi edges (``.v.edge``) may be infinite rays, written ``<edge #> <endpoint> -1 <dx> <dy>``.

A reader returns a frozen dataclass of read-only arrays, or raises a ``ValueError`` naming the
file and the (1-based) line at fault: a truncated file, a wrong count, a non-numeric token, an
index out of range, a non-finite coordinate, a line after the last section. Readers and writers
take a path (``str`` or ``os.PathLike``) or an open text file. A writer checks every argument
before it writes anything, and writes floats by ``repr``, so that reading gives back the same
doubles.
"""

from __future__ import annotations

import math
import os
import re
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import IO, Any, Union

import numpy as np
from numpy.typing import NDArray

from ._validation import as_count, as_indices, as_points, as_segments

__all__ = [
    "EdgeFile",
    "EleFile",
    "NeighFile",
    "NodeFile",
    "PolyFile",
    "read_area",
    "read_edge",
    "read_ele",
    "read_neigh",
    "read_node",
    "read_poly",
    "write_area",
    "write_edge",
    "write_ele",
    "write_neigh",
    "write_node",
    "write_poly",
]

#: A file to read or write: a path, or an open text file.
Source = Union[str, os.PathLike[str], IO[str]]

_INT32 = (-(2**31), 2**31 - 1)  # Triangle's indices and markers are C ints
_INTEGER = re.compile(r"[+-]?[0-9]+")
_REAL = re.compile(r"[+-]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?")
_NON_FINITE = re.compile(r"[+-]?(?:inf(?:inity)?|nan)", re.IGNORECASE)


# -- the results ------------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class NodeFile:
    """A ``.node`` file: vertices with their attributes and boundary markers.

    Attributes
    ----------
    points : (n, 2) float64
    point_attributes : (n, a) float64
    vertex_markers : (n,) int32, or None when the file has no marker column
    first_index : int
        0 or 1: the number of the file's first vertex.
    """

    points: NDArray[np.float64]
    point_attributes: NDArray[np.float64]
    vertex_markers: NDArray[np.int32] | None
    first_index: int


@dataclass(frozen=True, eq=False)
class PolyFile:
    """A ``.poly`` file: a planar straight line graph with holes and regions.

    Attributes
    ----------
    points, point_attributes, vertex_markers
        As in :class:`NodeFile` (from the ``.node`` file of the same name when the ``.poly``
        lists no vertices).
    segments : (s, 2) int32
        0-based vertex indices.
    segment_markers : (s,) int32, or None when the file has no marker column
    holes : (h, 2) float64
        A point in each hole.
    regions : (r, 4) float64
        Rows (x, y, attribute, max_area); max_area is NaN where there is none.
    first_index : int
        0 or 1, as the file numbers its objects.
    """

    points: NDArray[np.float64]
    point_attributes: NDArray[np.float64]
    vertex_markers: NDArray[np.int32] | None
    segments: NDArray[np.int32]
    segment_markers: NDArray[np.int32] | None
    holes: NDArray[np.float64]
    regions: NDArray[np.float64]
    first_index: int


@dataclass(frozen=True, eq=False)
class EleFile:
    """An ``.ele`` file: triangles (3 corners, or 6 nodes for Triangle's ``-o2``).

    Attributes
    ----------
    triangles : (m, 3) or (m, 6) int32
        0-based vertex indices, corners counterclockwise, then the edge midpoints if any.
    triangle_attributes : (m, a) float64
    first_index : int
    """

    triangles: NDArray[np.int32]
    triangle_attributes: NDArray[np.float64]
    first_index: int


@dataclass(frozen=True, eq=False)
class EdgeFile:
    """An ``.edge`` file (or a Voronoi ``.v.edge`` file, whose edges may be rays).

    Attributes
    ----------
    edges : (e, 2) int32
        0-based vertex indices; the second is -1 for an infinite ray.
    rays : (e, 2) float64
        The direction of each ray; NaN for a finite edge.
    edge_markers : (e,) int32, or None when the file has no marker column
    first_index : int
    """

    edges: NDArray[np.int32]
    rays: NDArray[np.float64]
    edge_markers: NDArray[np.int32] | None
    first_index: int


@dataclass(frozen=True, eq=False)
class NeighFile:
    """A ``.neigh`` file: the three neighbors of each triangle.

    Attributes
    ----------
    neighbors : (m, 3) int32
        0-based triangle indices, -1 for none; neighbor k is opposite corner k.
    first_index : int
    """

    neighbors: NDArray[np.int32]
    first_index: int


def _frozen(array: NDArray[Any]) -> NDArray[Any]:
    array.flags.writeable = False
    return array


# -- the tokenizer, shared by every reader ------------------------------------------------------


class _Lines:
    """The lines of a file that hold something (comments cut), with their numbers, read in order;
    and the errors, which name the file and the line."""

    def __init__(self, name: str, text: str, path: str | None) -> None:
        self.name, self.path = name, path
        lines = text.split("\n")
        self._records = [
            (number, tokens)
            for number, line in enumerate(lines, 1)
            if (tokens := line.split("#", 1)[0].split())
        ]
        self._last = max(1, len(lines) - (lines[-1] == ""))  # the number of the last line
        self._next = 0
        self.last_line = 0  # the number of the line last taken

    def error(self, line: int, message: str) -> ValueError:
        return ValueError(f"{self.name}, line {line}: {message}")

    def at_end(self) -> bool:
        return self._next == len(self._records)

    def take(self, what: str) -> tuple[int, list[str]]:
        if self.at_end():
            raise self.error(self._last, f"the file ends, but {what} should follow")
        self._next += 1
        self.last_line, tokens = self._records[self._next - 1]
        return self.last_line, tokens

    def take_rows(self, count: int, what: str) -> list[tuple[int, list[str]]]:
        """The next ``count`` lines, each a ``what``."""
        rows = self._records[self._next : self._next + count]
        if len(rows) < count:
            self._next += len(rows)
            self.take(f"{what} {len(rows) + 1} of {count}")  # raises: the file ends
        self._next += count
        if rows:
            self.last_line = rows[-1][0]
        return rows

    def finish(self, after: str) -> None:
        if not self.at_end():
            line, tokens = self._records[self._next]
            raise self.error(line, f"{' '.join(tokens)!r} follows {after}, which end the file")

    def number(self, line: int, token: str, label: str, kind: str) -> float:
        """``token`` as a number: an integer (kind "i", a C int) or a finite real ("r")."""
        if kind == "i":
            if not _INTEGER.fullmatch(token):
                raise self.error(line, f"the {label} {token!r} is not an integer")
            value = int(token)
            if not _INT32[0] <= value <= _INT32[1]:
                raise self.error(line, f"the {label} {token} is beyond a 32-bit integer")
            return value
        if _NON_FINITE.fullmatch(token):
            raise self.error(line, f"the {label} {token!r} is not finite")
        if not _REAL.fullmatch(token):
            raise self.error(line, f"the {label} {token!r} is not a number")
        real = float(token)
        if not math.isfinite(real):
            raise self.error(line, f"the {label} {token} is not finite (beyond a double)")
        return real


def _open(source: Source) -> _Lines:
    """Read ``source`` (a path or an open text file) whole."""
    read = getattr(source, "read", None)
    if read is None:
        path = os.fspath(source)  # type: ignore[arg-type]
        with open(path, encoding="utf-8", errors="replace") as file:
            return _Lines(str(path), file.read(), str(path))
    text = read()
    if not isinstance(text, str):
        raise TypeError(f"the file must be opened in text mode, got {type(text).__name__}")
    name = getattr(source, "name", None)
    if isinstance(name, str):
        return _Lines(name, text, name if os.path.isfile(name) else None)
    return _Lines(f"<{type(source).__name__}>", text, None)


#: A column of a table: its label in messages, its kind ("i" or "r") and its place in the row.
_Column = tuple[str, str, int]


def _plain(labels: Sequence[tuple[str, str]], optional: int = 0) -> list[list[_Column]]:
    """The layouts of a table whose rows hold ``labels`` in order, the last ``optional`` of
    them left out in some rows."""
    columns = [(label, kind, k) for k, (label, kind) in enumerate(labels)]
    return [columns[: len(columns) - k] for k in range(optional + 1)]


@dataclass(frozen=True)
class _Table:
    """``count`` rows of numbers (NaN where a row's layout has no such column), their lines."""

    what: str
    lines: list[int]
    values: NDArray[np.float64]

    def numbers(self) -> NDArray[np.int64]:
        return self.values[:, 0].astype(np.int64)


def _header(src: _Lines, what: str, fields: Sequence[tuple[str, int | None]]) -> list[int]:
    """A header line of counts, each a non-negative integer; missing trailing fields take their
    defaults (None: required)."""
    line, tokens = src.take(f"the {what} header")
    if len(tokens) > len(fields):
        names = ", ".join(name for name, _ in fields)
        raise src.error(
            line,
            f"the {what} header has {len(tokens)} numbers, but at most {len(fields)} ({names})",
        )
    values: list[int] = []
    for k, (name, default) in enumerate(fields):
        if k < len(tokens):
            value = int(src.number(line, tokens[k], name, "i"))
            if value < 0:
                raise src.error(line, f"the {name} is negative ({value})")
        elif default is None:
            raise src.error(line, f"the {what} header has no {name}")
        else:
            value = default
        values.append(value)
    return values


def _require(src: _Lines, value: int, allowed: Sequence[int], name: str) -> None:
    """A header field with few valid values: check it, blaming the line just read."""
    if value not in allowed:
        words = " or ".join(map(str, allowed))
        raise src.error(src.last_line, f"the {name} must be {words}, got {value}")


def _table(
    src: _Lines, count: int, what: str, layouts: Sequence[Sequence[_Column]], width: int
) -> _Table:
    """``count`` rows, each in one of ``layouts`` (told apart by their lengths)."""
    by_length = {len(layout): layout for layout in layouts}
    records = src.take_rows(count, what)
    lines = [line for line, _ in records]
    rows = [tokens for _, tokens in records]
    odd = [k for k, row in enumerate(rows) if len(row) not in by_length]
    if odd:
        expected = " or ".join(map(str, sorted(by_length)))
        labels = ", ".join(label for label, _, _ in layouts[0])
        given = len(rows[odd[0]])
        raise src.error(
            lines[odd[0]],
            f"this {what} line has {given} number{'s' * (given != 1)}, but {expected} were "
            f"expected ({labels})",
        )
    values = np.full((count, width), np.nan)
    for length, layout in by_length.items():
        picked = [k for k, row in enumerate(rows) if len(row) == length]
        columns = zip(*(rows[k] for k in picked))
        for tokens, (label, kind, place) in zip(columns, layout):
            values[picked, place] = _column(src, tokens, [lines[k] for k in picked], label, kind)
    return _Table(what, lines, values)


_BULK = {
    kind: re.compile(f"{pattern.pattern}(?:\n{pattern.pattern})*")
    for kind, pattern in (("i", _INTEGER), ("r", _REAL))
}


def _column(
    src: _Lines, tokens: Sequence[str], lines: list[int], label: str, kind: str
) -> NDArray[np.float64]:
    """A column of numbers, converted at once when all are well-formed (the usual case); else
    token by token, to name the first bad one."""
    if _BULK[kind].fullmatch("\n".join(tokens)):
        values = np.array(list(map(float, tokens)), dtype=np.float64)
        ok = (values >= _INT32[0]) & (values <= _INT32[1]) if kind == "i" else np.isfinite(values)
        if ok.all():
            return values
    return np.array([src.number(line, token, label, kind) for line, token in zip(lines, tokens)])


def _numbering(src: _Lines, table: _Table, first: int | None, since: str) -> int:
    """Check that ``table``'s rows are numbered consecutively from ``first`` (from the first
    row's number, 0 or 1, when None; ``since`` says where a given ``first`` comes from); return
    the first number."""
    numbers = table.numbers()
    if not len(numbers):
        return 1 if first is None else first  # Triangle's default
    if first is None:
        first = int(numbers[0])
        if first not in (0, 1):
            raise src.error(
                table.lines[0], f"the first {table.what} is numbered {first}, not 0 or 1"
            )
    elif numbers[0] != first:
        raise src.error(
            table.lines[0],
            f"the first {table.what} is numbered {numbers[0]}, but {since} {first}",
        )
    bad = np.flatnonzero(numbers != first + np.arange(len(numbers)))
    if len(bad):
        k = int(bad[0])
        raise src.error(
            table.lines[k],
            f"{table.what} {numbers[k]} should be numbered {first + k} (numbering is consecutive)",
        )
    return first


def _references(
    src: _Lines,
    table: _Table,
    columns: slice,
    first: int,
    count: int | None,
    label: str,
    things: str,
    none: NDArray[np.bool_] | bool = False,
) -> NDArray[np.int32]:
    """The indices in ``columns`` of ``table``, 0-based: each one of ``count`` ``things``
    numbered from ``first`` (any number from ``first`` when ``count`` is None), or -1 where
    ``none`` allows it (kept as -1)."""
    given = table.values[:, columns].astype(np.int64)
    valid = (given >= first) & (given < first + (count if count is not None else 2**31))
    valid |= (given == -1) & none
    if not valid.all():
        row, col = (int(v) for v in np.argwhere(~valid)[0])
        number, value = table.numbers()[row], given[row, col]
        if count is None:
            detail = f"but {things} are numbered from {first}"
        else:
            detail = f"but there are {count} {things}, numbered from {first}"
        raise src.error(table.lines[row], f"{table.what} {number} has {label} {value}, {detail}")
    return np.where(given == -1, -1, given - first).astype(np.int32)


def _markers(table: _Table, column: int, present: int) -> NDArray[np.int32] | None:
    return _frozen(table.values[:, column].astype(np.int32)) if present else None


def _sibling_node(src: _Lines) -> NodeFile | None:
    """The ``.node`` file of the same name as ``src``'s file, read, if there is one."""
    if src.path is None:
        return None
    path = os.path.splitext(src.path)[0] + ".node"
    return read_node(path) if path != src.path and os.path.isfile(path) else None


# -- readers ------------------------------------------------------------------------------------


def _vertices(src: _Lines) -> NodeFile:
    """The vertex section of a ``.node`` or ``.poly`` file (n may be 0)."""
    n, dimension, attributes, markers = _header(
        src,
        "vertex",
        [
            ("number of vertices", None),
            ("dimension", 2),
            ("number of attributes", 0),
            ("number of boundary markers", 0),
        ],
    )
    _require(src, dimension, (2,), "dimension")
    _require(src, markers, (0, 1), "number of boundary markers")
    labels = [("vertex number", "i"), ("x coordinate", "r"), ("y coordinate", "r")]
    labels += [(f"attribute {k + 1}", "r") for k in range(attributes)]
    labels += [("boundary marker", "i")] * markers
    table = _table(src, n, "vertex", _plain(labels), len(labels))
    first = _numbering(src, table, None, "")
    return NodeFile(
        points=_frozen(np.ascontiguousarray(table.values[:, 1:3])),
        point_attributes=_frozen(np.ascontiguousarray(table.values[:, 3 : 3 + attributes])),
        vertex_markers=_markers(table, 3 + attributes, markers),
        first_index=first,
    )


def read_node(source: Source) -> NodeFile:
    """Read a Triangle ``.node`` file.

    Parameters
    ----------
    source : str, os.PathLike or open text file

    Returns
    -------
    NodeFile

    Raises
    ------
    ValueError
        If the file is not a valid ``.node`` file; the message names the file and the line.

    Examples
    --------
    >>> import io
    >>> from pydelaunay import read_node
    >>> node = read_node(io.StringIO('''# a triangle, one attribute, markers
    ... 3 2 1 1
    ... 1  0.0 0.0  7.5  1
    ... 2  1.0 0.0  2.5  1
    ... 3  0.0 1.0  0.5  0   # an inner vertex
    ... '''))
    >>> node.points.tolist(), node.vertex_markers.tolist(), node.first_index
    ([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]], [1, 1, 0], 1)
    >>> read_node(io.StringIO("2 2 0 0\\n1 0 0\\n2 1 nan\\n"))
    Traceback (most recent call last):
        ...
    ValueError: <StringIO>, line 3: the y coordinate 'nan' is not finite
    """
    src = _open(source)
    node = _vertices(src)
    src.finish("the vertices")
    return node


def read_poly(source: Source) -> PolyFile:
    """Read a Triangle ``.poly`` file.

    A ``.poly`` file that lists no vertices takes them from the ``.node`` file of the same name
    (``box.poly``: ``box.node``), as Triangle does; the numbering then comes from that file.
    A region line with one value after its coordinates uses it as both attribute and maximum
    area, as Triangle does; a maximum area of zero or less is none (NaN).

    Parameters
    ----------
    source : str, os.PathLike or open text file

    Returns
    -------
    PolyFile

    Raises
    ------
    ValueError
        If the file is not a valid ``.poly`` file (or its vertices are in a ``.node`` file that
        is missing); the message names the file and the line.

    Examples
    --------
    >>> import io
    >>> from pydelaunay import read_poly
    >>> poly = read_poly(io.StringIO('''4 2 0 0    # a square with a hole
    ... 0 0 0
    ... 1 4 0
    ... 2 4 4
    ... 3 0 4
    ... 4 1    # four segments, with markers
    ... 0 0 1 5
    ... 1 1 2 5
    ... 2 2 3 5
    ... 3 3 0 5
    ... 0      # no holes
    ... 1
    ... 0 2 2 10 0.5   # a region: attribute 10, max area 0.5
    ... '''))
    >>> poly.segments.tolist(), poly.segment_markers.tolist()
    ([[0, 1], [1, 2], [2, 3], [3, 0]], [5, 5, 5, 5])
    >>> poly.regions.tolist(), poly.first_index
    ([[2.0, 2.0, 10.0, 0.5]], 0)
    """
    src = _open(source)
    vertices = _vertices(src)
    if not len(vertices.points):
        vertices = _node_of_poly(src)
    first, n = vertices.first_index, len(vertices.points)
    count, markers = _header(
        src, "segment", [("number of segments", None), ("number of boundary markers", 0)]
    )
    _require(src, markers, (0, 1), "number of boundary markers")
    labels = [("segment number", "i"), ("endpoint", "i"), ("endpoint", "i")]
    labels += [("boundary marker", "i")] * markers
    table = _table(src, count, "segment", _plain(labels), len(labels))
    _numbering(src, table, first, "the vertices are numbered from")
    segments = _references(src, table, slice(1, 3), first, n, "endpoint", "vertices")
    (count,) = _header(src, "hole", [("number of holes", None)])
    holes = _table(src, count, "hole", _plain([("hole number", "i"), *_XY]), 3)
    _numbering(src, holes, first, "the vertices are numbered from")
    return PolyFile(
        points=vertices.points,
        point_attributes=vertices.point_attributes,
        vertex_markers=vertices.vertex_markers,
        segments=_frozen(segments),
        segment_markers=_markers(table, 3, markers),
        holes=_frozen(np.ascontiguousarray(holes.values[:, 1:3])),
        regions=_frozen(_regions(src, first)),
        first_index=first,
    )


_XY = [("x coordinate", "r"), ("y coordinate", "r")]


def _node_of_poly(src: _Lines) -> NodeFile:
    """The vertices of a ``.poly`` file that lists none: its ``.node`` file's."""
    line = src.last_line
    node = _sibling_node(src)
    if node is None:
        where = (
            f"{os.path.splitext(src.path)[0]}.node, which does not exist"
            if src.path is not None
            else "the .node file of the same name, which an open file without a path has not"
        )
        raise src.error(line, f"the file lists no vertices, so they must come from {where}")
    return node


def _regions(src: _Lines, first: int) -> NDArray[np.float64]:
    """The optional region section, as rows (x, y, attribute, max_area)."""
    if src.at_end():
        return np.empty((0, 4), dtype=np.float64)
    (count,) = _header(src, "region", [("number of regions", None)])
    labels = [("region number", "i"), *_XY, ("attribute", "r"), ("maximum area", "r")]
    table = _table(src, count, "region", _plain(labels, optional=1), 5)
    _numbering(src, table, first, "the vertices are numbered from")
    src.finish("the regions")
    regions = np.ascontiguousarray(table.values[:, 1:5])
    one_value = np.isnan(regions[:, 3])  # Triangle: the attribute serves as the area too
    regions[one_value, 3] = regions[one_value, 2]
    regions[regions[:, 3] <= 0, 3] = math.nan
    return regions


def _first_of_file(src: _Lines, first_index: int | None) -> tuple[int | None, int | None, str]:
    """The numbering of an ``.ele`` or ``.edge`` file: ``first_index`` if given, else that of
    the ``.node`` file of the same name if there is one, else None (the file's own first
    number); the vertex count of that ``.node`` file; and what the numbering comes from."""
    if first_index is not None:
        first_index = as_count(first_index, "first_index", maximum=1)
    node = _sibling_node(src)
    count = len(node.points) if node is not None else None
    if first_index is not None:
        return first_index, count, "first_index asks for numbering from"
    if node is not None:
        return node.first_index, count, "the .node file of the same name numbers from"
    return None, None, ""


def read_ele(source: Source, first_index: int | None = None) -> EleFile:
    """Read a Triangle ``.ele`` file.

    Parameters
    ----------
    source : str, os.PathLike or open text file
    first_index : {None, 0, 1}
        How the file numbers its triangles and vertices. None: as the ``.node`` file of the same
        name (``box.1.ele``: ``box.1.node``) if there is one, else from the number of the file's
        first triangle (the smallest, as numbering is consecutive). Where that ``.node`` file
        exists, the vertex indices are also checked against its number of vertices.

    Returns
    -------
    EleFile

    Raises
    ------
    ValueError
        If the file is not a valid ``.ele`` file; the message names the file and the line.

    Examples
    --------
    >>> import io
    >>> from pydelaunay import read_ele
    >>> ele = read_ele(io.StringIO("2 3 0\\n1 1 2 3\\n2 3 2 4\\n"))
    >>> ele.triangles.tolist(), ele.first_index
    ([[0, 1, 2], [2, 1, 3]], 1)
    >>> read_ele(io.StringIO("2 3 0\\n1 1 2 3\\n2 3 0 4\\n"))
    Traceback (most recent call last):
        ...
    ValueError: <StringIO>, line 3: triangle 2 has node 0, but vertices are numbered from 1
    """
    src = _open(source)
    m, corners, attributes = _header(
        src,
        "triangle",
        [("number of triangles", None), ("nodes per triangle", 3), ("number of attributes", 0)],
    )
    _require(src, corners, (3, 6), "nodes per triangle")
    first, n, since = _first_of_file(src, first_index)
    labels = [("triangle number", "i")] + [("node", "i")] * corners
    labels += [(f"attribute {k + 1}", "r") for k in range(attributes)]
    table = _table(src, m, "triangle", _plain(labels), len(labels))
    src.finish("the triangles")
    first = _numbering(src, table, first, since)
    triangles = _references(src, table, slice(1, 1 + corners), first, n, "node", "vertices")
    return EleFile(
        triangles=_frozen(triangles),
        triangle_attributes=_frozen(np.ascontiguousarray(table.values[:, 1 + corners :])),
        first_index=first,
    )


def read_edge(source: Source, first_index: int | None = None) -> EdgeFile:
    """Read a Triangle ``.edge`` file, or a Voronoi ``.v.edge`` file (whose rays have -1 as
    second endpoint and a direction).

    Parameters
    ----------
    source : str, os.PathLike or open text file
    first_index : {None, 0, 1}
        As for :func:`read_ele` (``box.1.edge``: ``box.1.node``; ``box.1.v.edge``:
        ``box.1.v.node``).

    Returns
    -------
    EdgeFile

    Raises
    ------
    ValueError
        If the file is not a valid ``.edge`` file; the message names the file and the line.

    Examples
    --------
    >>> import io
    >>> from pydelaunay import read_edge
    >>> edge = read_edge(io.StringIO("2 0\\n1 1 2\\n2 2 -1 0.5 -1.0\\n"))
    >>> edge.edges.tolist(), edge.rays.tolist()
    ([[0, 1], [1, -1]], [[nan, nan], [0.5, -1.0]])
    """
    src = _open(source)
    count, markers = _header(
        src, "edge", [("number of edges", None), ("number of boundary markers", 0)]
    )
    _require(src, markers, (0, 1), "number of boundary markers")
    first, n, since = _first_of_file(src, first_index)
    ends = [("edge number", "i", 0), ("endpoint", "i", 1), ("endpoint", "i", 2)]
    marker = [("boundary marker", "i", 5)] * markers
    ray = [("direction x", "r", 3), ("direction y", "r", 4)]
    table = _table(src, count, "edge", [ends + marker, ends + ray + marker], 6)
    src.finish("the edges")
    first = _numbering(src, table, first, since)
    is_ray = ~np.isnan(table.values[:, 3])
    not_open = np.flatnonzero(is_ray & (table.values[:, 2] != -1))
    if len(not_open):
        k = int(not_open[0])
        raise src.error(
            table.lines[k],
            f"edge {first + k} has a direction, so its second endpoint must be -1, "
            f"got {int(table.values[k, 2])}",
        )
    none = np.column_stack([np.zeros_like(is_ray), is_ray])
    edges = _references(src, table, slice(1, 3), first, n, "endpoint", "vertices", none)
    return EdgeFile(
        edges=_frozen(edges),
        rays=_frozen(np.ascontiguousarray(table.values[:, 3:5])),
        edge_markers=_markers(table, 5, markers),
        first_index=first,
    )


def read_neigh(source: Source, first_index: int | None = None) -> NeighFile:
    """Read a Triangle ``.neigh`` file.

    Parameters
    ----------
    source : str, os.PathLike or open text file
    first_index : {None, 0, 1}
        As for :func:`read_ele`. A neighbor of -1 is none, whatever the numbering.

    Returns
    -------
    NeighFile

    Raises
    ------
    ValueError
        If the file is not a valid ``.neigh`` file; the message names the file and the line.

    Examples
    --------
    >>> import io
    >>> from pydelaunay import read_neigh
    >>> read_neigh(io.StringIO("2 3\\n1 2 -1 -1\\n2 -1 1 -1\\n")).neighbors.tolist()
    [[1, -1, -1], [-1, 0, -1]]
    """
    src = _open(source)
    m, per = _header(
        src, "neighbor", [("number of triangles", None), ("neighbors per triangle", 3)]
    )
    _require(src, per, (3,), "neighbors per triangle")
    first, _, since = _first_of_file(src, first_index)
    labels = [("triangle number", "i")] + [("neighbor", "i")] * 3
    table = _table(src, m, "triangle", _plain(labels), 4)
    src.finish("the triangles")
    first = _numbering(src, table, first, since)
    neighbors = _references(src, table, slice(1, 4), first, m, "neighbor", "triangles", True)
    return NeighFile(neighbors=_frozen(neighbors), first_index=first)


def read_area(source: Source, first_index: int | None = None) -> NDArray[np.float64]:
    """Read a Triangle ``.area`` file: the maximum area of each triangle of the ``.ele`` file of
    the same name, as Triangle's ``-r -a`` takes them.

    Parameters
    ----------
    source : str, os.PathLike or open text file
    first_index : {None, 0, 1}
        As for :func:`read_ele` (``box.1.area``: ``box.1.node``).

    Returns
    -------
    ndarray of float64, shape (m,)
        Read-only; NaN where the file gives a bound of zero or less (Triangle: no bound for
        that triangle). ``mesh.refine(triangle_max_area=read_area(...))`` refines as
        ``triangle -ra`` does, for the mesh whose ``simplices`` are the ``.ele`` file's rows.

    Raises
    ------
    ValueError
        If the file is not a valid ``.area`` file; the message names the file and the line.

    Examples
    --------
    >>> import io
    >>> from pydelaunay import read_area
    >>> read_area(io.StringIO("3\\n1 0.5\\n2 -1\\n3 2e-3\\n")).tolist()
    [0.5, nan, 0.002]
    >>> read_area(io.StringIO("2\\n1 0.5\\n2 big\\n"))
    Traceback (most recent call last):
        ...
    ValueError: <StringIO>, line 3: the maximum area 'big' is not a number
    """
    src = _open(source)
    (m,) = _header(src, "area", [("number of triangles", None)])
    first, _, since = _first_of_file(src, first_index)
    labels = [("triangle number", "i"), ("maximum area", "r")]
    table = _table(src, m, "triangle", _plain(labels), 2)
    src.finish("the triangles")
    _numbering(src, table, first, since)
    bounds = np.ascontiguousarray(table.values[:, 1])
    return _frozen(np.where(bounds > 0, bounds, np.nan))


# -- writers ------------------------------------------------------------------------------------


def _as_table(
    x: Any,
    name: str,
    widths: Sequence[int] | None,
    rows: int | None = None,
    *,
    integer: bool = False,
    column: bool = False,
) -> NDArray[Any]:
    """``x`` as a 2-D array with a width in ``widths`` (None: any) and ``rows`` rows if given
    (a 1-D ``x`` is one column if ``column``): int32 for ``integer``, else float64 (NaN
    allowed: the callers check where it means something)."""
    try:
        raw = np.asarray(x)
    except (TypeError, ValueError) as exc:  # ragged
        raise ValueError(f"{name} must be a 2-D array: {exc}") from None
    if raw.ndim == 1 and column:
        raw = raw.reshape(-1, 1)
    elif raw.shape == (0,) and widths:
        raw = raw.reshape(0, widths[0])
    shape = f"(k, {' or '.join(map(str, widths))})" if widths else "(k, a)"
    if raw.ndim != 2 or (widths and raw.shape[1] not in widths):
        raise ValueError(f"{name} must have shape {shape}, got shape {raw.shape}")
    if rows is not None and len(raw) != rows:
        raise ValueError(
            f"{name} must have {rows} rows (one per row it belongs to), got {len(raw)}"
        )
    if integer:
        raw = as_indices(raw, name, "integers")
        outside = (raw < _INT32[0]) | (raw > _INT32[1])
        if outside.any():
            row = int(np.flatnonzero(outside.any(axis=1))[0])
            raise ValueError(f"{name} has a value beyond a 32-bit integer at row {row}")
        return np.ascontiguousarray(raw, dtype=np.int32)
    if raw.dtype.kind not in "biuf":
        raise ValueError(f"{name} must hold real numbers, got {raw.dtype} values")
    return np.ascontiguousarray(raw, dtype=np.float64)


def _reals(x: Any, name: str, rows: int) -> NDArray[np.float64]:
    """Attributes: (rows, a) finite float64 (None: a = 0; a 1-D array: one attribute)."""
    if x is None:
        return np.empty((rows, 0), dtype=np.float64)
    values = _as_table(x, name, None, rows, column=True)
    _check_finite(values, name)
    return values


def _check_finite(values: NDArray[np.float64], name: str) -> None:
    finite = np.isfinite(values)
    if not finite.all():
        row = int(np.flatnonzero(~finite.all(axis=1))[0])
        raise ValueError(
            f"{name} has a non-finite value ({values[row][~finite[row]][0]}) at row {row}"
        )


def _marker_column(x: Any, name: str, rows: int) -> NDArray[np.int32] | None:
    """Markers: (rows,) int32 (an (rows, 1) array too), or None."""
    return None if x is None else _as_table(x, name, (1,), rows, integer=True, column=True)[:, 0]


def _check_range(values: NDArray[np.int32], name: str, low: int, high: int | None = None) -> None:
    bad = (values < low) if high is None else (values < low) | (values >= high)
    if bad.any():
        row = int(np.flatnonzero(bad.any(axis=1))[0])
        value = values[row][bad[row]][0]
        bound = f">= {low}" if high is None else f"in [{low}, {high})"
        raise ValueError(f"{name} has an index out of range ({value}, not {bound}) at row {row}")


def _text(first: int, *columns: NDArray[Any] | None) -> list[str]:
    """One line per row: its number (counted from ``first``), then the row's values in each of
    ``columns`` (None: none), integers as such, floats by ``repr`` (which reads back exactly)."""
    present = [c if c.ndim == 2 else c[:, None] for c in columns if c is not None]
    rows = len(present[0])
    fields: list[Iterable[str]] = [map(str, range(first, first + rows))]
    for block in present:
        show = repr if block.dtype.kind == "f" else str
        fields += [map(show, block[:, j].tolist()) for j in range(block.shape[1])]
    return [" ".join(row) for row in zip(*fields)]


def _numbered(values: NDArray[np.int32], first: int) -> NDArray[np.int32]:
    """0-based indices as the file numbers them; -1 (none) stays -1."""
    return np.where(values < 0, values, values + first).astype(np.int32)


def _save(target: Source, lines: Sequence[str]) -> None:
    text = "\n".join(lines) + "\n"
    write = getattr(target, "write", None)
    if write is not None:
        write(text)
        return
    with open(os.fspath(target), "w", encoding="ascii", newline="\n") as file:  # type: ignore[arg-type]
        file.write(text)


def _first(first_index: Any) -> int:
    return as_count(first_index, "first_index", maximum=1)


def _node_lines(
    points: Any, point_attributes: Any, vertex_markers: Any, first: int
) -> tuple[NDArray[np.float64], list[str]]:
    """The vertex section of a ``.node`` or ``.poly`` file (and the points, checked)."""
    pts = as_points(points, "points")
    attributes = _reals(point_attributes, "point_attributes", len(pts))
    markers = _marker_column(vertex_markers, "vertex_markers", len(pts))
    head = f"{len(pts)} 2 {attributes.shape[1]} {int(markers is not None)}"
    return pts, [head, *_text(first, pts, attributes, markers)]


def write_node(
    path: Source,
    points: Any,
    point_attributes: Any = None,
    vertex_markers: Any = None,
    first_index: int = 1,
) -> None:
    """Write a Triangle ``.node`` file.

    Parameters
    ----------
    path : str, os.PathLike or open text file
    points : array_like, (n, 2)
    point_attributes : array_like, (n, a), optional
    vertex_markers : array_like of int, (n,), optional
        Written as the boundary marker column when given.
    first_index : {1, 0}
        Number the vertices from 1 (Triangle's default) or 0.

    Examples
    --------
    >>> import io
    >>> from pydelaunay import read_node, write_node
    >>> out = io.StringIO()
    >>> write_node(out, [[0, 0], [1, 0.1]], vertex_markers=[1, 0])
    >>> print(out.getvalue(), end="")
    2 2 0 1
    1 0.0 0.0 1
    2 1.0 0.1 0
    >>> read_node(io.StringIO(out.getvalue())).points.tolist()
    [[0.0, 0.0], [1.0, 0.1]]
    """
    _, lines = _node_lines(points, point_attributes, vertex_markers, _first(first_index))
    _save(path, lines)


def write_poly(
    path: Source,
    points: Any,
    segments: Any,
    holes: Any = None,
    regions: Any = None,
    point_attributes: Any = None,
    vertex_markers: Any = None,
    segment_markers: Any = None,
    first_index: int = 1,
) -> None:
    """Write a Triangle ``.poly`` file.

    Parameters
    ----------
    path : str, os.PathLike or open text file
    points : array_like, (n, 2), or None
        None writes no vertices: Triangle (and :func:`read_poly`) then reads them from the
        ``.node`` file of the same name (write it with :func:`write_node`), as in the ``.poly``
        files Triangle writes. The segments are then checked only to be indices.
    segments : array_like of int, (s, 2)
        0-based vertex indices.
    holes : array_like, (h, 2), optional
    regions : array_like, (r, 4), optional
        Rows (x, y, attribute, max_area); a NaN max_area is none (written as -1).
    point_attributes, vertex_markers : optional
        As for :func:`write_node`.
    segment_markers : array_like of int, (s,), optional
    first_index : {1, 0}

    Examples
    --------
    >>> import io
    >>> from pydelaunay import read_poly, write_poly
    >>> out = io.StringIO()
    >>> write_poly(out, [[0, 0], [1, 0], [0, 1]], [[0, 1], [1, 2], [2, 0]],
    ...            regions=[[0.2, 0.2, 3, float("nan")]], first_index=0)
    >>> print(out.getvalue(), end="")
    3 2 0 0
    0 0.0 0.0
    1 1.0 0.0
    2 0.0 1.0
    3 0
    0 0 1
    1 1 2
    2 2 0
    0
    1
    0 0.2 0.2 3.0 -1.0
    >>> read_poly(io.StringIO(out.getvalue())).segments.tolist()
    [[0, 1], [1, 2], [2, 0]]
    """
    first = _first(first_index)
    if points is None:
        if point_attributes is not None or vertex_markers is not None:
            raise ValueError("point_attributes and vertex_markers need points")
        segs = _as_table(segments, "segments", (2,), integer=True)
        _check_range(segs, "segments", 0)
        lines = ["0 2 0 0"]
    else:
        pts, lines = _node_lines(points, point_attributes, vertex_markers, first)
        segs = as_segments(segments, pts)
    markers = _marker_column(segment_markers, "segment_markers", len(segs))
    lines.append(f"{len(segs)} {int(markers is not None)}")
    lines += _text(first, _numbered(segs, first), markers)
    hole_points = as_points([] if holes is None else holes, "holes")
    lines.append(str(len(hole_points)))
    lines += _text(first, hole_points)
    if regions is not None:
        rows = _region_rows(regions)
        lines.append(str(len(rows)))
        lines += _text(first, rows[:, :3], np.where(np.isnan(rows[:, 3]), -1, rows[:, 3]))
    _save(path, lines)


def _region_rows(regions: Any) -> NDArray[np.float64]:
    rows = _as_table(regions, "regions", (4,))
    _check_finite(rows[:, :3], "regions")
    area = rows[:, 3]
    bad = ~(np.isnan(area) | ((area > 0) & np.isfinite(area)))
    if bad.any():
        row = int(np.flatnonzero(bad)[0])
        raise ValueError(
            f"regions has a max_area of {area[row]} at row {row}: it must be positive and "
            "finite, or NaN for none"
        )
    return rows


def write_ele(
    path: Source, triangles: Any, triangle_attributes: Any = None, first_index: int = 1
) -> None:
    """Write a Triangle ``.ele`` file.

    Parameters
    ----------
    path : str, os.PathLike or open text file
    triangles : array_like of int, (m, 3) or (m, 6)
        0-based vertex indices.
    triangle_attributes : array_like, (m, a), optional
    first_index : {1, 0}

    Examples
    --------
    >>> import io
    >>> from pydelaunay import write_ele
    >>> out = io.StringIO()
    >>> write_ele(out, [[0, 1, 2], [2, 1, 3]], triangle_attributes=[[1.5], [2]])
    >>> print(out.getvalue(), end="")
    2 3 1
    1 1 2 3 1.5
    2 3 2 4 2.0
    """
    first = _first(first_index)
    tris = _as_table(triangles, "triangles", (3, 6), integer=True)
    _check_range(tris, "triangles", 0)
    attributes = _reals(triangle_attributes, "triangle_attributes", len(tris))
    lines = [f"{len(tris)} {tris.shape[1]} {attributes.shape[1]}"]
    _save(path, lines + _text(first, tris + first, attributes))


def write_edge(
    path: Source,
    edges: Any,
    edge_markers: Any = None,
    first_index: int = 1,
    rays: Any = None,
) -> None:
    """Write a Triangle ``.edge`` file, or a Voronoi ``.v.edge`` file with ``rays``.

    Parameters
    ----------
    path : str, os.PathLike or open text file
    edges : array_like of int, (e, 2)
        0-based vertex indices; the second is -1 for a ray.
    edge_markers : array_like of int, (e,), optional
    first_index : {1, 0}
    rays : array_like, (e, 2), optional
        The direction of each ray, NaN for a finite edge (as :class:`EdgeFile` has it); needed
        when ``edges`` has rays.

    Examples
    --------
    >>> import io
    >>> from pydelaunay import write_edge
    >>> out = io.StringIO()
    >>> nan = float("nan")
    >>> write_edge(out, [[0, 1], [1, -1]], rays=[[nan, nan], [0.5, -1]])
    >>> print(out.getvalue(), end="")
    2 0
    1 1 2
    2 2 -1 0.5 -1.0
    """
    first = _first(first_index)
    ends = _as_table(edges, "edges", (2,), integer=True)
    directions = _directions(rays, ends)
    is_ray = ~np.isnan(directions[:, 0])
    _check_range(np.where(is_ray[:, None] & [False, True], 0, ends), "edges", 0)
    markers = _marker_column(edge_markers, "edge_markers", len(ends))
    rows = _text(first, _numbered(ends, first))
    for k in np.flatnonzero(is_ray).tolist():  # a ray's line: its direction after its ends
        dx, dy = directions[k].tolist()
        rows[k] += f" {dx!r} {dy!r}"
    if markers is not None:
        rows = [f"{row} {mark}" for row, mark in zip(rows, markers.tolist())]
    _save(path, [f"{len(ends)} {int(markers is not None)}", *rows])


def _directions(rays: Any, ends: NDArray[np.int32]) -> NDArray[np.float64]:
    """The rays' directions, (e, 2) float64, NaN rows exactly where ``ends`` has -1."""
    if rays is None:
        directions = np.full((len(ends), 2), np.nan)
    else:
        directions = _as_table(rays, "rays", (2,), len(ends))
    is_ray = ends[:, 1] == -1
    ray_ok = np.isfinite(directions).all(axis=1) & is_ray
    edge_ok = np.isnan(directions).all(axis=1) & ~is_ray
    odd = np.flatnonzero(~(ray_ok | edge_ok))
    if len(odd):
        row = int(odd[0])
        raise ValueError(
            f"edges and rays disagree at row {row}: a ray has -1 as its second end and a finite "
            f"direction, a finite edge NaN (got edge {ends[row].tolist()}, "
            f"ray {directions[row].tolist()})"
        )
    return directions


def write_neigh(path: Source, neighbors: Any, first_index: int = 1) -> None:
    """Write a Triangle ``.neigh`` file.

    Parameters
    ----------
    path : str, os.PathLike or open text file
    neighbors : array_like of int, (m, 3)
        0-based triangle indices, -1 for none (written as -1).
    first_index : {1, 0}

    Examples
    --------
    >>> import io
    >>> from pydelaunay import write_neigh
    >>> out = io.StringIO()
    >>> write_neigh(out, [[1, -1, -1], [-1, 0, -1]])
    >>> print(out.getvalue(), end="")
    2 3
    1 2 -1 -1
    2 -1 1 -1
    """
    first = _first(first_index)
    table = _as_table(neighbors, "neighbors", (3,), integer=True)
    _check_range(table, "neighbors", -1, len(table))
    lines = [f"{len(table)} 3"]
    _save(path, lines + _text(first, _numbered(table, first)))


def write_area(path: Source, max_areas: Any, first_index: int = 1) -> None:
    """Write a Triangle ``.area`` file: a maximum area per triangle, for ``triangle -ra``.

    Parameters
    ----------
    path : str, os.PathLike or open text file
    max_areas : array_like, (m,)
        Positive and finite, or NaN for no bound (written as -1, Triangle's "none"); in the
        rows of the ``.ele`` file it goes with.
    first_index : {1, 0}

    Examples
    --------
    >>> import io
    >>> from pydelaunay import write_area
    >>> out = io.StringIO()
    >>> write_area(out, [0.5, float("nan"), 2e-3])
    >>> print(out.getvalue(), end="")
    3
    1 0.5
    2 -1
    3 0.002
    """
    first = _first(first_index)
    raw = np.asarray(max_areas)
    if raw.ndim != 1:
        raise ValueError(f"max_areas must have shape (m,), got shape {raw.shape}")
    bounds = _as_table(raw, "max_areas", (1,), column=True)[:, 0]
    bad = ~(np.isnan(bounds) | ((bounds > 0) & np.isfinite(bounds)))
    if bad.any():
        row = int(np.flatnonzero(bad)[0])
        raise ValueError(
            f"max_areas has {bounds[row]} at row {row}: a bound must be positive and finite, "
            "or NaN for none"
        )
    shown = ["-1" if math.isnan(v) else repr(v) for v in bounds.tolist()]
    numbers = range(first, first + len(bounds))
    _save(path, [str(len(bounds)), *(f"{k} {v}" for k, v in zip(numbers, shown))])
