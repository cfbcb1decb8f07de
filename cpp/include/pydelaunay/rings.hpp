// Polygon rings in floating point, with the decisions that make a ring valid taken by exact
// predicates: the turn at a corner, strict convexity, and the regularized polygon a set of
// rings bounds. Plain C++ (the exact fallback links to predicates.cpp).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "pydelaunay/index.hpp"
#include "pydelaunay/vec.hpp"

namespace pydelaunay {

// A ring of points, not closed (the first point is not repeated).
using Ring = std::vector<Vec>;

int exact_orientation(Vec a, Vec b, Vec c);

// The turn a -> b -> c, exactly: +1 left, -1 right, 0 straight on (or back). Shewchuk's static
// error bound settles almost every case in floating point; the rest, and anything near
// underflow or overflow where the bound does not hold, goes to the exact predicate.
inline int orientation(Vec a, Vec b, Vec c) {
    const double left = (a.x - c.x) * (b.y - c.y), right = (a.y - c.y) * (b.x - c.x);
    const double det = left - right, permanent = std::abs(left) + std::abs(right);
    constexpr double kEpsilon = 0x1p-53;
    constexpr double kBound = (3.0 + 16.0 * kEpsilon) * kEpsilon;
    constexpr double kSafeMin = 1e-280, kSafeMax = 1e280;
    if (permanent > kSafeMin && permanent < kSafeMax) {
        if (det > kBound * permanent) return 1;
        if (-det > kBound * permanent) return -1;
    }
    return exact_orientation(a, b, c);
}

// The corners lo and hi of the smallest axis-aligned box around a ring with points.
inline void bounding_box(const Ring& ring, Vec& lo, Vec& hi) {
    lo = hi = ring[0];
    for (const Vec& v : ring) {
        lo = {std::min(lo.x, v.x), std::min(lo.y, v.y)};
        hi = {std::max(hi.x, v.x), std::max(hi.y, v.y)};
    }
}

// Appends the ring's points to (x, y) interleaved coordinates.
template <class Coords>
void append_ring(const Ring& ring, Coords& coords) {
    for (const Vec& v : ring) {
        coords.push_back(v.x);
        coords.push_back(v.y);
    }
}

// The signed area, positive counter-clockwise. Relative to the first point: far from the
// origin (offsets of 1e15) the sum does not cancel.
double signed_area(const Ring& ring);

// Two ulps of the largest coordinate (of the ring): how near two points must be to count as
// one (a corner computed twice, from either side of it).
inline double tidy_tolerance(double scale) { return 2 * std::numeric_limits<double>::epsilon() * scale; }
double tidy_tolerance(const Ring& ring);

inline bool near(Vec a, Vec b, double tol) {
    return std::abs(a.x - b.x) <= tol && std::abs(a.y - b.y) <= tol;
}

// Drops points that repeat their predecessor to within two ulps (a corner computed twice, from
// either side of it), then a ring left without area: GEOS counts such spikes and slivers as
// self-intersections. Returns whether the ring is left.
bool tidy(Ring& ring);

// tidy for a ring meant to be convex and counter-clockwise (a clipped Voronoi cell): also drops
// the corners where it does not turn strictly left (exactly), which rounding makes of a corner
// computed twice a little apart. What is left is strictly convex. Returns whether anything is.
bool tidy_convex(Ring& ring);

// The regularized polygon that `rings` bound (the region on the left of every edge; rings as
// the stitching leaves them, each tidy), as valid OGC rings: counter-clockwise exteriors and
// clockwise holes. Edges that run along each other in opposite directions cancel (zero-area
// spikes, a hole's side along its exterior's), and a boundary through one point twice is cut
// there: two exteriors touching at a point, or an exterior and a hole touching it. Which points
// coincide, lie on an edge or turn back is decided exactly; rounding is allowed for by `tol`
// (at least tidy's two ulps of the rings, more where points were rounded from larger
// coordinates): points within it of each other become one, the roundest, and an edge is split
// at the points within it beside the edge. So areas change by rounding at most.
void regularize(std::vector<Ring>& rings, double tol, std::vector<Ring>& exteriors, std::vector<Ring>& holes);

// What makes a polygon's rings lose area in a triangulation of their nesting levels (OGC
// validity, as far as area goes): two rings that cross, or share an edge or a piece of one; a
// hole not inside its exterior; a ring inside a ring it must not be inside (a hole in another
// hole, an exterior in an exterior or in its own hole).
enum class RingFault : std::uint8_t { crossing, overlap, outside, nested };

// The first fault found in polygon `polygon`: rings `ring` and `other` (indices among the
// polygon's rings; `other` is -1 for "no exterior"), and where: the crossing point (from == to),
// the shared piece of edge from `from` to `to`, or a point of `ring` (outside, nested).
struct RingIssue {
    Offset polygon = 0;
    RingFault fault = RingFault::crossing;
    Index ring = 0, other = -1;
    Vec from{0, 0}, to{0, 0};
};

// Checks the rings of every polygon, exactly. Ring r is points r_0 .. r_1 - 1 of the (x, y)
// interleaved `xy`, with r_0, r_1 = ring_offsets[r], ring_offsets[r + 1] (no point equal to its
// predecessor, the last not repeating the first); polygon k has the rings polygon_offsets[k] ..
// polygon_offsets[k + 1] - 1; shell[r] is the polygon-local index of ring r's exterior: r's own
// for an exterior, -1 for a hole of whichever exterior holds it. Rings may touch at points where
// they do not cross. A ring that crosses itself is not looked at (the triangulation's own
// business); a polygon with a ring of fewer than 3 points is skipped. Returns one issue per bad
// polygon, by ascending polygon.
std::vector<RingIssue> check_rings(const double* xy, const Offset* ring_offsets,
                                   const Offset* polygon_offsets, std::size_t polygons, const Index* shell);

}  // namespace pydelaunay
