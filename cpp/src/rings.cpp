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

// -- the rings of a polygon, checked ------------------------------------------------------------

namespace pydelaunay {
namespace {

struct Box {
    Vec lo, hi;
};

Box box_of(Vec a, Vec b) {
    return {{std::min(a.x, b.x), std::min(a.y, b.y)}, {std::max(a.x, b.x), std::max(a.y, b.y)}};
}

bool meets(const Box& a, const Box& b) {
    return a.lo.x <= b.hi.x && b.lo.x <= a.hi.x && a.lo.y <= b.hi.y && b.lo.y <= a.hi.y;
}

bool inside_box(const Box& a, const Box& b) {
    return b.lo.x <= a.lo.x && a.hi.x <= b.hi.x && b.lo.y <= a.lo.y && a.hi.y <= b.hi.y;
}

Box common(const Box& a, const Box& b) {
    return {{std::max(a.lo.x, b.lo.x), std::max(a.lo.y, b.lo.y)},
            {std::min(a.hi.x, b.hi.x), std::min(a.hi.y, b.hi.y)}};
}

Box joined(const Box& a, const Box& b) {
    return {{std::min(a.lo.x, b.lo.x), std::min(a.lo.y, b.lo.y)},
            {std::max(a.hi.x, b.hi.x), std::max(a.hi.y, b.hi.y)}};
}

// A ring read in place: n points of (x, y) interleaved coordinates.
struct RingSpan {
    const double* xy = nullptr;
    std::size_t n = 0;
    Box box{};

