// Nearest neighbours over a Delaunay graph: along its edges, and the k nearest by best-first
// search. Plain C++ over arrays (see triangulation_view.hpp and distance.hpp), no CGAL.
#pragma once

#include <cstddef>
#include <vector>

#include "pydelaunay/index.hpp"
#include "pydelaunay/parallel.hpp"
#include "pydelaunay/triangulation_view.hpp"

namespace pydelaunay {

// For each query, its k nearest points (row-major, k per query), nearest first, and their
// distances; -1 at distance +inf where there are fewer than k.
struct KnnResult {
    std::vector<Index> indices;
    std::vector<double> distances;
};

// For each of n vertices, its nearest neighbour along the m edges (ties: lower index) and the
// distance to it (k = 1); -1 and +inf without edges.
KnnResult nearest_by_edges(const double* xy, const Index* edges, std::size_t m, std::size_t n);
// The same along the edges of the triangles (dimension 2), without building the edge list: the
// triangles' rows are in spatial order, so this pass stays in cache.
KnnResult nearest_by_triangles(const TriangulationView& tri);

struct KnnQuery {
    const double* xy;      // q query points
    const Index* start;    // a Delaunay vertex nearest to each query
    const Index* exclude;  // per query, a point index never to report (-1: none); may be null
    const Index* order;    // the order to answer the queries in; may be null
    std::size_t count;
};

// The k nearest points of each query, nearest first, ties by lower index, by best-first search
// from its nearest vertex over the Delaunay graph `graph` of the kept points; `groups` lists
// the points at each kept vertex's position (duplicates included), so they count separately
// (empty: no duplicates). Ties are decided on the distances reported, square roots.
// n is the number of points. Runs on `threads` threads. With `label` (and no groups), vertex v
// is reported, and ties are decided, as label[v]: the graph and xy may then be renumbered (in
// space order, for the cache). `watch` counts the queries answered.
KnnResult knn(const double* xy, std::size_t n, Graph graph, Graph groups, const Index* label,
              const KnnQuery& query, std::size_t k, unsigned threads, Watch& watch);

}  // namespace pydelaunay
