// Proximity structures over a Delaunay graph: k nearest neighbours, the Euclidean minimum
// spanning tree, the relative neighbourhood graph and walks through Voronoi cells.
//
// Plain arrays only (no CGAL): the functions work on the Delaunay triangles in scipy's layout or
// its graph in compressed rows (scipy's vertex_neighbor_vertices), and on (x, y) interleaved
// coordinates. Distances are computed in double precision; callers scale extreme coordinates
// by a power of two first, so that squares neither overflow nor underflow.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace pydelaunay {

using Index = std::int32_t;

// A graph in compressed rows: the neighbours of v are indices[indptr[v]:indptr[v + 1]].
struct Csr {
    const Index* indptr;
    const Index* indices;
};

// Builds the symmetric adjacency of m undirected edges over n vertices, each row ascending.
void adjacency(const Index* edges, std::size_t m, std::size_t n, std::vector<Index>& indptr,
               std::vector<Index>& indices);
// The same for the edges of m triangles (dimension 2), without an edge list first.
void triangle_adjacency(const Index* simplices, const Index* neighbors, std::size_t m, std::size_t n,
                        std::vector<Index>& indptr, std::vector<Index>& indices);

// The edges of a triangulation in scipy's layout (neighbors[3j + i] opposite simplices[3j + i],
// -1 on the hull), each once, lower index first, in the order they are met row by row.
void triangle_edges(const Index* simplices, const Index* neighbors, std::size_t m, std::vector<Index>& edges);

// The Delaunay edges that may be in a minimum spanning tree: all but those strictly longest in
// one of their triangles. Same layout and order as triangle_edges.
void tree_candidates(const double* xy, const Index* simplices, const Index* neighbors, std::size_t m,
                     std::vector<Index>& edges);

// For each of n vertices, its nearest neighbour along the m edges (ties: lower index) and the
// distance to it; -1 and +inf without edges.
void nearest_by_edges(const double* xy, const Index* edges, std::size_t m, std::size_t n, Index* nearest,
                      double* distance);
// The same along the edges of m triangles (dimension 2), without building the edge list: the
// triangles' rows are in spatial order, so this pass stays in cache.
void nearest_by_triangles(const double* xy, const Index* simplices, const Index* neighbors, std::size_t m,
                          std::size_t n, Index* nearest, double* distance);

// Centre and radius of each triangle's circumcircle.
void circumcircles(const double* xy, const Index* simplices, std::size_t m, double* center, double* radius);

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
// (null rows: no duplicates). Ties are decided on the distances reported, square roots.
// n is the number of points. Missing neighbours (fewer than k points) are -1 at distance +inf. Runs on
// `threads` threads. With `label` (and no groups), vertex v is reported, and ties are decided,
// as label[v]: the graph and xy may then be renumbered (in space order, for the cache).
void knn(const double* xy, std::size_t n, Csr graph, Csr groups, const Index* label, const KnnQuery& query,
         std::size_t k, unsigned threads, Index* out_index, double* out_distance);

struct Tree {
    std::vector<Index> edges;  // (n - 1) x 2, lower index first, by length then indices
    std::vector<double> lengths;
};

// The minimum spanning tree of m candidate edges (the Delaunay edges and the zero-length edges
// joining duplicates) over n points, by Borůvka's algorithm with ties broken by edge indices.
// A forest when the candidates do not connect all points.
Tree minimum_spanning_tree(const double* xy, const Index* edges, std::size_t m, std::size_t n);

// keep[e] = whether edge e (a Gabriel edge) is a relative-neighbourhood edge: no point r with
// max(|pr|, |qr|) < |pq|. Such an r is within |pq| of p, and those points form a connected
// subgraph of the Delaunay graph around p, so a search bounded by |pq| finds every candidate.
// Distances are compared in double precision where rounding cannot change the answer (and on
// exact squares, as on grids); the rest come back as (edge, r) pairs, kept[edge] = 1, for the
// caller to decide exactly: r excludes the edge when both its distances are smaller.
std::vector<Index> relative_neighborhood(const double* xy, Csr graph, const Index* edges, std::size_t m,
                                         std::size_t n, std::uint8_t* keep);

// The neighbours of each vertex: from compressed rows, or by turning around the vertex in a
// triangulation in scipy's layout (which needs no adjacency built first).
class Stars {
  public:
    explicit Stars(Csr graph);
    Stars(const Index* simplices, const Index* neighbors, std::size_t m, std::size_t n);
    template <class F>
    void for_each(Index v, F&& visit) const;  // may visit a neighbour twice

  private:
    Csr graph_{nullptr, nullptr};
    const Index* simplices_ = nullptr;
    const Index* neighbors_ = nullptr;
    std::vector<Index> corner_;  // per vertex, 3 * triangle + position of one corner at it
};

// Where segments cross Voronoi edges: walking each segment from a to b through the cells of the
// Delaunay vertices, starting in the cell of its given nearest vertex. Each crossing, and each
// segment's start, is a candidate centre for a largest empty circle.
struct Crossings {
    std::vector<double> xy;      // candidate centres
    std::vector<double> radius;  // distance to the nearest point(s)
    std::vector<Index> sites;    // c x 2: the two points equidistant there (-1 for a start)
};
Crossings voronoi_crossings(const double* xy, const Stars& stars, const double* a, const double* b,
                            const Index* start, std::size_t segments);

}  // namespace pydelaunay