    Vec operator[](std::size_t i) const { return at(xy, i); }
    Vec next(std::size_t i) const { return at(xy, i + 1 == n ? 0 : i + 1); }
    Vec prev(std::size_t i) const { return at(xy, i == 0 ? n - 1 : i - 1); }
};

// Where two segments ab and cd meet, decided exactly: not at all, crossing at one point inside
// both, along a piece of both (from, to: lexicographically ordered), or at one point that is an
// end of one of them (touch).
struct Contact {
    enum Kind { none, cross, overlap, touch } kind = none;
    Vec from{0, 0}, to{0, 0};
};

Contact contact(Vec a, Vec b, Vec c, Vec d) {
    const int oc = orientation(a, b, c), od = orientation(a, b, d);
    if (oc == od && oc != 0) return {};
    const int oa = orientation(c, d, a), ob = orientation(c, d, b);
    if (oa == ob && oa != 0) return {};
    if (oc == 0 && od == 0) {  // all four on one line: ordered along it lexicographically
        const Vec lo1 = before(a, b) ? a : b, hi1 = before(a, b) ? b : a;
        const Vec lo2 = before(c, d) ? c : d, hi2 = before(c, d) ? d : c;
        const Vec lo = before(lo1, lo2) ? lo2 : lo1, hi = before(hi1, hi2) ? hi1 : hi2;
        if (before(lo, hi)) return {Contact::overlap, lo, hi};
        if (same(lo, hi)) return {Contact::touch, lo, lo};
        return {};
    }
    if (oc * od < 0 && oa * ob < 0) {  // where, for the message only: scaled by a power of 2
        int exponent = 0;
        std::frexp(std::max({std::abs(a.x), std::abs(a.y), std::abs(b.x), std::abs(b.y), std::abs(c.x),
                             std::abs(c.y), std::abs(d.x), std::abs(d.y)}),
                   &exponent);
        const double down = std::ldexp(1.0, -exponent), up = std::ldexp(1.0, exponent);
        const Vec as = down * a, bs = down * b, cs = down * c, ds = down * d;
        const Vec ab = bs - as, cd = ds - cs;
        const Vec p = as + (cross(cs - as, cd) / cross(ab, cd)) * ab;
        return {Contact::cross, up * p, up * p};
    }
    const Vec p = oc == 0 ? c : od == 0 ? d : oa == 0 ? a : b;
    return {Contact::touch, p, p};
}

// Two rings meeting at a point p: the two ways each goes on from p (its neighbours there).
struct Touch {
    Vec p;
    Index ring, other;
    Vec ring_ways[2], other_ways[2];
};

// Whether the rings cross at the touch: around p, their ways alternate. (Ways along each other
// would be an overlap, found first.)
bool crosses(const Touch& t) {
    struct Way {
        Vec to;
        bool of_ring;
    };
    Way ways[4] = {
        {t.ring_ways[0], true}, {t.ring_ways[1], true}, {t.other_ways[0], false}, {t.other_ways[1], false}};
    std::sort(ways, ways + 4, [&](const Way& u, const Way& v) { return angle_before(t.p, u.to, v.to); });
    return ways[0].of_ring != ways[1].of_ring && ways[1].of_ring != ways[2].of_ring &&
           ways[2].of_ring != ways[3].of_ring;
}

// Edge `edge` of ring `ring`, from its point `edge` to the next.
struct EdgeRef {
    Index ring, edge;
    Box box;
};

// Where p lies against the edge u -> v for the even-odd rule: on it, or whether the edge
// crosses the horizontal ray to the right of p (half-open in y, so a vertex counts once).
enum class Side { miss, cross, on };

inline Side side(Vec p, Vec u, Vec v) {
    if (u.y == v.y)
        return p.y == u.y && std::min(u.x, v.x) <= p.x && p.x <= std::max(u.x, v.x) ? Side::on : Side::miss;
    if ((u.y > p.y) != (v.y > p.y)) {
        const int o = orientation(u, v, p);
        if (o == 0) return Side::on;
        return (o > 0) == (v.y > u.y) ? Side::cross : Side::miss;
    }
    return same(p, u) ? Side::on : Side::miss;
}

// Where each of `points` lies against `ring`: +1 inside, 0 on it, -1 outside (even-odd, exact).
// Many points are sorted by y, and each edge visits only those in its y-range.
void locate(const RingSpan& ring, const std::vector<Vec>& points, std::vector<int>& where) {
    const std::size_t m = points.size();
    where.assign(m, -1);
    if (m <= 4) {
        for (std::size_t q = 0; q < m; ++q) {
            const Vec p = points[q];
            bool inside = false;
            Vec u = ring[ring.n - 1];
            for (std::size_t i = 0; i < ring.n; ++i) {
                const Vec v = ring[i];
                if ((u.y <= p.y || v.y <= p.y) && (u.y >= p.y || v.y >= p.y)) {  // in its y-range
                    const Side s = side(p, u, v);
                    if (s == Side::on) {
                        inside = false;
                        where[q] = 0;
                        break;
                    }
                    inside ^= s == Side::cross;
                }
                u = v;
            }
            if (inside) where[q] = 1;
        }
        return;
    }
    std::vector<std::size_t> order(m);
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(),
              [&](std::size_t i, std::size_t j) { return points[i].y < points[j].y; });
    std::vector<double> ys(m);
    for (std::size_t q = 0; q < m; ++q) ys[q] = points[order[q]].y;
    std::vector<char> inside(m, 0), on(m, 0);
    for (std::size_t i = 0; i < ring.n; ++i) {
        const Vec u = ring[i], v = ring.next(i);
        const auto first = std::lower_bound(ys.begin(), ys.end(), std::min(u.y, v.y)) - ys.begin();
        const auto last = std::upper_bound(ys.begin(), ys.end(), std::max(u.y, v.y)) - ys.begin();
        for (auto q = first; q < last; ++q) {
            if (on[q]) continue;
            const Side s = side(points[order[q]], u, v);
            on[q] = s == Side::on;
            inside[q] ^= s == Side::cross;
        }
    }
    for (std::size_t q = 0; q < m; ++q) where[order[q]] = on[q] ? 0 : inside[q] ? 1 : -1;
}

// Checks one polygon at a time, keeping its buffers from one to the next.
class RingChecker {
  public:
    RingChecker(const double* xy, const Offset* ring_offsets, const Index* shell)
        : xy_(xy), ring_offsets_(ring_offsets), shell_(shell) {}

