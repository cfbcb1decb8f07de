#include "pydelaunay/mesh_data.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "pydelaunay/parallel.hpp"

namespace pydelaunay {
namespace {

constexpr Index kNone = std::numeric_limits<Index>::max();  // "no source yet" for the minima

// PointKind (python/pydelaunay/mesh_data.py).
enum Kind : std::int8_t { INPUT = 0, CROSSING = 1, SEGMENT = 2, INTERIOR = 3, HULL = 4 };

constexpr int kNext[3] = {1, 2, 0}, kPrev[3] = {2, 0, 1};  // (i + 1) % 3, (i + 2) % 3

// The ends of side i of triangle t (opposite corner i), counter-clockwise.
inline Index first_end(const Index* s, std::size_t t, int i) { return s[3 * t + kNext[i]]; }
inline Index second_end(const Index* s, std::size_t t, int i) { return s[3 * t + kPrev[i]]; }

void check_range(const Index* values, std::size_t count, std::size_t width, Index lo, std::size_t hi,
                 const char* name) {
    const std::size_t items = count * width;
    const auto out_of_range = [&](std::size_t k) {
        return values[k] < lo || (values[k] >= 0 && static_cast<std::size_t>(values[k]) >= hi);
    };
    std::vector<std::size_t> first(worker_count(0), items);  // per slice, its first bad item
    parallel_for(items, 1 << 16, worker_count(0), [&](std::size_t slice, std::size_t begin, std::size_t end) {
        bool any = false;
        for (std::size_t k = begin; k < end; ++k) any |= out_of_range(k);
        if (!any) return;
        std::size_t k = begin;
        while (!out_of_range(k)) ++k;
        first[slice] = k;
    });
    const std::size_t k = *std::min_element(first.begin(), first.end());
    if (k < items)
        throw std::invalid_argument(std::string(name) + ": index out of range in row " +
                                    std::to_string(k / width));
}

// Every edge once, numbered in the order of the side that owns it (the first met in row order:
// the lower row's), with both its sides (edge_sides) and its piece's source. A side's pair is
// the side of its neighbour across it that faces back; the edges are numbered in side order,
// and each finds its piece among those at its lower end. Each pass is split over the cores.
void number_edges(const MeshDataInput& in, MeshData& out) {
    const Index *s = in.simplices, *nb = in.neighbors;
    const std::size_t triangles = in.triangles, n = in.points;
    constexpr std::size_t kPerSlice = 1 << 14;  // triangles
    const unsigned slices =
        static_cast<unsigned>(std::clamp<std::size_t>(triangles / kPerSlice, 1, worker_count(0)));
    const auto each_slice = [&](auto work) { parallel_for(triangles, kPerSlice, slices, work); };
    // The side across each side (-1: none), and per slice how many sides own their edge: a side
    // owns its edge unless its pair comes before it. The side across runs the other way (both
    // triangles are counter-clockwise): its first end is this side's second.
    std::vector<Index> partner(3 * triangles);
    std::vector<Index> first_edge(slices + 1, 0);
    std::vector<std::size_t> bad(slices, 3 * triangles);  // per slice, the first wrong side
    each_slice([&](std::size_t slice, std::size_t begin, std::size_t end) {
        Index count = 0;
        for (std::size_t t = begin; t < end; ++t)
            for (int i = 0; i < 3; ++i) {
                const std::size_t k = 3 * t + i;
                const Index across = nb[k];
                Index pair = -1;
                if (across >= 0) {
                    const auto row = static_cast<Index>(t);
                    const Index *back = nb + 3 * static_cast<std::size_t>(across), *other = back - nb + s;
                    const int j = back[1] == row ? 1 : back[2] == row ? 2 : 0;
                    pair = 3 * across + j;
                    if (back[j] != row || across == row || other[kNext[j]] != s[3 * t + kPrev[i]] ||
                        other[kPrev[j]] != s[3 * t + kNext[i]]) {
                        bad[slice] = std::min(bad[slice], k);
                        pair = -1;
                    }
                }
                partner[k] = pair;
                count += pair < 0 || static_cast<std::size_t>(pair) > k;
            }
        first_edge[slice + 1] = count;
    });
    for (const std::size_t k : bad)
        if (k < 3 * triangles)
            throw std::invalid_argument("neighbors: row " + std::to_string(k / 3) +
                                        " is not the neighbour of its neighbour " + std::to_string(nb[k]) +
                                        " across a shared side");
    for (unsigned t = 0; t < slices; ++t) first_edge[t + 1] += first_edge[t];
    // The pieces at each lower end: they are sorted, lower end first.
    std::vector<Index> piece_start(n + 1, 0);
    for (std::size_t k = 0; k < in.piece_count; ++k) ++piece_start[in.pieces[2 * k] + 1];
    for (std::size_t v = 0; v < n; ++v) piece_start[v + 1] += piece_start[v];
    const auto edges = static_cast<std::size_t>(first_edge[slices]);
    out.edges.resize(2 * edges);
    out.edge_sides.resize(2 * edges);
    out.edge_source.resize(edges);
    each_slice([&](std::size_t slice, std::size_t begin, std::size_t end) {
        Index e = first_edge[slice];
        for (std::size_t t = begin; t < end; ++t)
            for (int i = 0; i < 3; ++i) {
                const std::size_t k = 3 * t + i;
                const Index pair = partner[k];
                if (!(pair < 0 || static_cast<std::size_t>(pair) > k)) continue;  // not its owner
                const Index a = first_end(s, t, i), b = second_end(s, t, i);
                const Index lo = std::min(a, b), hi = std::max(a, b);
                out.edges[2 * e] = lo, out.edges[2 * e + 1] = hi;
                out.edge_sides[2 * e] = static_cast<Index>(k), out.edge_sides[2 * e + 1] = pair;
                Index source = kNoIndex;  // a piece outside the domain has no edge
                for (Index p = piece_start[lo]; p < piece_start[lo + 1]; ++p)
                    if (in.pieces[2 * p + 1] == hi) {
                        source = in.piece_source[p];
                        break;
                    }
                out.edge_source[e++] = source;
            }
    });
}

// Edge markers and the facets; `boundary` flags the ends of the domain's boundary edges.
void mark_edges(const MeshDataInput& in, MeshData& out, std::vector<std::uint8_t>& boundary) {
    const Index* s = in.simplices;
    const std::size_t edges = out.edge_source.size();
    const auto is_facet = [&](std::size_t e) {  // not inside and unconstrained
        return out.edge_sides[2 * e + 1] < 0 || out.edge_source[e] != kNoIndex;
    };
    std::size_t facets = 0;
    for (std::size_t e = 0; e < edges; ++e) facets += is_facet(e);
    out.edge_markers.resize(edges);
    out.facet_edge.resize(facets);
    out.facet_ends.resize(2 * facets);
    out.facet_triangles.resize(2 * facets);
    out.facet_sides.resize(2 * facets);
    boundary.assign(in.points, 0);
    std::size_t f = 0;
    for (std::size_t e = 0; e < edges; ++e) {
        const Index source = out.edge_source[e], owner = out.edge_sides[2 * e],
                    other = out.edge_sides[2 * e + 1];
        Index marker = source >= 0 ? in.segment_markers[source] : 0;
        if (other < 0) {
            if (marker == 0) marker = 1;
            boundary[out.edges[2 * e]] = boundary[out.edges[2 * e + 1]] = 1;
        }
        out.edge_markers[e] = marker;
        if (!is_facet(e)) continue;
        const Index t = owner / 3, i = owner % 3;
        out.facet_edge[f] = static_cast<Index>(e);
        out.facet_ends[2 * f] = first_end(s, t, i);
        out.facet_ends[2 * f + 1] = second_end(s, t, i);
        out.facet_triangles[2 * f] = t;
        out.facet_triangles[2 * f + 1] = other >= 0 ? other / 3 : kNoIndex;
        out.facet_sides[2 * f] = i;
        out.facet_sides[2 * f + 1] = other >= 0 ? other % 3 : kNoIndex;
        ++f;
    }
}

// What the pieces at a point say: the lowest and highest source, the lowest input segment, and
// the lowest input segment with a nonzero marker.
struct PieceEnds {
    Index lowest = kNone, highest = -2, lowest_segment = kNone, lowest_marked = kNone;
};

void mark_points(const MeshDataInput& in, const std::vector<std::uint8_t>& boundary, MeshData& out) {
    const std::size_t n = in.points;
    std::vector<Index> slot(n, -1);  // into ends: only points on pieces have one
    std::vector<PieceEnds> ends;
    for (std::size_t k = 0; k < 2 * in.piece_count; ++k) {
        const Index v = in.pieces[k], source = in.piece_source[k / 2];
        if (slot[v] < 0) {
            slot[v] = static_cast<Index>(ends.size());
            ends.emplace_back();
        }
        PieceEnds& at = ends[slot[v]];
        at.lowest = std::min(at.lowest, source);
        at.highest = std::max(at.highest, source);
        if (source < 0) continue;
        at.lowest_segment = std::min(at.lowest_segment, source);
        if (in.segment_markers[source] != 0) at.lowest_marked = std::min(at.lowest_marked, source);
    }
    out.point_markers.resize(n);
    out.point_kind.resize(n);
    out.point_segment.resize(n);
    const PieceEnds none;
    for (std::size_t v = 0; v < n; ++v) {
        const PieceEnds& at = slot[v] >= 0 ? ends[slot[v]] : none;
        Index marker = v < in.input_points ? in.vertex_markers[v] : 0;
        if (marker == 0 && at.lowest_marked != kNone) marker = in.segment_markers[at.lowest_marked];
        if (marker == 0 && boundary[v]) marker = 1;
        out.point_markers[v] = marker;
        Kind kind = INTERIOR;
        if (v < in.input_points)
            kind = INPUT;
        else if (at.highest == -1)
            kind = HULL;  // on hull pieces only
        else if (at.highest >= 0 && at.lowest_segment == at.highest)
            kind = SEGMENT;  // on one input segment (and maybe a hull piece: it lies on the segment)
        else if (at.highest >= 0 && at.lowest_segment < at.highest)
            kind = CROSSING;  // on two input segments (a split point next to a hull piece is on one)
        out.point_kind[v] = kind;
        out.point_segment[v] = kind == SEGMENT || kind == CROSSING ? at.lowest_segment : kNoIndex;
    }
}

}  // namespace

void check_mesh_data_input(const MeshDataInput& in) {
    if (in.input_points > in.points) throw std::invalid_argument("input_points: more than the mesh's points");
    check_range(in.simplices, in.triangles, 3, 0, in.points, "simplices");
    check_range(in.neighbors, in.triangles, 3, -1, in.triangles, "neighbors");
    check_range(in.pieces, in.piece_count, 2, 0, in.points, "constraint_edges");
    for (std::size_t k = 0; k < in.piece_count; ++k)
        if (in.pieces[2 * k] >= in.pieces[2 * k + 1])
            throw std::invalid_argument("constraint_edges: not lower end first in row " + std::to_string(k));
        else if (k > 0 && in.pieces[2 * k] < in.pieces[2 * k - 2])
            throw std::invalid_argument("constraint_edges: not sorted by lower end at row " +
                                        std::to_string(k));
    check_range(in.piece_source, in.piece_count, 1, -1, in.segments, "constraint_source");
}

MeshData mesh_data(const MeshDataInput& in) {
    MeshData out;
    std::vector<std::uint8_t> boundary;
    number_edges(in, out);
    mark_edges(in, out, boundary);
    mark_points(in, boundary, out);
    return out;
}

}  // namespace pydelaunay
