// Voronoi cells clipped to a convex polygon: from the Voronoi topology, or straight from the
// triangulation. Plain C++ over arrays, no CGAL.
#pragma once

#include <cstddef>
#include <vector>

#include "pydelaunay/index.hpp"
#include "pydelaunay/parallel.hpp"
#include "pydelaunay/triangulation_view.hpp"

namespace pydelaunay {

// Cell geometry: the input for clipping cells.
struct CellInput {
    const double* xy;  // the n sites
    std::size_t n;
    Graph neighbors;            // for each site, the sites whose bisectors bound its cell
    RaggedView<Index> regions;  // for each site, its Voronoi vertices (-1 first: unbounded)
    const double* vertices;     // Voronoi vertex coordinates
};

// One counter-clockwise ring per site, empty where the site's cell is: ring r is the points
// offsets[r] to offsets[r + 1] - 1, (x, y) interleaved in values.
struct Cells {
    Ragged<double> rings;
    std::vector<double> areas;
};

// Each site's Voronoi cell intersected with the convex counter-clockwise polygon `clip` (k
// vertices). `watch` counts the cells done.
Cells convex_cells(const CellInput& cells, const double* clip, std::size_t k, Watch& watch);

// The same cells straight from a triangulation (dimension 2), without the Voronoi topology:
// each fan's circumcentres are its corners. The cells of duplicates are empty.
Cells triangulation_cells(const TriangulationView& tri, const double* clip, std::size_t k, Watch& watch);

}  // namespace pydelaunay
