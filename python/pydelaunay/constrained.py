"""`ConstrainedDelaunay`: constrained Delaunay triangulations, polygon domains, quality meshes."""

from __future__ import annotations

import math
import threading
import warnings
from collections.abc import Callable, Sequence
from typing import Any, Literal, TypeVar

import numpy as np
from numpy.typing import NDArray

from . import _core, mesh_data
from ._arrays import IndexArray, _frozen, _query_points, triangle_angles, triangle_areas
from ._polygons import polygon_input
from ._progress import Progress, ProgressArg, on_main_thread
from ._validation import (
    as_bound,
    as_count,
    as_index_array,
    as_int,
    as_markers,
    as_points,
    as_real,
    as_segments,
    state_field,
)

__all__ = ["ConstrainedDelaunay", "IntersectingConstraintsError", "triangulate_polygon"]

Domain = Literal["hull", "enclosed", "nesting"]
_T = TypeVar("_T")

#: Up to this smallest angle refinement terminates on domains whose input corners are at least
#: 60 degrees (measured, as Triangle's practical limit: CGAL's proof covers 20.7 degrees,
#: arcsin(1/(2*sqrt 2)), for circumcentres; the mesher places Triangle's off-centres).
GUARANTEED_MIN_ANGLE = 33.0

#: Two input segments cross or overlap, and ``on_intersection="raise"`` was asked for (a
#: ValueError; raised by the core, whose message names the segments and where they meet); or
#: two rings of a polygon cross or share an edge (always; the message names the rings).
IntersectingConstraintsError = _core.IntersectingConstraintsError

_DOMAINS = {rule.name: rule for rule in _core.DomainRule.__members__.values()}
_CONFORMING = {
    None: _core.Conforming.none,
    "delaunay": _core.Conforming.delaunay,
    "gabriel": _core.Conforming.gabriel,
}
_ON_INTERSECTION = {
    "split": _core.IntersectionPolicy.split,
    "raise": _core.IntersectionPolicy.raise_,
}


def _choice(name: str, value: Any, choices: dict[Any, Any], shown: str) -> Any:
    try:
        return choices[value]
    except (KeyError, TypeError):  # TypeError: unhashable
        raise ValueError(f"{name} must be {shown}, not {value!r}") from None


def _options(
    *,
    domain: str = "hull",
    conforming: str | None = None,
    on_intersection: str = "split",
    holes: NDArray[np.float64] | None = None,
) -> _core.ConstrainedOptions:
    """The core's options from the public arguments, each checked once here."""
    options = _core.ConstrainedOptions()
    options.conforming = _choice(
        "conforming", conforming, _CONFORMING, "None, 'delaunay' or 'gabriel'"
    )
    options.on_intersection = _choice(
        "on_intersection", on_intersection, _ON_INTERSECTION, "'split' or 'raise'"
    )
    options.domain = _choice("domain", domain, _DOMAINS, "'hull', 'enclosed' or 'nesting'")
    if holes is not None:
        options.holes = holes
    return options


def _refinement(
    options: _core.ConstrainedOptions,
    min_angle: Any,
    max_area: Any,
    max_edge: Any,
    lloyd_iterations: Any = 0,
    max_points: Any = None,
) -> _core.ConstrainedOptions:
    """``options`` asking for refinement with these (checked) parameters."""
    angle, area, edge, iterations, points = _check_refine_args(
        min_angle, max_area, max_edge, lloyd_iterations, max_points
    )
    options.refine = True
    options.min_angle, options.max_area, options.max_edge = angle, area or 0.0, edge or 0.0
    options.lloyd_iterations, options.max_points = iterations, points
    return options


