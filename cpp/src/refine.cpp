// Refinement and conforming of the constrained triangulation: CGAL's Mesh_2 package.
// First, compiled as in every other file (CGAL's assertions off): the triangulation. It also
// includes what Mesh_2's headers forget.
#include "pydelaunay/constrained.hpp"
// Then CGAL's assertions on, for the mesher's own templates only (see the header).
#include "pydelaunay/mesher_assertions.hpp"
//
#include <CGAL/Constrained_voronoi_diagram_2.h>
#include <CGAL/Delaunay_mesh_size_criteria_2.h>
#include <CGAL/Delaunay_mesher_2.h>
#include <CGAL/Mesh_2/Lloyd_move_2.h>
#include <CGAL/Triangulation_conformer_2.h>
#include <boost/container/small_vector.hpp>

#include <algorithm>
#include <array>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <deque>
#include <functional>
#include <limits>
#include <memory>
#include <mutex>
#include <string>
#include <tuple>
#include <vector>

#include "pydelaunay/extent.hpp"
#include "pydelaunay/spatial_sort.hpp"

// The mesher's conflict zones (the faces a new point removes, the edges around them) in small
// vectors on the stack instead of CGAL's std::lists: a zone holds a handful of each, and the
// lists' node per face and per edge, allocated and freed for every point tried, were about 8%
// of a polygon's refinement. Otherwise CGAL's own traits (Meshes/
// Triangulation_mesher_level_traits_2.h), specialized for the one triangulation refined here.
namespace CGAL {
template <>
struct Triangulation_mesher_level_traits_2<pydelaunay::ConstrainedTriangulation>
    : public Triangulation_ref_impl<pydelaunay::ConstrainedTriangulation> {
    using Tr = pydelaunay::ConstrainedTriangulation;
    typedef Tr Triangulation;
    typedef Tr::Point Point;
    typedef Tr::Vertex_handle Vertex_handle;
    typedef Tr::Face_handle Face_handle;
    typedef Tr::Edge Edge;

    using Triangulation_ref_impl<Tr>::triangulation_ref_impl;

    explicit Triangulation_mesher_level_traits_2(Tr& tr) : Triangulation_ref_impl<Tr>(tr) {}

    struct Zone {
        typedef boost::container::small_vector<Face_handle, 16> Faces;
        typedef boost::container::small_vector<Edge, 16> Edges;
        typedef Faces::iterator Faces_iterator;
        typedef Edges::iterator Edges_iterator;

        Tr::Locate_type locate_type;
        Face_handle fh;
        int i;
        Face_handle parent_face;  // the face whose circumcentre the point is, if it is one
        Faces faces;
        Edges boundary_edges;
    };

    Vertex_handle insert_impl(const Point& p, Zone& zone) {
        if (zone.locate_type == Tr::VERTEX) return zone.fh->vertex(zone.i);
        return triangulation_ref_impl().star_hole(p, zone.boundary_edges.begin(), zone.boundary_edges.end(),
                                                  zone.faces.begin(), zone.faces.end());
    }
};
}  // namespace CGAL

namespace pydelaunay {
namespace {

// When a point encroaches on a constrained edge (which the mesher then splits): Triangle's
// diametral lens (checkseg4encroach without -D), not CGAL's Gabriel circle. The point encroaches
// where it sees the edge at an angle of more than 180 - 2 min_angle degrees (at least 90: the
// circle, from 45 degrees up), the apex of the two isosceles triangles on the edge with base
// angles min_angle. A point in the circle but not the lens makes a triangle on the edge that
// still meets the bound, so the edge need not be split: at 30 degrees and more, splitting at
// every point of the circle cascaded along the boundary and doubled the mesh. The obtuse test
// is exact, the lens's in doubles (as Triangle's).
struct DiametralLens {
    using Tr = ConstrainedTriangulation;
    double cos_apex = 0;  // the cosine of the smallest angle that encroaches: 0 (90 degrees) or less

    DiametralLens() = default;
    explicit DiametralLens(double min_angle_degrees)
        : cos_apex(min_angle_degrees < 45 ? -std::cos(2 * min_angle_degrees * M_PI / 180) : 0.0) {}

    // Whether the edge is locally conforming: no apex across it encroaches.
    bool operator()(const Tr& tr, const Tr::Face_handle& f, int i) const {
        const auto a = f->vertex(Tr::cw(i)), b = f->vertex(Tr::ccw(i));
        const auto apex = f->vertex(i), across = tr.tds().mirror_vertex(f, i);
        return (tr.is_infinite(apex) || (*this)(tr, a, b, apex->point())) &&
               (tr.is_infinite(across) || (*this)(tr, a, b, across->point()));
    }
    bool operator()(const Tr& tr, const Tr::Vertex_handle& a, const Tr::Vertex_handle& b) const {
        Tr::Face_handle f;
        int i;
        return !tr.is_edge(a, b, f, i) || (*this)(tr, f, i);
    }
    bool operator()(const Tr& tr, const Tr::Face_handle& f, int i, const Point& p) const {
        return (*this)(tr, f->vertex(Tr::cw(i)), f->vertex(Tr::ccw(i)), p);
    }
    // Whether p leaves the edge from a to b locally conforming (does not encroach on it).
    bool operator()(const Tr&, const Tr::Vertex_handle& va, const Tr::Vertex_handle& vb,
                    const Point& p) const {
        const Point &a = va->point(), &b = vb->point();
        if (CGAL::angle(a, p, b) != CGAL::OBTUSE) return true;
        if (cos_apex == 0) return false;
        const double ax = a.x() - p.x(), ay = a.y() - p.y(), bx = b.x() - p.x(), by = b.y() - p.y();
        const double dot = ax * bx + ay * by;
        return dot * dot < cos_apex * cos_apex * (ax * ax + ay * ay) * (bx * bx + by * by);
    }
};

}  // namespace
}  // namespace pydelaunay

// CGAL 5.5's split point for an edge from the apex va of a cluster (constrained edges meeting at
// a small angle), with one change: where va and vb are adjacent doubles, their midpoint rounds
// onto va and CGAL's loop, doubling a zero vector until it passes the midpoint, never ended
// (points a few ulps apart at 1e15 hung the mesher inside one step). The midpoint is returned
// instead, as for an edge outside any cluster: the step adds no point, and the step bound
// ends the refinement. Declared before the mesher is instantiated, in the one file that
// instantiates it (see mesher_assertions.hpp).
template <>
auto CGAL::Mesh_2::Refine_edges_base_with_clusters<
    pydelaunay::ConstrainedTriangulation, pydelaunay::DiametralLens>::split_cluster_point(Vertex_handle va,
                                                                                          Vertex_handle vb,
                                                                                          const Cluster& c)
    const -> Point {
    const auto& traits = this->tr.geom_traits();
    cluster_splitted = true;
    const Point& a = va->point();
    const Point& b = vb->point();
    const Point m = traits.construct_midpoint_2_object()(a, b);
    if (c.is_reduced()) return m;
    auto scaled = traits.construct_scaled_vector_2_object();
    auto translate = traits.construct_translated_point_2_object();
    auto squared_distance = traits.compute_squared_distance_2_object();
    auto v = scaled(traits.construct_vector_2_object()(a, m),
                    std::sqrt(CGAL::to_double(c.minimum_squared_length / squared_distance(a, b))));
    if (v == CGAL::NULL_VECTOR) return m;
    Point i = translate(a, v), i2(i);
    do {
        i = translate(a, v);
        v = scaled(v, 2.0);
        i2 = translate(a, v);
    } while (squared_distance(a, i2) <= squared_distance(a, m));
    return squared_distance(i, m) > squared_distance(m, i2) ? i2 : i;
}

// Whether constrained edges meeting at pmiddle make a cluster (CGAL's small angle: below 60
// degrees, four times the squared cosine above 1), with one change: a corner of 60 degrees
// that rounds a few ulps below it (a 60 degree rhombus's) is not small. Triangle's bound
// holds for corners of 60 degrees and more; as a cluster, its faces were dropped from the
// refinement unsplit (a 60 degree corner kept a triangle of 25 degrees at a bound of 30).
template <>
bool CGAL::Mesh_2::Clusters<pydelaunay::ConstrainedTriangulation>::is_small_angle(const Point& pleft,
                                                                                  const Point& pmiddle,
                                                                                  const Point& pright) const {
    if (CGAL::angle(pleft, pmiddle, pright) == CGAL::OBTUSE) return false;
    if (CGAL::orientation(pmiddle, pleft, pright) == CGAL::RIGHT_TURN) return false;
    return squared_cosine_of_angle_times_4(pleft, pmiddle, pright) > 1 + 1e-12;
}

namespace pydelaunay {

// Extent, with what the lattice and the field take of a box.
struct Box : Extent {
    void add(const Point& p) {
        const double xy[] = {p.x(), p.y()};
        Extent::add(xy, 1);
    }
    bool has_area() const { return xmax > xmin && ymax > ymin; }
    double area() const { return has_area() ? (xmax - xmin) * (ymax - ymin) : 0.0; }
    Box clipped(const Box& other) const {
        return {{std::max(xmin, other.xmin), std::max(ymin, other.ymin), std::min(xmax, other.xmax),
                 std::min(ymax, other.ymax)}};
    }
};

// The area field's triangles, scaled by 2^k as the domain is, bucketed by bounding box in a
// uniform grid of about as many cells as triangles. A lookup tests the few triangles of one cell
// with exact orientations, and most lookups not even those: their area is within the smallest
// bound of the cell. Triangles without a bound are left out (they bound nothing).
class AreaFieldIndex {
  public:
    struct Triangle {
        Point a, b, c;                // counter-clockwise
        double bound;                 // > 0
        std::array<Index, 3> corner;  // a's, b's and c's index in the field's points
    };
    AreaFieldIndex(const AreaField& field, int k, const std::function<void()>& poll);
    const std::vector<Triangle>& triangles() const { return triangles_; }
    // The smallest bound of the triangles that hold p (on their edges too); HUGE_VAL: none does.
    double bound_at(const Point& p) const;
    // bound_at(p) where area exceeds it; HUGE_VAL where area is within every bound near p.
    double binding_bound(const Point& p, double area) const {
        const long c = cell(p);
        return c < 0 ? HUGE_VAL : first_holding(p, static_cast<std::size_t>(c), area);
    }

  private:
    long cell(const Point& p) const;  // -1 outside the grid
    // Cell columns and rows, clamped into the grid (monotone in x and y, so a point's cell lies
    // in the cells of any box around it).
    std::size_t column(double x) const;
    std::size_t row(double y) const;
    // The smallest bound below `area` of cell c's triangles that hold p (HUGE_VAL: none).
    double first_holding(const Point& p, std::size_t c, double area) const;
    // Fills offsets_ and items_ for a grid of nx by ny cells; false (and nothing filled) where
    // the triangles would take more than `most` entries.
    bool fill(std::size_t nx, std::size_t ny, std::size_t most, const std::function<void()>& poll);

