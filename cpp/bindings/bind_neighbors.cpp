#include <pybind11/stl.h>

#include <optional>
#include <thread>

#include "arrays.hpp"
#include "pydelaunay/neighbors.hpp"
#include "pydelaunay/spatial_sort.hpp"
#include "views.hpp"

namespace pydelaunay {
namespace {

KnnResult knn_of(const PointArray& points, const IndexArray& indptr, const IndexArray& indices,
                 const std::optional<IndexArray>& group_indptr,
                 const std::optional<IndexArray>& group_indices, const PointArray& queries,
                 const IndexArray& start, const std::optional<IndexArray>& exclude,
                 const std::optional<IndexArray>& order, std::size_t k,
                 const std::optional<IndexArray>& labels, const py::object& progress, bool check_interrupts) {
    require_points(points, "points");
    require_points(queries, "queries");
    const std::size_t n = static_cast<std::size_t>(points.shape(0)),
                      q = static_cast<std::size_t>(queries.shape(0));
    if (static_cast<bool>(group_indptr) != static_cast<bool>(group_indices) ||
        (group_indptr && static_cast<std::size_t>(group_indptr->size()) != n + 1) ||
        static_cast<std::size_t>(start.size()) != q ||
        (exclude && static_cast<std::size_t>(exclude->size()) != q) ||
        (order && static_cast<std::size_t>(order->size()) != q) ||
        (labels && (static_cast<std::size_t>(labels->size()) != n || group_indptr)))
        throw std::invalid_argument("knn: inconsistent array lengths");
    const Graph g = graph(indptr, indices);
    const Graph groups = group_indptr ? graph(*group_indptr, *group_indices) : Graph{};
    const KnnQuery query{queries.data(), start.data(), exclude ? exclude->data() : nullptr,
                         order ? order->data() : nullptr, q};
    Watch watch(progress_reporter(progress, check_interrupts));
    return without_gil([&] {
        return knn(points.data(), n, g, groups, labels ? labels->data() : nullptr, query, k,
                   std::thread::hardware_concurrency(), watch);
    });
}

KnnResult nearest_by_triangles_of(const PointArray& points, const IndexArray& simplices,
                                  const IndexArray& neighbors) {
    const TriangulationView tri = triangulation(points, simplices, neighbors);
    return without_gil([&] { return nearest_by_triangles(tri); });
}

KnnResult nearest_by_edges_of(const PointArray& points, const IndexArray& edges) {
    require_points(points, "points");
    const std::size_t m = pairs(edges, "edges"), n = static_cast<std::size_t>(points.shape(0));
    return without_gil([&] { return nearest_by_edges(points.data(), edges.data(), m, n); });
}

// A permutation of the points that keeps near points near in the sequence (the insertion's
// Hilbert order), so that consecutive searches reuse what the previous ones brought into cache.
py::array_t<Index> spatial_order_of(const PointArray& points, bool check_interrupts) {
    require_points(points, "points");
    const auto check = progress_reporter(py::none(), check_interrupts);
    std::function<void()> poll;
    if (check) poll = [&check] { check(0); };
    std::vector<Index> order = without_gil([&] {
        const std::vector<std::uint32_t> curve =
            hilbert_order(points.data(), static_cast<std::size_t>(points.shape(0)), poll);
        return std::vector<Index>(curve.begin(), curve.end());
    });
    const auto n = static_cast<py::ssize_t>(order.size());
    return to_numpy(std::move(order), {n});
}

}  // namespace

void bind_neighbors(py::module_& m) {
    py::class_<KnnResult> result(m, "KnnResult", "The k nearest points of each query, k per query in a row.");
    def_array(result, "indices", &KnnResult::indices, 1, "(q * k,) nearest first; -1 where fewer than k");
    def_array(result, "distances", &KnnResult::distances, 1, "(q * k,) their distances; inf where -1");

    m.def("knn", &knn_of, py::arg("points").noconvert(), py::arg("indptr").noconvert(),
          py::arg("indices").noconvert(), py::arg("group_indptr").noconvert(),
          py::arg("group_indices").noconvert(), py::arg("queries").noconvert(), py::arg("start").noconvert(),
          py::arg("exclude").noconvert(), py::arg("order").noconvert(), py::arg("k"),
          py::arg("labels").noconvert() = py::none(), py::arg("progress") = py::none(),
          py::arg("check_interrupts") = false);
    m.def("nearest_by_edges", &nearest_by_edges_of, py::arg("points").noconvert(),
          py::arg("edges").noconvert());
    m.def("nearest_by_triangles", &nearest_by_triangles_of, py::arg("points").noconvert(),
          py::arg("simplices").noconvert(), py::arg("neighbors").noconvert());
    m.def("spatial_order", &spatial_order_of, py::arg("points").noconvert(),
          py::arg("check_interrupts") = false);
}

}  // namespace pydelaunay
