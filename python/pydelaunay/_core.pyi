# Type stubs for the compiled core (cpp/bindings). Users import pydelaunay, not this module.
from typing import Any, Callable, ClassVar, Never

import numpy as np
from numpy.typing import NDArray

class CGALError(RuntimeError): ...

# pybind11 gives every bound class this metaclass; stubtest wants the stubs to say so.
class _pybind11_type(type): ...

# A result class: only the core makes them, calling the class raises TypeError.
class _Result(metaclass=_pybind11_type):
    def __init__(self, *args: Never, **kwargs: Never) -> None: ...

class DelaunayCore:
    def __init__(self) -> None: ...
    def copy(self) -> DelaunayCore: ...
    progress_every: int  # points between two progress reports
    def insert(
        self,
        points: NDArray[np.float64],
        first_index: int,
        progress: Callable[[int], object] | None = None,
        check_interrupts: bool = False,
    ) -> tuple[NDArray[np.int32], NDArray[np.int32], NDArray[np.int32], NDArray[np.int32]]:
        """Returns (vertex_of_point, simplices, neighbors, hull_vertices)."""
    @property
    def dimension(self) -> int: ...
    @property
    def number_of_vertices(self) -> int: ...
    def find_simplex(self, xi: NDArray[np.float64]) -> NDArray[np.int32]: ...
    def nearest_vertex(self, xi: NDArray[np.float64]) -> NDArray[np.int32]: ...

def orient2d(
    a: NDArray[np.float64], b: NDArray[np.float64], c: NDArray[np.float64]
) -> NDArray[np.int8]: ...
def incircle(
    a: NDArray[np.float64], b: NDArray[np.float64], c: NDArray[np.float64], d: NDArray[np.float64]
) -> NDArray[np.int8]: ...
def in_diametral_circle(
    a: NDArray[np.float64], b: NDArray[np.float64], c: NDArray[np.float64]
) -> NDArray[np.int8]: ...

# Proximity over the Delaunay graph in compressed rows (cpp/src/proximity.cpp).
def triangle_adjacency(
    simplices: NDArray[np.int32], neighbors: NDArray[np.int32], n: int
) -> tuple[NDArray[np.int32], NDArray[np.int32]]:
    """As adjacency, for the edges of the triangles (dimension 2)."""

def adjacency(edges: NDArray[np.int32], n: int) -> tuple[NDArray[np.int32], NDArray[np.int32]]:
    """Returns (indptr, indices), each row ascending."""

def knn(
    points: NDArray[np.float64],
    indptr: NDArray[np.int32],
    indices: NDArray[np.int32],
    group_indptr: NDArray[np.int32] | None,
    group_indices: NDArray[np.int32] | None,
    queries: NDArray[np.float64],
    start: NDArray[np.int32],
    exclude: NDArray[np.int32] | None,
    order: NDArray[np.int32] | None,
    k: int,
    labels: NDArray[np.int32] | None = None,
) -> tuple[NDArray[np.int32], NDArray[np.float64]]:
    """Returns (indices, distances), each (q, k); -1 and inf where fewer than k points. With
    labels (no groups), vertex v is reported, and ties decided, as labels[v]."""

def triangle_edges(simplices: NDArray[np.int32], neighbors: NDArray[np.int32]) -> NDArray[np.int32]:
    """Each edge once, lower index first, in the order met row by row."""

def tree_candidates(
    points: NDArray[np.float64], simplices: NDArray[np.int32], neighbors: NDArray[np.int32]
) -> NDArray[np.int32]:
    """The Delaunay edges not strictly longest in a triangle: the candidates for an MST."""

def nearest_by_edges(
    points: NDArray[np.float64], edges: NDArray[np.int32]
) -> tuple[NDArray[np.int32], NDArray[np.float64]]: ...
def nearest_by_triangles(
    points: NDArray[np.float64], simplices: NDArray[np.int32], neighbors: NDArray[np.int32]
) -> tuple[NDArray[np.int32], NDArray[np.float64]]:
    """As nearest_by_edges, along the triangles' edges (dimension 2)."""

def spatial_order(points: NDArray[np.float64]) -> NDArray[np.int32]:
    """A Hilbert-order permutation of the points (as the insertion sorts them)."""

