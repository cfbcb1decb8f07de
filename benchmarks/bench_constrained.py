"""Constrained benchmark: pydelaunay against CGAL in C++, Triangle and PythonCDT.

Three tasks; every peer works on the same input in one run.

Polygonal domain. A wavy polygon, r(θ) = 1 + 0.1 sin 7θ at 100,000 sorted random angles, with a
2,000-vertex wavy hole and 100,000 random points inside the polygon and outside the hole. In:
the points (ring vertices first) and the rings' segments as numpy arrays; out: the triangles of
the domain, as vertex indices.

- pydelaunay: ``pdl.ConstrainedDelaunay(points, segments, domain="nesting").simplices``.
- triangle: ``triangle.triangulate({"vertices", "segments", "holes": [a point in the hole]},
  "p")["triangles"]``.
- PythonCDT: ``Triangulation(AUTO, TRY_RESOLVE, 0.0)``, ``insert_vertices``, ``insert_edges``,
  ``erase_outer_triangles_and_holes``, ``triangles_array()["vertices"]``.
- CGAL C++: ``cgal_cdt_baseline.cpp domain`` (best of R, in process; see its header).

Segment soups with crossings. s segments of length about L in the unit square (random end
points a, and b = a + L (u - 0.5) for u uniform in [0, 1)^2): 10,000 of length 0.02 and 100,000
of length 0.004. In: the 2 s end points and the segments; out: every triangle of the hull,
crossing points included. Each peer inserts the crossings its own way:

- pydelaunay: ``pdl.ConstrainedDelaunay(points, segments).simplices``: the crossings computed
  exactly and the arrangement snap rounded (every piece within a rounding cell of its segment).
- triangle: ``triangle.triangulate({"vertices", "segments"}, "pc")["triangles"]`` (``c`` keeps
  the hull's triangles, which ``p`` alone eats): each crossing computed in floating point as a
  segment meets it.
- CGAL C++: ``cgal_cdt_baseline.cpp soup``, ``Constrained_Delaunay_triangulation_2`` with
  ``Exact_predicates_tag``: each crossing computed in doubles as a constraint meets it.

Refinement. The unit square meshed to a smallest angle of 20.6° and about 1.2 million
triangles. Peers meet an area bound: pydelaunay
``pdl.triangulate_polygon(square).refine(20.6, max_area=A)``, triangle ``"pq20.6a<A>"`` and CGAL
C++ area (``refine_Delaunay_mesh_2`` with an area bound on ``Delaunay_mesh_size_criteria_2``);
CGAL C++ edge meets the edge bound of the documented ``Delaunay_mesh_size_criteria_2``. Meshers
make different numbers of triangles for one bound, so each peer's bound is scaled to the target
from a calibration mesh of an eighth of it (at one area bound for all, also reported), and the
peers compare by triangles per second.

Python peers report the median of R runs. Usage::

    python benchmarks/bench_constrained.py                # 100k polygon, 2k hole, 100k points; 1.2M
    python benchmarks/bench_constrained.py --quick        # 10k polygon, 200 hole, 10k points; 100k
    python benchmarks/bench_constrained.py --repeat 3 --json constrained.json
    python benchmarks/bench_constrained.py --tasks soup --json results_constrained.json

With ``--tasks``, only those tasks run, and ``--json`` updates their entries of an existing file.
"""

from __future__ import annotations

import argparse
import functools
import json
import math
import tempfile
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pythoncdt
import shapely
import triangle

import pydelaunay as pdl
from _common import (
    SEED,
    baseline_cgal_version,
    build_baseline,
    default_repeats,
    environment,
    log,
    markdown_table,
    milliseconds,
    positive_int,
    ratio,
    run_text,
    time_median,
)

PACKAGES = ("pydelaunay", "triangle", "pythoncdt", "shapely", "numpy")
TASKS = ("domain", "soup", "refine")
BASELINE = "cgal_cdt_baseline"


@dataclass(frozen=True)
class Sizes:
    polygon: int  # vertices of the outer ring
    hole: int  # vertices of the hole's ring
    points: int  # random points inside the domain
    triangles: int  # the refinement's target


