# Type stubs for the compiled core (cpp/bindings). Users import pydelaunay, not this module.
from typing import Any, Callable

import numpy as np
from numpy.typing import NDArray

class CGALError(RuntimeError): ...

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
        """added_points, simplices, neighbors, is_constrained, region, constraint_edges/source."""
    def find_simplex(self, xi: NDArray[np.float64]) -> NDArray[np.int32]: ...
    def make_conforming(self, gabriel: bool, max_points: int) -> bool: ...
    def refine(
        self,
        min_angle: float,
        max_area: float,
        max_edge: float,
        max_points: int,
        lloyd_iterations: int,
    ) -> bool:
        """Refines in place; returns whether every criterion was met within max_points."""
    @property
    def number_of_points(self) -> int: ...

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

def triangulate_polygons(
    points: NDArray[np.float64],
    point_offsets: NDArray[np.int64],
    segments: NDArray[np.int32],
    segment_offsets: NDArray[np.int64],
    skip: NDArray[np.uint8] | None = None,
    raise_on_intersection: bool = False,
    refine: tuple[float, float, float, int, int] | None = None,
    workers: int = 0,
    progress: Callable[[int], object] | None = None,
    check_interrupts: bool = False,
) -> dict[str, Any]:
    """vertex_of_point, added_points, added_offsets, simplices, simplex_offsets, neighbors,
    is_constrained, refinement_complete (arrays) and errors, as for triangulate_many."""
