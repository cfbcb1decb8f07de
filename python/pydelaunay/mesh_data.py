"""What a meshing pipeline needs beside the triangles: markers, attributes, regions, the
provenance of every added point, the boundary facets, quality and second-order meshes.

Everything here is computed from a :class:`~pydelaunay.ConstrainedDelaunay`'s arrays and the
input it was built from (:class:`MeshInput`): the edges, their markers, the point markers and
kinds and the boundary facets by one pass of the core over the triangles and the constraint
pieces (``cpp/src/mesh_data.cpp``, once per mesh), the rest with numpy. The conventions are
Triangle's:

- A point's marker is its own if nonzero; a point on input segments otherwise takes the
  marker of the lowest-numbered one among them whose marker is nonzero (Triangle's: the
  first segment inserted), at a crossing too; a point on the domain's boundary whose marker
  is still 0 gets 1. Points added inside get 0.
- An edge's marker is its input segment's (the lowest-numbered one where segments overlap,
  as ``constraint_source``); an edge on the domain's boundary whose marker is still 0 gets 1;
  other edges 0.
- Attributes of added points are the piecewise-linear interpolation of the input points'
  over the constrained triangulation of the input (along a segment, between the input points
  and crossings on it).
- "None" is :data:`NO_INDEX` (``-2**31``), which no array shorter than ``2**31`` accepts as
  an index: ``segment_markers[mesh.point_segment]`` raises an IndexError where a point lies on
  no segment, instead of silently reading the last marker as ``-1`` would.
"""

from __future__ import annotations

import enum
import warnings
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from . import _core
from ._arrays import IndexArray, _frozen
from ._validation import as_attributes, as_markers, as_regions

#: A :class:`~pydelaunay.ConstrainedDelaunay` (constrained.py imports this module, so this one
#: names it without importing it).
Mesh = Any

__all__ = ["NO_INDEX", "BoundaryEdges", "MeshInput", "PointKind", "QuadraticMesh"]

#: "No segment", "no triangle": an int32 no array shorter than 2**31 accepts as an index.
NO_INDEX = int(np.iinfo(np.int32).min)


class PointKind(enum.IntEnum):
    """Where a point of a mesh came from (``ConstrainedDelaunay.point_kind``)."""

    INPUT = 0  #: one of the input points
    CROSSING = 1  #: where two input segments cross
    SEGMENT = 2  #: a split point on one input segment (conforming or refinement)
    INTERIOR = 3  #: added inside the domain by refinement, on no constraint
    HULL = 4  #: a split point on a hull edge that refinement constrained (no input segment)


@dataclass(frozen=True)
class MeshInput:
    """The input's markers, attributes and regions, checked; carried by every mesh made from
    it (refined ones too), in the input's rows."""

    points: NDArray[np.float64]
    segments: IndexArray
    vertex_markers: IndexArray
    segment_markers: IndexArray
    point_attributes: NDArray[np.float64]
    regions: NDArray[np.float64]

    @classmethod
    def checked(
        cls,
        points: NDArray[np.float64],
        segments: IndexArray,
        vertex_markers: Any = None,
        segment_markers: Any = None,
        point_attributes: Any = None,
        regions: Any = None,
    ) -> MeshInput:
        # Views: the points and segments may be the caller's own arrays, left writeable.
        return cls(
            _frozen(points.view()),
            _frozen(segments.view()),
            _frozen(as_markers(vertex_markers, "vertex_markers", len(points))),
            _frozen(as_markers(segment_markers, "segment_markers", len(segments))),
            _frozen(as_attributes(point_attributes, "point_attributes", len(points))),
            _frozen(as_regions(regions)),
        )

    def state(self) -> dict[str, Any]:
        return {
            "vertex_markers": self.vertex_markers,
            "segment_markers": self.segment_markers,
            "point_attributes": self.point_attributes,
            "regions": self.regions,
        }


@dataclass(frozen=True)
class BoundaryEdges:
    """The facets a solver needs: the domain's boundary edges and the constrained edges
    inside it, each once.

    ``triangles[f]`` holds the one or two triangles the edge borders (the lower row first;
    :data:`NO_INDEX` in the second column on the boundary) and ``sides[f]`` the local side in
    each (the edge is opposite ``simplices[t, side]``). ``edges[f]`` runs with the first
    triangle on its left: around the domain's boundary counter-clockwise, outward normal on
    the right. ``source`` is the input segment (:data:`NO_INDEX` for hull edges), ``markers``
    the edge marker, ``on_boundary`` whether the edge bounds the domain.
    """

    edges: IndexArray
    markers: IndexArray
    source: IndexArray
    triangles: IndexArray
    sides: IndexArray
    on_boundary: NDArray[np.bool_]

    def __len__(self) -> int:
        return len(self.edges)


