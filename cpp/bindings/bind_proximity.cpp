#include <pybind11/stl.h>

#include <optional>
#include <thread>

#include "arrays.hpp"
#include "pydelaunay/proximity.hpp"
#include "pydelaunay/spatial_sort.hpp"

namespace pydelaunay {
namespace {

using IndexArray = py::array_t<Index, py::array::c_style>;

// The Python layer builds these arrays itself; the checks guard against other callers.
std::size_t pairs(const IndexArray& a, const char* name) {
    if (a.ndim() != 2 || a.shape(1) != 2)
        throw std::invalid_argument(std::string(name) + " must have shape (m, 2)");
    return static_cast<std::size_t>(a.shape(0));
}

std::size_t faces(const IndexArray& simplices, const IndexArray& neighbors) {
    if (simplices.ndim() != 2 || simplices.shape(1) != 3 || neighbors.ndim() != 2 ||
        neighbors.shape(0) != simplices.shape(0) || neighbors.shape(1) != 3)
        throw std::invalid_argument("simplices and neighbors must have equal shapes (m, 3)");
    return static_cast<std::size_t>(simplices.shape(0));
}

Csr rows(const IndexArray& indptr, const IndexArray& indices) {
    if (indptr.ndim() != 1 || indices.ndim() != 1 || indptr.shape(0) < 1)
        throw std::invalid_argument("a graph needs 1-dimensional indptr and indices");
    return {indptr.data(), indices.data()};
}

py::ssize_t ssize(std::size_t n) { return static_cast<py::ssize_t>(n); }

py::tuple adjacency_arrays(const IndexArray& edges, std::size_t n) {
    const std::size_t m = pairs(edges, "edges");
    std::vector<Index> indptr, indices;
    {
        py::gil_scoped_release release;
        adjacency(edges.data(), m, n, indptr, indices);
    }
    return py::make_tuple(to_numpy(std::move(indptr), {ssize(n + 1)}),
                          to_numpy(std::move(indices), {ssize(2 * m)}));
}

py::tuple triangle_adjacency_arrays(const IndexArray& simplices, const IndexArray& neighbors, std::size_t n) {
    const std::size_t m = faces(simplices, neighbors);
    std::vector<Index> indptr, indices;
    {
        py::gil_scoped_release release;
        triangle_adjacency(simplices.data(), neighbors.data(), m, n, indptr, indices);
    }
    const std::size_t arcs = indices.size();
    return py::make_tuple(to_numpy(std::move(indptr), {ssize(n + 1)}),
                          to_numpy(std::move(indices), {ssize(arcs)}));
}

py::tuple knn_arrays(const PointArray& points, const IndexArray& indptr, const IndexArray& indices,
                     const std::optional<IndexArray>& group_indptr,
                     const std::optional<IndexArray>& group_indices, const PointArray& queries,
                     const IndexArray& start, const std::optional<IndexArray>& exclude,
                     const std::optional<IndexArray>& order, std::size_t k,
                     const std::optional<IndexArray>& labels) {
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
    std::vector<Index> index(q * k);
    std::vector<double> distance(q * k);
    {
        py::gil_scoped_release release;
        knn(points.data(), n, rows(indptr, indices),
            group_indptr ? rows(*group_indptr, *group_indices) : Csr{nullptr, nullptr},
            labels ? labels->data() : nullptr,
            {queries.data(), start.data(), exclude ? exclude->data() : nullptr,
             order ? order->data() : nullptr, q},
            k, std::thread::hardware_concurrency(), index.data(), distance.data());
    }
    return py::make_tuple(to_numpy(std::move(index), {ssize(q), ssize(k)}),
                          to_numpy(std::move(distance), {ssize(q), ssize(k)}));
}

py::array_t<Index> edges_of_triangles(const IndexArray& simplices, const IndexArray& neighbors) {
    const std::size_t m = faces(simplices, neighbors);
    std::vector<Index> edges;
    {
        py::gil_scoped_release release;
        triangle_edges(simplices.data(), neighbors.data(), m, edges);
    }
    const std::size_t e = edges.size() / 2;
    return to_numpy(std::move(edges), {ssize(e), 2});
}

py::array_t<Index> tree_candidate_edges(const PointArray& points, const IndexArray& simplices,
                                        const IndexArray& neighbors) {
    require_points(points, "points");
    const std::size_t m = faces(simplices, neighbors);
    std::vector<Index> edges;
    {
        py::gil_scoped_release release;
        tree_candidates(points.data(), simplices.data(), neighbors.data(), m, edges);
    }
    const std::size_t e = edges.size() / 2;
    return to_numpy(std::move(edges), {ssize(e), 2});
}

py::tuple nearest_in_triangles(const PointArray& points, const IndexArray& simplices,
                               const IndexArray& neighbors) {
    require_points(points, "points");
    const std::size_t m = faces(simplices, neighbors), n = static_cast<std::size_t>(points.shape(0));
    std::vector<Index> nearest(n);
    std::vector<double> distance(n);
    {
        py::gil_scoped_release release;
        nearest_by_triangles(points.data(), simplices.data(), neighbors.data(), m, n, nearest.data(),
                             distance.data());
    }
    return py::make_tuple(to_numpy(std::move(nearest), {ssize(n)}),
                          to_numpy(std::move(distance), {ssize(n)}));
}

py::tuple nearest_arrays(const PointArray& points, const IndexArray& edges) {
    require_points(points, "points");
    const std::size_t m = pairs(edges, "edges"), n = static_cast<std::size_t>(points.shape(0));
    std::vector<Index> nearest(n);
    std::vector<double> distance(n);
    {
        py::gil_scoped_release release;
        nearest_by_edges(points.data(), edges.data(), m, n, nearest.data(), distance.data());
    }
    return py::make_tuple(to_numpy(std::move(nearest), {ssize(n)}),
                          to_numpy(std::move(distance), {ssize(n)}));
}

// A permutation of the points that keeps near points near in the sequence (the insertion's
// Hilbert order), so that consecutive searches reuse what the previous ones brought into cache.
py::array_t<Index> order_array(const PointArray& points) {
    require_points(points, "points");
    std::vector<Index> order;
    {
        py::gil_scoped_release release;
        const std::vector<std::uint32_t> curve =
            hilbert_order(points.data(), static_cast<std::size_t>(points.shape(0)));
        order.assign(curve.begin(), curve.end());
    }
    const std::size_t n = order.size();
    return to_numpy(std::move(order), {ssize(n)});
}

py::tuple circumcircle_arrays(const PointArray& points, const IndexArray& simplices) {
    require_points(points, "points");
    if (simplices.ndim() != 2 || simplices.shape(1) != 3)
        throw std::invalid_argument("simplices must have shape (m, 3)");
    const std::size_t m = static_cast<std::size_t>(simplices.shape(0));
    std::vector<double> center(2 * m), radius(m);
    {
        py::gil_scoped_release release;
        circumcircles(points.data(), simplices.data(), m, center.data(), radius.data());
    }
    return py::make_tuple(to_numpy(std::move(center), {ssize(m), 2}),
                          to_numpy(std::move(radius), {ssize(m)}));
}

py::tuple tree_arrays(const PointArray& points, const IndexArray& edges) {
    require_points(points, "points");
    const std::size_t m = pairs(edges, "edges");
    Tree tree;
    {
        py::gil_scoped_release release;
        tree =
            minimum_spanning_tree(points.data(), edges.data(), m, static_cast<std::size_t>(points.shape(0)));
    }
    const std::size_t t = tree.lengths.size();
    return py::make_tuple(to_numpy(std::move(tree.edges), {ssize(t), 2}),
                          to_numpy(std::move(tree.lengths), {ssize(t)}));
}

// Returns (keep, doubtful (d, 2) pairs of edge and point); see relative_neighborhood.
py::tuple rng_mask(const PointArray& points, const IndexArray& indptr, const IndexArray& indices,
                   const IndexArray& edges) {
    require_points(points, "points");
    const std::size_t m = pairs(edges, "edges");
    std::vector<std::uint8_t> keep(m);
    std::vector<Index> doubtful;
    {
        py::gil_scoped_release release;
        doubtful = relative_neighborhood(points.data(), rows(indptr, indices), edges.data(), m,
                                         static_cast<std::size_t>(points.shape(0)), keep.data());
    }
    const std::size_t d = doubtful.size() / 2;
    return py::make_tuple(to_numpy(std::move(keep), {ssize(m)}),
                          to_numpy(std::move(doubtful), {ssize(d), 2}));
}

// The walk turns around vertices in the triangles when there are any, else (collinear points)
// follows the compressed rows.
py::tuple crossing_arrays(const PointArray& points, const IndexArray& simplices, const IndexArray& neighbors,
                          const IndexArray& indptr, const IndexArray& indices, const PointArray& a,
                          const PointArray& b, const IndexArray& start) {
    require_points(points, "points");
    require_points(a, "a");
    require_points(b, "b");
    const std::size_t s = static_cast<std::size_t>(a.shape(0)),
                      m = static_cast<std::size_t>(simplices.shape(0));
    if (static_cast<std::size_t>(b.shape(0)) != s || static_cast<std::size_t>(start.size()) != s ||
        simplices.ndim() != 2 || simplices.shape(1) != 3 || neighbors.size() != simplices.size())
        throw std::invalid_argument("voronoi_crossings: inconsistent array shapes");
    Crossings out;
    {
        py::gil_scoped_release release;
        const Stars stars =
            m ? Stars(simplices.data(), neighbors.data(), m, static_cast<std::size_t>(points.shape(0)))
              : Stars(rows(indptr, indices));
        out = voronoi_crossings(points.data(), stars, a.data(), b.data(), start.data(), s);
    }
    const std::size_t c = out.radius.size();
    return py::make_tuple(to_numpy(std::move(out.xy), {ssize(c), 2}),
                          to_numpy(std::move(out.radius), {ssize(c)}),
                          to_numpy(std::move(out.sites), {ssize(c), 2}));
}

}  // namespace

void bind_proximity(py::module_& m) {
    m.def("adjacency", &adjacency_arrays, py::arg("edges").noconvert(), py::arg("n"));
    m.def("triangle_adjacency", &triangle_adjacency_arrays, py::arg("simplices").noconvert(),
          py::arg("neighbors").noconvert(), py::arg("n"));
    m.def("knn", &knn_arrays, py::arg("points").noconvert(), py::arg("indptr").noconvert(),
          py::arg("indices").noconvert(), py::arg("group_indptr").noconvert(),
          py::arg("group_indices").noconvert(), py::arg("queries").noconvert(), py::arg("start").noconvert(),
          py::arg("exclude").noconvert(), py::arg("order").noconvert(), py::arg("k"),
          py::arg("labels").noconvert() = py::none());
    m.def("triangle_edges", &edges_of_triangles, py::arg("simplices").noconvert(),
          py::arg("neighbors").noconvert());
    m.def("tree_candidates", &tree_candidate_edges, py::arg("points").noconvert(),
          py::arg("simplices").noconvert(), py::arg("neighbors").noconvert());
    m.def("nearest_by_edges", &nearest_arrays, py::arg("points").noconvert(), py::arg("edges").noconvert());
    m.def("nearest_by_triangles", &nearest_in_triangles, py::arg("points").noconvert(),
          py::arg("simplices").noconvert(), py::arg("neighbors").noconvert());
    m.def("spatial_order", &order_array, py::arg("points").noconvert());
    m.def("circumcircles", &circumcircle_arrays, py::arg("points").noconvert(),
          py::arg("simplices").noconvert());
    m.def("minimum_spanning_tree", &tree_arrays, py::arg("points").noconvert(), py::arg("edges").noconvert());
    m.def("relative_neighborhood", &rng_mask, py::arg("points").noconvert(), py::arg("indptr").noconvert(),
          py::arg("indices").noconvert(), py::arg("edges").noconvert());
    m.def("voronoi_crossings", &crossing_arrays, py::arg("points").noconvert(),
          py::arg("simplices").noconvert(), py::arg("neighbors").noconvert(), py::arg("indptr").noconvert(),
          py::arg("indices").noconvert(), py::arg("a").noconvert(), py::arg("b").noconvert(),
          py::arg("start").noconvert());
}

}  // namespace pydelaunay
