#include "pydelaunay/voronoi_topology.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "pydelaunay/parallel.hpp"
#include "pydelaunay/predicates.hpp"
#include "pydelaunay/union_find.hpp"

namespace pydelaunay {
namespace {

// On every core, in slices as TriangulationView's.
template <class Work>
void on_all_cores(std::size_t n, Work work) {
    parallel_for(n, TriangulationView::kMinPerSlice, worker_count(0), work);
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
    const double* p = tri.xy;
    // Cocircular pairs are rare (but for grids): found in parallel, merged afterwards.
    std::vector<std::vector<std::pair<Index, Index>>> pairs(worker_count(0));
    on_all_cores(tri.m, [&](std::size_t t, std::size_t begin, std::size_t end) {
        auto& found = pairs[t];
        tri.for_each_edge(begin, end, [&](const TriangleEdge& e) {
            if (e.across < 0) return;  // hull edges never
            const Index opposite = tri.simplices[3 * e.triangle + e.side];
            const Index* u = tri.simplices + 3 * e.across;
            if (cocircular(p + 2 * u[0], p + 2 * u[1], p + 2 * u[2], p + 2 * opposite))
                found.emplace_back(e.triangle, e.across);
        });
    });
    UnionFind merged(tri.m);
    for (const auto& found : pairs)
        for (const auto& [j, k] : found) merged.join(k, j);
    out.triangle_vertex.assign(tri.m, -1);
    std::vector<Index> vertex_of_root(tri.m, -1);
    for (Index j = 0; j < static_cast<Index>(tri.m); ++j) {
        Index& v = vertex_of_root[merged.find(j)];
        if (v < 0) {
            v = static_cast<Index>(out.vertex_triangle.size());
            out.vertex_triangle.push_back(j);
        }
        out.triangle_vertex[j] = v;
    }
}

void circumcenters(const TriangulationView& tri, VoronoiTopology& out) {
    out.vertices.resize(2 * out.vertex_triangle.size());
    on_all_cores(out.vertex_triangle.size(), [&](std::size_t, std::size_t begin, std::size_t end) {
        for (std::size_t v = begin; v < end; ++v) {
            const Vec c = tri.circumcenter(out.vertex_triangle[v]);
            out.vertices[2 * v] = c.x;
            out.vertices[2 * v + 1] = c.y;
        }
    });
}

void collect_ridges(const TriangulationView& tri, VoronoiTopology& out) {
    out.ridge_points.reserve(3 * tri.m + 3);
    out.ridge_vertices.reserve(3 * tri.m + 3);
    const auto& vertex = out.triangle_vertex;
    tri.for_each_edge([&](const TriangleEdge& e) {
        const Index j = e.triangle, k = e.across;
        if (k >= 0 && vertex[k] == vertex[j]) return;  // zero length
        out.ridge_points.push_back(e.from);
        out.ridge_points.push_back(e.to);
        out.ridge_vertices.push_back(k < 0 ? -1 : vertex[k]);
        out.ridge_vertices.push_back(vertex[j]);
    });
}

// Rows sized from counts: offsets[v + 1] - offsets[v] = count[v].
std::vector<Index> prefix_sum(const std::vector<Index>& count) {
    std::vector<Index> offsets(count.size() + 1, 0);
    for (std::size_t v = 0; v < count.size(); ++v) offsets[v + 1] = offsets[v] + count[v];
    return offsets;
}

void walk_regions(const TriangulationView& tri, VoronoiTopology& out) {
    std::vector<Index> degree;
    const std::vector<Index> start = tri.fan_starts(&degree);
    // A region has at most as many vertices as its point has neighbours (fewer once cocircular
    // triangles merge): regions are written into slots of that size first, then moved down.
    const std::vector<Index> slots = prefix_sum(degree);
    out.regions.values.resize(slots.back());
    std::vector<Index> length(tri.n, 0);
    const auto& vertex = out.triangle_vertex;
    tri.for_each_fan(start, [&](std::size_t, std::size_t c) {
        const Index v = tri.simplices[c];
        Index* region = out.regions.values.data() + slots[v];
        const bool unbounded = tri.opens_fan(c);
        Index r = unbounded ? 1 : 0;
        const Index region_start = r;
        if (unbounded) region[0] = -1;
        tri.walk_fan(
            c,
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

}  // namespace

VoronoiTopology voronoi_topology(const TriangulationView& tri) {
    VoronoiTopology out;
    merge_cocircular(tri, out);
    circumcenters(tri, out);
    collect_ridges(tri, out);
    walk_regions(tri, out);
    return out;
}
}  // namespace pydelaunay