    std::vector<Triangle> triangles_;
    Box box_;
    std::size_t nx_ = 0, ny_ = 0;
    double sx_ = 0, sy_ = 0;  // cells per unit
    std::vector<std::size_t> offsets_;
    std::vector<std::uint32_t> items_;  // each cell's triangles, smallest bound first
};

namespace {

// A bound (> 0) scaled by 2^k: where that underflows, the smallest double, so that the bound
// still binds (the size estimate has refused it or capped the work by then).
double scaled_bound(double bound, int k) {
    if (!(bound > 0)) return 0;
    const double scaled = std::ldexp(bound, k);
    return scaled > 0 ? scaled : std::numeric_limits<double>::denorm_min();
}

}  // namespace

AreaFieldIndex::AreaFieldIndex(const AreaField& field, int k, const std::function<void()>& poll) {
    Ticker tick(poll, 1 << 16);
    const auto point = [&](Index i) {
        const auto j = static_cast<std::size_t>(i);
        return Point(std::ldexp(field.points[2 * j], k), std::ldexp(field.points[2 * j + 1], k));
    };
    const auto finite = [](const Point& q) { return std::isfinite(q.x()) && std::isfinite(q.y()); };
    for (std::size_t t = 0; t < field.max_area.size(); ++t) {
        tick();
        const double bound = scaled_bound(field.max_area[t], 2 * k);
        if (!(bound > 0) || !(bound < HUGE_VAL)) continue;
        const Index* corner = &field.triangles[3 * t];
        Triangle tri{
            point(corner[0]), point(corner[1]), point(corner[2]), bound, {corner[0], corner[1], corner[2]}};
        // (A point that overflows scaled to the domain lies more than 2^1000 times the domain's
        // size away: whether its triangle holds the domain, no double can say.)
        if (!finite(tri.a) || !finite(tri.b) || !finite(tri.c)) continue;
        const CGAL::Orientation turn = CGAL::orientation(tri.a, tri.b, tri.c);
        if (turn == CGAL::COLLINEAR) continue;  // no area: holds no centroid that others do not
        if (turn == CGAL::CLOCKWISE) std::swap(tri.b, tri.c), std::swap(tri.corner[1], tri.corner[2]);
        for (const Point* q : {&tri.a, &tri.b, &tri.c}) box_.add(*q);
        triangles_.push_back(tri);
    }
    if (triangles_.empty()) return;
    // About one cell per triangle over the box, in its proportions; coarser where large
    // triangles over many cells would take more than a few entries per triangle and cell.
    const double n = static_cast<double>(triangles_.size());
    const double w = box_.xmax - box_.xmin, h = box_.ymax - box_.ymin;
    auto nx = static_cast<std::size_t>(std::clamp(std::ceil(std::sqrt(n * w / h)), 1.0, std::min(n, 4096.0)));
    auto ny = static_cast<std::size_t>(std::clamp(std::ceil(n / static_cast<double>(nx)), 1.0, 4096.0));
    while (!fill(nx, ny, 8 * (triangles_.size() + nx * ny), poll) && nx * ny > 1)
        nx = (nx + 1) / 2, ny = (ny + 1) / 2;
}

std::size_t AreaFieldIndex::column(double x) const {
    const double at = std::floor((x - box_.xmin) * sx_);
    return static_cast<std::size_t>(std::clamp(at, 0.0, static_cast<double>(nx_ - 1)));
}

std::size_t AreaFieldIndex::row(double y) const {
    const double at = std::floor((y - box_.ymin) * sy_);
    return static_cast<std::size_t>(std::clamp(at, 0.0, static_cast<double>(ny_ - 1)));
}

long AreaFieldIndex::cell(const Point& p) const {
    if (nx_ == 0 || !(p.x() >= box_.xmin && p.x() <= box_.xmax && p.y() >= box_.ymin && p.y() <= box_.ymax))
        return -1;
    return static_cast<long>(row(p.y()) * nx_ + column(p.x()));
}

bool AreaFieldIndex::fill(std::size_t nx, std::size_t ny, std::size_t most,
                          const std::function<void()>& poll) {
    nx_ = nx, ny_ = ny;
    sx_ = static_cast<double>(nx) / (box_.xmax - box_.xmin);
    sy_ = static_cast<double>(ny) / (box_.ymax - box_.ymin);
    Ticker tick(poll, 1 << 16);
    // Visits the cells of each triangle's box: once to count, once to place.
    const auto each_cell = [&](const auto& visit) {
        for (std::size_t t = 0; t < triangles_.size(); ++t) {
            tick();
            Box b;
            for (const Point* q : {&triangles_[t].a, &triangles_[t].b, &triangles_[t].c}) b.add(*q);
            for (std::size_t r = row(b.ymin); r <= row(b.ymax); ++r)
                for (std::size_t c = column(b.xmin); c <= column(b.xmax); ++c) visit(t, r * nx + c);
        }
    };
    std::size_t entries = 0;
    each_cell([&](std::size_t, std::size_t) { ++entries; });
    if (entries > most && nx * ny > 1) return false;
    offsets_.assign(nx * ny + 1, 0);
    each_cell([&](std::size_t, std::size_t c) { ++offsets_[c + 1]; });
    for (std::size_t c = 0; c < nx * ny; ++c) offsets_[c + 1] += offsets_[c];
    items_.resize(entries);
    std::vector<std::size_t> next(offsets_.begin(), offsets_.end() - 1);
    each_cell([&](std::size_t t, std::size_t c) { items_[next[c]++] = static_cast<std::uint32_t>(t); });
    // Smallest bound first: a lookup stops at the first triangle that holds the point, or whose
    // bound the area is within (most of them, at the first).
    for (std::size_t c = 0; c < nx * ny; ++c) {
        tick();
        std::sort(
            items_.begin() + static_cast<std::ptrdiff_t>(offsets_[c]),
            items_.begin() + static_cast<std::ptrdiff_t>(offsets_[c + 1]),
            [&](std::uint32_t i, std::uint32_t j) { return triangles_[i].bound < triangles_[j].bound; });
    }
    return true;
}

double AreaFieldIndex::bound_at(const Point& p) const {
    const long c = cell(p);
    return c < 0 ? HUGE_VAL : first_holding(p, static_cast<std::size_t>(c), HUGE_VAL);
}

double AreaFieldIndex::first_holding(const Point& p, std::size_t c, double area) const {
    for (std::size_t j = offsets_[c]; j < offsets_[c + 1]; ++j) {
        const Triangle& t = triangles_[items_[j]];
        if (area <= t.bound) break;
        if (CGAL::orientation(t.a, t.b, p) != CGAL::CLOCKWISE &&
            CGAL::orientation(t.b, t.c, p) != CGAL::CLOCKWISE &&
            CGAL::orientation(t.c, t.a, p) != CGAL::CLOCKWISE)
            return t.bound;
    }
    return HUGE_VAL;
}

namespace {

using Face_handle = ConstrainedTriangulation::Face_handle;
// The lattice's poll period, in points located or inserted (a few milliseconds).
constexpr std::size_t kLatticePerPoll = 8192;
using Vertex_handle = ConstrainedTriangulation::Vertex_handle;

// Triangle's documentation: "In practice, the algorithm often succeeds for minimum angles up
// to 34 degrees".
constexpr double kTriangleOrderMaxAngle = 34.0;
// Input corners below this angle (one degree, in radians) get Miller, Pav and Walkington's rule
// (Criteria::Is_bad::exempt).
constexpr double kMpwMaxAngle = M_PI / 180;

// Whether a point that locate() put at (lt, f) lies in a face of the domain (not beyond the
// hull, not in a face outside the domain).
bool located_in_domain(const ConstrainedTriangulation& ct, ConstrainedTriangulation::Locate_type lt,
                       Face_handle f) {
    return lt != ConstrainedTriangulation::OUTSIDE_CONVEX_HULL &&
           lt != ConstrainedTriangulation::OUTSIDE_AFFINE_HULL && !ct.is_infinite(f) && f->is_in_domain();
}

// The angle at v between a and b, in radians (in [0, pi]).
double angle_at(const Point& v, const Point& a, const Point& b) {
    const double ux = a.x() - v.x(), uy = a.y() - v.y(), wx = b.x() - v.x(), wy = b.y() - v.y();
    return std::atan2(std::abs(ux * wy - uy * wx), ux * wx + uy * wy);
}

// CGAL's angle-and-edge-length criteria with area bounds on top: a triangle larger than
// max_area, or than the area field's bound at its centroid, is as bad as one with too long an
// edge.
class Criteria : public CGAL::Delaunay_mesh_size_criteria_2<ConstrainedTriangulation> {
    using Base = CGAL::Delaunay_mesh_size_criteria_2<ConstrainedTriangulation>;

  public:
    // `unit`: the length the shells and the queues' classes count in (the domain's extent, so
    // that a domain scaled by any factor has the same mesh, up to rounding).
    // (`ct`'s vertices of indices below `input_points` are the input's.)
    Criteria(ConstrainedTriangulation& ct, Index input_points, double min_angle_degrees, double max_edge,
             double max_area, const AreaFieldIndex* field, double unit)
        : CGAL::Delaunay_mesh_criteria_2<ConstrainedTriangulation>(sine_squared(min_angle_degrees)),
          Base(sine_squared(min_angle_degrees), max_edge),
          ct_(Is_bad::has_corner_for_the_rule(ct, input_points) ? &ct : nullptr),
          input_points_(input_points),
          max_area_(max_area),
          field_(field),
          unit_(unit > 0 && std::isfinite(unit) ? unit : 1.0),
          min_angle_(min_angle_degrees),
          offcentre_(offcentre_constant(min_angle_degrees)) {}

    double min_angle() const { return min_angle_; }
    double unit() const { return unit_; }

    // Where a bad face's off-centre lies: this times its shortest edge from the edge's midpoint
    // (0: at the circumcentre).
    double offcentre() const { return offcentre_; }

    // CGAL's quality (the squared sine of the smallest angle, and the size against the bounds)
    // and the key that orders the faces that are not too large: up to Triangle's practical
    // limit (kTriangleOrderMaxAngle), Triangle's order (enqueuebadtriang), the face with the
    // shortest edge first, rather than CGAL's worst angle first. Splitting the small faces
    // first lets the mesh grade out from small features before the larger faces around them
    // are split: at 33 degrees, worst first made 4.6 times Triangle's triangles along a
    // boundary of short and long edges, and 1.5 times at 20. Above it, where refinement does
    // not end, shortest first would spend the steps splitting one ever smaller spot down to
    // the doubles' resolution, and worst first spreads the point budget over the domain.
    // (Faces too large come first in both, the largest first, as CGAL's.)
    using SizeQuality = Base::Quality;
    struct Quality : SizeQuality {
        double key = 0;  // the shortest edge's length class, or the squared sine
        bool operator<(const Quality& q) const {
            if (size() > 1 || q.size() > 1) return SizeQuality::operator<(q);
            return key < q.key;
        }
    };

    class Is_bad : public Base::Is_bad {
      public:
        Is_bad(ConstrainedTriangulation* ct, Index input_points, double b, double max_edge, double max_area,
               const AreaFieldIndex* field, bool shortest_first, double unit, const Kernel& k)
            : Base::Is_bad(b, max_edge, k),
              ct_(ct),
              input_points_(input_points),
              max_area_(max_area > 0 ? max_area : HUGE_VAL),
              field_(field),
              edge_bound_underflows_(max_edge > 0 && max_edge * max_edge == 0),
              shortest_first_(shortest_first),
              unit_(unit) {}
        using Base::Is_bad::operator();
        CGAL::Mesh_2::Face_badness operator()(const ConstrainedTriangulation::Face_handle& f,
                                              Quality& q) const {
            const CGAL::Mesh_2::Face_badness badness = Base::Is_bad::operator()(f, q);
            const Point &a = f->vertex(0)->point(), &b = f->vertex(1)->point(), &c = f->vertex(2)->point();
            q.key = shortest_first_
                        ? length_class(std::min({CGAL::squared_distance(a, b), CGAL::squared_distance(b, c),
                                                 CGAL::squared_distance(c, a)}) /
                                       (unit_ * unit_))
                        : q.sine();
            if (badness == CGAL::Mesh_2::IMPERATIVELY_BAD) return badness;
            if (edge_bound_underflows_) {  // its square is 0, which CGAL reads as no bound
                q.second = HUGE_VAL;
                return CGAL::Mesh_2::IMPERATIVELY_BAD;
            }
            if (max_area_ == HUGE_VAL && !field_) return exempt(f, badness);
            const double area = std::abs(CGAL::area(a, b, c));
            double bound = max_area_;
            if (field_ && area > 0)
                bound = std::min(bound, field_->binding_bound(CGAL::centroid(a, b, c), area));
            if (area <= bound) return exempt(f, badness);
            q.second = std::max(q.second, area / bound);  // "size" above 1: split it first
            q.first = 1;
            return CGAL::Mesh_2::IMPERATIVELY_BAD;
        }

      private:
        using Vertex_handle = ConstrainedTriangulation::Vertex_handle;

