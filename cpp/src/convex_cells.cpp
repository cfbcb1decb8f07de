#include "pydelaunay/convex_cells.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "pydelaunay/parallel.hpp"
#include "pydelaunay/rings.hpp"

namespace pydelaunay {
namespace {

std::size_t max_threads() { return worker_count(0); }

// On every core, in slices as TriangulationView's.
template <class Work>
void on_all_cores(std::size_t n, Work work, Watch& watch) {
    parallel_for(n, TriangulationView::kMinPerSlice, max_threads(), work, watch);
}

Ring ring_of(const double* xy, std::size_t k) {
    Ring ring(k);
    for (std::size_t i = 0; i < k; ++i) ring[i] = at(xy, i);
    return ring;
}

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

// Whether the convex counter-clockwise ring is an axis-aligned rectangle, lo to hi.
bool is_box(const Ring& ring, Vec& lo, Vec& hi) {
    if (ring.size() != 4) return false;
    bounding_box(ring, lo, hi);
    for (const Vec& v : ring)
        if ((v.x != lo.x && v.x != hi.x) || (v.y != lo.y && v.y != hi.y)) return false;
    return lo.x < hi.x && lo.y < hi.y;
}

}  // namespace

Cells convex_cells(const CellInput& in, const double* clip, std::size_t k, Watch& watch) {
    const Ring clip_ring = ring_of(clip, k);
    Cells cells;
    std::vector<double>& areas = cells.areas;
    areas.resize(in.n);
    // Each thread clips a slice of the sites into rows of its own; the slices are joined after.
    std::vector<Ragged<double>> slices(max_threads(), Ragged<double>{{0}, {}});
    on_all_cores(
        in.n,
        [&](std::size_t t, std::size_t begin, std::size_t end) {
            Ragged<double>& out = slices[t];
            Ring cell, scratch, corners;
            WatchTally tally(watch, 1024);
            for (std::size_t s = begin; s < end; ++s) {
                tally.step();
                convex_cell(in, clip_ring, s, cell, scratch, corners);
                areas[s] = cell.empty() ? 0.0 : signed_area(cell);
                append_ring(cell, out.values);
                out.offsets.push_back(static_cast<Index>(out.values.size() / 2));
            }
        },
        watch);
    Ragged<double>& out = cells.rings;
    if (slices[0].offsets.size() == in.n + 1) {
        out = std::move(slices[0]);
        return cells;
    }
    out.offsets.assign(1, 0);
    out.offsets.reserve(in.n + 1);
    for (const Ragged<double>& slice : slices) {
        const Index base = out.offsets.back();
        for (std::size_t r = 1; r < slice.offsets.size(); ++r) out.offsets.push_back(base + slice.offsets[r]);
        out.values.insert(out.values.end(), slice.values.begin(), slice.values.end());
    }
    return cells;
}

Cells triangulation_cells(const TriangulationView& tri, const double* clip, std::size_t k, Watch& watch) {
    const Ring clip_ring = ring_of(clip, k);
    // For a box, a region is inside when its corners' bounding box is (strictly): the same
    // verdict as region_inside, for four comparisons instead of four cross products a corner.
    Vec box_lo{}, box_hi{};
    const bool box = is_box(clip_ring, box_lo, box_hi);
    // With each corner the next one counter-clockwise around its point (-1 across the hull), a
    // fan walk is one dependent load a step instead of two; these loads are independent.
    Buffer<Vec> centers(tri.m);
    Buffer<Index> next(3 * tri.m);
    on_all_cores(
        tri.m,
        [&](std::size_t, std::size_t begin, std::size_t end) {
            WatchTally tally(watch);
            for (std::size_t j = begin; j < end; ++j) {
                tally.step(0);
                centers[j] = tri.circumcenter(static_cast<Index>(j));
                for (std::size_t i = 0; i < 3; ++i) {
                    const Index k = tri.neighbors[3 * j + (i + 1) % 3];
                    next[3 * j + i] = k < 0 ? -1 : 3 * k + tri.corner_of(k, tri.simplices[3 * j + i]);
                }
            }
        },
        watch);
    const std::vector<Index> start = tri.fan_starts();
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
    Cells cells;
    std::vector<double>& areas = cells.areas;
    areas.assign(tri.n, 0.0);
    tri.for_each_fan(
        start,
        [&](std::size_t t, std::size_t c) {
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
                tri.walk_fan(
                    c, [](Index) {}, [&](Index u) { my.around.push_back(u); });
                clip_cell([&] { return at(tri.xy, v); }, my.corners, bounded, my.around.size(),
                          [&](std::size_t u) { return at(tri.xy, my.around[u]); }, clip_ring, my.cell,
                          my.spare);
                cell = &my.cell;
            }
            areas[v] = cell->empty() ? 0.0 : signed_area(*cell);
            rows[v] = {static_cast<Index>(t), static_cast<Index>(my.buffer.size()),
                       static_cast<Index>(cell->size())};
            my.buffer.insert(my.buffer.end(), cell->begin(), cell->end());
        },
        watch);
    Ragged<double>& out = cells.rings;
    out.offsets.assign(tri.n + 1, 0);
    for (std::size_t v = 0; v < tri.n; ++v) out.offsets[v + 1] = out.offsets[v] + rows[v].length;
    out.values.resize(2 * static_cast<std::size_t>(out.offsets.back()));
    // Gathering the rows in point order reads the buffers at random: on all cores too.
    on_all_cores(
        tri.n,
        [&](std::size_t, std::size_t begin, std::size_t end) {
            WatchTally tally(watch);
            for (std::size_t v = begin; v < end; ++v) {
                tally.step(0);
                const Row& row = rows[v];
                std::memcpy(out.values.data() + 2 * static_cast<std::size_t>(out.offsets[v]),
                            scratch[row.thread].buffer.data() + row.start, sizeof(Vec) * row.length);
            }
        },
        watch);
    return cells;
}

}  // namespace pydelaunay
