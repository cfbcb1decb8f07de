"""Triangle's own files (.node .poly .ele .edge .neigh): every example file shipped with the
`triangle` package reads and agrees with triangle's own loader; what we write reads back
identically (0- and 1-based, with and without attributes and markers) and is read by triangle's
loader; Triangle's outputs written by us read back equal; every bad file is a ValueError naming
the file and the line."""

from __future__ import annotations

import io
import os
import re
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import pydelaunay as pdl

triangle = pytest.importorskip("triangle")

DATA = os.path.join(os.path.dirname(triangle.__file__), "data")
READERS = {
    "node": pdl.read_node,
    "poly": pdl.read_poly,
    "ele": pdl.read_ele,
    "edge": pdl.read_edge,
    "neigh": pdl.read_neigh,
}
SHIPPED = sorted(f for f in os.listdir(DATA) if f.rsplit(".", 1)[1] in READERS)
NAMES = sorted({f.rsplit(".", 1)[0] for f in SHIPPED})


def read(path: str) -> Any:
    return READERS[path.rsplit(".", 1)[1]](path)


def fields(obj: Any) -> dict[str, Any]:
    return dict(vars(obj))


def assert_same(a: Any, b: Any) -> None:
    """Two results of a reader hold the same arrays (dtype, shape, values; NaN equal to NaN)."""
    assert type(a) is type(b)
    for name, x in fields(a).items():
        y = getattr(b, name)
        if x is None or isinstance(x, int):
            assert x == y, name
        else:
            assert x.dtype == y.dtype and x.shape == y.shape, name
            np.testing.assert_array_equal(x, y, err_msg=name)


# -- the shipped files, against triangle's own loader ---------------------------------------


def test_the_data_folder_has_every_kind_of_file() -> None:
    kinds = {f.rsplit(".", 1)[1] for f in SHIPPED}
    assert {"node", "poly", "ele", "edge"} <= kinds
    assert len(SHIPPED) > 50


@pytest.mark.parametrize("name", NAMES)
def test_shipped_files_agree_with_triangle_get_data(name: str) -> None:
    """triangle.get_data(name) loads name.node, .ele, .poly, .edge, .neigh (and .area, not a
    format of ours). Its conventions (triangle/data.py): vertices from the .poly when it lists
    some, else from the .node; markers as (n, 1) columns; indices shifted to 0-based by the
    first vertex number; regions read as (x, y, 0, value) from groups of four tokens, so only
    x, y and the area compare; Voronoi rays split into ray_origins and ray_directions."""
    data = triangle.get_data(name)
    ours = {
        ext: read(os.path.join(DATA, f"{name}.{ext}"))
        for ext in READERS
        if f"{name}.{ext}" in SHIPPED
    }
    checked: set[str] = set()

    def same(key: str, value: Any) -> None:
        assert key in data, key
        np.testing.assert_array_equal(data[key], value, err_msg=key)
        checked.add(key)

    vertices = ours.get("poly", ours.get("node"))  # a .poly without vertices has the .node's
    if vertices is not None:
        same("vertices", vertices.points)
        if vertices.point_attributes.shape[1]:
            same("vertex_attributes", vertices.point_attributes)
        markers = vertices.vertex_markers
        if markers is None and "node" in ours:  # get_data keeps the .node's
            markers = ours["node"].vertex_markers
        if markers is not None:
            same("vertex_markers", markers[:, None])
    if "ele" in ours:
        same("triangles", ours["ele"].triangles)
        if ours["ele"].triangle_attributes.shape[1]:
            same("triangle_attributes", ours["ele"].triangle_attributes)
    if "poly" in ours:
        poly = ours["poly"]
        same("segments", poly.segments)
        if poly.segment_markers is not None:
            same("segment_markers", poly.segment_markers[:, None])
        if len(poly.holes):
            same("holes", poly.holes)
        if len(poly.regions) and region_values(os.path.join(DATA, f"{name}.poly")) == 1:
            # triangle's loader reads a region as four tokens (index, x, y, value): right
            # only for files with one value after x and y
            assert "regions" in data
            np.testing.assert_array_equal(data["regions"][:, [0, 1, 3]], poly.regions[:, [0, 1, 3]])
            checked.add("regions")
    if "edge" in ours:
        edge = ours["edge"]
        is_ray = edge.edges[:, 1] == -1
        assert (np.isnan(edge.rays).all(axis=1) == ~is_ray).all()
        same("edges", edge.edges[~is_ray])
        same("ray_origins", edge.edges[is_ray, :1])
        same("ray_directions", edge.rays[is_ray])
    skipped = {"triangle_max_area", "regions" if "poly" in ours else ""}  # .area: not ours
    assert set(data) - checked <= skipped


def region_values(path: str) -> int:
    """How many values follow x and y on the last line of a .poly file (a region's)."""
    with open(path) as file:
        lines = [line.split("#")[0].split() for line in file]
    return len([tokens for tokens in lines if tokens][-1]) - 3


def test_regions_with_one_value_use_it_as_attribute_and_area() -> None:
    """la.poly's region lines hold one value after x and y: Triangle uses it for both the
    attribute and the maximum area (and its documentation says so)."""
    regions = pdl.read_poly(os.path.join(DATA, "la.poly")).regions
    assert len(regions) == 6
    np.testing.assert_array_equal(regions[:, 2], regions[:, 3])
    assert (regions[:, 3] > 0).all()


def test_a_poly_without_vertices_takes_those_of_its_node_file() -> None:
    poly = pdl.read_poly(os.path.join(DATA, "box.1.poly"))
    node = pdl.read_node(os.path.join(DATA, "box.1.node"))
    for name in ("points", "point_attributes", "vertex_markers"):
        np.testing.assert_array_equal(getattr(poly, name), getattr(node, name))
    assert poly.first_index == node.first_index == 1


