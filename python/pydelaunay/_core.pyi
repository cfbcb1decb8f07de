# Type stubs for the compiled core (cpp/bindings). Users import pydelaunay, not this module.
from typing import Callable, ClassVar, Never

import numpy as np
from numpy.typing import NDArray

class CGALError(RuntimeError): ...

EXACT_ARITHMETIC: str  # "gmp" or "boost": the build's exact arithmetic

# pybind11 gives every bound class this metaclass (pybind11_builtins.pybind11_type); stubtest
# wants the stubs to say so.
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
    def natural_neighbor_interpolate(
        self,
        xi: NDArray[np.float64],
        values: NDArray[np.float64],
        fill: NDArray[np.float64],
        out: NDArray[np.float64],
    ) -> None: ...

def orient2d(
    a: NDArray[np.float64], b: NDArray[np.float64], c: NDArray[np.float64]
) -> NDArray[np.int8]: ...
def incircle(
    a: NDArray[np.float64], b: NDArray[np.float64], c: NDArray[np.float64], d: NDArray[np.float64]
) -> NDArray[np.int8]: ...
def in_diametral_circle(
    a: NDArray[np.float64], b: NDArray[np.float64], c: NDArray[np.float64]
) -> NDArray[np.int8]: ...

# Polygon rings checked (cpp/src/rings.cpp).
class RingFault(_Enum):
    crossing: ClassVar[RingFault]
    overlap: ClassVar[RingFault]
    outside: ClassVar[RingFault]
    nested: ClassVar[RingFault]
    __members__: ClassVar[dict[str, RingFault]]

class RingIssue(_Result):
    @property
    def polygon(self) -> int: ...
    @property
    def fault(self) -> RingFault: ...
    @property
    def ring(self) -> int: ...
    @property
    def other(self) -> int: ...
    @property
    def start_x(self) -> float: ...
    @property
    def start_y(self) -> float: ...
    @property
    def end_x(self) -> float: ...
    @property
    def end_y(self) -> float: ...

def check_rings(
    points: NDArray[np.float64],
    ring_offsets: NDArray[np.int64],
    polygon_offsets: NDArray[np.int64],
    shell: NDArray[np.int32],
) -> list[RingIssue]:
    """Each bad polygon's first ring issue (ascending polygon); see rings.hpp."""

# Graphs over a Delaunay triangulation (cpp/src/graphs.cpp).
class Adjacency(_Result):
    """A graph in compressed rows, each row ascending."""
    @property
    def indptr(self) -> NDArray[np.int32]: ...
    @property
    def indices(self) -> NDArray[np.int32]:
        """The neighbours of v are indices[indptr[v]:indptr[v + 1]]."""

class SpanningTree(_Result):
    """A minimum spanning tree (or forest)."""
    @property
    def edges(self) -> NDArray[np.int32]:
        """(t, 2) lower index first, by length then indices."""
    @property
    def lengths(self) -> NDArray[np.float64]:
        """(t,) edge lengths."""

class RelativeNeighborhood(_Result):
    """Which candidate edges are relative-neighbourhood edges."""
    @property
    def keep(self) -> NDArray[np.uint8]:
        """(m,) 1 for an edge kept."""
    @property
    def doubtful(self) -> NDArray[np.int32]:
        """(d, 2) edge and point, kept, to decide exactly."""

def adjacency(edges: NDArray[np.int32], n: int) -> Adjacency: ...
def triangle_adjacency(
    simplices: NDArray[np.int32],
    neighbors: NDArray[np.int32],
    n: int,
    check_interrupts: bool = False,
) -> Adjacency:
    """As adjacency, for the edges of the triangles (dimension 2)."""

def triangle_edges(simplices: NDArray[np.int32], neighbors: NDArray[np.int32]) -> NDArray[np.int32]:
    """Each edge once, lower index first, in the order met row by row."""

def tree_candidates(
    points: NDArray[np.float64],
    simplices: NDArray[np.int32],
    neighbors: NDArray[np.int32],
    check_interrupts: bool = False,
) -> NDArray[np.int32]:
    """The Delaunay edges not strictly longest in a triangle: the candidates for an MST."""

def euclidean_mst(
    points: NDArray[np.float64],
    edges: NDArray[np.int32],
    progress: Callable[[int], object] | None = None,
    check_interrupts: bool = False,
) -> SpanningTree:
    """progress(done) with the tree's edges found so far."""

def relative_neighborhood_graph(
    points: NDArray[np.float64],
    indptr: NDArray[np.int32],
    indices: NDArray[np.int32],
    edges: NDArray[np.int32],
) -> RelativeNeighborhood: ...

# Nearest neighbours over the Delaunay graph (cpp/src/neighbors.cpp).
class KnnResult(_Result):
    """The k nearest points of each query, k per query in a row."""
    @property
    def indices(self) -> NDArray[np.int32]:
        """(q * k,) nearest first; -1 where fewer than k."""
    @property
    def distances(self) -> NDArray[np.float64]:
        """(q * k,) their distances; inf where -1."""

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
    progress: Callable[[int], object] | None = None,
    check_interrupts: bool = False,
) -> KnnResult:
    """With labels (no groups), vertex v is reported, and ties decided, as labels[v];
    progress(done) with the queries answered so far."""

