// The constrained pipeline (triangulate_constrained): what it is asked to do, its budgets, and
// what it returns. No CGAL here: the batch and the bindings include it without the
// triangulation's headers (pybind11's inline code must not see -UNDEBUG, see CMakeLists.txt).
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "pydelaunay/index.hpp"

namespace pydelaunay {

// -- budgets ------------------------------------------------------------------------------------

// Midpoint splitting cascades forever at small input angles: conforming stops after
// kConformingPointsPerInput points per input point and segment, plus kConformingPointsBase.
inline constexpr std::size_t kConformingPointsPerInput = 10;
inline constexpr std::size_t kConformingPointsBase = 1000;
// Refinement without an explicit max_points stops after this many added points.
inline constexpr std::size_t kMaxAddedPoints = 10'000'000;

// The conforming budget, in points, of n points and s segments.
inline std::size_t conforming_budget(std::size_t n, std::size_t s) {
    return kConformingPointsPerInput * (n + s) + kConformingPointsBase;
}

// -- options ------------------------------------------------------------------------------------

// Which faces make the domain.
enum class DomainRule {
    hull,      // every triangle of the convex hull
    enclosed,  // what segments enclose: no path from the outside crosses no segment (Triangle's -p)
    nesting,   // odd nesting level between rings (CGAL's polygon triangulation example)
};

enum class Conforming { none, delaunay, gabriel };

// What crossing or overlapping segments do: split where they meet, or raise
// IntersectingConstraints (named raise_ for Python, where raise is a keyword).
enum class IntersectionPolicy { split, raise_ };

// An area bound that varies over the domain (Triangle's -r -a, with the mesh being refined as
// the background): a background of triangles, each with its own bound. A refined triangle is
// bounded by the background triangle that holds its centroid (the smallest bound where the
// centroid is on an edge or vertex shared by several; none where it is in none), on top of
// max_area and max_edge. Triangles may overlap or leave gaps; those of no area hold nothing.
struct AreaField {
    std::vector<double> points;    // (x, y) interleaved
    std::vector<Index> triangles;  // triples of indices into the points
    std::vector<double> max_area;  // one per triangle; <= 0 or NaN: no bound there
    // What messages call the field (the refusal of a field beyond the point budget).
    std::string name = "triangle_max_area";
};

struct ConstrainedOptions {
    DomainRule domain = DomainRule::hull;
    Conforming conforming = Conforming::none;  // skipped when refining: the mesh conforms anyway
    IntersectionPolicy on_intersection = IntersectionPolicy::split;
    std::vector<double> holes;  // hole seeds, (x, y) interleaved
    bool refine = false;        // then ConstrainedCore::refine with the parameters below
    double min_angle = 20.0, max_area = 0.0, max_edge = 0.0;  // bounds <= 0: none
    std::optional<AreaField> area_field;                      // none: max_area alone
    // In all. None: the points built + kMaxAddedPoints, and bounds that need more are refused
    // (std::invalid_argument naming the bound and the estimate) before any work.
    std::optional<std::size_t> max_points;
    int lloyd_iterations = 0;
};

// Two input segments cross or overlap under IntersectionPolicy::raise_. The message names the
// first pair (lowest first), a point where they meet, and how many other pairs do.
struct IntersectingConstraints : std::invalid_argument {
    using std::invalid_argument::invalid_argument;
};

// -- results ------------------------------------------------------------------------------------

struct CdtArrays {
    std::vector<double> added_points;  // (x, y) of the points CGAL added, in index order
    std::vector<Index> simplices;
    std::vector<Index> points_outside_domain;  // input points in no domain triangle, in order
};

// Per domain triangle, in the rows of CdtArrays::simplices: the triangle across each side (side
// i is opposite corner i; -1 across the domain's boundary), whether that side is constrained,
// and the triangle's region (connected across unconstrained sides, numbered in row order).
// (The edge table is mesh_data's.)
struct CdtFaceArrays {
    std::vector<Index> neighbors, region;
    std::vector<std::uint8_t> is_constrained;
};

// Pieces of constraint: consecutive vertices along each constraint, ends lower first, and the
// input segment each came from.
struct CdtPieces {
    std::vector<Index> constraint_edges, constraint_source;
};

class ConstrainedCore;

// A built triangulation's queries, on a core that no one changes any more (so copies share it).
// Its functions live with the core, behind CGAL's headers.
class CdtQueries {
  public:
    explicit CdtQueries(std::shared_ptr<const ConstrainedCore> core = nullptr) : core_(std::move(core)) {}
    CdtFaceArrays face_arrays() const;
    CdtPieces constraint_pieces() const;
    // Row of a domain triangle containing each query point, -1 outside the domain.
    void find_simplex(const double* xy, std::size_t n, Index* out) const;
    // The piecewise-linear interpolation over the whole triangulation (domain or not) of
    // `width` values per point (values[width * index], `rows` of them: at least one per point,
    // or std::invalid_argument) at each query point; beyond the hull, along the hull edge
    // located there. Query k is point pick[k] of xy, and its values go to row pick[k] of out.
    // On every core.
    void interpolate(const double* xy, std::size_t n, const double* values, std::size_t rows,
                     std::size_t width, double* out, const Index* pick) const;

  private:
    std::shared_ptr<const ConstrainedCore> core_;
};

// What triangulate_constrained makes: the triangulation (its queries) and what the caller
// reports about it.
struct CdtResult {
    CdtQueries core;
    std::vector<Index> vertex_of_point;       // per input point, as for DelaunayCore
    CdtArrays arrays;                         // the core's arrays()
    std::vector<Index> holes_outside_domain;  // hole seeds that removed nothing
    bool conforming_complete = true;          // every constrained edge conforms (when asked)
    bool refinement_complete = true;          // every criterion met within the budget
    bool refinement_stalled = false;          // stopped after steps that added no point
    std::string refine_failure;               // CGAL's message where its mesher failed, else empty
};

// Called every few milliseconds of the pipeline with the work done and the work estimated, in
// points and segments inserted plus points added by refinement; it may throw to stop (a Ctrl-C):
// the exception leaves the pipeline, and nothing it made survives.
using PipelineProgress = std::function<void(std::size_t done, std::size_t total)>;

// The constrained pipeline, for ConstrainedDelaunay and the polygon batch alike: builds the n
// points and s segments (index pairs, already checked; segment t reported as the source of its
// pieces as sources[t], or t without sources), raises IntersectingConstraints on crossings when
// asked, makes the edges conforming, marks the domain, and refines it.
CdtResult triangulate_constrained(const double* xy, std::size_t n, const Index* segments, std::size_t s,
                                  const Index* sources, const ConstrainedOptions& options,
                                  const PipelineProgress& progress = {});

}  // namespace pydelaunay
