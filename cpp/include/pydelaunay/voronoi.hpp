// The Voronoi diagram from the arrays of a Delaunay triangulation, and its cells clipped to a
// region. Plain C++ over arrays: no CGAL here (the cocircularity test links to predicates.cpp).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "pydelaunay/buffer.hpp"

namespace pydelaunay {

using Index = std::int32_t;

// Rows of varying length: row r is values[offsets[r]:offsets[r + 1]].
template <class T>
struct Ragged {
    std::vector<Index> offsets{0};
    Buffer<T> values;
};

// A triangulation's arrays in the layout of scipy.spatial.Delaunay (see delaunay.hpp).
struct TriangulationView {
    const double* xy;  // n points, x and y interleaved
    std::size_t n;
    const Index* simplices;  // m counter-clockwise triangles
    const Index* neighbors;  // neighbors[3j + i] is opposite simplices[3j + i], -1 on the hull
    std::size_t m;
    const Index* vertex_of_point;  // the kept point standing for each point (itself if kept)
};

struct VoronoiTopology {
    // Voronoi vertex of each triangle: triangles whose circumcircles coincide (exactly
    // cocircular neighbours) share one. Vertices are numbered by their lowest triangle.
    std::vector<Index> triangle_vertex;
    std::vector<Index> vertex_triangle;  // the lowest triangle of each Voronoi vertex
    std::vector<double> vertices;        // its circumcentre (x, y interleaved)
    // One ridge per Delaunay edge whose two Voronoi vertices differ: the two points, the two
    // vertices (-1 first for the ray of a hull edge).
    std::vector<Index> ridge_points;
    std::vector<Index> ridge_vertices;
    // For every point, its Voronoi vertices counter-clockwise, led by -1 when the region is
    // unbounded; empty for duplicates.
    Ragged<Index> regions;
};

VoronoiTopology voronoi_topology(const TriangulationView& tri);

// Borrowed rows of varying length, as in Ragged.
template <class T>
struct RaggedView {
    const Index* offsets;
    const T* values;
};

// Cell geometry: the input for clipping cells.
struct CellInput {
    const double* xy;  // the n sites
    std::size_t n;
    RaggedView<Index> neighbors;  // for each site, the sites whose bisectors bound its cell
    RaggedView<Index> regions;    // for each site, its Voronoi vertices (-1 first: unbounded)
    const double* vertices;       // Voronoi vertex coordinates
};

// Each site's Voronoi cell intersected with the convex counter-clockwise polygon `clip` (k
// vertices): one counter-clockwise ring per site, empty where the intersection is; `areas`
// receives their areas.
Ragged<double> convex_cells(const CellInput& cells, const double* clip, std::size_t k,
                            std::vector<double>& areas);

// The same cells straight from a triangulation (dimension 2), without the Voronoi topology:
// each fan's circumcentres are its corners. The cells of duplicates are empty.
Ragged<double> triangulation_cells(const TriangulationView& tri, const double* clip, std::size_t k,
                                   std::vector<double>& areas);

// Polygons with holes, nested as in GeoArrow: cell -> parts -> rings -> coordinates. Each part
// is its exterior ring (counter-clockwise) then its holes (clockwise); rings are not closed.
struct MultiPolygons {
    std::vector<Index> cell_parts{0};
    std::vector<Index> part_rings{0};
    std::vector<Index> ring_coords{0};
    std::vector<double> coords;
    std::vector<double> areas;  // of each cell, holes subtracted
};

// A polygonal domain by its boundary edges, each directed with the domain on its left.
struct Domain {
    const double* xy;
    const Index* edges;  // (e, 2) indices into xy
    std::size_t e;
};

// Intersects each convex cell (rings from convex_cells) with the domain. `probe_inside[c]`
// says whether the centroid of cell c's vertices lies in the domain: it decides the cells
// whose boundary no domain edge crosses.
// Cells are rings of (x, y) points: cell c is points offsets[c] to offsets[c + 1] - 1.
MultiPolygons clip_cells_to_domain(RaggedView<double> cells, std::size_t n, const Domain& domain,
                                   const std::uint8_t* probe_inside);

}  // namespace pydelaunay