FULL = Sizes(polygon=100_000, hole=2_000, points=100_000, triangles=1_200_000)
QUICK = Sizes(polygon=10_000, hole=200, points=10_000, triangles=100_000)

# (radius, center, waves): r(θ) = radius (1 + 0.1 sin(waves θ)) around center.
Ring = tuple[float, tuple[float, float], int]
OUTER_RING: Ring = (1.0, (0.0, 0.0), 7)
HOLE_RING: Ring = (0.3, (0.2, 0.1), 5)

PYDELAUNAY = "pydelaunay"
TRIANGLE = "triangle"
PYTHONCDT = "PythonCDT"
CGAL = "CGAL C++"
DOMAIN_PEERS = (PYDELAUNAY, TRIANGLE, PYTHONCDT, CGAL)
DOMAIN_TARGETS = {TRIANGLE: 0.8, PYTHONCDT: 0.8, CGAL: 1.0}  # pydelaunay's time / the peer's

MIN_ANGLE = 20.6
SQUARE = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
CGAL_AREA = "CGAL C++ area"
CGAL_EDGE = "CGAL C++ edge"
AREA_PEERS = (PYDELAUNAY, TRIANGLE, CGAL_AREA)
# First guesses, triangles per unit of 1/area and of 1/edge², refined by the calibration.
AREA_DENSITY = 1.5
EDGE_DENSITY = 5.0
CALIBRATION_SHARE = 8  # calibration meshes aim at 1/8 of the target's triangles

Triangles = tuple[object, np.ndarray]  # (the peer's result object, its triangles)


@dataclass
class Domain:
    """A polygon with a hole and points inside, as the peers take it."""

    points: np.ndarray  # (n, 2) float64: outer ring, hole ring, interior points
    segments: np.ndarray  # (s, 2) int32: the rings' edges, ring after ring
    hole_seed: np.ndarray  # (1, 2) float64: a point inside the hole, for Triangle


@dataclass
class DomainResult:
    name: str
    points: int
    segments: int
    repeats: int
    seconds: dict[str, float] = field(default_factory=dict)
    triangles: dict[str, int] = field(default_factory=dict)


@dataclass
class MeshResult:
    peer: str
    criterion: str  # "area" or "edge"
    bound: float
    repeats: int
    seconds: float
    triangles: int

    @property
    def throughput(self) -> float:
        return self.triangles / self.seconds


@dataclass
class Calibration:
    """Triangles each peer makes at one area bound (and CGAL C++ edge at one edge bound)."""

    area: float
    edge: float
    triangles: dict[str, int]


# -- the polygonal domain ------------------------------------------------------------------


def wavy_ring(rng: np.random.Generator, n: int, ring: Ring) -> np.ndarray:
    """`n` vertices of the ring at sorted random angles, counter-clockwise."""
    radius, (cx, cy), waves = ring
    theta = np.sort(rng.random(n) * (2 * np.pi))
    r = radius * (1 + 0.1 * np.sin(waves * theta))
    return np.column_stack([cx + r * np.cos(theta), cy + r * np.sin(theta)])


def points_inside(rng: np.random.Generator, polygon: shapely.Polygon, n: int) -> np.ndarray:
    """`n` uniform random points of `polygon` (minus its holes), by rejection from its box."""
    xmin, ymin, xmax, ymax = polygon.bounds
    shapely.prepare(polygon)
    batches, found = [], 0
    while found < n:
        xy = rng.uniform((xmin, ymin), (xmax, ymax), size=(2 * (n - found), 2))
        xy = xy[shapely.contains_xy(polygon, xy[:, 0], xy[:, 1])][: n - found]
        batches.append(xy)
        found += len(xy)
    return np.concatenate(batches)


def ring_segments(start: int, k: int) -> np.ndarray:
    """The edges of the ring of vertices start, ..., start + k - 1."""
    idx = np.arange(start, start + k, dtype=np.int32)
    return np.column_stack([idx, np.roll(idx, -1)])


