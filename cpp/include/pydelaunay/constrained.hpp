// The constrained Delaunay triangulation core: CGAL's Constrained_Delaunay_triangulation_2 with
// the face and vertex bases Mesh_2 needs, and its Constrained_triangulation_plus_2 when
// constraints cross or the mesh is refined.
#pragma once

// CGAL 5.5's Mesh_2 headers (Constrained_voronoi_diagram_2.h) use its macros without it.
#include <CGAL/triangulation_assertions.h>
//
#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Constrained_triangulation_plus_2.h>
#include <CGAL/Delaunay_mesh_face_base_2.h>
#include <CGAL/Delaunay_mesh_vertex_base_2.h>
#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <shared_mutex>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "pydelaunay/constrained_pipeline.hpp"
#include "pydelaunay/exact.hpp"
#include "pydelaunay/insertion.hpp"
#include "pydelaunay/kernel.hpp"
#include "pydelaunay/parallel.hpp"

namespace CGAL {

// Where constraints cross, CGAL's triangulation with exact predicates computes the crossing in
// doubles (3.0000000000000004 for 3.0) and snaps it to an end point within 4 ulps. This
// computes it exactly and rounds it to the nearest double instead: a crossing that is a double
// is that double, and any other is as close as doubles allow. The snapping is CGAL's.
template <>
inline bool intersection<Epick>(const Epick&, const Epick::Point_2& pa, const Epick::Point_2& pb,
                                const Epick::Point_2& pc, const Epick::Point_2& pd, Epick::Point_2& pi,
                                Exact_predicates_tag) {
    using Q = pydelaunay::Rational;
    const Q ax(pa.x()), ay(pa.y()), bx(pb.x()), by(pb.y()), cx(pc.x()), cy(pc.y()), dx(pd.x()), dy(pd.y());
    const Q denominator = (bx - ax) * (dy - cy) - (by - ay) * (dx - cx);
    if (CGAL::sign(denominator) == ZERO) return false;  // parallel
    const Q t = ((cx - ax) * (dy - cy) - (cy - ay) * (dx - cx)) / denominator;
    const Q u = ((cx - ax) * (by - ay) - (cy - ay) * (bx - ax)) / denominator;
    // Pieces of earlier rounded crossings may cross in the triangulation and not exactly:
    // then, as with CGAL's own, no point and the nearest end.
    if (t < 0 || t > 1 || u < 0 || u > 1) return false;
    pi = Epick::Point_2(pydelaunay::nearest_double(ax + t * (bx - ax)),
                        pydelaunay::nearest_double(ay + t * (by - ay)));
    if (pi == pa || pi == pb || pi == pc || pi == pd) return true;
    auto box = pi.bbox();
    box.dilate(4);
    for (const Epick::Point_2* end : {&pa, &pb, &pc, &pd})
        if (do_overlap(box, end->bbox())) pi = *end;
    return true;
}

}  // namespace CGAL

namespace pydelaunay {

// A face base whose index() checks, in every build, that it is asked about one of the face's
// own vertices or neighbours, as CGAL's does only with assertions on. CGAL 5.5's mesher breaks
// the triangulation next to angles near 1e-200 radians, and this check is where that surfaces
// (as CGAL's assertion v == V[2], a CGAL::Failure_exception that refine() catches); unchecked,
// the mesher goes on on a broken triangulation and crashes. Part of the type, so compiled the
// same in every file (see mesher_assertions.hpp).
template <class Fb>
class CheckedFaceBase : public Fb {
  public:
    using Vertex_handle = typename Fb::Vertex_handle;
    using Face_handle = typename Fb::Face_handle;
    template <class Tds2>
    struct Rebind_TDS {
        using Other = CheckedFaceBase<typename Fb::template Rebind_TDS<Tds2>::Other>;
    };
    using Fb::Fb;

    int index(Vertex_handle v) const {
        if (v == this->vertex(0)) return 0;
        if (v == this->vertex(1)) return 1;
        if (v != this->vertex(2)) fail("v == V[2]");
        return 2;
    }
    int index(Face_handle n) const {
        if (n == this->neighbor(0)) return 0;
        if (n == this->neighbor(1)) return 1;
        if (n != this->neighbor(2)) fail("n == N[2]");
        return 2;
    }