def test_results_are_read_only() -> None:
    poly = pdl.read_poly(os.path.join(DATA, "box.poly"))
    with pytest.raises(ValueError, match="read-only"):
        poly.points[0, 0] = 1.0
    with pytest.raises(AttributeError):
        poly.points = np.zeros((0, 2))  # type: ignore[misc]


def test_readers_take_paths_and_open_files() -> None:
    path = os.path.join(DATA, "face.1.node")
    with open(path) as file:
        opened = pdl.read_node(file)
    assert_same(pdl.read_node(Path(path)), opened)
    with open(path) as file:
        assert_same(pdl.read_node(io.StringIO(file.read())), opened)


# -- round trips -------------------------------------------------------------------------------


def write_like(path: Any, result: Any, first_index: int) -> None:
    """Write ``result`` (a reader's) with our writer of its kind."""
    if isinstance(result, pdl.PolyFile):
        pdl.write_poly(
            path,
            result.points,
            result.segments,
            result.holes,
            result.regions,
            result.point_attributes,
            result.vertex_markers,
            result.segment_markers,
            first_index,
        )
    elif isinstance(result, pdl.NodeFile):
        pdl.write_node(
            path, result.points, result.point_attributes, result.vertex_markers, first_index
        )
    elif isinstance(result, pdl.EleFile):
        pdl.write_ele(path, result.triangles, result.triangle_attributes, first_index)
    elif isinstance(result, pdl.EdgeFile):
        pdl.write_edge(path, result.edges, result.edge_markers, first_index, rays=result.rays)
    else:
        pdl.write_neigh(path, result.neighbors, first_index)


def reread(result: Any, first_index: int) -> Any:
    out = io.StringIO()
    write_like(out, result, first_index)
    reader = READERS[
        {
            pdl.PolyFile: "poly",
            pdl.NodeFile: "node",
            pdl.EleFile: "ele",
            pdl.EdgeFile: "edge",
            pdl.NeighFile: "neigh",
        }[type(result)]
    ]
    return reader(io.StringIO(out.getvalue()))


@pytest.mark.parametrize("first_index", [0, 1])
@pytest.mark.parametrize("file", SHIPPED)
def test_shipped_files_round_trip(file: str, first_index: int) -> None:
    original = read(os.path.join(DATA, file))
    again = reread(original, first_index)
    assert again.first_index == first_index
    assert_same(again, type(original)(**{**fields(original), "first_index": first_index}))


def test_floats_round_trip_exactly() -> None:
    points = np.array(
        [[0.1, 1 / 3], [-0.0, 5e-324], [1.7976931348623157e308, -2.2250738585072014e-308]]
    )
    again = reread(pdl.NodeFile(points, np.empty((3, 0)), None, 1), 1)
    assert again.points.tobytes() == points.tobytes()  # bit for bit, -0.0 included


finite = st.floats(allow_nan=False, allow_infinity=False)
marker = st.integers(-(2**31), 2**31 - 1)


@st.composite
def polys(draw: Any) -> pdl.PolyFile:
    points = np.array(
        draw(st.lists(st.tuples(finite, finite), min_size=2, max_size=12, unique=True))
    )
    n = len(points)
    attributes = np.array(
        draw(st.lists(st.lists(finite, min_size=n, max_size=n), max_size=3))
    ).T.reshape(n, -1)
    pairs = st.tuples(st.integers(0, n - 1), st.integers(0, n - 1)).filter(lambda p: p[0] != p[1])
    segments = np.array(draw(st.lists(pairs, max_size=10)), dtype=np.int32).reshape(-1, 2)
    s = len(segments)
    area = st.one_of(st.just(np.nan), st.floats(min_value=1e-300, max_value=1e300))
    regions = draw(st.lists(st.tuples(finite, finite, finite, area), max_size=3))
    return pdl.PolyFile(
        points=points,
        point_attributes=attributes,
        vertex_markers=draw(
            st.one_of(
                st.none(),
                st.just(np.array(draw(st.lists(marker, min_size=n, max_size=n)), dtype=np.int32)),
            )
        ),
        segments=segments,
        segment_markers=draw(
            st.one_of(
                st.none(),
                st.just(np.array(draw(st.lists(marker, min_size=s, max_size=s)), dtype=np.int32)),
            )
        ),
        holes=np.array(
            draw(st.lists(st.tuples(finite, finite), max_size=3)), dtype=np.float64
        ).reshape(-1, 2),
        regions=np.array(regions, dtype=np.float64).reshape(-1, 4),
        first_index=draw(st.sampled_from([0, 1])),
    )


@settings(max_examples=200, deadline=None)
@given(polys())
def test_poly_round_trip(poly: pdl.PolyFile) -> None:
    assert_same(reread(poly, poly.first_index), poly)
    node = pdl.NodeFile(poly.points, poly.point_attributes, poly.vertex_markers, poly.first_index)
    assert_same(reread(node, node.first_index), node)


@settings(max_examples=100, deadline=None)
@given(st.data())
def test_ele_edge_neigh_round_trip(data: Any) -> None:
    m = data.draw(st.integers(0, 8))
    first = data.draw(st.sampled_from([0, 1]))
    corners = data.draw(st.sampled_from([3, 6]))
    index = st.integers(0, 2**31 - 2)  # 1-based, the largest still fits
    triangles = np.array(
        data.draw(
            st.lists(st.lists(index, min_size=corners, max_size=corners), min_size=m, max_size=m)
        ),
        dtype=np.int32,
    ).reshape(m, corners)
    attributes = np.array(
        data.draw(st.lists(st.lists(finite, min_size=2, max_size=2), min_size=m, max_size=m)),
        dtype=np.float64,
    ).reshape(m, 2)
    base = first if m else 1  # an empty file does not say: Triangle's default
    ele = pdl.EleFile(triangles, attributes, first)
    assert_same(reread(ele, first), pdl.EleFile(triangles, attributes, base))
    neighbors = np.array(
        data.draw(
            st.lists(
                st.lists(st.integers(-1, max(m - 1, -1)), min_size=3, max_size=3),
                min_size=m,
                max_size=m,
            )
        ),
        dtype=np.int32,
    ).reshape(m, 3)
    assert_same(reread(pdl.NeighFile(neighbors, first), first), pdl.NeighFile(neighbors, base))
    is_ray = np.array(data.draw(st.lists(st.booleans(), min_size=m, max_size=m)), dtype=bool)
    edges = triangles[:, :2].copy()
    edges[is_ray, 1] = -1
    rays = np.full((m, 2), np.nan)
    rays[is_ray] = attributes[is_ray]
    markers = data.draw(st.one_of(st.none(), st.just(np.arange(m, dtype=np.int32) - 3)))
    edge = pdl.EdgeFile(edges, rays, markers, first)
    assert_same(reread(edge, first), pdl.EdgeFile(edges, rays, markers, base))