@dataclass(frozen=True)
class QuadraticMesh:
    """A 6-node (second-order) version of a mesh, as Triangle's ``-o2``: the corners, then a
    node at the midpoint of each edge, ordered as Gmsh, VTK and meshio's ``triangle6``
    (nodes 3, 4, 5 on edges 0-1, 1-2, 2-0). Midside nodes carry their edge's marker and the
    mean of its ends' attributes."""

    points: NDArray[np.float64]
    triangles: IndexArray
    point_markers: IndexArray
    point_attributes: NDArray[np.float64]


# -- edges ---------------------------------------------------------------------------------------


@dataclass(frozen=True)
class EdgeTable:
    """Every edge once (lower index first), in the order of the triangle side that owns it
    (the lower-row triangle's, or the only one's), with per triangle side its edge's row."""

    edges: IndexArray
    sides: IndexArray


def core_data(cdt: Mesh) -> _core.MeshData:
    """The core's one pass over the mesh's triangles and constraint pieces (a
    ``_core.MeshData``): edges, their sources and markers, point markers and kinds, the
    boundary facets; once per mesh, when first asked for."""
    whole = cdt._whole()

    def make() -> _core.MeshData:
        marks = whole._marks
        return _core.mesh_data(
            whole.simplices,
            whole.neighbors,
            whole.npoints,
            whole.constraint_edges,
            whole._raw_constraint_source(),
            marks.vertex_markers,
            marks.segment_markers,
        )

    data: _core.MeshData = cdt._cached("mesh_data", make)
    return data


def edge_table(cdt: Mesh) -> EdgeTable:
    data = core_data(cdt)
    pairs, rows = data.edge_sides, np.arange(len(data.edge_sides), dtype=np.int32)
    sides = np.empty(3 * cdt._whole().nsimplex, dtype=np.int32)
    sides[pairs[:, 0]] = rows
    two = pairs[:, 1] >= 0
    sides[pairs[two, 1]] = rows[two]
    return EdgeTable(data.edges, _frozen(sides.reshape(-1, 3)))


def edge_markers(cdt: Mesh) -> IndexArray:
    """The marker of each edge (Triangle's convention, see the module's docstring)."""
    markers: IndexArray = core_data(cdt).edge_markers
    return markers


def boundary_edges(cdt: Mesh) -> BoundaryEdges:
    data = core_data(cdt)
    facet = data.facet_edge
    source = data.edge_source[facet]
    source[source < 0] = NO_INDEX  # hull pieces: no input segment
    triangles = data.facet_triangles
    return BoundaryEdges(
        data.facet_ends,
        _frozen(data.edge_markers[facet]),
        _frozen(source),
        triangles,
        data.facet_sides,
        _frozen(triangles[:, 1] == NO_INDEX),
    )


# -- points --------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Provenance:
    kind: NDArray[np.int8]
    segment: IndexArray
    parameter: NDArray[np.float64]


def _incident_sources(cdt: Mesh) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
    """(vertex, source) for both ends of every constraint piece, hull pieces' source -1."""
    pieces = cdt.constraint_edges.astype(np.int64)
    source = cdt._raw_constraint_source().astype(np.int64)
    return pieces.reshape(-1), np.repeat(source, 2)


def provenance(cdt: Mesh) -> Provenance:
    marks = cdt._whole()._marks
    data = core_data(cdt)
    kind, segment = data.point_kind, data.point_segment
    parameter = np.full(cdt.npoints, np.nan)
    on = np.flatnonzero(segment != NO_INDEX)
    if len(on):
        parameter[on] = _parameters(marks, cdt.points[on], segment[on])
    return Provenance(kind, segment, _frozen(parameter))


def point_markers(cdt: Mesh) -> IndexArray:
    markers: IndexArray = core_data(cdt).point_markers
    return markers


def _along_segments(
    segment: IndexArray,
    parameter: NDArray[np.float64],
    anchor_segment: NDArray[np.int64],
    anchor_parameter: NDArray[np.float64],
    anchor_values: NDArray[np.float64],
) -> NDArray[np.float64]:
    """Values at (segment, parameter), linear between the anchors on the same segment (each
    segment has anchors: its end points)."""
    order = np.lexsort((anchor_parameter, anchor_segment))
    aseg, apar, aval = anchor_segment[order], anchor_parameter[order], anchor_values[order]
    lo = np.searchsorted(aseg, segment, side="left")
    last = np.searchsorted(aseg, segment, side="right") - 1
    hi = last.copy()
    # A binary search in every segment's anchors at once: apar[lo] <= parameter <= apar[hi].
    while (active := hi - lo > 1).any():
        mid = (lo + hi) // 2
        right = apar[mid] <= parameter
        lo = np.where(active & right, mid, lo)
        hi = np.where(active & ~right, mid, hi)
    span = apar[hi] - apar[lo]
    with np.errstate(divide="ignore", invalid="ignore"):
        w = np.where(span > 0, np.clip((parameter - apar[lo]) / span, 0, 1), 0.0)
    out: NDArray[np.float64] = aval[lo] * (1 - w[:, None]) + aval[hi] * w[:, None]
    return out


