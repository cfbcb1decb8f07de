# Type stubs for the compiled core (cpp/bindings). Users import pydelaunay, not this module.
from typing import Any, Callable, Never

import numpy as np
from numpy.typing import NDArray

class CGALError(RuntimeError): ...

# pybind11 gives every bound class this metaclass; stubtest wants the stubs to say so.
class _pybind11_type(type): ...

# A result class: only the core makes them, calling the class raises TypeError.
class _Result(metaclass=_pybind11_type):
    def __init__(self, *args: Never, **kwargs: Never) -> None: ...

class FaceArrays(_Result):
    @property
    def simplices(self) -> NDArray[np.int32]: ...
    @property
    def neighbors(self) -> NDArray[np.int32]: ...
    @property
    def hull_loop(self) -> NDArray[np.int32]: ...
    @property
    def vertex_of_point(self) -> NDArray[np.int32]: ...

class DelaunayCore(metaclass=_pybind11_type):
    def __init__(self) -> None: ...
    def copy(self) -> DelaunayCore: ...
    progress_every: int  # points between two progress reports
    def insert(
        self,
        points: NDArray[np.float64],
        first_index: int,
        progress: Callable[[int], object] | None = None,
        check_interrupts: bool = False,
    ) -> FaceArrays: ...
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

class ConstrainedCore:
    def __init__(self) -> None: ...
    def copy(self) -> ConstrainedCore: ...
    def build(
        self,
        points: NDArray[np.float64],
        segments: NDArray[np.int32],
        sources: NDArray[np.int32] | None = None,
    ) -> NDArray[np.int32]:
        """Inserts points then segments (labelled sources[t], or t); returns vertex_of_point."""
    def crossings(self) -> list[tuple[int, int, float, float]]:
        """(segment, segment, x, y) for each pair of input segments that cross or overlap."""
    def mark_domain(self, rule: str, holes: NDArray[np.float64]) -> list[int]:
        """Marks the domain by rule ('hull', 'enclosed', 'nesting'); returns useless seeds."""
    def arrays(self) -> dict[str, NDArray[Any]]:
        """Numbers the domain's triangles: added_points, simplices, and the input points that
        are vertices of none (outside)."""
    def face_arrays(self) -> dict[str, NDArray[Any]]:
        """neighbors, is_constrained and region, in the rows of the last arrays()."""
    def constraint_pieces(self) -> dict[str, NDArray[Any]]:
        """constraint_edges and constraint_source."""
    def find_simplex(self, xi: NDArray[np.float64]) -> NDArray[np.int32]: ...
    def make_conforming(self, gabriel: bool, max_points: int) -> bool: ...
    def refined(
        self,
        min_angle: float,
        max_area: float,
        max_edge: float,
        max_points: int,
        lloyd_iterations: int,
    ) -> tuple[ConstrainedCore, bool, str]:
        """A refined copy; whether every criterion was met within max_points; CGAL's message
        where its mesher failed an assertion and refinement stopped (else '')."""
    @property
    def number_of_points(self) -> int: ...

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

class DelaunayBatch(_Result):
    @property
    def vertex_of_point(self) -> NDArray[np.int32]: ...
    @property
    def dimensions(self) -> NDArray[np.int8]: ...
    @property
    def simplices(self) -> NDArray[np.int32]: ...
    @property
    def simplex_offsets(self) -> NDArray[np.int64]: ...
    @property
    def neighbors(self) -> NDArray[np.int32]: ...
    @property
    def hull_loops(self) -> NDArray[np.int32]: ...
    @property
    def hull_offsets(self) -> NDArray[np.int64]: ...
    @property
    def errors(self) -> list[tuple[int, str, str, int, int, float, float, int]]:
        """(set, kind, message, first, second, x, y, count) for each set that failed."""

def triangulate_many(
    points: NDArray[np.float64],
    offsets: NDArray[np.int64],
    skip: NDArray[np.uint8] | None = None,
    workers: int = 0,
    progress: Callable[[int], object] | None = None,
    check_interrupts: bool = False,
) -> DelaunayBatch: ...
def triangulate_polygons(
    points: NDArray[np.float64],
    point_offsets: NDArray[np.int64],
    segments: NDArray[np.int32],
    segment_offsets: NDArray[np.int64],
    skip: NDArray[np.uint8] | None = None,
    raise_on_intersection: bool = False,
    conforming: int = 0,
    refine: tuple[float, float, float, int, int] | None = None,
    workers: int = 0,
    progress: Callable[[int], object] | None = None,
    check_interrupts: bool = False,
) -> dict[str, Any]:
    """vertex_of_point, added_points, added_offsets, simplices, simplex_offsets, neighbors,
    is_constrained, refinement_complete, refine_failed, conforming_short (arrays; conforming: 0
    none, 1 Delaunay, 2 Gabriel) and errors, as for triangulate_many."""