def nearest_by_edges(points: NDArray[np.float64], edges: NDArray[np.int32]) -> KnnResult: ...
def nearest_by_triangles(
    points: NDArray[np.float64], simplices: NDArray[np.int32], neighbors: NDArray[np.int32]
) -> KnnResult:
    """As nearest_by_edges, along the triangles' edges (dimension 2)."""

def spatial_order(points: NDArray[np.float64], check_interrupts: bool = False) -> NDArray[np.int32]:
    """A Hilbert-order permutation of the points (as the insertion sorts them)."""

# Candidates for the largest empty circle (cpp/src/empty_circle.cpp).
class Circumcircles(_Result):
    """The circumcircle of each triangle."""
    @property
    def centers(self) -> NDArray[np.float64]:
        """(m, 2)"""
    @property
    def radii(self) -> NDArray[np.float64]:
        """(m,)"""

class Crossings(_Result):
    """Each segment start and Voronoi-edge crossing."""
    @property
    def centers(self) -> NDArray[np.float64]:
        """(c, 2) candidate centres."""
    @property
    def radii(self) -> NDArray[np.float64]:
        """(c,) distance to the nearest point(s)."""
    @property
    def sites(self) -> NDArray[np.int32]:
        """(c, 2) the two points equidistant there (-1 for a start)."""

def circumcircles(
    points: NDArray[np.float64],
    simplices: NDArray[np.int32],
    progress: Callable[[int], object] | None = None,
    check_interrupts: bool = False,
) -> Circumcircles:
    """progress(done) with the triangles done so far."""

def voronoi_crossings(
    points: NDArray[np.float64],
    simplices: NDArray[np.int32],
    neighbors: NDArray[np.int32],
    indptr: NDArray[np.int32],
    indices: NDArray[np.int32],
    a: NDArray[np.float64],
    b: NDArray[np.float64],
    start: NDArray[np.int32],
    check_interrupts: bool = False,
) -> Crossings:
    """Walks the triangles when there are any, else the compressed rows."""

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

class AreaField(metaclass=_pybind11_type):
    def __init__(
        self,
        points: NDArray[np.float64],
        triangles: NDArray[np.int32],
        max_area: NDArray[np.float64],
        name: str = "triangle_max_area",
    ) -> None:
        """A bound on triangle areas per background triangle (<= 0 or NaN: none there)."""
    @property
    def points(self) -> NDArray[np.float64]:
        """(n, 2) the background's points"""
    @property
    def triangles(self) -> NDArray[np.int32]:
        """(m, 3) the background's triangles"""
    @property
    def max_area(self) -> NDArray[np.float64]:
        """(m,) the bound in each background triangle"""
    @property
    def name(self) -> str:
        """what messages call the field"""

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
    @property
    def area_field(self) -> AreaField | None:
        """the area bound that varies over the domain, or None"""
    @area_field.setter
    def area_field(self, field: AreaField | None) -> None: ...
    # None: the points built + MAX_ADDED_POINTS, and bounds that need more are a ValueError
    max_points: int | None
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
    def interpolate(
        self,
        xi: NDArray[np.float64],
        values: NDArray[np.float64],
        rows: NDArray[np.int32],
        out: NDArray[np.float64],
    ) -> NDArray[np.float64]: ...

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
    def refinement_stalled(self) -> bool: ...
    @property
    def refine_failure(self) -> str: ...

def triangulate_constrained(
    points: NDArray[np.float64],
    segments: NDArray[np.int32],
    options: ConstrainedOptions,
    sources: NDArray[np.int32] | None = None,
    progress: Callable[[int, int], object] | None = None,
    check_interrupts: bool = False,
) -> CdtResult:
    """The constrained pipeline: build, crossing check, conforming, domain, refinement."""

# What a solver reads beside the triangles (cpp/src/mesh_data.cpp).
class MeshData(_Result):
    @property
    def edges(self) -> NDArray[np.int32]:
        """(e, 2) every edge once, lower index first"""
    @property
    def edge_sides(self) -> NDArray[np.int32]:
        """(e, 2) the owning side and the other, 3 row + i (-1: none)"""
    @property
    def edge_source(self) -> NDArray[np.int32]:
        """(e,) piece source, -1 hull, NO_INDEX none"""
    @property
    def edge_markers(self) -> NDArray[np.int32]: ...
    @property
    def point_markers(self) -> NDArray[np.int32]: ...
    @property
    def point_kind(self) -> NDArray[np.int8]: ...
    @property
    def point_segment(self) -> NDArray[np.int32]: ...
    @property
    def facet_edge(self) -> NDArray[np.int32]:
        """(f,) the boundary and constrained edges"""
    @property
    def facet_ends(self) -> NDArray[np.int32]:
        """(f, 2) first triangle on the left"""
    @property
    def facet_triangles(self) -> NDArray[np.int32]: ...
    @property
    def facet_sides(self) -> NDArray[np.int32]: ...