        // Miller, Pav and Walkington's rule, as Triangle's testtriangle, at input angles below
        // kMpwMaxAngle: a face bad by its angle alone is left unsplit where its shortest edge
        // joins two points added on two input constraints that meet at an end at such an
        // angle, at the same distance from it (to Triangle's 0.1%). The faces between the
        // concentric shells that split the two constraints keep the corner's angle whatever is
        // done: splitting them made ever more faces like them (a sliver of 1e-200 radians ran to
        // any point budget, its steps ever slower). At larger input angles the mesher's
        // clusters and shells end the refinement with the bound met on every face off the
        // corner's vertex (corners of 5 to 15 degrees at 30, tested), where Triangle's rule
        // leaves faces of 27 degrees unsplit further out: so the rule is kept for the corners
        // that need it.
        CGAL::Mesh_2::Face_badness exempt(const ConstrainedTriangulation::Face_handle& f,
                                          CGAL::Mesh_2::Face_badness badness) const {
            if (badness != CGAL::Mesh_2::BAD || ct_ == nullptr) return badness;
            int shortest = 0;  // the edge opposite this corner
            double least = HUGE_VAL;
            for (int i = 0; i < 3; ++i) {
                const double d =
                    CGAL::squared_distance(f->vertex((i + 1) % 3)->point(), f->vertex((i + 2) % 3)->point());
                if (d < least) least = d, shortest = i;
            }
            const Vertex_handle u = f->vertex((shortest + 1) % 3), w = f->vertex((shortest + 2) % 3);
            // (Triangle's SEGMENTVERTEX: points added, not input points.)
            if (is_input(u) || is_input(w)) return badness;
            std::array<Vertex_handle, 4> along_u, along_w;
            const std::size_t nu = constrained_neighbours(u, along_u);
            if (nu == 0) return badness;
            const std::size_t nw = constrained_neighbours(w, along_w);
            for (std::size_t i = 0; i < nu; ++i)
                for (std::size_t j = 0; j < nw; ++j)
                    if (equidistant_from_lines(u, along_u[i], w, along_w[j]) &&
                        joined(u, along_u[i], w, along_w[j]))
                        return CGAL::Mesh_2::NOT_BAD;
            return badness;
        }
        bool is_input(Vertex_handle v) const {
            return v->info().index >= 0 && v->info().index < input_points_;
        }

      public:
        // Whether two constraints meet at an input point below kMpwMaxAngle: where none do (most
        // domains), the rule is not asked for at all (it took a seventh of the refinement).
        static bool has_corner_for_the_rule(const ConstrainedTriangulation& ct, Index input_points) {
            std::vector<Point> along;
            for (auto v = ct.finite_vertices_begin(); v != ct.finite_vertices_end(); ++v) {
                if (v->info().index < 0 || v->info().index >= input_points) continue;
                along.clear();
                for_constrained_edges(ct, v, [&](Face_handle, int, Vertex_handle w) {
                    along.push_back(w->point());
                    return true;
                });
                for (std::size_t a = 0; a < along.size(); ++a)
                    for (std::size_t b = a + 1; b < along.size(); ++b)
                        if (angle_at(v->point(), along[a], along[b]) < kMpwMaxAngle) return true;
            }
            return false;
        }

      private:
        // The other ends of v's constrained edges (at most out.size()).
        std::size_t constrained_neighbours(Vertex_handle v, std::array<Vertex_handle, 4>& out) const {
            std::size_t n = 0;
            for_constrained_edges(*ct_, v, [&](Face_handle, int, Vertex_handle w) {
                out[n++] = w;
                return n < out.size();
            });
            return n;
        }
        // Whether the lines through u, x and through w, y meet at a point about as far from u as
        // from w (in doubles: a cheap test before the hierarchy's).
        static bool equidistant_from_lines(Vertex_handle u, Vertex_handle x, Vertex_handle w,
                                           Vertex_handle y) {
            const Point &p = u->point(), &q = w->point();
            const double dx = x->point().x() - p.x(), dy = x->point().y() - p.y();
            const double ex = y->point().x() - q.x(), ey = y->point().y() - q.y();
            const double cross = dx * ey - dy * ex;
            if (!(std::abs(cross) > 0)) return false;  // parallel (or not finite)
            const double t = ((q.x() - p.x()) * ey - (q.y() - p.y()) * ex) / cross;
            const double jx = p.x() + t * dx, jy = p.y() + t * dy;
            const double du = (jx - p.x()) * (jx - p.x()) + (jy - p.y()) * (jy - p.y());
            const double dw = (jx - q.x()) * (jx - q.x()) + (jy - q.y()) * (jy - q.y());
            return du < kRoughlyEqual * dw && dw < kRoughlyEqual * du;
        }
        // Triangle's test proper: the input constraints through the pieces (u, x) and (w, y) are
        // two, with an end in common, as far from u as from w.
        bool joined(Vertex_handle u, Vertex_handle x, Vertex_handle w, Vertex_handle y) const {
            if (!ct_->is_subconstraint(u, x) || !ct_->is_subconstraint(w, y)) return false;
            for (auto c = ct_->contexts_begin(u, x), c_end = ct_->contexts_end(u, x); c != c_end; ++c)
                for (auto d = ct_->contexts_begin(w, y), d_end = ct_->contexts_end(w, y); d != d_end; ++d) {
                    const ConstrainedTriangulation::Constraint_id a = c->id(), b = d->id();
                    if (a == b) continue;
                    // (Their vertex iterators are not bidirectional: their lists' ends.)
                    const Vertex_handle a_ends[] = {a.vl_ptr()->front().vertex(),
                                                    a.vl_ptr()->back().vertex()};
                    const Vertex_handle b_ends[] = {b.vl_ptr()->front().vertex(),
                                                    b.vl_ptr()->back().vertex()};
                    for (const Vertex_handle& join : a_ends) {
                        if (join != b_ends[0] && join != b_ends[1]) continue;
                        const double du = CGAL::squared_distance(join->point(), u->point());
                        const double dw = CGAL::squared_distance(join->point(), w->point());
                        if (du < kEqualShells * dw && dw < kEqualShells * du &&
                            angle_at(join->point(), u->point(), w->point()) < kMpwMaxAngle)
                            return true;
                    }
                }
            return false;
        }
        // Triangle's 1.001 on squared distances; the lines' test a little looser.
        static constexpr double kEqualShells = 1.001;
        static constexpr double kRoughlyEqual = 1.01;

        ConstrainedTriangulation* ct_;  // (CGAL's hierarchy lookups are not const)
        Index input_points_;
        double max_area_;  // HUGE_VAL: none
        const AreaFieldIndex* field_;
        bool edge_bound_underflows_;
        bool shortest_first_;
        double unit_;

        // Triangle's queue of a squared length: its power of the square root of two. Within one
        // queue, faces go first in, first out (FacesBase's heap keeps them in insertion order):
        // faces of nearly equal sizes (a lattice's) are not ordered by their rounding errors,
        // which made a domain's mesh at 1e100 times the scale differ from its mesh at 1.
        static double length_class(double squared) {
            int exponent;
            const double mantissa = std::frexp(squared, &exponent);  // in [0.5, 1)
            return 2.0 * exponent + (mantissa >= M_SQRT1_2 ? 1 : 0);
        }
    };

    Is_bad is_bad_object() const {
        return Is_bad(ct_, input_points_, this->bound(), this->size_bound(), max_area_, field_,
                      min_angle_ <= kTriangleOrderMaxAngle, unit_, Kernel());
    }

  private:
    static double sine_squared(double degrees) {
        const double s = std::sin(degrees * M_PI / 180.0);
        return s * s;
    }
    // Triangle's b->offconstant (triangle.c, triangleinit's caller): the apex of the isosceles
    // triangle on the shortest edge whose base angles are a little above the bound (0.475
    // rather than 0.5 times the cotangent of half the angle's complement), so that the new
    // faces on that edge meet the bound (Üngör, "Off-centers: a new type of Steiner points
    // for computing size-optimal quality-guaranteed Delaunay triangulations", LATIN 2004).
    static double offcentre_constant(double degrees) {
        const double c = std::cos(degrees * M_PI / 180.0);
        return c < 1 ? 0.475 * std::sqrt((1 + c) / (1 - c)) : 0.0;
    }
    ConstrainedTriangulation* ct_;
    Index input_points_;
    double max_area_;
    const AreaFieldIndex* field_;
    double unit_, min_angle_, offcentre_;
};

// CGAL's edges level (Refine_edges_base_with_clusters) with Triangle's lens, and one more
// conflict: a face's refinement point beyond a constrained edge, seen from the face. With
// Gabriel circles no such point arises (an edge between a face and its circumcentre is
// encroached by the face's apex); with lenses it does, and CGAL would insert the point in
// whatever lies beyond, outside the domain too. Triangle's insertvertex walks from the bad
// triangle to the point and splits the first subsegment in the way (VIOLATINGVERTEX): so here.
class LensEdges
    : public CGAL::Mesh_2::Refine_edges_base_with_clusters<ConstrainedTriangulation, DiametralLens> {
    using Base = CGAL::Mesh_2::Refine_edges_base_with_clusters<ConstrainedTriangulation, DiametralLens>;
    using Tr = ConstrainedTriangulation;
    using Zone = CGAL::Triangulation_mesher_level_traits_2<Tr>::Zone;
    // (The base's own names for these are private.)
    using Point = pydelaunay::Point;
    using Face_handle = Tr::Face_handle;

  public:
    LensEdges(Tr& tr, CGAL::Mesh_2::Clusters<Tr>& clusters) : Base(tr, clusters), clusters_(clusters) {}
    void set_lens(const DiametralLens& lens) { this->is_locally_conform = lens; }
    void set_unit(double unit) { unit_ = unit; }

    // CGAL's split point (the midpoint, or the cluster's), but where the edge meets another
    // constrained edge in one of its two faces (a corner of the domain) and neither end is in a
    // cluster: Triangle's concentric shells (splitencsegs), the power of two from that end
    // nearest the middle (times the domain's extent, unit_: so a domain scaled by any factor
    // has its shells scaled). Both edges at a corner are then split at the same distances from it, and
    // the triangle at the corner is isosceles: from midpoints, unequal pieces at a corner of 60
    // to 90 degrees made skinny triangles there, split again and again (at 33 degrees, four
    // times Triangle's points near such a corner).
    Point refinement_point_impl(const Tr::Edge& e) {
        const Point m = Base::refinement_point_impl(e);  // (and the base's state for the insertion)
        const Face_handle f = e.first, g = f->neighbor(e.second);
        const int i = e.second, j = this->tr.tds().mirror_index(f, i);
        const auto a = f->vertex(Tr::cw(i)), b = f->vertex(Tr::ccw(i));
        CGAL::Mesh_2::Clusters<Tr>::Cluster c;
        CGAL::Mesh_2::Clusters<Tr>::const_iterator it;
        const auto& clusters = clusters_;
        if (clusters.get_cluster(a, b, c, it) || clusters.get_cluster(b, a, c, it)) return m;
        // In f, the edge at a is ccw(i) and at b cw(i); in g (the other way round), the reverse.
        const bool at_a = f->is_constrained(Tr::ccw(i)) || g->is_constrained(Tr::cw(j));
        const bool at_b = f->is_constrained(Tr::cw(i)) || g->is_constrained(Tr::ccw(j));
        if (!at_a && !at_b) return m;
        // (As Triangle's, from b where both ends are corners.)
        const Point &from = at_b ? b->point() : a->point(), &to = at_b ? a->point() : b->point();
        const double length = std::sqrt(CGAL::squared_distance(from, to));
        if (!(length > 0) || !std::isfinite(length)) return m;
        // The power of two in (length / 3, 2 length / 3]: the pieces are at worst 1:2.
        int exponent;
        std::frexp(length / (1.5 * unit_), &exponent);
        const double shell = std::ldexp(unit_, exponent - 1), t = shell / length;
        const Point p(from.x() + t * (to.x() - from.x()), from.y() + t * (to.y() - from.y()));
        return p == from || p == to ? m : p;
    }

    CGAL::Mesher_level_conflict_status test_point_conflict_from_superior_impl(const Point& p, Zone& zone) {
        const Face_handle f = zone.parent_face;
        // The zone holds the face unless a constraint hides the point from it.
        if (f != Face_handle() && std::find(zone.faces.begin(), zone.faces.end(), f) == zone.faces.end()) {
            Tr::Edge e;
            if (constraint_towards(f, p, e)) {
                this->add_constrained_edge_to_be_conformed(e.first->vertex(Tr::cw(e.second)),
                                                           e.first->vertex(Tr::ccw(e.second)));
                return CGAL::CONFLICT_BUT_ELEMENT_CAN_BE_RECONSIDERED;
            }
        }
        // A face's point outside the domain that encroaches on no edge and that no constraint
        // between was found for (a sliver a few subnormals high, whose circumcentre the doubles
        // cannot place, and whose centroid, the walk's start, rounds onto an edge): CGAL would
        // insert it and mark the faces around it in the domain, outside it too. The face is
        // left as it is (as Do_not_refine_edges does), and the refinement reports it not
        // complete.
        const CGAL::Mesher_level_conflict_status status =
            Base::test_point_conflict_from_superior_impl(p, zone);
        if (status == CGAL::NO_CONFLICT && f != Face_handle() &&
            !located_in_domain(this->tr, zone.locate_type, zone.fh)) {
            ++dropped_;
            return CGAL::CONFLICT_AND_ELEMENT_SHOULD_BE_DROPPED;
        }
        return status;
    }

    // How many faces were left unsplit, their points outside the domain.
    std::size_t dropped() const { return dropped_; }

  private:
    // The first constrained edge that the segment from f's centroid to p crosses, walking face
    // to face along it (exact orientations); false where p is reached first.
    bool constraint_towards(Face_handle f, const Point& p, Tr::Edge& out) const {
        const Point c = CGAL::centroid(f->vertex(0)->point(), f->vertex(1)->point(), f->vertex(2)->point());
        for (int step = 0; step < (1 << 16); ++step) {
            int exit = -1;
            for (int i = 0; i < 3 && exit < 0; ++i) {
                const Point &a = f->vertex(Tr::ccw(i))->point(), &b = f->vertex(Tr::cw(i))->point();
                if (CGAL::orientation(a, b, p) != CGAL::RIGHT_TURN) continue;  // p is not beyond edge i
                const CGAL::Orientation oa = CGAL::orientation(c, p, a), ob = CGAL::orientation(c, p, b);
                if (oa != ob || oa == CGAL::COLLINEAR) exit = i;
            }
            if (exit < 0) return false;
            if (f->is_constrained(exit)) {
                out = {f, exit};
                return true;
            }
            f = f->neighbor(exit);
            if (this->tr.is_infinite(f)) return false;
        }
        return false;
    }

    const CGAL::Mesh_2::Clusters<Tr>& clusters_;
    double unit_ = 1;  // the shells are this times powers of two
    std::size_t dropped_ = 0;
};

using EdgesLevel =
    CGAL::Mesh_2::Refine_edges_with_clusters<ConstrainedTriangulation, DiametralLens, LensEdges>;

// The midpoint of a and b, also where a + b overflows (coordinates near the largest double):
// CGAL's (a + b) / 2 is then infinite, and GMP raises SIGFPE on the predicates that take it.
double midpoint(double a, double b) {
    const double m = (a + b) / 2;
    return std::isfinite(m) ? m : a / 2 + b / 2;
}
Point midpoint(const Point& a, const Point& b) { return {midpoint(a.x(), b.x()), midpoint(a.y(), b.y())}; }

}  // namespace
}  // namespace pydelaunay

