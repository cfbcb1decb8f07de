"""`Voronoi`: the Voronoi diagram of a point set, from its Delaunay triangulation, and its cells
clipped to a box or to a polygon with holes."""

from __future__ import annotations

import contextlib
import gc
import math
from collections.abc import Iterator
from fractions import Fraction
from typing import Any

import numpy as np
from numpy.typing import NDArray

from . import _core
from ._arrays import IndexArray, _frozen
from ._polygons import PolygonDomain, box_ring, polygon_domain
from ._progress import Progress, ProgressArg
from ._proximity import Watch, bounds, chunked, scale_factor, scaled
from .delaunay import Delaunay

__all__ = ["Voronoi", "VoronoiCells"]

FloatArray = NDArray[np.float64]


def _unit(v: FloatArray) -> FloatArray:
    """Rows of ``v`` scaled to length 1 (scaled by their largest entry first: no overflow)."""
    if len(v) == 0:
        return v
    v = v / np.abs(v).max(axis=1, keepdims=True)
    unit: FloatArray = v / np.hypot(v[:, 0], v[:, 1])[:, None]
    return unit


def _segment_ids(offsets: IndexArray) -> IndexArray:
    """For ragged rows given by ``offsets``, the row of every value."""
    rows = np.arange(len(offsets) - 1, dtype=np.int32)
    return np.repeat(rows, np.diff(offsets))


@contextlib.contextmanager
def _collector_paused() -> Iterator[None]:
    """Pauses Python's cyclic garbage collector: building a million lists (which hold only ints,
    so no cycles) would otherwise set it off thousands of times, four times the work."""
    enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if enabled:
            gc.enable()