# -- triangle reads what we write; we read what triangle writes ------------------------------


def write_dict(directory: Path, name: str, data: dict[str, Any], first_index: int) -> None:
    """Write a triangle dict (its key names) as Triangle's files, with our writers."""
    base = directory / name
    markers = data.get("vertex_markers")
    pdl.write_node(
        f"{base}.node", data["vertices"], data.get("vertex_attributes"), markers, first_index
    )
    if "segments" in data:
        pdl.write_poly(
            f"{base}.poly",
            None,
            data["segments"],
            data.get("holes"),
            data.get("regions"),
            segment_markers=data.get("segment_markers"),
            first_index=first_index,
        )
    if "triangles" in data:
        pdl.write_ele(
            f"{base}.ele", data["triangles"], data.get("triangle_attributes"), first_index
        )
    if "edges" in data:
        pdl.write_edge(f"{base}.edge", data["edges"], data.get("edge_markers"), first_index)
    if "neighbors" in data:
        pdl.write_neigh(f"{base}.neigh", data["neighbors"], first_index)


# Closed domains (box.poly's segments enclose nothing: 'p' eats it all); not la, whose regions
# triangle's loader misreads (see above).
PSLGS = ["double_hex", "double_hex2", "A", "square_circle_hole"]


@pytest.mark.parametrize("first_index", [0, 1])
@pytest.mark.parametrize("name", PSLGS)
def test_triangle_loads_our_files(tmp_path: Path, name: str, first_index: int) -> None:
    original = triangle.get_data(name)
    write_dict(tmp_path, name, original, first_index)
    loaded = triangle.load(str(tmp_path), name)
    for key in (
        "vertices",
        "vertex_attributes",
        "vertex_markers",
        "segments",
        "segment_markers",
        "holes",
    ):
        if key in original:
            np.testing.assert_array_equal(loaded[key], original[key], err_msg=key)
    # the same input, the same mesh
    a, b = triangle.triangulate(original, "pq30a0.1"), triangle.triangulate(loaded, "pq30a0.1")
    np.testing.assert_array_equal(a["vertices"], b["vertices"])
    np.testing.assert_array_equal(a["triangles"], b["triangles"])


@pytest.mark.parametrize("first_index", [0, 1])
@pytest.mark.parametrize("name", [*PSLGS, "la"])
def test_triangles_outputs_written_and_read_back(
    tmp_path: Path, name: str, first_index: int
) -> None:
    out = triangle.triangulate(triangle.get_data(name), "pq30a0.1enA")
    write_dict(tmp_path, name, out, first_index)
    base = tmp_path / name
    node = pdl.read_node(f"{base}.node")
    np.testing.assert_array_equal(node.points, out["vertices"])
    np.testing.assert_array_equal(node.vertex_markers, out["vertex_markers"][:, 0])
    poly = pdl.read_poly(f"{base}.poly")  # its vertices: those of the .node
    np.testing.assert_array_equal(poly.points, out["vertices"])
    np.testing.assert_array_equal(poly.segments, out["segments"])
    np.testing.assert_array_equal(poly.segment_markers, out["segment_markers"][:, 0])
    np.testing.assert_array_equal(poly.holes, out.get("holes", np.empty((0, 2))))
    np.testing.assert_array_equal(poly.regions, out.get("regions", np.empty((0, 4))))
    ele = pdl.read_ele(f"{base}.ele")
    np.testing.assert_array_equal(ele.triangles, out["triangles"])
    if "triangle_attributes" in out:
        np.testing.assert_array_equal(ele.triangle_attributes, out["triangle_attributes"])
    edge = pdl.read_edge(f"{base}.edge")
    np.testing.assert_array_equal(edge.edges, out["edges"])
    np.testing.assert_array_equal(edge.edge_markers, out["edge_markers"][:, 0])
    neigh = pdl.read_neigh(f"{base}.neigh")
    np.testing.assert_array_equal(neigh.neighbors, out["neighbors"])
    for result in (node, poly, ele, edge, neigh):
        assert result.first_index == first_index
    # triangle's loader: it shifts -1 (no neighbor) too when 1-based, and fails on an .edge
    # file without rays, so only the .node, .ele and .neigh files, 0-based
    if first_index == 0:
        texts = {ext: Path(f"{base}.{ext}").read_text() for ext in ("node", "ele", "neigh")}
        loaded = triangle.loads(**texts)
        np.testing.assert_array_equal(loaded["vertices"], out["vertices"])
        np.testing.assert_array_equal(loaded["triangles"], out["triangles"])
        np.testing.assert_array_equal(loaded["triangle_neighbors"], out["neighbors"])