class ConstrainedDelaunay:
    """Constrained Delaunay triangulation of points and segments, over CGAL.

    Every input segment is a chain of edges of the triangulation, and every triangle is
    constrained-Delaunay: no vertex visible from inside it lies inside its circumcircle
    (decided with exact predicates).

    Parameters
    ----------
    points : array_like, shape (n, 2)
        The vertices. Every input point is a vertex of the result, unless it lies outside the
        domain (reported in ``points_outside_domain``, with a warning).
    segments : array_like of int, shape (s, 2), optional
        Constraints, as pairs of indices into ``points``. Crossing or overlapping segments are
        split where they meet: CGAL computes the crossing points, which join ``points`` after
        the input, and ``constraint_source`` tells which input segment each piece came from.
    holes : array_like, shape (h, 2), optional
        Hole seeds, as in Triangle: the region around each seed, up to the segments that
        enclose it, is removed from the domain. A seed outside the domain warns; a seed
        exactly on a segment (which side would go is undefined) is a ValueError.
    conforming : {None, "delaunay", "gabriel"}
        Split constrained edges at their midpoints until every one is a Delaunay (or Gabriel)
        edge: no vertex of a neighbouring triangle strictly inside the circumcircle (or the
        diametral circle). Warns where doubles cannot split an edge any further.
    domain : {"hull", "enclosed", "nesting"}, optional
        Which triangles make the domain. "hull": the whole convex hull. "enclosed": what the
        segments enclose, as Triangle's ``-p`` (triangles reachable from outside the hull
        without crossing a segment are removed). "nesting": the odd nesting levels between
        closed rings, as in CGAL's polygon example (a polygon minus its holes). An edge counts
        once for each segment that covers it (a segment given twice, rings that share an
        edge), so closed rings give their even-odd region. The default is "enclosed" when hole
        seeds are given and "hull" otherwise.
    on_intersection : {"split", "raise"}
        "raise" makes crossing or overlapping segments an :class:`IntersectingConstraintsError`.
    vertex_markers : array_like of int, shape (n,), optional
        A marker per input point (Triangle's boundary markers), carried to ``point_markers``.
    segment_markers : array_like of int, shape (s,), optional
        A marker per segment, carried to ``edge_markers``, ``boundary_edges`` and the
        ``point_markers`` of points on the segment (see :mod:`pydelaunay.mesh_data` for
        Triangle's rules, which these follow).
    point_attributes : array_like of float, shape (n,) or (n, a), optional
        Values per input point, interpolated linearly to the points the mesh adds
        (``point_attributes``).
    regions : sequence of (x, y, attribute) or (x, y, attribute, max_area), optional
        Region seeds, as Triangle's ``-A``/``-a``: every triangle of the region around the
        seed (up to the constraints) gets ``attribute`` in ``triangle_attributes`` (others
        0), and :meth:`refine` keeps that region's triangles below ``max_area`` (None or NaN:
        no bound of its own). A seed outside the domain warns; two seeds in one region that
        disagree are a ValueError naming both.
    progress : bool or callable, optional
        Report progress as ``progress(done, total)`` in points and segments inserted (True: a
        tqdm bar, or a line on stderr without tqdm), every few milliseconds of work. Ctrl-C
        stops the call within a fraction of a second (on the main thread), as does an
        exception raised by the callable.

    Attributes
    ----------
    points : ndarray of float64, shape (n + extra, 2)
        The input points in input order, then the points the algorithm added.
    simplices : ndarray of int32, shape (m, 3)
        The domain's triangles, counter-clockwise.
    neighbors : ndarray of int32, shape (m, 3)
        ``neighbors[j, i]`` is the triangle opposite ``simplices[j, i]``, -1 across the domain
        boundary.
    is_constrained : ndarray of bool, shape (m, 3)
        Whether the edge opposite ``simplices[j, i]`` is a constraint.
    constraint_edges : ndarray of int32, shape (c, 2)
        The constrained edges (pieces of the input segments), each once, lower index first.
    constraint_source : ndarray of int32, shape (c,)
        The input segment each piece came from (the lowest, where segments overlap);
        ``pydelaunay.NO_INDEX`` (-2**31) for the hull edges that :meth:`refine` constrains
        when the domain is the whole hull, so that ``segment_markers[cdt.constraint_source]``
        raises an IndexError there instead of reading the last marker (use ``edge_markers``
        or ``boundary_edges``, which give those edges their marker).
    region : ndarray of int32, shape (m,)
        The connected region between constraints that each triangle lies in.
    vertex_of_point : ndarray of int32, shape (n,)
        As for :class:`pydelaunay.Delaunay`: duplicates map to the lowest equal index.
    points_outside_domain : ndarray of int32
        Input points (kept ones) that are in no triangle of the domain.
    refinement_complete : bool
        For a mesh from :meth:`refine`: whether every criterion was met within the budget.
    point_markers, point_attributes, point_kind, point_segment, point_parameter
        Per point (added ones included): its marker, its attributes, where it came from
        (:class:`pydelaunay.PointKind`), the input segment it lies on and its parameter along
        it (``NO_INDEX`` and NaN where none). See :mod:`pydelaunay.mesh_data`.
    edges, edge_markers
        Every edge once, lower index first, and its marker.
    boundary_edges : BoundaryEdges
        The domain's boundary and its constrained edges, with markers, sources, triangles
        and sides: what a solver's boundary conditions select.
    triangle_attributes : ndarray of float64, shape (m,)
        The attribute of each triangle's region (``regions``), 0 where no seed marks it.

    Examples
    --------
    >>> import pydelaunay as pdl
    >>> square = [[0, 0], [2, 0], [2, 2], [0, 2]]
    >>> cdt = pdl.ConstrainedDelaunay(square + [[1, 1]], [[0, 1], [1, 2], [2, 3], [3, 0]])
    >>> cdt.simplices.shape, int(cdt.is_constrained.sum())
    ((4, 3), 4)
    """

    def __init__(
        self,
        points: Any,
        segments: Any = None,
        *,
        holes: Any = None,
        conforming: Literal["delaunay", "gabriel"] | None = None,
        domain: Domain | None = None,
        on_intersection: Literal["split", "raise"] = "split",
        vertex_markers: Any = None,
        segment_markers: Any = None,
        point_attributes: Any = None,
        regions: Any = None,
        progress: ProgressArg = False,
    ) -> None:
        pts = as_points(points)
        segs = as_segments(segments, pts)
        seeds = as_points([] if holes is None else holes, "holes")
        _check_seeds(pts, segs, seeds)
        marks = mesh_data.MeshInput.checked(
            pts, segs, vertex_markers, segment_markers, point_attributes, regions
        )
        _check_seeds(pts, segs, marks.regions[:, :2], "regions")
        options = _options(
            domain=domain or ("enclosed" if len(seeds) else "hull"),
            conforming=conforming,
            on_intersection=on_intersection,
            holes=seeds,
        )
        with Progress(progress, len(pts) + len(segs), "ConstrainedDelaunay", "items") as report:
            result = _core.triangulate_constrained(
                pts, segs, options, None, report if report.enabled else None, on_main_thread()
            )
        if not result.conforming_complete:
            budget = _core.conforming_budget(len(pts), len(segs))
            warnings.warn(
                f"conforming={conforming!r}: some constrained edges could not be split "
                f"further (doubles ran out, or {budget} points were reached)",
                stacklevel=2,
            )
        if len(result.holes_outside_domain):
            warnings.warn(
                f"holes: seed(s) {result.holes_outside_domain.tolist()} lie outside the domain "
                "and remove nothing",
                stacklevel=2,
            )
        self._init(result, options, (pts, segs, None), marks=marks)
        if len(marks.regions):  # (without regions nothing to warn about: made when asked for)
            self._region_data(warn=True)
        if len(self.points_outside_domain):
            warnings.warn(
                f"points: {len(self.points_outside_domain)} input points lie outside the domain "
                "and are in no triangle (see points_outside_domain)",
                stacklevel=2,
            )

    def _init(
        self,
        result: _core.CdtResult,
        options: _core.ConstrainedOptions,
        built_from: tuple[NDArray[np.float64], IndexArray, IndexArray | None],
        vertex_of_point: IndexArray | None = None,
        marks: mesh_data.MeshInput | None = None,
    ) -> None:
        """Read the pipeline's result. ``built_from`` is what it ran on (points, segments,
        sources), and what refine() runs it on again, unless this is a refined mesh (then
        ``_input`` is None: it refines as it stands). ``vertex_of_point`` defaults to the
        result's; ``marks`` (the original input's markers, attributes and regions) to none."""
        self._marks = marks or mesh_data.MeshInput.checked(built_from[0], built_from[1])
        self._cache: dict[str, Any] = {}
        self._result = result
        self._core = result.core
        self._options = options
        self._recipe = built_from  # with the options, what pickling runs the pipeline on again
        self._input: tuple[NDArray[np.float64], IndexArray, IndexArray | None] | None = (
            None if options.refine else built_from
        )
        arrays = result.arrays
        self._points = _frozen(np.concatenate([built_from[0], arrays.added_points]))
        self._vertex_of_point = _frozen(
            result.vertex_of_point if vertex_of_point is None else vertex_of_point
        )
        self._simplices = arrays.simplices
        self._outside = arrays.points_outside_domain
        self.refinement_complete = result.refinement_complete
        # neighbors, is_constrained, region and the constraint pieces come when first asked for.
        self._faces: _core.CdtFaceArrays | None = None
        self._pieces: _core.CdtPieces | None = None

    @classmethod
    def _built(
        cls,
        points: NDArray[np.float64],
        segments: IndexArray,
        options: _core.ConstrainedOptions,
        marks: mesh_data.MeshInput | None = None,
        progress: Callable[[int, int], object] | None = None,
    ) -> ConstrainedDelaunay:
        """The pipeline's triangulation of checked input, without the constructor's warnings.
        It stops for Ctrl-C on the main thread, and where ``progress`` (called every few
        milliseconds) raises."""
        out = object.__new__(cls)
        out._init(
            _core.triangulate_constrained(
                points, segments, options, None, progress, on_main_thread()
            ),
            options,
            (points, segments, None),
            marks=marks,
        )
        return out

    @classmethod
    def _from_arrays(
        cls,
        points: NDArray[np.float64],
        simplices: IndexArray,
        neighbors: IndexArray,
        is_constrained: NDArray[np.bool_],
        vertex_of_point: IndexArray,
        refinement_complete: bool,
        rebuild: Callable[[], ConstrainedDelaunay],
    ) -> ConstrainedDelaunay:
        """A triangulation whose arrays are given (views of a batch's, say); ``rebuild`` makes
        the same triangulation again, on first use of what the arrays do not hold (queries,
        regions, constraint pieces, refinement, pickling)."""
        out = object.__new__(cls if issubclass(cls, _GivenArrays) else _GivenArrays)
        out._points, out._simplices = points, simplices
        out._vertex_of_point = vertex_of_point
        out._given = (neighbors, is_constrained)
        out.refinement_complete = refinement_complete
        out._rebuild = rebuild
        out._lock = threading.Lock()
        out._rebuilt = None
        return out

    def _whole(self) -> ConstrainedDelaunay:
        """The object that holds the core, the options and the input (self, but for a
        triangulation from _from_arrays)."""
        return self

    # -- arrays ---------------------------------------------------------------------------

    def _face_arrays(self) -> _core.CdtFaceArrays:
        if self._faces is None:
            self._faces = self._core.face_arrays()
        return self._faces

    def _constraint_pieces(self) -> _core.CdtPieces:
        if self._pieces is None:
            self._pieces = self._core.constraint_pieces()
        return self._pieces

    @property
    def points(self) -> NDArray[np.float64]:
        return self._points

    @property
    def simplices(self) -> IndexArray:
        return self._simplices

    @property
    def neighbors(self) -> IndexArray:
        return self._face_arrays().neighbors

    @property
    def is_constrained(self) -> NDArray[np.bool_]:
        return self._face_arrays().is_constrained.view(bool)

    @property
    def constraint_edges(self) -> IndexArray:
        return self._constraint_pieces().constraint_edges

    @property
    def constraint_source(self) -> IndexArray:
        return self._cached(
            "constraint_source",
            lambda: _frozen(
                np.where(
                    self._raw_constraint_source() < 0,
                    mesh_data.NO_INDEX,
                    self._raw_constraint_source(),
                ).astype(np.int32)
            ),
        )

    def _raw_constraint_source(self) -> IndexArray:
        """``constraint_source`` as the core gives it: -1 for hull pieces."""
        return self._constraint_pieces().constraint_source

    def _cached(self, name: str, make: Callable[[], _T]) -> _T:
        cache = self._whole()._cache if self._whole() is not self else self._cache
        if name not in cache:
            cache[name] = make()
        value: _T = cache[name]
        return value

    @property
    def region(self) -> IndexArray:
        return self._face_arrays().region

    @property
    def points_outside_domain(self) -> IndexArray:
        return self._whole()._outside

    @property
    def vertex_of_point(self) -> IndexArray:
        return self._vertex_of_point

    @property
    def npoints(self) -> int:
        return len(self._points)

    @property
    def nsimplex(self) -> int:
        return len(self.simplices)

    @property
    def areas(self) -> NDArray[np.float64]:
        """Area of each triangle."""
        return triangle_areas(self._points, self.simplices)

    @property
    def angles(self) -> NDArray[np.float64]:
        """Interior angles in degrees, shape (m, 3): ``angles[j, i]`` is at ``simplices[j, i]``."""
        return triangle_angles(self._points, self.simplices)

    @property
    def smallest_angle(self) -> float:
        """The smallest interior angle of the mesh, in degrees (nan without triangles)."""
        return float(self.angles.min()) if self.nsimplex else math.nan

    # -- pickling and copying -------------------------------------------------------------

    def __getstate__(self) -> dict[str, Any]:
        # What the pipeline ran on, and its options: it is deterministic, so running it again
        # gives the very same arrays, row numbering included (a triangulation rebuilt from its
        # own points and pieces may not: cocircular points, and a refined hull's boundary
        # points a rounding error inside the hull, would give other triangles).
        whole = self._whole()
        points, segments, sources = whole._recipe
        return {
            "points": points,
            "segments": segments,
            "sources": sources,
            "options": _options_state(whole._options),
            "vertex_of_point": self._vertex_of_point,
            "marks": {
                "points": whole._marks.points,
                "segments": whole._marks.segments,
                **whole._marks.state(),
            },
        }

    def __setstate__(self, state: dict[str, Any]) -> None:
        # Checked as the constructor checks its arguments: the core trusts what it is given.
        points = as_points(state_field(state, "points"))
        segments = as_segments(state_field(state, "segments"), points)
        sources = state_field(state, "sources")
        if sources is not None:
            sources = as_index_array(sources, "sources", None, low=-1)
            if len(sources) != len(segments):
                raise ValueError(
                    f"sources must have one entry per segment ({len(segments)}), got {len(sources)}"
                )
        options = _options_from_state(state_field(state, "options"))
        vertex_of_point = _checked_vertex_of_point(state_field(state, "vertex_of_point"), points)
        if isinstance(state, dict) and "marks" not in state:  # pickled before markers existed
            marks = _unmarked_input(points, segments, sources, len(vertex_of_point))
        else:
            marks = mesh_data.checked_marks_state(state, points, segments, sources)
        result = _core.triangulate_constrained(points, segments, options, sources)
        self._init(result, options, (points, segments, sources), vertex_of_point, marks)

    def __copy__(self) -> ConstrainedDelaunay:
        # Everything is read-only, the core included: a copy shares it all.
        clone = object.__new__(type(self))
        clone.__dict__.update(self.__dict__)
        return clone

    def __deepcopy__(self, memo: dict[int, Any]) -> ConstrainedDelaunay:
        return self.__copy__()

    def __repr__(self) -> str:
        return (
            f"ConstrainedDelaunay(npoints={self.npoints}, nsimplex={self.nsimplex}, "
            f"constraints={len(self.constraint_edges)})"
        )

    # -- queries and refinement -----------------------------------------------------------

    def find_simplex(self, xi: Any) -> IndexArray:
        """Row of a domain triangle containing each query point; -1 outside the domain."""
        flat, shape = _query_points(xi)
        found: IndexArray = self._whole()._core.find_simplex(flat)
        return found.reshape(shape)

    def refine(
        self,
        min_angle: float = 20.0,
        max_area: float | None = None,
        max_edge: float | None = None,
        *,
        triangle_max_area: Any = None,
        size: Callable[[NDArray[np.float64]], Any] | None = None,
        lloyd_iterations: int = 0,
        max_points: int | None = None,
        progress: ProgressArg = False,
    ) -> ConstrainedDelaunay:
        """A quality mesh of the domain: a new ConstrainedDelaunay (CGAL's Delaunay_mesher_2).

        Parameters
        ----------
        min_angle : float
            Smallest angle wanted, in degrees. Refinement terminates up to 33°
            (``GUARANTEED_MIN_ANGLE``, as Triangle's ``-q33``: off-centre Steiner points,
            diametral lenses, concentric shells); larger angles are attempted with a warning,
            and the point budget ``max_points`` bounds the work. The guarantee assumes input
            corners of at least 60°: near input corners sharper than the bound allows, the
            mesh there is best effort (as Triangle's); elsewhere the bound holds. At input
            corners below 1°, triangles between the corner's concentric shells keep its angle
            unsplit (Miller, Pav and Walkington's rule, as Triangle's), so that such a corner
            takes a few points per shell rather than any point budget.
        max_area, max_edge : float, optional
            Upper bounds on triangle area and edge length.
        triangle_max_area : array_like of float, shape (m,), optional
            A bound per triangle of this mesh (Triangle's ``-r -a``): every triangle of the
            result whose centroid lies in triangle j has an area of at most
            ``triangle_max_area[j]`` (NaN: no bound there). The bounds of the ``regions``'
            seeds apply as well, and the smallest bound wins.
        size : callable, optional
            A sizing function: ``size(xy)`` takes a (k, 2) array of points and returns (k,)
            target edge lengths, positive and finite. The mesh is refined in stages, each
            calling ``size`` once on the centroids of the triangles it has (never once per
            triangle), with the bounds never finer than the size asks, until every triangle
            has at most the area of the equilateral triangle of its centroid's size.
        lloyd_iterations : int
            Rounds of Lloyd smoothing afterwards (CGAL's ``lloyd_optimize_mesh_2``, in a fixed
            order: the same input gives the same mesh). Only the points the refinement added
            move; input points and constrained vertices stay where they are.
        max_points : int, optional
            Stop once the mesh has this many points (quickly: a budget below what the bounds
            need gives a coarser mesh, not a slower one). Without it, refinement may add up to
            10 million points, and bounds that need more (estimated before any work from the
            domain's area, and for ``min_angle`` from small angles and narrow gaps between
            constrained edges) are a ValueError naming the bound and the estimate.
            ``refinement_complete`` tells whether the criteria were all met.
        progress : bool or callable, optional
            As for the constructor: ``progress(done, total)``, counting the input's points and
            segments and then the points added, against the size bounds' estimate (for
            ``size``, stage by stage). Ctrl-C stops within a fraction of a second; this mesh
            is left as it was.

        The mesh is the same at every scale: refinement works on the domain scaled by a power
        of two to coordinates near 1 (exactly), so that no squared length or area under- or
        overflows, and a domain scaled by 2**k gives the mesh scaled by 2**k.

        Where CGAL's mesher fails one of its assertions (next to angles of about 1e-200
        radians), refinement stops with a warning and the valid mesh reached before the
        failure is returned, ``refinement_complete`` False.

        The mesh reports ``smallest_angle``; constrained edges are split, never removed, and
        holes and regions are kept (with their attributes; a region seeded with a
        ``max_area`` keeps its triangles below it). When the domain is the whole hull, its
        unconstrained hull edges are constrained first (as Triangle's ``-c``), with
        ``constraint_source`` ``NO_INDEX``.
        """
        built = self._whole()._options
        options = _options(domain=built.domain.name, holes=built.holes)
        _refinement(options, min_angle, max_area, max_edge, lloyd_iterations, max_points)
        given = None
        if triangle_max_area is not None:
            given = _checked_bounds(triangle_max_area, "triangle_max_area", self.nsimplex)
        if size is not None and not callable(size):
            raise TypeError(f"size must be a callable, got {type(size).__name__}")
        if size is not None and given is not None:
            raise TypeError("refine takes size or triangle_max_area, not both")
        budget = options.max_points
        shown = f"{budget} points" if budget is not None else "the point budget"
        _warn_above_guarantee(options.min_angle, shown, stacklevel=3)
        if size is None:
            return self._refined(options, self._field(given), progress, stacklevel=3)
        return _graded(self, options, size, progress)

    def _field(
        self, bounds: NDArray[np.float64] | None, name: str = "triangle_max_area"
    ) -> _core.AreaField | None:
        """The area field over this mesh: ``bounds`` per triangle (NaN: none) and the regions'
        own bounds, the smaller where both; None where no triangle has a bound."""
        regional = self._region_data()[1]
        if bounds is None:
            bounds, name = regional, "regions' max_area"
        elif np.isfinite(regional).any():
            bounds = np.fmin(bounds, regional)
        if not np.isfinite(bounds).any():
            return None
        return _core.AreaField(
            self._points, np.ascontiguousarray(self.simplices), np.nan_to_num(bounds, nan=0.0), name
        )

    def _refined(
        self,
        options: _core.ConstrainedOptions,
        field: _core.AreaField | None,
        progress: ProgressArg,
        stacklevel: int,
    ) -> ConstrainedDelaunay:
        """The pipeline run on this mesh (or its input) with these refinement options."""
        options.area_field = field
        points, segments, sources = self._refine_input()
        with Progress(progress, len(points) + len(segments), "refine", "items") as report:
            result = _core.triangulate_constrained(
                points,
                segments,
                options,
                sources,
                report if report.enabled else None,
                on_main_thread(),
            )
        mesh = object.__new__(ConstrainedDelaunay)
        mesh._init(
            result,
            options,
            (points, segments, sources),
            self._vertex_of_point,
            marks=self._whole()._marks,
        )
        budget = options.max_points
        if budget is None:
            budget = len(points) + _core.MAX_ADDED_POINTS
        if result.refine_failure:
            warnings.warn(
                "refinement stopped where CGAL's mesher failed on a near-degenerate triangle "
                "(the mesh so far is valid; lloyd_iterations were skipped): "
                + result.refine_failure,
                stacklevel=stacklevel,
            )
        elif result.refinement_stalled:
            warnings.warn(
                "refinement stopped short next to a point closer to an edge than doubles can "
                "split (mesher steps that added no point, or triangles whose split point the "
                "doubles cannot place inside the domain); the mesh is valid",
                stacklevel=stacklevel,
            )
        elif not result.refinement_complete:
            warnings.warn(
                f"refinement stopped at the point budget ({budget})", stacklevel=stacklevel
            )
        return mesh

    def _refine_input(self) -> tuple[NDArray[np.float64], IndexArray, IndexArray | None]:
        """What refine() runs the pipeline on: the input (refinement skips conforming), or the
        mesh itself once refined."""
        whole = self._whole()
        if whole._input is not None:
            return whole._input
        return self._points, self.constraint_edges, self._raw_constraint_source()

    # -- Triangle's files ---------------------------------------------------------------------

    @classmethod
    def from_poly(cls, poly: Any, **kwargs: Any) -> ConstrainedDelaunay:
        """The constrained triangulation of a Triangle ``.poly`` file (a path, an open file or
        a :class:`~pydelaunay.PolyFile`), as Triangle's ``-p``: the domain is what the
        segments enclose, minus the holes; the file's markers, attributes and regions come
        along (``mesh.refine(...)`` then plays ``-q``, ``-a`` and ``-A``). ``kwargs`` go to
        the constructor (``conforming``, ``on_intersection``, ``progress``)."""
        from .triangle_files import PolyFile, read_poly

        if not isinstance(poly, PolyFile):
            poly = read_poly(poly)
        attributes = poly.point_attributes if poly.point_attributes.shape[1] else None
        return cls(
            poly.points,
            poly.segments,
            holes=poly.holes,
            domain="enclosed",
            vertex_markers=poly.vertex_markers,
            segment_markers=poly.segment_markers,
            point_attributes=attributes,
            regions=poly.regions,
            **kwargs,
        )

    def write_triangle(self, base: Any, first_index: int = 1, quadratic: bool = False) -> None:
        """Write the mesh as Triangle writes its output: ``base.node`` (points, attributes,
        markers), ``base.ele`` (triangles, their region attribute when ``regions`` were
        given; with ``quadratic``, 6 nodes in Triangle's ``-o2`` order: corners, then the
        midpoints opposite corners 0, 1, 2), ``base.edge`` (every edge, its marker),
        ``base.neigh`` and ``base.poly`` (no points; the boundary and constrained edges with
        their markers, the holes, the regions). Numbered from ``first_index`` (Triangle's
        default 1, or 0 as its ``-z``)."""
        from . import triangle_files as tf

        whole = self._whole()
        if quadratic:
            quad = self.quadratic()
            points, markers, attributes = quad.points, quad.point_markers, quad.point_attributes
            triangles = quad.triangles[:, [0, 1, 2, 4, 5, 3]]
        else:
            points, markers, attributes = self._points, self.point_markers, self.point_attributes
            triangles = self.simplices
        regions = whole._marks.regions
        stem = str(base)
        tf.write_node(f"{stem}.node", points, attributes, markers, first_index)
        tf.write_ele(
            f"{stem}.ele",
            triangles,
            self.triangle_attributes[:, None] if len(regions) else None,
            first_index,
        )
        tf.write_edge(f"{stem}.edge", self.edges, self.edge_markers, first_index)
        tf.write_neigh(f"{stem}.neigh", self.neighbors, first_index)
        facets = self.boundary_edges
        tf.write_poly(
            f"{stem}.poly",
            None,
            facets.edges,
            holes=whole._options.holes,
            regions=regions,
            segment_markers=facets.markers,
            first_index=first_index,
        )

    # -- markers, attributes, provenance (mesh_data) --------------------------------------

    def _provenance(self) -> mesh_data.Provenance:
        return self._cached("provenance", lambda: mesh_data.provenance(self))

    def _edge_table(self) -> mesh_data.EdgeTable:
        return self._cached("edge_table", lambda: mesh_data.edge_table(self))

    def _region_data(self, warn: bool = False) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        return self._cached("regions", lambda: mesh_data.region_attributes(self, warn))

    def _input_triangulation(self) -> ConstrainedDelaunay:
        """The constrained triangulation of the original input over its whole hull: what added
        points' attributes are interpolated on."""
        marks = self._marks
        if (
            self._input is not None
            and self._options.domain == _core.DomainRule.hull
            and (self._options.conforming == _core.Conforming.none)
        ):
            return self
        return self._cached(
            "input_triangulation",
            lambda: ConstrainedDelaunay._built(marks.points, marks.segments, _options()),
        )

    @property
    def point_markers(self) -> IndexArray:
        """Marker of every point (see :mod:`pydelaunay.mesh_data`)."""
        return self._cached("point_markers", lambda: _frozen(mesh_data.point_markers(self)))

    @property
    def point_attributes(self) -> NDArray[np.float64]:
        """Attributes of every point, shape (npoints, a): the input's, interpolated linearly
        to the added points."""
        return self._cached("point_attributes", lambda: _frozen(mesh_data.point_attributes(self)))

    @property
    def point_kind(self) -> NDArray[np.int8]:
        """:class:`pydelaunay.PointKind` of every point."""
        return self._provenance().kind

    @property
    def point_segment(self) -> IndexArray:
        """The input segment each added point lies on (the lowest at a crossing);
        ``NO_INDEX`` for input points and points on no segment."""
        return self._provenance().segment

    @property
    def point_parameter(self) -> NDArray[np.float64]:
        """Where each point lies along ``point_segment``: 0 at its first end, 1 at its second
        (NaN where ``point_segment`` is ``NO_INDEX``)."""
        return self._provenance().parameter

    @property
    def edges(self) -> IndexArray:
        """Every edge of the mesh once, lower index first (in the order of the triangles)."""
        return _frozen(self._edge_table().edges)

    @property
    def edge_markers(self) -> IndexArray:
        """Marker of each of ``edges`` (see :mod:`pydelaunay.mesh_data`)."""
        return self._cached("edge_markers", lambda: _frozen(mesh_data.edge_markers(self)))

    @property
    def boundary_edges(self) -> mesh_data.BoundaryEdges:
        """The domain's boundary and constrained edges (:class:`~pydelaunay.BoundaryEdges`)."""
        return self._cached("boundary_edges", lambda: mesh_data.boundary_edges(self))

    @property
    def triangle_attributes(self) -> NDArray[np.float64]:
        """The ``regions`` attribute of each triangle (0 where no seed marks its region)."""
        return _frozen(self._region_data()[0])

    @property
    def radius_edge_ratio(self) -> NDArray[np.float64]:
        """Circumradius over shortest edge of each triangle (1/sqrt(3) when equilateral; a
        smallest angle a gives 1 / (2 sin a))."""
        return mesh_data.radius_edge_ratio(self._points, self.simplices)

    def quadratic(self) -> mesh_data.QuadraticMesh:
        """The 6-node (second-order) mesh: a midside node on every edge, markers carried
        (:class:`~pydelaunay.QuadraticMesh`, Triangle's ``-o2``)."""
        return self._cached("quadratic", lambda: mesh_data.quadratic(self))

    def to_meshio(self, quadratic: bool = False, cell_sets: bool = False) -> Any:
        """A ``meshio.Mesh`` (needs the ``[io]`` extra) of the triangles (``triangle6`` when
        ``quadratic``) and the boundary edges as ``line`` cells (``line3``), with Gmsh's
        ``gmsh:physical`` (triangle attributes, edge markers) and ``gmsh:geometrical``
        (regions, input segments) cell data and the point markers and attributes; with
        ``cell_sets``, sets named ``"boundary:<marker>"`` and ``"region:<attribute>"`` too
        (scikit-fem's ``MeshTri.from_meshio`` makes them ``mesh.boundaries``). See
        :mod:`pydelaunay.mesh_files`."""
        from .mesh_files import to_meshio

        return to_meshio(self, quadratic, cell_sets)

    def to_pyvista(self, quadratic: bool = False) -> Any:
        """A ``pyvista.UnstructuredGrid`` (the ``[pyvista]`` extra) of :meth:`to_meshio`'s
        cells and data, for VTK's viewers: ``mesh.to_pyvista().plot(scalars="gmsh:physical")``."""
        from .mesh_files import to_pyvista

        return to_pyvista(self, quadratic)

    def plot(self, ax: Any = None, **kwargs: Any) -> Any:
        """Draw the mesh with its constrained edges emphasised (matplotlib)."""
        from .plotting import plot_constrained

        return plot_constrained(self, ax=ax, **kwargs)