// The point a bad face is split at: CGAL's mesher takes the circumcentre; this is Triangle's
// off-centre (findcircumcenter with offcenter set): on the perpendicular bisector of the
// face's shortest edge, offcentre() times that edge from its midpoint, towards the
// circumcentre, where that is nearer the edge than the circumcentre. A face with a small
// angle is then split by a point that makes a good face on its shortest edge, rather than by
// its far circumcentre: fewer points at the same bound, and (as Triangle's) refinement
// terminates in practice up to about 33 degrees. The point lies between the edge's midpoint
// and the circumcentre, so inside the circumcircle: the face is still in conflict with it.
// Declared before the mesher is instantiated (as split_cluster_point).
template <>
auto CGAL::Mesh_2::Refine_faces_base<pydelaunay::ConstrainedTriangulation, pydelaunay::Criteria,
                                     pydelaunay::EdgesLevel>::refinement_point_impl(const Face_handle& f)
    const -> Point {
    const Point centre = triangulation_ref_impl().circumcenter(f);
    // A sliver's circumcentre can overflow (a height of 1e-308 under a length of 1): GMP's
    // exact predicates raise SIGFPE on infinities, so such a face is split at its centroid
    // instead (a step that adds a point, under the budgets, rather than a crash).
    const bool finite = std::isfinite(centre.x()) && std::isfinite(centre.y());
    const auto fallback = [&] {
        return finite ? centre
                      : CGAL::centroid(f->vertex(0)->point(), f->vertex(1)->point(), f->vertex(2)->point());
    };
    const double k = criteria.offcentre();
    if (!(k > 0)) return fallback();
    // The shortest edge, from a to b with the face on its left (faces are counter-clockwise:
    // edge i runs from vertex i + 1 to vertex i + 2).
    int shortest = 0;
    double length = HUGE_VAL;
    for (int i = 0; i < 3; ++i) {
        const double l =
            CGAL::squared_distance(f->vertex((i + 1) % 3)->point(), f->vertex((i + 2) % 3)->point());
        if (l < length) shortest = i, length = l;
    }
    const Point& a = f->vertex((shortest + 1) % 3)->point();
    const Point& b = f->vertex((shortest + 2) % 3)->point();
    const double dx = b.x() - a.x(), dy = b.y() - a.y();
    const double ox = 0.5 * dx - k * dy, oy = 0.5 * dy + k * dx;  // from a, left of a to b
    const double cx = centre.x() - a.x(), cy = centre.y() - a.y();
    if (finite && !(ox * ox + oy * oy < cx * cx + cy * cy)) return centre;
    // An off-centre that rounds onto the edge's line (an edge shorter than the doubles around
    // it resolve across) would split the edge itself, and then its halves, down to the
    // subnormals: the circumcentre then, as CGAL's.
    const Point off(a.x() + ox, a.y() + oy);
    return CGAL::orientation(a, b, off) == CGAL::LEFT_TURN ? off : fallback();
}

namespace pydelaunay {
namespace {

// CGAL's faces level keeps its bad faces in a Double_map keyed by the faces' vertex points
// (so that its order does not depend on addresses): every insertion and erasure compares
// points across a tree of faces scattered in memory, and on a polygon of 100,000 vertices
// that map took half of the refinement's time. Here its order (the worst quality first, and
// faces of equal quality first in, first out, which the map's hinted insertions did not quite
// keep) comes from a binary heap in one vector, keyed by (quality, ticket): a face's ticket,
// kept in its row field while the mesher runs (rows are numbered again when the arrays are
// read), says which entry of the heap is its live one; erasing a face zeroes it, and entries
// whose ticket no longer matches are skipped.
class FacesBase : public CGAL::Mesh_2::Refine_faces_base<ConstrainedTriangulation, Criteria, EdgesLevel> {
    using Base = CGAL::Mesh_2::Refine_faces_base<ConstrainedTriangulation, Criteria, EdgesLevel>;
    using Tr = ConstrainedTriangulation;
    using Face_handle = Tr::Face_handle;
    using Vertex_handle = Tr::Vertex_handle;
    using Quality = Criteria::Quality;
    using Zone = CGAL::Triangulation_mesher_level_traits_2<Tr>::Zone;

  public:
    using Base::Base;

    void scan_triangulation_impl() {
        heap_.clear();
        live_ = 0;
        ticket_ = 0;
        Tr& tr = this->triangulation_ref_impl();
        for (auto f = tr.all_faces_begin(); f != tr.all_faces_end(); ++f) f->info().row = 0;
        for (auto f = tr.finite_faces_begin(); f != tr.finite_faces_end(); ++f) {
            if (!f->is_in_domain()) continue;
            Quality q;
            if (this->is_bad(f, q) != CGAL::Mesh_2::NOT_BAD) push(f, q);
        }
    }
    bool no_longer_element_to_refine_impl() const {
        purge();
        return heap_.empty();
    }
    Face_handle get_next_element_impl() {
        purge();
        this->current_badness = this->is_bad(heap_.front().quality);
        return heap_.front().face;
    }
    void pop_next_element_impl() {
        purge();
        remove_bad_face(heap_.front().face);
        purge();
    }
    // As CGAL's: the conflict zone's faces leave the map (all of them: a face the zone reuses
    // must not keep its ticket) and the domain until the insertion marks the new faces.
    void before_insertion_impl(const Face_handle&, const pydelaunay::Point&, Zone& zone) {
        for (const Face_handle& f : zone.faces) {
            remove_bad_face(f);
            f->set_in_domain(false);
        }
    }
    void after_insertion_impl(const Vertex_handle& v) {
        auto fc = this->triangulation_ref_impl().incident_faces(v), end = fc;
        do fc->set_in_domain(true);
        while (++fc != end);
        compute_new_bad_faces(v);
    }
    void compute_new_bad_faces(Vertex_handle v) {
        Tr& tr = this->triangulation_ref_impl();
        auto fc = tr.incident_faces(v), end = fc;
        do {
            if (!tr.is_infinite(fc) && fc->is_in_domain()) {
                Quality q;
                if (this->is_bad(fc, q) != CGAL::Mesh_2::NOT_BAD) push(fc, q);
            }
        } while (++fc != end);
    }
    void remove_bad_face(Face_handle f) {
        if (f->info().row <= 0) return;
        f->info().row = 0;
        --live_;
    }

  private:
    struct Entry {
        Quality quality;
        Index ticket;
        Face_handle face;
    };
    // Whether a comes after b in the queue (so the heap's top is the first): by Quality's <,
    // then first in, first out.
    static bool after(const Entry& a, const Entry& b) {
        if (b.quality < a.quality) return true;
        if (a.quality < b.quality) return false;
        return a.ticket > b.ticket;
    }
    bool stale(const Entry& e) const { return e.face->info().row != e.ticket; }
    void purge() const {
        while (!heap_.empty() && stale(heap_.front())) {
            std::pop_heap(heap_.begin(), heap_.end(), after);
            heap_.pop_back();
        }
    }
    // (As the map's insert: a face already in it keeps its entry.)
    void push(Face_handle f, const Quality& q) {
        if (f->info().row > 0) return;
        if (ticket_ == std::numeric_limits<Index>::max()) renumber();
        f->info().row = ++ticket_;
        heap_.push_back({q, ticket_, f});
        std::push_heap(heap_.begin(), heap_.end(), after);
        ++live_;
        if (heap_.size() > 2 * live_ + 4096) compact();
    }
    void compact() {
        heap_.erase(std::remove_if(heap_.begin(), heap_.end(), [&](const Entry& e) { return stale(e); }),
                    heap_.end());
        std::make_heap(heap_.begin(), heap_.end(), after);
    }
    // Tickets 1, 2, ... again in the heap's order, where they would overflow.
    void renumber() {
        compact();
        std::sort(heap_.begin(), heap_.end(), [](const Entry& a, const Entry& b) { return after(b, a); });
        ticket_ = 0;
        for (Entry& e : heap_) e.face->info().row = e.ticket = ++ticket_;
        std::make_heap(heap_.begin(), heap_.end(), after);
    }