def test_voronoi_rays_written_and_read_back(tmp_path: Path) -> None:
    points = triangle.get_data("dots")["vertices"]
    vertices, edges, ray_origins, ray_directions = triangle.voronoi(points)
    all_edges = np.concatenate([edges, np.column_stack([ray_origins, -np.ones_like(ray_origins)])])
    rays = np.concatenate([np.full(edges.shape, np.nan), ray_directions])
    pdl.write_node(tmp_path / "dots.v.node", vertices)
    pdl.write_edge(tmp_path / "dots.v.edge", all_edges, rays=rays)
    edge = pdl.read_edge(tmp_path / "dots.v.edge")
    np.testing.assert_array_equal(edge.edges, all_edges)
    np.testing.assert_array_equal(edge.rays, rays)
    loaded = triangle.load(str(tmp_path), "dots.v")
    np.testing.assert_array_equal(loaded["edges"], edges)
    np.testing.assert_array_equal(loaded["ray_origins"][:, 0], ray_origins)
    np.testing.assert_array_equal(loaded["ray_directions"], ray_directions)


# -- bad files ---------------------------------------------------------------------------------

BOX = """# a square, 1-based
4 2 0 1
1 0 0 1
2 1 0 1
3 1 1 1
4 0 1 1
4 1
1 1 2 1
2 2 3 1
3 3 4 1
4 4 1 1
0
"""


def bad(reader: Any, text: str, message: str, *, name: str = "<StringIO>") -> None:
    with pytest.raises(ValueError, match=f"^{re.escape(name)}, line {message}"):
        reader(io.StringIO(text))


def box(line: int, new: str) -> str:
    """BOX with its line ``line`` (1-based) replaced by ``new``."""
    lines = BOX.split("\n")
    lines[line - 1] = new
    return "\n".join(lines)


def test_box_reads() -> None:
    poly = pdl.read_poly(io.StringIO(BOX))
    assert poly.segments.tolist() == [[0, 1], [1, 2], [2, 3], [3, 0]]
    assert len(poly.regions) == 0 and poly.first_index == 1


@pytest.mark.parametrize(
    ("line", "text", "message"),
    [
        (4, "2 1 zero 1", "4: the y coordinate 'zero' is not a number"),
        (4, "2 1 nan 1", "4: the y coordinate 'nan' is not finite"),
        (4, "2 -inf 0 1", "4: the x coordinate '-inf' is not finite"),
        (4, "2 1e999 0 1", r"4: the x coordinate 1e999 is not finite \(beyond a double\)"),
        (4, "2 1_0 0 1", "4: the x coordinate '1_0' is not a number"),
        (4, "2.0 1 0 1", "4: the vertex number '2.0' is not an integer"),
        (4, "2 1 0 4294967296", "4: the boundary marker 4294967296 is beyond a 32-bit integer"),
        (4, "2 1 0", r"4: this vertex line has 3 numbers, but 4 were expected \(vertex number, x "),
        (4, "2 1 0 1 5", "4: this vertex line has 5 numbers, but 4 were expected"),
        (4, "3 1 0 1", "4: vertex 3 should be numbered 2 \\(numbering is consecutive\\)"),
        (3, "0 0 0 1", "4: vertex 2 should be numbered 1"),
        (2, "4 3 0 1", "2: the dimension must be 2, got 3"),
        (2, "4 2 0 2", "2: the number of boundary markers must be 0 or 1, got 2"),
        (2, "-4 2 0 1", "2: the number of vertices is negative"),
        (2, "4 2 0 1 7", r"2: the vertex header has 5 numbers, but at most 4 \(number of vertices"),
        (7, "5 1", "12: this segment line has 1 number, but 4 were expected"),
        (8, "1 1 2", "8: this segment line has 3 numbers, but 4 were expected"),
        (8, "0 1 2 1", "8: the first segment is numbered 0, but the vertices are numbered from 1"),
        (9, "2 2 5 1", "9: segment 2 has endpoint 5, but there are 4 vertices, numbered from 1"),
        (9, "2 0 3 1", "9: segment 2 has endpoint 0, but there are 4 vertices, numbered from 1"),
        (12, "", "12: the file ends, but the hole header should follow"),
        (12, "1", "12: the file ends, but hole 1 of 1 should follow"),
        (12, "x", "12: the number of holes 'x' is not an integer"),
    ],
)
def test_bad_poly_lines(line: int, text: str, message: str) -> None:
    bad(pdl.read_poly, box(line, text), message)


def test_truncated_files() -> None:
    cut = "\n".join(BOX.split("\n")[:9])
    bad(pdl.read_poly, cut, "9: the file ends, but segment 3 of 4 should follow")
    bad(pdl.read_poly, cut + "\n", "9: the file ends, but segment 3 of 4 should follow")
    bad(pdl.read_node, "3 2 0 0\n1 0 0\n2 1 0\n# the end\n", "4: the file ends, but vertex 3 of 3")


def test_first_vertex_numbered_neither_0_nor_1() -> None:
    bad(pdl.read_node, "2 2 0 0\n2 0 0\n3 1 1\n", "2: the first vertex is numbered 2, not 0 or 1")


def test_lines_after_the_last_section() -> None:
    bad(
        pdl.read_node,
        "1 2 0 0\n1 0 0\n\n# fine\n2 1 1  # not fine\n",
        "5: '2 1 1' follows the vertices, which end the file",
    )
    bad(
        pdl.read_poly,
        BOX + "1\n1 0.5 0.5 3 -1\n9\n",
        "15: '9' follows the regions, which end the file",
    )


def test_empty_file() -> None:
    bad(pdl.read_node, "", "1: the file ends, but the vertex header should follow")
    bad(pdl.read_ele, "# nothing\n\n", "2: the file ends, but the triangle header should follow")


def test_regions_bad_lines() -> None:
    bad(
        pdl.read_poly,
        BOX + "1\n1 0.5 0.5\n",
        "14: this region line has 3 numbers, but 4 or 5 were expected",
    )
    bad(
        pdl.read_poly,
        BOX + "2\n1 0.5 0.5 1 1\n",
        "14: the file ends, but region 2 of 2 should follow",
    )


