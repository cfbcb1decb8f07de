// Snap rounding of a set of segments to the doubles: the arrangement of the constraints made
// exact before it is triangulated.
//
// Every proper crossing of two segments is computed exactly and rounded to the nearest double
// point; each such point and each input point is a hot pixel, whose cell is the set of points
// that round to it (the box between the midpoints to the neighbouring doubles). Each segment then
// becomes the chain of the centres of the hot pixels whose cell it meets, in order along it
// (Greene and Hobby's snap rounding, on the grid of doubles). So every piece of a chain lies
// within one cell of its segment, an input point exactly on a segment is a vertex of its chain,
// a crossing that is a double comes out exact, and the chains cross only at shared vertices.
#pragma once

#include <cstddef>
#include <functional>
#include <vector>

#include "pydelaunay/index.hpp"

namespace pydelaunay {

struct SnapRounding {
    // (k, 2): the hot pixels that are no input point (rounded crossings), numbered n + j.
    std::vector<double> added;
    // Segment t's chain is chain[chain_offsets[t], chain_offsets[t + 1]): point indices (below n:
    // the input points, as vertex_of_point names them; n + j: added point j), from its first end
    // to its second.
    std::vector<Index> chain_offsets;
    std::vector<Index> chain;
};

// The n points xy, with vertex_of_point naming each one's first copy; s segments as pairs of
// point indices (distinct ends, no zero-length segment). `extra` (e, 2) are further hot pixels
// (added as points where they are no input point). `poll`, if given, is called every few
// milliseconds of work and may throw to stop it (a Ctrl-C).
SnapRounding snap_round(const double* xy, std::size_t n, const Index* vertex_of_point, const Index* segments,
                        std::size_t s, const std::vector<double>& extra = {},
                        const std::function<void()>& poll = {});

}  // namespace pydelaunay