  private:
    [[noreturn, gnu::cold, gnu::noinline]] static void fail(const char* expression) {
        CGAL::assertion_fail(expression, __FILE__, __LINE__, "not a vertex or neighbour of this face");
    }
};

using CdtVertexBase = CGAL::Triangulation_vertex_base_with_info_2<VertexIndex, Kernel,
                                                                  CGAL::Delaunay_mesh_vertex_base_2<Kernel>>;
// is_in_domain() (from Mesh_2's face base) marks the faces of the domain; FaceRow their rows.
using CdtFaceBase = CheckedFaceBase<CGAL::Delaunay_mesh_face_base_2<
    Kernel, CGAL::Triangulation_face_base_with_info_2<
                FaceRow, Kernel, CGAL::Constrained_Delaunay_triangulation_face_base_2<Kernel>>>>;
using CdtTds = CGAL::Triangulation_data_structure_2<CdtVertexBase, CdtFaceBase>;
using Cdt = CGAL::Constrained_Delaunay_triangulation_2<Kernel, CdtTds, CGAL::Exact_predicates_tag>;
// With the constraint hierarchy: which input constraint each piece belongs to.
class ConstrainedTriangulation : public CGAL::Constrained_triangulation_plus_2<Cdt> {
    using Base = CGAL::Constrained_triangulation_plus_2<Cdt>;

  public:
    using Base::Base;

    // One constraint through the chain of existing vertices (snap rounding's chain of a
    // segment): as insert_constraint(first, last) for points, without locating each again.
    void insert_chain(const std::vector<Vertex_handle>& chain) {
        if (chain.size() < 2) return;
        const Constraint_id id = hierarchy.insert_constraint(chain[0], chain[1]);
        insert_subconstraint(chain[0], chain[1]);
        for (std::size_t j = 1; j + 1 < chain.size(); ++j) {
            hierarchy.append_constraint(id, chain[j], chain[j + 1]);
            insert_subconstraint(chain[j], chain[j + 1]);
        }
    }
};

// Calls visit(f, e, w) for each constrained edge (f, e) at v, w its far end, counter-clockwise
// from some face, until visit returns false. Each face around v is asked for its edge from v to
// its next vertex counter-clockwise: the faces' own flags, one per edge (an edge circulator took
// a tenth of the refinement). For a Cdt or its hierarchy (ConstrainedTriangulation).
template <class Triangulation, class Visit>
void for_constrained_edges(const Triangulation& t, typename Triangulation::Vertex_handle v, Visit visit) {
    auto f = t.incident_faces(v), done = f;
    if (f == nullptr) return;
    do {
        const int i = f->index(v), e = Triangulation::cw(i);
        if (f->is_constrained(e) &&
            !visit(typename Triangulation::Face_handle(f), e, f->vertex(Triangulation::ccw(i))))
            return;
    } while (++f != done);
}

// Visits every face reachable from the start faces without crossing a constrained edge, once
// each: enter(f) returns whether f is to be entered (and marks it).
template <class Enter>
void flood(std::deque<ConstrainedTriangulation::Face_handle> queue, Enter enter) {
    while (!queue.empty()) {
        const auto f = queue.front();
        queue.pop_front();
        for (int i = 0; i < 3; ++i)
            if (!f->is_constrained(i) && enter(f->neighbor(i))) queue.push_back(f->neighbor(i));
    }
}

// A constrained triangulation that notes whether a constraint crossed another: CGAL may
// resolve a crossing with an existing vertex near it, so counting vertices is not enough.
class PlainCdt : public Cdt {
  public:
    bool crossed() const { return crossed_; }
    void clear_crossed() { crossed_ = false; }

  protected:
    Vertex_handle intersect(Face_handle f, int i, Vertex_handle vaa, Vertex_handle vbb) override {
        crossed_ = true;
        return Cdt::intersect(f, i, vaa, vbb);
    }