def circumcircles(
    points: NDArray[np.float64], simplices: NDArray[np.int32]
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Returns (centres (m, 2), radii (m,))."""

def minimum_spanning_tree(
    points: NDArray[np.float64], edges: NDArray[np.int32]
) -> tuple[NDArray[np.int32], NDArray[np.float64]]:
    """Returns (edges, lengths), shortest first."""

def relative_neighborhood(
    points: NDArray[np.float64],
    indptr: NDArray[np.int32],
    indices: NDArray[np.int32],
    edges: NDArray[np.int32],
) -> tuple[NDArray[np.uint8], NDArray[np.int32]]:
    """Returns (keep, doubtful (d, 2) pairs of edge and point to decide exactly)."""

def voronoi_crossings(
    points: NDArray[np.float64],
    simplices: NDArray[np.int32],
    neighbors: NDArray[np.int32],
    indptr: NDArray[np.int32],
    indices: NDArray[np.int32],
    a: NDArray[np.float64],
    b: NDArray[np.float64],
    start: NDArray[np.int32],
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.int32]]:
    """Returns (centres, radii, sites (c, 2)) of each segment start and Voronoi-edge crossing.

    Walks the triangles when there are any, else the compressed rows."""

class IntersectingConstraintsError(ValueError): ...

# An enumeration (py::enum_): its members are class attributes.
class _Enum(metaclass=_pybind11_type):
    def __init__(self, value: int) -> None: ...
    def __eq__(self, other: object) -> bool: ...
    def __hash__(self) -> int: ...
    def __index__(self) -> int: ...
    def __int__(self) -> int: ...
    def __ne__(self, other: object) -> bool: ...
    @property
    def name(self) -> str: ...
    @property
    def value(self) -> int: ...

# The constrained pipeline (cpp/src/constrained_pipeline.cpp) and its options.
class DomainRule(_Enum):
    hull: ClassVar[DomainRule]
    enclosed: ClassVar[DomainRule]
    nesting: ClassVar[DomainRule]
    __members__: ClassVar[dict[str, DomainRule]]

class Conforming(_Enum):
    none: ClassVar[Conforming]
    delaunay: ClassVar[Conforming]
    gabriel: ClassVar[Conforming]
    __members__: ClassVar[dict[str, Conforming]]

class IntersectionPolicy(_Enum):
    split: ClassVar[IntersectionPolicy]
    raise_: ClassVar[IntersectionPolicy]
    __members__: ClassVar[dict[str, IntersectionPolicy]]

class ConstrainedOptions(metaclass=_pybind11_type):
    def __init__(self) -> None: ...
    domain: DomainRule
    conforming: Conforming  # skipped when refining
    on_intersection: IntersectionPolicy
    @property
    def holes(self) -> NDArray[np.float64]:
        """hole seeds, (h, 2)"""
    @holes.setter
    def holes(self, seeds: NDArray[np.float64]) -> None: ...
    refine: bool
    min_angle: float
    max_area: float  # <= 0: no bound
    max_edge: float  # <= 0: no bound
    max_points: int | None  # None: the points built + MAX_ADDED_POINTS
    lloyd_iterations: int

MAX_ADDED_POINTS: int

def conforming_budget(points: int, segments: int) -> int:
    """The most points conforming adds to points and segments."""

class CdtArrays(_Result):
    @property
    def added_points(self) -> NDArray[np.float64]:
        """(x, y) of the points CGAL added"""
    @property
    def simplices(self) -> NDArray[np.int32]:
        """the domain's triangles"""
    @property
    def points_outside_domain(self) -> NDArray[np.int32]: ...

class CdtFaceArrays(_Result):
    @property
    def neighbors(self) -> NDArray[np.int32]: ...
    @property
    def is_constrained(self) -> NDArray[np.uint8]: ...
    @property
    def region(self) -> NDArray[np.int32]: ...

class CdtPieces(_Result):
    @property
    def constraint_edges(self) -> NDArray[np.int32]: ...
    @property
    def constraint_source(self) -> NDArray[np.int32]: ...

class CdtQueries(_Result):
    def face_arrays(self) -> CdtFaceArrays:
        """In the rows of the result's simplices."""
    def constraint_pieces(self) -> CdtPieces: ...
    def find_simplex(self, xi: NDArray[np.float64]) -> NDArray[np.int32]: ...

class CdtResult(_Result):
    @property
    def core(self) -> CdtQueries: ...
    @property
    def vertex_of_point(self) -> NDArray[np.int32]: ...
    @property
    def arrays(self) -> CdtArrays: ...
    @property
    def holes_outside_domain(self) -> NDArray[np.int32]: ...
    @property
    def conforming_complete(self) -> bool: ...
    @property
    def refinement_complete(self) -> bool: ...
    @property
    def refine_failure(self) -> str: ...

def triangulate_constrained(
    points: NDArray[np.float64],
    segments: NDArray[np.int32],
    options: ConstrainedOptions,
    sources: NDArray[np.int32] | None = None,
) -> CdtResult:
    """The constrained pipeline: build, crossing check, conforming, domain, refinement."""

def voronoi_topology(
    points: NDArray[np.float64],
    simplices: NDArray[np.int32],
    neighbors: NDArray[np.int32],
    vertex_of_point: NDArray[np.int32],
) -> dict[str, NDArray[Any]]:
    """triangle_vertex, vertex_triangle, vertices, ridge_points, ridge_vertices, region_offsets,
    region_vertices."""

def convex_cells(
    points: NDArray[np.float64],
    neighbor_offsets: NDArray[np.int32],
    neighbor_indices: NDArray[np.int32],
    region_offsets: NDArray[np.int32],
    region_vertices: NDArray[np.int32],
    vertices: NDArray[np.float64],
    clip: NDArray[np.float64],
) -> tuple[NDArray[np.int32], NDArray[np.float64], NDArray[np.float64]]:
    """(offsets, coords, areas): each site's cell within the convex CCW ring clip."""

def triangulation_cells(
    points: NDArray[np.float64],
    simplices: NDArray[np.int32],
    neighbors: NDArray[np.int32],
    clip: NDArray[np.float64],
) -> tuple[NDArray[np.int32], NDArray[np.float64], NDArray[np.float64]]:
    """(offsets, coords, areas): each point's cell within the convex CCW ring clip."""

def clip_cells_to_domain(
    offsets: NDArray[np.int32],
    coords: NDArray[np.float64],
    domain_points: NDArray[np.float64],
    edges: NDArray[np.int32],
    probe_inside: NDArray[np.uint8],
) -> tuple[
    NDArray[np.int32],
    NDArray[np.int32],
    NDArray[np.int32],
    NDArray[np.float64],
    NDArray[np.float64],
]:
    """(cell_offsets, part_offsets, ring_offsets, coords, areas) of the cells in the domain."""

def worker_count(requested: int) -> int: ...
def triangulate_many(
    points: NDArray[np.float64],
    offsets: NDArray[np.int64],
    skip: NDArray[np.uint8] | None = None,
    workers: int = 0,
    progress: Callable[[int], object] | None = None,
    check_interrupts: bool = False,
) -> dict[str, Any]:
    """vertex_of_point, dimension, simplices, simplex_offsets, neighbors, hull_vertices,
    hull_offsets (arrays) and errors: [(set, kind, message, first, second, x, y, count)]."""

class ErrorKind(_Enum):
    # The member named value hides the enumerations' value property (as at runtime).
    value: ClassVar[ErrorKind]  # type: ignore[assignment]
    cgal: ClassVar[ErrorKind]
    memory: ClassVar[ErrorKind]
    intersection: ClassVar[ErrorKind]
    other: ClassVar[ErrorKind]
    __members__: ClassVar[dict[str, ErrorKind]]

class SetError(_Result):
    @property
    def set(self) -> int: ...
    @property
    def kind(self) -> ErrorKind: ...
    @property
    def message(self) -> str: ...

class PolygonBatch(_Result):
    @property
    def vertex_of_point(self) -> NDArray[np.int32]:
        """per input point, local to its polygon"""
    @property
    def added_points(self) -> NDArray[np.float64]: ...
    @property
    def added_offsets(self) -> NDArray[np.int64]: ...
    @property
    def simplices(self) -> NDArray[np.int32]: ...
    @property
    def simplex_offsets(self) -> NDArray[np.int64]: ...
    @property
    def neighbors(self) -> NDArray[np.int32]: ...
    @property
    def is_constrained(self) -> NDArray[np.uint8]: ...
    @property
    def refinement_complete(self) -> NDArray[np.uint8]: ...
    @property
    def refine_failed(self) -> NDArray[np.uint8]: ...
    @property
    def conforming_complete(self) -> NDArray[np.uint8]: ...
    @property
    def errors(self) -> list[SetError]: ...

def triangulate_polygons(
    points: NDArray[np.float64],
    point_offsets: NDArray[np.int64],
    segments: NDArray[np.int32],
    segment_offsets: NDArray[np.int64],
    skip: NDArray[np.uint8] | None,
    options: ConstrainedOptions,
    workers: int = 0,
    progress: Callable[[int], object] | None = None,
    check_interrupts: bool = False,
) -> PolygonBatch:
    """Each polygon through triangulate_constrained with these options."""
