#include "pydelaunay/mesh_data.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>

namespace pydelaunay {
namespace {

constexpr Index kNone = std::numeric_limits<Index>::max();  // "no source yet" for the minima

// PointKind (python/pydelaunay/mesh_data.py).
enum Kind : std::int8_t { INPUT = 0, CROSSING = 1, SEGMENT = 2, INTERIOR = 3, HULL = 4 };

// The ends of side i of triangle t (opposite corner i), counter-clockwise.
inline Index first_end(const Index* s, std::size_t t, int i) { return s[3 * t + (i + 1) % 3]; }
inline Index second_end(const Index* s, std::size_t t, int i) { return s[3 * t + (i + 2) % 3]; }

void check_range(const Index* values, std::size_t count, std::size_t width, Index lo, std::size_t hi,
                 const char* name) {
    for (std::size_t k = 0; k < count * width; ++k)
        if (values[k] < lo || (values[k] >= 0 && static_cast<std::size_t>(values[k]) >= hi))
            throw std::invalid_argument(std::string(name) + ": index out of range in row " +
                                        std::to_string(k / width));
}

// Every edge once, numbered in the order of the side that owns it (the first met in row order:
// the lower row's), with both its sides (edge_sides) and its piece's source. Each edge is
// listed at its lower end (next: the list's links); the lists stay short (a vertex's degree),
// and with rows and points both in CGAL's order, which is local, they mostly stay in cache.
void number_edges(const MeshDataInput& in, MeshData& out) {
    const Index* s = in.simplices;
    std::vector<Index> head(in.points, -1), next;
    const std::size_t most = 3 * in.triangles / 2 + 3;  // E <= 3m / 2 + the boundary's half
    out.edges.reserve(2 * most);
    out.edge_sides.reserve(2 * most);
    next.reserve(most);
    const auto find = [&](Index lo, Index hi, bool waiting) {
        Index e = head[lo];
        while (e >= 0 && !(out.edges[2 * e + 1] == hi && (!waiting || out.edge_sides[2 * e + 1] < 0)))
            e = next[e];
        return e;
    };
    for (std::size_t t = 0; t < in.triangles; ++t)
        for (int i = 0; i < 3; ++i) {
            const Index a = first_end(s, t, i), b = second_end(s, t, i);
            const Index lo = std::min(a, b), hi = std::max(a, b), side = static_cast<Index>(3 * t + i);
            const Index e = find(lo, hi, true);
            if (e >= 0) {
                out.edge_sides[2 * e + 1] = side;
                continue;
            }
            out.edges.push_back(lo);
            out.edges.push_back(hi);
            out.edge_sides.push_back(side);
            out.edge_sides.push_back(-1);
            next.push_back(head[lo]);
            head[lo] = static_cast<Index>(next.size() - 1);
        }
    // The pieces' edges (a piece outside the domain has none).
    out.edge_source.assign(next.size(), kNoIndex);
    for (std::size_t k = 0; k < in.piece_count; ++k) {
        const Index e = find(in.pieces[2 * k], in.pieces[2 * k + 1], false);
        if (e >= 0) out.edge_source[e] = in.piece_source[k];
    }
}

void mark_edges(const MeshDataInput& in, MeshData& out) {
    const Index* s = in.simplices;
    const std::size_t edges = out.edge_source.size();
    out.edge_markers.resize(edges);
    for (std::size_t e = 0; e < edges; ++e) {
        const Index source = out.edge_source[e], owner = out.edge_sides[2 * e],
                    other = out.edge_sides[2 * e + 1];
        Index marker = source >= 0 ? in.segment_markers[source] : 0;
        if (marker == 0 && other < 0) marker = 1;
        out.edge_markers[e] = marker;
        if (other >= 0 && source == kNoIndex) continue;  // inside, unconstrained: no facet
        const Index t = owner / 3, i = owner % 3;
        out.facet_edge.push_back(static_cast<Index>(e));
        out.facet_ends.push_back(first_end(s, t, i));
        out.facet_ends.push_back(second_end(s, t, i));
        out.facet_triangles.push_back(t);
        out.facet_triangles.push_back(other >= 0 ? other / 3 : kNoIndex);
        out.facet_sides.push_back(i);
        out.facet_sides.push_back(other >= 0 ? other % 3 : kNoIndex);
    }
}

// What the pieces at a point say: the lowest and highest source, the lowest input segment, and
// the lowest input segment with a nonzero marker.
struct PieceEnds {
    Index lowest = kNone, highest = -2, lowest_segment = kNone, lowest_marked = kNone;
};

void mark_points(const MeshDataInput& in, MeshData& out) {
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
    std::vector<std::uint8_t> boundary(n);
    for (std::size_t e = 0; e < out.edge_source.size(); ++e)
        if (out.edge_sides[2 * e + 1] < 0) boundary[out.edges[2 * e]] = boundary[out.edges[2 * e + 1]] = 1;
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
    check_range(in.pieces, in.piece_count, 2, 0, in.points, "constraint_edges");
    for (std::size_t k = 0; k < in.piece_count; ++k)
        if (in.pieces[2 * k] >= in.pieces[2 * k + 1])
            throw std::invalid_argument("constraint_edges: not lower end first in row " + std::to_string(k));
    check_range(in.piece_source, in.piece_count, 1, -1, in.segments, "constraint_source");
}

MeshData mesh_data(const MeshDataInput& in) {
    MeshData out;
    number_edges(in, out);
    mark_edges(in, out);
    mark_points(in, out);
    return out;
}

}  // namespace pydelaunay
