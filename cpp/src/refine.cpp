// Refinement and conforming of the constrained triangulation: CGAL's Mesh_2 package.
// First, compiled as in every other file (CGAL's assertions off): the triangulation. It also
// includes what Mesh_2's headers forget.
#include "pydelaunay/constrained.hpp"
// Then CGAL's assertions on, for the mesher's own templates only (see the header).
#include "pydelaunay/mesher_assertions.hpp"
//
#include <CGAL/Delaunay_mesh_size_criteria_2.h>
#include <CGAL/Delaunay_mesher_2.h>
#include <CGAL/Triangulation_conformer_2.h>
#include <CGAL/lloyd_optimize_mesh_2.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <memory>
#include <mutex>
#include <set>
#include <vector>

#include "pydelaunay/spatial_sort.hpp"

namespace pydelaunay {
namespace {

using Face_handle = ConstrainedTriangulation::Face_handle;
using Vertex_handle = ConstrainedTriangulation::Vertex_handle;

// CGAL's angle-and-edge-length criteria with an area bound on top: a triangle larger than
// max_area is as bad as one with too long an edge.
class Criteria : public CGAL::Delaunay_mesh_size_criteria_2<ConstrainedTriangulation> {
    using Base = CGAL::Delaunay_mesh_size_criteria_2<ConstrainedTriangulation>;

  public:
    Criteria(double min_angle_degrees, double max_edge, double max_area)
        : CGAL::Delaunay_mesh_criteria_2<ConstrainedTriangulation>(sine_squared(min_angle_degrees)),
          Base(sine_squared(min_angle_degrees), max_edge),
          max_area_(max_area) {}

    class Is_bad : public Base::Is_bad {
      public:
        Is_bad(double b, double max_edge, double max_area, const Kernel& k)
            : Base::Is_bad(b, max_edge, k), max_area_(max_area) {}
        using Base::Is_bad::operator();
        CGAL::Mesh_2::Face_badness operator()(const ConstrainedTriangulation::Face_handle& f,
                                              Quality& q) const {
            const CGAL::Mesh_2::Face_badness badness = Base::Is_bad::operator()(f, q);
            if (max_area_ <= 0 || badness == CGAL::Mesh_2::IMPERATIVELY_BAD) return badness;
            const double area =
                std::abs(CGAL::area(f->vertex(0)->point(), f->vertex(1)->point(), f->vertex(2)->point()));
            if (area <= max_area_) return badness;
            q.second = std::max(q.second, area / max_area_);  // "size" above 1: split it first
            q.first = 1;
            return CGAL::Mesh_2::IMPERATIVELY_BAD;
        }

      private:
        double max_area_;
    };

    Is_bad is_bad_object() const { return Is_bad(this->bound(), this->size_bound(), max_area_, Kernel()); }