def make_domain(sizes: Sizes) -> Domain:
    rng = np.random.default_rng(SEED)
    outer = wavy_ring(rng, sizes.polygon, OUTER_RING)
    hole = wavy_ring(rng, sizes.hole, HOLE_RING)
    inside = points_inside(rng, shapely.Polygon(outer, [hole]), sizes.points)
    segments = np.concatenate([ring_segments(0, len(outer)), ring_segments(len(outer), len(hole))])
    return Domain(np.concatenate([outer, hole, inside]), segments, np.array([HOLE_RING[1]]))


def domain_name(sizes: Sizes) -> str:
    def short(n: int) -> str:
        return f"{n // 1000}k" if n >= 1000 else str(n)

    return f"polygon {short(sizes.polygon)}, hole {short(sizes.hole)}, {short(sizes.points)} pts"


def write_domain(domain: Domain, path: Path) -> None:
    """The file cgal_cdt_baseline reads: int64 n, int64 s, the points, the segments as int32."""
    with path.open("wb") as out:
        out.write(np.array([len(domain.points), len(domain.segments)], dtype="<i8").tobytes())
        out.write(domain.points.astype("<f8").tobytes())
        out.write(domain.segments.astype("<i4").tobytes())


def domain_pydelaunay(domain: Domain) -> Triangles:
    cdt = pdl.ConstrainedDelaunay(domain.points, domain.segments, domain="nesting")
    return cdt, cdt.simplices


def domain_triangle(domain: Domain) -> Triangles:
    pslg = {"vertices": domain.points, "segments": domain.segments, "holes": domain.hole_seed}
    out = triangle.triangulate(pslg, "p")
    return out, out["triangles"]


def domain_pythoncdt(domain: Domain) -> Triangles:
    cdt = pythoncdt.Triangulation(
        pythoncdt.VertexInsertionOrder.AUTO, pythoncdt.IntersectingConstraintEdges.TRY_RESOLVE, 0.0
    )
    cdt.insert_vertices(domain.points)
    cdt.insert_edges(domain.segments.astype(np.uintc))
    cdt.erase_outer_triangles_and_holes()
    return cdt, cdt.triangles_array()["vertices"]


DOMAIN_RUNS: dict[str, Callable[[Domain], Triangles]] = {
    PYDELAUNAY: domain_pydelaunay,
    TRIANGLE: domain_triangle,
    PYTHONCDT: domain_pythoncdt,
}


def bench_domain(sizes: Sizes, repeats: int | None, binary: Path, workdir: Path) -> DomainResult:
    domain = make_domain(sizes)
    n, s = len(domain.points), len(domain.segments)
    result = DomainResult(domain_name(sizes), n, s, repeats or default_repeats(n))
    for peer, run in DOMAIN_RUNS.items():
        log(f"[domain] {peer} x{result.repeats} ...")
        result.seconds[peer], result.triangles[peer] = time_median(
            functools.partial(run, domain), result.repeats
        )
    log(f"[domain] {CGAL} x{result.repeats} ...")
    path = workdir / "domain.bin"
    write_domain(domain, path)
    cgal = json.loads(run_text([str(binary), "domain", str(path), str(result.repeats)]))
    result.seconds[CGAL], result.triangles[CGAL] = float(cgal["seconds"]), int(cgal["triangles"])
    if len(set(result.triangles.values())) > 1:
        log(f"[domain] warning: triangle counts differ: {result.triangles}")
    return result


# -- segment soups ------------------------------------------------------------------------


@dataclass(frozen=True)
class SoupSize:
    segments: int
    length: float


FULL_SOUPS = (SoupSize(10_000, 0.02), SoupSize(100_000, 0.004))
QUICK_SOUPS = (SoupSize(2_000, 0.04), SoupSize(10_000, 0.02))
SOUP_PEERS = (PYDELAUNAY, TRIANGLE, CGAL)
Soup = Domain  # points and segments; no hole


@dataclass
class SoupResult:
    name: str
    points: int
    segments: int
    repeats: int
    seconds: dict[str, float] = field(default_factory=dict)
    triangles: dict[str, int] = field(default_factory=dict)
    added_points: dict[str, int] = field(default_factory=dict)  # crossing points each inserted


