// What the constrained pipeline (triangulate_constrained) is asked to do, and its budgets. No
// CGAL here: the batch and the bindings include it without the triangulation's headers.
#pragma once

#include <cstddef>
#include <optional>
#include <stdexcept>
#include <vector>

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

struct ConstrainedOptions {
    DomainRule domain = DomainRule::hull;
    Conforming conforming = Conforming::none;  // skipped when refining: the mesh conforms anyway
    IntersectionPolicy on_intersection = IntersectionPolicy::split;
    std::vector<double> holes;  // hole seeds, (x, y) interleaved
    bool refine = false;        // then ConstrainedCore::refine with the parameters below
    double min_angle = 20.0, max_area = 0.0, max_edge = 0.0;  // bounds <= 0: none
    std::optional<std::size_t> max_points;  // in all; none: the points built + kMaxAddedPoints
    int lloyd_iterations = 0;
};

// Two input segments cross or overlap under IntersectionPolicy::raise_. The message names the
// first pair (lowest first), a point where they meet, and how many other pairs do.
struct IntersectingConstraints : std::invalid_argument {
    using std::invalid_argument::invalid_argument;
};

}  // namespace pydelaunay
