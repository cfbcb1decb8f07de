# Type stubs for the compiled core (cpp/bindings). Users import pydelaunay, not this module.
from typing import Callable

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
