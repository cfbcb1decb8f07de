#include "pydelaunay/voronoi.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "pydelaunay/parallel.hpp"
#include "pydelaunay/predicates.hpp"
#include "pydelaunay/rings.hpp"

namespace pydelaunay {
namespace {

std::size_t max_threads() { return worker_count(0); }

// On every core, in slices of at least 100,000 items.
template <class Work>
void parallel_for(std::size_t n, Work work) {
    pydelaunay::parallel_for(n, 100000, worker_count(0), work);
}

Vec at(const double* xy, std::size_t i) { return {xy[2 * i], xy[2 * i + 1]}; }

// -- topology --------------------------------------------------------------------------------

Index find_root(std::vector<Index>& parent, Index x) {
    while (parent[x] != x) {
        parent[x] = parent[parent[x]];  // path halving keeps the trees flat
        x = parent[x];
    }
    return x;
}

Index corner_of(const Index* simplices, Index j, Index v) {
    const Index* t = simplices + 3 * j;
    return t[0] == v ? 0 : t[1] == v ? 1 : 2;
}

// Whether d lies exactly on the circle through a, b, c. Shewchuk's static error bound settles
// almost every case in floating point; the rest (and anything near underflow or overflow, where
// the bound does not hold) goes to the exact predicate.
bool cocircular(const double* a, const double* b, const double* c, const double* d) {
    const double adx = a[0] - d[0], ady = a[1] - d[1], bdx = b[0] - d[0], bdy = b[1] - d[1];
    const double cdx = c[0] - d[0], cdy = c[1] - d[1];
    const double alift = adx * adx + ady * ady, blift = bdx * bdx + bdy * bdy;
    const double clift = cdx * cdx + cdy * cdy;
    const double det =
        alift * (bdx * cdy - cdx * bdy) + blift * (cdx * ady - adx * cdy) + clift * (adx * bdy - bdx * ady);
    const double permanent = (std::abs(bdx * cdy) + std::abs(cdx * bdy)) * alift +
                             (std::abs(cdx * ady) + std::abs(adx * cdy)) * blift +
                             (std::abs(adx * bdy) + std::abs(bdx * ady)) * clift;
    constexpr double kEpsilon = 0x1p-53;
    constexpr double kBound = (10.0 + 96.0 * kEpsilon) * kEpsilon;
    constexpr double kSafeMin = 1e-250, kSafeMax = 1e250;
    if (permanent > kSafeMin && permanent < kSafeMax && std::abs(det) > kBound * permanent) return false;
    std::int8_t side;
    incircle(a, b, c, d, 1, &side);
    return side == 0;
}

// Exactly cocircular neighbours share a circumcentre, so they are one Voronoi vertex.
void merge_cocircular(const TriangulationView& tri, VoronoiTopology& out) {
    const auto m = static_cast<Index>(tri.m);
    const double* p = tri.xy;
    // Cocircular pairs are rare (but for grids): found in parallel, merged afterwards.
    std::vector<std::vector<std::pair<Index, Index>>> pairs(max_threads());
    parallel_for(tri.m, [&](std::size_t t, std::size_t begin, std::size_t end) {
        auto& found = pairs[t];
        for (auto j = static_cast<Index>(begin); j < static_cast<Index>(end); ++j) {
            const Index* t = tri.simplices + 3 * j;
            for (int i = 0; i < 3; ++i) {
                const Index k = tri.neighbors[3 * j + i];
                if (k <= j) continue;  // each interior edge once; hull edges never
                const Index* u = tri.simplices + 3 * k;
                const Index a = t[(i + 1) % 3], b = t[(i + 2) % 3];
                const Index opposite = u[0] != a && u[0] != b ? u[0] : u[1] != a && u[1] != b ? u[1] : u[2];
                if (cocircular(p + 2 * t[0], p + 2 * t[1], p + 2 * t[2], p + 2 * opposite))
                    found.emplace_back(j, k);
            }
        }
    });
    std::vector<Index> parent(tri.m);
    for (Index j = 0; j < m; ++j) parent[j] = j;
    for (const auto& found : pairs)
        for (const auto& [j, k] : found) parent[find_root(parent, j)] = find_root(parent, k);
    out.triangle_vertex.assign(tri.m, -1);
    std::vector<Index> vertex_of_root(tri.m, -1);
    for (Index j = 0; j < m; ++j) {
        Index& v = vertex_of_root[find_root(parent, j)];
        if (v < 0) {
            v = static_cast<Index>(out.vertex_triangle.size());
            out.vertex_triangle.push_back(j);
        }
        out.triangle_vertex[j] = v;
    }
}

// As Delaunay.circumcenters computes them: in half coordinates no difference overflows, and in
// units of the triangle's size squares neither underflow nor overflow.
Vec circumcenter(const TriangulationView& tri, Index j) {
    const Index* t = tri.simplices + 3 * j;
    const double ax = 0.5 * tri.xy[2 * t[0]], ay = 0.5 * tri.xy[2 * t[0] + 1];
    double d1x = 0.5 * tri.xy[2 * t[1]] - ax, d1y = 0.5 * tri.xy[2 * t[1] + 1] - ay;
    double d2x = 0.5 * tri.xy[2 * t[2]] - ax, d2y = 0.5 * tri.xy[2 * t[2] + 1] - ay;
    const double scale = std::max({std::abs(d1x), std::abs(d1y), std::abs(d2x), std::abs(d2y)});
    d1x /= scale, d1y /= scale, d2x /= scale, d2y /= scale;
    const double det = 2.0 * (d1x * d2y - d1y * d2x);
    const double n1 = d1x * d1x + d1y * d1y, n2 = d2x * d2x + d2y * d2y;
    return {2.0 * (ax + scale * ((d2y * n1 - d1y * n2) / det)),
            2.0 * (ay + scale * ((d1x * n2 - d2x * n1) / det))};
}

void circumcenters(const TriangulationView& tri, VoronoiTopology& out) {
    out.vertices.resize(2 * out.vertex_triangle.size());
    parallel_for(out.vertex_triangle.size(), [&](std::size_t, std::size_t begin, std::size_t end) {
        for (std::size_t v = begin; v < end; ++v) {
            const Vec c = circumcenter(tri, out.vertex_triangle[v]);
            out.vertices[2 * v] = c.x;
            out.vertices[2 * v + 1] = c.y;
        }
    });
}

void collect_ridges(const TriangulationView& tri, VoronoiTopology& out) {
    const auto m = static_cast<Index>(tri.m);
    out.ridge_points.reserve(3 * tri.m + 3);
    out.ridge_vertices.reserve(3 * tri.m + 3);
    const auto& vertex = out.triangle_vertex;
    for (Index j = 0; j < m; ++j) {
        for (int i = 0; i < 3; ++i) {
            const Index k = tri.neighbors[3 * j + i];
            if (k > j || (k >= 0 && vertex[k] == vertex[j])) continue;  // seen, or zero length
            out.ridge_points.push_back(tri.simplices[3 * j + (i + 1) % 3]);
            out.ridge_points.push_back(tri.simplices[3 * j + (i + 2) % 3]);
            out.ridge_vertices.push_back(k < 0 ? -1 : vertex[k]);
            out.ridge_vertices.push_back(vertex[j]);
        }
    }
}

// Rows sized from counts: offsets[v + 1] - offsets[v] = count[v].
std::vector<Index> prefix_sum(const std::vector<Index>& count) {
    std::vector<Index> offsets(count.size() + 1, 0);
    for (std::size_t v = 0; v < count.size(); ++v) offsets[v + 1] = offsets[v] + count[v];
    return offsets;
}

// start[v] = 3j + i for a corner of v; for a hull point, the corner whose clockwise
// neighbour is outside, so that a walk from it covers the point's fan in one sweep. `degree`
// (if given) receives each point's number of neighbours.
std::vector<Index> fan_starts(const TriangulationView& tri, std::vector<Index>* degree) {
    std::vector<Index> start(tri.n, -1);
    if (degree) degree->assign(tri.n, 0);
    for (std::size_t c = 0; c < 3 * tri.m; ++c) {
        const Index v = tri.simplices[c];
        const bool hull = tri.neighbors[c - c % 3 + (c % 3 + 2) % 3] < 0;
        if (start[v] < 0 || hull) start[v] = static_cast<Index>(c);
        if (degree) (*degree)[v] += hull ? 2 : 1;  // a hull fan has one more neighbour
    }
    return start;
}

// Walks the fan of the point at corner c counter-clockwise from there: on_triangle(j) for each
// triangle, on_neighbour(u) for each neighbouring point. Returns whether the fan is open (a
// hull point: its region is unbounded).
template <class OnTriangle, class OnNeighbour>
bool walk_fan(const TriangulationView& tri, std::size_t c, OnTriangle on_triangle, OnNeighbour on_neighbour) {
    const Index v = tri.simplices[c];
    const auto first = static_cast<Index>(c / 3);
    Index j = first, i = static_cast<Index>(c % 3);
    while (true) {
        on_triangle(j);
        on_neighbour(tri.simplices[3 * j + (i + 1) % 3]);
        const Index k = tri.neighbors[3 * j + (i + 1) % 3];
        if (k < 0) {
            on_neighbour(tri.simplices[3 * j + (i + 2) % 3]);
            return true;
        }
        if (k == first) return false;
        j = k;
        i = corner_of(tri.simplices, k, v);
    }
}

// Runs visit(t, c) for the corner c that starts each point's fan, on all threads, in triangle
// order: neighbouring triangles are near each other in memory, points in input order are not,
// and cache misses would dominate.
template <class Visit>
void for_each_fan(const TriangulationView& tri, const std::vector<Index>& start, Visit visit) {
    // Marked by corner first: reading start[] by vertex for every corner missed the cache.
    std::vector<std::uint8_t> starts_fan(3 * tri.m, 0);
    for (const Index c : start)
        if (c >= 0) starts_fan[c] = 1;
    parallel_for(3 * tri.m, [&](std::size_t t, std::size_t begin, std::size_t end) {
        for (std::size_t c = begin; c < end; ++c)
            if (starts_fan[c]) visit(t, c);
    });
}

void walk_regions(const TriangulationView& tri, VoronoiTopology& out) {
    std::vector<Index> degree;
    const std::vector<Index> start = fan_starts(tri, &degree);
    // A region has at most as many vertices as its point has neighbours (fewer once cocircular
    // triangles merge): regions are written into slots of that size first, then moved down.
    const std::vector<Index> slots = prefix_sum(degree);
    out.regions.values.resize(slots.back());
    std::vector<Index> length(tri.n, 0);
    const auto& vertex = out.triangle_vertex;
    for_each_fan(tri, start, [&](std::size_t, std::size_t c) {
        const Index v = tri.simplices[c];
        Index* region = out.regions.values.data() + slots[v];
        const bool unbounded = tri.neighbors[c - c % 3 + (c % 3 + 2) % 3] < 0;
        Index r = unbounded ? 1 : 0;
        const Index region_start = r;
        if (unbounded) region[0] = -1;
        walk_fan(
            tri, c,
            [&](Index j) {
                if (r == region_start || region[r - 1] != vertex[j]) region[r++] = vertex[j];
            },
            [](Index) {});
        if (!unbounded && r - region_start > 1 && region[r - 1] == region[region_start]) --r;
        length[v] = r;
    });
    out.regions.offsets = prefix_sum(length);
    Index* values = out.regions.values.data();
    for (std::size_t v = 0; v < tri.n; ++v)  // rows only move down: in place is safe
        std::copy(values + slots[v], values + slots[v] + length[v], values + out.regions.offsets[v]);
    out.regions.values.resize(out.regions.offsets.back());
}

// -- convex cells ----------------------------------------------------------------------------

// Keeps the part of `ring` on p's side of the bisector of p and q (Sutherland-Hodgman step).
void clip_by_bisector(const Ring& ring, Vec p, Vec q, Ring& out) {
    out.clear();
    const Vec d = q - p;
    // Only the direction matters: scaled to at most 1, coordinates near 1e300 do not overflow.
    const double scale = std::max(std::abs(d.x), std::abs(d.y));
    const Vec u = (1.0 / scale) * d;
    const Vec mid = 0.5 * p + 0.5 * q;
    const std::size_t k = ring.size();
    for (std::size_t i = 0; i < k; ++i) {
        const Vec a = ring[i], b = ring[i + 1 < k ? i + 1 : 0];  // no division in this hot loop
        const double fa = dot(a - mid, u), fb = dot(b - mid, u);
        if (fa <= 0) out.push_back(a);
        if ((fa < 0 && fb > 0) || (fa > 0 && fb < 0)) out.push_back(a + (fa / (fa - fb)) * (b - a));
    }
}

bool strictly_inside(const Ring& convex, Vec x) {
    for (std::size_t i = 0, k = convex.size(); i < k; ++i)
        if (cross(convex[i + 1 < k ? i + 1 : 0] - convex[i], x - convex[i]) <= 0) return false;
    return true;
}

// Whether a site's region is bounded and inside the convex clip polygon: then it is its cell.
bool region_inside(const Ring& corners, bool bounded, const Ring& clip) {
    bool inside = bounded;
    for (std::size_t r = 0; inside && r < corners.size(); ++r) inside = strictly_inside(clip, corners[r]);
    return inside;
}

// The cell of site p: the corners of its Voronoi region when the region is bounded and they
// all lie inside the clip polygon (then so does the cell), else the clip polygon cut by the
// bisectors with each of its `count` neighbours, neighbour(t).
// The site comes from site(), only when it is needed (its coordinates are a cache miss).
template <class Site, class Neighbour>
void clip_cell(Site site, const Ring& corners, bool bounded, std::size_t count, Neighbour neighbour,
               const Ring& clip, Ring& cell, Ring& scratch) {
    if (region_inside(corners, bounded, clip)) {
        cell = corners;
        return;
    }
    cell = clip;
    const Vec p = site();
    for (std::size_t t = 0; t < count && !cell.empty(); ++t) {
        clip_by_bisector(cell, p, neighbour(t), scratch);
        cell.swap(scratch);
    }
    tidy_convex(cell);
}

// The cell of site s from its rows in `in`; `corners` is scratch space.
void convex_cell(const CellInput& in, const Ring& clip, std::size_t s, Ring& cell, Ring& scratch,
                 Ring& corners) {
    cell.clear();
    const Index r0 = in.regions.offsets[s], r1 = in.regions.offsets[s + 1];
    if (r0 == r1) return;  // a duplicate: its point's cell is elsewhere
    const Index* region = in.regions.values;
    corners.clear();
    for (Index r = r0; r < r1; ++r)
        if (region[r] >= 0) corners.push_back(at(in.vertices, region[r]));
    const Index* around = in.neighbors.values + in.neighbors.offsets[s];
    clip_cell([&] { return at(in.xy, s); }, corners, region[r0] >= 0,
              in.neighbors.offsets[s + 1] - in.neighbors.offsets[s],
              [&](std::size_t t) { return at(in.xy, around[t]); }, clip, cell, scratch);
}

template <class Coords>
void append_ring(const Ring& ring, Coords& coords) {
    for (const Vec& v : ring) {
        coords.push_back(v.x);
        coords.push_back(v.y);
    }
}

// -- clipping to a domain --------------------------------------------------------------------

// Boundary edges bucketed on a uniform grid over their bounding box.
class EdgeGrid {
  public:
    explicit EdgeGrid(const Domain& d) : d_(d) {
        lo_ = {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
        Vec hi = {-lo_.x, -lo_.y};
        for (std::size_t k = 0; k < 2 * d.e; ++k) {
            const Vec v = at(d.xy, d.edges[k]);
            lo_ = {std::min(lo_.x, v.x), std::min(lo_.y, v.y)};
            hi = {std::max(hi.x, v.x), std::max(hi.y, v.y)};
        }
        side_ = std::clamp<Index>(static_cast<Index>(std::sqrt(static_cast<double>(d.e))), 1, 1024);
        cell_ = {(hi.x - lo_.x) / side_, (hi.y - lo_.y) / side_};
        std::vector<Index> count(static_cast<std::size_t>(side_) * side_ + 1, 0);
        for_each_edge_bucket([&](Index b, Index) { ++count[b + 1]; });
        for (std::size_t b = 1; b < count.size(); ++b) count[b] += count[b - 1];
        offsets_ = count;
        edges_.resize(count.back());
        for_each_edge_bucket([&](Index b, Index edge) { edges_[count[b]++] = edge; });
    }

    // Calls visit(edge) for every edge in a bucket that the box [lo, hi] overlaps (repeats
    // possible).
    template <class Visit>
    void query(Vec lo, Vec hi, Visit visit) const {
        const auto [x0, y0] = bucket(lo);
        const auto [x1, y1] = bucket(hi);
        for (Index y = y0; y <= y1; ++y)
            for (Index x = x0; x <= x1; ++x)
                for (Index t = offsets_[y * side_ + x]; t < offsets_[y * side_ + x + 1]; ++t)
                    visit(edges_[t]);
    }

  private:
    std::pair<Index, Index> bucket(Vec v) const {
        auto clamp = [this](double t) {
            return std::isfinite(t) ? static_cast<Index>(std::clamp(t, 0.0, side_ - 1.0)) : 0;
        };
        return {clamp((v.x - lo_.x) / cell_.x), clamp((v.y - lo_.y) / cell_.y)};
    }

    template <class Visit>
    void for_each_edge_bucket(Visit visit) const {
        for (std::size_t k = 0; k < d_.e; ++k) {
            const Vec a = at(d_.xy, d_.edges[2 * k]), b = at(d_.xy, d_.edges[2 * k + 1]);
            const auto [x0, y0] = bucket({std::min(a.x, b.x), std::min(a.y, b.y)});
            const auto [x1, y1] = bucket({std::max(a.x, b.x), std::max(a.y, b.y)});
            for (Index y = y0; y <= y1; ++y)
                for (Index x = x0; x <= x1; ++x) visit(y * side_ + x, static_cast<Index>(k));
        }
    }

    const Domain& d_;
    Vec lo_{}, cell_{};
    Index side_ = 1;
    std::vector<Index> offsets_, edges_;
};

// A domain edge's piece inside a convex cell. `enter` / `leave` are the cell sides it crosses,
// -1 where the piece starts or ends at the edge's own endpoint.
struct Piece {
    Index from, to;  // the edge's endpoints (domain vertex indices)
    Vec a, b;
    Index enter, leave;
    bool ends_on_boundary;  // b is the edge's endpoint and lies on the cell's boundary
    double scale;           // the largest coordinate of the cell and the edge: a and b round to it
};

// The piece of edge a -> b inside the convex counter-clockwise `cell` (Cyrus-Beck), if any.
bool clip_segment(const Ring& cell, Vec a, Vec b, Piece& piece) {
    double t0 = 0, t1 = 1;
    piece.enter = piece.leave = -1;
    const std::size_t k = cell.size();
    double scale = 0;  // of the cell: near the origin, the piece's own coordinates say nothing
    for (const Vec& v : cell) scale = std::max({scale, std::abs(v.x), std::abs(v.y)});
    for (std::size_t q = 0; q < k; ++q) {
        const Vec side = cell[(q + 1) % k] - cell[q];
        const double g0 = cross(side, a - cell[q]), gd = cross(side, b - a);
        if (gd == 0) {
            // Outside, or along the cell's side against its direction: the domain lies outside
            // the cell there, and the piece would bound nothing.
            if (g0 < 0 || (g0 == 0 && dot(side, b - a) < 0)) return false;
        } else if (gd > 0) {
            if (-g0 / gd > t0) t0 = -g0 / gd, piece.enter = static_cast<Index>(q);
        } else if (-g0 / gd < t1) {
            t1 = -g0 / gd, piece.leave = static_cast<Index>(q);
        }
        if (t0 >= t1) return false;
    }
    piece.a = piece.enter < 0 ? a : a + t0 * (b - a);
    piece.b = piece.leave < 0 ? b : a + t1 * (b - a);
    // A piece as long as rounding is an edge that only touches the cell (at a corner, or at a
    // domain vertex on a side): kept, its two ends could come out in either order along the
    // boundary. They round to ulps of the cell's coordinates and of the edge's (a + t (b - a)).
    scale = std::max({scale, std::abs(a.x), std::abs(a.y), std::abs(b.x), std::abs(b.y)});
    piece.scale = scale;
    const double ulps = 4 * std::numeric_limits<double>::epsilon() * scale;
    if (std::abs(piece.a.x - piece.b.x) <= ulps && std::abs(piece.a.y - piece.b.y) <= ulps) return false;
    piece.ends_on_boundary = false;
    for (std::size_t q = 0; q < k && piece.leave < 0; ++q)
        piece.ends_on_boundary |= cross(cell[(q + 1) % k] - cell[q], b - cell[q]) == 0;
    return true;
}

// Position of x along the boundary of `cell`: side q plus the fraction along it. For points
// found off the boundary by rounding, the nearest side.
double boundary_position(const Ring& cell, Vec x, Index side) {
    const std::size_t k = cell.size();
    double best = std::numeric_limits<double>::infinity(), pos = 0;
    for (std::size_t q = 0; q < k; ++q) {
        if (side >= 0 && static_cast<Index>(q) != side) continue;
        const Vec e = cell[(q + 1) % k] - cell[q];
        const double len2 = dot(e, e);
        const double t = len2 > 0 ? std::clamp(dot(x - cell[q], e) / len2, 0.0, 1.0) : 0.0;
        const Vec off = x - (cell[q] + t * e);
        if (dot(off, off) < best) best = dot(off, off), pos = static_cast<double>(q) + t;
    }
    // The end of the last side is the start of the first: one number for one place, so that
    // the stitching compares them alike.
    return pos < static_cast<double>(k) ? pos : 0.0;
}

bool contains(const Ring& ring, Vec x) {  // even-odd rule
    bool in = false;
    for (std::size_t i = 0, j = ring.size() - 1; i < ring.size(); j = i++) {
        const Vec a = ring[i], b = ring[j];
        if ((a.y > x.y) != (b.y > x.y) && x.x < a.x + (x.y - a.y) / (b.y - a.y) * (b.x - a.x)) in = !in;
    }
    return in;
}

struct Chain {
    Ring points;
    double enter = 0, leave = 0;  // boundary positions (open chains)
};

// Links pieces that meet at a domain vertex into chains; closed loops go to `loops`.
void link_pieces(const Ring& cell, const std::vector<Piece>& pieces, std::vector<Chain>& open,
                 std::vector<Ring>& loops) {
    const std::size_t n = pieces.size();
    std::vector<Index> next(n, -1);
    std::vector<bool> has_prev(n, false), used(n, false);
    for (std::size_t i = 0; i < n; ++i) {
        // A domain vertex on the cell's boundary ends one chain and starts the next: the
        // stitching decides there whether the region's boundary follows the domain or the cell.
        if (pieces[i].leave >= 0 || pieces[i].ends_on_boundary) continue;
        for (std::size_t j = 0; j < n; ++j)
            if (!has_prev[j] && pieces[j].enter < 0 && pieces[j].from == pieces[i].to) {
                next[i] = static_cast<Index>(j);
                has_prev[j] = true;
                break;
            }
    }
    auto follow = [&](std::size_t first, Ring& points) {
        points.push_back(pieces[first].a);
        std::size_t last = first;
        for (Index i = static_cast<Index>(first); i >= 0 && !used[i]; i = next[i]) {
            used[i] = true;
            points.push_back(pieces[i].b);
            last = static_cast<std::size_t>(i);
        }
        return last;
    };
    for (std::size_t i = 0; i < n; ++i) {
        if (has_prev[i]) continue;
        Chain chain;
        const std::size_t last = follow(i, chain.points);
        chain.enter = boundary_position(cell, chain.points.front(), pieces[i].enter);
        chain.leave = boundary_position(cell, chain.points.back(), pieces[last].leave);
        open.push_back(std::move(chain));
    }
    for (std::size_t i = 0; i < n; ++i) {
        if (used[i]) continue;
        Ring loop;
        follow(i, loop);
        loop.pop_back();  // the loop's first point again
        if (tidy(loop)) loops.push_back(std::move(loop));
    }
}

// Clockwise angle from direction u to direction v, in (0, 2 pi]: turning back comes last.
double clockwise_angle(Vec u, Vec v) {
    const double turn = -std::atan2(cross(u, v), dot(u, v));
    constexpr double kTwoPi = 6.283185307179586;
    return turn > 0 ? turn : turn + kTwoPi;
}

// Index of the chain to continue with after chain c leaves the cell at `leave`, and the gap to
// it along the boundary. Where chains start at that very point, the region's boundary turns to
// whichever of them or the cell's boundary comes first clockwise from where it came (the
// region stays on the left): else a region pinched at a domain vertex would trace itself twice.
std::pair<std::size_t, double> next_chain(const Ring& cell, const std::vector<Chain>& open,
                                          const std::vector<bool>& done, std::size_t c0, std::size_t c,
                                          double tol) {
    const double k = static_cast<double>(cell.size());
    auto ahead = [k](double from, double to) { return std::fmod(to - from + k, k); };
    const Chain& from = open[c];
    const Vec back = from.points[from.points.size() - 2] - from.points.back();
    const auto side = static_cast<std::size_t>(from.leave);
    const Vec cell_side = cell[(side + 1) % cell.size()] - cell[side];
    const double along_cell = clockwise_angle(back, cell_side);
    std::size_t best = c0, touching = open.size();
    double gap = std::numeric_limits<double>::infinity(), turn = along_cell;
    for (std::size_t d = 0; d < open.size(); ++d) {
        if (done[d] && d != c0) continue;
        const double g = ahead(from.leave, open[d].enter);
        // At a domain vertex on the cell's boundary one chain leaves and the next enters, their
        // ends computed from either edge: a few ulps apart, their positions either way round.
        if ((g == 0 || near(open[d].points.front(), from.points.back(), tol)) && open[d].points.size() > 1) {
            // A chain runs into the cell or along its side: one that seems to run out of it
            // runs along it, off by rounding, and comes before the side.
            const Vec out = open[d].points[1] - open[d].points[0];
            const bool along = cross(cell_side, out) <= 0 && dot(cell_side, out) > 0;
            const double t = along ? along_cell : clockwise_angle(back, out);
            if (t <= turn) turn = t, touching = d;
        } else if (g > 0 && g < gap) {
            gap = g, best = d;
        }
    }
    if (touching < open.size()) return {touching, 0.0};
    if (gap == std::numeric_limits<double>::infinity()) return {c0, k};  // all the way round
    return {best, gap};
}

// Joins open chains by the cell boundary between one's exit and the next entry (CCW).
// Points within `tol` count as one.
std::vector<Ring> stitch(const Ring& cell, const std::vector<Chain>& open, double tol) {
    const double k = static_cast<double>(cell.size());
    auto ahead = [k](double from, double to) { return std::fmod(to - from + k, k); };
    std::vector<bool> done(open.size(), false);
    std::vector<Ring> rings;
    for (std::size_t c0 = 0; c0 < open.size(); ++c0) {
        if (done[c0]) continue;
        Ring ring;
        for (std::size_t c = c0;;) {
            done[c] = true;
            ring.insert(ring.end(), open[c].points.begin(), open[c].points.end());
            const auto [next, gap] = next_chain(cell, open, done, c0, c, tol);
            const auto from = static_cast<std::size_t>(std::floor(open[c].leave));
            for (std::size_t step = 1; step <= cell.size(); ++step) {
                const std::size_t j = (from + step) % cell.size();
                // A chain that leaves at a corner comes back to that corner last, all the way
                // round: it is the chain's end already.
                if (step == cell.size() && open[c].leave == static_cast<double>(from)) break;
                if (ahead(open[c].leave, static_cast<double>(j)) >= gap) break;
                ring.push_back(cell[j]);
            }
            if (next == c0) break;
            c = next;
        }
        if (tidy(ring)) rings.push_back(std::move(ring));
    }
    return rings;
}

// The exterior a hole lies in: the one holding most of its vertices (a vertex may touch an
// exterior's boundary and test either way), the smaller on ties; -1 if none holds any.
Index exterior_of(const std::vector<Ring>& exteriors, const Ring& hole) {
    if (exteriors.size() == 1) return 0;
    Index best = -1;
    std::size_t most = 0;
    for (std::size_t o = 0; o < exteriors.size(); ++o) {
        std::size_t inside = 0;
        for (const Vec& v : hole) inside += contains(exteriors[o], v);
        if (inside > most || (inside == most && inside > 0 &&
                              std::abs(signed_area(exteriors[o])) < std::abs(signed_area(exteriors[best]))))
            most = inside, best = static_cast<Index>(o);
    }
    return best;
}

// Appends one ring to the cell's rings; returns its signed area.
double emit_ring(const Ring& ring, MultiPolygons& out) {
    append_ring(ring, out.coords);
    out.ring_coords.push_back(static_cast<Index>(out.coords.size() / 2));
    return signed_area(ring);
}

// Exterior rings with their holes.
void emit_parts(std::vector<Ring>& exteriors, const std::vector<Ring>& holes, MultiPolygons& out) {
    std::vector<std::vector<const Ring*>> holes_of(exteriors.size());
    for (const Ring& hole : holes) {
        const Index o = exterior_of(exteriors, hole);
        if (o >= 0) holes_of[o].push_back(&hole);
    }
    for (std::size_t o = 0; o < exteriors.size(); ++o) {
        out.areas.back() += emit_ring(exteriors[o], out);
        for (const Ring* hole : holes_of[o]) out.areas.back() += emit_ring(*hole, out);
        out.part_rings.push_back(static_cast<Index>(out.ring_coords.size() - 1));
    }
}

void clip_cell_to_domain(const Ring& cell, const std::vector<Piece>& pieces, bool probe_inside,
                         MultiPolygons& out) {
    if (pieces.empty()) {  // most cells: no domain edge comes in, the cell is all in or all out
        if (probe_inside) {
            out.areas.back() += emit_ring(cell, out);
            out.part_rings.push_back(static_cast<Index>(out.ring_coords.size() - 1));
        }
        return;
    }
    std::vector<Chain> open;
    std::vector<Ring> loops, exteriors, holes;
    link_pieces(cell, pieces, open, loops);
    double scale = 0;
    for (const Piece& piece : pieces) scale = std::max(scale, piece.scale);
    const double tol = tidy_tolerance(scale);
    std::vector<Ring> rings = stitch(cell, open, tol);
    if (open.empty()) {
        // No domain edge crosses the cell's boundary: all of it is in the domain or none is. The
        // outermost domain ring inside the cell (the largest) says which: the domain lies on its
        // left, so around it when it is a hole (clockwise). With none, the probe says: the
        // centroid of the corners, strictly inside the cell, so on no domain edge. (A centroid
        // that a loop runs through would be on the domain's boundary: in or out is a toss-up.)
        bool boundary_inside = probe_inside;
        double largest = 0;
        for (const Ring& loop : loops) {
            const double area = signed_area(loop);
            if (std::abs(area) > largest) largest = std::abs(area), boundary_inside = area < 0;
        }
        if (boundary_inside) rings.push_back(cell);
    }
    rings.insert(rings.end(), std::make_move_iterator(loops.begin()), std::make_move_iterator(loops.end()));
    regularize(rings, tol, exteriors, holes);
    emit_parts(exteriors, holes, out);
}

}  // namespace

VoronoiTopology voronoi_topology(const TriangulationView& tri) {
    VoronoiTopology out;
    merge_cocircular(tri, out);
    circumcenters(tri, out);
    collect_ridges(tri, out);
    walk_regions(tri, out);
    return out;
}

Ragged<double> convex_cells(const CellInput& in, const double* clip, std::size_t k,
                            std::vector<double>& areas) {
    Ring clip_ring(k);
    for (std::size_t i = 0; i < k; ++i) clip_ring[i] = at(clip, i);
    areas.resize(in.n);
    // Each thread clips a slice of the sites into rows of its own; the slices are joined after.
    std::vector<Ragged<double>> slices(max_threads());
    parallel_for(in.n, [&](std::size_t t, std::size_t begin, std::size_t end) {
        Ragged<double>& out = slices[t];
        Ring cell, scratch, corners;
        for (std::size_t s = begin; s < end; ++s) {
            convex_cell(in, clip_ring, s, cell, scratch, corners);
            areas[s] = cell.empty() ? 0.0 : signed_area(cell);
            append_ring(cell, out.values);
            out.offsets.push_back(static_cast<Index>(out.values.size() / 2));
        }
    });
    if (slices[0].offsets.size() == in.n + 1) return std::move(slices[0]);
    Ragged<double> out;
    out.offsets.reserve(in.n + 1);
    for (const Ragged<double>& slice : slices) {
        const Index base = out.offsets.back();
        for (std::size_t r = 1; r < slice.offsets.size(); ++r) out.offsets.push_back(base + slice.offsets[r]);
        out.values.insert(out.values.end(), slice.values.begin(), slice.values.end());
    }
    return out;
}

namespace {

// The corners lo and hi of the smallest axis-aligned box around a ring with points.
void bounding_box(const Ring& ring, Vec& lo, Vec& hi) {
    lo = hi = ring[0];
    for (const Vec& v : ring) {
        lo = {std::min(lo.x, v.x), std::min(lo.y, v.y)};
        hi = {std::max(hi.x, v.x), std::max(hi.y, v.y)};
    }
}

// Whether the convex counter-clockwise ring is an axis-aligned rectangle, lo to hi.
bool is_box(const Ring& ring, Vec& lo, Vec& hi) {
    if (ring.size() != 4) return false;
    bounding_box(ring, lo, hi);
    for (const Vec& v : ring)
        if ((v.x != lo.x && v.x != hi.x) || (v.y != lo.y && v.y != hi.y)) return false;
    return lo.x < hi.x && lo.y < hi.y;
}

}  // namespace

Ragged<double> triangulation_cells(const TriangulationView& tri, const double* clip, std::size_t k,
                                   std::vector<double>& areas) {
    Ring clip_ring(k);
    for (std::size_t i = 0; i < k; ++i) clip_ring[i] = at(clip, i);
    // For a box, a region is inside when its corners' bounding box is (strictly): the same
    // verdict as region_inside, for four comparisons instead of four cross products a corner.
    Vec box_lo{}, box_hi{};
    const bool box = is_box(clip_ring, box_lo, box_hi);
    // With each corner the next one counter-clockwise around its point (-1 across the hull), a
    // fan walk is one dependent load a step instead of two; these loads are independent.
    Buffer<Vec> centers(tri.m);
    Buffer<Index> next(3 * tri.m);
    parallel_for(tri.m, [&](std::size_t, std::size_t begin, std::size_t end) {
        for (std::size_t j = begin; j < end; ++j) {
            centers[j] = circumcenter(tri, static_cast<Index>(j));
            for (std::size_t i = 0; i < 3; ++i) {
                const Index k = tri.neighbors[3 * j + (i + 1) % 3];
                next[3 * j + i] = k < 0 ? -1 : 3 * k + corner_of(tri.simplices, k, tri.simplices[3 * j + i]);
            }
        }
    });
    const std::vector<Index> start = fan_starts(tri, nullptr);
    // Fans are visited in triangle order: each thread writes its cells to its own buffer, and
    // they are put in point order after. (One cache line or more per thread's scratch, so that
    // the threads do not share lines they write.)
    struct alignas(64) Scratch {
        Ring corners, cell, spare;
        std::vector<Index> around;
        Buffer<Vec> buffer;
    };
    std::vector<Scratch> scratch(max_threads());
    // About six corners a cell: reserved (not touched) up front, so the buffers rarely move.
    for (Scratch& my : scratch) my.buffer.reserve(8 * (tri.n / scratch.size() + 1));
    // Where each point's ring went: one record, so one cache line written per point.
    struct Row {
        Index thread, start, length;
    };
    Buffer<Row> rows(tri.n);
    for (std::size_t v = 0; v < tri.n; ++v)
        if (start[v] < 0) rows[v] = {0, 0, 0};  // a duplicate: an empty cell (the fans write the rest)
    areas.assign(tri.n, 0.0);
    for_each_fan(tri, start, [&](std::size_t t, std::size_t c) {
        Scratch& my = scratch[t];
        const Index v = tri.simplices[c];
        my.corners.clear();
        bool unbounded = false;
        Vec lo{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
        Vec hi{-lo.x, -lo.y};
        for (auto corner = static_cast<Index>(c);;) {
            const Vec x = centers[corner / 3];
            my.corners.push_back(x);
            lo = {std::min(lo.x, x.x), std::min(lo.y, x.y)};
            hi = {std::max(hi.x, x.x), std::max(hi.y, x.y)};
            corner = next[corner];
            if (corner < 0) unbounded = true;
            if (corner < 0 || corner == static_cast<Index>(c)) break;
        }
        // Cocircular triangles give one corner twice (to rounding, a few ulps apart, which can
        // make the ring turn back there): tidy_convex drops the repeat.
        const bool bounded = !unbounded && tidy_convex(my.corners);
        const bool inside =
            box ? bounded && box_lo.x < lo.x && hi.x < box_hi.x && box_lo.y < lo.y && hi.y < box_hi.y
                : region_inside(my.corners, bounded, clip_ring);
        const Ring* cell = &my.corners;
        if (!inside) {  // the neighbours only for cells that are cut
            my.around.clear();
            walk_fan(
                tri, c, [](Index) {}, [&](Index u) { my.around.push_back(u); });
            clip_cell([&] { return at(tri.xy, v); }, my.corners, bounded, my.around.size(),
                      [&](std::size_t u) { return at(tri.xy, my.around[u]); }, clip_ring, my.cell, my.spare);
            cell = &my.cell;
        }
        areas[v] = cell->empty() ? 0.0 : signed_area(*cell);
        rows[v] = {static_cast<Index>(t), static_cast<Index>(my.buffer.size()),
                   static_cast<Index>(cell->size())};
        my.buffer.insert(my.buffer.end(), cell->begin(), cell->end());
    });
    Ragged<double> out;
    out.offsets.assign(tri.n + 1, 0);
    for (std::size_t v = 0; v < tri.n; ++v) out.offsets[v + 1] = out.offsets[v] + rows[v].length;
    out.values.resize(2 * static_cast<std::size_t>(out.offsets.back()));
    // Gathering the rows in point order reads the buffers at random: on all cores too.
    parallel_for(tri.n, [&](std::size_t, std::size_t begin, std::size_t end) {
        for (std::size_t v = begin; v < end; ++v) {
            const Row& row = rows[v];
            std::memcpy(out.values.data() + 2 * static_cast<std::size_t>(out.offsets[v]),
                        scratch[row.thread].buffer.data() + row.start, sizeof(Vec) * row.length);
        }
    });
    return out;
}

MultiPolygons clip_cells_to_domain(RaggedView<double> cells, std::size_t n, const Domain& domain,
                                   const std::uint8_t* probe_inside) {
    const EdgeGrid grid(domain);
    MultiPolygons out;
    std::vector<Index> stamp(domain.e, -1);
    std::vector<Piece> pieces;
    Ring cell;
    for (std::size_t c = 0; c < n; ++c) {
        out.areas.push_back(0.0);
        cell.clear();
        for (Index i = cells.offsets[c]; i < cells.offsets[c + 1]; ++i) cell.push_back(at(cells.values, i));
        if (cell.size() >= 3) {
            Vec lo, hi;
            bounding_box(cell, lo, hi);
            pieces.clear();
            grid.query(lo, hi, [&](Index edge) {
                if (stamp[edge] == static_cast<Index>(c)) return;
                stamp[edge] = static_cast<Index>(c);
                Piece piece;
                piece.from = domain.edges[2 * edge];
                piece.to = domain.edges[2 * edge + 1];
                if (clip_segment(cell, at(domain.xy, piece.from), at(domain.xy, piece.to), piece))
                    pieces.push_back(piece);
            });
            clip_cell_to_domain(cell, pieces, probe_inside[c] != 0, out);
        }
        out.cell_parts.push_back(static_cast<Index>(out.part_rings.size() - 1));
    }
    return out;
}

}  // namespace pydelaunay
