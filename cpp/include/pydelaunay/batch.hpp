// Batches of independent triangulations on a thread pool: every set is triangulated by the very
// core a single triangulation uses, and the results are gathered into flat ragged arrays.
// No CGAL here, so the bindings that include it compile quickly.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "pydelaunay/constrained_pipeline.hpp"
#include "pydelaunay/index.hpp"
#include "pydelaunay/parallel.hpp"

namespace pydelaunay {

// Set k is the points [offsets[k], offsets[k + 1]) of xy (x, y interleaved), offsets[0] == 0.
// A set with skip[k] != 0 (already known to be bad) is left out: no faces, vertex_of_point -1.
struct RaggedSets {
    const double* xy = nullptr;
    const Offset* offsets = nullptr;
    std::size_t count = 0;
    const std::uint8_t* skip = nullptr;

    std::size_t size(std::size_t k) const { return static_cast<std::size_t>(offsets[k + 1] - offsets[k]); }
    std::size_t total() const { return static_cast<std::size_t>(offsets[count]); }
    const double* set(std::size_t k) const { return xy + 2 * offsets[k]; }
    bool skipped(std::size_t k) const { return skip != nullptr && skip[k] != 0; }
};

// Per-set rows of one output, concatenated in set order (set k is row k of the Ragged).
template <class T>
using RaggedRows = Ragged<T, Offset, std::vector<T>>;

enum class ErrorKind : std::uint8_t { value, cgal, memory, intersection, other };

// Why set `set` has no result (for ErrorKind::intersection, IntersectingConstraints' message).
struct SetError {
    std::size_t set = 0;
    ErrorKind kind = ErrorKind::other;
    std::string message;
};

struct DelaunayBatch {
    std::vector<Index> vertex_of_point;   // per input point, local to its set
    std::vector<std::int8_t> dimensions;  // per set; -1 for a skipped or failed set
    RaggedRows<Index> simplices;          // width 3, local point indices
    std::vector<Index> neighbors;         // width 3, local rows, with the simplices' offsets
    RaggedRows<Index> hull_loops;         // width 1, each set's FaceArrays::hull_loop
    std::vector<SetError> errors;         // ascending set
};

// Triangulates every set exactly as DelaunayCore::insert does alone, on `workers` threads (0:
// every core); poll as for run_blocks, with the number of sets done.
DelaunayBatch triangulate_many(const RaggedSets& sets, unsigned workers, const BatchPoll& poll);

// Checks a pickled batch's triangles as triangulate_many and triangulate_polygons make them (the
// compiled helpers index by them, trusting them): the points of every set not skipped are
// finite; in every set, each triangle has three different corners among its points, and its
// neighbours (-1 or its set's rows, local) pair up: the triangle across an edge holds that edge
// the other way round and has this one across it. simplices and neighbors are (r, 3) with the
// simplex_offsets (sets.count + 1 entries, from 0 to r, not decreasing: checked already). Throws
// std::invalid_argument naming the array, its first bad row (batch-wide) and the set.
void check_batch_triangles(const RaggedSets& sets, const Index* simplices, const Offset* simplex_offsets,
                           const Index* neighbors);

// Checks a pickled batch's vertex_of_point (local indices; set k is [offsets[k], offsets[k + 1])):
// in a set not skipped, each point's entry is a kept point no higher than it; elsewhere -1 too.
// Throws std::invalid_argument naming the array (`name`), the row and the set.
void check_vertex_of_point(const std::string& name, const Index* vertex_of_point, const Offset* offsets,
                           std::size_t sets, const std::uint8_t* skip);

struct PolygonBatch {
    std::vector<Index> vertex_of_point;        // per input point, local to its polygon
    RaggedRows<double> added_points;           // width 2: the points CGAL added, per polygon
    RaggedRows<Index> simplices;               // width 3, the domain's triangles, local indices
    std::vector<Index> neighbors;              // width 3, with the simplices' offsets
    std::vector<std::uint8_t> is_constrained;  // width 3, with the simplices' offsets
    // Per polygon, as CdtResult's (0 for a skipped or failed polygon, but conforming_complete).
    std::vector<std::uint8_t> refinement_complete;
    std::vector<std::uint8_t> refine_failed;        // CGAL's mesher failed (the mesh so far kept)
    std::vector<std::uint8_t> conforming_complete;  // every constrained edge could be split
    std::vector<SetError> errors;
};

// Each polygon (its points, and its segments segments[2 * segment_offsets[k] ..] as local index
// pairs) through triangulate_constrained with these options.
PolygonBatch triangulate_polygons(const RaggedSets& polygons, const Index* segments,
                                  const Offset* segment_offsets, const ConstrainedOptions& options,
                                  unsigned workers, const BatchPoll& poll);

}  // namespace pydelaunay