    // The first issue of the polygon with rings first .. last - 1, if any (polygon left 0).
    bool check(Offset first, Offset last, RingIssue& issue) {
        if (!read(first, last)) return false;
        shell_of_ = shell_ + first;
        found_ = false;
        touches_.clear();
        pair_rings();
        meet_edges();
        if (!found_)
            for (const Touch& t : touches_)
                if (crosses(t)) {
                    report(RingFault::crossing, t.ring, t.other, t.p, t.p);
                    break;
                }
        if (!found_) nest();
        if (found_) issue = issue_;
        return found_;
    }

  private:
    // The polygon's rings; false if one has fewer than 3 points (a polygon found bad before).
    bool read(Offset first, Offset last) {
        rings_.clear();
        for (Offset r = first; r < last; ++r) {
            RingSpan ring{xy_ + 2 * ring_offsets_[r],
                          static_cast<std::size_t>(ring_offsets_[r + 1] - ring_offsets_[r])};
            if (ring.n < 3) return false;
            double lox = ring.xy[0], loy = ring.xy[1], hix = lox, hiy = loy;  // in registers
            for (std::size_t i = 1; i < ring.n; ++i) {
                const double x = ring.xy[2 * i], y = ring.xy[2 * i + 1];
                lox = std::min(lox, x), hix = std::max(hix, x);
                loy = std::min(loy, y), hiy = std::max(hiy, y);
            }
            ring.box = {{lox, loy}, {hix, hiy}};
            rings_.push_back(ring);
        }
        return true;
    }

    // Crossings and overlaps name the lower ring first; outside and nested, the ring at fault.
    void report(RingFault fault, Index ring, Index other, Vec from, Vec to) {
        if (found_) return;
        found_ = true;
        const bool between = fault == RingFault::crossing || fault == RingFault::overlap;
        issue_.fault = fault;
        issue_.ring = between ? std::min(ring, other) : ring;
        issue_.other = between ? std::max(ring, other) : other;
        issue_.from = from;
        issue_.to = to;
    }

    // The pairs of rings whose boxes meet: only they can touch, cross or nest.
    void pair_rings() {
        pairs_.clear();
        order_.resize(rings_.size());
        std::iota(order_.begin(), order_.end(), 0);
        std::sort(order_.begin(), order_.end(),
                  [&](Index i, Index j) { return rings_[i].box.lo.x < rings_[j].box.lo.x; });
        for (std::size_t a = 0; a < order_.size(); ++a)
            for (std::size_t b = a + 1; b < order_.size(); ++b) {
                const Box &p = rings_[order_[a]].box, &q = rings_[order_[b]].box;
                if (q.lo.x > p.hi.x) break;
                if (meets(p, q))
                    pairs_.emplace_back(std::min(order_[a], order_[b]), std::max(order_[a], order_[b]));
            }
        std::sort(pairs_.begin(), pairs_.end());
    }

    Vec from(const EdgeRef& e) const { return rings_[e.ring][e.edge]; }
    Vec to(const EdgeRef& e) const { return rings_[e.ring].next(e.edge); }

    // The ways ring r goes on from p, a point of its edge i.
    void ways(Index r, Index i, Vec p, Vec out[2]) const {
        const RingSpan& ring = rings_[r];
        const auto k = static_cast<std::size_t>(i);
        if (same(p, ring[k])) {
            out[0] = ring.prev(k), out[1] = ring.next(k);
        } else if (same(p, ring.next(k))) {
            out[0] = ring[k], out[1] = ring.next(k + 1 == ring.n ? 0 : k + 1);
        } else {
            out[0] = ring[k], out[1] = ring.next(k);
        }
    }

    // Two edges of different rings.
    void test(const EdgeRef& e, const EdgeRef& f) {
        if (!meets(e.box, f.box)) return;
        const Contact c = contact(from(e), to(e), from(f), to(f));
        if (c.kind == Contact::cross) report(RingFault::crossing, e.ring, f.ring, c.from, c.to);
        if (c.kind == Contact::overlap) report(RingFault::overlap, e.ring, f.ring, c.from, c.to);
        if (c.kind == Contact::touch) {
            Touch t{c.from, e.ring, f.ring, {}, {}};
            ways(e.ring, e.edge, c.from, t.ring_ways);
            ways(f.ring, f.edge, c.from, t.other_ways);
            touches_.push_back(t);
        }
    }