def make_soup(size: SoupSize) -> Soup:
    rng = np.random.default_rng(SEED)
    a = rng.random((size.segments, 2))
    b = a + size.length * (rng.random((size.segments, 2)) - 0.5)
    ends = np.arange(size.segments, dtype=np.int32)
    return Soup(
        np.concatenate([a, b]), np.column_stack([ends, ends + size.segments]), np.empty((0, 2))
    )


def soup_pydelaunay(soup: Soup) -> Triangles:
    cdt = pdl.ConstrainedDelaunay(soup.points, soup.segments)
    return cdt, cdt.simplices


def soup_triangle(soup: Soup) -> Triangles:
    # "c" keeps the hull: with "p" alone Triangle eats every triangle no segment encloses.
    out = triangle.triangulate({"vertices": soup.points, "segments": soup.segments}, "pc")
    return out, out["triangles"]


SOUP_RUNS: dict[str, Callable[[Soup], Triangles]] = {
    PYDELAUNAY: soup_pydelaunay,
    TRIANGLE: soup_triangle,
}


def bench_soup(size: SoupSize, repeats: int | None, binary: Path, workdir: Path) -> SoupResult:
    soup = make_soup(size)
    n, s = len(soup.points), len(soup.segments)
    name = f"soup {s // 1000}k, length {size.length:g}"
    result = SoupResult(name, n, s, repeats or default_repeats(n))
    for peer, run in SOUP_RUNS.items():
        log(f"[soup] {name}: {peer} x{result.repeats} ...")
        result.seconds[peer], result.triangles[peer] = time_median(
            functools.partial(run, soup), result.repeats
        )
    cdt = soup_pydelaunay(soup)[0]
    result.added_points[PYDELAUNAY] = len(cdt.points) - n  # type: ignore[attr-defined]
    result.added_points[TRIANGLE] = len(soup_triangle(soup)[0]["vertices"]) - n  # type: ignore[index]
    log(f"[soup] {name}: {CGAL} x{result.repeats} ...")
    path = workdir / "soup.bin"
    write_domain(soup, path)
    cgal = json.loads(run_text([str(binary), "soup", str(path), str(result.repeats)]))
    result.seconds[CGAL], result.triangles[CGAL] = float(cgal["seconds"]), int(cgal["triangles"])
    result.added_points[CGAL] = int(cgal["vertices"]) - n
    return result


# -- refinement ----------------------------------------------------------------------------


def positional(x: float) -> str:
    """`x` without an exponent: Triangle reads its switches' numbers digit by digit."""
    return np.format_float_positional(x, trim="-")


def refine_pydelaunay(area: float) -> Triangles:
    mesh = pdl.triangulate_polygon(SQUARE).refine(MIN_ANGLE, max_area=area)
    return mesh, mesh.simplices


def refine_triangle(area: float) -> Triangles:
    pslg = {"vertices": SQUARE, "segments": ring_segments(0, len(SQUARE))}
    out = triangle.triangulate(pslg, f"pq{MIN_ANGLE:g}a{positional(area)}")
    return out, out["triangles"]


REFINE_RUNS: dict[str, Callable[[float], Triangles]] = {
    PYDELAUNAY: refine_pydelaunay,
    TRIANGLE: refine_triangle,
}


def refine_cgal(binary: Path, area: float, edge: float, repeats: int) -> dict[str, Any]:
    """CGAL C++ area and edge: {"area": {"seconds", "triangles"}, "edge": {...}}."""
    command = [str(binary), "refine", repr(area), repr(edge), repr(MIN_ANGLE), str(repeats)]
    result: dict[str, Any] = json.loads(run_text(command))
    return result


