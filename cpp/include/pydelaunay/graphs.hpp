// Proximity graphs over a Delaunay triangulation: its adjacency and edges, the Euclidean
// minimum spanning tree and the relative neighbourhood graph. Plain C++ over arrays (see
// triangulation_view.hpp and distance.hpp), no CGAL.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "pydelaunay/index.hpp"
#include "pydelaunay/parallel.hpp"
#include "pydelaunay/triangulation_view.hpp"

namespace pydelaunay {

// A graph in compressed rows, each row ascending (scipy's vertex_neighbor_vertices).
struct Adjacency {
    Ragged<Index> neighbors;
};

// The symmetric adjacency of m undirected edges over n vertices.
Adjacency adjacency(const Index* edges, std::size_t m, std::size_t n);
// The same for the edges of the triangles (dimension 2), without an edge list first.
// `watch` counts nothing here, it only checks (as in tree_candidates).
Adjacency triangle_adjacency(const TriangulationView& tri, Watch& watch);

// The edges of a triangulation, each once, lower index first, in for_each_edge's order.
std::vector<Index> triangle_edges(const TriangulationView& tri);

// The Delaunay edges that may be in a minimum spanning tree: all but those strictly longest in
// one of their triangles. Same layout and order as triangle_edges.
std::vector<Index> tree_candidates(const TriangulationView& tri, Watch& watch);

struct SpanningTree {
    std::vector<Index> edges;  // (n - 1) x 2, lower index first, by length then indices
    std::vector<double> lengths;
};

// The minimum spanning tree of m candidate edges (the Delaunay edges and the zero-length edges
// joining duplicates) over n points, by Borůvka's algorithm with ties broken by edge indices.
// A forest when the candidates do not connect all points. `watch` counts the tree's edges.
SpanningTree euclidean_mst(const double* xy, const Index* edges, std::size_t m, std::size_t n, Watch& watch);

struct RelativeNeighborhood {
    std::vector<std::uint8_t> keep;  // per candidate edge
    std::vector<Index> doubtful;     // (d, 2): edge and point, for the caller to decide exactly
};

// keep[e] = whether edge e (a Gabriel edge) is a relative-neighbourhood edge: no point r with
// max(|pr|, |qr|) < |pq|. Such an r is within |pq| of p, and those points form a connected
// subgraph of the Delaunay graph around p, so a search bounded by |pq| finds every candidate.
// Distances are compared in double precision where rounding cannot change the answer (and on
// exact squares, as on grids); the rest come back as doubtful (edge, r) pairs, kept, for the
// caller to decide exactly: r excludes the edge when both its distances are smaller.
RelativeNeighborhood relative_neighborhood_graph(const double* xy, Graph graph, const Index* edges,
                                                 std::size_t m, std::size_t n);

}  // namespace pydelaunay
