"""Meshes handed to the real consumers: meshio files read back, Gmsh's own reader, and a
scikit-fem solver converging on our meshes with boundary conditions selected by marker."""

from __future__ import annotations

import numpy as np
import pytest

import pydelaunay as pdl
from cdt_helpers import pslg, square

meshio = pytest.importorskip("meshio")

L_OUTER = np.array([[0, 0], [2, 0], [2, 1], [1, 1], [1, 2], [0, 2]], dtype=float)
L_HOLE = square(0.3, 0.6)
#: Markers: 1 on the two long outer sides (Dirichlet), 2 on the other outer sides and 3 on
#: the hole (Neumann).
L_MARKERS = np.array([1, 2, 2, 2, 2, 1, 3, 3, 3, 3])


def l_with_hole(max_area: float) -> pdl.ConstrainedDelaunay:
    points, segments = pslg([L_OUTER, L_HOLE])
    return pdl.ConstrainedDelaunay(
        points,
        segments,
        holes=[[0.45, 0.45]],
        segment_markers=L_MARKERS,
        point_attributes=np.stack([points[:, 0], points[:, 1] ** 2], axis=1),
        regions=[(1.5, 0.5, 4), (0.5, 1.5, 4)],
    ).refine(min_angle=20, max_area=max_area)


@pytest.fixture(scope="module")
def mesh() -> pdl.ConstrainedDelaunay:
    return l_with_hole(0.01)


@pytest.mark.parametrize(
    ("suffix", "file_format"), [(".msh", "gmsh22"), (".msh", "gmsh"), (".vtu", None)]
)
@pytest.mark.parametrize("quadratic", [False, True])
def test_files_read_back_with_the_same_points_cells_and_markers(
    tmp_path, mesh, suffix, file_format, quadratic
) -> None:
    path = tmp_path / f"plate{suffix}"
    pdl.write_mesh(path, mesh, file_format, quadratic=quadratic)
    back = pdl.read_mesh(path)
    quad = mesh.quadratic() if quadratic else None
    points = quad.points if quad else mesh.points
    np.testing.assert_array_equal(back.points, points)
    np.testing.assert_array_equal(back.triangles, quad.triangles if quad else mesh.simplices)
    np.testing.assert_array_equal(back.edges, mesh.boundary_edges.edges)
    np.testing.assert_array_equal(back.edge_markers, mesh.boundary_edges.markers)
    np.testing.assert_array_equal(back.triangle_physical, mesh.triangle_attributes.astype(int))
    if suffix == ".vtu":  # Gmsh files hold no point data of ours
        np.testing.assert_array_equal(
            back.point_markers, quad.point_markers if quad else mesh.point_markers
        )
        np.testing.assert_array_equal(
            back.point_attributes, quad.point_attributes if quad else mesh.point_attributes
        )
        np.testing.assert_array_equal(back.triangle_attributes, mesh.triangle_attributes)


@pytest.mark.parametrize("file_format", ["gmsh22", "gmsh"])
def test_gmsh_opens_the_file_and_reports_the_same_physical_groups(
    tmp_path, mesh, file_format
) -> None:
    gmsh = pytest.importorskip("gmsh")
    path = tmp_path / "plate.msh"
    pdl.write_mesh(path, mesh, file_format)
    gmsh.initialize()
    try:
        gmsh.option.setNumber("General.Terminal", 0)
        gmsh.open(str(path))
        groups = set(gmsh.model.getPhysicalGroups())
        _, _, nodes = gmsh.model.mesh.getElements(2)
        triangles = np.asarray(nodes[0], dtype=np.int64).reshape(-1, 3) - 1
        edges_by_marker = {}
        for dim, tag in groups:
            if dim != 1:
                continue
            found = []
            for entity in gmsh.model.getEntitiesForPhysicalGroup(dim, tag):
                _, _, line_nodes = gmsh.model.mesh.getElements(1, entity)
                found.append(np.asarray(line_nodes[0], dtype=np.int64).reshape(-1, 2) - 1)
            edges_by_marker[tag] = np.concatenate(found)
    finally:
        gmsh.finalize()
    expected = {(2, int(a)) for a in np.unique(mesh.triangle_attributes)}
    facets = mesh.boundary_edges
    expected |= {(1, int(m)) for m in np.unique(facets.markers)}
    assert groups == expected
    # Gmsh's node tags are our rows + 1: the same triangles, and each group's edges.
    assert sorted(map(tuple, np.sort(triangles, axis=1).tolist())) == sorted(
        map(tuple, np.sort(mesh.simplices, axis=1).tolist())
    )
    for marker, edges in edges_by_marker.items():
        ours = facets.edges[facets.markers == marker]
        assert sorted(map(tuple, np.sort(edges, axis=1).tolist())) == sorted(
            map(tuple, np.sort(ours, axis=1).tolist())
        )