def calibrate(target: int, binary: Path) -> Calibration:
    share = target / CALIBRATION_SHARE
    area, edge = AREA_DENSITY / share, math.sqrt(EDGE_DENSITY / share)
    log(f"[refine] calibration at {share:,.0f} triangles ...")
    counts = {peer: len(run(area)[1]) for peer, run in REFINE_RUNS.items()}
    cgal = refine_cgal(binary, area, edge, 1)
    counts[CGAL_AREA], counts[CGAL_EDGE] = cgal["area"]["triangles"], cgal["edge"]["triangles"]
    return Calibration(area, edge, counts)


def scaled_bounds(calibration: Calibration, target: int) -> dict[str, float]:
    """Each peer's bound for `target` triangles: counts grow as 1/area and as 1/edge²."""
    counts = calibration.triangles
    bounds = {peer: calibration.area * counts[peer] / target for peer in AREA_PEERS}
    bounds[CGAL_EDGE] = calibration.edge * math.sqrt(counts[CGAL_EDGE] / target)
    return bounds


def bench_refine(
    target: int, repeats: int | None, binary: Path
) -> tuple[list[MeshResult], Calibration]:
    calibration = calibrate(target, binary)
    bounds = scaled_bounds(calibration, target)
    r = repeats or default_repeats(target)
    results = []
    for peer, run in REFINE_RUNS.items():
        log(f"[refine] {peer} x{r} ...")
        seconds, count = time_median(functools.partial(run, bounds[peer]), r)
        results.append(MeshResult(peer, "area", bounds[peer], r, seconds, count))
    log(f"[refine] {CGAL_AREA}, {CGAL_EDGE} x{r} ...")
    cgal = refine_cgal(binary, bounds[CGAL_AREA], bounds[CGAL_EDGE], r)
    for peer, criterion in ((CGAL_AREA, "area"), (CGAL_EDGE, "edge")):
        run = cgal[criterion]
        results.append(
            MeshResult(peer, criterion, bounds[peer], r, run["seconds"], run["triangles"])
        )
    return results, calibration


# -- report --------------------------------------------------------------------------------


def domain_table(r: DomainResult) -> str:
    counts = set(r.triangles.values())
    header = [
        "input",
        "points",
        "segments",
        "triangles",
        "R",
        *(f"{p} ms" for p in DOMAIN_PEERS),
        *(f"pydelaunay / {p}" for p in DOMAIN_TARGETS),
    ]
    row = [
        r.name,
        f"{r.points:,}",
        f"{r.segments:,}",
        f"{counts.pop():,}" if len(counts) == 1 else "differ",
        str(r.repeats),
        *(milliseconds(r.seconds[p]) for p in DOMAIN_PEERS),
        *(ratio(r.seconds[PYDELAUNAY], r.seconds[p]) for p in DOMAIN_TARGETS),
    ]
    return markdown_table(header, [row])


def soup_table(results: Sequence[SoupResult]) -> str:
    header = [
        "input",
        "segments",
        "R",
        *(f"{p} ms" for p in SOUP_PEERS),
        *(f"pydelaunay / {p}" for p in SOUP_PEERS[1:]),
        *(f"{p} triangles (crossing points)" for p in SOUP_PEERS),
    ]
    rows = [
        [
            r.name,
            f"{r.segments:,}",
            str(r.repeats),
            *(milliseconds(r.seconds[p]) for p in SOUP_PEERS),
            *(ratio(r.seconds[PYDELAUNAY], r.seconds[p]) for p in SOUP_PEERS[1:]),
            *(f"{r.triangles[p]:,} ({r.added_points[p]:,})" for p in SOUP_PEERS),
        ]
        for r in results
    ]
    return markdown_table(header, rows)


def mesh_table(results: Sequence[MeshResult]) -> str:
    ours = next(m for m in results if m.peer == PYDELAUNAY)
    header = ["peer", "bound", "triangles", "R", "seconds", "M triangles/s", "pydelaunay speed-up"]
    rows = [
        [
            m.peer,
            f"{m.criterion} <= {m.bound:.3g}",
            f"{m.triangles:,}",
            str(m.repeats),
            f"{m.seconds:.3f}",
            f"{m.throughput / 1e6:.2f}",
            ratio(ours.throughput, m.throughput),
        ]
        for m in results
    ]
    return markdown_table(header, rows)


