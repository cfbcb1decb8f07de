// A Delaunay triangulation's arrays, borrowed, in the layout of scipy.spatial.Delaunay (see
// delaunay.hpp), with the walks every topic over them makes: each edge once, around a vertex,
// and the circumcentres. Plain C++, no CGAL.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "pydelaunay/index.hpp"
#include "pydelaunay/parallel.hpp"
#include "pydelaunay/vec.hpp"

namespace pydelaunay {

// The side of `triangle` opposite its corner `side`, from `from` to `to` counter-clockwise, with
// the triangle `across` it (-1 on the hull).
struct TriangleEdge {
    Index triangle, side, across, from, to;
};

struct TriangulationView {
    const double* xy = nullptr;  // n points, x and y interleaved
    std::size_t n = 0;
    const Index* simplices = nullptr;  // m counter-clockwise triangles
    const Index* neighbors = nullptr;  // neighbors[3j + i] is opposite simplices[3j + i], -1 on the hull
    std::size_t m = 0;

    // The position (0, 1 or 2) of vertex v in triangle j.
    Index corner_of(Index j, Index v) const {
        const Index* t = simplices + 3 * j;
        return t[0] == v ? 0 : t[1] == v ? 1 : 2;
    }

    // visit(TriangleEdge) for each edge of triangles [begin, end) once: seen from the
    // higher-numbered of its two triangles (across < triangle), or from its only one (across -1,
    // a hull edge). In row order: the order edges are listed in.
    template <class Visit>
    void for_each_edge(std::size_t begin, std::size_t end, Visit visit) const {
        // Locals, not members: the visits' writes could otherwise alias them, and every step
        // would load them again.
        const Index *s = simplices, *nb = neighbors;
        for (std::size_t j = begin; j < end; ++j)
            for (std::size_t i = 0; i < 3; ++i) {
                const Index k = nb[3 * j + i];
                if (k < static_cast<Index>(j))
                    visit(TriangleEdge{static_cast<Index>(j), static_cast<Index>(i), k,
                                       s[3 * j + (i + 1) % 3], s[3 * j + (i + 2) % 3]});
            }
    }
    template <class Visit>
    void for_each_edge(Visit visit) const {
        for_each_edge(0, m, visit);
    }

    // Whether the triangle clockwise of corner c around its vertex is missing: c is then where
    // that vertex's fan starts, for a walk that covers it in one sweep.
    bool opens_fan(std::size_t c) const { return neighbors[c - c % 3 + (c % 3 + 2) % 3] < 0; }

    // Per point, the corner 3j + i where its fan starts (see opens_fan; any corner for an inner
    // point), -1 for a point in no triangle (a duplicate). `degree`, if given, receives each
    // point's number of neighbours.
    std::vector<Index> fan_starts(std::vector<Index>* degree = nullptr) const {
        std::vector<Index> start = first_corners();
        if (degree) degree->assign(n, 0);
        for (std::size_t c = 0; c < 3 * m; ++c) {
            const bool hull = opens_fan(c);
            if (hull) start[simplices[c]] = static_cast<Index>(c);
            if (degree) (*degree)[simplices[c]] += hull ? 2 : 1;  // a hull fan has one more neighbour
        }
        return start;
    }

    // Per point, its first corner, -1 for a point in no triangle. Stores only, backwards so that
    // the first is written last: reading start[v] for each corner would wait on a cache miss
    // each time (points in input order are scattered over the triangles).
    std::vector<Index> first_corners() const {
        std::vector<Index> first(n, -1);
        for (std::size_t c = 3 * m; c-- > 0;) first[simplices[c]] = static_cast<Index>(c);
        return first;
    }

    // The corner where the fan through corner c starts (fan_starts' corner of its point): c
    // for an inner point, else the hull corner found turning clockwise from c.
    std::size_t fan_start(std::size_t c) const {
        const Index v = simplices[c];
        const auto first = static_cast<Index>(c / 3);
        Index j = first, i = static_cast<Index>(c % 3);
        while (true) {
            const Index k = neighbors[3 * j + (i + 2) % 3];
            if (k < 0) return static_cast<std::size_t>(3 * j + i);
            if (k == first) return c;
            j = k;
            i = corner_of(k, v);
        }
    }