def test_a_file_that_is_not_a_mesh_is_a_value_error(tmp_path) -> None:
    path = tmp_path / "bad.msh"
    path.write_text("this is not gmsh\n")
    with pytest.raises(ValueError, match=r"bad\.msh: not a mesh meshio can read"):
        pdl.read_mesh(path)


def test_a_mesh_without_triangles_is_a_value_error(tmp_path) -> None:
    path = tmp_path / "lines.vtu"
    meshio.write(path, meshio.Mesh(np.zeros((2, 3)), [("line", np.array([[0, 1]]))]))
    with pytest.raises(ValueError, match=r"lines\.vtu: holds no triangle cells"):
        pdl.read_mesh(path)


# -- scikit-fem --------------------------------------------------------------------------------


def exact(x, y):
    """Harmonic: -Δu = 0, so only the boundary conditions drive the solution."""
    return np.sin(x) * np.exp(y)


def poisson_error(mesh: pdl.ConstrainedDelaunay, quadratic: bool) -> float:
    """L2 error of the finite-element solution with u = exact on the markers-1 edges and
    du/dn = grad(exact).n on the markers-2 and -3 edges (outer sides and the hole)."""
    skfem = pytest.importorskip("skfem")
    from skfem.helpers import dot, grad
    from skfem.io.meshio import from_meshio

    handed = mesh.to_meshio(quadratic=quadratic, cell_sets=True)
    if quadratic:  # scikit-fem matches boundary facets by their two end nodes ("line")
        handed.cells[1] = meshio.CellBlock("line", handed.cells[1].data[:, :2])
    m = from_meshio(handed)
    assert type(m).__name__ == ("MeshTri2" if quadratic else "MeshTri1")
    element = skfem.ElementTriP2() if quadratic else skfem.ElementTriP1()
    basis = skfem.Basis(m, element)

    @skfem.BilinearForm
    def laplace(u, v, _):
        return dot(grad(u), grad(v))

    @skfem.LinearForm
    def flux(v, w):
        x, y = w.x
        return (np.cos(x) * np.exp(y) * w.n[0] + np.sin(x) * np.exp(y) * w.n[1]) * v

    neumann = np.concatenate([m.boundaries["boundary:2"], m.boundaries["boundary:3"]])
    facets = skfem.FacetBasis(m, element, facets=neumann)
    A, b = laplace.assemble(basis), flux.assemble(facets)
    dirichlet = basis.get_dofs(m.boundaries["boundary:1"])
    u = basis.project(lambda x: exact(*x))
    u = skfem.solve(*skfem.condense(A, b, x=u, D=dirichlet))

    @skfem.Functional
    def squared_error(w):
        return (w["u"] - exact(*w.x)) ** 2

    return float(np.sqrt(squared_error.assemble(basis, u=basis.interpolate(u))))


def test_scikit_fem_converges_at_second_order_on_refined_meshes() -> None:
    areas = [0.02, 0.005, 0.00125]
    meshes = [l_with_hole(a) for a in areas]
    errors = [poisson_error(m, quadratic=False) for m in meshes]
    h = [np.sqrt(a) for a in areas]
    orders = np.diff(np.log(errors)) / np.diff(np.log(h))
    assert (orders > 1.7).all(), (errors, orders)
    # The quadratic mesh, once: third order in L2 for a smooth solution, and far smaller.
    quadratic = poisson_error(meshes[1], quadratic=True)
    assert quadratic < errors[1] / 20, (quadratic, errors)


def test_pyvista_gets_the_cells_and_their_data(mesh) -> None:
    pyvista = pytest.importorskip("pyvista")
    grid = mesh.to_pyvista()
    assert isinstance(grid, pyvista.UnstructuredGrid)
    assert grid.n_points == mesh.npoints
    assert grid.n_cells == mesh.nsimplex + len(mesh.boundary_edges)
    np.testing.assert_array_equal(grid.points[:, :2], mesh.points)
    physical = np.asarray(grid.cell_data["gmsh:physical"])
    np.testing.assert_array_equal(
        physical, np.concatenate([mesh.triangle_attributes, mesh.boundary_edges.markers])
    )
    np.testing.assert_array_equal(grid.point_data["point_markers"], mesh.point_markers)
    triangles = grid.cells_dict[pyvista.CellType.TRIANGLE]
    np.testing.assert_array_equal(triangles, mesh.simplices)
