#include "pydelaunay/proximity.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numeric>
#include <tuple>
#include <utility>

#include "pydelaunay/parallel.hpp"

namespace pydelaunay {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

inline double squared_distance(const double* p, const double* q) {
    const double dx = p[0] - q[0], dy = p[1] - q[1];
    return dx * dx + dy * dy;
}

inline double squared_distance(const double* xy, Index i, Index j) {
    return squared_distance(xy + 2 * static_cast<std::size_t>(i), xy + 2 * static_cast<std::size_t>(j));
}

// The distance reported: sqrt(dx² + dy²), in units of a power of two near the larger
// difference where the squares could underflow or overflow (scaling by it is exact), so
// that a distance of 1e-158 keeps its precision among points a unit apart.
inline double pair_distance(const double* p, const double* q) {
    const double dx = p[0] - q[0], dy = p[1] - q[1];
    const double m = std::max(std::abs(dx), std::abs(dy));
    if ((m >= 0x1p-400 && m <= 0x1p400) || m == 0) return std::sqrt(dx * dx + dy * dy);
    int e;
    std::frexp(m, &e);
    const double sx = std::ldexp(dx, -e), sy = std::ldexp(dy, -e);
    return std::ldexp(std::sqrt(sx * sx + sy * sy), e);
}

inline double pair_distance(const double* xy, Index i, Index j) {
    return pair_distance(xy + 2 * static_cast<std::size_t>(i), xy + 2 * static_cast<std::size_t>(j));
}

// Marks vertices as seen by one search, without clearing between searches.
class Visited {
  public:
    explicit Visited(std::size_t n) : stamp_(n, 0) {}
    void next() { ++current_; }
    // True the first time v is seen in the current search.
    bool first(Index v) {
        auto& s = stamp_[static_cast<std::size_t>(v)];
        if (s == current_) return false;
        s = current_;
        return true;
    }

  private:
    std::vector<std::uint32_t> stamp_;  // half the cache lines of 64-bit stamps
    std::uint32_t current_ = 0;
};

using Entry = std::pair<double, Index>;  // (distance, index): ties go to lower indices

class KnnSearch {
  public:
    KnnSearch(const double* xy, Csr graph, Csr groups, const Index* label, std::size_t n, std::size_t k)
        : xy_(xy), graph_(graph), groups_(groups), label_(label), k_(k), visited_(n) {}

    void run(const double* q, Index start, Index exclude, Index* out_index, double* out_distance) {
        visited_.next();
        heap_.clear();
        found_.clear();
        push(q, start, kInf);
        // Pops come nearest first, and the next nearest point is always a neighbour of a popped
        // one; once k points are found, only ties with the k-th can still join.
        double kth = kInf;
        while (!heap_.empty()) {
            std::pop_heap(heap_.begin(), heap_.end(), std::greater<>());
            const auto [d, v] = heap_.back();
            heap_.pop_back();
            if (d > kth) break;
            if (!groups_.indptr) {  // no duplicates: each vertex is its one point
                if (v != exclude) found_.emplace_back(d, label_ ? label_[v] : v);
            } else {
                for (Index g = groups_.indptr[v]; g < groups_.indptr[v + 1]; ++g)
                    if (groups_.indices[g] != exclude) found_.emplace_back(d, groups_.indices[g]);
            }
            if (found_.size() >= k_) kth = d;
            for (Index e = graph_.indptr[v]; e < graph_.indptr[v + 1]; ++e) push(q, graph_.indices[e], kth);
        }
        const std::size_t take = std::min(k_, found_.size());
        std::partial_sort(found_.begin(), found_.begin() + static_cast<std::ptrdiff_t>(take), found_.end());
        for (std::size_t i = 0; i < k_; ++i) {
            out_index[i] = i < take ? found_[i].second : -1;
            out_distance[i] = i < take ? found_[i].first : kInf;
        }
    }

