// The constrained Delaunay triangulation core: CGAL's Constrained_triangulation_plus_2 over a
// Constrained_Delaunay_triangulation_2, with the face and vertex bases Mesh_2 needs.
#pragma once

// CGAL 5.5's Mesh_2 headers (Constrained_voronoi_diagram_2.h) use its macros without it.
#include <CGAL/triangulation_assertions.h>
//
#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Constrained_triangulation_plus_2.h>
#include <CGAL/Delaunay_mesh_face_base_2.h>
#include <CGAL/Delaunay_mesh_vertex_base_2.h>

#include <cstddef>
#include <cstdint>
#include <map>
#include <shared_mutex>
#include <utility>
#include <vector>

#include "pydelaunay/kernel.hpp"

namespace pydelaunay {

using CdtVertexBase = CGAL::Triangulation_vertex_base_with_info_2<VertexIndex, Kernel,
                                                                  CGAL::Delaunay_mesh_vertex_base_2<Kernel>>;
// is_in_domain() (from Mesh_2's face base) marks the faces of the domain; FaceRow their rows.
using CdtFaceBase = CGAL::Delaunay_mesh_face_base_2<
    Kernel, CGAL::Triangulation_face_base_with_info_2<
                FaceRow, Kernel, CGAL::Constrained_Delaunay_triangulation_face_base_2<Kernel>>>;
using CdtTds = CGAL::Triangulation_data_structure_2<CdtVertexBase, CdtFaceBase>;
using Cdt = CGAL::Constrained_Delaunay_triangulation_2<Kernel, CdtTds, CGAL::Exact_predicates_tag>;
using ConstrainedTriangulation = CGAL::Constrained_triangulation_plus_2<Cdt>;

// Which faces make the domain.
enum class DomainRule {
    hull,      // every triangle of the convex hull
    enclosed,  // what segments enclose: no path from the outside crosses no segment (Triangle's -p)
    nesting,   // odd nesting level between rings (CGAL's polygon triangulation example)
};

struct CdtArrays {
    std::vector<double> added_points;  // (x, y) of the points CGAL added, in index order
    std::vector<Index> simplices, neighbors, region;
    std::vector<std::uint8_t> is_constrained;
    std::vector<Index> constraint_edges, constraint_source;
};

// Two input segments that cross or overlap; `at` is a crossing point (or one end of the overlap).
struct Crossing {
    Index first, second;
    double x, y;
};

class ConstrainedCore {
  public:
    ConstrainedCore() = default;
    ConstrainedCore(const ConstrainedCore& other);
    ConstrainedCore& operator=(const ConstrainedCore&) = delete;

    // Inserts the n points and the s segments (pairs of indices into the points, already
    // checked). vertex_of_point as for DelaunayCore. Segment t is reported as the source of
    // its pieces as sources[t], or t when sources is null.
    void build(const double* xy, std::size_t n, const Index* segments, std::size_t s, Index* vertex_of_point,
               const Index* sources = nullptr);

    // Pairs of segments that cross or overlap (distinct segments only), lowest first.
    std::vector<Crossing> crossings() const;

    // Marks the domain; the hole seeds' regions are removed from it. Returns the seeds that
    // fell outside the domain as it stood (they removed nothing).
    std::vector<Index> mark_domain(DomainRule rule, const double* seeds, std::size_t h);
    std::vector<Index> mark_domain_unlocked(DomainRule rule, const double* seeds, std::size_t h);

    // Gives the points CGAL added their indices, numbers the domain's faces, writes the arrays.
    CdtArrays arrays();

    Index number_of_points() const { return next_index_; }

    // Row of a domain triangle containing each query point, -1 outside the domain.
    void find_simplex(const double* xy, std::size_t n, Index* out) const;

    // Splits constrained edges until they are Delaunay (gabriel = false) or Gabriel edges, up
    // to max_points points. Returns whether every constrained edge conforms.
    bool make_conforming(bool gabriel, std::size_t max_points);

    // Refines the domain with CGAL's Delaunay_mesher_2: smallest angle at least min_angle
    // degrees, and where bounds are positive, areas and edge lengths below them. Stops after
    // max_points points in all. Then lloyd_iterations of Lloyd smoothing. Returns whether the
    // mesher finished (false when the point budget ran out). With a size bound, the domain is
    // first seeded with a triangular lattice just inside the bound, so the mesher only has
    // to repair what the lattice leaves near the boundary.
    bool refine(double min_angle, double max_area, double max_edge, std::size_t max_points,
                int lloyd_iterations);

  private:
    void number_added_points();
    void seed_lattice(double spacing, std::size_t max_points);
    void constrain_hull();
    std::vector<Point> domain_seeds() const;  // a point inside each region of the domain
    Index source_of_constraint(ConstrainedTriangulation::Vertex_handle front,
                               ConstrainedTriangulation::Vertex_handle back) const;
    std::vector<Index> sources_of_edge(ConstrainedTriangulation::Vertex_handle a,
                                       ConstrainedTriangulation::Vertex_handle b) const;

    ConstrainedTriangulation ct_;
    Index input_points_ = 0;
    Index next_index_ = 0;
    // The lowest input segment with these end points (vertex indices, lower first): the source
    // of every piece of a constraint, found again after copies and refinement.
    std::map<std::pair<Index, Index>, Index> segment_of_ends_;
    // How the domain was marked, to mark it again after points are added.
    DomainRule rule_ = DomainRule::hull;
    std::vector<double> hole_seeds_;
    mutable std::shared_mutex mutex_;
};

}  // namespace pydelaunay
