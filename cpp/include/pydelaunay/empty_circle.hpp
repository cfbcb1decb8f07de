// The candidates for a largest empty circle: circumcircles of the Delaunay triangles, and where
// boundary segments cross Voronoi edges. Plain C++ over arrays (see triangulation_view.hpp and
// distance.hpp), no CGAL.
#pragma once

#include <cstddef>
#include <vector>

#include "pydelaunay/index.hpp"
#include "pydelaunay/parallel.hpp"
#include "pydelaunay/triangulation_view.hpp"

namespace pydelaunay {

struct Circumcircles {
    std::vector<double> centers;  // (m, 2), as TriangulationView::circumcircle computes them
    std::vector<double> radii;
};

// `watch` counts the triangles.
Circumcircles circumcircles(const TriangulationView& tri, Watch& watch);

// The neighbours of each vertex: from compressed rows, or by walking its fan in a triangulation
// (which needs no adjacency built first).
class Stars {
  public:
    explicit Stars(Graph graph);
    explicit Stars(const TriangulationView& tri);
    template <class F>
    void for_each(Index v, F&& visit) const;

  private:
    Graph graph_;
    TriangulationView tri_;
    std::vector<Index> corner_;  // per vertex, a corner of it (TriangulationView::first_corners)
};

// Where segments cross Voronoi edges: walking each segment from a to b through the cells of the
// Delaunay vertices, starting in the cell of its given nearest vertex. Each crossing, and each
// segment's start, is a candidate centre for a largest empty circle.
struct Crossings {
    std::vector<double> centers;  // (c, 2) candidate centres
    std::vector<double> radii;    // distance to the nearest point(s)
    std::vector<Index> sites;     // (c, 2): the two points equidistant there (-1 for a start)
};

// `watch` counts nothing, it only checks.
Crossings voronoi_crossings(const double* xy, const Stars& stars, const double* a, const double* b,
                            const Index* start, std::size_t segments, Watch& watch);

}  // namespace pydelaunay