  private:
    // Points beyond `bound` (the k-th distance, once k are found) can never be reported.
    void push(const double* q, Index v, double bound) {
        if (!visited_.first(v)) return;
        // Ordered by the distance reported, not its square: squares an ulp apart can have one
        // square root, and then the tie must go to the lower index.
        const double d = pair_distance(q, xy_ + 2 * static_cast<std::size_t>(v));
        if (d > bound) return;
        heap_.emplace_back(d, v);
        std::push_heap(heap_.begin(), heap_.end(), std::greater<>());
    }

    const double* xy_;
    Csr graph_, groups_;
    const Index* label_;
    std::size_t k_;
    Visited visited_;
    std::vector<Entry> heap_, found_;
};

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

Index find_root(std::vector<Index>& parent, Index v) {
    while (parent[v] != v) {
        parent[v] = parent[parent[v]];  // path halving
        v = parent[v];
    }
    return v;
}

}  // namespace

namespace {

// The adjacency of the directed edges a -> b that for_each_arc(arc) passes to arc(a, b), once
// each (both directions of every undirected edge), as a counting sort; each row ascending.
template <class ForEachArc>
void adjacency_of_arcs(std::size_t n, std::vector<Index>& indptr, std::vector<Index>& indices,
                       ForEachArc for_each_arc) {
    indptr.assign(n + 1, 0);
    for_each_arc([&](Index a, Index) { ++indptr[static_cast<std::size_t>(a) + 1]; });
    std::partial_sum(indptr.begin(), indptr.end(), indptr.begin());
    std::vector<Index> fill(indptr.begin(), indptr.end() - 1);
    indices.resize(static_cast<std::size_t>(indptr.back()));
    for_each_arc([&](Index a, Index b) { indices[fill[a]++] = b; });
    // Rows hold six neighbours on average: insertion sort beats a second counting pass, which
    // would scatter over all of memory again. On every core: rows are independent.
    const unsigned threads = n < 200000 ? 1u : worker_count(0);
    parallel_for(n, 100000, threads, [&](std::size_t, std::size_t begin, std::size_t end) {
        for (std::size_t v = begin; v < end; ++v) {
            Index* row = indices.data() + indptr[v];
            const std::ptrdiff_t size = indptr[v + 1] - indptr[v];
            for (std::ptrdiff_t i = 1; i < size; ++i)
                for (std::ptrdiff_t j = i; j > 0 && row[j - 1] > row[j]; --j) std::swap(row[j - 1], row[j]);
        }
    });
}

}  // namespace

void adjacency(const Index* edges, std::size_t m, std::size_t n, std::vector<Index>& indptr,
               std::vector<Index>& indices) {
    adjacency_of_arcs(n, indptr, indices, [&](auto arc) {
        for (std::size_t e = 0; e < m; ++e) {
            arc(edges[2 * e], edges[2 * e + 1]);
            arc(edges[2 * e + 1], edges[2 * e]);
        }
    });
}

void triangle_adjacency(const Index* simplices, const Index* neighbors, std::size_t m, std::size_t n,
                        std::vector<Index>& indptr, std::vector<Index>& indices) {
    // Each triangle's sides run counter-clockwise, so the triangle across a side runs it the
    // other way: every side once gives each interior edge both ways; a hull side is added
    // reversed as well.
    adjacency_of_arcs(n, indptr, indices, [&](auto arc) {
        for (std::size_t j = 0; j < m; ++j)
            for (std::size_t i = 0; i < 3; ++i) {
                const Index a = simplices[3 * j + (i + 1) % 3], b = simplices[3 * j + (i + 2) % 3];
                arc(a, b);
                if (neighbors[3 * j + i] < 0) arc(b, a);
            }
    });
}

void triangle_edges(const Index* simplices, const Index* neighbors, std::size_t m,
                    std::vector<Index>& edges) {
    edges.clear();
    edges.reserve(3 * m + 6);
    for (std::size_t j = 0; j < m; ++j)
        for (std::size_t i = 0; i < 3; ++i) {
            // Each edge once: from the higher-numbered of its two triangles, or its only one.
            if (neighbors[3 * j + i] >= static_cast<Index>(j)) continue;
            const Index a = simplices[3 * j + (i + 1) % 3], b = simplices[3 * j + (i + 2) % 3];
            edges.push_back(std::min(a, b));
            edges.push_back(std::max(a, b));
        }
}