class Voronoi:
    """Voronoi diagram of points in the plane, in the layout of :class:`scipy.spatial.Voronoi`.

    Built from the exact Delaunay triangulation: the Voronoi vertices are the circumcentres of
    the triangles, each ridge is the bisector of a Delaunay edge, and its two vertices are the
    circumcentres of the triangles beside that edge.

    Parameters
    ----------
    points : array_like, shape (n, 2), or Delaunay
        The sites. A :class:`pydelaunay.Delaunay` is used as it is, without triangulating again.

    Attributes
    ----------
    points : ndarray of float64, shape (n, 2)
        The sites, in input order.
    vertices : ndarray of float64, shape (v, 2)
        The Voronoi vertices. Triangles whose four points are exactly cocircular (exact
        in-circle test), as the two halves of every square of a grid, have one circumcentre:
        they make one vertex, and the zero-length ridge between them is dropped, as in Qhull.
    ridge_points : ndarray of int32, shape (r, 2)
        The two sites on either side of each ridge (a Delaunay edge).
    ridge_vertices : ndarray of int32, shape (r, 2)
        The two Voronoi vertices of each ridge; -1 (listed first) for a ray to infinity.
    ridge_directions : ndarray of float64, shape (r, 2)
        For each ray (a ridge with a -1), the unit direction in which it runs from its vertex to
        infinity, away from the points. NaN rows for finite ridges. For collinear sites every
        ridge is a whole line, ``[-1, -1]``, through the midpoint of its two sites in this
        direction (and the opposite one).
    regions : list of list of int
        The Voronoi vertices around each region, counter-clockwise; an unbounded region starts
        with -1, which stands for the part at infinity between its last and first vertex.
    point_region : ndarray of int32, shape (n,)
        The region of each site. An exact duplicate of an earlier site shares its region.
    delaunay : Delaunay
        The triangulation the diagram was built from. The diagram describes it as it was
        then: points inserted into it later are not in the diagram.

    Notes
    -----
    For collinear sites (``delaunay.dimension == 1``) there are no vertices: the ridges are
    parallel lines between consecutive sites, and every region is ``[-1]``. A single distinct
    site has one region ``[-1]``, the whole plane, and no ridges.

    The arrays are computed on first access (``cells`` works from the triangulation and does
    not need them) and are read-only.

    Examples
    --------
    >>> import pydelaunay as pdl
    >>> vor = pdl.Voronoi([[0, 0], [1, 0], [0, 1], [1, 1], [0.5, 0.5]])
    >>> sorted(map(tuple, vor.vertices.tolist()))
    [(0.0, 0.5), (0.5, 0.0), (0.5, 1.0), (1.0, 0.5)]
    >>> len(vor.ridge_points), sorted(vor.regions[vor.point_region[4]])
    (8, [0, 1, 2, 3])
    >>> cells = vor.cells(clip=(0, 0, 1, 1))
    >>> cells.areas.tolist()
    [0.125, 0.125, 0.125, 0.125, 0.5]
    """

    def __init__(self, points: Any) -> None:
        tri = points if isinstance(points, Delaunay) else Delaunay(points)
        self.delaunay = tri
        # What the diagram reads: the triangulation as it is now, whatever insert() does later.
        self._tri = tri._snapshot()
        self._point_region: IndexArray | None = None
        self._built = False
        self._regions: list[list[int]] | None = None
        self._ridge_directions: FloatArray | None = None

    def _build(self) -> None:
        """The diagram's arrays, on first use: cells do not need them."""
        if not self._built:
            tri = self._tri
            if tri.dimension == 2:
                self._init_planar(tri)
            else:
                self._init_linear(tri, tri.vertex_of_point == np.arange(tri.npoints))
            self._built = True

    @property
    def point_region(self) -> IndexArray:
        if self._point_region is None:  # on first use: cells do not need it
            tri = self._tri
            kept = tri.vertex_of_point == np.arange(tri.npoints)
            region_of_kept = np.cumsum(kept, dtype=np.int32) - 1
            self._point_region = _frozen(region_of_kept[tri.vertex_of_point])
        return self._point_region

    @property
    def vertices(self) -> FloatArray:
        self._build()
        return self._vertices

    @property
    def ridge_points(self) -> IndexArray:
        self._build()
        return self._ridge_points

    @property
    def ridge_vertices(self) -> IndexArray:
        self._build()
        return self._ridge_vertices

    def _init_planar(self, tri: Delaunay) -> None:
        topo = _core.voronoi_topology(tri.points, tri.simplices, tri.neighbors)
        self._vertices = _frozen(_exact_where_overflowed(topo.vertices, tri, topo.vertex_triangle))
        self._ridge_points: IndexArray = topo.ridge_points
        self._ridge_vertices: IndexArray = topo.ridge_vertices
        self._region_offsets, self._region_vertices = topo.region_offsets, topo.region_vertices

    def _init_linear(self, tri: Delaunay, kept: NDArray[np.bool_]) -> None:
        """Collinear sites, one site or none: parallel ridges, no vertices."""
        self._vertices = _frozen(np.empty((0, 2)))
        chain = tri.hull_vertices if tri.dimension == 1 else np.empty(0, dtype=np.int32)
        self._ridge_points = _frozen(np.stack([chain[:-1], chain[1:]], axis=1).astype(np.int32))
        self._ridge_vertices = _frozen(np.full((len(chain[1:]), 2), -1, dtype=np.int32))
        self._region_offsets = np.concatenate([[0], np.cumsum(kept)]).astype(np.int32)
        self._region_vertices = np.full(int(kept.sum()), -1, dtype=np.int32)
        self._neighbor_offsets, self._neighbor_indices = tri.vertex_neighbor_vertices

    def __repr__(self) -> str:
        return (
            f"Voronoi(npoints={len(self.points)}, nvertices={len(self.vertices)}, "
            f"nridges={len(self.ridge_points)})"
        )

    @property
    def points(self) -> FloatArray:
        return self._tri.points

    @property
    def ridge_directions(self) -> FloatArray:
        if self._ridge_directions is None:
            self._ridge_directions = _frozen(self._compute_ridge_directions())
        return self._ridge_directions

    def _compute_ridge_directions(self) -> FloatArray:
        """Unit normals of the rays' Delaunay edges: the rays run perpendicular to them."""
        a, b = (self.points[self.ridge_points[:, i]] for i in (0, 1))
        if self._tri.dimension < 2:  # a whole line, either way: the left normal
            return _unit(np.stack([a[:, 1] - b[:, 1], b[:, 0] - a[:, 0]], axis=1))
        directions = np.full((len(self.ridge_points), 2), np.nan)
        ray = self.ridge_vertices[:, 0] < 0
        # The hull edge of a ray runs counter-clockwise around the hull: the outside is on
        # its right.
        a, b = a[ray], b[ray]
        directions[ray] = _unit(np.stack([b[:, 1] - a[:, 1], a[:, 0] - b[:, 0]], axis=1))
        return directions

    @property
    def regions(self) -> list[list[int]]:
        if self._regions is None:
            self._build()
            kept = self._tri.vertices
            with _collector_paused():
                flat = self._region_vertices.tolist()
                bounds = self._region_offsets.tolist()
                self._regions = [flat[bounds[k] : bounds[k + 1]] for k in kept.tolist()]
        return self._regions

    def cells(self, clip: Any, *, progress: ProgressArg = False) -> VoronoiCells:
        """Each site's Voronoi cell intersected with a box or a polygon: finite polygons.

        Parameters
        ----------
        clip : (xmin, ymin, xmax, ymax), ring, sequence of rings, or shapely (Multi)Polygon
            The region to clip to. A box; a ring of shape (k, 2); a sequence of rings, the
            first the exterior and the rest holes; or a shapely Polygon or MultiPolygon. The
            rings must make a valid polygon, as :func:`pydelaunay.triangulate_polygon` checks
            it, and not cross themselves (decided exactly).
        progress : bool or callable, optional
            Report progress: True shows a tqdm bar (a line on stderr without tqdm), a callable
            is called as ``progress(done, total)``, and an exception it raises stops the call.
            ``done`` counts the sites' cells cut to the box; for a polygon, each cell is
            counted twice, once cut to a box around the polygon and once clipped to the
            polygon: ``total`` is n for a box, 2n for a polygon. Ctrl-C stops the call within
            milliseconds from the main thread, with or without it; the diagram stays as it
            was.

        Returns
        -------
        VoronoiCells
            One (possibly empty, possibly multi-part) polygon per site, in input order. An
            exact duplicate of an earlier site gets an empty cell: its area is counted once,
            in the cell of the first site at that place, so the areas sum to the area of
            ``clip``.

        Notes
        -----
        Unbounded cells are clipped exactly: every cell is the clip region cut by the
        bisectors with the site's Delaunay neighbours, with no far-away stand-in for
        infinity. For a polygon, only the cells that its boundary crosses are clipped
        against it; the others are kept whole or dropped by one point-in-domain test.

        Every cell is a valid polygon (OGC, as shapely checks it): the regularized
        intersection, without zero-area spikes or parts. Where the polygon's vertices lie
        exactly on Voronoi edges (sites and polygon on one integer lattice, say), a cell
        pinched at a point comes out as parts touching there, and a hole touching its
        exterior at a point as a hole of that part. Coordinates of clipped corners are
        rounded once or twice; which points coincide, lie on an edge or turn back is decided
        exactly on the rounded coordinates, and points that rounding left within two ulps of
        each other, or of an edge, are taken to meet.

        Examples
        --------
        >>> import pydelaunay as pdl
        >>> vor = pdl.Voronoi([[1, 1], [3, 1]])
        >>> vor.cells(clip=(0, 0, 4, 2)).areas.tolist()
        [4.0, 4.0]
        >>> square = [[0, 0], [4, 0], [4, 2], [0, 2]]
        >>> hole = [[0.5, 0.5], [1.5, 0.5], [1.5, 1.5], [0.5, 1.5]]
        >>> vor.cells(clip=[square, hole]).areas.tolist()
        [3.0, 4.0]
        """
        box = _clip_box(clip)
        n = len(self.points)
        with Progress(
            progress, n if box is not None else 2 * n, "Voronoi.cells", "cells"
        ) as report:
            watch = Watch(report)
            if box is None:
                domain = polygon_domain(clip, "clip")
                return self._domain_cells(domain, *self._scaled(domain.points), watch)
            factor, pts = self._scaled(box)
            rings = self._convex_cells(box * factor, pts, watch)
            return VoronoiCells.from_rings(
                rings.offsets, _unscaled(rings.coords, factor), _unscaled(rings.areas, factor, 2)
            )

    def _scaled(self, region: FloatArray) -> tuple[float, FloatArray]:
        """A factor (a power of two: exact) that brings the sites and ``region`` near 1, so
        that neither the clipping nor the areas under- or overflow, and the sites times it."""
        factor, pts = scaled(self._tri, region)
        with np.errstate(under="ignore"):
            if factor != 1.0 and not np.array_equal(pts / factor, self.points):
                # Scaled down, tiny coordinates would round; as they are, the squared distances
                # of the large ones overflow: no cells in doubles.
                if factor < 2.0**-500:
                    lo = np.abs(self.points[self.points != 0]).min()
                    hi = max(np.abs(region).max(), np.abs(self.points).max())
                    raise ValueError(
                        f"points: coordinates from {lo:.3g} to {hi:.3g} in size span too many "
                        "powers of two for Voronoi cells in doubles (squared distances "
                        "overflow, and scaled, the small ones round)"
                    )
                return 1.0, self.points  # subnormal points would round: as they are
        return factor, pts

    def _convex_cells(self, ring: FloatArray, pts: FloatArray, watch: Watch) -> _core.Cells:
        """Each site's cell within a convex ring, for the sites at ``pts`` (the points, or
        the points scaled)."""
        tri = self._tri
        progress, check = watch.core(), watch.check_interrupts
        if tri.dimension == 2:
            return _core.triangulation_cells(
                pts, tri.simplices, tri.neighbors, ring, progress, check
            )
        self._build()  # collinear sites: no Voronoi vertices to scale
        return _core.convex_cells(
            np.ascontiguousarray(pts),
            self._neighbor_offsets,
            self._neighbor_indices,
            self._region_offsets,
            self._region_vertices,
            np.ascontiguousarray(self.vertices),
            ring,
            progress,
            check,
        )

    def _domain_cells(
        self, cdt: PolygonDomain, factor: float, pts: FloatArray, watch: Watch
    ) -> VoronoiCells:
        j, i = np.nonzero(cdt.neighbors < 0)
        s = cdt.simplices
        # A domain triangle is counter-clockwise, so its boundary edges have the domain on the
        # left.
        edges = np.ascontiguousarray(np.stack([s[j, (i + 1) % 3], s[j, (i + 2) % 3]], axis=1))
        corners = np.ascontiguousarray(cdt.points * factor)
        ends = corners[edges.ravel()]
        # Cells are cut to a box around the domain first; a margin keeps the domain's own
        # extreme edges and corners off the cells' sides, where they would run along them.
        lo, hi = ends.min(axis=0), ends.max(axis=0)
        pad = 0.125 * (hi - lo)
        rings = self._convex_cells(_box_ring(*(lo - pad), *(hi + pad)), pts, watch)
        offsets, coords = rings.offsets, rings.coords
        counts = np.diff(offsets)
        sums = np.stack(
            [np.bincount(_segment_ids(offsets), coords[:, k], len(counts)) for k in (0, 1)],
            axis=1,
        )
        centroids = sums / np.maximum(counts, 1)[:, None]
        inside = chunked(cdt.find_simplex, np.ascontiguousarray(_unscaled(centroids, factor)))
        probe = (inside >= 0).astype(np.uint8)
        parts = _core.clip_cells_to_domain(
            offsets, coords, corners, edges, probe, watch.core(len(counts)), watch.check_interrupts
        )
        return VoronoiCells(
            parts.cell_offsets,
            parts.part_offsets,
            parts.ring_offsets,
            _unscaled(parts.coords, factor),
            _unscaled(parts.areas, factor, 2),
        )

    def plot(self, ax: Any = None, **kwargs: Any) -> Any:
        """Draw the ridges (rays to the edge of the view) and the sites with matplotlib.

        Returns the matplotlib Axes. See :func:`pydelaunay.plotting.plot_voronoi`.
        """
        from .plotting import plot_voronoi

        return plot_voronoi(self, ax=ax, **kwargs)


