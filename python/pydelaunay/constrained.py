"""`ConstrainedDelaunay`: constrained Delaunay triangulations, polygon domains, quality meshes."""

from __future__ import annotations

import math
import warnings
from collections.abc import Sequence
from typing import Any, Literal

import numpy as np
from numpy.typing import NDArray

from . import _core
from ._arrays import IndexArray, _frozen, _query_points, triangle_areas
from ._validation import as_points, as_segments

__all__ = ["ConstrainedDelaunay", "IntersectingConstraintsError", "triangulate_polygon"]

Domain = Literal["hull", "enclosed", "nesting"]

#: Beyond this smallest angle CGAL's mesher is not guaranteed to terminate (arcsin(1/(2*sqrt 2))).
GUARANTEED_MIN_ANGLE = math.degrees(math.asin(1 / (2 * math.sqrt(2))))


class IntersectingConstraintsError(ValueError):
    """Two input segments cross or overlap, and ``on_intersection="raise"`` was asked for."""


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
        enclose it, is removed from the domain. A seed outside the domain warns.
    conforming : {None, "delaunay", "gabriel"}
        Split constrained edges at their midpoints until every one is a Delaunay (or Gabriel)
        edge: no vertex of a neighbouring triangle strictly inside the circumcircle (or the
        diametral circle). Warns where doubles cannot split an edge any further.
    domain : {"hull", "enclosed", "nesting"}, optional
        Which triangles make the domain. "hull": the whole convex hull. "enclosed": what the
        segments enclose, as Triangle's ``-p`` (triangles reachable from outside the hull
        without crossing a segment are removed). "nesting": the odd nesting levels between
        closed rings, as in CGAL's polygon example (a polygon minus its holes). The default is
        "enclosed" when hole seeds are given and "hull" otherwise.
    on_intersection : {"split", "raise"}
        "raise" makes crossing or overlapping segments an :class:`IntersectingConstraintsError`.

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
        The input segment each piece came from (the lowest, where segments overlap); -1 for
        the hull edges that :meth:`refine` constrains when the domain is the whole hull.
    region : ndarray of int32, shape (m,)
        The connected region between constraints that each triangle lies in.
    vertex_of_point : ndarray of int32, shape (n,)
        As for :class:`pydelaunay.Delaunay`: duplicates map to the lowest equal index.
    points_outside_domain : ndarray of int32
        Input points (kept ones) that are in no triangle of the domain.
    refinement_complete : bool
        For a mesh from :meth:`refine`: whether every criterion was met within the budget.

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
    ) -> None:
        pts = as_points(points)
        segs = as_segments(segments, pts)
        seeds = as_points([] if holes is None else holes, "holes")
        if conforming not in (None, "delaunay", "gabriel"):
            raise ValueError(
                f"conforming must be None, 'delaunay' or 'gabriel', not {conforming!r}"
            )
        if on_intersection not in ("split", "raise"):
            raise ValueError(f"on_intersection must be 'split' or 'raise', not {on_intersection!r}")
        rule = domain or ("enclosed" if len(seeds) else "hull")
        core = _core.ConstrainedCore()
        vertex_of_point = core.build(pts, segs)
        if on_intersection == "raise":
            _raise_on_crossings(core.crossings())
        # refine() starts from the unconformed triangulation: its meshes conform anyway (the
        # mesher leaves no constrained edge encroached), and CGAL 5.5's mesher can crash on
        # split points rounded off their edge.
        self._unconformed = core.copy() if conforming is not None else None
        if conforming is not None:
            # Midpoint splitting cascades forever at small input angles: bound it.
            budget = 10 * (len(pts) + len(segs)) + 1000
            if not core.make_conforming(conforming == "gabriel", budget):
                warnings.warn(
                    f"conforming={conforming!r}: some constrained edges could not be split "
                    f"further (doubles ran out, or {budget} points were reached)",
                    stacklevel=2,
                )
        useless = core.mark_domain(rule, seeds)
        if self._unconformed is not None:
            self._unconformed.mark_domain(rule, seeds)
        if useless:
            warnings.warn(
                f"holes: seed(s) {useless} lie outside the domain and remove nothing",
                stacklevel=2,
            )
        self._init(core, pts, vertex_of_point, rule, seeds)
        if len(self.points_outside_domain):
            warnings.warn(
                f"points: {len(self.points_outside_domain)} input points lie outside the domain "
                "and are in no triangle (see points_outside_domain)",
                stacklevel=2,
            )

    def _init(
        self,
        core: _core.ConstrainedCore,
        input_points: NDArray[np.float64],
        vertex_of_point: IndexArray,
        rule: str,
        seeds: NDArray[np.float64],
    ) -> None:
        """Read the arrays of a built core. ``input_points`` are the points it was built from."""
        self._core = core
        self._input_points = input_points
        self._rule, self._seeds = rule, seeds
        arrays = core.arrays()  # added_points, simplices, outside
        self._points = _frozen(np.concatenate([input_points, arrays.pop("added_points")]))
        self._vertex_of_point = _frozen(vertex_of_point)
        # neighbors, is_constrained, region and the constraint pieces come when first asked for.
        self._arrays: dict[str, NDArray[Any]] = {k: _frozen(v) for k, v in arrays.items()}
        self.refinement_complete = True
        self.points_outside_domain = self._arrays.pop("outside")

    # -- arrays ---------------------------------------------------------------------------

    def _array(self, name: str) -> NDArray[Any]:
        found = self._arrays.get(name)
        if found is None:
            fresh = (
                self._core.face_arrays()
                if name in ("neighbors", "is_constrained", "region")
                else self._core.constraint_pieces()
            )
            if "is_constrained" in fresh:
                fresh["is_constrained"] = fresh["is_constrained"].view(bool)
            self._arrays.update({k: _frozen(v) for k, v in fresh.items()})
            found = self._arrays[name]
        return found

    @property
    def points(self) -> NDArray[np.float64]:
        return self._points

    @property
    def simplices(self) -> IndexArray:
        return self._arrays["simplices"]

    @property
    def neighbors(self) -> IndexArray:
        return self._array("neighbors")

    @property
    def is_constrained(self) -> NDArray[np.bool_]:
        return self._array("is_constrained")

    @property
    def constraint_edges(self) -> IndexArray:
        return self._array("constraint_edges")

    @property
    def constraint_source(self) -> IndexArray:
        return self._array("constraint_source")

    @property
    def region(self) -> IndexArray:
        return self._array("region")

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
        p = self._points[self.simplices]
        out = np.empty((len(p), 3))
        for i in range(3):
            u = p[:, (i + 1) % 3] - p[:, i]
            v = p[:, (i + 2) % 3] - p[:, i]
            cross = u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0]
            out[:, i] = np.degrees(np.arctan2(np.abs(cross), (u * v).sum(axis=1)))
        return out

    @property
    def smallest_angle(self) -> float:
        """The smallest interior angle of the mesh, in degrees (nan without triangles)."""
        return float(self.angles.min()) if self.nsimplex else math.nan

    # -- pickling and copying -------------------------------------------------------------

    def __getstate__(self) -> dict[str, Any]:
        # A constrained Delaunay triangulation is fixed by its points and constrained edges
        # (up to the diagonals of cocircular points), so those rebuild it: row numbering may
        # differ, everything else is the same.
        return {
            "points": self._points,
            "constraint_edges": self.constraint_edges,
            "constraint_source": self.constraint_source,
            "vertex_of_point": self._vertex_of_point,
            "rule": self._rule,
            "seeds": self._seeds,
            "refinement_complete": self.refinement_complete,
        }

    def __setstate__(self, state: dict[str, Any]) -> None:
        points = np.ascontiguousarray(state["points"])
        core = _core.ConstrainedCore()
        core.build(
            points,
            np.ascontiguousarray(state["constraint_edges"]),
            np.ascontiguousarray(state["constraint_source"]),
        )
        core.mark_domain(state["rule"], state["seeds"])
        self._unconformed = None
        self._init(core, points, state["vertex_of_point"], state["rule"], state["seeds"])
        self.refinement_complete = state["refinement_complete"]

    def __copy__(self) -> ConstrainedDelaunay:
        clone = object.__new__(ConstrainedDelaunay)
        clone.__dict__.update(self.__dict__)
        clone._arrays = dict(self._arrays)
        clone._core = self._core.copy()
        clone._unconformed = self._unconformed and self._unconformed.copy()
        return clone

    def __deepcopy__(self, memo: dict[int, Any]) -> ConstrainedDelaunay:
        # The arrays are read-only and never modified, so sharing them is safe.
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
        found: IndexArray = self._core.find_simplex(flat)
        return found.reshape(shape)

    def refine(
        self,
        min_angle: float = 20.0,
        max_area: float | None = None,
        max_edge: float | None = None,
        *,
        lloyd_iterations: int = 0,
        max_points: int | None = None,
    ) -> ConstrainedDelaunay:
        """A quality mesh of the domain: a new ConstrainedDelaunay (CGAL's Delaunay_mesher_2).

        Parameters
        ----------
        min_angle : float
            Smallest angle wanted, in degrees. CGAL guarantees termination up to about 20.7°
            (``GUARANTEED_MIN_ANGLE``); larger angles are attempted with a warning, and the
            point budget ``max_points`` bounds the work. The guarantee assumes input corners
            of at least 60°: next to sharper corners of the input, smaller angles remain.
        max_area, max_edge : float, optional
            Upper bounds on triangle area and edge length.
        lloyd_iterations : int
            Rounds of Lloyd smoothing afterwards (CGAL's ``lloyd_optimize_mesh_2``).
        max_points : int, optional
            Stop once the mesh has this many points (default: 10 million more than now).
            ``refinement_complete`` tells whether the criteria were all met.

        Where CGAL's mesher fails one of its assertions (next to angles of about 1e-200
        radians), refinement stops with a warning and the valid mesh reached before the
        failure is returned, ``refinement_complete`` False.

        The mesh reports ``smallest_angle``; constrained edges are split, never removed, and
        holes and regions are kept. When the domain is the whole hull, its unconstrained hull
        edges are constrained first (as Triangle's ``-c``), with ``constraint_source`` -1.
        """
        _check_refine_args(min_angle, max_area, max_edge, lloyd_iterations, max_points)
        budget = self.npoints + 10_000_000 if max_points is None else int(max_points)
        _warn_above_guarantee(min_angle, f"{budget} points", stacklevel=3)
        core, done, failure = (self._unconformed or self._core).refined(
            min_angle, max_area or 0.0, max_edge or 0.0, budget, lloyd_iterations
        )
        mesh = object.__new__(ConstrainedDelaunay)
        mesh._unconformed = None
        mesh._init(core, self._input_points, self._vertex_of_point, self._rule, self._seeds)
        mesh.refinement_complete = done
        if failure:
            warnings.warn(
                "refinement stopped where CGAL's mesher failed on a near-degenerate triangle "
                f"(the mesh so far is valid; lloyd_iterations were skipped): {failure}",
                stacklevel=2,
            )
        elif not done:
            warnings.warn(f"refinement stopped at the point budget ({budget})", stacklevel=2)
        return mesh

    def plot(self, ax: Any = None, **kwargs: Any) -> Any:
        """Draw the mesh with its constrained edges emphasised (matplotlib)."""
        from .plotting import plot_constrained

        return plot_constrained(self, ax=ax, **kwargs)