void tree_candidates(const double* xy, const Index* simplices, const Index* neighbors, std::size_t m,
                     std::vector<Index>& edges) {
    // The longest edge of a cycle is in no minimum spanning tree: so no edge that is strictly
    // the longest of one of its triangles is, which leaves about half of the Delaunay edges.
    // Triangles are stored in insertion (spatial) order, so their corners are mostly in cache.
    std::vector<std::int8_t> longest(m, -1);
    for (std::size_t j = 0; j < m; ++j) {
        const Index* c = simplices + 3 * j;
        double d[3];
        for (int i = 0; i < 3; ++i)
            d[i] = squared_distance(xy + 2 * static_cast<std::size_t>(c[(i + 1) % 3]),
                                    xy + 2 * static_cast<std::size_t>(c[(i + 2) % 3]));
        for (int i = 0; i < 3; ++i)
            if (d[i] > d[(i + 1) % 3] && d[i] > d[(i + 2) % 3]) longest[j] = static_cast<std::int8_t>(i);
    }
    edges.clear();
    for (std::size_t j = 0; j < m; ++j)
        for (int i = 0; i < 3; ++i) {
            const Index k = neighbors[3 * j + i];
            if (k >= static_cast<Index>(j) || longest[j] == i) continue;  // each edge once
            if (k >= 0) {
                const Index* back = neighbors + 3 * static_cast<std::size_t>(k);
                const int i2 = back[0] == static_cast<Index>(j)   ? 0
                               : back[1] == static_cast<Index>(j) ? 1
                                                                  : 2;
                if (longest[k] == i2) continue;
            }
            const Index a = simplices[3 * j + (i + 1) % 3], b = simplices[3 * j + (i + 2) % 3];
            edges.insert(edges.end(), {std::min(a, b), std::max(a, b)});
        }
}

namespace {

// Nearest neighbours along the edges that for_each_edge(edge) passes to edge(a, b). The
// winner does not depend on the order of the edges.
template <class ForEachEdge>
void nearest_along(const double* xy, std::size_t n, Index* nearest, double* distance,
                   ForEachEdge for_each_edge) {
    std::fill(nearest, nearest + n, -1);
    std::fill(distance, distance + n, kInf);
    auto offer = [&](Index v, Index w, double d) {
        if (d < distance[v] || (d == distance[v] && w < nearest[v])) distance[v] = d, nearest[v] = w;
    };
    for_each_edge([&](Index a, Index b) {
        const double d = pair_distance(xy, a, b);  // ties as reported: see KnnSearch
        offer(a, b, d);
        offer(b, a, d);
    });
}

}  // namespace

void nearest_by_edges(const double* xy, const Index* edges, std::size_t m, std::size_t n, Index* nearest,
                      double* distance) {
    nearest_along(xy, n, nearest, distance, [&](auto edge) {
        for (std::size_t e = 0; e < m; ++e) edge(edges[2 * e], edges[2 * e + 1]);
    });
}

void nearest_by_triangles(const double* xy, const Index* simplices, const Index* neighbors, std::size_t m,
                          std::size_t n, Index* nearest, double* distance) {
    nearest_along(xy, n, nearest, distance, [&](auto edge) {
        for (std::size_t j = 0; j < m; ++j)
            for (std::size_t i = 0; i < 3; ++i)  // each edge once, as in triangle_edges
                if (neighbors[3 * j + i] < static_cast<Index>(j))
                    edge(simplices[3 * j + (i + 1) % 3], simplices[3 * j + (i + 2) % 3]);
    });
}