def calibration_line(c: Calibration) -> str:
    counts = ", ".join(f"{peer} {c.triangles[peer]:,}" for peer in AREA_PEERS)
    return (
        f"Calibration, one area bound for all (area <= {c.area:.3g}): {counts} triangles; "
        f"{CGAL_EDGE} at edge <= {c.edge:.3g}: {c.triangles[CGAL_EDGE]:,}."
    )


def domain_section(domain: DomainResult) -> list[str]:
    targets = ", ".join(f"<= {t:.2f}x of {p}" for p, t in DOMAIN_TARGETS.items())
    return [
        "Polygon with a hole and interior points to the domain's triangles "
        "(Python peers: median of R runs; CGAL C++: best of R in one process)",
        "",
        domain_table(domain),
        "",
        f"pydelaunay / peer: pydelaunay's time over the peer's. Targets: {targets}.",
    ]


def soup_section(soups: Sequence[SoupResult]) -> list[str]:
    return [
        "Segment soups with crossings to the hull's triangles, crossing points inserted "
        "(times as above)",
        "",
        soup_table(soups),
        "",
        "pydelaunay computes the crossings exactly and snap rounds the arrangement; Triangle and "
        "CGAL C++ (Exact_predicates_tag) compute each crossing in floating point as they meet it.",
    ]


def refine_section(
    meshes: Sequence[MeshResult], calibration: Calibration, target: int
) -> list[str]:
    return [
        f"Unit square refined to a smallest angle of {MIN_ANGLE}° and about "
        f"{target:,} triangles, each peer's bound scaled to "
        "the target (times as above)",
        "",
        mesh_table(meshes),
        "",
        "pydelaunay speed-up: pydelaunay's triangles per second over the peer's. "
        + calibration_line(calibration),
    ]


def parse_args(argv: Sequence[str] | None = None) -> argparse.Namespace:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument(
        "--quick",
        action="store_true",
        help="10k polygon, 200 hole, 10k points; refinement to ~100k triangles",
    )
    parser.add_argument(
        "--repeat", type=positive_int, help="runs per peer (default 5, 3 from 1M triangles)"
    )
    parser.add_argument("--json", type=Path, metavar="PATH", help="save the results here")
    parser.add_argument(
        "--tasks",
        nargs="+",
        choices=TASKS,
        default=list(TASKS),
        help="the tasks to run (default: all); --json then updates only their entries",
    )
    return parser.parse_args(argv)


def main(argv: Sequence[str] | None = None) -> None:
    args = parse_args(argv)
    sizes = QUICK if args.quick else FULL
    binary = build_baseline(BASELINE)
    env = environment(PACKAGES, baseline_cgal_version(binary))
    sections: list[list[str]] = []
    payload: dict[str, Any] = {"environment": env}
    with tempfile.TemporaryDirectory(prefix="bench_constrained_") as tmp:
        if "domain" in args.tasks:
            domain = bench_domain(sizes, args.repeat, binary, Path(tmp))
            sections.append(domain_section(domain))
            payload["domain"] = asdict(domain)
        if "soup" in args.tasks:
            soups = [
                bench_soup(size, args.repeat, binary, Path(tmp))
                for size in (QUICK_SOUPS if args.quick else FULL_SOUPS)
            ]
            sections.append(soup_section(soups))
            payload["soups"] = [asdict(r) for r in soups]
    if "refine" in args.tasks:
        meshes, calibration = bench_refine(sizes.triangles, args.repeat, binary)
        sections.append(refine_section(meshes, calibration, sizes.triangles))
        payload["refinement"] = [asdict(m) for m in meshes]
        payload["calibration"] = asdict(calibration)
    print("\n\n".join([env, *("\n".join(lines) for lines in sections)]))
    if args.json:
        if set(args.tasks) != set(TASKS) and args.json.exists():
            payload = {**json.loads(args.json.read_text()), **payload}
        args.json.write_text(json.dumps(payload, indent=2) + "\n")
        log(f"saved {args.json}")


if __name__ == "__main__":
    main()