def _check_refine_args(
    min_angle: float,
    max_area: float | None,
    max_edge: float | None,
    lloyd_iterations: int = 0,
    max_points: int | None = None,
) -> None:
    if not 0 < min_angle < 60:
        raise ValueError(f"min_angle must be in (0, 60) degrees, got {min_angle}")
    for name, bound in (("max_area", max_area), ("max_edge", max_edge)):
        if bound is not None and not (math.isfinite(bound) and bound > 0):
            raise ValueError(f"{name} must be a positive finite number, got {bound}")
    if lloyd_iterations < 0:
        raise ValueError(f"lloyd_iterations must be >= 0, got {lloyd_iterations}")
    if max_points is not None and max_points < 0:
        raise ValueError(f"max_points must be >= 0, got {max_points}")


def _warn_above_guarantee(min_angle: float, budget: str, stacklevel: int) -> None:
    if min_angle > GUARANTEED_MIN_ANGLE:
        warnings.warn(
            f"min_angle={min_angle} is above {GUARANTEED_MIN_ANGLE:.2f} degrees, where CGAL's "
            f"mesher may not terminate: refinement stops at {budget}",
            stacklevel=stacklevel,
        )


def _raise_on_crossings(crossings: list[tuple[int, int, float, float]]) -> None:
    if crossings:
        a, b, x, y = crossings[0]
        more = f" (and {len(crossings) - 1} more)" if len(crossings) > 1 else ""
        raise IntersectingConstraintsError(
            f"segments {a} and {b} cross or overlap at ({x!r}, {y!r}){more}"
        )