void knn(const double* xy, std::size_t n, Csr graph, Csr groups, const Index* label, const KnnQuery& query,
         std::size_t k, unsigned threads, Index* out_index, double* out_distance) {
    const std::size_t q = query.count;
    // Below a thousand queries or so a slice, starting a thread costs more than it saves.
    auto work = [&](std::size_t lo, std::size_t hi) {
        KnnSearch search(xy, graph, groups, label, n, k);
        for (std::size_t j = lo; j < hi; ++j) {
            const std::size_t i = query.order ? static_cast<std::size_t>(query.order[j]) : j;
            search.run(query.xy + 2 * i, query.start[i], query.exclude ? query.exclude[i] : -1,
                       out_index + i * k, out_distance + i * k);
        }
    };
    parallel_for(q, 1024, threads, [&](std::size_t, std::size_t lo, std::size_t hi) { work(lo, hi); });
}

Tree minimum_spanning_tree(const double* xy, const Index* edges, std::size_t m, std::size_t n) {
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
    for (std::size_t e = 0; e < m; ++e) {
        const Index a = edges[2 * e], b = edges[2 * e + 1];
        live[e] = {squared_distance(xy, a, b), static_cast<Index>(e), renumbered(a), renumbered(b)};
    }
    n = vertex.size();
    constexpr Edge kNone{kInf, std::numeric_limits<Index>::max(), -1, -1};
    std::vector<Index> parent(n);
    std::iota(parent.begin(), parent.end(), 0);
    std::vector<Edge> best(n, kNone), chosen;
    chosen.reserve(n);
    while (!live.empty()) {
        std::size_t kept = 0;
        for (const Edge& e : live) {
            const Index ra = find_root(parent, e.a), rb = find_root(parent, e.b);
            if (ra == rb) continue;  // inside a component for good
            live[kept++] = e;
            if (e < best[ra]) best[ra] = e;
            if (e < best[rb]) best[rb] = e;
        }
        live.resize(kept);
        for (std::size_t v = 0; v < n; ++v) {
            if (best[v].a < 0) continue;
            const Edge e = best[v];
            best[v] = kNone;
            const Index ra = find_root(parent, e.a), rb = find_root(parent, e.b);
            if (ra == rb) continue;  // both components chose the same edge
            parent[ra] = rb;
            chosen.push_back(e);
        }
    }
    for (Edge& e : chosen) {
        const Index a = vertex[e.a], b = vertex[e.b];
        e.a = std::min(a, b), e.b = std::max(a, b);
    }
    std::sort(chosen.begin(), chosen.end(), [](const Edge& e, const Edge& f) {
        return std::tie(e.d2, e.a, e.b) < std::tie(f.d2, f.a, f.b);
    });
    Tree tree;
    tree.edges.reserve(2 * chosen.size());
    tree.lengths.reserve(chosen.size());
    for (const Edge& e : chosen) {
        tree.edges.insert(tree.edges.end(), {e.a, e.b});
        tree.lengths.push_back(std::sqrt(e.d2));
    }
    return tree;
}

std::vector<Index> relative_neighborhood(const double* xy, Csr graph, const Index* edges, std::size_t m,
                                         std::size_t n, std::uint8_t* keep) {
    Visited visited(n);
    std::vector<Index> stack, doubtful;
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
            for (Index i = graph.indptr[u]; i < graph.indptr[u + 1] && !excluded; ++i) {
                const Index r = graph.indices[i];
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
        keep[e] = !excluded;
        if (excluded) doubtful.resize(first_doubt);
    }
    return doubtful;
}