def _check_seeds(
    points: NDArray[np.float64],
    segments: IndexArray,
    seeds: NDArray[np.float64],
    name: str = "holes",
) -> None:
    """ValueError for the first hole (or region) seed that lies exactly on a segment: it would
    mean the region on one side of the segment or the other, as point location happens to go."""
    if not len(seeds) or not len(segments):
        return
    verb = "removes" if name == "holes" else "marks"
    a, b = points[segments[:, 0]], points[segments[:, 1]]
    lo, hi = np.minimum(a, b), np.maximum(a, b)
    step = max(1, (1 << 22) // len(segments))  # seeds per chunk: bounded temporaries
    for first in range(0, len(seeds), step):
        chunk = seeds[first : first + step, None, :]
        seed, seg = np.nonzero(((chunk >= lo) & (chunk <= hi)).all(axis=2))
        if not len(seed):
            continue
        on = np.flatnonzero(
            _core.orient2d(a[seg], b[seg], np.ascontiguousarray(chunk[seed, 0])) == 0
        )
        if len(on):
            k, j = first + int(seed[on[0]]), int(seg[on[0]])
            x, y = (float(v) for v in seeds[k])
            raise ValueError(
                f"{name}[{k}] at ({x!r}, {y!r}) lies on segment {j}: a seed must lie inside the "
                f"region it {verb}, not on a constraint (which side it {verb} is undefined)"
            )


class _GivenArrays(ConstrainedDelaunay):
    """A :class:`ConstrainedDelaunay` from ``_from_arrays``: the given arrays, and the rest
    from the rebuilt triangulation (deterministically the same one), made once."""

    _given: tuple[IndexArray, NDArray[np.bool_]]
    _rebuild: Callable[[], ConstrainedDelaunay]
    _lock: threading.Lock
    _rebuilt: ConstrainedDelaunay | None

    def _whole(self) -> ConstrainedDelaunay:
        with self._lock:
            if self._rebuilt is None:
                rebuilt = self._rebuild()
                # The same triangulation, unless the arrays were not made from this input (a
                # tampered pickle): then its pieces and regions would not fit them.
                if not (
                    np.array_equal(rebuilt._points, self._points)
                    and np.array_equal(rebuilt.simplices, self.simplices)
                ):
                    raise ValueError(
                        "the mesh's arrays are not the triangulation of its input points and "
                        "segments (a tampered state?)"
                    )
                self._rebuilt = rebuilt
            return self._rebuilt

    @property
    def neighbors(self) -> IndexArray:
        return self._given[0]

    @property
    def is_constrained(self) -> NDArray[np.bool_]:
        return self._given[1]

    def _face_arrays(self) -> _core.CdtFaceArrays:
        return self._whole()._face_arrays()

    def _constraint_pieces(self) -> _core.CdtPieces:
        return self._whole()._constraint_pieces()

    def __reduce__(self) -> tuple[Any, ...]:
        # Unpickled as the plain class: its state rebuilds a whole one.
        return (object.__new__, (ConstrainedDelaunay,), self.__getstate__())

    def __copy__(self) -> ConstrainedDelaunay:
        self._whole()
        clone = object.__new__(type(self))
        clone.__dict__.update(self.__dict__)
        clone._lock = threading.Lock()
        return clone


def _check_refine_args(
    min_angle: Any,
    max_area: Any,
    max_edge: Any,
    lloyd_iterations: Any = 0,
    max_points: Any = None,
) -> tuple[float, float | None, float | None, int, int | None]:
    """The refinement arguments, each checked (type and range) by its kind's validator."""
    angle = as_real(min_angle, "min_angle")
    if not 0 < angle < 60:
        raise ValueError(f"min_angle must be in (0, 60) degrees, got {min_angle}")
    area, edge = as_bound(max_area, "max_area"), as_bound(max_edge, "max_edge")
    iterations = as_count(lloyd_iterations, "lloyd_iterations", maximum=2**31 - 1)
    points = None if max_points is None else as_count(max_points, "max_points")
    return angle, area, edge, iterations, points


def _warn_above_guarantee(min_angle: float, budget: str, stacklevel: int) -> None:
    if min_angle > GUARANTEED_MIN_ANGLE:
        warnings.warn(
            f"min_angle={min_angle} is above {GUARANTEED_MIN_ANGLE:.2f} degrees, where the "
            f"mesher may not terminate: refinement stops at {budget}",
            stacklevel=stacklevel,
        )


#: A sizing function's background mesh is this many times coarser (in area) than the sizes: a
#: coarser one costs fewer lattice tiles, and its bounds (the smallest size at each triangle's
#: centroid and corners) refine a little finer than asked (measured: +13% triangles at 1024).
_BACKGROUND_COARSENESS = 1024.0
#: At most this many rounds (a call of the sizing function each) refine its background.
_MAX_SIZE_ROUNDS = 32
#: Area of the equilateral triangle of unit side: a size h asks for area at most this * h**2.
_EQUILATERAL = math.sqrt(3) / 4


def _checked_bounds(x: Any, name: str, m: int) -> NDArray[np.float64]:
    """(m,) area bounds: positive and finite, or NaN for none."""
    raw = np.asarray(x)
    if raw.dtype.kind not in "iuf" or raw.dtype.kind == "b":
        raise TypeError(f"{name} must hold real numbers, got {raw.dtype} values")
    if raw.shape != (m,):
        raise ValueError(f"{name} must have shape ({m},), one per triangle, got shape {raw.shape}")
    bounds = np.ascontiguousarray(raw, dtype=np.float64)
    bad = ~np.isnan(bounds) & ~(np.isfinite(bounds) & (bounds > 0))
    if bad.any():
        row = int(np.flatnonzero(bad)[0])
        raise ValueError(
            f"{name} must be positive and finite (or NaN: no bound), got {bounds[row]} at row {row}"
        )
    return bounds


def _size_areas(
    size: Callable[[NDArray[np.float64]], Any], where: NDArray[np.float64]
) -> NDArray[np.float64]:
    """The area ``size`` allows at each of these points (one call)."""
    h = np.asarray(size(where))
    if h.shape != (len(where),):
        raise ValueError(
            f"size must return one length per point, shape ({len(where)},), got shape {h.shape}"
        )
    if h.dtype.kind not in "iuf" or h.dtype.kind == "b":
        raise TypeError(f"size must return real numbers, got {h.dtype} values")
    h = h.astype(np.float64)
    bad = ~(np.isfinite(h) & (h > 0))
    if bad.any():
        k = int(np.flatnonzero(bad)[0])
        x, y = (float(v) for v in where[k])
        raise ValueError(f"size must return positive, finite lengths: got {h[k]} at ({x!r}, {y!r})")
    out: NDArray[np.float64] = _EQUILATERAL * h * h
    return out


def _background_bounds(
    size: Callable[[NDArray[np.float64]], Any], mesh: ConstrainedDelaunay
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Per triangle of ``mesh``, the area ``size`` allows at its centroid, and the smallest
    it allows at its centroid and its corners (one call)."""
    m = mesh.nsimplex
    where = np.concatenate([mesh.points[mesh.simplices].mean(axis=1), mesh.points])
    areas = _size_areas(size, where)
    at_corners = areas[m:][mesh.simplices].min(axis=1)
    return areas[:m], np.minimum(areas[:m], at_corners)


def _graded(
    start: ConstrainedDelaunay,
    options: _core.ConstrainedOptions,
    size: Callable[[NDArray[np.float64]], Any],
    progress: ProgressArg,
) -> ConstrainedDelaunay:
    """Refinement to a sizing function. A background mesh is refined until each of its
    triangles is at most _BACKGROUND_COARSENESS times the area ``size`` allows there (cheap:
    that many times fewer triangles); its triangles, each bounded by the smallest area the
    size allows at its centroid and corners, are the area field of one refinement of ``start``
    (a graded lattice, then the mesher). A last round mends any triangle still above the size
    at its own centroid."""
    background = start
    for _ in range(_MAX_SIZE_ROUNDS):
        # A background triangle is fine enough when it is at most _BACKGROUND_COARSENESS
        # times its centroid's size and the size varies little over it (its corners allow at
        # least half its centroid's area); else it is split (finer than needed costs a few
        # background triangles, never final ones).
        centroid, bounds = _background_bounds(size, background)
        areas = background.areas
        unresolved = bounds < centroid / 2
        if ((areas <= _BACKGROUND_COARSENESS * centroid) & ~unresolved).all():
            break
        # Under the final refinement's point budget, and at an angle refinement ends at: the
        # background's points are not the mesh's (above the guarantee, or with no budget, a
        # background refinement ran for ever).
        staged = _options(domain=options.domain.name, holes=options.holes)
        _refinement(
            staged, min(options.min_angle, GUARANTEED_MIN_ANGLE), None, None, 0, options.max_points
        )
        wanted = np.where(unresolved, areas / 4, _BACKGROUND_COARSENESS * centroid)
        background = background._refined(staged, background._field(wanted, "size"), False, 4)
    mesh = start._refined(_options_copy(options), background._field(bounds, "size"), progress, 4)
    if not mesh.refinement_complete:
        return mesh
    own = _size_areas(size, mesh.points[mesh.simplices].mean(axis=1))
    if (mesh.areas <= own).all():
        return mesh
    return mesh._refined(_options_copy(options), mesh._field(own, "size"), progress, 4)


def _options_copy(options: _core.ConstrainedOptions) -> _core.ConstrainedOptions:
    """The refinement options again (each stage's mesh keeps its own, for pickling)."""
    state = _options_state(options)
    return _options_from_state(state)


def triangulate_polygon(
    exterior: Any, holes: Sequence[Any] = (), *, ring_markers: Any = None, **kwargs: Any
) -> ConstrainedDelaunay:
    """Constrained Delaunay triangulation of a polygon with holes.

    Parameters
    ----------
    exterior : array_like (k, 2), or a shapely Polygon / MultiPolygon
        The outer ring (closed or not). A shapely geometry brings its own holes.
    holes : sequence of array_like (k, 2)
        Inner rings.
    ring_markers : array_like of int, optional
        A marker per ring, given to its segments (``segment_markers``): ring 0 is the exterior,
        then the holes in order (for a MultiPolygon, part by part: each part's exterior, then
        its holes). By default ring k gets marker k + 1, so the exterior's edges carry 1 and
        each hole's its own number.
    **kwargs
        Passed to :class:`ConstrainedDelaunay` (``conforming``, ``on_intersection``,
        ``vertex_markers``, ``point_attributes``, ``regions``, ``progress``).

    The domain is the polygon minus its holes. The rings must make a valid polygon as far as
    its area goes (OGC, as shapely's ``is_valid``; decided exactly): rings that cross each
    other or share an edge or a piece of one (a ring given twice) are an
    :class:`IntersectingConstraintsError`, whatever ``on_intersection`` says, and a hole not
    inside the exterior or inside another hole a ValueError; each message names the rings and
    where. Rings may touch at points where they do not cross. An island in a hole is a part
    of a shapely MultiPolygon (or use ``ConstrainedDelaunay(..., domain="nesting")``).

    Examples
    --------
    >>> import pydelaunay as pdl
    >>> square = [[0, 0], [3, 0], [3, 3], [0, 3]]
    >>> cdt = pdl.triangulate_polygon(square, holes=[[[1, 1], [2, 1], [2, 2], [1, 2]]])
    >>> round(float(cdt.areas.sum()), 12)
    8.0
    """
    points, segments, ring, rings = polygon_input(exterior, holes)
    if "segment_markers" in kwargs:
        raise TypeError(
            "triangulate_polygon takes ring_markers (one per ring), not segment_markers"
        )
    if ring_markers is None:
        markers = np.arange(1, rings + 1, dtype=np.int32)
    else:
        markers = as_markers(ring_markers, "ring_markers", rings)
    return ConstrainedDelaunay(
        points, segments, domain="nesting", segment_markers=markers[ring], **kwargs
    )


_OPTION_FIELDS = ("min_angle", "max_area", "max_edge", "max_points", "lloyd_iterations")


def _options_state(options: _core.ConstrainedOptions) -> dict[str, Any]:
    """The options as plain values (the public spellings of the choices), to pickle."""
    state: dict[str, Any] = {name: getattr(options, name) for name in _OPTION_FIELDS}
    state.update(
        domain=options.domain.name,
        conforming=next(k for k, v in _CONFORMING.items() if v == options.conforming),
        on_intersection=next(
            k for k, v in _ON_INTERSECTION.items() if v == options.on_intersection
        ),
        holes=options.holes,
        refine=options.refine,
    )
    field = options.area_field
    state["area_field"] = None
    if field is not None:
        state["area_field"] = {
            "points": field.points,
            "triangles": field.triangles,
            "max_area": field.max_area,
            "name": field.name,
        }
    return state


def _options_from_state(state: Any) -> _core.ConstrainedOptions:
    """The options of a pickled state, each checked as the public arguments are."""

    def field(name: str) -> Any:
        return state_field(state, name)

    options = _options(
        domain=field("domain"),
        conforming=field("conforming"),
        on_intersection=field("on_intersection"),
        holes=as_points(field("holes"), "holes"),
    )
    refine = field("refine")
    if not isinstance(refine, (bool, np.bool_)):
        raise TypeError(f"refine must be a bool, got {type(refine).__name__}")
    if refine:
        bounds = {}
        for name in ("min_angle", "max_area", "max_edge"):
            value = field(name)
            if isinstance(value, bool) or not isinstance(value, (int, float, np.number)):
                raise TypeError(f"{name} must be a number, got {type(value).__name__}")
            bounds[name] = float(value)
        max_points = field("max_points")
        _refinement(
            options,
            bounds["min_angle"],
            bounds["max_area"] if bounds["max_area"] != 0 else None,
            bounds["max_edge"] if bounds["max_edge"] != 0 else None,
            as_int(field("lloyd_iterations"), "lloyd_iterations"),
            None if max_points is None else as_int(max_points, "max_points"),
        )
        options.area_field = _area_field_from_state(state.get("area_field"))
    return options


def _area_field_from_state(state: Any) -> _core.AreaField | None:
    """A pickled area field, checked as the public bounds are (0 there means no bound)."""
    if state is None:
        return None
    if not isinstance(state, dict):
        raise TypeError(f"area_field must be a dict, got {type(state).__name__}")
    points = as_points(state_field(state, "points"), "area_field points")
    triangles = as_index_array(
        state_field(state, "triangles"), "area_field triangles", 3, 0, len(points)
    )
    bounds = np.asarray(state_field(state, "max_area"))
    name = state_field(state, "name")
    if not isinstance(name, str):
        raise TypeError(f"area_field name must be a str, got {type(name).__name__}")
    bounds = _checked_bounds(
        np.where(bounds == 0, np.nan, bounds), "area_field max_area", len(triangles)
    )
    return _core.AreaField(points, triangles, np.nan_to_num(bounds, nan=0.0), name)


def _unmarked_input(
    points: NDArray[np.float64], segments: IndexArray, sources: IndexArray | None, n: int
) -> mesh_data.MeshInput:
    """The input of a mesh pickled before its state held it (no markers, attributes or
    regions): an unrefined mesh's own points and segments; for a refined one, its first ``n``
    points (the input's) and each input segment as the two input points that end the chain of
    its pieces (lower index first: the direction of ``point_parameter`` is not kept)."""
    if sources is None:
        return mesh_data.MeshInput.checked(points, segments)
    count = int(sources.max(initial=-1)) + 1
    mine = sources >= 0
    ends = np.stack([np.repeat(sources[mine], 2), segments[mine].reshape(-1)], axis=1)
    pairs, times = np.unique(ends, axis=0, return_counts=True)
    odd = pairs[(times % 2 == 1) & (pairs[:, 1] < n)]  # (sorted by segment, then point)
    per_segment = np.bincount(odd[:, 0], minlength=count)
    if (per_segment != 2).any():
        j = int(np.argmax(per_segment != 2))
        raise ValueError(
            f"a refined mesh pickled without its input (marks): segment {j}'s pieces do not "
            "run between two input points, so the input cannot be recovered"
        )
    original = odd[:, 1].reshape(count, 2).astype(np.int32)
    return mesh_data.MeshInput.checked(np.ascontiguousarray(points[:n]), original)


def _checked_vertex_of_point(x: Any, points: NDArray[np.float64]) -> IndexArray:
    """A pickled ``vertex_of_point``: for each of the first input points, an index no higher of a
    point with the same coordinates, itself kept."""
    v = as_index_array(x, "vertex_of_point", None)
    if len(v) > len(points):
        raise ValueError(f"vertex_of_point has {len(v)} entries, for {len(points)} points")
    v = as_index_array(v, "vertex_of_point", None, high=np.arange(1, len(v) + 1))
    bad = (v[v] != v) | (points[v] != points[: len(v)]).any(axis=1)
    if bad.any():
        row = int(np.argmax(bad))
        raise ValueError(
            f"vertex_of_point at row {row} ({v[row]}) is not a kept point with the same coordinates"
        )
    return _frozen(v)
