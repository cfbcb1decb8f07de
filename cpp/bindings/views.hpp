// Borrowed views of the arrays a triangulation's topics take (points, triangles, graphs in
// compressed rows), checked for shape: the Python layer builds them itself, the checks guard
// against other callers.
#pragma once

#include <stdexcept>
#include <string>

#include "arrays.hpp"
#include "pydelaunay/index.hpp"
#include "pydelaunay/triangulation_view.hpp"

namespace pydelaunay {

using IndexArray = py::array_t<Index, py::array::c_style>;

// The number of rows of an (m, 2) index array.
inline std::size_t pairs(const IndexArray& a, const char* name) {
    if (a.ndim() != 2 || a.shape(1) != 2)
        throw std::invalid_argument(std::string(name) + " must have shape (m, 2)");
    return static_cast<std::size_t>(a.shape(0));
}

// The triangles, with the n points they index (xy may be left out where only the indices count).
inline TriangulationView triangulation(const IndexArray& simplices, const IndexArray& neighbors,
                                       std::size_t n, const double* xy = nullptr) {
    if (simplices.ndim() != 2 || simplices.shape(1) != 3 || neighbors.ndim() != 2 ||
        neighbors.shape(0) != simplices.shape(0) || neighbors.shape(1) != 3)
        throw std::invalid_argument("simplices and neighbors must have equal shapes (m, 3)");
    TriangulationView tri;
    tri.xy = xy;
    tri.n = n;
    tri.simplices = simplices.data();
    tri.neighbors = neighbors.data();
    tri.m = static_cast<std::size_t>(simplices.shape(0));
    return tri;
}

inline TriangulationView triangulation(const PointArray& points, const IndexArray& simplices,
                                       const IndexArray& neighbors) {
    require_points(points, "points");
    return triangulation(simplices, neighbors, static_cast<std::size_t>(points.shape(0)), points.data());
}

inline Graph graph(const IndexArray& indptr, const IndexArray& indices) {
    if (indptr.ndim() != 1 || indices.ndim() != 1 || indptr.shape(0) < 1)
        throw std::invalid_argument("a graph needs 1-dimensional indptr and indices");
    return {indptr.data(), indices.data()};
}

}  // namespace pydelaunay