def mesh_data(
    simplices: NDArray[np.int32],
    neighbors: NDArray[np.int32],
    points: int,
    constraint_edges: NDArray[np.int32],
    constraint_source: NDArray[np.int32],
    vertex_markers: NDArray[np.int32],
    segment_markers: NDArray[np.int32],
) -> MeshData:
    """Edges, their sources and markers, point markers and kinds, boundary facets: one pass."""

# The Voronoi diagram and its cells (cpp/src/voronoi_topology.cpp, convex_cells.cpp,
# domain_cells.cpp).
class VoronoiTopology(_Result):
    """The Voronoi diagram of a triangulation."""
    @property
    def triangle_vertex(self) -> NDArray[np.int32]:
        """(m,) Voronoi vertex of each triangle."""
    @property
    def vertex_triangle(self) -> NDArray[np.int32]:
        """(v,) the lowest triangle of each Voronoi vertex."""
    @property
    def vertices(self) -> NDArray[np.float64]:
        """(v, 2) circumcentres."""
    @property
    def ridge_points(self) -> NDArray[np.int32]:
        """(r, 2) the two points of each ridge."""
    @property
    def ridge_vertices(self) -> NDArray[np.int32]:
        """(r, 2) the two Voronoi vertices of each ridge, -1 first for a ray."""
    @property
    def region_vertices(self) -> NDArray[np.int32]:
        """Each point's Voronoi vertices counter-clockwise, -1 first when unbounded."""
    @property
    def region_offsets(self) -> NDArray[np.int32]: ...

class Cells(_Result):
    """One counter-clockwise ring per site, empty where its cell is."""
    @property
    def coords(self) -> NDArray[np.float64]:
        """(total, 2) ring points, site after site."""
    @property
    def offsets(self) -> NDArray[np.int32]: ...
    @property
    def areas(self) -> NDArray[np.float64]:
        """(n,) the area of each cell."""

class MultiPolygons(_Result):
    """Cells with holes and parts, nested as in GeoArrow."""
    @property
    def cell_offsets(self) -> NDArray[np.int32]:
        """(n + 1,) into the parts."""
    @property
    def part_offsets(self) -> NDArray[np.int32]:
        """(p + 1,) into the rings."""
    @property
    def ring_offsets(self) -> NDArray[np.int32]:
        """(r + 1,) into the coordinates."""
    @property
    def coords(self) -> NDArray[np.float64]:
        """(total, 2) ring points."""
    @property
    def areas(self) -> NDArray[np.float64]:
        """(n,) the area of each cell, holes subtracted."""

def voronoi_topology(
    points: NDArray[np.float64], simplices: NDArray[np.int32], neighbors: NDArray[np.int32]
) -> VoronoiTopology: ...
def convex_cells(
    points: NDArray[np.float64],
    neighbor_offsets: NDArray[np.int32],
    neighbor_indices: NDArray[np.int32],
    region_offsets: NDArray[np.int32],
    region_vertices: NDArray[np.int32],
    vertices: NDArray[np.float64],
    clip: NDArray[np.float64],
    progress: Callable[[int], object] | None = None,
    check_interrupts: bool = False,
) -> Cells:
    """Each site's cell within the convex CCW ring clip; progress(done) with the cells done."""

def triangulation_cells(
    points: NDArray[np.float64],
    simplices: NDArray[np.int32],
    neighbors: NDArray[np.int32],
    clip: NDArray[np.float64],
    progress: Callable[[int], object] | None = None,
    check_interrupts: bool = False,
) -> Cells:
    """Each point's cell within the convex CCW ring clip, straight from the triangles;
    progress(done) with the cells done."""

def clip_cells_to_domain(
    offsets: NDArray[np.int32],
    coords: NDArray[np.float64],
    domain_points: NDArray[np.float64],
    edges: NDArray[np.int32],
    probe_inside: NDArray[np.uint8],
    progress: Callable[[int], object] | None = None,
    check_interrupts: bool = False,
) -> MultiPolygons:
    """The convex cells (offsets, coords) intersected with the domain; progress(done) with the
    cells done."""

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
    def errors(self) -> list[SetError]:
        """Each set that failed: its index, the kind of error and the message."""

def triangulate_many(
    points: NDArray[np.float64],
    offsets: NDArray[np.int64],
    skip: NDArray[np.uint8] | None = None,
    workers: int = 0,
    progress: Callable[[int], object] | None = None,
    check_interrupts: bool = False,
) -> DelaunayBatch: ...
def check_batch_triangles(
    points: NDArray[np.float64],
    point_offsets: NDArray[np.int64],
    skip: NDArray[np.uint8] | None,
    simplices: NDArray[np.int32],
    simplex_offsets: NDArray[np.int64],
    neighbors: NDArray[np.int32],
) -> None:
    """Raises ValueError unless a pickled batch's triangles are as the batches make them."""

def check_vertex_of_point(
    name: str,
    vertex_of_point: NDArray[np.int32],
    offsets: NDArray[np.int64],
    skip: NDArray[np.uint8] | None,
) -> None:
    """Raises ValueError unless a pickled batch's vertex_of_point names kept points of its set."""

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
