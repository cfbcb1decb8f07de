#include "pydelaunay/rings.hpp"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <limits>
#include <map>
#include <numeric>
#include <utility>

#include "pydelaunay/predicates.hpp"
#include "pydelaunay/union_find.hpp"

namespace pydelaunay {

int exact_orientation(Vec a, Vec b, Vec c) {
    std::int8_t side;
    orient2d(&a.x, &b.x, &c.x, 1, &side);
    return side;
}

double signed_area(const Ring& ring) {
    double twice = 0;
    for (std::size_t i = 1; i + 1 < ring.size(); ++i)
        twice += cross(ring[i] - ring[0], ring[i + 1] - ring[0]);
    return 0.5 * twice;
}

double tidy_tolerance(const Ring& ring) {
    double scale = 0;
    for (const Vec& v : ring) scale = std::max({scale, std::abs(v.x), std::abs(v.y)});
    return tidy_tolerance(scale);
}

namespace {

// Drops the points that repeat their predecessor to within two ulps.
void drop_repeats(Ring& ring) {
    const double tol = tidy_tolerance(ring);
    std::size_t kept = 0;
    for (const Vec& v : ring)
        if (kept == 0 || !near(v, ring[kept - 1], tol)) ring[kept++] = v;
    while (kept > 1 && near(ring[kept - 1], ring[0], tol)) --kept;
    ring.resize(kept);
}

}  // namespace

bool tidy(Ring& ring) {
    drop_repeats(ring);
    if (ring.size() < 3 || signed_area(ring) == 0) ring.clear();
    return !ring.empty();
}

bool tidy_convex(Ring& ring) {
    drop_repeats(ring);
    // One pass keeps a chain that turns left at every corner (a corner that does not is dropped,
    // and the turn before it looked at again), then the turns across the ring's start. What is
    // left has area, so it needs no test of its own.
    std::size_t kept = 0;
    for (std::size_t i = 0; i < ring.size(); ++i) {
        const Vec v = ring[i];
        while (kept >= 2 && orientation(ring[kept - 2], ring[kept - 1], v) <= 0) --kept;
        ring[kept++] = v;
    }
    ring.resize(kept);
    while (ring.size() >= 3) {
        const std::size_t k = ring.size();
        if (orientation(ring[k - 2], ring[k - 1], ring[0]) <= 0) {
            ring.pop_back();
        } else if (orientation(ring[k - 1], ring[0], ring[1]) <= 0) {
            ring.erase(ring.begin());
        } else {
            return true;
        }
    }
    ring.clear();
    return false;
}

namespace {

bool same(Vec a, Vec b) { return a.x == b.x && a.y == b.y; }
bool before(Vec a, Vec b) { return a.x < b.x || (a.x == b.x && a.y < b.y); }

struct Edge {
    Vec from, to;
};

// The ring points, distinct, sorted by x and by y: the points on a segment are found in the
// narrower of its two slabs.
class PointIndex {
  public:
    // Whether some point came twice.
    bool repeats = false;

    explicit PointIndex(const std::vector<Ring>& rings) {
        for (const Ring& ring : rings) by_x_.insert(by_x_.end(), ring.begin(), ring.end());
        std::sort(by_x_.begin(), by_x_.end(), before);
        const auto last = std::unique(by_x_.begin(), by_x_.end(), same);
        repeats = last != by_x_.end();
        by_x_.erase(last, by_x_.end());
        by_y_ = by_x_;
        std::sort(by_y_.begin(), by_y_.end(),
                  [](Vec a, Vec b) { return a.y < b.y || (a.y == b.y && a.x < b.x); });
    }

    // The points on the segment ab strictly between its ends, in `inner`: exactly on it, or
    // within `tol` of it and not of its ends (a corner that rounding put beside an edge through
    // it, which would otherwise cross the edge or touch it at no shared point).
    void on_segment(Vec a, Vec b, double tol, std::vector<Vec>& inner) const {
        inner.clear();
        const Vec lo{std::min(a.x, b.x) - tol, std::min(a.y, b.y) - tol};
        const Vec hi{std::max(a.x, b.x) + tol, std::max(a.y, b.y) + tol};
        const auto xs = slab(by_x_, lo.x, hi.x, &Vec::x), ys = slab(by_y_, lo.y, hi.y, &Vec::y);
        const bool in_x = xs.second - xs.first <= ys.second - ys.first;
        const auto [first, last] = in_x ? xs : ys;
        const Vec d = b - a;
        const bool along_x = std::abs(d.x) >= std::abs(d.y);  // the edge's longer coordinate
        const double s0 = along_x ? std::min(a.x, b.x) : std::min(a.y, b.y);
        const double s1 = along_x ? std::max(a.x, b.x) : std::max(a.y, b.y);
        const double reach = tol * std::max(std::abs(d.x), std::abs(d.y));
        for (auto p = first; p != last; ++p) {
            if (p->x < lo.x || p->x > hi.x || p->y < lo.y || p->y > hi.y) continue;
            const double s = along_x ? p->x : p->y;
            if (s <= s0 || s >= s1) continue;  // at or beyond an end
            if (s - s0 > tol && s1 - s > tol && std::abs(cross(d, *p - a)) <= reach)
                inner.push_back(*p);
            else if (orientation(a, b, *p) == 0)
                inner.push_back(*p);
        }
    }

