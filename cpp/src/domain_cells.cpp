#include "pydelaunay/domain_cells.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <utility>

#include "pydelaunay/rings.hpp"

namespace pydelaunay {
namespace {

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
    out.ring_offsets.push_back(static_cast<Index>(out.coords.size() / 2));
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
        out.part_offsets.push_back(static_cast<Index>(out.ring_offsets.size() - 1));
    }
}

void clip_cell_to_domain(const Ring& cell, const std::vector<Piece>& pieces, bool probe_inside,
                         MultiPolygons& out) {
    if (pieces.empty()) {  // most cells: no domain edge comes in, the cell is all in or all out
        if (probe_inside) {
            out.areas.back() += emit_ring(cell, out);
            out.part_offsets.push_back(static_cast<Index>(out.ring_offsets.size() - 1));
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

MultiPolygons clip_cells_to_domain(RaggedView<double> cells, std::size_t n, const Domain& domain,
                                   const std::uint8_t* probe_inside, Watch& watch) {
    const EdgeGrid grid(domain);
    MultiPolygons out;
    std::vector<Index> stamp(domain.e, -1);
    std::vector<Piece> pieces;
    Ring cell;
    WatchTally tally(watch, 256);
    for (std::size_t c = 0; c < n; ++c) {
        tally.step();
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
        out.cell_offsets.push_back(static_cast<Index>(out.part_offsets.size() - 1));
    }
    return out;
}

}  // namespace pydelaunay