def test_region_areas_of_zero_or_less_are_none() -> None:
    poly = pdl.read_poly(io.StringIO(BOX + "3\n1 .5 .5 7 -1\n2 .5 .5 7 0\n3 .5 .5 -2\n"))
    assert np.isnan(poly.regions[:, 3]).all()
    assert poly.regions[:, 2].tolist() == [7, 7, -2]


def test_comments_blank_lines_and_whitespace() -> None:
    text = (
        "#c\n\n  4\t2  0 1 # header\n"
        + "\n".join(
            f"{k + 1}\t{x}  {y}\t\t1#c" for k, (x, y) in enumerate([(0, 0), (1, 0), (1, 1), (0, 1)])
        )
        + "\n\n#\n4 1\n1 1 2 1\n2 2 3 1\n3 3 4 1\n4 4 1 1\n# holes:\n0\r\n"
    )
    assert_same(pdl.read_poly(io.StringIO(text)), pdl.read_poly(io.StringIO(BOX)))


def test_header_defaults() -> None:
    """Triangle fills a header's missing trailing fields: dimension 2, no attributes, no
    markers, 3 nodes per triangle."""
    node = pdl.read_node(io.StringIO("2\n0 0 0\n1 1 1\n"))
    assert node.first_index == 0 and node.vertex_markers is None
    assert node.point_attributes.shape == (2, 0)
    assert pdl.read_ele(io.StringIO("1\n0 0 1 2\n")).triangles.tolist() == [[0, 1, 2]]


def test_poly_without_vertices_and_without_node(tmp_path: Path) -> None:
    bad(
        pdl.read_poly,
        "0 2 0 0\n0 0\n0\n",
        "1: the file lists no vertices, so they must come from the .node",
    )
    path = tmp_path / "lonely.poly"
    path.write_text("0 2 0 0\n0 0\n0\n")
    with pytest.raises(
        ValueError, match=f"^{re.escape(str(path))}, line 1: .*lonely.node, which does not exist"
    ):
        pdl.read_poly(path)


def test_ele_errors(tmp_path: Path) -> None:
    bad(pdl.read_ele, "1 4 0\n1 1 2 3 4\n", "1: the nodes per triangle must be 3 or 6, got 4")
    bad(
        pdl.read_ele,
        "1 3 0\n1 1 0 3\n",
        "2: triangle 1 has node 0, but vertices are numbered from 1",
    )
    bad(pdl.read_ele, "1 3 0\n2 1 2 3\n", "2: the first triangle is numbered 2, not 0 or 1")
    with pytest.raises(
        ValueError,
        match=r"^<StringIO>, line 2: the first triangle is numbered 1, but first_index asks for "
        "numbering from 0",
    ):
        pdl.read_ele(io.StringIO("1 3 0\n1 1 2 3\n"), first_index=0)
    with pytest.raises(ValueError, match="first_index must be at most 1, got 2"):
        pdl.read_ele(io.StringIO("0 3 0\n"), first_index=2)
    # with a .node of the same name: its numbering and its count
    pdl.write_node(tmp_path / "m.node", [[0, 0], [1, 0], [0, 1]], first_index=0)
    (tmp_path / "m.ele").write_text("1 3 0\n1 1 2 3\n")
    with pytest.raises(
        ValueError,
        match=r"m.ele, line 2: the first triangle is numbered 1, but the .node file of the same "
        "name numbers from 0",
    ):
        pdl.read_ele(tmp_path / "m.ele")
    (tmp_path / "m.ele").write_text("1 3 0\n0 0 1 3\n")
    with pytest.raises(
        ValueError,
        match=r"m.ele, line 2: triangle 0 has node 3, but there are 3 vertices, numbered from 0",
    ):
        pdl.read_ele(tmp_path / "m.ele")
    (tmp_path / "m.ele").write_text("1 3 0\n0 0 1 2\n")
    assert pdl.read_ele(tmp_path / "m.ele").first_index == 0


def test_edge_errors() -> None:
    bad(
        pdl.read_edge,
        "1 0\n1 1 3 0.5 1\n",
        "2: edge 1 has a direction, so its second endpoint must be -1, got 3",
    )
    bad(
        pdl.read_edge,
        "1 0\n1 1 -1\n",
        "2: edge 1 has endpoint -1, but vertices are numbered from 1",
    )
    bad(pdl.read_edge, "1 0\n1 1 -1 nan 0\n", "2: the direction x 'nan' is not finite")
    bad(
        pdl.read_edge,
        "1 0\n1 1 -1 2\n",
        "2: this edge line has 4 numbers, but 3 or 5 were expected",
    )


def test_neigh_errors() -> None:
    bad(pdl.read_neigh, "1 4\n1 -1 -1 -1\n", "1: the neighbors per triangle must be 3, got 4")
    bad(
        pdl.read_neigh,
        "2 3\n0 1 -1 -1\n1 2 -1 -1\n",
        "3: triangle 1 has neighbor 2, but there are 2 triangles, numbered from 0",
    )
    bad(
        pdl.read_neigh,
        "1 3\n1 -2 -1 -1\n",
        "2: triangle 1 has neighbor -2, but there are 1 triangles, numbered from 1",
    )


@pytest.mark.parametrize(
    ("reader", "file", "message"),
    [
        (pdl.read_node, "box.1.ele", "1: the dimension must be 2, got 3"),
        (pdl.read_ele, "box.1.node", r"1: the triangle header has 4 numbers, but at most 3"),
        (pdl.read_poly, "box.1.ele", "1: the dimension must be 2, got 3"),
        (pdl.read_neigh, "box.1.ele", r"1: the neighbor header has 3 numbers, but at most 2"),
        (pdl.read_node, "box.1.poly", "2: '8 1' follows the vertices"),
        (pdl.read_edge, "box.1.node", r"1: the edge header has 4 numbers, but at most 2"),
    ],
)
def test_a_file_that_is_not_what_its_extension_says(reader: Any, file: str, message: str) -> None:
    path = os.path.join(DATA, file)
    with pytest.raises(ValueError, match=f"^{re.escape(path)}, line {message}"):
        reader(path)