def _unscaled(a: FloatArray, factor: float, power: int = 1) -> FloatArray:
    """``a`` (lengths, or areas for ``power`` 2) back from units scaled by ``factor``: inf
    where the true value overflows, 0 where it underflows."""
    if factor == 1.0:
        return a
    with np.errstate(over="ignore", under="ignore"):
        for _ in range(power):  # factor**2 itself might overflow
            a = a / factor
    return a


def _exact_circumcenter(corners: FloatArray) -> tuple[float, float]:
    """The circumcentre of a triangle in rational arithmetic, rounded once."""
    (ax, ay), (bx, by), (cx, cy) = ([Fraction(float(v)) for v in row] for row in corners)
    bx, by, cx, cy = bx - ax, by - ay, cx - ax, cy - ay
    det = 2 * (bx * cy - by * cx)
    b2, c2 = bx * bx + by * by, cx * cx + cy * cy
    try:
        return float(ax + (cy * b2 - by * c2) / det), float(ay + (bx * c2 - cx * b2) / det)
    except OverflowError:  # beyond the doubles: it stays at infinity
        return math.inf, math.inf


def _exact_where_overflowed(centers: FloatArray, tri: Delaunay, triangle: IndexArray) -> FloatArray:
    """Circumcentres of triangles too flat for float arithmetic (the determinant rounded to
    zero), computed again exactly. They are few: slivers one ulp off a line. ``triangle`` is
    the triangle of each centre. ``centers`` is the core's read-only view: copied only then."""
    overflowed = np.flatnonzero(~np.isfinite(centers).all(axis=1))
    if len(overflowed) == 0:
        return centers
    centers = centers.copy()
    for k in overflowed:
        centers[k] = _exact_circumcenter(tri.points[tri.simplices[triangle[k]]])
    return centers


