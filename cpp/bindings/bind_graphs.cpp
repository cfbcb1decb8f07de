#include "arrays.hpp"
#include "pydelaunay/graphs.hpp"
#include "views.hpp"

namespace pydelaunay {
namespace {

py::ssize_t ssize(std::size_t n) { return static_cast<py::ssize_t>(n); }

py::array_t<Index> edge_array(std::vector<Index>&& edges) {
    const std::size_t e = edges.size() / 2;
    return to_numpy(std::move(edges), {ssize(e), 2});
}

Adjacency adjacency_of(const IndexArray& edges, std::size_t n) {
    const std::size_t m = pairs(edges, "edges");
    return without_gil([&] { return adjacency(edges.data(), m, n); });
}

Adjacency triangle_adjacency_of(const IndexArray& simplices, const IndexArray& neighbors, std::size_t n,
                                bool check_interrupts) {
    const TriangulationView tri = triangulation(simplices, neighbors, n);
    Watch watch(progress_reporter(py::none(), check_interrupts));
    return without_gil([&] { return triangle_adjacency(tri, watch); });
}

py::array_t<Index> triangle_edges_of(const IndexArray& simplices, const IndexArray& neighbors) {
    const TriangulationView tri = triangulation(simplices, neighbors, 0);
    return edge_array(without_gil([&] { return triangle_edges(tri); }));
}

py::array_t<Index> tree_candidates_of(const PointArray& points, const IndexArray& simplices,
                                      const IndexArray& neighbors, bool check_interrupts) {
    const TriangulationView tri = triangulation(points, simplices, neighbors);
    Watch watch(progress_reporter(py::none(), check_interrupts));
    return edge_array(without_gil([&] { return tree_candidates(tri, watch); }));
}

SpanningTree euclidean_mst_of(const PointArray& points, const IndexArray& edges, const py::object& progress,
                              bool check_interrupts) {
    require_points(points, "points");
    const std::size_t m = pairs(edges, "edges");
    Watch watch(progress_reporter(progress, check_interrupts));
    return without_gil([&] {
        return euclidean_mst(points.data(), edges.data(), m, static_cast<std::size_t>(points.shape(0)),
                             watch);
    });
}

RelativeNeighborhood relative_neighborhood_graph_of(const PointArray& points, const IndexArray& indptr,
                                                    const IndexArray& indices, const IndexArray& edges) {
    require_points(points, "points");
    const std::size_t m = pairs(edges, "edges");
    const Graph g = graph(indptr, indices);
    return without_gil([&] {
        return relative_neighborhood_graph(points.data(), g, edges.data(), m,
                                           static_cast<std::size_t>(points.shape(0)));
    });
}

}  // namespace

void bind_graphs(py::module_& m) {
    py::class_<Adjacency> adjacency_class(m, "Adjacency", "A graph in compressed rows, each row ascending.");
    def_ragged(adjacency_class, "indices", "indptr", &Adjacency::neighbors, 1,
               "the neighbours of v are indices[indptr[v]:indptr[v + 1]]");

    py::class_<SpanningTree> tree(m, "SpanningTree", "A minimum spanning tree (or forest).");
    def_array(tree, "edges", &SpanningTree::edges, 2, "(t, 2) lower index first, by length then indices");
    def_array(tree, "lengths", &SpanningTree::lengths, 1, "(t,) edge lengths");

    py::class_<RelativeNeighborhood> rng(m, "RelativeNeighborhood",
                                         "Which candidate edges are relative-neighbourhood edges.");
    def_array(rng, "keep", &RelativeNeighborhood::keep, 1, "(m,) 1 for an edge kept");
    def_array(rng, "doubtful", &RelativeNeighborhood::doubtful, 2,
              "(d, 2) edge and point, kept, to decide exactly");

    m.def("adjacency", &adjacency_of, py::arg("edges").noconvert(), py::arg("n"));
    m.def("triangle_adjacency", &triangle_adjacency_of, py::arg("simplices").noconvert(),
          py::arg("neighbors").noconvert(), py::arg("n"), py::arg("check_interrupts") = false);
    m.def("triangle_edges", &triangle_edges_of, py::arg("simplices").noconvert(),
          py::arg("neighbors").noconvert());
    m.def("tree_candidates", &tree_candidates_of, py::arg("points").noconvert(),
          py::arg("simplices").noconvert(), py::arg("neighbors").noconvert(),
          py::arg("check_interrupts") = false);
    m.def("euclidean_mst", &euclidean_mst_of, py::arg("points").noconvert(), py::arg("edges").noconvert(),
          py::arg("progress") = py::none(), py::arg("check_interrupts") = false);
    m.def("relative_neighborhood_graph", &relative_neighborhood_graph_of, py::arg("points").noconvert(),
          py::arg("indptr").noconvert(), py::arg("indices").noconvert(), py::arg("edges").noconvert());
}

}  // namespace pydelaunay