void circumcircles(const double* xy, const Index* simplices, std::size_t m, double* center, double* radius) {
    for (std::size_t j = 0; j < m; ++j) {
        const double* a = xy + 2 * static_cast<std::size_t>(simplices[3 * j]);
        const double* b = xy + 2 * static_cast<std::size_t>(simplices[3 * j + 1]);
        const double* c = xy + 2 * static_cast<std::size_t>(simplices[3 * j + 2]);
        // Relative to a, so that far offsets cancel before anything is squared.
        const double bx = b[0] - a[0], by = b[1] - a[1], cx = c[0] - a[0], cy = c[1] - a[1];
        const double det = 2.0 * (bx * cy - by * cx);
        const double nb = bx * bx + by * by, nc = cx * cx + cy * cy;
        const double ux = (cy * nb - by * nc) / det, uy = (bx * nc - cx * nb) / det;
        center[2 * j] = a[0] + ux;
        center[2 * j + 1] = a[1] + uy;
        radius[j] = std::sqrt(ux * ux + uy * uy);
    }
}

Stars::Stars(Csr graph) : graph_(graph) {}

Stars::Stars(const Index* simplices, const Index* neighbors, std::size_t m, std::size_t n)
    : simplices_(simplices), neighbors_(neighbors), corner_(n, -1) {
    for (std::size_t c = 0; c < 3 * m; ++c) corner_[simplices[c]] = static_cast<Index>(c);
}

template <class F>
void Stars::for_each(Index v, F&& visit) const {
    if (!simplices_) {
        for (Index i = graph_.indptr[v]; i < graph_.indptr[v + 1]; ++i) visit(graph_.indices[i]);
        return;
    }
    // Turn around v across the edges it shares with each triangle: one way until back at the
    // start, or, for a hull vertex, both ways until the hull. Neighbours come twice; no harm.
    const Index first = corner_[v];
    if (first < 0) return;
    auto turn = [&](int side) {  // across the edge opposite corner i + side, always
        Index t = first / 3;
        for (;;) {
            const Index* corners = simplices_ + 3 * t;
            const int i = corners[0] == v ? 0 : corners[1] == v ? 1 : 2;
            visit(corners[(i + 1) % 3]);
            visit(corners[(i + 2) % 3]);
            t = neighbors_[3 * t + (i + side) % 3];
            if (t < 0) return false;
            if (t == first / 3) return true;
        }
    };
    if (!turn(1)) turn(2);
}

Crossings voronoi_crossings(const double* xy, const Stars& stars, const double* a, const double* b,
                            const Index* start, std::size_t segments) {
    Crossings out;
    auto emit = [&](double x, double y, Index v, Index w) {
        const double p[2] = {x, y};
        out.xy.insert(out.xy.end(), {x, y});
        out.radius.push_back(pair_distance(p, xy + 2 * static_cast<std::size_t>(v)));
        out.sites.insert(out.sites.end(), {v, w});
    };
    for (std::size_t s = 0; s < segments; ++s) {
        const double ax = a[2 * s], ay = a[2 * s + 1];
        const double dx = b[2 * s] - ax, dy = b[2 * s + 1] - ay;
        Index v = start[s];
        double t = 0.0;
        emit(ax, ay, v, -1);
        for (;;) {
            // Leave v's cell through the first bisector ahead: with w - v pointing along the
            // segment, |x(t) - w|^2 - |x(t) - v|^2 falls linearly to zero there. Every step
            // moves to a site further along the segment's direction, so the walk ends.
            const double x0 = ax + t * dx, y0 = ay + t * dy;
            const double vx = xy[2 * v], vy = xy[2 * v + 1];
            double exit = kInf;
            Index next = -1;
            stars.for_each(v, [&](Index w) {
                const double wx = xy[2 * w] - vx, wy = xy[2 * w + 1] - vy;
                const double toward = 2.0 * (dx * wx + dy * wy);
                if (!(toward > 0.0)) return;
                const double gap = wx * (xy[2 * w] + vx - 2.0 * x0) + wy * (xy[2 * w + 1] + vy - 2.0 * y0);
                const double tw = t + std::max(gap, 0.0) / toward;
                if (tw < exit || (tw == exit && w < next)) exit = tw, next = w;
            });
            if (next < 0 || exit >= 1.0) break;
            t = exit;
            emit(ax + t * dx, ay + t * dy, v, next);
            v = next;
        }
    }
    return out;
}

}  // namespace pydelaunay