    // Every pair of `edges` from different rings whose boxes meet, swept along x.
    void sweep(std::vector<EdgeRef>& edges) {
        std::sort(edges.begin(), edges.end(),
                  [](const EdgeRef& e, const EdgeRef& f) { return e.box.lo.x < f.box.lo.x; });
        active_.clear();
        for (std::size_t k = 0; k < edges.size() && !found_; ++k) {
            const EdgeRef& e = edges[k];
            std::size_t kept = 0;
            for (const std::size_t a : active_) {
                if (edges[a].box.hi.x < e.box.lo.x) continue;
                active_[kept++] = a;
                if (edges[a].ring != e.ring) test(edges[a], e);
            }
            active_.resize(kept);
            active_.push_back(k);
        }
    }

    // The edges of ring r whose boxes meet `near`, and the box of them all (`reach`).
    void add_edges(Index r, const Box& near, std::vector<EdgeRef>& out, Box* reach = nullptr) const {
        const RingSpan& ring = rings_[r];
        const double lox = near.lo.x, loy = near.lo.y, hix = near.hi.x, hiy = near.hi.y;
        const double* xy = ring.xy;
        for (std::size_t i = 0; i < ring.n; ++i) {
            const std::size_t j = i + 1 == ring.n ? 0 : i + 1;
            const double ux = xy[2 * i], uy = xy[2 * i + 1], vx = xy[2 * j], vy = xy[2 * j + 1];
            if ((ux < lox && vx < lox) || (ux > hix && vx > hix) || (uy < loy && vy < loy) ||
                (uy > hiy && vy > hiy))
                continue;
            const Box b = box_of({ux, uy}, {vx, vy});
            out.push_back({r, static_cast<Index>(i), b});
            if (reach) *reach = out.size() == 1 ? b : joined(*reach, b);
        }
    }

    // Edges of different rings that cross, overlap or touch. Ring by ring pair, the edges of
    // one within the other's box, and of the other within the box of those (few, usually none);
    // with many pairs, all edges in one sweep.
    void meet_edges() {
        std::size_t work = 0, total = 0;
        for (const auto& [a, b] : pairs_) work += rings_[a].n + rings_[b].n;
        for (const RingSpan& ring : rings_) total += ring.n;
        if (work > 4 * total + 64) {
            edges_.clear();
            const Box all{
                {-std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()},
                {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()}};
            for (Index r = 0; r < static_cast<Index>(rings_.size()); ++r) add_edges(r, all, edges_);
            sweep(edges_);
            return;
        }
        for (const auto& [a, b] : pairs_) {
            const Box both = common(rings_[a].box, rings_[b].box);
            edges_.clear();
            Box reach{};
            add_edges(a, both, edges_, &reach);
            const std::size_t na = edges_.size();
            if (na == 0) continue;
            add_edges(b, common(reach, both), edges_);
            const std::size_t nb = edges_.size() - na;
            if (na * nb <= 256) {
                for (std::size_t i = 0; i < na && !found_; ++i)
                    for (std::size_t j = na; j < edges_.size() && !found_; ++j) test(edges_[i], edges_[j]);
            } else {
                sweep(edges_);
            }
            if (found_) return;
        }
    }

    // Whether ring `inner` lies inside ring `outer`, for rings that neither cross nor overlap:
    // as any of its points off `outer` does (`first` is where its first point lies).
    bool lies_inside(Index inner, Index outer, int first) {
        if (first != 0) return first > 0;
        const RingSpan& ring = rings_[inner];
        probe_.clear();
        for (std::size_t i = 1; i < ring.n; ++i) probe_.push_back(ring[i]);
        for (std::size_t i = 0; i < ring.n; ++i)
            probe_.push_back(0.5 * ring[i] + 0.5 * ring.next(i));  // no overflow
        locate(rings_[outer], probe_, where_);
        for (const int w : where_)
            if (w != 0) return w > 0;
        return false;  // every point on it: cannot be inside
    }

