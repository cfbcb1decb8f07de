#include "pydelaunay/constrained.hpp"

#include <algorithm>
#include <deque>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <tuple>

#include "pydelaunay/insertion.hpp"
#include "pydelaunay/spatial_sort.hpp"

namespace pydelaunay {
namespace {

using CT = ConstrainedTriangulation;
using Face_handle = CT::Face_handle;
using Vertex_handle = CT::Vertex_handle;

std::pair<Index, Index> ordered(Index a, Index b) { return {std::min(a, b), std::max(a, b)}; }

// Visits every face reachable from the start faces without crossing a constrained edge, once
// each: visit(f) returns whether f is to be entered (and marks it).
template <class Enter>
void flood(std::deque<Face_handle> queue, Enter enter) {
    while (!queue.empty()) {
        const Face_handle f = queue.front();
        queue.pop_front();
        for (int i = 0; i < 3; ++i)
            if (!f->is_constrained(i) && enter(f->neighbor(i))) queue.push_back(f->neighbor(i));
    }
}

}  // namespace

ConstrainedCore::ConstrainedCore(const ConstrainedCore& other) {
    std::shared_lock lock(other.mutex_);
    ct_ = other.ct_;
    input_points_ = other.input_points_;
    rule_ = other.rule_;
    hole_seeds_ = other.hole_seeds_;
    next_index_ = other.next_index_;
    segment_of_ends_ = other.segment_of_ends_;
}

void ConstrainedCore::build(const double* xy, std::size_t n, const Index* segments, std::size_t s,
                            Index* vertex_of_point, const Index* sources) {
    if (n > static_cast<std::size_t>(std::numeric_limits<Index>::max()))
        throw std::invalid_argument("points: too many points for int32 indices");
    std::unique_lock lock(mutex_);
    std::vector<Vertex_handle> vertex(n);
    insert_points(ct_, xy, n, 0, vertex_of_point, Progress(),
                  [&](std::size_t i, Vertex_handle v) { vertex[i] = v; });
    input_points_ = next_index_ = static_cast<Index>(n);
    for (std::size_t t = 0; t < s; ++t) {
        const Vertex_handle a = vertex[segments[2 * t]], b = vertex[segments[2 * t + 1]];
        // A repeated segment is inserted once: again, it would cross the crossings of its
        // first copy and add a second, slightly different crossing point.
        if (segment_of_ends_
                .emplace(ordered(a->info().index, b->info().index), sources ? sources[t] : Index(t))
                .second)
            ct_.insert_constraint(a, b);
    }
}

Index ConstrainedCore::source_of_constraint(Vertex_handle front, Vertex_handle back) const {
    return segment_of_ends_.at(ordered(front->info().index, back->info().index));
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
    // A vertex that no input point made was made where constraints cross.
    for (auto it = ct_.finite_vertices_begin(); it != ct_.finite_vertices_end(); ++it) {
        const Vertex_handle v = it;
        if (v->info().index >= 0 && v->info().index < input_points_) continue;
        std::vector<Index> through;
        auto e = ct_.incident_edges(v), done = e;
        do {
            if (!ct_.is_infinite(e) && ct_.is_constrained(*e)) {
                const Vertex_handle w = e->first->vertex(CT::ccw(e->second)) == v
                                            ? e->first->vertex(CT::cw(e->second))
                                            : e->first->vertex(CT::ccw(e->second));
                for (Index t : sources_of_edge(v, w)) through.push_back(t);
            }
        } while (++e != done);
        std::sort(through.begin(), through.end());
        through.erase(std::unique(through.begin(), through.end()), through.end());
        if (through.size() >= 2) out.push_back({through[0], through[1], v->point().x(), v->point().y()});
    }
    // A piece of constraint that two input segments share: they overlap.
    for (auto e = ct_.finite_edges_begin(); e != ct_.finite_edges_end(); ++e) {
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
    std::vector<Index> useless;
    if (ct_.dimension() < 2) {
        for (std::size_t k = 0; k < h; ++k) useless.push_back(static_cast<Index>(k));
        return useless;
    }
    for (auto f = ct_.all_faces_begin(); f != ct_.all_faces_end(); ++f) f->set_in_domain(false);
    std::deque<Face_handle> outside{ct_.infinite_face()};
    switch (rule) {
        case DomainRule::hull:
            for (auto f = ct_.finite_faces_begin(); f != ct_.finite_faces_end(); ++f) f->set_in_domain(true);
            break;
        case DomainRule::enclosed: {
            // Temporarily "in domain" means "reached from outside"; flipped below.
            ct_.infinite_face()->set_in_domain(true);
            auto around = ct_.incident_faces(ct_.infinite_vertex()), done = around;
            do {
                around->set_in_domain(true);
                outside.push_back(around);
            } while (++around != done);
            flood(outside, [](Face_handle f) {
                if (f->is_in_domain()) return false;
                f->set_in_domain(true);
                return true;
            });
            for (auto f = ct_.all_faces_begin(); f != ct_.all_faces_end(); ++f)
                f->set_in_domain(!f->is_in_domain() && !ct_.is_infinite(f));
            break;
        }
        case DomainRule::nesting: {
            // Nesting levels by breadth-first search from the outside, in the faces' row slot.
            for (auto f = ct_.all_faces_begin(); f != ct_.all_faces_end(); ++f) f->info().row = -1;
            std::deque<Face_handle> level{ct_.infinite_face()};
            ct_.infinite_face()->info().row = 0;
            while (!level.empty()) {
                std::deque<Face_handle> next;
                const Index depth = level.front()->info().row;
                std::deque<Face_handle> queue = level;
                while (!queue.empty()) {
                    const Face_handle f = queue.front();
                    queue.pop_front();
                    for (int i = 0; i < 3; ++i) {
                        const Face_handle g = f->neighbor(i);
                        if (g->info().row != -1) continue;
                        if (f->is_constrained(i)) {
                            next.push_back(g);
                        } else {
                            g->info().row = depth;
                            queue.push_back(g);
                        }
                    }
                }
                level.clear();
                for (const Face_handle g : next)
                    if (g->info().row == -1) {
                        g->info().row = depth + 1;
                        level.push_back(g);
                    }
            }
            for (auto f = ct_.finite_faces_begin(); f != ct_.finite_faces_end(); ++f)
                f->set_in_domain(f->info().row % 2 == 1);
            break;
        }
    }
    // Seeds are located first: one that lies in a hole another seed removes is not useless.
    std::vector<Face_handle> start(h);
    for (std::size_t k = 0; k < h; ++k) {
        start[k] = ct_.locate(point_at(seeds, k), start[k > 0 ? k - 1 : 0]);
        if (ct_.is_infinite(start[k]) || !start[k]->is_in_domain()) useless.push_back(static_cast<Index>(k));
    }
    for (const Face_handle f : start) {
        if (ct_.is_infinite(f) || !f->is_in_domain()) continue;
        f->set_in_domain(false);
        flood({f}, [](Face_handle g) {
            if (!g->is_in_domain()) return false;
            g->set_in_domain(false);
            return true;
        });
    }
    return useless;
}

void ConstrainedCore::number_added_points() {
    for (auto v = ct_.finite_vertices_begin(); v != ct_.finite_vertices_end(); ++v)
        if (v->info().index < 0) v->info().index = next_index_++;
}

CdtArrays ConstrainedCore::arrays() {
    std::unique_lock lock(mutex_);
    number_added_points();
    CdtArrays out;
    out.added_points.resize(2 * static_cast<std::size_t>(next_index_ - input_points_));
    for (auto v = ct_.finite_vertices_begin(); v != ct_.finite_vertices_end(); ++v) {
        const Index k = v->info().index - input_points_;
        if (k < 0) continue;
        out.added_points[2 * k] = v->point().x();
        out.added_points[2 * k + 1] = v->point().y();
    }
    // Pieces of constraint: consecutive vertices along each input constraint, whose source is
    // found once per constraint; a piece that overlapping constraints share keeps the lowest.
    std::vector<std::tuple<Index, Index, Index>> pieces;
    for (auto c = ct_.constraints_begin(); c != ct_.constraints_end(); ++c) {
        auto v = ct_.vertices_in_constraint_begin(*c), end = ct_.vertices_in_constraint_end(*c);
        auto last = end;
        const Index source = source_of_constraint(*v, *--last);
        for (auto w = std::next(v); w != end; ++v, ++w) {
            const auto [lo, hi] = ordered((*v)->info().index, (*w)->info().index);
            pieces.emplace_back(lo, hi, source);
        }
    }
    std::sort(pieces.begin(), pieces.end());
    for (std::size_t k = 0; k < pieces.size(); ++k) {
        const auto [lo, hi, source] = pieces[k];
        if (k > 0 && std::get<0>(pieces[k - 1]) == lo && std::get<1>(pieces[k - 1]) == hi) continue;
        out.constraint_edges.push_back(lo);
        out.constraint_edges.push_back(hi);
        out.constraint_source.push_back(source);
    }
    if (ct_.dimension() < 2) return out;

    Index rows = 0;
    for (auto f = ct_.all_faces_begin(); f != ct_.all_faces_end(); ++f)
        f->info().row = !ct_.is_infinite(f) && f->is_in_domain() ? rows++ : -1;
    out.simplices.resize(3 * static_cast<std::size_t>(rows));
    out.neighbors.resize(3 * static_cast<std::size_t>(rows));
    out.is_constrained.resize(3 * static_cast<std::size_t>(rows));
    for (auto f = ct_.finite_faces_begin(); f != ct_.finite_faces_end(); ++f) {
        const Index row = f->info().row;
        if (row < 0) continue;
        for (int i = 0; i < 3; ++i) {
            out.simplices[3 * row + i] = f->vertex(i)->info().index;
            out.neighbors[3 * row + i] = f->neighbor(i)->info().row;
            out.is_constrained[3 * row + i] = f->is_constrained(i);
        }
    }
    // Regions: connected across unconstrained edges, numbered in row order.
    out.region.assign(static_cast<std::size_t>(rows), -1);
    Index regions = 0;
    std::vector<Index> stack;
    for (Index start = 0; start < rows; ++start) {
        if (out.region[start] >= 0) continue;
        out.region[start] = regions;
        stack.push_back(start);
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
    if (ct_.dimension() < 2) {
        std::fill(out, out + n, Index{-1});
        return;
    }
    Face_handle hint;
    for_each_query(xy, n, [&](std::size_t k) {
        CT::Locate_type lt;
        int li;
        const Face_handle f = ct_.locate(point_at(xy, k), lt, li, hint);
        Index row = ct_.is_infinite(f) ? -1 : f->info().row;
        if (!ct_.is_infinite(f)) hint = f;
        // On an edge or a vertex: any domain triangle there will do.
        if (row < 0 && lt == CT::EDGE) row = f->neighbor(li)->info().row;
        if (row < 0 && lt == CT::VERTEX) {
            auto around = ct_.incident_faces(f->vertex(li)), done = around;
            do {
                if (!ct_.is_infinite(around)) row = std::max(row, around->info().row);
            } while (++around != done);
        }
        out[k] = row;
    });
}

}  // namespace pydelaunay