def point_attributes(cdt: Mesh) -> NDArray[np.float64]:
    marks = cdt._whole()._marks
    n0, width = len(marks.points), marks.point_attributes.shape[1]
    out = np.zeros((cdt.npoints, width))
    out[:n0] = marks.point_attributes
    if cdt.npoints == n0 or width == 0:
        return out
    base = cdt._whole()._input_triangulation()
    base_values = _base_attributes(base, marks)
    kinds = cdt.point_kind
    prov = cdt._provenance()
    on = np.flatnonzero((kinds == PointKind.SEGMENT) | (kinds == PointKind.CROSSING))
    if len(on):
        out[on] = _values_on_segments(
            base, marks, base_values, prov.segment[on], prov.parameter[on]
        )
    inside = np.flatnonzero((kinds == PointKind.INTERIOR) | (kinds == PointKind.HULL))
    inside = inside[inside >= n0]
    if len(inside):
        _linear_in(base, base_values, cdt.points, inside.astype(np.int32), out)
    return out


def _segment_anchors(
    base: Mesh, marks: MeshInput, known: NDArray[np.bool_]
) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
    """(vertex, segment) for the known vertices of the base on each input segment."""
    vertex, source = _incident_sources(base)
    keep = (source >= 0) & known[vertex]
    pairs = np.unique(np.stack([vertex[keep], source[keep]], axis=1), axis=0)
    return pairs[:, 0], pairs[:, 1]


def _parameters(marks: MeshInput, points: NDArray[np.float64], segment: NDArray[Any]) -> Any:
    a, b = (marks.points[marks.segments[segment, k]] for k in (0, 1))
    d = b - a
    return np.einsum("ij,ij->i", points - a, d) / np.einsum("ij,ij->i", d, d)


def _values_on_segments(
    base: Mesh,
    marks: MeshInput,
    values: NDArray[np.float64],
    segment: IndexArray,
    parameter: NDArray[np.float64],
    known: NDArray[np.bool_] | None = None,
) -> NDArray[np.float64]:
    if known is None:
        known = np.ones(base.npoints, dtype=bool)
    vertex, seg = _segment_anchors(base, marks, known)
    par = _parameters(marks, base.points[vertex], seg)
    return _along_segments(segment, parameter, seg, par, values[vertex])


def _base_attributes(base: Mesh, marks: MeshInput) -> NDArray[np.float64]:
    """The attributes of the input triangulation's points: the input's, and for crossings
    the interpolation along the lowest segment through them between its input points."""
    n0 = len(marks.points)
    values = np.zeros((base.npoints, marks.point_attributes.shape[1]))
    values[:n0] = marks.point_attributes
    if base.npoints > n0:
        prov = base._provenance()
        extra = np.arange(n0, base.npoints)
        known = np.zeros(base.npoints, dtype=bool)
        known[:n0] = True
        values[extra] = _values_on_segments(
            base, marks, values, prov.segment[extra], prov.parameter[extra], known
        )
    return values


def _linear_in(
    base: Mesh,
    values: NDArray[np.float64],
    points: NDArray[np.float64],
    rows: IndexArray,
    out: NDArray[np.float64],
) -> None:
    """Writes into ``out[rows]`` the piecewise-linear interpolation of ``values`` (per base
    point) at ``points[rows]``, over the base's whole triangulation (beyond its hull, along the
    hull edge there)."""
    base._whole()._core.interpolate(
        np.ascontiguousarray(points), np.ascontiguousarray(values), rows, out
    )


# -- regions -------------------------------------------------------------------------------------