  private:
    bool crossed_ = false;
};
// Points go in as into a Delaunay triangulation on the same data structure (its insertion is
// faster than the constrained one's flips, and its predicates are FilteredKernel's), whose
// data structure is then swapped into the constrained one.
using CdtDelaunay = CGAL::Delaunay_triangulation_2<FilteredKernel, CdtTds>;
using CdtBase = CGAL::Triangulation_2<Kernel, CdtTds>;

// Two input segments that cross or overlap; `at` is a crossing point (or one end of the overlap).
struct Crossing {
    Index first, second;
    double x, y;
};

// x as Python's repr() prints it (for messages that name input values).
std::string python_repr(double x);

// What ConstrainedCore::refine is asked for: the smallest angle in degrees; where positive,
// bounds on areas and edge lengths, and an area field's; at most max_points points in all (and, when
// refuse_beyond_budget, no refinement at all if the bounds need more); then lloyd_iterations of
// Lloyd smoothing. At most max_steps mesher steps (0: a bound from the points added).
struct RefineParameters {
    double min_angle = 20.0, max_area = 0.0, max_edge = 0.0;
    const AreaField* area_field = nullptr;  // where set, also its bounds (it outlives refine)
    std::size_t max_points = 0;
    bool refuse_beyond_budget = false;
    int lloyd_iterations = 0;
    std::size_t max_steps = 0;
    // Refine the domain scaled by a power of two to coordinates near 1 (exactly), then scale back.
    bool normalize = true;
};

// Called every few milliseconds of refinement with the mesh's number of points and the estimate
// of its final size; it may throw to stop (a Ctrl-C).
using RefinePoll = std::function<void(std::size_t points, std::size_t estimate)>;

struct RefineResult {
    bool refinement_complete = true;  // every criterion met (false: a budget ran out, or a failure)
    std::string failure;              // CGAL's message where the mesher failed an assertion, else empty
    // The step at which the failure left the triangulation invalid (it is then cleared), or -1.
    long long broken_at = -1;
    bool stalled = false;         // stopped by the step bound: steps that added no point
    bool beyond_budget = false;   // refused: the estimate is beyond max_points (nothing done)
    bool unscalable = false;      // scaled back, the mesh broke (added points fell among subnormals)
    double estimated_points = 0;  // the bounds' estimate of the final number of points
    // Where min_angle alone asks for more than the size bounds (constrained edges close to each
    // other, at the input's scale), else empty.
    std::string estimate_reason;
    bool estimate_by_field = false;  // the area field asks for more than max_area and max_edge
};

class AreaFieldIndex;
struct Box;
struct LatticeTile;

// An input segment by its end points (vertex indices, lower first) and the source it reports;
// count: how many input segments have these ends (the nesting domain crosses each).
struct SegmentEnds {
    Index lo, hi, source;
    Index count = 1;
};

class ConstrainedCore {
  public:
    ConstrainedCore() = default;
    ConstrainedCore(const ConstrainedCore& other);
    ConstrainedCore& operator=(const ConstrainedCore&) = delete;

    // Inserts the n points and the s segments (pairs of indices into the points, already
    // checked). vertex_of_point as for DelaunayCore. Segment t is reported as the source of
    // its pieces as sources[t], or t when sources is null.
    // progress, when set, is called with the points and segments inserted so far, every few
    // milliseconds; it may throw to stop (the core must then be discarded).
    void build(const double* xy, std::size_t n, const Index* segments, std::size_t s, Index* vertex_of_point,
               const Index* sources = nullptr, const Progress& progress = {});

    // Pairs of segments that cross or overlap (distinct segments only), lowest first.
    std::vector<Crossing> crossings() const;

    // Marks the domain; the hole seeds' regions are removed from it. Returns the seeds that
    // fell outside the domain as it stood (they removed nothing).
    std::vector<Index> mark_domain(DomainRule rule, const double* seeds, std::size_t h);

    // Gives the points CGAL added their indices, numbers the domain's faces, writes their
    // vertices. The rest waits until asked for: face_arrays() and constraint_pieces(), both
    // in the rows of the last arrays().
    CdtArrays arrays(const std::function<void()>& poll = {});  // poll: as refine's, may throw
    CdtFaceArrays face_arrays() const;
    // Pieces of constraint: consecutive vertices along each constraint, ends lower first.
    CdtPieces constraint_pieces() const;

    Index number_of_points() const { return next_index_; }
    // Gives the points CGAL has added so far their indices (arrays() numbers the rest).
    void number_new_points();

    // Row of a domain triangle containing each query point, -1 outside the domain.
    void find_simplex(const double* xy, std::size_t n, Index* out) const;
    // As CdtQueries::interpolate.
    void interpolate(const double* xy, std::size_t n, const double* values, std::size_t rows,
                     std::size_t width, double* out, const Index* pick) const;

    // Splits constrained edges until they are Delaunay (gabriel = false) or Gabriel edges, up
    // to max_points points. Returns whether every constrained edge conforms.
    bool make_conforming(bool gabriel, std::size_t max_points);

    // Refines the domain with CGAL's Delaunay_mesher_2 (RefineParameters says to what). With a
    // size bound, the domain is first seeded with a triangular lattice just inside the bound (or
    // as fine as the point budget allows), so the mesher only has to repair what the lattice
    // leaves near the boundary.
    RefineResult refine(const RefineParameters& parameters, const RefinePoll& poll = {});
    // CGAL's validity check (structure, counter-clockwise faces), and every point finite.
    bool is_valid() const;

