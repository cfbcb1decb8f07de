#include "pydelaunay/constrained.hpp"

#include <algorithm>
#include <deque>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <string>
#include <tuple>
#include <unordered_map>

#include "pydelaunay/insertion.hpp"
#include "pydelaunay/parallel.hpp"
#include "pydelaunay/snap_rounding.hpp"
#include "pydelaunay/spatial_sort.hpp"

namespace pydelaunay {
namespace {

using CT = ConstrainedTriangulation;
using Face_handle = CT::Face_handle;
using Vertex_handle = CT::Vertex_handle;

std::pair<Index, Index> ordered(Index a, Index b) { return {std::min(a, b), std::max(a, b)}; }

Vertex_handle other_end(const Cdt::Edge& e, Vertex_handle v) {
    const Vertex_handle a = e.first->vertex(Cdt::cw(e.second));
    return a == v ? e.first->vertex(Cdt::ccw(e.second)) : a;
}

// The constrained edge from v to the next vertex on its segment towards b: b itself, or the
// vertex strictly between them on the segment (exactly collinear while no crossing made one).
// Each face around v is asked for its edge from v to its next vertex counter-clockwise: every
// edge at v once, from the faces' own flags (cheaper than CGAL's edge circulator).
Cdt::Edge next_piece(const Cdt& t, Vertex_handle v, Vertex_handle b) {
    Cdt::Edge to_b, next;
    for_constrained_edges(t, v, [&](Face_handle f, int e, Vertex_handle w) {
        if (t.is_infinite(w)) return true;
        if (w == b) {
            to_b = {f, e};
            return false;
        }
        if (next.first == Face_handle() &&
            CGAL::orientation(v->point(), w->point(), b->point()) == CGAL::COLLINEAR &&
            CGAL::collinear_are_strictly_ordered_along_line(v->point(), w->point(), b->point()))
            next = {f, e};
        return true;
    });
    if (to_b.first != Face_handle()) return to_b;
    if (next.first == Face_handle()) throw std::logic_error("a segment's pieces are not on it");
    return next;
}

Vertex_handle next_on_segment(const Cdt& t, Vertex_handle v, Vertex_handle b) {
    return other_end(next_piece(t, v, b), v);
}

const SegmentEnds& segment_with_ends(const std::vector<SegmentEnds>& segments, Index a, Index b) {
    const auto [lo, hi] = ordered(a, b);
    const auto s = std::lower_bound(segments.begin(), segments.end(), std::pair{lo, hi},
                                    [](const SegmentEnds& e, std::pair<Index, Index> key) {
                                        return std::pair{e.lo, e.hi} < key;
                                    });
    if (s == segments.end() || s->lo != lo || s->hi != hi) throw std::logic_error("constraint of no segment");
    return *s;
}

// Inserts the points as into a Delaunay triangulation, then swaps them into `target` (the data
// structures and their infinite vertices: the two triangulations' traits differ).
// (A Ctrl-C, a throw from progress, frees the points so far on a thread of their own.)
void insert_delaunay(Cdt& target, const double* xy, std::size_t n, Index* vertex_of_point,
                     std::vector<Vertex_handle>& vertex, const Progress& progress) {
    auto built = std::make_unique<CdtDelaunay>();
    CdtDelaunay& dt = *built;
    try {
        Extent extent;
        extent.add(xy, n);
        BoundPredicates bound(dt, extent);
        insert_points(dt, xy, n, 0, vertex_of_point, progress,
                      [&](std::size_t i, Vertex_handle v, bool) { vertex[i] = v; });
    } catch (...) {
        free_in_background(std::move(built));
        throw;
    }
    target.clear();
    const Vertex_handle infinite = target.infinite_vertex();
    target.tds().swap(dt.tds());
    target.set_infinite_vertex(dt.infinite_vertex());
    dt.set_infinite_vertex(infinite);
}

void mark_hull(Cdt& tr) {
    for (auto f = tr.all_faces_begin(); f != tr.all_faces_end(); ++f) f->set_in_domain(!tr.is_infinite(f));
}

void mark_enclosed(Cdt& tr) {
    for (auto f = tr.all_faces_begin(); f != tr.all_faces_end(); ++f) f->set_in_domain(false);
    // Temporarily "in domain" means "reached from outside"; flipped below.
    std::deque<Face_handle> outside{tr.infinite_face()};
    tr.infinite_face()->set_in_domain(true);
    auto around = tr.incident_faces(tr.infinite_vertex()), done = around;
    do {
        around->set_in_domain(true);
        outside.push_back(around);
    } while (++around != done);
    flood(outside, [](Face_handle f) {
        if (f->is_in_domain()) return false;
        f->set_in_domain(true);
        return true;
    });
    for (auto f = tr.all_faces_begin(); f != tr.all_faces_end(); ++f)
        f->set_in_domain(!f->is_in_domain() && !tr.is_infinite(f));
}

// How many input segments cover each constrained edge, where that is not one: a segment given
// twice, overlapping segments, or chains that share a piece. CGAL keeps each edge once.
class EdgeMultiplicity {
  public:
    // Every constrained edge is one segment's.
    EdgeMultiplicity() = default;
    // Marks in the faces' row slot which edges were seen (mark_nesting numbers them after).
    explicit EdgeMultiplicity(Cdt& tr) {
        for (auto f = tr.all_faces_begin(); f != tr.all_faces_end(); ++f) f->info().row = 0;
    }