    // Walks the fan of the point at corner c counter-clockwise from there: on_triangle(j) for
    // each triangle, on_neighbour(u) for each neighbouring point. Returns whether the fan is
    // open (a hull point: its Voronoi region is unbounded). From a fan_starts corner it covers
    // the whole fan.
    template <class OnTriangle, class OnNeighbour>
    bool walk_fan(std::size_t c, OnTriangle on_triangle, OnNeighbour on_neighbour) const {
        const Index v = simplices[c];
        const auto first = static_cast<Index>(c / 3);
        Index j = first, i = static_cast<Index>(c % 3);
        while (true) {
            on_triangle(j);
            on_neighbour(simplices[3 * j + (i + 1) % 3]);
            const Index k = neighbors[3 * j + (i + 1) % 3];
            if (k < 0) {
                on_neighbour(simplices[3 * j + (i + 2) % 3]);
                return true;
            }
            if (k == first) return false;
            j = k;
            i = corner_of(k, v);
        }
    }

    // Runs visit(t, c) for the corner c that starts each point's fan (`start`, from fan_starts),
    // on all threads (t is the thread's slice), in triangle order: neighbouring triangles are
    // near each other in memory, points in input order are not, and cache misses would dominate.
    // With `watch`, each fan is counted as one item done (see parallel.hpp).
    template <class Visit>
    void for_each_fan(const std::vector<Index>& start, Visit visit, Watch& watch) const {
        // Marked by corner first: reading start[] by vertex for every corner missed the cache.
        std::vector<std::uint8_t> starts_fan(3 * m, 0);
        for (const Index c : start)
            if (c >= 0) starts_fan[c] = 1;
        parallel_for(
            3 * m, kMinPerSlice, worker_count(0),
            [&](std::size_t t, std::size_t begin, std::size_t end) {
                WatchTally tally(watch, 1024);
                for (std::size_t c = begin; c < end; ++c)
                    if (starts_fan[c]) {
                        visit(t, c);
                        tally.step();
                    }
            },
            watch);
    }
    template <class Visit>
    void for_each_fan(const std::vector<Index>& start, Visit visit) const {
        Watch unwatched;
        for_each_fan(start, visit, unwatched);
    }

    // Loops over a triangulation's items go on every core in slices of at least this many.
    static constexpr std::size_t kMinPerSlice = 100000;

    // Triangle j's circumcircle as Delaunay.circumcenters computes it: in half coordinates no
    // difference overflows, and in units of the triangle's size squares neither underflow nor
    // overflow. Infinite for a triangle too flat for the determinant.
    struct Circumcircle {
        double ax, ay, scale, ux, uy;  // centre 2 (a + scale u), for a the half first corner

        Vec center() const { return {2.0 * (ax + scale * ux), 2.0 * (ay + scale * uy)}; }
        double radius() const { return 2.0 * scale * std::sqrt(ux * ux + uy * uy); }
    };

    // Computed from the corner of lowest index on, so that the circle is the same to the last bit
    // whichever corner the triangulation lists first (a triangulation built in another order).
    Circumcircle circumcircle(Index j) const {
        const Index* s = simplices + 3 * j;
        // Without branches: which corner is lowest is as good as random.
        const int low01 = s[1] < s[0];
        const int first = s[2] < s[low01] ? 2 : low01;
        const Index t[3] = {s[first], s[first == 2 ? 0 : first + 1], s[first == 0 ? 2 : first - 1]};
        const double ax = 0.5 * xy[2 * t[0]], ay = 0.5 * xy[2 * t[0] + 1];
        double d1x = 0.5 * xy[2 * t[1]] - ax, d1y = 0.5 * xy[2 * t[1] + 1] - ay;
        double d2x = 0.5 * xy[2 * t[2]] - ax, d2y = 0.5 * xy[2 * t[2] + 1] - ay;
        const double scale = std::max({std::abs(d1x), std::abs(d1y), std::abs(d2x), std::abs(d2y)});
        d1x /= scale, d1y /= scale, d2x /= scale, d2y /= scale;
        const double det = 2.0 * (d1x * d2y - d1y * d2x);
        const double n1 = d1x * d1x + d1y * d1y, n2 = d2x * d2x + d2y * d2y;
        return {ax, ay, scale, (d2y * n1 - d1y * n2) / det, (d1x * n2 - d2x * n1) / det};
    }

    Vec circumcenter(Index j) const { return circumcircle(j).center(); }
};

}  // namespace pydelaunay
