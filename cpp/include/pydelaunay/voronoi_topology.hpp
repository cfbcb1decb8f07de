// The Voronoi diagram from the arrays of a Delaunay triangulation. Plain C++ over arrays: no
// CGAL here (the cocircularity test links to predicates.cpp).
#pragma once

#include <vector>

#include "pydelaunay/index.hpp"
#include "pydelaunay/triangulation_view.hpp"

namespace pydelaunay {

struct VoronoiTopology {
    // Voronoi vertex of each triangle: triangles whose circumcircles coincide (exactly
    // cocircular neighbours) share one. Vertices are numbered by their lowest triangle.
    std::vector<Index> triangle_vertex;
    std::vector<Index> vertex_triangle;  // the lowest triangle of each Voronoi vertex
    Buffer<double> vertices;             // its circumcentre (x, y interleaved)
    // One ridge per Delaunay edge whose two Voronoi vertices differ: the two points, the two
    // vertices (-1 first for the ray of a hull edge).
    std::vector<Index> ridge_points;
    std::vector<Index> ridge_vertices;
    // For every point, its Voronoi vertices counter-clockwise, led by -1 when the region is
    // unbounded; empty for duplicates.
    Ragged<Index> regions;
};

VoronoiTopology voronoi_topology(const TriangulationView& tri);

}  // namespace pydelaunay