def test_binary_files_and_missing_files(tmp_path: Path) -> None:
    path = os.path.join(DATA, "box.poly")
    with open(path, "rb") as file, pytest.raises(TypeError, match="text mode"):
        pdl.read_poly(file)  # type: ignore[arg-type]
    with pytest.raises(FileNotFoundError):
        pdl.read_node(tmp_path / "missing.node")
    (tmp_path / "junk.node").write_bytes(b"\x89PNG\r\n\x1a\n\x00\x00")
    with pytest.raises(
        ValueError, match=r"junk.node, line 1: the number of vertices .* is not an integer"
    ):
        pdl.read_node(tmp_path / "junk.node")


# -- bad arguments to the writers ---------------------------------------------------------------

SQUARE = [[0, 0], [1, 0], [1, 1], [0, 1]]


@pytest.mark.parametrize(
    ("call", "error", "message"),
    [
        (
            lambda f: pdl.write_node(f, [[0, 0], [1, np.inf]]),
            ValueError,
            r"points has a non-finite coordinate \(inf\) at row 1",
        ),
        (lambda f: pdl.write_node(f, [[0, 0, 0]]), ValueError, "points must have shape"),
        (
            lambda f: pdl.write_node(f, SQUARE, [[1], [2]]),
            ValueError,
            "point_attributes must have 4 rows",
        ),
        (
            lambda f: pdl.write_node(f, SQUARE, [1, 2, np.nan, 4]),
            ValueError,
            r"point_attributes has a non-finite value \(nan\) at row 2",
        ),
        (
            lambda f: pdl.write_node(f, SQUARE, vertex_markers=[1, 2, 3.5, 4]),
            ValueError,
            "vertex_markers must hold integers",
        ),
        (
            lambda f: pdl.write_node(f, SQUARE, vertex_markers=[1, 2, 3, 2**31]),
            ValueError,
            "vertex_markers has a value beyond a 32-bit integer at row 3",
        ),
        (
            lambda f: pdl.write_node(f, SQUARE, vertex_markers=["a", "b", "c", "d"]),
            TypeError,
            "vertex_markers must hold integers",
        ),
        (
            lambda f: pdl.write_node(f, SQUARE, first_index=2),
            ValueError,
            "first_index must be at most 1, got 2",
        ),
        (
            lambda f: pdl.write_node(f, SQUARE, first_index=True),
            TypeError,
            "first_index must be an integer",
        ),
        (
            lambda f: pdl.write_poly(f, SQUARE, [[0, 4]]),
            ValueError,
            r"segments has an index out of range \(4, for 4 points\) at row 0",
        ),
        (
            lambda f: pdl.write_poly(f, SQUARE, [[0, 1]], segment_markers=[1, 2]),
            ValueError,
            "segment_markers must have 1 rows",
        ),
        (
            lambda f: pdl.write_poly(f, SQUARE, [], holes=[[np.nan, 0]]),
            ValueError,
            "holes has a non-finite coordinate",
        ),
        (
            lambda f: pdl.write_poly(f, SQUARE, [], regions=[[0, 0, 1, 0]]),
            ValueError,
            "regions has a max_area of 0.0 at row 0",
        ),
        (
            lambda f: pdl.write_poly(f, SQUARE, [], regions=[[0, 0, 1, np.inf]]),
            ValueError,
            "regions has a max_area of inf at row 0",
        ),
        (
            lambda f: pdl.write_poly(f, SQUARE, [], regions=[[0, np.nan, 1, 1]]),
            ValueError,
            r"regions has a non-finite value \(nan\) at row 0",
        ),
        (
            lambda f: pdl.write_poly(f, SQUARE, [], regions=[[0, 0, 1]]),
            ValueError,
            r"regions must have shape \(k, 4\)",
        ),
        (
            lambda f: pdl.write_poly(f, None, [[0, -1]]),
            ValueError,
            r"segments has an index out of range \(-1, not >= 0\) at row 0",
        ),
        (
            lambda f: pdl.write_poly(f, None, [[0, 1]], vertex_markers=[1]),
            ValueError,
            "point_attributes and vertex_markers need points",
        ),
        (
            lambda f: pdl.write_ele(f, [[0, 1, 2, 3]]),
            ValueError,
            r"triangles must have shape \(k, 3 or 6\)",
        ),
        (
            lambda f: pdl.write_ele(f, [[0, 1, -2]]),
            ValueError,
            r"triangles has an index out of range \(-2, not >= 0\) at row 0",
        ),
        (
            lambda f: pdl.write_ele(f, [[0, 1, 2]], [[1.0], [2.0]]),
            ValueError,
            "triangle_attributes must have 1 rows",
        ),
        (
            lambda f: pdl.write_neigh(f, [[1, -1, -1], [0, 2, -1]]),
            ValueError,
            r"neighbors has an index out of range \(2, not in \[-1, 2\)\) at row 1",
        ),
        (lambda f: pdl.write_edge(f, [[0, -1]]), ValueError, "edges and rays disagree at row 0"),
        (
            lambda f: pdl.write_edge(f, [[0, 1]], rays=[[1.0, 0.0]]),
            ValueError,
            "edges and rays disagree at row 0",
        ),
        (
            lambda f: pdl.write_edge(f, [[0, -1]], rays=[[1.0, np.nan]]),
            ValueError,
            "edges and rays disagree at row 0",
        ),
        (
            lambda f: pdl.write_edge(f, [[-1, 2]]),
            ValueError,
            r"edges has an index out of range \(-1, not >= 0\) at row 0",
        ),
        (
            lambda f: pdl.write_edge(f, [[0, 1]], edge_markers=[[1, 2]]),
            ValueError,
            r"edge_markers must have shape \(k, 1\)",
        ),
    ],
)
def test_writers_refuse_bad_arguments(tmp_path: Path, call: Any, error: type, message: str) -> None:
    path = tmp_path / "out"
    with pytest.raises(error, match=message):
        call(path)
    assert not path.exists()  # nothing half-written


