// The one CGAL kernel and triangulation type the core is built on.
#pragma once

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_data_structure_2.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>

#include "pydelaunay/exact.hpp"  // before any exact arithmetic is instantiated
#include "pydelaunay/extent.hpp"
#include "pydelaunay/index.hpp"

namespace pydelaunay {

// Exact predicates, inexact constructions: every orientation and in-circle test is exact.
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_2;

// The kernel with semi-static filters for a triangulation's two hot predicates. Epick's static
// filters derive an error bound for every orientation and in-circle test from the coordinate
// differences of its points; while bound(extent) is in force, one bound derived from the extent
// (no coordinate difference within it can be larger) serves every test of points inside it,
// so a test is the determinant and one comparison. Close calls, and every test while unbound,
// go to Epick's own predicates (its static filter, then exact arithmetic): the signs are exactly
// Epick's either way. The bounds are CGAL's (Static_filters/Orientation_2.h and
// Side_of_oriented_circle_2.h) evaluated at the extent's width and height, with the same
// ranges outside which they could underflow or overflow (then unbound).
//
// Only insertion binds it (BoundPredicates in insertion.hpp): every point its predicates see is
// a vertex or the point being inserted. Queries may come from anywhere, so they run unbound.
class FilteredKernel : public Kernel {
  public:
    class Orientation_2 {
      public:
        explicit Orientation_2(double eps) : eps_(eps) {}
        CGAL::Orientation operator()(const Point& p, const Point& q, const Point& r) const {
            if (eps_ > 0) {
                const double det = (q.x() - p.x()) * (r.y() - p.y()) - (q.y() - p.y()) * (r.x() - p.x());
                if (det > eps_) return CGAL::POSITIVE;
                if (det < -eps_) return CGAL::NEGATIVE;
            }
            return Kernel().orientation_2_object()(p, q, r);
        }

      private:
        double eps_;
    };

    class Side_of_oriented_circle_2 {
      public:
        explicit Side_of_oriented_circle_2(double eps) : eps_(eps) {}
        CGAL::Oriented_side operator()(const Point& p, const Point& q, const Point& r, const Point& t) const {
            if (eps_ > 0) {  // the determinant exactly as Epick's static filter computes it
                const double qpx = q.x() - p.x(), qpy = q.y() - p.y();
                const double rpx = r.x() - p.x(), rpy = r.y() - p.y();
                const double tpx = t.x() - p.x(), tpy = t.y() - p.y();
                const double tqx = t.x() - q.x(), tqy = t.y() - q.y();
                const double rqx = r.x() - q.x(), rqy = r.y() - q.y();
                const double det = CGAL::determinant(qpx * tpy - qpy * tpx, tpx * tqx + tpy * tqy,
                                                     qpx * rpy - qpy * rpx, rpx * rqx + rpy * rqy);
                if (det > eps_) return CGAL::ON_POSITIVE_SIDE;
                if (det < -eps_) return CGAL::ON_NEGATIVE_SIDE;
            }
            return Kernel().side_of_oriented_circle_2_object()(p, q, r, t);
        }

      private:
        double eps_;
    };

    Orientation_2 orientation_2_object() const { return Orientation_2(orientation_eps_); }
    Side_of_oriented_circle_2 side_of_oriented_circle_2_object() const {
        return Side_of_oriented_circle_2(incircle_eps_);
    }

    // Bounds for tests whose points all lie in `e` (unbound if e is empty or too small or
    // large for the bounds to hold; a NaN fails every range check).
    void bound(const Extent& e) {
        double lo = e.xmax - e.xmin, hi = e.ymax - e.ymin;  // rounding keeps every difference below
        if (lo > hi) std::swap(lo, hi);
        unbound();
        if (lo >= 1e-146 && hi < 1e153) orientation_eps_ = 8.8872057372592798e-16 * lo * hi;
        if (lo >= 1e-73 && hi < 1e76) incircle_eps_ = 8.8878565762001373e-15 * lo * hi * (hi * hi);
    }
    void unbound() { orientation_eps_ = incircle_eps_ = 0; }

  private:
    double orientation_eps_ = 0, incircle_eps_ = 0;
};

// A vertex's index into `points`: input points keep theirs; points CGAL adds (constraint
// crossings, refinement) start at -1 and are numbered after the input. (CGAL leaves a bare
// int info uninitialized.)
struct VertexIndex {
    Index index = -1;
    Index rank = 0;  // the order of insertion into a DelaunayCore, which numbers faces by it
};

// A face's row in `simplices`; -1 until numbered, and always -1 for infinite faces. (CGAL
// leaves a bare int info uninitialized.) Fits in the face's padding: a face stays 56 bytes.
struct FaceRow {
    Index row = -1;
};

// Vertex info: the input index of the point. Face info: its FaceRow, so neighbours and
// point location map straight to output rows.
using VertexBase = CGAL::Triangulation_vertex_base_with_info_2<VertexIndex, Kernel>;
using FaceBase = CGAL::Triangulation_face_base_with_info_2<FaceRow, Kernel>;
using Tds = CGAL::Triangulation_data_structure_2<VertexBase, FaceBase>;
using DelaunayTriangulation = CGAL::Delaunay_triangulation_2<FilteredKernel, Tds>;

// Point i of an array of (x, y) pairs.
inline Point point_at(const double* xy, std::size_t i) { return Point(xy[2 * i], xy[2 * i + 1]); }

}  // namespace pydelaunay