    // Which rings lie inside which, and whether that is as each ring's role wants it.
    void nest() {
        // (outer, inner) for the pairs where the inner box is within the outer one.
        tests_.clear();
        for (const auto& [a, b] : pairs_) {
            if (inside_box(rings_[a].box, rings_[b].box)) tests_.emplace_back(b, a);
            if (inside_box(rings_[b].box, rings_[a].box)) tests_.emplace_back(a, b);
        }
        std::sort(tests_.begin(), tests_.end());
        const std::size_t count = rings_.size();
        depth_.assign(count, 0);
        inside_.clear();  // (inner, outer)
        for (std::size_t t = 0; t < tests_.size();) {
            const Index outer = tests_[t].first;
            std::size_t u = t;
            probe_.clear();
            for (; u < tests_.size() && tests_[u].first == outer; ++u)
                probe_.push_back(rings_[tests_[u].second][0]);
            locate(rings_[outer], probe_, firsts_);
            for (std::size_t k = t; k < u; ++k) {
                const Index inner = tests_[k].second;
                if (lies_inside(inner, outer, firsts_[k - t])) {
                    inside_.emplace_back(inner, outer);
                    ++depth_[inner];
                }
            }
            t = u;
        }
        // A ring's parent: the innermost ring it lies in (rings that do not cross are nested).
        parent_.assign(count, -1);
        for (const auto& [inner, outer] : inside_)
            if (parent_[inner] < 0 || depth_[outer] > depth_[parent_[inner]]) parent_[inner] = outer;
        std::sort(inside_.begin(), inside_.end());
        auto is_exterior = [&](Index r) { return r >= 0 && shell_of_[r] == r; };
        auto in = [&](Index inner, Index outer) {
            return std::binary_search(inside_.begin(), inside_.end(), std::make_pair(inner, outer));
        };
        auto in_an_exterior = [&](Index inner) {
            auto p = std::lower_bound(inside_.begin(), inside_.end(), std::make_pair(inner, Index{-1}));
            for (; p != inside_.end() && p->first == inner; ++p)
                if (is_exterior(p->second)) return true;
            return false;
        };
        // Holes first: their faults are the usual ones, and name the hole.
        for (Index r = 0; r < static_cast<Index>(count) && !found_; ++r) {
            const Index shell = shell_of_[r], parent = parent_[r];
            if (shell == r) continue;
            if (shell >= 0 ? parent == shell : is_exterior(parent)) continue;
            if (shell >= 0 ? in(r, shell) : in_an_exterior(r))
                report(RingFault::nested, r, parent, rings_[r][0], rings_[r][0]);
            else
                report(RingFault::outside, r, shell, rings_[r][0], rings_[r][0]);
        }
        // An exterior lies outside every ring, or in a hole of another exterior.
        for (Index r = 0; r < static_cast<Index>(count) && !found_; ++r) {
            const Index parent = parent_[r];
            if (shell_of_[r] != r || parent < 0) continue;
            const Index its_shell = shell_of_[parent];
            if (its_shell < 0 || its_shell == parent || its_shell == r)
                report(RingFault::nested, r, parent, rings_[r][0], rings_[r][0]);
        }
    }

    const double* xy_;
    const Offset* ring_offsets_;
    const Index* shell_;
    const Index* shell_of_ = nullptr;
    bool found_ = false;
    RingIssue issue_;
    std::vector<RingSpan> rings_;
    std::vector<Index> order_, depth_, parent_;
    std::vector<std::pair<Index, Index>> pairs_, tests_, inside_;
    std::vector<EdgeRef> edges_;
    std::vector<std::size_t> active_;
    std::vector<Touch> touches_;
    std::vector<Vec> probe_;
    std::vector<int> where_, firsts_;
};

}  // namespace

std::vector<RingIssue> check_rings(const double* xy, const Offset* ring_offsets,
                                   const Offset* polygon_offsets, std::size_t polygons, const Index* shell) {
    std::vector<RingIssue> issues;
    RingChecker checker(xy, ring_offsets, shell);
    RingIssue issue;
    for (std::size_t k = 0; k < polygons; ++k)
        if (checker.check(polygon_offsets[k], polygon_offsets[k + 1], issue)) {
            issue.polygon = static_cast<Offset>(k);
            issues.push_back(issue);
        }
    return issues;
}

}  // namespace pydelaunay