def _rings_of(exterior: Any, holes: Sequence[Any]) -> list[tuple[str, Any]]:
    """(name, ring) for every ring, from arrays or a shapely Polygon / MultiPolygon."""
    geoms = getattr(exterior, "geoms", None)
    if hasattr(exterior, "exterior") or geoms is not None:
        polygons = list(geoms) if geoms is not None else [exterior]
        rings: list[tuple[str, Any]] = []
        for k, poly in enumerate(polygons):
            rings.append((f"polygon {k} exterior", np.asarray(poly.exterior.coords)))
            rings += [
                (f"polygon {k} hole {h}", np.asarray(r.coords))
                for h, r in enumerate(poly.interiors)
            ]
        return rings + [(f"holes[{h}]", r) for h, r in enumerate(holes)]
    return [("exterior", exterior)] + [(f"holes[{h}]", r) for h, r in enumerate(holes)]


def triangulate_polygon(
    exterior: Any, holes: Sequence[Any] = (), **kwargs: Any
) -> ConstrainedDelaunay:
    """Constrained Delaunay triangulation of a polygon with holes.

    Parameters
    ----------
    exterior : array_like (k, 2), or a shapely Polygon / MultiPolygon
        The outer ring (closed or not). A shapely geometry brings its own holes.
    holes : sequence of array_like (k, 2)
        Inner rings.
    **kwargs
        Passed to :class:`ConstrainedDelaunay` (``conforming``, ``on_intersection``).

    The domain is the odd nesting levels of the rings: the polygon minus its holes (and an
    island inside a hole is in again).

    Examples
    --------
    >>> import pydelaunay as pdl
    >>> square = [[0, 0], [3, 0], [3, 3], [0, 3]]
    >>> cdt = pdl.triangulate_polygon(square, holes=[[[1, 1], [2, 1], [2, 2], [1, 2]]])
    >>> round(float(cdt.areas.sum()), 12)
    8.0
    """
    points, segments = _polygon_input(exterior, holes)
    return ConstrainedDelaunay(points, segments, domain="nesting", **kwargs)