    void add(const Cdt& tr, const Cdt::Edge& e, Index count) {
        const Face_handle f = e.first, g = f->neighbor(e.second);
        if ((f->info().row >> e.second & 1) == 0) {
            f->info().row |= 1 << e.second;
            g->info().row |= 1 << tr.mirror_index(f, e.second);
            if (count != 1) extra_[key(e)] = count;
        } else {
            extra_.try_emplace(key(e), 1).first->second += count;
        }
    }

    Index of(const Face_handle& f, int i) const {
        if (extra_.empty()) return 1;
        const auto it = extra_.find(key({f, i}));
        return it == extra_.end() ? 1 : it->second;
    }

  private:
    struct PairHash {
        std::size_t operator()(const std::pair<const void*, const void*>& p) const {
            const std::hash<const void*> h;
            return h(p.first) * 0x9e3779b97f4a7c15ull ^ h(p.second);
        }
    };
    static std::pair<const void*, const void*> key(const Cdt::Edge& e) {
        const void* a = &*e.first->vertex(Cdt::cw(e.second));
        const void* b = &*e.first->vertex(Cdt::ccw(e.second));
        return a < b ? std::pair{a, b} : std::pair{b, a};
    }
    std::unordered_map<std::pair<const void*, const void*>, Index, PairHash> extra_;
};

// Plain triangulation: the pieces of each segment, found by walking along it.
EdgeMultiplicity segment_multiplicity(Cdt& tr, const std::vector<SegmentEnds>& segments,
                                      const std::vector<Vertex_handle>& vertex) {
    EdgeMultiplicity out(tr);
    for (const SegmentEnds& s : segments)
        for (Vertex_handle v = vertex[s.lo], b = vertex[s.hi]; v != b;) {
            const Cdt::Edge e = next_piece(tr, v, b);
            out.add(tr, e, s.count);
            v = other_end(e, v);
        }
    return out;
}

// The hierarchy: the pieces of each constraint (a segment, or its snap-rounded chain).
EdgeMultiplicity chain_multiplicity(CT& ct, const std::vector<SegmentEnds>& segments) {
    EdgeMultiplicity out(ct);
    for (auto c = ct.constraints_begin(); c != ct.constraints_end(); ++c) {
        auto v = ct.vertices_in_constraint_begin(*c), end = ct.vertices_in_constraint_end(*c);
        auto last = end;
        const Index count = segment_with_ends(segments, (*v)->info().index, (*--last)->info().index).count;
        for (auto w = std::next(v); w != end; ++v, ++w) {
            Face_handle f;
            int i;
            if (!ct.is_edge(*v, *w, f, i)) throw std::logic_error("a constraint's pieces are not edges");
            out.add(ct, {f, i}, count);
        }
    }
    return out;
}

// Nesting levels, in the faces' row slot: the fewest input segments crossed from outside, an edge
// counting as often as segments cover it (so a hole sharing edges with its exterior is a hole).
// Each level is flooded from the faces that constrained edges put there, in increasing order.
void mark_nesting(Cdt& tr, const EdgeMultiplicity& multiplicity) {
    for (auto f = tr.all_faces_begin(); f != tr.all_faces_end(); ++f) f->info().row = -1;
    std::vector<std::vector<Face_handle>> levels{{tr.infinite_face()}};
    std::vector<Face_handle> stack;
    for (std::size_t depth = 0; depth < levels.size(); ++depth) {
        for (const Face_handle g : levels[depth])
            if (g->info().row == -1) {
                g->info().row = static_cast<Index>(depth);
                stack.push_back(g);
            }
        std::vector<Face_handle>().swap(levels[depth]);
        while (!stack.empty()) {
            const Face_handle f = stack.back();
            stack.pop_back();
            for (int i = 0; i < 3; ++i) {
                const Face_handle g = f->neighbor(i);
                if (g->info().row != -1) continue;
                if (f->is_constrained(i)) {
                    const std::size_t to = depth + static_cast<std::size_t>(multiplicity.of(f, i));
                    if (to >= levels.size()) levels.resize(to + 1);
                    levels[to].push_back(g);
                } else {
                    g->info().row = static_cast<Index>(depth);
                    stack.push_back(g);
                }
            }
        }
    }
    // Every face has a level: the infinite ones are at 0, outside.
    for (auto f = tr.all_faces_begin(); f != tr.all_faces_end(); ++f)
        f->set_in_domain(f->info().row % 2 == 1);
}

}  // namespace

ConstrainedCore::ConstrainedCore(const ConstrainedCore& other) {
    std::shared_lock lock(other.mutex_);
    plain_ = other.plain_;
    ct_ = other.ct_;
    plus_ = other.plus_;
    input_points_ = other.input_points_;
    rule_ = other.rule_;
    hole_seeds_ = other.hole_seeds_;
    next_index_ = other.next_index_;
    segments_ = other.segments_;
    single_edge_segments_ = other.single_edge_segments_;
    rows_.assign(other.rows_.size(), Face_handle());
    for (auto f = tri().finite_faces_begin(); f != tri().finite_faces_end(); ++f)
        if (f->info().row >= 0 && static_cast<std::size_t>(f->info().row) < rows_.size())
            rows_[f->info().row] = f;
    if (plus_) return;
    input_vertex_.assign(static_cast<std::size_t>(input_points_), Vertex_handle());
    for (auto v = plain_.finite_vertices_begin(); v != plain_.finite_vertices_end(); ++v)
        input_vertex_[v->info().index] = v;
}

void ConstrainedCore::build(const double* xy, std::size_t n, const Index* segments, std::size_t s,
                            Index* vertex_of_point, const Index* sources, const Progress& progress) {
    if (n > static_cast<std::size_t>(std::numeric_limits<Index>::max()))
        throw std::invalid_argument("points: too many points for int32 indices");
    std::unique_lock lock(mutex_);
    input_points_ = next_index_ = static_cast<Index>(n);
    input_vertex_.assign(n, Vertex_handle());
    insert_delaunay(plain_, xy, n, vertex_of_point, input_vertex_, progress);
    // A repeated segment is inserted once: again, it would cross the crossings of its first
    // copy and add a second, slightly different crossing point. Its first copy is the source.
    // Sorted by end points (packed in one key), then by input order.
    std::vector<std::pair<std::uint64_t, std::uint32_t>> keys(s);
    for (std::size_t t = 0; t < s; ++t) {
        const auto [lo, hi] = ordered(vertex_of_point[segments[2 * t]], vertex_of_point[segments[2 * t + 1]]);
        keys[t] = {std::uint64_t(lo) << 32 | std::uint32_t(hi), std::uint32_t(t)};
    }
    std::sort(keys.begin(), keys.end());
    segments_.clear();
    std::vector<std::size_t> order;
    for (std::size_t k = 0; k < s; ++k) {
        if (k > 0 && keys[k].first == keys[k - 1].first) {
            ++segments_.back().count;
            continue;
        }
        const std::size_t t = keys[k].second;
        order.push_back(t);
        segments_.push_back({Index(keys[k].first >> 32), Index(keys[k].first & 0xffffffffu),
                             sources ? sources[t] : Index(t)});
    }
    single_edge_segments_ = segments_.size() == s;
    std::sort(order.begin(), order.end());

    plus_ = false;
    plain_.clear_crossed();
    const SegmentPoll poll{progress, n};
    if (plain_.dimension() == 2) {
        for (std::size_t q = 0; q < order.size(); ++q) {
            poll(q);
            const std::size_t t = order[q];
            const Vertex_handle a = input_vertex_[segments[2 * t]], b = input_vertex_[segments[2 * t + 1]];
            Face_handle f;
            int i;
            // Most segments of a fine ring are Delaunay edges already: marking them is 3x
            // faster than the general insertion.
            if (plain_.is_edge(a, b, f, i)) {
                // Already constrained: a longer segment runs along it.
                if (f->is_constrained(i)) single_edge_segments_ = false;
                f->set_constraint(i, true);
                f->neighbor(i)->set_constraint(plain_.mirror_index(f, i), true);
                continue;
            }
            plain_.insert_constraint(a, b);
            // The pieces of crossing constraints need the hierarchy to be told apart.
            if (plain_.crossed()) return build_snapped(xy, n, segments, order, vertex_of_point, poll);
            // Through a vertex on it, or along constrained edges: it is more than one edge.
            if (!plain_.is_edge(a, b)) single_edge_segments_ = false;
        }
        return;
    }
    build_plus(xy, n, segments, order, vertex_of_point, poll);
}

// Constraints that cross: their arrangement is snap rounded first (snap_rounding.hpp), and each
// segment goes in as the chain of its hot pixels, one constraint of the hierarchy. Snap rounding's
// chains meet only at shared vertices, so CGAL computes no crossing; should it ever, its points
// become hot pixels too and the arrangement is rounded again.
void ConstrainedCore::build_snapped(const double* xy, std::size_t n, const Index* segments,
                                    const std::vector<std::size_t>& order, Index* vertex_of_point,
                                    const SegmentPoll& poll) {
    std::vector<Index> ends;
    ends.reserve(2 * order.size());
    for (std::size_t t : order)
        ends.insert(ends.end(), {vertex_of_point[segments[2 * t]], vertex_of_point[segments[2 * t + 1]]});
    std::vector<double> extra;
    std::vector<Vertex_handle> chain;
    for (int round = 0;; ++round) {
        // Polled as the points are, reporting n.
        const Progress again = poll.again();
        const SnapRounding snapped = snap_round(xy, n, vertex_of_point, ends.data(), order.size(), extra,
                                                again ? [&again] { again(0); } : std::function<void()>{});
        plain_.clear();
        plus_ = true;
        const std::size_t added = snapped.added.size() / 2;
        std::vector<double> all(xy, xy + 2 * n);
        all.insert(all.end(), snapped.added.begin(), snapped.added.end());
        std::vector<Index> vertex_of(n + added);
        input_vertex_.assign(n + added, Vertex_handle());
        // Inserted again, with the snapped points: the progress stays at the points (n).
        insert_delaunay(ct_, all.data(), n + added, vertex_of.data(), input_vertex_, poll.again());
        // Numbered later, with any point CGAL adds (number_added_points); marked until then.
        constexpr Index kSnapped = -2;
        for (std::size_t j = n; j < n + added; ++j) input_vertex_[j]->info().index = kSnapped;
        const std::size_t vertices = ct_.number_of_vertices();
        for (std::size_t q = 0; q < order.size(); ++q) {
            poll(q);
            chain.clear();
            for (Index k = snapped.chain_offsets[q]; k < snapped.chain_offsets[q + 1]; ++k)
                chain.push_back(input_vertex_[snapped.chain[k]]);
            ct_.insert_chain(chain);
        }
        const bool crossed = ct_.number_of_vertices() != vertices;
        if (crossed && round < 3) {
            for (auto v = ct_.finite_vertices_begin(); v != ct_.finite_vertices_end(); ++v)
                if (v->info().index == -1) extra.insert(extra.end(), {v->point().x(), v->point().y()});
            continue;
        }
        for (std::size_t j = n; j < n + added; ++j) input_vertex_[j]->info().index = -1;
        break;
    }
    input_vertex_.clear();
}

void ConstrainedCore::build_plus(const double* xy, std::size_t n, const Index* segments,
                                 const std::vector<std::size_t>& order, Index* vertex_of_point,
                                 const SegmentPoll& poll) {
    plain_.clear();
    plus_ = true;
    insert_delaunay(ct_, xy, n, vertex_of_point, input_vertex_, poll.again());
    for (std::size_t q = 0; q < order.size(); ++q) {
        poll(q);
        const std::size_t t = order[q];
        ct_.insert_constraint(input_vertex_[segments[2 * t]], input_vertex_[segments[2 * t + 1]]);
    }
    input_vertex_.clear();
}

void ConstrainedCore::promote() {
    if (plus_) return;
    ct_.clear();
    static_cast<CdtBase&>(ct_).swap(plain_);
    plus_ = true;
    // The edges are constrained already: the hierarchy only records which constraint each is.
    for (const SegmentEnds& s : segments_) ct_.insert_constraint(input_vertex_[s.lo], input_vertex_[s.hi]);
    input_vertex_.clear();
}

Index ConstrainedCore::source_of_constraint(Vertex_handle front, Vertex_handle back) const {
    return segment_with_ends(segments_, front->info().index, back->info().index).source;
}

std::vector<Index> ConstrainedCore::sources_of_edge(Vertex_handle a, Vertex_handle b) const {
    std::vector<Index> sources;
    for (auto ctx = ct_.contexts_begin(a, b); ctx != ct_.contexts_end(a, b); ++ctx) {
        auto context = *ctx;
        const auto cid = context.id();
        // Not std::prev: the iterator has operator-- but claims to be a forward iterator.
        auto last = ct_.vertices_in_constraint_end(cid);
        sources.push_back(source_of_constraint(*ct_.vertices_in_constraint_begin(cid), *--last));
    }
    std::sort(sources.begin(), sources.end());
    sources.erase(std::unique(sources.begin(), sources.end()), sources.end());
    return sources;
}

std::vector<Crossing> ConstrainedCore::crossings() const {
    std::shared_lock lock(mutex_);
    std::vector<Crossing> out;
    if (!plus_) {
        // No crossing made a vertex; overlapping segments share pieces.
        std::vector<std::tuple<Index, Index, Index>> all;
        pieces(all);
        std::sort(all.begin(), all.end());
        for (std::size_t k = 1; k < all.size(); ++k) {
            const auto [lo, hi, source] = all[k];
            const auto [plo, phi, first] = all[k - 1];
            if (lo != plo || hi != phi || source == first) continue;
            if (k >= 2 && std::get<0>(all[k - 2]) == lo && std::get<1>(all[k - 2]) == hi) continue;
            const Point& at = input_vertex_[lo]->point();
            out.push_back({first, source, at.x(), at.y()});
        }
    }
    // The input segments whose pieces meet at v.
    const auto through = [&](Vertex_handle v) {
        std::vector<Index> sources;
        auto e = ct_.incident_edges(v), done = e;
        do {
            if (!ct_.is_infinite(e) && ct_.is_constrained(*e))
                for (Index t : sources_of_edge(v, other_end(*e, v))) sources.push_back(t);
        } while (++e != done);
        std::sort(sources.begin(), sources.end());
        sources.erase(std::unique(sources.begin(), sources.end()), sources.end());
        return sources;
    };
    // A vertex that no input point made was made where constraints cross.
    for (auto it = ct_.finite_vertices_begin(); plus_ && it != ct_.finite_vertices_end(); ++it) {
        const Vertex_handle v = it;
        if (v->info().index >= 0 && v->info().index < input_points_) continue;
        const std::vector<Index> sources = through(v);
        if (sources.size() >= 2) out.push_back({sources[0], sources[1], v->point().x(), v->point().y()});
    }
    // CGAL resolves a crossing a few ulps from an input point with that point: the constraint
    // then bends through a vertex off its segment.
    for (auto c = ct_.constraints_begin(); plus_ && c != ct_.constraints_end(); ++c) {
        auto v = ct_.vertices_in_constraint_begin(*c), end = ct_.vertices_in_constraint_end(*c);
        auto last = end;
        const Point &a = (*v)->point(), &b = (*--last)->point();
        const Index source = source_of_constraint(*v, *last);
        for (++v; v != last; ++v) {
            if ((*v)->info().index >= input_points_ ||
                CGAL::orientation(a, b, (*v)->point()) == CGAL::COLLINEAR)
                continue;
            for (Index other : through(*v))
                if (other != source) {
                    out.push_back({std::min(source, other), std::max(source, other), (*v)->point().x(),
                                   (*v)->point().y()});
                    break;
                }
        }
    }
    // A piece of constraint that two input segments share: they overlap.
    for (auto e = ct_.finite_edges_begin(); plus_ && e != ct_.finite_edges_end(); ++e) {
        if (!ct_.is_constrained(*e)) continue;
        const Vertex_handle a = e->first->vertex(CT::cw(e->second)), b = e->first->vertex(CT::ccw(e->second));
        const std::vector<Index> sources = sources_of_edge(a, b);
        if (sources.size() >= 2) out.push_back({sources[0], sources[1], a->point().x(), a->point().y()});
    }
    std::sort(out.begin(), out.end(), [](const Crossing& p, const Crossing& q) {
        return std::tie(p.first, p.second) < std::tie(q.first, q.second);
    });
    return out;
}

std::vector<Index> ConstrainedCore::mark_domain(DomainRule rule, const double* seeds, std::size_t h) {
    std::unique_lock lock(mutex_);
    rule_ = rule;
    hole_seeds_.assign(seeds, seeds + 2 * h);
    return mark_domain_unlocked(rule, seeds, h);
}

std::vector<Index> ConstrainedCore::mark_domain_unlocked(DomainRule rule, const double* seeds,
                                                         std::size_t h) {
    Cdt& tr = tri();
    std::vector<Index> useless;
    if (tr.dimension() < 2) {
        for (std::size_t k = 0; k < h; ++k) useless.push_back(static_cast<Index>(k));
        return useless;
    }
    switch (rule) {
        case DomainRule::hull:
            mark_hull(tr);
            break;
        case DomainRule::enclosed:
            mark_enclosed(tr);
            break;
        case DomainRule::nesting:
            mark_nesting(tr, plus_ ? chain_multiplicity(ct_, segments_)
                             : single_edge_segments_
                                 ? EdgeMultiplicity()
                                 : segment_multiplicity(plain_, segments_, input_vertex_));
            break;
    }
    // Seeds are located first: one that lies in a hole another seed removes is not useless.
    std::vector<Face_handle> start(h);
    for (std::size_t k = 0; k < h; ++k) {
        start[k] = tr.locate(point_at(seeds, k), start[k > 0 ? k - 1 : 0]);
        if (tr.is_infinite(start[k]) || !start[k]->is_in_domain()) useless.push_back(static_cast<Index>(k));
    }
    for (const Face_handle f : start) {
        if (tr.is_infinite(f) || !f->is_in_domain()) continue;
        f->set_in_domain(false);
        flood({f}, [](Face_handle g) {
            if (!g->is_in_domain()) return false;
            g->set_in_domain(false);
            return true;
        });
    }
    return useless;
}

// Pieces of constraint (ends lower first, source): consecutive vertices along each constraint.
void ConstrainedCore::pieces(std::vector<std::tuple<Index, Index, Index>>& out) const {
    if (!plus_) {
        for (const SegmentEnds& s : segments_)
            for (Vertex_handle v = input_vertex_[s.lo], w; v != input_vertex_[s.hi]; v = w) {
                w = next_on_segment(plain_, v, input_vertex_[s.hi]);
                const auto [lo, hi] = ordered(v->info().index, w->info().index);
                out.emplace_back(lo, hi, s.source);
            }
        return;
    }
    // The source is found once per constraint.
    for (auto c = ct_.constraints_begin(); c != ct_.constraints_end(); ++c) {
        auto v = ct_.vertices_in_constraint_begin(*c), end = ct_.vertices_in_constraint_end(*c);
        auto last = end;
        const Index source = source_of_constraint(*v, *--last);
        for (auto w = std::next(v); w != end; ++v, ++w) {
            const auto [lo, hi] = ordered((*v)->info().index, (*w)->info().index);
            out.emplace_back(lo, hi, source);
        }
    }
}

void ConstrainedCore::number_added_points() {
    Cdt& tr = tri();
    for (auto v = tr.finite_vertices_begin(); v != tr.finite_vertices_end(); ++v)
        if (v->info().index < 0) v->info().index = next_index_++;
}

void ConstrainedCore::number_new_points() {
    std::unique_lock lock(mutex_);
    if (plus_) number_added_points();
}

// A piece that overlapping constraints share keeps the lowest source.
CdtPieces ConstrainedCore::constraint_pieces() const {
    std::shared_lock lock(mutex_);
    std::vector<std::tuple<Index, Index, Index>> all;
    pieces(all);
    if (!std::is_sorted(all.begin(), all.end())) std::sort(all.begin(), all.end());
    CdtPieces out;
    out.constraint_edges.reserve(2 * all.size());
    out.constraint_source.reserve(all.size());
    for (std::size_t k = 0; k < all.size(); ++k) {
        const auto [lo, hi, source] = all[k];
        if (k > 0 && std::get<0>(all[k - 1]) == lo && std::get<1>(all[k - 1]) == hi) continue;
        out.constraint_edges.push_back(lo);
        out.constraint_edges.push_back(hi);
        out.constraint_source.push_back(source);
    }
    return out;
}

CdtArrays ConstrainedCore::arrays(const std::function<void()>& poll) {
    std::unique_lock lock(mutex_);
    Cdt& tr = tri();
    CdtArrays out;
    Ticker tick(poll, 1 << 16);
    if (plus_) {  // only the hierarchy's triangulation can have points CGAL added
        number_added_points();
        out.added_points.resize(2 * static_cast<std::size_t>(next_index_ - input_points_));
        for (auto v = tr.finite_vertices_begin(); v != tr.finite_vertices_end(); ++v) {
            tick();
            const Index k = v->info().index - input_points_;
            if (k < 0) continue;
            out.added_points[2 * k] = v->point().x();
            out.added_points[2 * k + 1] = v->point().y();
        }
    }
    number_rows(poll);
    out.simplices.resize(3 * rows_.size());
    std::vector<std::uint8_t> used(static_cast<std::size_t>(next_index_));
    for (std::size_t row = 0; row < rows_.size(); ++row, tick())
        for (int i = 0; i < 3; ++i) {
            const Index v = rows_[row]->vertex(i)->info().index;
            out.simplices[3 * row + i] = v;
            used[v] = 1;
        }
    for (auto v = tr.finite_vertices_begin(); v != tr.finite_vertices_end(); ++v)
        if (v->info().index < input_points_ && !used[v->info().index])
            out.points_outside_domain.push_back(v->info().index);
    std::sort(out.points_outside_domain.begin(), out.points_outside_domain.end());
    return out;
}

void ConstrainedCore::number_rows(const std::function<void()>& poll) {
    Cdt& tr = tri();
    rows_.clear();
    if (tr.dimension() < 2) return;
    rows_.reserve(tr.number_of_faces());
    Ticker tick(poll, 1 << 16);
    for (auto f = tr.all_faces_begin(); f != tr.all_faces_end(); ++f) {
        tick();
        const bool in = !tr.is_infinite(f) && f->is_in_domain();
        f->info().row = in ? static_cast<Index>(rows_.size()) : -1;
        if (in) rows_.push_back(f);
    }
}

CdtFaceArrays ConstrainedCore::face_arrays() const {
    std::shared_lock lock(mutex_);
    const std::size_t rows = rows_.size();
    CdtFaceArrays out;
    out.neighbors.resize(3 * rows);
    out.is_constrained.resize(3 * rows);
    parallel_for(rows, 1 << 15, worker_count(0), [&](std::size_t, std::size_t begin, std::size_t end) {
        for (std::size_t row = begin; row < end; ++row) {
            const Face_handle f = rows_[row];
            for (int i = 0; i < 3; ++i) {
                out.neighbors[3 * row + i] = f->neighbor(i)->info().row;
                out.is_constrained[3 * row + i] = f->is_constrained(i);
            }
        }
    });
    // Regions: connected across unconstrained edges, numbered in row order.
    out.region.assign(rows, -1);
    Index regions = 0;
    std::vector<Index> stack;
    for (std::size_t start = 0; start < rows; ++start) {
        if (out.region[start] >= 0) continue;
        out.region[start] = regions;
        stack.push_back(static_cast<Index>(start));
        while (!stack.empty()) {
            const Index r = stack.back();
            stack.pop_back();
            for (int i = 0; i < 3; ++i) {
                const Index g = out.neighbors[3 * r + i];
                if (g >= 0 && !out.is_constrained[3 * r + i] && out.region[g] < 0) {
                    out.region[g] = regions;
                    stack.push_back(g);
                }
            }
        }
        ++regions;
    }
    return out;
}

void ConstrainedCore::find_simplex(const double* xy, std::size_t n, Index* out) const {
    std::shared_lock lock(mutex_);
    const Cdt& tr = tri();
    if (tr.dimension() < 2) {
        std::fill(out, out + n, Index{-1});
        return;
    }
    Face_handle hint;
    for_each_query(xy, n, [&](std::size_t k) {
        CT::Locate_type lt;
        int li;
        const Face_handle f = tr.locate(point_at(xy, k), lt, li, hint);
        Index row = tr.is_infinite(f) ? -1 : f->info().row;
        if (!tr.is_infinite(f)) hint = f;
        // On an edge or a vertex: any domain triangle there will do.
        if (row < 0 && lt == CT::EDGE) row = f->neighbor(li)->info().row;
        if (row < 0 && lt == CT::VERTEX) {
            auto around = tr.incident_faces(f->vertex(li)), done = around;
            do {
                if (!tr.is_infinite(around)) row = std::max(row, around->info().row);
            } while (++around != done);
        }
        out[k] = row;
    });
}

void ConstrainedCore::interpolate(const double* xy, std::size_t n, const double* values, std::size_t rows,
                                  std::size_t width, double* out, const Index* pick) const {
    std::shared_lock lock(mutex_);
    if (rows < static_cast<std::size_t>(next_index_))
        throw std::invalid_argument("values must have a row per point of the triangulation (" +
                                    std::to_string(next_index_) + "), got " + std::to_string(rows));
    // Query k is point (and out row) pick[k].
    const auto query = [pick](std::size_t k) { return static_cast<std::size_t>(pick[k]); };
    const Cdt& tr = tri();
    if (tr.dimension() < 2) {  // no triangles: nothing to interpolate in
        for (std::size_t k = 0; k < n; ++k)
            std::fill_n(out + width * query(k), width, std::numeric_limits<double>::quiet_NaN());
        return;
    }
    const auto value = [&](Vertex_handle v, std::size_t c) {
        return values[width * static_cast<std::size_t>(v->info().index) + c];
    };
    const auto at = [&](std::size_t q, Face_handle& hint) {
        CT::Locate_type lt;
        int li;
        const Point p = point_at(xy, q);
        const Face_handle f = tr.locate(p, lt, li, hint);
        double* row = out + width * q;
        if (tr.is_infinite(f)) {  // beyond the hull (a hull split point rounded outwards)
            const int i = f->index(tr.infinite_vertex());
            const Vertex_handle a = f->vertex(Cdt::ccw(i)), b = f->vertex(Cdt::cw(i));
            const double dx = b->point().x() - a->point().x(), dy = b->point().y() - a->point().y();
            const double t = std::clamp(
                ((p.x() - a->point().x()) * dx + (p.y() - a->point().y()) * dy) / (dx * dx + dy * dy), 0.0,
                1.0);
            for (std::size_t c = 0; c < width; ++c) row[c] = (1 - t) * value(a, c) + t * value(b, c);
            return;
        }
        hint = f;
        const Point &a = f->vertex(0)->point(), &b = f->vertex(1)->point(), &c = f->vertex(2)->point();
        const double det = (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
        const double wb = ((p.x() - a.x()) * (c.y() - a.y()) - (p.y() - a.y()) * (c.x() - a.x())) / det;
        const double wc = ((b.x() - a.x()) * (p.y() - a.y()) - (b.y() - a.y()) * (p.x() - a.x())) / det;
        const double wa = 1 - wb - wc;
        for (std::size_t col = 0; col < width; ++col)
            row[col] =
                wa * value(f->vertex(0), col) + wb * value(f->vertex(1), col) + wc * value(f->vertex(2), col);
    };
    // In Hilbert order where the walks are long enough for it to pay (a refined square's points
    // in its two input triangles: not), on every core.
    constexpr std::size_t kSortFromFaces = 256, kPerSlice = 1 << 14;
    std::vector<std::uint32_t> order;
    if (n >= kSortQueriesFrom && tr.number_of_faces() >= kSortFromFaces) {
        std::vector<double> picked(2 * n);
        for (std::size_t k = 0; k < n; ++k)
            picked[2 * k] = xy[2 * query(k)], picked[2 * k + 1] = xy[2 * query(k) + 1];
        order = hilbert_order(picked.data(), n);
    }
    Watch watch;
    parallel_for(
        n, kPerSlice, worker_count(0),
        [&](std::size_t, std::size_t begin, std::size_t end) {
            Face_handle hint;
            for (std::size_t k = begin; k < end; ++k) at(query(order.empty() ? k : order[k]), hint);
        },
        watch);
}

}  // namespace pydelaunay
