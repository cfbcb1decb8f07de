// Convex Voronoi cells intersected with a polygonal domain (with holes): polygons in parts.
// Plain C++ over arrays (the exact decisions link to predicates.cpp), no CGAL.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "pydelaunay/index.hpp"
#include "pydelaunay/parallel.hpp"

namespace pydelaunay {

// Polygons with holes, nested as in GeoArrow: cell -> parts -> rings -> coordinates. Each part
// is its exterior ring (counter-clockwise) then its holes (clockwise); rings are not closed.
struct MultiPolygons {
    std::vector<Index> cell_offsets{0};
    std::vector<Index> part_offsets{0};
    std::vector<Index> ring_offsets{0};
    std::vector<double> coords;
    std::vector<double> areas;  // of each cell, holes subtracted
};

// A polygonal domain by its boundary edges, each directed with the domain on its left.
struct Domain {
    const double* xy;
    const Index* edges;  // (e, 2) indices into xy
    std::size_t e;
};

// Intersects each of n convex cells (rings of (x, y) points, as convex_cells makes them) with
// the domain. `probe_inside[c]` says whether the centroid of cell c's vertices lies in the
// domain: it decides the cells whose boundary no domain edge crosses. `watch` counts the cells.
MultiPolygons clip_cells_to_domain(RaggedView<double> cells, std::size_t n, const Domain& domain,
                                   const std::uint8_t* probe_inside, Watch& watch);

}  // namespace pydelaunay