def polygon_domain(polygon: Any, name: str) -> ConstrainedDelaunay:
    """``polygon`` triangulated as a region, for the functions that take one (Voronoi cells'
    ``clip``, the largest empty circle's ``within``).

    ``polygon`` is a shapely Polygon or MultiPolygon, one ring (k, 2), or a sequence of rings:
    the exterior, then holes; the region is their odd nesting levels. Rings that cross raise
    :class:`IntersectingConstraintsError` (decided exactly), anything else that is no polygon
    ValueError; both messages name the argument ``name``.
    """
    holes: list[Any] = []
    if hasattr(polygon, "geom_type"):
        exterior = polygon
    else:
        try:
            one_ring = np.ndim(polygon) == 2
        except ValueError:  # rings of different lengths
            one_ring = False
        exterior, holes = (polygon, holes) if one_ring else (polygon[0], list(polygon[1:]))
    try:
        return triangulate_polygon(exterior, holes, on_intersection="raise")
    except IntersectingConstraintsError as exc:
        raise IntersectingConstraintsError(f"{name} must not intersect itself: {exc}") from None
    except (ValueError, TypeError, IndexError) as exc:
        raise ValueError(f"{name} is not a valid polygon: {exc}") from None


def _polygon_input(
    exterior: Any, holes: Sequence[Any] = (), prefix: str = ""
) -> tuple[NDArray[np.float64], NDArray[np.int32]]:
    """The points and closing ring segments of a polygon; errors name rings after ``prefix``."""
    points, segments = [], []
    start = 0
    for name, ring in _rings_of(exterior, list(holes)):
        pts = as_points(ring, prefix + name)
        # Repeated consecutive points (a closed ring's last point among them) are one vertex.
        pts = pts[np.any(pts != np.roll(pts, 1, axis=0), axis=1)] if len(pts) > 1 else pts
        if len(np.unique(pts, axis=0)) < 3:
            raise ValueError(f"{prefix}{name} must have at least 3 distinct points, got {len(pts)}")
        k = len(pts)
        idx = np.arange(start, start + k, dtype=np.int32)
        segments.append(np.stack([idx, np.roll(idx, -1)], axis=1))
        points.append(pts)
        start += k
    return np.concatenate(points), np.concatenate(segments)