def _box_ring(xmin: float, ymin: float, xmax: float, ymax: float) -> FloatArray:
    return np.array([[xmin, ymin], [xmax, ymin], [xmax, ymax], [xmin, ymax]], dtype=np.float64)


_CLIP_FORMS = (
    "clip must be a box (xmin, ymin, xmax, ymax), a ring of shape (k, 2), a sequence of "
    "rings or a shapely (Multi)Polygon"
)


def _clip_box(clip: Any) -> FloatArray | None:
    """The ring of a box ``clip``, None for a polygon; ValueErrors name ``clip``."""
    if hasattr(clip, "geom_type"):
        if clip.geom_type not in ("Polygon", "MultiPolygon"):
            raise ValueError(f"{_CLIP_FORMS}, not a shapely {clip.geom_type}")
        return None
    try:
        box = box_ring(clip)
    except ValueError:
        raw = np.asarray(clip, dtype=np.float64)
        if not np.isfinite(raw).all():
            raise ValueError(f"clip has a non-finite bound: {raw.tolist()}") from None
        raise ValueError(
            f"clip must have xmin < xmax and ymin < ymax, got {raw.tolist()}"
        ) from None
    if box is not None:
        return box
    try:
        raw = np.asarray(clip, dtype=np.float64)
    except (TypeError, ValueError):  # ragged: rings of different lengths
        if isinstance(clip, (list, tuple)) and len(clip) > 0:
            return None
        raise ValueError(f"{_CLIP_FORMS}, got {type(clip).__name__}") from None
    if (raw.ndim == 2 and raw.shape[1] == 2) or (
        raw.ndim == 3 and raw.shape[0] > 0 and raw.shape[2] == 2
    ):
        return None
    raise ValueError(f"{_CLIP_FORMS}, got {type(clip).__name__} of shape {raw.shape}")