  private:
    using Vertex_handle = Cdt::Vertex_handle;

    Cdt& tri() { return plus_ ? static_cast<Cdt&>(ct_) : plain_; }
    const Cdt& tri() const { return plus_ ? static_cast<const Cdt&>(ct_) : plain_; }
    // Moves the triangulation into ct_ and registers its constraints in the hierarchy.
    void promote();
    // Reports segment q of the insertion order as progress n + q, every kSegmentsPerPoll.
    struct SegmentPoll {
        static constexpr std::size_t kSegmentsPerPoll = 1024;
        const Progress& progress;
        std::size_t n;
        void operator()(std::size_t q) const {
            if (progress && q % kSegmentsPerPoll == 0 && q > 0) progress(n + q);
        }
        // For inserting the points a second time: polls, reporting n.
        Progress again() const {
            if (!progress) return {};
            return [this](std::size_t) { progress(n); };
        }
    };
    void build_plus(const double* xy, std::size_t n, const Index* segments,
                    const std::vector<std::size_t>& order, Index* vertex_of_point, const SegmentPoll& poll);
    void build_snapped(const double* xy, std::size_t n, const Index* segments,
                       const std::vector<std::size_t>& order, Index* vertex_of_point,
                       const SegmentPoll& poll);
    void pieces(std::vector<std::tuple<Index, Index, Index>>& out) const;
    // mark_domain without the lock, and again with the rule and seeds it was given.
    std::vector<Index> mark_domain_unlocked(DomainRule rule, const double* seeds, std::size_t h);
    void mark_domain_again() { mark_domain_unlocked(rule_, hole_seeds_.data(), hole_seeds_.size() / 2); }
    void number_rows(const std::function<void()>& poll = {});
    void number_added_points();
    // Seeds the domain with a lattice per tile (a uniform one where the field, if any, has no
    // bound, and one per field triangle at the spacing of its bound).
    void seed_lattice(const std::vector<LatticeTile>& tiles, const AreaFieldIndex* field,
                      std::size_t max_points, const std::function<void()>& poll);
    void lattice_in_domain_faces(const Box& box, double x0, double y0, double spacing,
                                 const std::function<void()>& poll, std::size_t& candidates,
                                 std::vector<double>& xy);
    void constrain_hull();
    bool valid_unlocked() const;  // CGAL's check (structure, counter-clockwise faces), finite points
    // A point inside each region of the domain (poll: as refine's).
    std::vector<Point> domain_seeds(const std::function<void()>& poll);
    Index source_of_constraint(Vertex_handle front, Vertex_handle back) const;
    std::vector<Index> sources_of_edge(Vertex_handle a, Vertex_handle b) const;

    // While no two constraints cross, the plain triangulation serves: a segment's pieces are
    // then found by walking along its exactly collinear input vertices. Crossings, conforming
    // and refinement need the constraint hierarchy of ct_, whose bookkeeping triples the time
    // constraints take to insert.
    PlainCdt plain_;
    ConstrainedTriangulation ct_;
    bool plus_ = false;
    std::vector<Vertex_handle> input_vertex_;  // plain_: the vertex of each input point
    // plain_: every segment is one edge and no two share one, so the nesting domain need not
    // count how many segments cover each (build() knows at little cost; a walk would not).
    bool single_edge_segments_ = false;
    Index input_points_ = 0;
    Index next_index_ = 0;
    // One per distinct pair of end points, sorted, with the lowest input segment's source: the
    // source of every piece of a constraint, found again after copies and refinement.
    std::vector<SegmentEnds> segments_;
    std::vector<Cdt::Face_handle> rows_;  // the domain's faces by row
    // How the domain was marked, to mark it again after points are added.
    DomainRule rule_ = DomainRule::hull;
    std::vector<double> hole_seeds_;
    mutable std::shared_mutex mutex_;
};

// A copy of base, refined (ConstrainedCore::refine). CGAL 5.5's mesher sometimes fails an
// assertion after it has broken the triangulation: then the steps before are replayed on a fresh
// copy (the mesher is deterministic), or, should that break too, the copy stays unrefined.
// result.failure then holds CGAL's message and result.refinement_complete is false.
// What is returned is checked valid after a failure.
std::unique_ptr<ConstrainedCore> refined_copy(const ConstrainedCore& base, const RefineParameters& parameters,
                                              const RefinePoll& poll, RefineResult& result);

}  // namespace pydelaunay
