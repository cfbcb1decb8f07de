#include "pydelaunay/empty_circle.hpp"

#include <algorithm>

#include "pydelaunay/distance.hpp"
#include "pydelaunay/parallel.hpp"

namespace pydelaunay {

Circumcircles circumcircles(const TriangulationView& tri, Watch& watch) {
    Circumcircles out;
    out.centers.resize(2 * tri.m);
    out.radii.resize(tri.m);
    parallel_for(
        tri.m, TriangulationView::kMinPerSlice, worker_count(0),
        [&](std::size_t, std::size_t begin, std::size_t end) {
            WatchTally tally(watch);
            for (std::size_t j = begin; j < end; ++j) {
                tally.step();
                const TriangulationView::Circumcircle circle = tri.circumcircle(static_cast<Index>(j));
                const Vec c = circle.center();
                out.centers[2 * j] = c.x;
                out.centers[2 * j + 1] = c.y;
                out.radii[j] = circle.radius();
            }
        },
        watch);
    return out;
}

Stars::Stars(Graph graph) : graph_(graph) {}

// Any corner of each point, turned to its fan's start when the walk gets there: the walk visits
// few points, and a pass for the hull's corners would cost more than the walk.
Stars::Stars(const TriangulationView& tri) : tri_(tri), corner_(tri.first_corners()) {}

template <class F>
void Stars::for_each(Index v, F&& visit) const {
    if (graph_) {
        for (const Index* w = graph_.begin(v); w != graph_.end(v); ++w) visit(*w);
    } else if (corner_[v] >= 0) {
        tri_.walk_fan(
            tri_.fan_start(static_cast<std::size_t>(corner_[v])), [](Index) {}, visit);
    }
}

Crossings voronoi_crossings(const double* xy, const Stars& stars, const double* a, const double* b,
                            const Index* start, std::size_t segments, Watch& watch) {
    Crossings out;
    auto emit = [&](double x, double y, Index v, Index w) {
        const double p[2] = {x, y};
        out.centers.insert(out.centers.end(), {x, y});
        out.radii.push_back(pair_distance(p, xy + 2 * static_cast<std::size_t>(v)));
        out.sites.insert(out.sites.end(), {v, w});
    };
    WatchTally tally(watch, 256);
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
            tally.step(0);  // a long segment crosses many cells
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
