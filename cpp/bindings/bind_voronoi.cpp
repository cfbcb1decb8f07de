#include "arrays.hpp"
#include "pydelaunay/voronoi.hpp"

namespace pydelaunay {
namespace {

using IndexArray = py::array_t<Index, py::array::c_style>;

py::ssize_t rows(const py::array& a) { return static_cast<py::ssize_t>(a.shape(0)); }

template <class T, class A>
py::array_t<T> ragged_values(std::vector<T, A>&& values, py::ssize_t width) {
    const auto r = static_cast<py::ssize_t>(values.size()) / width;
    return width == 1 ? to_numpy(std::move(values), {r}) : to_numpy(std::move(values), {r, width});
}

// Returns a dict of the topology arrays (see VoronoiTopology).
py::dict topology(const PointArray& points, const IndexArray& simplices, const IndexArray& neighbors,
                  const IndexArray& vertex_of_point) {
    require_points(points, "points");
    const TriangulationView tri{
        points.data(),    static_cast<std::size_t>(rows(points)),    simplices.data(),
        neighbors.data(), static_cast<std::size_t>(rows(simplices)), vertex_of_point.data()};
    VoronoiTopology t;
    {
        py::gil_scoped_release release;
        t = voronoi_topology(tri);
    }
    py::dict out;
    out["triangle_vertex"] = ragged_values(std::move(t.triangle_vertex), 1);
    out["vertex_triangle"] = ragged_values(std::move(t.vertex_triangle), 1);
    out["vertices"] = ragged_values(std::move(t.vertices), 2);
    out["ridge_points"] = ragged_values(std::move(t.ridge_points), 2);
    out["ridge_vertices"] = ragged_values(std::move(t.ridge_vertices), 2);
    out["region_offsets"] = ragged_values(std::move(t.regions.offsets), 1);
    out["region_vertices"] = ragged_values(std::move(t.regions.values), 1);
    return out;
}

// Runs compute(areas) -> Ragged<double> without the GIL; returns (offsets, coords, areas).
template <class Compute>
py::tuple rings_and_areas(Compute compute) {
    Ragged<double> out;
    std::vector<double> areas;
    {
        py::gil_scoped_release release;
        out = compute(areas);
    }
    return py::make_tuple(ragged_values(std::move(out.offsets), 1), ragged_values(std::move(out.values), 2),
                          ragged_values(std::move(areas), 1));
}

// Returns (offsets, coords, areas): one ring per site.
py::tuple cells(const PointArray& points, const IndexArray& neighbor_offsets,
                const IndexArray& neighbor_indices, const IndexArray& region_offsets,
                const IndexArray& region_vertices, const PointArray& vertices, const PointArray& clip) {
    require_points(points, "points");
    require_points(clip, "clip");
    const CellInput in{points.data(),
                       static_cast<std::size_t>(rows(points)),
                       {neighbor_offsets.data(), neighbor_indices.data()},
                       {region_offsets.data(), region_vertices.data()},
                       vertices.data()};
    return rings_and_areas([&](std::vector<double>& areas) {
        return convex_cells(in, clip.data(), static_cast<std::size_t>(rows(clip)), areas);
    });
}

// Returns (offsets, coords, areas): one ring per point, straight from the triangulation.
py::tuple fan_cells(const PointArray& points, const IndexArray& simplices, const IndexArray& neighbors,
                    const PointArray& clip) {
    require_points(points, "points");
    require_points(clip, "clip");
    const TriangulationView tri{points.data(),    static_cast<std::size_t>(rows(points)),    simplices.data(),
                                neighbors.data(), static_cast<std::size_t>(rows(simplices)), nullptr};
    return rings_and_areas([&](std::vector<double>& areas) {
        return triangulation_cells(tri, clip.data(), static_cast<std::size_t>(rows(clip)), areas);
    });
}

// Returns (cell_parts, part_rings, ring_coords, coords, areas), nested as in MultiPolygons.
py::tuple clip_to_domain(const IndexArray& offsets, const PointArray& coords, const PointArray& domain_points,
                         const IndexArray& edges,
                         const py::array_t<std::uint8_t, py::array::c_style>& probe) {
    const Domain domain{domain_points.data(), edges.data(), static_cast<std::size_t>(rows(edges))};
    MultiPolygons out;
    {
        py::gil_scoped_release release;
        out = clip_cells_to_domain({offsets.data(), coords.data()},
                                   static_cast<std::size_t>(rows(offsets) - 1), domain, probe.data());
    }
    return py::make_tuple(ragged_values(std::move(out.cell_parts), 1),
                          ragged_values(std::move(out.part_rings), 1),
                          ragged_values(std::move(out.ring_coords), 1),
                          ragged_values(std::move(out.coords), 2), ragged_values(std::move(out.areas), 1));
}

}  // namespace

void bind_voronoi(py::module_& m) {
    m.def("voronoi_topology", &topology, py::arg("points").noconvert(), py::arg("simplices").noconvert(),
          py::arg("neighbors").noconvert(), py::arg("vertex_of_point").noconvert());
    m.def("convex_cells", &cells, py::arg("points").noconvert(), py::arg("neighbor_offsets").noconvert(),
          py::arg("neighbor_indices").noconvert(), py::arg("region_offsets").noconvert(),
          py::arg("region_vertices").noconvert(), py::arg("vertices").noconvert(),
          py::arg("clip").noconvert());
    m.def("triangulation_cells", &fan_cells, py::arg("points").noconvert(), py::arg("simplices").noconvert(),
          py::arg("neighbors").noconvert(), py::arg("clip").noconvert());
    m.def("clip_cells_to_domain", &clip_to_domain, py::arg("offsets").noconvert(),
          py::arg("coords").noconvert(), py::arg("domain_points").noconvert(), py::arg("edges").noconvert(),
          py::arg("probe_inside").noconvert());
}

}  // namespace pydelaunay