def region_attributes(cdt: Mesh, warn: bool) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Per triangle: the attribute and the area bound (NaN: none) of its region's seed.
    Raises where two seeds in one region disagree; warns (``warn``) for seeds in no triangle."""
    regions = cdt._whole()._marks.regions
    attribute = np.zeros(cdt.nsimplex)
    bound = np.full(cdt.nsimplex, np.nan)
    if not len(regions):
        return attribute, bound
    found = cdt.find_simplex(regions[:, :2])
    lost = np.flatnonzero(found < 0)
    if warn and len(lost):
        shown = ", ".join(
            f"regions[{k}] at ({float(regions[k, 0])!r}, {float(regions[k, 1])!r})" for k in lost
        )
        warnings.warn(
            f"{shown} lie(s) outside the domain or in a hole and mark nothing", stacklevel=4
        )
    region = cdt.region
    seed_region = np.full(len(regions), -1, dtype=np.int64)
    seed_region[found >= 0] = region[found[found >= 0]]  # (no triangles: none found)
    owner: dict[int, int] = {}
    for k in np.flatnonzero(found >= 0).tolist():
        r = int(seed_region[k])
        if r in owner:
            j = owner[r]
            if regions[j, 2] != regions[k, 2] or not _same_bound(regions[j, 3], regions[k, 3]):
                raise ValueError(
                    f"regions[{j}] and regions[{k}] lie in one region but give it different "
                    f"attributes or area bounds ({regions[j, 2:].tolist()} and "
                    f"{regions[k, 2:].tolist()})"
                )
            continue
        owner[r] = k
    lookup_attr = np.zeros(int(region.max(initial=-1)) + 1)
    lookup_bound = np.full(len(lookup_attr), np.nan)
    for r, k in owner.items():
        lookup_attr[r], lookup_bound[r] = regions[k, 2], regions[k, 3]
    if len(region):
        attribute, bound = lookup_attr[region], lookup_bound[region]
    return attribute, bound


def _same_bound(a: float, b: float) -> bool:
    return bool(a == b or (np.isnan(a) and np.isnan(b)))


# -- quality and second order --------------------------------------------------------------------


def radius_edge_ratio(points: NDArray[np.float64], simplices: IndexArray) -> NDArray[np.float64]:
    """Circumradius over shortest edge per triangle (1/sqrt(3) for an equilateral one)."""
    p = points[simplices]
    lengths = np.linalg.norm(p - np.roll(p, -1, axis=1), axis=2)
    d1, d2 = p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]
    area2 = np.abs(d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0])
    with np.errstate(divide="ignore", invalid="ignore"):
        radius = lengths.prod(axis=1) / (2 * area2)
        out: NDArray[np.float64] = radius / lengths.min(axis=1)
    return out


def quadratic(cdt: Mesh) -> QuadraticMesh:
    table = cdt._edge_table()
    edges, n = table.edges, cdt.npoints
    mid = 0.5 * (cdt.points[edges[:, 0]] + cdt.points[edges[:, 1]])
    # Side i is opposite corner i: the edge 1-2 is side 0, 2-0 side 1, 0-1 side 2.
    triangles = np.concatenate([cdt.simplices, n + table.sides[:, [2, 0, 1]]], axis=1)
    attrs = cdt.point_attributes
    return QuadraticMesh(
        _frozen(np.concatenate([cdt.points, mid])),
        _frozen(triangles.astype(np.int32)),
        _frozen(np.concatenate([cdt.point_markers, cdt.edge_markers])),
        _frozen(np.concatenate([attrs, 0.5 * (attrs[edges[:, 0]] + attrs[edges[:, 1]])])),
    )


def checked_marks_state(
    state: Any,
    points: NDArray[np.float64],
    segments: IndexArray,
    sources: IndexArray | None,
) -> MeshInput:
    """A pickled state's original input (its points, the first of ``points``, and segments)
    with its markers, attributes and regions, checked as the constructor checks them, and
    against what the pipeline runs on: ``segments`` themselves without ``sources``, else
    sources that name its segments (or -1, a hull piece)."""
    from ._validation import as_points, as_segments, state_field

    marks = state_field(state, "marks")
    if not isinstance(marks, dict):
        raise TypeError(f"marks must be a dict, got {type(marks).__name__}")
    original = as_points(state_field(marks, "points"), "marks.points")
    if len(original) > len(points) or not np.array_equal(original, points[: len(original)]):
        raise ValueError("marks.points must be the first points of the mesh's input")
    original_segments = as_segments(state_field(marks, "segments"), original, "marks.segments")
    if sources is None and not np.array_equal(original_segments, segments):
        raise ValueError("marks.segments must be the segments of an unrefined mesh's input")
    if sources is not None and len(sources) and sources.max() >= len(original_segments):
        row = int(np.argmax(sources >= len(original_segments)))
        raise ValueError(
            f"sources names segment {int(sources[row])} at row {row}, but marks.segments has "
            f"{len(original_segments)}"
        )
    regions = state_field(marks, "regions")
    return MeshInput.checked(
        original,
        original_segments,
        state_field(marks, "vertex_markers"),
        state_field(marks, "segment_markers"),
        state_field(marks, "point_attributes"),
        None if regions is None else np.asarray(regions, dtype=float).tolist(),
    )