# -- meshing Triangle's files, and writing meshes as Triangle does ------------------------------

POLYS = [n for n in NAMES if os.path.exists(os.path.join(DATA, n + ".poly"))]


def area_of(points: np.ndarray, triangles: np.ndarray) -> float:
    a, b, c = (points[triangles[:, k]] for k in range(3))
    u, v = b - a, c - a
    return float(np.abs(u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0]).sum() / 2)


@pytest.mark.filterwarnings("ignore:points.*outside the domain")
@pytest.mark.parametrize("name", POLYS)
def test_triangles_example_polys_mesh_as_triangle_meshes_them(name: str) -> None:
    """Triangle's own examples (holes, regions, markers) as its -p: the same domain."""
    poly = pdl.read_poly(os.path.join(DATA, name + ".poly"))
    ours = pdl.ConstrainedDelaunay.from_poly(os.path.join(DATA, name + ".poly"))
    # Triangle on the file as we read it (its loader misreads 3-value region lines, as la's).
    given = {"vertices": poly.points.copy(), "segments": poly.segments.copy()}
    if len(poly.holes):
        given["holes"] = poly.holes.copy()
    if len(poly.regions):
        given["regions"] = np.nan_to_num(poly.regions, nan=0.0)
    theirs = triangle.triangulate(given, "pA")
    if "triangles" not in theirs:  # Triangle's -p eats everything (no segment encloses)
        assert ours.nsimplex == 0
        return
    assert ours.nsimplex == len(theirs["triangles"])
    assert area_of(ours.points, ours.simplices) == pytest.approx(
        area_of(theirs["vertices"], theirs["triangles"]), rel=1e-12
    )
    if len(poly.regions) and "triangle_attributes" in theirs:
        from matplotlib.tri import Triangulation

        t = theirs["triangles"]
        finder = Triangulation(*theirs["vertices"].T, t).get_trifinder()
        centroid = ours.points[ours.simplices].mean(axis=1)
        expected = theirs["triangle_attributes"].ravel()[finder(*centroid.T)]
        np.testing.assert_array_equal(ours.triangle_attributes, expected)


@pytest.mark.parametrize("first_index", [0, 1])
@pytest.mark.parametrize("quadratic", [False, True])
def test_a_mesh_written_as_triangle_writes_reads_back(tmp_path, first_index, quadratic) -> None:
    mesh = pdl.ConstrainedDelaunay.from_poly(os.path.join(DATA, "la.poly")).refine(max_area=5)
    mesh.write_triangle(tmp_path / "la", first_index=first_index, quadratic=quadratic)
    node = pdl.read_node(tmp_path / "la.node")
    ele = pdl.read_ele(tmp_path / "la.ele")
    edge = pdl.read_edge(tmp_path / "la.edge")
    neigh = pdl.read_neigh(tmp_path / "la.neigh")
    poly = pdl.read_poly(tmp_path / "la.poly")
    assert node.first_index == ele.first_index == first_index
    quad = mesh.quadratic() if quadratic else None
    np.testing.assert_array_equal(node.points, quad.points if quad else mesh.points)
    np.testing.assert_array_equal(
        node.vertex_markers, quad.point_markers if quad else mesh.point_markers
    )
    np.testing.assert_array_equal(ele.triangles[:, :3], mesh.simplices)
    np.testing.assert_array_equal(ele.triangle_attributes[:, 0], mesh.triangle_attributes)
    np.testing.assert_array_equal(edge.edges, mesh.edges)
    np.testing.assert_array_equal(edge.edge_markers, mesh.edge_markers)
    np.testing.assert_array_equal(neigh.neighbors, mesh.neighbors)
    np.testing.assert_array_equal(poly.segments, mesh.boundary_edges.edges)
    np.testing.assert_array_equal(poly.segment_markers, mesh.boundary_edges.markers)
    if quadratic:  # Triangle's -o2 order: node 3 + i is the midpoint opposite corner i
        p, t = node.points, ele.triangles
        for i in range(3):
            a, b = t[:, (i + 1) % 3], t[:, (i + 2) % 3]
            np.testing.assert_array_equal(p[t[:, 3 + i]], 0.5 * (p[a] + p[b]))
        ref = triangle.triangulate(triangle.get_data("la"), "pa5o2")
        rp, rt = ref["vertices"], ref["triangles"]
        np.testing.assert_allclose(rp[rt[:, 3]], 0.5 * (rp[rt[:, 1]] + rp[rt[:, 2]]))
    # Triangle takes the written files as its own input.
    given = {"vertices": node.points[: mesh.npoints].copy(), "segments": poly.segments.copy()}
    if len(poly.holes):
        given["holes"] = poly.holes.copy()
    again = triangle.triangulate(given, "p")
    assert area_of(again["vertices"], again["triangles"]) == pytest.approx(
        area_of(mesh.points, mesh.simplices), rel=1e-12
    )


# -- .area files (Triangle's -r -a) ----------------------------------------------------------


@settings(max_examples=40, deadline=None)
@given(
    st.lists(st.floats(1e-300, 1e300) | st.just(float("nan")), max_size=20),
    st.sampled_from([0, 1]),
)
def test_area_files_round_trip(bounds: list[float], first_index: int) -> None:
    out = io.StringIO()
    pdl.write_area(out, bounds, first_index=first_index)
    back = pdl.read_area(io.StringIO(out.getvalue()))
    assert back.dtype == np.float64 and not back.flags.writeable
    np.testing.assert_array_equal(back, bounds)  # NaN where NaN
    if bounds:  # the file's own numbering, told by its first triangle
        assert out.getvalue().split("\n")[1].split()[0] == str(first_index)
        np.testing.assert_array_equal(
            pdl.read_area(io.StringIO(out.getvalue()), first_index=first_index), bounds
        )


