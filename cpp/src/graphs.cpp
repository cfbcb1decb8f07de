#include "pydelaunay/graphs.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <tuple>
#include <utility>

#include "pydelaunay/distance.hpp"
#include "pydelaunay/parallel.hpp"
#include "pydelaunay/union_find.hpp"

namespace pydelaunay {
namespace {

// Knuth's two-sum: whether s = a + b was computed without rounding.
inline bool exact_sum(double a, double b, double s) {
    const double bb = s - a;
    return (a - (s - bb)) + (b - bb) == 0.0;
}

// Whether squared_distance(p, q) carried no rounding error (as on integer grids).
inline bool exact_squared_distance(const double* p, const double* q) {
    const double dx = p[0] - q[0], dy = p[1] - q[1];
    const double sx = dx * dx, sy = dy * dy;
    return exact_sum(p[0], -q[0], dx) && exact_sum(p[1], -q[1], dy) && std::fma(dx, dx, -sx) == 0.0 &&
           std::fma(dy, dy, -sy) == 0.0 && exact_sum(sx, sy, sx + sy);
}

// Loops for long work, checking `watch` between blocks of `block` items (a few hundred
// microseconds of work) rather than counting each item: body(begin, end) does items
// [begin, end) and returns how many items of progress they were.
constexpr std::size_t kBlock = 1 << 14;
template <class Body>
void watched_blocks(std::size_t n, Watch& watch, Body body) {
    for (std::size_t begin = 0; begin < n; begin += kBlock) {
        const std::size_t done = body(begin, std::min(n, begin + kBlock));
        watch.check(done);
    }
}

enum class Side { nearer, farther, doubtful };

// Whether |ab| < |cd|, from the squared distances ab2 and cd2 in double precision. Each carries
// a relative error below 4.5e-16 (without underflow), so only closer calls can go wrong: those
// are decided exactly when both squares are exact, and left doubtful otherwise.
Side compare(const double* a, const double* b, double ab2, const double* c, const double* d, double cd2) {
    constexpr double kRounding = 1e-15, kUnderflow = 1e-280;
    const double big = std::max(ab2, cd2);
    if (std::min(ab2, cd2) > kUnderflow && std::abs(ab2 - cd2) > kRounding * big)
        return ab2 < cd2 ? Side::nearer : Side::farther;
    if (exact_squared_distance(a, b) && exact_squared_distance(c, d))
        return ab2 < cd2 ? Side::nearer : Side::farther;
    return Side::doubtful;
}

// The adjacency of the directed edges a -> b that for_each_arc(arc) passes to arc(a, b), once
// each (both directions of every undirected edge), as a counting sort; each row ascending.
// The watch counts nothing, it only checks.
template <class ForEachArc>
Adjacency adjacency_of_arcs(std::size_t n, ForEachArc for_each_arc, Watch& watch) {
    Adjacency out;
    std::vector<Index>& indptr = out.neighbors.offsets;
    indptr.assign(n + 1, 0);
    WatchTally tally(watch, 1 << 14);
    for_each_arc([&](Index a, Index) {
        ++indptr[static_cast<std::size_t>(a) + 1];
        tally.step(0);
    });
    std::partial_sum(indptr.begin(), indptr.end(), indptr.begin());
    std::vector<Index> fill(indptr.begin(), indptr.end() - 1);
    Buffer<Index>& indices = out.neighbors.values;
    indices.resize(static_cast<std::size_t>(indptr.back()));
    for_each_arc([&](Index a, Index b) {
        indices[fill[a]++] = b;
        tally.step(0);
    });
    // Rows hold six neighbours on average: insertion sort beats a second counting pass, which
    // would scatter over all of memory again. On every core: rows are independent.
    const unsigned threads = n < 200000 ? 1u : worker_count(0);
    parallel_for(
        n, 100000, threads,
        [&](std::size_t, std::size_t begin, std::size_t end) {
            WatchTally rows(watch, 1 << 12);
            for (std::size_t v = begin; v < end; ++v) {
                rows.step(0);
                Index* row = indices.data() + indptr[v];
                const std::ptrdiff_t size = indptr[v + 1] - indptr[v];
                for (std::ptrdiff_t i = 1; i < size; ++i)
                    for (std::ptrdiff_t j = i; j > 0 && row[j - 1] > row[j]; --j)
                        std::swap(row[j - 1], row[j]);
            }
        },
        watch);
    return out;
}

// Appends the edge, lower index first.
void push_edge(std::vector<Index>& edges, const TriangleEdge& e) {
    edges.push_back(std::min(e.from, e.to));
    edges.push_back(std::max(e.from, e.to));
}

}  // namespace

Adjacency adjacency(const Index* edges, std::size_t m, std::size_t n) {
    Watch unwatched;
    return adjacency_of_arcs(
        n,
        [&](auto arc) {
            for (std::size_t e = 0; e < m; ++e) {
                arc(edges[2 * e], edges[2 * e + 1]);
                arc(edges[2 * e + 1], edges[2 * e]);
            }
        },
        unwatched);
}

Adjacency triangle_adjacency(const TriangulationView& tri, Watch& watch) {
    // Each triangle's sides run counter-clockwise, so the triangle across a side runs it the
    // other way: every side once gives each interior edge both ways; a hull side is added
    // reversed as well.
    return adjacency_of_arcs(
        tri.n,
        [&](auto arc) {
            for (std::size_t j = 0; j < tri.m; ++j)
                for (std::size_t i = 0; i < 3; ++i) {
                    const Index a = tri.simplices[3 * j + (i + 1) % 3],
                                b = tri.simplices[3 * j + (i + 2) % 3];
                    arc(a, b);
                    if (tri.neighbors[3 * j + i] < 0) arc(b, a);
                }
        },
        watch);
}

std::vector<Index> triangle_edges(const TriangulationView& tri) {
    std::vector<Index> edges;
    edges.reserve(3 * tri.m + 6);
    tri.for_each_edge([&](const TriangleEdge& e) { push_edge(edges, e); });
    return edges;
}

std::vector<Index> tree_candidates(const TriangulationView& tri, Watch& watch) {
    // The longest edge of a cycle is in no minimum spanning tree: so no edge that is strictly
    // the longest of one of its triangles is, which leaves about half of the Delaunay edges.
    // Triangles are stored in insertion (spatial) order, so their corners are mostly in cache.
    std::vector<std::int8_t> longest(tri.m, -1);
    watched_blocks(tri.m, watch, [&](std::size_t begin, std::size_t end) {
        for (std::size_t j = begin; j < end; ++j) {
            const Index* c = tri.simplices + 3 * j;
            double d[3];
            for (int i = 0; i < 3; ++i) d[i] = squared_distance(tri.xy, c[(i + 1) % 3], c[(i + 2) % 3]);
            for (int i = 0; i < 3; ++i)
                if (d[i] > d[(i + 1) % 3] && d[i] > d[(i + 2) % 3]) longest[j] = static_cast<std::int8_t>(i);
        }
        return std::size_t{0};
    });
    std::vector<Index> edges;
    watched_blocks(tri.m, watch, [&](std::size_t begin, std::size_t end) {
        tri.for_each_edge(begin, end, [&](const TriangleEdge& e) {
            if (longest[e.triangle] == e.side) return;
            if (e.across >= 0) {
                const Index* back = tri.neighbors + 3 * static_cast<std::size_t>(e.across);
                const int i2 = back[0] == e.triangle ? 0 : back[1] == e.triangle ? 1 : 2;
                if (longest[e.across] == i2) return;
            }
            push_edge(edges, e);
        });
        return std::size_t{0};
    });
    return edges;
}

SpanningTree euclidean_mst(const double* xy, const Index* edges, std::size_t m, std::size_t n, Watch& watch) {
    // Edges are ordered by (squared length, input position), which makes all weights distinct:
    // then the lightest edge out of each component, all taken at once, form no cycle.
    struct Edge {
        double d2;
        Index id, a, b;
        bool operator<(const Edge& o) const { return d2 < o.d2 || (d2 == o.d2 && id < o.id); }
    };
    // Vertices renumbered in the order the edges first meet them: the Delaunay edges come
    // from triangles stored in insertion (spatial) order, so the per-vertex arrays below are
    // then read near where they were last read, not all over memory.
    std::vector<Index> rank(n, -1), vertex;
    vertex.reserve(n);
    auto renumbered = [&](Index v) {
        if (rank[v] < 0) rank[v] = static_cast<Index>(vertex.size()), vertex.push_back(v);
        return rank[v];
    };
    std::vector<Edge> live(m);
    watched_blocks(m, watch, [&](std::size_t begin, std::size_t end) {
        for (std::size_t e = begin; e < end; ++e) {
            const Index a = edges[2 * e], b = edges[2 * e + 1];
            live[e] = {squared_distance(xy, a, b), static_cast<Index>(e), renumbered(a), renumbered(b)};
        }
        return std::size_t{0};
    });
    n = vertex.size();
    constexpr Edge kNone{kInf, std::numeric_limits<Index>::max(), -1, -1};
    UnionFind components(n);
    std::vector<Edge> best(n, kNone), chosen;
    chosen.reserve(n);
    while (!live.empty()) {
        std::size_t kept = 0;
        watched_blocks(live.size(), watch, [&](std::size_t begin, std::size_t end) {
            for (std::size_t k = begin; k < end; ++k) {
                const Edge e = live[k];
                const Index ra = components.find(e.a), rb = components.find(e.b);
                if (ra == rb) continue;  // inside a component for good
                live[kept++] = e;
                if (e < best[ra]) best[ra] = e;
                if (e < best[rb]) best[rb] = e;
            }
            return std::size_t{0};
        });
        live.resize(kept);
        watched_blocks(n, watch, [&](std::size_t begin, std::size_t end) {
            const std::size_t before = chosen.size();
            for (std::size_t v = begin; v < end; ++v) {
                if (best[v].a < 0) continue;
                const Edge e = best[v];
                best[v] = kNone;
                const Index ra = components.find(e.a), rb = components.find(e.b);
                if (ra == rb) continue;  // both components chose the same edge
                components.join(ra, rb);
                chosen.push_back(e);
            }
            return chosen.size() - before;  // counts the tree's edges
        });
    }
    for (Edge& e : chosen) {
        const Index a = vertex[e.a], b = vertex[e.b];
        e.a = std::min(a, b), e.b = std::max(a, b);
    }
    // Sorted in blocks, then merged pairwise, checked between: a throw leaves `chosen` some
    // permutation, discarded with it.
    const auto by_length = [](const Edge& e, const Edge& f) {
        return std::tie(e.d2, e.a, e.b) < std::tie(f.d2, f.a, f.b);
    };
    const std::size_t count = chosen.size();
    constexpr std::size_t kSortBlock = 1 << 16;
    for (std::size_t begin = 0; begin < count; begin += kSortBlock) {
        std::sort(chosen.begin() + begin, chosen.begin() + std::min(count, begin + kSortBlock), by_length);
        watch.check(0);
    }
    for (std::size_t width = kSortBlock; width < count; width *= 2)
        for (std::size_t begin = 0; begin + width < count; begin += 2 * width) {
            std::inplace_merge(chosen.begin() + begin, chosen.begin() + begin + width,
                               chosen.begin() + std::min(count, begin + 2 * width), by_length);
            watch.check(0);
        }
    SpanningTree tree;
    tree.edges.reserve(2 * chosen.size());
    tree.lengths.reserve(chosen.size());
    for (const Edge& e : chosen) {
        tree.edges.insert(tree.edges.end(), {e.a, e.b});
        tree.lengths.push_back(std::sqrt(e.d2));
    }
    return tree;
}

RelativeNeighborhood relative_neighborhood_graph(const double* xy, Graph graph, const Index* edges,
                                                 std::size_t m, std::size_t n) {
    RelativeNeighborhood out;
    out.keep.resize(m);
    std::vector<Index>& doubtful = out.doubtful;
    Visited visited(n);
    std::vector<Index> stack;
    auto at = [xy](Index v) { return xy + 2 * static_cast<std::size_t>(v); };
    for (std::size_t e = 0; e < m; ++e) {
        const Index p = edges[2 * e], q = edges[2 * e + 1];
        const double pq = squared_distance(at(p), at(q));
        const std::size_t first_doubt = doubtful.size();
        visited.next();
        visited.first(p);
        stack.assign(1, p);
        bool excluded = false;
        while (!excluded && !stack.empty()) {
            const Index u = stack.back();
            stack.pop_back();
            for (Index i = graph.offsets[u]; i < graph.offsets[u + 1] && !excluded; ++i) {
                const Index r = graph.values[i];
                // Every point that may be nearer to p than q is searched: a superset of the
                // nearer ones, which are connected around p.
                const Side pr = compare(at(p), at(r), squared_distance(at(p), at(r)), at(p), at(q), pq);
                if (pr == Side::farther || !visited.first(r)) continue;
                stack.push_back(r);
                const Side qr = compare(at(q), at(r), squared_distance(at(q), at(r)), at(p), at(q), pq);
                if (qr == Side::farther) continue;
                excluded = pr == Side::nearer && qr == Side::nearer;
                if (!excluded) doubtful.insert(doubtful.end(), {static_cast<Index>(e), r});
            }
        }
        out.keep[e] = !excluded;
        if (excluded) doubtful.resize(first_doubt);
    }
    return out;
}

}  // namespace pydelaunay