class VoronoiCells:
    """Voronoi cells clipped to a region: one polygon (possibly empty or in parts) per site.

    A cell is a list of parts, each an exterior ring (counter-clockwise) followed by its holes
    (clockwise); rings are not closed (the first point is not repeated). Most cells are one
    ring, and ``offsets`` and ``coords`` are all they need; the nesting below describes the
    rest, in the layout of GeoArrow and ``shapely.from_ragged_array``.

    Attributes
    ----------
    coords : ndarray of float64, shape (total, 2)
        The points of every ring, cell after cell.
    offsets : ndarray of int32, shape (n + 1,)
        Cell ``i``'s points (all its rings) are ``coords[offsets[i]:offsets[i + 1]]``.
    areas : ndarray of float64, shape (n,)
        The area of each cell (holes subtracted).
    ring_offsets : ndarray of int32, shape (r + 1,)
        Ring ``k`` is ``coords[ring_offsets[k]:ring_offsets[k + 1]]``.
    part_offsets : ndarray of int32, shape (p + 1,)
        Part ``q`` is rings ``part_offsets[q]`` (its exterior) to ``part_offsets[q + 1] - 1``.
    cell_offsets : ndarray of int32, shape (n + 1,)
        Cell ``i`` is parts ``cell_offsets[i]`` to ``cell_offsets[i + 1] - 1``; none if empty.

    Examples
    --------
    >>> import pydelaunay as pdl
    >>> cells = pdl.Voronoi([[1, 1], [3, 1]]).cells(clip=(0, 0, 4, 2))
    >>> cells.polygon(1).tolist()
    [[2.0, 0.0], [4.0, 0.0], [4.0, 2.0], [2.0, 2.0]]
    """

    def __init__(
        self,
        cell_offsets: IndexArray,
        part_offsets: IndexArray,
        ring_offsets: IndexArray,
        coords: FloatArray,
        areas: FloatArray | None = None,
        offsets: IndexArray | None = None,
    ) -> None:
        self.cell_offsets = _frozen(cell_offsets)
        self.part_offsets = _frozen(part_offsets)
        self.ring_offsets = _frozen(ring_offsets)
        self.coords = _frozen(coords)
        if offsets is None:
            offsets = ring_offsets[part_offsets[cell_offsets]]
        self.offsets = _frozen(offsets)
        self._areas = None if areas is None else _frozen(areas)

    @classmethod
    def from_rings(
        cls, offsets: IndexArray, coords: FloatArray, areas: FloatArray | None = None
    ) -> VoronoiCells:
        """Cells of one ring each (or none, for an empty one), from ring offsets per cell."""
        nonempty = offsets[1:] > offsets[:-1]
        if nonempty.all():  # the usual case: cell i is ring i is part i
            ring_offsets = offsets.astype(np.int32, copy=False)
            cell_offsets = part_offsets = np.arange(len(offsets), dtype=np.int32)
        else:
            cell_offsets = np.concatenate([[0], np.cumsum(nonempty)]).astype(np.int32)
            ring_offsets = np.concatenate([[0], offsets[1:][nonempty]]).astype(np.int32)
            part_offsets = np.arange(len(ring_offsets), dtype=np.int32)
        return cls(cell_offsets, part_offsets, ring_offsets, coords, areas, offsets)

    def __len__(self) -> int:
        return len(self.cell_offsets) - 1

    def __repr__(self) -> str:
        return f"VoronoiCells(ncells={len(self)}, nrings={len(self.ring_offsets) - 1})"

    @property
    def areas(self) -> FloatArray:
        if self._areas is None:
            ring = _segment_ids(self.ring_offsets)
            starts = self.ring_offsets[:-1]
            # In units of a power of two near the extent: products neither overflow (inf -
            # inf would be NaN) nor underflow; the areas go back, inf where they overflow.
            factor = scale_factor(bounds(self.coords))
            coords = self.coords * factor if factor != 1.0 else self.coords
            # Relative to its ring's first point, a ring's shoelace sum does not cancel
            # catastrophically far from the origin.
            local = coords - coords[starts[ring]] if len(ring) else coords
            nxt = np.arange(1, len(local) + 1)
            nxt[self.ring_offsets[1:] - 1] = starts
            twice: FloatArray = local[:, 0] * local[nxt, 1] - local[nxt, 0] * local[:, 1]
            sums = np.bincount(ring, twice, len(starts)).astype(np.float64, copy=False)
            ring_area = _unscaled(0.5 * sums, factor, 2)
            part = _segment_ids(self.part_offsets)
            cell = _segment_ids(self.cell_offsets)
            part_area = np.bincount(part, ring_area, len(self.part_offsets) - 1)
            self._areas = _frozen(np.bincount(cell, part_area, len(self)))
        return self._areas

    def polygon(self, i: int) -> FloatArray:
        """Cell ``i``'s points, all its rings one after the other (see ``ring_offsets``)."""
        return self.coords[self.offsets[i] : self.offsets[i + 1]]

    def to_shapely(self) -> NDArray[np.object_]:
        """The cells as shapely geometries (needs shapely 2): an object array of shape (n,).

        A cell of one part is a Polygon, any other a MultiPolygon (empty for an empty cell).
        """
        import shapely

        starts, ends = self.ring_offsets[:-1], self.ring_offsets[1:]
        # shapely wants closed rings: each ring's first point again after its last.
        closed_index = np.insert(np.arange(len(self.coords)), ends, starts)
        closed_offsets = (self.ring_offsets + np.arange(len(self.ring_offsets))).astype(np.int64)
        geoms = shapely.from_ragged_array(
            shapely.GeometryType.MULTIPOLYGON,
            self.coords[closed_index],
            (closed_offsets, self.part_offsets, self.cell_offsets),
        )
        single = np.diff(self.cell_offsets) == 1
        geoms[single] = shapely.get_geometry(geoms[single], 0)
        result: NDArray[np.object_] = geoms
        return result

    def plot(self, ax: Any = None, **kwargs: Any) -> Any:
        """Fill each cell with matplotlib. See :func:`pydelaunay.plotting.plot_cells`."""
        from .plotting import plot_cells

        return plot_cells(self, ax=ax, **kwargs)