def test_the_shipped_area_file_reads_as_triangle_loads_it() -> None:
    raw = triangle.get_data("bbox.1")["triangle_max_area"][:, 0]
    ours = pdl.read_area(os.path.join(DATA, "bbox.1.area"))
    assert (raw <= 0).any() and (raw > 0).any()
    np.testing.assert_array_equal(ours, np.where(raw > 0, raw, np.nan))
    assert len(ours) == len(pdl.read_ele(os.path.join(DATA, "bbox.1.ele")).triangles)


def assert_within_old_bounds(
    old: pdl.ConstrainedDelaunay, bounds: np.ndarray, points: np.ndarray, triangles: np.ndarray
) -> None:
    """Each new triangle keeps the bound of the old triangle that holds its centroid."""
    a, b, c = (points[triangles[:, k]] for k in range(3))
    areas = np.abs((b - a)[:, 0] * (c - a)[:, 1] - (b - a)[:, 1] * (c - a)[:, 0]) / 2
    holder = old.find_simplex((a + b + c) / 3)
    assert (holder >= 0).all()
    bound = bounds[holder]
    bounded = ~np.isnan(bound)
    assert bounded.any() and (~bounded).any()  # both kinds of triangle are tested
    assert (areas[bounded] <= bound[bounded] * (1 + 1e-12)).all()


@pytest.mark.parametrize("first_index", [0, 1])
def test_an_area_file_refines_as_triangle_ra(tmp_path: Path, first_index: int) -> None:
    rng = np.random.default_rng(7)
    square = [[0.0, 0.0], [4.0, 0.0], [4.0, 4.0], [0.0, 4.0]]
    mesh = pdl.ConstrainedDelaunay(np.concatenate([square, rng.uniform(0.2, 3.8, (20, 2))]))
    bounds = np.where(
        rng.random(mesh.nsimplex) < 0.3, np.nan, rng.uniform(0.01, 0.2, mesh.nsimplex)
    )
    mesh.write_triangle(tmp_path / "m", first_index=first_index)
    pdl.write_area(tmp_path / "m.area", bounds, first_index=first_index)
    node, ele = pdl.read_node(tmp_path / "m.node"), pdl.read_ele(tmp_path / "m.ele")
    read = pdl.read_area(tmp_path / "m.area")  # numbered as m.node
    np.testing.assert_array_equal(ele.triangles, mesh.simplices)  # the bounds' rows
    np.testing.assert_array_equal(read, bounds)
    refined = mesh.refine(triangle_max_area=read)
    direct = mesh.refine(triangle_max_area=bounds)
    np.testing.assert_array_equal(refined.points, direct.points)
    np.testing.assert_array_equal(refined.simplices, direct.simplices)
    assert_within_old_bounds(mesh, bounds, refined.points, refined.simplices)
    # Triangle's loader reads the file as the same bounds (-1: none, its convention).
    from triangle.data import loads

    raw = loads(area=(tmp_path / "m.area").read_text())["triangle_max_area"][:, 0]
    np.testing.assert_array_equal(np.where(raw > 0, raw, np.nan), bounds)
    # Triangle's -ra refines to one bound per triangle as we do (with bounds that differ from
    # triangle to triangle, its refinement does not keep every new triangle below the bound of
    # the old triangle holding its centroid, so the property is checked on ours alone).
    pdl.write_area(tmp_path / "one.area", np.full(mesh.nsimplex, 0.05))
    one = loads(area=(tmp_path / "one.area").read_text())["triangle_max_area"]
    theirs = triangle.triangulate(
        {
            "vertices": node.points.copy(),
            "triangles": ele.triangles.copy(),
            "triangle_max_area": one,
        },
        "ra",
    )
    ours = mesh.refine(triangle_max_area=pdl.read_area(tmp_path / "one.area"))
    for points, triangles in (
        (theirs["vertices"], theirs["triangles"]),
        (ours.points, ours.simplices),
    ):
        assert area_of(points, triangles) == pytest.approx(16.0)
        a, b, c = (points[triangles[:, k]] for k in range(3))
        areas = np.abs((b - a)[:, 0] * (c - a)[:, 1] - (b - a)[:, 1] * (c - a)[:, 0]) / 2
        assert areas.max() <= 0.05


def test_area_file_errors() -> None:
    bad(pdl.read_area, "2\n1 0.5\n", "2: the file ends, but triangle 2 of 2 should follow")
    bad(pdl.read_area, "2\n1 0.5\n2 big\n", "3: the maximum area 'big' is not a number")
    bad(pdl.read_area, "1\n1 inf\n", "2: the maximum area 'inf' is not finite")
    bad(pdl.read_area, "2\n1 0.5\n3 0.5\n", "3: triangle 3 should be numbered 2")
    bad(pdl.read_area, "1\n1 0.5 7\n", "2: this triangle line has 3 numbers, but 2 were expected")
    bad(pdl.read_area, "1 3\n1 0.5\n", "1: the area header has 2 numbers, but at most 1")
    with pytest.raises(ValueError, match=r"first triangle is numbered 1, but first_index asks"):
        pdl.read_area(io.StringIO("1\n1 0.5\n"), first_index=0)


@pytest.mark.parametrize(
    ("value", "message"),
    [
        ([0.5, 0.0], r"max_areas has 0.0 at row 1: a bound must be positive and finite"),
        ([-1.0], r"max_areas has -1.0 at row 0"),
        ([np.inf], r"max_areas has inf at row 0"),
        ([[0.5]], r"max_areas must have shape \(m,\), got shape \(1, 1\)"),
        (["a"], r"max_areas must hold real numbers"),
    ],
)
def test_write_area_refuses_bad_bounds(value: Any, message: str) -> None:
    out = io.StringIO()
    with pytest.raises(ValueError, match=message):
        pdl.write_area(out, value)
    assert out.getvalue() == ""