    mutable std::vector<Entry> heap_;
    std::size_t live_ = 0;
    Index ticket_ = 0;
};

using FacesLevel = CGAL::Mesh_2::Refine_faces<ConstrainedTriangulation, Criteria, EdgesLevel, FacesBase>;

// Delaunay_mesher_2<ConstrainedTriangulation, Criteria>, put together from its levels as it
// does (its init(true), is_refinement_done and try_one_step_refine_mesh), but with LensEdges
// for its edges level: CGAL fixes that level's type, and default-constructs its test.
class Mesher {
  public:
    Mesher(ConstrainedTriangulation& ct, const Criteria& criteria)
        : ct_(ct),
          criteria_(criteria),
          clusters_(ct),
          edges_(ct, clusters_, null_level_),
          faces_(ct, criteria_, edges_),
          visitor_(faces_, edges_, null_visitor_) {
        edges_.set_lens(DiametralLens(criteria.min_angle()));
        edges_.set_unit(criteria.unit());
    }
    // The domain is marked: what the outside reaches without crossing a constraint is not in it.
    void init() {
        ct_.infinite_face()->set_in_domain(false);
        flood({ct_.infinite_face()}, [](Face_handle g) {
            if (!g->is_in_domain()) return false;
            g->set_in_domain(false);
            return true;
        });
        clusters_.create_clusters();
        edges_.scan_triangulation();
        faces_.scan_triangulation();
    }
    bool is_refinement_done() { return faces_.is_algorithm_done(); }
    void try_one_step_refine_mesh() { faces_.one_step(visitor_); }
    std::size_t dropped() const { return edges_.dropped(); }

