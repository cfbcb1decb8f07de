#include <string>

#include "arrays.hpp"
#include "pydelaunay/mesh_data.hpp"

namespace pydelaunay {
namespace {

using IndexArray = py::array_t<Index, py::array::c_style>;

void require_shape(const IndexArray& a, py::ssize_t width, const char* name) {
    const bool fits = width == 1 ? a.ndim() == 1 : a.ndim() == 2 && a.shape(1) == width;
    if (!fits)
        throw std::invalid_argument(std::string(name) + " must have " + std::to_string(width) + " column(s)");
}

MeshData compute(const IndexArray& simplices, const IndexArray& neighbors, std::size_t points,
                 const IndexArray& constraint_edges, const IndexArray& constraint_source,
                 const IndexArray& vertex_markers, const IndexArray& segment_markers) {
    require_shape(simplices, 3, "simplices");
    require_shape(neighbors, 3, "neighbors");
    if (neighbors.shape(0) != simplices.shape(0))
        throw std::invalid_argument("neighbors must have one row per triangle");
    require_shape(constraint_edges, 2, "constraint_edges");
    require_shape(constraint_source, 1, "constraint_source");
    require_shape(vertex_markers, 1, "vertex_markers");
    require_shape(segment_markers, 1, "segment_markers");
    if (constraint_source.shape(0) != constraint_edges.shape(0))
        throw std::invalid_argument("constraint_source must have one entry per constraint edge");
    MeshDataInput in;
    in.simplices = simplices.data();
    in.neighbors = neighbors.data();
    in.triangles = static_cast<std::size_t>(simplices.shape(0));
    in.points = points;
    in.input_points = static_cast<std::size_t>(vertex_markers.shape(0));
    in.pieces = constraint_edges.data();
    in.piece_source = constraint_source.data();
    in.piece_count = static_cast<std::size_t>(constraint_edges.shape(0));
    in.vertex_markers = vertex_markers.data();
    in.segment_markers = segment_markers.data();
    in.segments = static_cast<std::size_t>(segment_markers.shape(0));
    py::gil_scoped_release release;
    check_mesh_data_input(in);
    return mesh_data(in);
}

}  // namespace

void bind_mesh_data(py::module_& m) {
    py::class_<MeshData> data(m, "MeshData");
    def_array(data, "edges", &MeshData::edges, 2, "(e, 2) every edge once, lower index first");
    def_array(data, "edge_sides", &MeshData::edge_sides, 2,
              "(e, 2) the owning side and the other, 3 row + i (-1: none)");
    def_array(data, "edge_source", &MeshData::edge_source, 1, "(e,) piece source, -1 hull, NO_INDEX none");
    def_array(data, "edge_markers", &MeshData::edge_markers, 1);
    def_array(data, "point_markers", &MeshData::point_markers, 1);
    def_array(data, "point_kind", &MeshData::point_kind, 1);
    def_array(data, "point_segment", &MeshData::point_segment, 1);
    def_array(data, "facet_edge", &MeshData::facet_edge, 1, "(f,) the boundary and constrained edges");
    def_array(data, "facet_ends", &MeshData::facet_ends, 2, "(f, 2) first triangle on the left");
    def_array(data, "facet_triangles", &MeshData::facet_triangles, 2);
    def_array(data, "facet_sides", &MeshData::facet_sides, 2);
    m.def("mesh_data", &compute, py::arg("simplices").noconvert(), py::arg("neighbors").noconvert(),
          py::arg("points"), py::arg("constraint_edges").noconvert(),
          py::arg("constraint_source").noconvert(), py::arg("vertex_markers").noconvert(),
          py::arg("segment_markers").noconvert(),
          "Edges, their sources and markers, point markers and kinds, boundary facets: one pass.");
}

}  // namespace pydelaunay
