#include "arrays.hpp"
#include "pydelaunay/convex_cells.hpp"
#include "pydelaunay/domain_cells.hpp"
#include "pydelaunay/voronoi_topology.hpp"
#include "views.hpp"

namespace pydelaunay {
namespace {

VoronoiTopology voronoi_topology_of(const PointArray& points, const IndexArray& simplices,
                                    const IndexArray& neighbors) {
    const TriangulationView tri = triangulation(points, simplices, neighbors);
    return without_gil([&] { return voronoi_topology(tri); });
}

Cells convex_cells_of(const PointArray& points, const IndexArray& neighbor_offsets,
                      const IndexArray& neighbor_indices, const IndexArray& region_offsets,
                      const IndexArray& region_vertices, const PointArray& vertices, const PointArray& clip,
                      const py::object& progress, bool check_interrupts) {
    require_points(points, "points");
    require_points(clip, "clip");
    const CellInput in{points.data(), static_cast<std::size_t>(points.shape(0)),
                       graph(neighbor_offsets, neighbor_indices), graph(region_offsets, region_vertices),
                       vertices.data()};
    Watch watch(progress_reporter(progress, check_interrupts));
    return without_gil(
        [&] { return convex_cells(in, clip.data(), static_cast<std::size_t>(clip.shape(0)), watch); });
}

Cells triangulation_cells_of(const PointArray& points, const IndexArray& simplices,
                             const IndexArray& neighbors, const PointArray& clip, const py::object& progress,
                             bool check_interrupts) {
    const TriangulationView tri = triangulation(points, simplices, neighbors);
    require_points(clip, "clip");
    Watch watch(progress_reporter(progress, check_interrupts));
    return without_gil([&] {
        return triangulation_cells(tri, clip.data(), static_cast<std::size_t>(clip.shape(0)), watch);
    });
}

MultiPolygons clip_cells_to_domain_of(const IndexArray& offsets, const PointArray& coords,
                                      const PointArray& domain_points, const IndexArray& edges,
                                      const py::array_t<std::uint8_t, py::array::c_style>& probe_inside,
                                      const py::object& progress, bool check_interrupts) {
    const Domain domain{domain_points.data(), edges.data(), pairs(edges, "edges")};
    const RaggedView<double> cells{offsets.data(), coords.data()};
    const auto n = static_cast<std::size_t>(offsets.shape(0) - 1);
    Watch watch(progress_reporter(progress, check_interrupts));
    return without_gil([&] { return clip_cells_to_domain(cells, n, domain, probe_inside.data(), watch); });
}

}  // namespace

void bind_voronoi(py::module_& m) {
    py::class_<VoronoiTopology> topology(m, "VoronoiTopology", "The Voronoi diagram of a triangulation.");
    def_array(topology, "triangle_vertex", &VoronoiTopology::triangle_vertex, 1,
              "(m,) Voronoi vertex of each triangle");
    def_array(topology, "vertex_triangle", &VoronoiTopology::vertex_triangle, 1,
              "(v,) the lowest triangle of each Voronoi vertex");
    def_array(topology, "vertices", &VoronoiTopology::vertices, 2, "(v, 2) circumcentres");
    def_array(topology, "ridge_points", &VoronoiTopology::ridge_points, 2,
              "(r, 2) the two points of each ridge");
    def_array(topology, "ridge_vertices", &VoronoiTopology::ridge_vertices, 2,
              "(r, 2) the two Voronoi vertices of each ridge, -1 first for a ray");
    def_ragged(topology, "region_vertices", "region_offsets", &VoronoiTopology::regions, 1,
               "each point's Voronoi vertices counter-clockwise, -1 first when unbounded");

    py::class_<Cells> cells(m, "Cells", "One counter-clockwise ring per site, empty where its cell is.");
    def_ragged(cells, "coords", "offsets", &Cells::rings, 2, "(total, 2) ring points, site after site");
    def_array(cells, "areas", &Cells::areas, 1, "(n,) the area of each cell");

    py::class_<MultiPolygons> polygons(m, "MultiPolygons",
                                       "Cells with holes and parts, nested as in GeoArrow.");
    def_array(polygons, "cell_offsets", &MultiPolygons::cell_offsets, 1, "(n + 1,) into the parts");
    def_array(polygons, "part_offsets", &MultiPolygons::part_offsets, 1, "(p + 1,) into the rings");
    def_array(polygons, "ring_offsets", &MultiPolygons::ring_offsets, 1, "(r + 1,) into the coordinates");
    def_array(polygons, "coords", &MultiPolygons::coords, 2, "(total, 2) ring points");
    def_array(polygons, "areas", &MultiPolygons::areas, 1, "(n,) the area of each cell, holes subtracted");

    m.def("voronoi_topology", &voronoi_topology_of, py::arg("points").noconvert(),
          py::arg("simplices").noconvert(), py::arg("neighbors").noconvert());
    m.def("convex_cells", &convex_cells_of, py::arg("points").noconvert(),
          py::arg("neighbor_offsets").noconvert(), py::arg("neighbor_indices").noconvert(),
          py::arg("region_offsets").noconvert(), py::arg("region_vertices").noconvert(),
          py::arg("vertices").noconvert(), py::arg("clip").noconvert(), py::arg("progress") = py::none(),
          py::arg("check_interrupts") = false);
    m.def("triangulation_cells", &triangulation_cells_of, py::arg("points").noconvert(),
          py::arg("simplices").noconvert(), py::arg("neighbors").noconvert(), py::arg("clip").noconvert(),
          py::arg("progress") = py::none(), py::arg("check_interrupts") = false);
    m.def("clip_cells_to_domain", &clip_cells_to_domain_of, py::arg("offsets").noconvert(),
          py::arg("coords").noconvert(), py::arg("domain_points").noconvert(), py::arg("edges").noconvert(),
          py::arg("probe_inside").noconvert(), py::arg("progress") = py::none(),
          py::arg("check_interrupts") = false);
}

}  // namespace pydelaunay