  private:
    using Iterator = std::vector<Vec>::const_iterator;

    static std::pair<Iterator, Iterator> slab(const std::vector<Vec>& sorted, double lo, double hi,
                                              double Vec::*axis) {
        const auto first =
            std::partition_point(sorted.begin(), sorted.end(), [&](const Vec& p) { return p.*axis < lo; });
        const auto last =
            std::partition_point(first, sorted.end(), [&](const Vec& p) { return p.*axis <= hi; });
        return {first, last};
    }

    std::vector<Vec> by_x_, by_y_;
};

// How many trailing bits of the significand are zero: a computed point uses all of them, an
// input one (an integer, say) few, so the roundest of a cluster is the likeliest to be exact.
int zero_bits(double v) {
    std::uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    bits &= (std::uint64_t{1} << 52) - 1;
    return bits == 0 ? 52 : __builtin_ctzll(bits);
}

// Points within `tol` of each other that are not one (a cell corner computed a few ulps away
// from the domain vertex it truly is) move onto one of them, the roundest, so that the rings
// meet there instead of crossing. Returns whether any moved.
bool snap_near_points(std::vector<Ring>& rings, double tol) {
    std::vector<Vec> points;
    for (const Ring& ring : rings) points.insert(points.end(), ring.begin(), ring.end());
    std::sort(points.begin(), points.end(), before);
    points.erase(std::unique(points.begin(), points.end(), same), points.end());
    UnionFind near_points(points.size());
    auto root = [&](std::size_t i) {
        return static_cast<std::size_t>(near_points.find(static_cast<Index>(i)));
    };
    bool any = false;
    for (std::size_t i = 0; i < points.size(); ++i)
        for (std::size_t j = i + 1; j < points.size() && points[j].x - points[i].x <= tol; ++j)
            if (std::abs(points[j].y - points[i].y) <= tol) {
                near_points.join(static_cast<Index>(j), static_cast<Index>(i));
                any = true;
            }
    if (!any) return false;
    std::vector<Vec> snapped(points.size());
    std::vector<int> roundness(points.size(), -1);
    for (std::size_t i = 0; i < points.size(); ++i) {
        const std::size_t r = root(i);
        const int z = zero_bits(points[i].x) + zero_bits(points[i].y);
        if (z > roundness[r]) roundness[r] = z, snapped[r] = points[i];
    }
    for (Ring& ring : rings) {
        for (Vec& v : ring)
            v = snapped[root(static_cast<std::size_t>(
                std::lower_bound(points.begin(), points.end(), v, before) - points.begin()))];
        tidy(ring);
    }
    rings.erase(std::remove_if(rings.begin(), rings.end(), [](const Ring& ring) { return ring.empty(); }),
                rings.end());
    return true;
}

// The edges of the rings, each cut at the points that lie on it. Returns whether any was cut.
bool split_edges(const std::vector<Ring>& rings, const PointIndex& points, double tol,
                 std::vector<Edge>& edges) {
    bool cut = false;
    std::vector<Vec> inner;
    for (const Ring& ring : rings) {
        for (std::size_t i = 0, k = ring.size(); i < k; ++i) {
            const Vec a = ring[i], b = ring[i + 1 < k ? i + 1 : 0];
            points.on_segment(a, b, tol, inner);
            if (!inner.empty()) {
                cut = true;
                // On the edge (or beside it) and distinct: ordered along it by its longer coordinate.
                const bool by_x = std::abs(b.x - a.x) >= std::abs(b.y - a.y);
                const bool up = by_x ? b.x > a.x : b.y > a.y;
                std::sort(inner.begin(), inner.end(), [&](Vec p, Vec q) {
                    const double s = by_x ? p.x : p.y, t = by_x ? q.x : q.y;
                    return up ? s < t : s > t;
                });
            }
            Vec from = a;
            for (const Vec& p : inner) edges.push_back({from, p}), from = p;
            edges.push_back({from, b});
        }
    }
    return cut;
}

// Edges that run both ways between two points cancel in pairs: the region lies on neither side.
// Every point stays the end of as many edges as it is the start of.
void cancel_opposite(std::vector<Edge>& edges) {
    struct Key {
        Vec lo, hi;
        int sign;
    };
    std::vector<Key> keys;
    keys.reserve(edges.size());
    for (const Edge& e : edges)
        keys.push_back(before(e.from, e.to) ? Key{e.from, e.to, 1} : Key{e.to, e.from, -1});
    std::sort(keys.begin(), keys.end(), [](const Key& p, const Key& q) {
        return before(p.lo, q.lo) || (same(p.lo, q.lo) && before(p.hi, q.hi));
    });
    edges.clear();
    for (std::size_t i = 0; i < keys.size();) {
        int net = 0;
        std::size_t j = i;
        for (; j < keys.size() && same(keys[j].lo, keys[i].lo) && same(keys[j].hi, keys[i].hi); ++j)
            net += keys[j].sign;
        for (; net > 0; --net) edges.push_back({keys[i].lo, keys[i].hi});
        for (; net < 0; ++net) edges.push_back({keys[i].hi, keys[i].lo});
        i = j;
    }
}

// Whether the direction from o to p comes before the one from o to q, counter-clockwise from
// +x. Exact: the half-plane by signs of differences, then the orientation.
bool angle_before(Vec o, Vec p, Vec q) {
    auto half = [o](Vec v) { return v.y > o.y || (v.y == o.y && v.x > o.x) ? 0 : 1; };
    const int hp = half(p), hq = half(q);
    return hp != hq ? hp < hq : orientation(o, p, q) > 0;
}

// next[e] for each edge: where the boundary goes on at the end of e. Of the edges leaving that
// point, the first clockwise from the way back along e, so that the region stays on the left and
// a boundary that meets itself at a point closes there (the smallest loops).
std::vector<std::size_t> link_edges(const std::vector<Edge>& edges) {
    std::vector<std::size_t> leaving(edges.size());
    std::iota(leaving.begin(), leaving.end(), 0);
    std::sort(leaving.begin(), leaving.end(), [&](std::size_t i, std::size_t j) {
        const Edge &e = edges[i], &f = edges[j];
        if (!same(e.from, f.from)) return before(e.from, f.from);
        return angle_before(e.from, e.to, f.to);
    });
    std::vector<std::size_t> next(edges.size());
    std::vector<bool> taken(edges.size(), false);
    for (std::size_t i = 0; i < edges.size(); ++i) {
        const Vec v = edges[i].to, back = edges[i].from;
        const auto first = std::partition_point(leaving.begin(), leaving.end(),
                                                [&](std::size_t j) { return before(edges[j].from, v); });
        const auto last =
            std::partition_point(first, leaving.end(), [&](std::size_t j) { return same(edges[j].from, v); });
        if (first == last) {  // cannot happen: every point is left as often as it is reached
            next[i] = i;
            continue;
        }
        auto at = std::partition_point(first, last,
                                       [&](std::size_t j) { return angle_before(v, edges[j].to, back); });
        do at = (at == first ? last : at) - 1;
        while (taken[*at]);
        taken[*at] = true;
        next[i] = *at;
    }
    return next;
}

// Cuts a ring where it passes through one point twice: each loop between is a ring of its own.
template <class Keep>
void cut_at_repeats(const Ring& ring, Keep keep) {
    Ring path;
    std::map<std::pair<double, double>, std::size_t> seen;  // point -> its place in path
    for (const Vec& v : ring) {
        const auto found = seen.find({v.x, v.y});
        if (found == seen.end()) {
            seen.emplace(std::make_pair(v.x, v.y), path.size());
            path.push_back(v);
            continue;
        }
        // path[found..] returns to v: a loop of its own.
        Ring loop(path.begin() + static_cast<std::ptrdiff_t>(found->second), path.end());
        for (std::size_t i = found->second + 1; i < path.size(); ++i) seen.erase({path[i].x, path[i].y});
        path.resize(found->second + 1);
        keep(std::move(loop));
    }
    keep(std::move(path));
}

}  // namespace

void regularize(std::vector<Ring>& rings, double tol, std::vector<Ring>& exteriors,
                std::vector<Ring>& holes) {
    auto keep = [&](Ring&& ring) {
        const double area = ring.size() < 3 ? 0.0 : signed_area(ring);
        if (area != 0) (area > 0 ? exteriors : holes).push_back(std::move(ring));
    };
    for (const Ring& ring : rings) tol = std::max(tol, tidy_tolerance(ring));
    const bool snapped = snap_near_points(rings, tol);
    const PointIndex points(rings);
    std::vector<Edge> edges;
    const bool cut = split_edges(rings, points, tol, edges);
    if (!snapped && !points.repeats && !cut) {  // the usual case: the rings are simple and apart
        for (Ring& ring : rings) keep(std::move(ring));
        return;
    }
    cancel_opposite(edges);
    const std::vector<std::size_t> next = link_edges(edges);
    std::vector<bool> traced(edges.size(), false);
    Ring ring;
    for (std::size_t start = 0; start < edges.size(); ++start) {
        if (traced[start]) continue;
        ring.clear();
        for (std::size_t e = start; !traced[e]; e = next[e]) {
            traced[e] = true;
            ring.push_back(edges[e].from);
        }
        cut_at_repeats(ring, keep);
    }
}

}  // namespace pydelaunay