  private:
    static double sine_squared(double degrees) {
        const double s = std::sin(degrees * M_PI / 180.0);
        return s * s;
    }
    double max_area_;
};

}  // namespace

std::vector<Point> ConstrainedCore::domain_seeds() const {
    std::vector<Point> seeds;
    std::set<Face_handle> seen;
    for (auto f = ct_.finite_faces_begin(); f != ct_.finite_faces_end(); ++f) {
        if (!f->is_in_domain() || seen.count(f)) continue;
        seeds.push_back(CGAL::centroid(f->vertex(0)->point(), f->vertex(1)->point(), f->vertex(2)->point()));
        std::vector<Face_handle> stack{f};
        seen.insert(f);
        while (!stack.empty()) {
            const Face_handle g = stack.back();
            stack.pop_back();
            for (int i = 0; i < 3; ++i) {
                const Face_handle h = g->neighbor(i);
                if (!g->is_constrained(i) && h->is_in_domain() && seen.insert(h).second) stack.push_back(h);
            }
        }
    }
    return seeds;
}

// The course's "recurse with midpoint": split each constrained edge that is not locally
// Delaunay (or Gabriel) at its midpoint, forced onto the edge as CGAL's mesher does, and check
// the pieces and the edges around the new vertex again. (CGAL 5.5's make_conforming_*_2 crash
// on rounded crossing points and near-degenerate gaps.) Stops at max_points, or where doubles
// cannot split an edge any further.
bool ConstrainedCore::make_conforming(bool gabriel, std::size_t max_points) {
    std::unique_lock lock(mutex_);
    promote();
    if (ct_.dimension() < 2) return true;  // collinear input: nothing to conform
    using CT = ConstrainedTriangulation;
    std::deque<std::pair<Vertex_handle, Vertex_handle>> queue;
    for (auto e = ct_.finite_edges_begin(); e != ct_.finite_edges_end(); ++e)
        if (ct_.is_constrained(*e))
            queue.emplace_back(e->first->vertex(CT::cw(e->second)), e->first->vertex(CT::ccw(e->second)));
    const auto conforms = [&](Face_handle f, int i) {
        const Point &a = f->vertex(CT::cw(i))->point(), &b = f->vertex(CT::ccw(i))->point();
        for (const auto& [g, j] : {std::pair{f, i}, std::pair{f->neighbor(i), ct_.mirror_index(f, i)}}) {
            if (ct_.is_infinite(g->vertex(j))) continue;
            const Point& p = g->vertex(j)->point();
            if (gabriel ? CGAL::angle(a, p, b) == CGAL::OBTUSE
                        : ct_.side_of_oriented_circle(g->neighbor(j), p, false) == CGAL::ON_POSITIVE_SIDE)
                return false;
        }
        return true;
    };
    // A rounded midpoint is put on the edge although it may lie a little beside it: only where
    // the four triangles that makes are all counter-clockwise (and, on the hull, it does not
    // dent the hull), or a sliver beside the edge would be inverted.
    const auto splits_cleanly = [&](Face_handle f, int i, const Point& m) {
        const Point &a = f->vertex(CT::ccw(i))->point(), &b = f->vertex(CT::cw(i))->point();
        const Face_handle g = f->neighbor(i);
        const int j = ct_.mirror_index(f, i);
        const auto left = [](const Point& p, const Point& q, const Point& r) {
            return CGAL::orientation(p, q, r) == CGAL::LEFT_TURN;
        };
        for (const auto& [h, k] : {std::pair{f, i}, std::pair{g, j}}) {
            const Point* apex = ct_.is_infinite(h->vertex(k)) ? nullptr : &h->vertex(k)->point();
            const Point &p = h == f ? a : b, &q = h == f ? b : a;  // the edge as h sees it
            // On the hull, the triangulation lies left of q to p: m must not be there.
            if (apex ? !(left(*apex, p, m) && left(*apex, m, q)) : left(q, p, m)) return false;
        }
        return true;
    };
    bool complete = true;
    while (!queue.empty()) {
        const auto [a, b] = queue.front();
        queue.pop_front();
        Face_handle f;
        int i;
        if (!ct_.is_edge(a, b, f, i) || !f->is_constrained(i) || conforms(f, i)) continue;
        const Point m = CGAL::midpoint(a->point(), b->point());
        // A midpoint on an existing vertex (the edge is a piece bent by a rounded crossing) or
        // at an end point (doubles ran out) cannot split it.
        CT::Locate_type lt;
        int li;
        ct_.locate(m, lt, li, f);
        if (ct_.number_of_vertices() >= max_points || lt == CT::VERTEX || !splits_cleanly(f, i, m)) {
            complete = false;
            continue;
        }
        const Vertex_handle v = ct_.insert(m, CT::EDGE, f, i);
        auto around = ct_.incident_faces(v), done = around;
        do {
            for (int k = 0; k < 3; ++k)
                if (around->is_constrained(k) && !ct_.is_infinite(around, k))
                    queue.emplace_back(around->vertex(CT::cw(k)), around->vertex(CT::ccw(k)));
        } while (++around != done);
    }
    // A split point forced onto its edge a rounding error beside it can leave a free edge that
    // the flips after its insertion do not reach: a last Lawson pass (flips never remove faces,
    // so the sweep can go on where it is).
    for (int sweep = 0, flipped = 1; flipped && sweep < 64; ++sweep) {
        flipped = 0;
        for (auto f = ct_.finite_faces_begin(); f != ct_.finite_faces_end(); ++f)
            for (int i = 0; i < 3; ++i)
                if (ct_.is_flipable(f, i)) {
                    ct_.propagating_flip(f, i);
                    flipped = 1;
                }
    }
    return complete;
}

// Mesh_2 takes what the outside reaches without crossing a constraint as outside the domain,
// and must not insert points beyond the hull: constrain the hull edges, as Triangle's -c does.
// Their pieces have source -1.
void ConstrainedCore::constrain_hull() {
    std::vector<std::pair<Vertex_handle, Vertex_handle>> hull;
    auto f = ct_.incident_faces(ct_.infinite_vertex()), done = f;
    do {
        const int i = f->index(ct_.infinite_vertex());
        if (!f->is_constrained(i))
            hull.emplace_back(f->vertex(ConstrainedTriangulation::ccw(i)),
                              f->vertex(ConstrainedTriangulation::cw(i)));
    } while (++f != done);
    for (const auto& [a, b] : hull) {
        const auto [lo, hi] = std::minmax(a->info().index, b->info().index);
        segments_.push_back({lo, hi, Index{-1}});
        ct_.insert_constraint(a, b);
    }
    std::stable_sort(segments_.begin(), segments_.end(), [](const SegmentEnds& p, const SegmentEnds& q) {
        return std::pair{p.lo, p.hi} < std::pair{q.lo, q.hi};
    });
    mark_domain_again();
}

// Rows of a triangular lattice over the domain's bounding box, kept where they fall in the
// domain and at least half a spacing from its constrained edges, inserted in Hilbert order.
void ConstrainedCore::seed_lattice(double spacing, std::size_t max_points) {
    double xmin = HUGE_VAL, ymin = HUGE_VAL, xmax = -HUGE_VAL, ymax = -HUGE_VAL;
    for (auto f = ct_.finite_faces_begin(); f != ct_.finite_faces_end(); ++f) {
        if (!f->is_in_domain()) continue;
        for (int i = 0; i < 3; ++i) {
            const Point& p = f->vertex(i)->point();
            xmin = std::min(xmin, p.x()), xmax = std::max(xmax, p.x());
            ymin = std::min(ymin, p.y()), ymax = std::max(ymax, p.y());
        }
    }
    const double row_height = spacing * std::sqrt(3.0) / 2, clearance = 0.25 * spacing * spacing;
    // Not beyond the point budget: then the mesher alone refines, up to the budget.
    const double lattice_points = (xmax - xmin) / spacing * (ymax - ymin) / row_height;
    if (!(xmax > xmin) || lattice_points + ct_.number_of_vertices() > static_cast<double>(max_points)) return;
    std::vector<double> xy;
    Face_handle hint;
    for (std::size_t row = 0; ymin + row * row_height < ymax; ++row) {
        const double y = ymin + (row + 0.5) * row_height;
        for (double x = xmin + (row % 2 ? 0.5 : 0.0) * spacing + 0.25 * spacing; x < xmax; x += spacing) {
            const Point p(x, y);
            const Face_handle f = ct_.locate(p, hint);
            if (ct_.is_infinite(f)) continue;
            hint = f;
            if (!f->is_in_domain()) continue;
            bool clear = true;
            for (int i = 0; i < 3 && clear; ++i)
                clear = !f->is_constrained(i) || CGAL::squared_distance(p, ct_.segment(f, i)) >= clearance;
            if (!clear) continue;
            xy.push_back(x);
            xy.push_back(y);
        }
    }
    // Each point goes into a face of the domain, and flips never cross a constraint: the faces
    // around it lie in its region, which is in the domain, and no other face changes. So they
    // are marked here rather than by marking the whole domain again. (A point on a vertex adds
    // none: that vertex may be on the boundary.)
    hint = Face_handle();
    for (std::uint32_t k : hilbert_order(xy.data(), xy.size() / 2)) {
        const std::size_t before = ct_.number_of_vertices();
        const Vertex_handle v = ct_.insert(point_at(xy.data(), k), hint);
        hint = v->face();
        if (ct_.number_of_vertices() == before) continue;
        auto f = ct_.incident_faces(v), done = f;
        do f->set_in_domain(true);
        while (++f != done);
    }
}

RefineResult ConstrainedCore::refine(double min_angle, double max_area, double max_edge,
                                     std::size_t max_points, int lloyd_iterations, std::size_t max_steps) {
    std::unique_lock lock(mutex_);
    promote();
    if (ct_.dimension() < 2) return {};  // no triangles to refine
    if (rule_ == DomainRule::hull) constrain_hull();
    // Equilateral triangles of side s have area s^2 sqrt(3) / 4; a margin keeps the lattice's
    // triangles inside the bounds.
    double spacing = max_edge > 0 ? max_edge : HUGE_VAL;
    if (max_area > 0) spacing = std::min(spacing, std::sqrt(4 * max_area / std::sqrt(3.0)));
    if (spacing < HUGE_VAL) seed_lattice(0.9 * spacing, max_points);
    const Criteria criteria(min_angle, max_edge, max_area);
    CGAL::Delaunay_mesher_2<ConstrainedTriangulation, Criteria> mesher(ct_, criteria);
    mesher.init(/*domain_specified=*/true);
    // Mesher's own refine_mesh() is this loop without the budgets. One step is one element
    // (an encroached edge or a bad face); near a point closer to an edge than floating point
    // can split, steps may add no point, so they have a budget of their own.
    if (max_steps == 0) max_steps = 8 * max_points + 1000;
    std::size_t step = 0;
    try {
        for (; !mesher.is_refinement_done() && ct_.number_of_vertices() < max_points && step < max_steps;
             ++step)
            mesher.try_one_step_refine_mesh();
    } catch (const CGAL::Failure_exception& failure) {
        // CGAL 5.5's mesher fails assertions next to angles near 1e-200 radians, sometimes
        // before it changes anything (the mesh so far is then the result), sometimes after
        // (the caller can replay the refinement up to the step before).
        bool valid = false;
        try {
            valid = ct_.is_valid();
        } catch (const CGAL::Failure_exception&) {
        }
        if (!valid) {
            ct_.clear();
            return {false, failure.what(), static_cast<long long>(step)};
        }
        mark_domain_again();
        return {false, failure.what()};
    }
    const bool done = mesher.is_refinement_done();
    if (lloyd_iterations > 0) {
        // Lloyd re-marks the domain after each move, from seeds: give it a point inside each
        // region of the domain as it stands (constrained vertices do not move, so each point
        // stays in its region).
        const std::vector<Point> seeds = domain_seeds();
        CGAL::lloyd_optimize_mesh_2(ct_, CGAL::parameters::max_iteration_number = lloyd_iterations,
                                    CGAL::parameters::seeds_begin = seeds.begin(),
                                    CGAL::parameters::seeds_end = seeds.end(), CGAL::parameters::mark = true);
    }
    return {done && step < max_steps, {}};
}

std::unique_ptr<ConstrainedCore> refined_copy(const ConstrainedCore& base, double min_angle, double max_area,
                                              double max_edge, std::size_t max_points, int lloyd_iterations,
                                              RefineResult& result) {
    auto core = std::make_unique<ConstrainedCore>(base);
    result = core->refine(min_angle, max_area, max_edge, max_points, lloyd_iterations);
    if (result.broken_at < 0) return core;
    result.refinement_complete = false;
    core = std::make_unique<ConstrainedCore>(base);
    const auto steps = static_cast<std::size_t>(result.broken_at);
    if (steps > 0 && core->refine(min_angle, max_area, max_edge, max_points, 0, steps).broken_at < 0)
        return core;
    return std::make_unique<ConstrainedCore>(base);
}

}  // namespace pydelaunay