  private:
    ConstrainedTriangulation& ct_;
    Criteria criteria_;
    CGAL::Null_mesher_level null_level_;
    CGAL::Null_mesh_visitor null_visitor_;
    CGAL::Mesh_2::Clusters<ConstrainedTriangulation> clusters_;
    EdgesLevel edges_;
    FacesLevel faces_;
    CGAL::Mesh_2::Refine_edges_visitor_from_faces<FacesLevel> visitor_;
};

}  // namespace

std::vector<Point> ConstrainedCore::domain_seeds(const std::function<void()>& poll) {
    // A face is seen once its domain mark is off (a std::set of a million faces took a second);
    // the marks are put back at the end, or on the way out of a poll's throw.
    std::vector<Face_handle> seen;
    struct Restore {
        std::vector<Face_handle>& faces;
        ~Restore() {
            for (const Face_handle f : faces) f->set_in_domain(true);
        }
    } restore{seen};
    std::vector<Point> seeds;
    Ticker tick(poll, 1 << 16);
    const auto see = [&](Face_handle f) {
        tick();
        if (!f->is_in_domain()) return false;
        f->set_in_domain(false);
        seen.push_back(f);
        return true;
    };
    for (auto f = ct_.finite_faces_begin(); f != ct_.finite_faces_end(); ++f) {
        if (!see(f)) continue;
        seeds.push_back(CGAL::centroid(f->vertex(0)->point(), f->vertex(1)->point(), f->vertex(2)->point()));
        flood({f}, see);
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
        const Point m = midpoint(a->point(), b->point());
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

// A piece of the seeding lattice: its rows over `box` at `spacing` (times the thinning factor).
namespace {

// The span [xl, xr] of the triangle with these corners along the row at y, within the box, a
// little wider (a billionth of the box's width) for the rounding of the edges' crossings:
// the caller decides which points of it lie in the triangle. False where the row misses it.
bool row_span(const std::array<const Point*, 3>& corner, const Box& box, double y, double& xl, double& xr) {
    double lo = HUGE_VAL, hi = -HUGE_VAL;
    for (int i = 0; i < 3; ++i) {
        const Point &p = *corner[i], &q = *corner[(i + 1) % 3];
        if (!(std::min(p.y(), q.y()) <= y && y <= std::max(p.y(), q.y()))) continue;
        if (p.y() == q.y()) {  // an edge along the row
            lo = std::min({lo, p.x(), q.x()}), hi = std::max({hi, p.x(), q.x()});
            continue;
        }
        const double x = p.x() + (y - p.y()) * (q.x() - p.x()) / (q.y() - p.y());
        lo = std::min(lo, x), hi = std::max(hi, x);
    }
    const double slack = 1e-9 * (box.xmax - box.xmin);
    xl = std::max(box.xmin, lo - slack), xr = std::min(box.xmax, hi + slack);
    return xl <= xr;
}

// Whether a lattice point p of that spacing is at least half a spacing from f's constrained
// edges (a seed nearer one would only be split off it again).
bool clear_of_constraints(const ConstrainedTriangulation& ct, ConstrainedTriangulation::Face_handle f,
                          const Point& p, double spacing) {
    for (int i = 0; i < 3; ++i)
        if (f->is_constrained(i) && CGAL::squared_distance(p, ct.segment(f, i)) < 0.25 * spacing * spacing)
            return false;
    return true;
}

// Whether a lattice of that spacing over the box, counted from (x0, y0), has steps the doubles
// resolve there.
bool resolves(const Box& b, double x0, double y0, double spacing) {
    const double far = std::max(
        {std::abs(b.xmin), std::abs(b.xmax), std::abs(b.ymin), std::abs(b.ymax), std::abs(x0), std::abs(y0)});
    return far + 0.25 * spacing > far;
}

}  // namespace

// In a field triangle, only the points inside it, half a spacing from each edge where the tile
// across (neighbor[i] for the edge from corner i to corner i + 1) has another spacing, or none;
// elsewhere, only the points where the field has no bound.
struct LatticeTile {
    Box box;
    double spacing;
    const AreaFieldIndex::Triangle* triangle = nullptr;
    double area = box.area();  // what the lattice covers: the box, or the triangle in it
    std::array<long, 3> neighbor{-1, -1, -1};

    // The tile's span [xl, xr] along row y: the box's, or the triangle's (as row_span: a
    // little wider, for rounding, and inside() decides); false where the row misses it.
    bool span(double y, double& xl, double& xr) const {
        if (triangle) return row_span({&triangle->a, &triangle->b, &triangle->c}, box, y, xl, xr);
        xl = box.xmin, xr = box.xmax;
        return true;
    }

    // Whether (x, y) is margin[i] or more inside edge i (in doubles: a seed needs no more).
    bool inside(double x, double y, const std::array<double, 3>& margin) const {
        const Point* corners[] = {&triangle->a, &triangle->b, &triangle->c};
        for (int i = 0; i < 3; ++i) {
            const Point &p = *corners[i], &q = *corners[(i + 1) % 3];
            const double dx = q.x() - p.x(), dy = q.y() - p.y();
            if (dx * (y - p.y()) - dy * (x - p.x()) < margin[i] * std::hypot(dx, dy)) return false;
        }
        return true;
    }
};

namespace {

// The box of the domain's faces.
Box domain_box(const ConstrainedTriangulation& ct) {
    Box box;
    for (auto f = ct.finite_faces_begin(); f != ct.finite_faces_end(); ++f)
        if (f->is_in_domain())
            for (int i = 0; i < 3; ++i) box.add(f->vertex(i)->point());
    return box;
}

// The area of a lattice cell of that spacing (a row's height times the spacing).
double lattice_cell(double spacing) { return spacing * (spacing * std::sqrt(3.0) / 2); }

// The side of the equilateral triangle that meets the size bounds (> 0; HUGE_VAL for none),
// with a margin inside them, so that a lattice of that spacing meets them.
double lattice_side(double max_area, double max_edge) {
    double side = max_edge > 0 ? max_edge : HUGE_VAL;
    if (max_area > 0 && max_area < HUGE_VAL) side = std::min(side, std::sqrt(4 * max_area / std::sqrt(3.0)));
    return side < HUGE_VAL ? 0.9 * side : side;
}

// The area of the part of triangle t inside the box (Sutherland and Hodgman's clipping).
double clipped_area(const AreaFieldIndex::Triangle& t, const Box& box) {
    std::array<Point, 8> polygon{t.a, t.b, t.c}, next;  // a triangle clipped by 4 sides: at most 7
    std::size_t n = 3;
    // Keeps what lies on the inner side of a side of the box: coordinate `axis` times `sign`
    // at least `bound` times `sign`.
    const auto clip = [&](int axis, double bound, double sign) {
        std::size_t m = 0;
        for (std::size_t i = 0; i < n; ++i) {
            const Point &p = polygon[i], &q = polygon[(i + 1) % n];
            const double dp = sign * (p[axis] - bound), dq = sign * (q[axis] - bound);
            if (dp >= 0) next[m++] = p;
            if ((dp >= 0) != (dq >= 0)) next[m++] = p + (q - p) * (dp / (dp - dq));
        }
        polygon = next, n = m;
    };
    clip(0, box.xmin, 1), clip(0, box.xmax, -1), clip(1, box.ymin, 1), clip(1, box.ymax, -1);
    double twice = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const Point &p = polygon[i], &q = polygon[(i + 1) % n];
        twice += p.x() * q.y() - q.x() * p.y();
    }
    return std::abs(twice) / 2;
}

// Calls visit(x, y) for the points over the box (rows y in [ymin, ymax), points x in [xmin,
// xmax)) of the triangular lattice of the spacing whose rows start at (x0, y0): half a row
// above it, every other row shifted by half a spacing. Each point is computed from its row and
// column alone, so tiles and faces on one lattice share its points. Rows are kept to [ylo,
// yhi] (within the box's), and span(y, xl, xr) narrows each row to [xl, xr] (within the box's;
// false: no points).
template <class Span, class Visit>
void lattice_rows(const Box& box, double ylo, double yhi, double x0, double y0, double spacing, Span span,
                  Visit visit) {
    const double row_height = spacing * std::sqrt(3.0) / 2;
    ylo = std::max(ylo, box.ymin);
    // (From a row and a column early, for rounding in the first ones' arithmetic.)
    for (double row = std::max(0.0, std::floor((ylo - y0) / row_height - 0.5));; ++row) {
        const double y = y0 + (row + 0.5) * row_height;
        if (!(y <= yhi) || !(y < box.ymax)) break;
        double xl, xr;
        if (y < ylo || !span(y, xl, xr)) continue;
        const double shift = (std::fmod(row, 2.0) == 1 ? 0.5 : 0.0) + 0.25;
        for (double column = std::max(0.0, std::floor((xl - x0) / spacing - shift));; ++column) {
            const double x = x0 + (column + shift) * spacing;
            if (!(x <= xr)) break;
            if (x >= xl && x < box.xmax) visit(x, y);
        }
    }
}

// Field tiles' spacings snap down to a ladder of steps of 2^(1/8) (a lattice's area per point
// then within 19% of what its bound allows): neighbours on one step share one lattice, with no
// seam between them for the mesher to mend.
double ladder(double spacing) {
    constexpr double kSteps = 8;
    return std::exp2(std::floor(std::log2(spacing) * kSteps) / kSteps);
}

// Links each tile's edges to the tile across (by the field's point indices), for tiles
// [first, end).
void link_tiles(std::vector<LatticeTile>& tiles, std::size_t first) {
    std::vector<std::tuple<Index, Index, std::size_t, int>> edges;  // ends, lower first; tile, edge
    for (std::size_t t = first; t < tiles.size(); ++t)
        for (int i = 0; i < 3; ++i) {
            const auto [lo, hi] =
                std::minmax(tiles[t].triangle->corner[i], tiles[t].triangle->corner[(i + 1) % 3]);
            edges.emplace_back(lo, hi, t, i);
        }
    std::sort(edges.begin(), edges.end());
    for (std::size_t j = 0; j + 1 < edges.size(); ++j) {
        const auto& [lo, hi, t, i] = edges[j];
        const auto& [lo2, hi2, u, k] = edges[j + 1];
        if (lo != lo2 || hi != hi2) continue;
        tiles[t].neighbor[static_cast<std::size_t>(i)] = static_cast<long>(u);
        tiles[u].neighbor[static_cast<std::size_t>(k)] = static_cast<long>(t);
    }
}

// The tiles over the domain's box: one at the uniform spacing where the field has no bound (if
// a uniform bound is set), one per field triangle at the spacing of its bound (and of the
// uniform bounds, where they are smaller) over its box, in Hilbert order (each locates its
// points starting from the last point of the tile before).
std::vector<LatticeTile> lattice_tiles(const Box& domain, double spacing, const AreaFieldIndex* field,
                                       double max_edge, double max_area, const std::function<void()>& poll) {
    std::vector<LatticeTile> tiles;
    if (spacing < HUGE_VAL) tiles.push_back({domain, spacing});
    if (!field) return tiles;
    std::vector<LatticeTile> pieces;
    std::vector<double> centres;
    for (const AreaFieldIndex::Triangle& t : field->triangles()) {
        Box box;
        for (const Point* q : {&t.a, &t.b, &t.c}) box.add(*q);
        box = box.clipped(domain);
        if (!box.has_area()) continue;
        pieces.push_back({box, lattice_side(std::min(t.bound, max_area > 0 ? max_area : HUGE_VAL), max_edge),
                          &t, clipped_area(t, domain)});
        centres.push_back((box.xmin + box.xmax) / 2);
        centres.push_back((box.ymin + box.ymax) / 2);
    }
    const std::size_t first = tiles.size();
    for (std::uint32_t k : hilbert_order(centres.data(), pieces.size(), poll)) tiles.push_back(pieces[k]);
    link_tiles(tiles, first);
    return tiles;
}

}  // namespace

// A triangular lattice per tile (see lattice_tiles), kept where it falls in the domain and at
// least half a spacing from its constrained edges, inserted in Hilbert order. Coarser where
// max_points would not hold them all: most of the budget's points then go in as cheap lattice
// points rather than one by one through the mesher's queue.
// The points of lattice_rows(box, x0, y0, spacing) in the domain and at least half a spacing
// from the constrained edges of the face they lie in, in the order lattice_rows visits them,
// found face by face: each face's rows, and in each row the columns between its edges. A
// point on an edge between two faces of the domain is kept once (in the face whose opposite
// corner is the smaller point) and kept clear of both faces' constrained edges; a point on a
// vertex is left out (it would add no point).
void ConstrainedCore::lattice_in_domain_faces(const Box& box, double x0, double y0, double spacing,
                                              const std::function<void()>& poll, std::size_t& candidates,
                                              std::vector<double>& xy) {
    if (!resolves(box, x0, y0, spacing)) return;
    const auto clear_of = [&](Face_handle f, const Point& p) {
        return clear_of_constraints(ct_, f, p, spacing);
    };
    std::vector<std::array<double, 2>> found;
    for (auto f = ct_.finite_faces_begin(); f != ct_.finite_faces_end(); ++f) {
        if (!f->is_in_domain()) continue;
        const std::array<const Point*, 3> corner{&f->vertex(0)->point(), &f->vertex(1)->point(),
                                                 &f->vertex(2)->point()};
        const auto [ylo, yhi] = std::minmax({corner[0]->y(), corner[1]->y(), corner[2]->y()});
        const auto span = [&](double y, double& xl, double& xr) {
            if (poll && ++candidates % kLatticePerPoll == 0) poll();  // (a sliver's rows, pointless)
            return row_span(corner, box, y, xl, xr);
        };
        lattice_rows(box, ylo, yhi, x0, y0, spacing, span, [&](double x, double y) {
            if (poll && ++candidates % kLatticePerPoll == 0) poll();
            const Point p(x, y);
            int on = -1, zeros = 0;
            for (int i = 0; i < 3; ++i) {
                const CGAL::Orientation o = CGAL::orientation(*corner[(i + 1) % 3], *corner[(i + 2) % 3], p);
                if (o == CGAL::RIGHT_TURN) return;  // not in f
                if (o == CGAL::COLLINEAR) on = i, ++zeros;
            }
            if (zeros > 1 || !clear_of(f, p)) return;  // on a vertex, or too near an edge
            if (on >= 0) {  // on the edge opposite corner `on`: f's, or its neighbour's
                const Face_handle g = f->neighbor(on);
                if (ct_.is_infinite(g) || !g->is_in_domain() || !clear_of(g, p)) return;
                if (!(*corner[on] < g->vertex(ct_.mirror_index(f, on))->point())) return;
            }
            found.push_back({y, x});
        });
    }
    std::sort(found.begin(), found.end());  // lattice_rows' order: by row, then column
    xy.reserve(2 * found.size());
    for (const auto& [y, x] : found) xy.push_back(x), xy.push_back(y);
}

void ConstrainedCore::seed_lattice(const std::vector<LatticeTile>& tiles, const AreaFieldIndex* field,
                                   std::size_t max_points, const std::function<void()>& poll) {
    const double room = static_cast<double>(max_points) - static_cast<double>(ct_.number_of_vertices());
    if (tiles.empty() || room < 1) return;
    // The candidates: at most a few times the room (the domain may fill little of its box; the
    // passes below thin the lattice until what is kept fits).
    // Counted in cells of the finest spacing, which can be below the square root of the
    // smallest double (a max_edge of 1e-170).
    double finest = HUGE_VAL, box_cells = 0;
    for (const LatticeTile& tile : tiles) finest = std::min(finest, tile.spacing);
    for (const LatticeTile& tile : tiles) box_cells += tile.area * std::pow(finest / tile.spacing, 2);
    const double fit = std::sqrt(box_cells / (4 * room * std::sqrt(3.0) / 2)) / finest;
    double thinning = fit > 1 ? fit : 1.0;
    // One origin for every tile, so that tiles on one lattice share it.
    double x0 = HUGE_VAL, y0 = HUGE_VAL;
    for (const LatticeTile& tile : tiles) x0 = std::min(x0, tile.box.xmin), y0 = std::min(y0, tile.box.ymin);
    const auto spacing_of = [&](const LatticeTile& tile) {
        return tile.triangle ? ladder(tile.spacing * thinning) : tile.spacing * thinning;
    };
    std::vector<double> xy;
    std::size_t candidates = 0;
    // One tile of one spacing (a uniform bound: the common case): its points are found face by
    // face of the domain, rather than each located in a triangulation whose faces may be
    // slivers across the whole domain (a polygon's, before any point is inside it: locating
    // the lattice's points in a 100k-vertex polygon's took over half its refinement).
    const bool by_faces = tiles.size() == 1 && !tiles[0].triangle && !field;
    for (int pass = 0; pass < 4; ++pass) {
        xy.clear();
        Face_handle hint;
        if (by_faces) {
            lattice_in_domain_faces(tiles[0].box, x0, y0, tiles[0].spacing * thinning, poll, candidates, xy);
            const double kept = static_cast<double>(xy.size() / 2);
            if (kept <= room) break;
            thinning *= std::sqrt(kept / (0.95 * room));
            xy.clear();
            continue;
        }
        for (const LatticeTile& tile : tiles) {
            const double spacing = spacing_of(tile);
            std::array<double, 3> margin{};
            for (std::size_t i = 0; i < 3 && tile.triangle; ++i) {
                const long across = tile.neighbor[i];
                margin[i] = across >= 0 && spacing_of(tiles[static_cast<std::size_t>(across)]) == spacing
                                ? 0.0
                                : 0.5 * spacing;
            }
            const Box& b = tile.box;  // (the points count from the origin, which may be farther)
            if (!resolves(b, x0, y0, spacing)) continue;
            // A sliver of a tile (a long background triangle with a small bound) has rows by
            // the billion and hardly a point in them: the mesher fills it instead (a hull of
            // ten random points under a size of |x| + 1e-3 spent minutes here).
            const double rows = (b.ymax - b.ymin) / (spacing * 0.8660254037844386) + 1;
            const double expected = tile.area / (spacing * spacing * 0.8660254037844386);
            if (rows > 64 * (expected + 1)) continue;
            const auto span = [&](double y, double& xl, double& xr) { return tile.span(y, xl, xr); };
            lattice_rows(b, b.ymin, b.ymax, x0, y0, spacing, span, [&](double x, double y) {
                if (poll && ++candidates % kLatticePerPoll == 0) poll();
                if (tile.triangle ? !tile.inside(x, y, margin)
                                  : field && field->bound_at(Point(x, y)) < HUGE_VAL)
                    return;
                const Point p(x, y);
                const Face_handle f = ct_.locate(p, hint);
                if (ct_.is_infinite(f)) return;
                hint = f;
                if (!f->is_in_domain() || !clear_of_constraints(ct_, f, p, spacing)) return;
                xy.push_back(x);
                xy.push_back(y);
            });
        }
        const double kept = static_cast<double>(xy.size() / 2);
        if (kept <= room) break;
        thinning *= std::sqrt(kept / (0.95 * room));
        xy.clear();
    }
    // Each point goes into a face of the domain, and flips never cross a constraint: the faces
    // around it lie in its region, which is in the domain, and no other face changes. So they
    // are marked here rather than by marking the whole domain again. (A point on a vertex adds
    // none: that vertex may be on the boundary.)
    Face_handle hint;
    for (std::uint32_t k : hilbert_order(xy.data(), xy.size() / 2, poll)) {
        if (poll && ++candidates % kLatticePerPoll == 0) poll();
        const std::size_t before = ct_.number_of_vertices();
        const Vertex_handle v = ct_.insert(point_at(xy.data(), k), hint);
        hint = v->face();
        if (ct_.number_of_vertices() == before) continue;
        auto f = ct_.incident_faces(v), done = f;
        do f->set_in_domain(true);
        while (++f != done);
    }
}

namespace {

// Multiplies every finite vertex's coordinates by 2^k. Exact where no coordinate under- or
// overflows, and then every predicate, and so the triangulation, is unchanged. Returns
// whether it was exact.
bool scale_vertices(ConstrainedTriangulation& ct, int k, const std::function<void()>& poll = {}) {
    if (k == 0) return true;  // (most domains: no pass over the vertices)
    bool exact = true;
    Ticker tick(poll, 1 << 16);
    for (auto v = ct.finite_vertices_begin(); v != ct.finite_vertices_end(); ++v) {
        tick();
        const double x = std::ldexp(v->point().x(), k), y = std::ldexp(v->point().y(), k);
        exact = exact && std::ldexp(x, -k) == v->point().x() && std::ldexp(y, -k) == v->point().y();
        v->set_point(Point(x, y));
    }
    return exact;
}

// The k that scales the domain's largest coordinate into [0.5, 1) by 2^-k, or as near as
// keeping the smallest nonzero coordinate a normal double allows (so the scaling is exact).
int normalizing_exponent(const ConstrainedTriangulation& ct) {
    double big = 0, small = HUGE_VAL;
    for (auto v = ct.finite_vertices_begin(); v != ct.finite_vertices_end(); ++v)
        for (const double c : {std::abs(v->point().x()), std::abs(v->point().y())}) {
            big = std::max(big, c);
            if (c > 0) small = std::min(small, c);
        }
    if (!(big > 0)) return 0;
    int k, ks;
    std::frexp(big, &k);
    std::frexp(small, &ks);  // small >= 2^(ks - 1): times 2^-k it stays >= 2^-1022 for k <= ks + 1021
    return std::min(k, ks + 1021);
}

double domain_area(const ConstrainedTriangulation& ct) {
    double area = 0;
    for (auto f = ct.finite_faces_begin(); f != ct.finite_faces_end(); ++f)
        if (f->is_in_domain())
            area += std::abs(CGAL::area(f->vertex(0)->point(), f->vertex(1)->point(), f->vertex(2)->point()));
    return area;
}

// Points that min_angle alone asks for where constrained edges come close: the bound's sine
// (in [0, 1]) times, for two constrained edges meeting at an angle theta inside the domain,
// 1 / theta, and for a constrained edge facing another (an edge of a domain triangle, and an
// edge at its opposite corner, on the same side) across a gap growing from g0 to g1 over a
// stretch l, the integral of 1 / gap: l ln(g1 / g0) / (g1 - g0). Measured with CGAL's mesher at
// 1 to 20 degrees, wedges take about 2 (bound in radians) / theta points and strips about
// 2.3 (bound) l / gap: this is about half of either, a lower bound to refuse by. `where`
// describes the largest term, at the input's scale (2**k times the coordinates here).
std::string short_repr(double x) {
    char digits[32];
    std::snprintf(digits, sizeof digits, "%.3g", x);
    return digits;
}

struct FeatureEstimate {
    double points = 0, largest = 0;
    std::string where;
};

FeatureEstimate feature_estimate(const ConstrainedTriangulation& ct, Index input_points, double min_angle,
                                 int k) {
    FeatureEstimate out;
    if (!(min_angle > 0) || ct.dimension() < 2) return out;
    const double sine = std::sin(std::min(min_angle, 90.0) * M_PI / 180);
    const auto at = [k](const Point& p) {
        return "(" + python_repr(std::ldexp(p.x(), k)) + ", " + python_repr(std::ldexp(p.y(), k)) + ")";
    };
    // Sixteen ulps of a point's larger coordinate.
    const auto resolution = [](const Point& p) {
        return 16 * DBL_EPSILON * std::max({std::abs(p.x()), std::abs(p.y()), DBL_MIN});
    };
    const auto add = [&](double points, const auto& describe) {
        out.points += points;
        if (points > out.largest) out.largest = points, out.where = describe();
    };
    for (auto v = ct.finite_vertices_begin(); v != ct.finite_vertices_end(); ++v) {
        // Faces around v counter-clockwise: face g spans from edge (v, a) to edge (v, b).
        // From a face that begins at a constrained edge, once around.
        auto g = ct.incident_faces(v);
        const auto first = g;
        while (!g->is_constrained(ct.cw(g->index(v))) && ++g != first) {
        }
        if (!g->is_constrained(ct.cw(g->index(v)))) continue;  // no constrained edge at v
        const auto end = g;
        bool open = false;  // inside a sector that began at a constrained edge, through the domain
        double theta = 0;
        Point a;
        do {
            const int i = g->index(v);
            if (g->is_constrained(ct.cw(i))) open = true, theta = 0, a = g->vertex(ct.ccw(i))->point();
            if (open && (ct.is_infinite(g) || !g->is_in_domain())) open = false;
            if (!open) continue;
            const Point& b = g->vertex(ct.cw(i))->point();
            theta += angle_at(v->point(), g->vertex(ct.ccw(i))->point(), b);
            if (!g->is_constrained(ct.ccw(i))) continue;
            // Edge (v, b) closes the sector. Its far end (at the shorter edge's end) must be wider
            // than the doubles there resolve: a sliver a rounding error wide (a refined hull's
            // boundary points, refined again) takes no points, the mesher cannot split it.
            const double la = CGAL::squared_distance(v->point(), a),
                         lb = CGAL::squared_distance(v->point(), b);
            const Point& end = la < lb ? a : b;
            const double width = std::sqrt(std::min(la, lb)) * std::sin(std::min(theta, M_PI / 2));
            // Two input segments meeting below kMpwMaxAngle, at a gap the doubles resolve at
            // both ends: the rule leaves the faces between their shells unsplit, and the wedge
            // takes a few points per shell, not this term (a wedge of 1e-9 radians, 60 points).
            const bool ruled = theta < kMpwMaxAngle && v->info().index >= 0 &&
                               v->info().index < input_points &&
                               width > std::max(resolution(v->point()), resolution(end));
            if (theta > 0 && theta < M_PI / 3 && width > resolution(end) && !ruled)
                add(sine / theta, [&] {
                    return "constrained edges meeting at an angle of " + short_repr(theta * 180 / M_PI) +
                           " degrees at " + at(v->point());
                });
            open = false;
        } while (++g != end);
    }
    for (auto f = ct.finite_faces_begin(); f != ct.finite_faces_end(); ++f) {
        if (!f->is_in_domain()) continue;
        for (int i = 0; i < 3; ++i) {
            if (!f->is_constrained(i)) continue;
            const Point &p = f->vertex(ct.ccw(i))->point(), &q = f->vertex(ct.cw(i))->point();
            const double length = std::sqrt(CGAL::squared_distance(p, q));
            if (!(length > 0)) continue;
            const double dx = (q.x() - p.x()) / length, dy = (q.y() - p.y()) / length;
            const auto v = f->vertex(i);
            const double h0 = dx * (v->point().y() - p.y()) - dy * (v->point().x() - p.x());
            const double t0 = dx * (v->point().x() - p.x()) + dy * (v->point().y() - p.y());
            auto g = ct.incident_faces(v);
            const auto end = g;
            do {
                const int j = g->index(v);
                const auto u = g->vertex(ct.ccw(j));  // edge (v, u), once per face
                if (!g->is_constrained(ct.cw(j)) || ct.is_infinite(u) || u->point() == p || u->point() == q)
                    continue;
                const double h1 = dx * (u->point().y() - p.y()) - dy * (u->point().x() - p.x());
                const double t1 = dx * (u->point().x() - p.x()) + dy * (u->point().y() - p.y());
                if (!(h0 * h1 > 0) || t0 == t1) continue;
                // The stretch of (v, u) over the edge, and the gaps at its ends.
                const double lo = std::max(std::min(t0, t1), 0.0), hi = std::min(std::max(t0, t1), length);
                if (!(hi > lo)) continue;
                const auto gap = [&](double t) { return std::abs(h0 + (h1 - h0) * (t - t0) / (t1 - t0)); };
                // A gap the doubles do not resolve takes no points: the mesher cannot split it.
                const double floor = resolution(v->point());
                const double g0 = std::max(gap(lo), floor), g1 = std::max(gap(hi), floor);
                if (g0 == floor && g1 == floor) continue;
                const double stretch = hi - lo;
                const double integral = std::abs(g1 - g0) > 1e-9 * std::max(g0, g1)
                                            ? stretch * std::log(g1 / g0) / (g1 - g0)
                                            : stretch / g0;
                // Each facing pair is seen from both sides: half from each.
                add(0.5 * sine * integral, [&] {
                    return "constrained edges " + short_repr(std::ldexp(std::min(g0, g1), k)) +
                           " apart over a stretch of " + short_repr(std::ldexp(stretch, k)) + " near " +
                           at(v->point());
                });
            } while (++g != end);
        }
    }
    return out;
}

// Above this bound the domain is not seeded with a lattice: a point the mesher puts on an edge
// of the lattice splits its two equilateral triangles into four of 30, 60 and 90 degrees,
// which are bad above 30, so that their splits spread through the whole lattice (at 31
// degrees, two and a half times the triangles of a mesh grown from the boundary alone).
constexpr double kLatticeMaxAngle = 30.0;

// Mesher steps without a new point: each pops one element (an encroached edge or a bad
// face), and elements come from points added, so the steps are bounded by the points. Near a
// point closer to an edge than doubles can split, steps may add no point at all.
constexpr std::size_t kStepsPerPoint = 8, kStepsBase = 1000;
// The poll's period, in mesher steps (a few milliseconds).
constexpr std::size_t kStepsPerPoll = 2048;

// The smallest squared circumradius of v's finite faces (CGAL's optimizer's local size).
double min_sq_circumradius(const ConstrainedTriangulation& ct, Vertex_handle v) {
    double smallest = std::numeric_limits<double>::max();
    auto face = ct.incident_faces(v);
    const auto end = face;
    do {
        if (!ct.is_infinite(face)) {
            const Point centre = ct.circumcenter(face);
            smallest = std::min(smallest, CGAL::squared_distance(centre, face->vertex(0)->point()));
        }
    } while (++face != end);
    return smallest;
}

// The vertices' poll period in Lloyd smoothing (a few milliseconds).
constexpr std::size_t kLloydPerPoll = 1024;

// CGAL's Constrained_voronoi_diagram_2::tag_faces_blind, polled: a face is blind when a
// constrained edge separates it from its circumcentre (Lloyd's cells stop at constraints).
void tag_faces_blind(ConstrainedTriangulation& ct, const std::function<void()>& poll) {
    if (ct.dimension() < 2) return;
    Ticker tick(poll, 1 << 16);
    for (auto f = ct.all_faces_begin(); f != ct.all_faces_end(); ++f) tick(), f->set_blind(false);
    const auto oriented_side = ct.geom_traits().oriented_side_2_object();
    for (auto e = ct.finite_edges_begin(); e != ct.finite_edges_end(); ++e) {
        tick();
        if (!ct.is_constrained(*e)) continue;
        for (const ConstrainedTriangulation::Edge& constraint : {*e, ct.mirror_edge(*e)}) {
            const Face_handle seed = constraint.first;
            if (ct.is_infinite(seed) || seed->is_blind() || ct.triangle(seed).is_degenerate()) continue;
            const auto segment = ct.segment(constraint);
            // Blind where the constraint hides the circumcentre, and so on across the faces
            // behind it (CGAL tests a face when it takes it from its stack: the same faces).
            const auto blind = [&](Face_handle f) {
                tick();
                if (f->is_blind() || ct.is_infinite(f)) return false;
                if (oriented_side(segment, ct.triangle(f)) == CGAL::ON_POSITIVE_SIDE) return false;
                f->set_blind(true);
                f->set_blinding_constraint(constraint);
                return true;
            };
            if (blind(seed)) flood({seed}, blind);
        }
    }
}

// Delaunay_mesher_2::mark_facets(ct, seeds, true), polled: the faces connected to a seed
// without crossing a constraint are the domain, but those connected to the infinite face.
void mark_from_seeds(ConstrainedTriangulation& ct, const std::vector<Point>& seeds,
                     const std::function<void()>& poll) {
    if (ct.dimension() < 2 || seeds.empty()) return;
    Ticker tick(poll, 1 << 16);
    for (auto f = ct.all_faces_begin(); f != ct.all_faces_end(); ++f) tick(), f->set_in_domain(false);
    const auto propagate = [&](Face_handle start, bool mark) {
        start->set_in_domain(mark);
        flood({start}, [&](Face_handle g) {
            tick();
            if (g->is_in_domain() == mark) return false;
            g->set_in_domain(mark);
            return true;
        });
    };
    for (const Point& seed : seeds) {
        const Face_handle f = ct.locate(seed);
        if (f != Face_handle()) propagate(f, true);
    }
    propagate(ct.infinite_face(), false);
}

// CGAL's Mesh_2::Mesh_sizing_field, whose sizes it computes in the same way, polled: each
// vertex's size is the mean length of its edges that touch the domain (1 for none), and the size
// at a point the mean of its face's vertices' sizes (of its edge's ends, outside the hull).
class SizingField {
  public:
    using Sizing_field = SizingField;
    SizingField(ConstrainedTriangulation& ct, const std::function<void()>& poll) : ct_(ct) {
        Ticker tick(poll, 1 << 14);
        for (auto v = ct.finite_vertices_begin(); v != ct.finite_vertices_end(); ++v) {
            tick();
            double sum = 0;
            unsigned count = 0;
            auto e = ct.incident_edges(v);
            const auto end = e;
            do {
                if (ct.is_infinite(*e)) continue;
                const Face_handle f = e->first, g = f->neighbor(e->second);
                if (!f->is_in_domain() && !g->is_in_domain()) continue;
                sum += std::sqrt(CGAL::squared_distance(f->vertex(ct.cw(e->second))->point(),
                                                        f->vertex(ct.ccw(e->second))->point()));
                ++count;
            } while (++e != end);
            v->set_sizing_info(count ? sum / count : 1.0);
        }
    }
    double operator()(const Point& p) const {
        const Face_handle f = ct_.locate(p, last_);
        last_ = f;
        if (!ct_.is_infinite(f))
            return (f->vertex(0)->sizing_info() + f->vertex(1)->sizing_info() + f->vertex(2)->sizing_info()) /
                   3.;
        int finite = -1;
        for (int i = 0; i < 3; ++i)
            if (!ct_.is_infinite(f, i)) finite = i;
        return 0.5 * (f->vertex(ct_.cw(finite))->sizing_info() + f->vertex(ct_.ccw(finite))->sizing_info());
    }

  private:
    ConstrainedTriangulation& ct_;
    mutable Face_handle last_;
};

// CGAL's lloyd_optimize_mesh_2 (its Mesh_global_optimizer_2 with Lloyd_move_2 and its defaults:
// convergence 0.001, freeze bound 0.001), but for three things. The vertices move in the order
// of the triangulation's vertex container, not of a std::set of handles (by address, so two runs
// on the same mesh differed in the last bits, and a pickled mesh, rebuilt by running again, did
// not come back identical). Only the points the refinement added move: CGAL moved every
// unconstrained vertex, and an input point it moved left the mesh (its index was no vertex's).
// And it polls.
void lloyd_smooth(ConstrainedTriangulation& ct, int iterations, const std::vector<Point>& seeds,
                  const std::function<void()>& poll) {
    constexpr double kConvergence = 0.001, kSqFreeze = 0.001 * 0.001;
    std::vector<Vertex_handle> moving;  // not frozen yet
    for (auto v = ct.finite_vertices_begin(); v != ct.finite_vertices_end(); ++v)
        if (v->info().index < 0 && !ct.are_there_incident_constraints(v)) moving.push_back(v);
    if (moving.empty()) return;
    const auto initial = static_cast<double>(moving.size());
    const SizingField sizing(ct, poll);
    const CGAL::Mesh_2::Lloyd_move_2<ConstrainedTriangulation, SizingField> lloyd_move;
    // The largest squared moves of an iteration (1% of the vertices), relative to the local
    // size: a min-heap (CGAL keeps a sorted list, whose insertions cost as much as the moves).
    const std::size_t biggest = std::max<std::size_t>(1, moving.size() / 100);
    std::vector<double> big;
    big.reserve(biggest);
    std::size_t moved = std::numeric_limits<std::size_t>::max();
    std::vector<std::pair<Vertex_handle, Point>> moves;
    for (int iteration = 0; iteration < iterations; ++iteration) {
        tag_faces_blind(ct, poll);
        moves.clear();
        big.assign(biggest, 0.0);  // a heap of equal values
        std::size_t kept = 0;
        for (std::size_t j = 0; j < moving.size(); ++j) {
            if (poll && j % kLloydPerPoll == 0) poll();
            const Vertex_handle v = moving[j];
            Kernel::Vector_2 move = CGAL::NULL_VECTOR;
            try {
                move = lloyd_move(v, ct, sizing);
            } catch (const CGAL::Failure_exception&) {
                // A cell of no area at the doubles' resolution (sum_masses != 0): CGAL's own
                // check, before any change; the vertex stays where it is.
            }
            // (A cell's mass can also come out infinite, and the move NaN: stays too.)
            const Point to = v->point() + move;
            if (!std::isfinite(to.x()) || !std::isfinite(to.y())) continue;
            // A move that leaves the domain, or lands on a constrained edge, stays (frozen): CGAL's
            // move is the centroid of the vertex's cell clipped by the constraints it sees, but
            // a cell next to a sliver can put it across the boundary (a hypothesis polygon put
            // a point outside its domain, where it made no triangle). The marks are the
            // iteration's: no vertex has moved yet.
            {
                ConstrainedTriangulation::Locate_type lt;
                int li;
                const Face_handle at = ct.locate(to, lt, li, v->face());
                if (!located_in_domain(ct, lt, at) ||
                    (lt == ConstrainedTriangulation::EDGE && at->is_constrained(li)))
                    continue;
            }
            const double size = move == CGAL::NULL_VECTOR ? 0.0 : min_sq_circumradius(ct, v);
            const double ratio = size > 0 ? move.squared_length() / size : 0.0;
            if (size == 0 || ratio < kSqFreeze) continue;  // frozen
            if (ratio > big.front()) {
                std::pop_heap(big.begin(), big.end(), std::greater<>());
                big.back() = ratio;
                std::push_heap(big.begin(), big.end(), std::greater<>());
            }
            moves.emplace_back(v, to);
            moving[kept++] = v;
        }
        // A few vertices can keep moving for ever: stop once fewer than 1% move and none froze.
        if (moved < 0.01 * initial && moved == kept) break;
        moving.resize(kept);
        double sum = 0;
        for (const double b : big) sum += std::sqrt(b);
        if (sum / static_cast<double>(big.size()) < kConvergence) break;
        kept = 0;
        for (std::size_t j = 0; j < moves.size(); ++j) {
            if (poll && j % kLloydPerPoll == 0) poll();
            const auto& [v, to] = moves[j];
            const double size = v->sizing_info();
            const std::size_t before = ct.number_of_vertices();
            ct.remove(v);
            const Vertex_handle now = ct.insert(to);
            // Onto an existing vertex: the point is gone (it was one the refinement added).
            if (ct.number_of_vertices() != before) continue;
            now->set_sizing_info(size);
            moving[kept++] = now;
        }
        moving.resize(kept);
        moved = kept;
        mark_from_seeds(ct, seeds, poll);
    }
    tag_faces_blind(ct, poll);
}

}  // namespace

RefineResult ConstrainedCore::refine(const RefineParameters& p, const RefinePoll& poll) {
    std::unique_lock lock(mutex_);
    promote();
    if (ct_.dimension() < 2) return {};  // no triangles to refine
    if (rule_ == DomainRule::hull) constrain_hull();
    // The domain is refined scaled by a power of two to coordinates near 1, exactly: so the
    // mesh of a scaled domain is the scaled mesh, and squared lengths and areas neither
    // underflow nor overflow.
    const int k = p.normalize ? normalizing_exponent(ct_) : 0;
    std::function<void()> scale_poll;
    if (poll) scale_poll = [&] { poll(ct_.number_of_vertices(), 0); };
    scale_vertices(ct_, -k, scale_poll);
    const double max_area = scaled_bound(p.max_area, -2 * k), max_edge = scaled_bound(p.max_edge, -k);
    std::unique_ptr<const AreaFieldIndex> field;
    if (p.area_field) field = std::make_unique<const AreaFieldIndex>(*p.area_field, -k, scale_poll);
    // The size bounds' triangle: equilateral, of side `side` (a margin inside the bounds, so that
    // the lattice below meets them). Its number of points over the domain estimates the mesh;
    // the field's lattice's over the field's triangles in the domain's box, where that is more.
    const double side = lattice_side(max_area, max_edge);
    RefineResult result;
    const auto now = static_cast<double>(ct_.number_of_vertices());
    result.estimated_points = now + (side < HUGE_VAL ? domain_area(ct_) / lattice_cell(side) : 0.0);
    const Box box = domain_box(ct_);
    const std::vector<LatticeTile> tiles =
        lattice_tiles(box, side, field.get(), max_edge, max_area, scale_poll);
    if (field) {
        double graded = now;
        for (const LatticeTile& tile : tiles)
            if (tile.triangle) graded += tile.area / lattice_cell(tile.spacing);
        result.estimate_by_field = graded > result.estimated_points;
        result.estimated_points = std::max(result.estimated_points, graded);
    }
    const FeatureEstimate features = feature_estimate(ct_, input_points_, p.min_angle, k);
    if (now + features.points > result.estimated_points) {
        result.estimated_points = now + features.points;
        result.estimate_reason = features.where;
        result.estimate_by_field = false;
    }
    if (result.estimated_points > static_cast<double>(p.max_points) && p.refuse_beyond_budget) {
        scale_vertices(ct_, k);
        result.refinement_complete = false;
        result.beyond_budget = true;
        return result;
    }
    const auto estimate = static_cast<std::size_t>(std::min(result.estimated_points, 1e18));
    // (An interruption from poll leaves this core scaled: the caller drops it.)
    std::function<void()> lattice_poll;
    if (poll) lattice_poll = [&] { poll(ct_.number_of_vertices(), estimate); };
    if (p.min_angle <= kLatticeMaxAngle) seed_lattice(tiles, field.get(), p.max_points, lattice_poll);
    const Criteria criteria(ct_, input_points_, p.min_angle, max_edge, max_area, field.get(),
                            std::max(box.xmax - box.xmin, box.ymax - box.ymin));
    Mesher mesher(ct_, criteria);
    mesher.init();
    // Mesher's own refine_mesh() is this loop without the budgets (one step is one element).
    std::size_t step = 0;
    try {
        for (; !mesher.is_refinement_done() && ct_.number_of_vertices() < p.max_points; ++step) {
            if (p.max_steps ? step >= p.max_steps
                            : step >= kStepsPerPoint * ct_.number_of_vertices() + kStepsBase) {
                result.stalled = p.max_steps == 0;
                break;
            }
            if (poll && step % kStepsPerPoll == 0) poll(ct_.number_of_vertices(), estimate);
            mesher.try_one_step_refine_mesh();
        }
    } catch (const CGAL::Failure_exception& failure) {
        // CGAL 5.5's mesher fails assertions next to angles near 1e-200 radians, sometimes
        // before it changes anything (the mesh so far is then the result), sometimes after
        // (the caller can replay the refinement up to the step before).
        result.refinement_complete = false;
        result.failure = failure.what();
        if (!valid_unlocked()) {
            ct_.clear();
            result.broken_at = static_cast<long long>(step);
            return result;
        }
        if (!scale_vertices(ct_, k) && !valid_unlocked()) {
            result.unscalable = true;
            return result;
        }
        mark_domain_again();
        return result;
    }
    // (Faces left unsplit, their points outside the domain, stall it as steps without a point.)
    if (mesher.dropped() > 0) result.stalled = true;
    result.refinement_complete = mesher.is_refinement_done() && !result.stalled;
    if (p.lloyd_iterations > 0) {
        // Lloyd re-marks the domain after each move, from seeds: give it a point inside each
        // region of the domain as it stands (constrained vertices do not move, so each point
        // stays in its region).
        std::function<void()> lloyd_poll;
        if (poll) lloyd_poll = [&] { poll(ct_.number_of_vertices(), estimate); };
        lloyd_smooth(ct_, p.lloyd_iterations, domain_seeds(lloyd_poll), lloyd_poll);
    }
    // Back to the input's scale: exact unless a point the mesher added falls below the normal
    // doubles there; then the mesh must still be valid (or the caller refines unscaled).
    if (!scale_vertices(ct_, k, lattice_poll) && !valid_unlocked()) result.unscalable = true;
    return result;
}

bool ConstrainedCore::is_valid() const {
    std::shared_lock lock(mutex_);
    return valid_unlocked();
}

bool ConstrainedCore::valid_unlocked() const {
    for (auto v = ct_.finite_vertices_begin(); v != ct_.finite_vertices_end(); ++v)
        if (!std::isfinite(v->point().x()) || !std::isfinite(v->point().y())) return false;
    try {
        return ct_.is_valid();
    } catch (const CGAL::Failure_exception&) {
        return false;
    }
}

namespace {

// core->refine(p, poll); if poll throws (a Ctrl-C), the core is freed on a thread of its own.
RefineResult refine_or_discard(std::unique_ptr<ConstrainedCore>& core, const RefineParameters& p,
                               const RefinePoll& poll) {
    try {
        return core->refine(p, poll);
    } catch (...) {
        free_in_background(std::move(core));
        throw;
    }
}

}  // namespace

std::unique_ptr<ConstrainedCore> refined_copy(const ConstrainedCore& base, const RefineParameters& p,
                                              const RefinePoll& poll, RefineResult& result) {
    // Normalized first; where scaling back breaks the mesh (points it added fall among the
    // subnormal doubles at the input's scale), again at the input's own scale.
    for (const bool normalize : {true, false}) {
        RefineParameters q = p;
        q.normalize = normalize;
        auto core = std::make_unique<ConstrainedCore>(base);
        result = refine_or_discard(core, q, poll);
        if (result.unscalable) continue;
        if (result.broken_at < 0) return core;
        // The steps before the failure, on a fresh copy. The mesher keeps some of its bookkeeping
        // (its clusters) ordered by vertex address, so a copy need not take the same steps:
        // replayed until a replay ends valid (failure or not), each time stopping earlier.
        q.lloyd_iterations = 0;
        q.refuse_beyond_budget = false;
        q.max_steps = static_cast<std::size_t>(result.broken_at);
        bool unscalable = false;
        for (int attempt = 0; attempt < 8 && q.max_steps > 0; ++attempt) {
            core = std::make_unique<ConstrainedCore>(base);
            const RefineResult again = refine_or_discard(core, q, poll);
            if ((unscalable = again.unscalable)) break;
            if (again.broken_at < 0 && core->is_valid()) return core;
            // Half as far each time: a replay that breaks again may break anywhere before.
            if (again.broken_at >= 0)
                q.max_steps = std::min(q.max_steps, static_cast<std::size_t>(again.broken_at));
            q.max_steps /= 2;
        }
        if (unscalable) continue;
        return std::make_unique<ConstrainedCore>(base);
    }
    return std::make_unique<ConstrainedCore>(base);  // not reached: unscaled, nothing breaks
}

}  // namespace pydelaunay
