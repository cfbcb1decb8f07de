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
// the lower row's), with both its sides (edge_sides) and its piece's source. The sides are
// bucketed by their edge's lower end (a counting sort, in side order within a bucket), a side
// pairs with the first later side in its bucket that has the same upper end and no pair yet (a
// third side of one edge, which no triangulation has, starts an edge of its own), and the
// edges are numbered in side order. Each pass is split over the cores: slices of the sides,
// or of the vertices for the pairing.
void number_edges(const MeshDataInput& in, MeshData& out) {
    const Index* s = in.simplices;
    const std::size_t sides = 3 * in.triangles, n = in.points;
    const auto ends = [s](std::size_t k) {
        const std::size_t t = k / 3 * 3;
        const Index a = s[t + kNext[k % 3]], b = s[t + kPrev[k % 3]];
        return std::pair{std::min(a, b), std::max(a, b)};
    };
    constexpr std::size_t kPerSlice = 1 << 16;
    const unsigned slices =
        static_cast<unsigned>(std::clamp<std::size_t>(sides / kPerSlice, 1, worker_count(0)));
    const auto each_slice = [&](std::size_t items, auto work) {
        parallel_for(items, kPerSlice, slices, work);
    };
    // Per slice, the sides at each lower end; then each slice's first place in each bucket.
    std::vector<std::vector<Index>> place(slices, std::vector<Index>(n));
    each_slice(sides, [&](std::size_t t, std::size_t begin, std::size_t end) {
        for (std::size_t k = begin; k < end; ++k) ++place[t][ends(k).first];
    });
    std::vector<Index> start(n + 1);
    Index at = 0;
    for (std::size_t v = 0; v < n; ++v) {
        start[v] = at;
        for (unsigned t = 0; t < slices; ++t) std::swap(at, place[t][v]), at += place[t][v];
    }
    start[n] = at;
    struct Side {
        Index upper, side;
    };
    std::vector<Side> bucket(sides);
    each_slice(sides, [&](std::size_t t, std::size_t begin, std::size_t end) {
        for (std::size_t k = begin; k < end; ++k) {
            const auto [lo, hi] = ends(k);
            bucket[place[t][lo]++] = {hi, static_cast<Index>(k)};
        }
    });
    place.clear();
    std::vector<Index> partner(sides, -1);
    parallel_for(n, kPerSlice / 4, slices, [&](std::size_t, std::size_t begin, std::size_t end) {
        for (std::size_t v = begin; v < end; ++v) {
            Side *first = bucket.data() + start[v], *last = bucket.data() + start[v + 1];
            if (last - first > 32)  // a fan of many triangles: by upper end, in side order within one
                std::sort(first, last, [](const Side& x, const Side& y) {
                    return x.upper < y.upper || (x.upper == y.upper && x.side < y.side);
                });
            for (Side* a = first; a < last; ++a)
                if (partner[a->side] < 0)
                    for (Side* b = a + 1; b < last; ++b)
                        if (b->upper == a->upper && partner[b->side] < 0) {
                            partner[a->side] = b->side, partner[b->side] = a->side;
                            break;
                        }
        }
    });
    // A side owns its edge unless its pair comes before it. Owners per slice, then numbered.
    const auto owns = [&](std::size_t k) {
        return partner[k] < 0 || static_cast<std::size_t>(partner[k]) > k;
    };
    std::vector<Index> first_edge(slices + 1, 0);
    each_slice(sides, [&](std::size_t t, std::size_t begin, std::size_t end) {
        Index count = 0;
        for (std::size_t k = begin; k < end; ++k) count += owns(k);
        first_edge[t + 1] = count;
    });
    for (unsigned t = 0; t < slices; ++t) first_edge[t + 1] += first_edge[t];
    const auto edges = static_cast<std::size_t>(first_edge[slices]);
    out.edges.resize(2 * edges);
    out.edge_sides.resize(2 * edges);
    each_slice(sides, [&](std::size_t t, std::size_t begin, std::size_t end) {
        Index e = first_edge[t];
        for (std::size_t k = begin; k < end; ++k) {
            if (!owns(k)) continue;
            const auto [lo, hi] = ends(k);
            out.edges[2 * e] = lo, out.edges[2 * e + 1] = hi;
            out.edge_sides[2 * e] = static_cast<Index>(k), out.edge_sides[2 * e + 1] = partner[k];
            partner[k] = e++;  // from here on, an owner's entry is its edge
        }
    });
    // The pieces' edges (a piece outside the domain has none): the side first in the bucket
    // with (lo, hi) owns it.
    out.edge_source.assign(edges, kNoIndex);
    for (std::size_t k = 0; k < in.piece_count; ++k) {
        const Index lo = in.pieces[2 * k], hi = in.pieces[2 * k + 1];
        for (Index b = start[lo]; b < start[lo + 1]; ++b)
            if (bucket[b].upper == hi) {
                out.edge_source[partner[bucket[b].side]] = in.piece_source[k];
                break;
            }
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
