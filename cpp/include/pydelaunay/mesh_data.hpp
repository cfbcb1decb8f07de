// What a solver reads beside the triangles (markers, provenance, boundary facets), from a
// constrained triangulation's arrays in one pass. Plain C++, no CGAL: it reads the domain's
// triangles and the constraint pieces, never the triangulation itself.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "pydelaunay/index.hpp"

namespace pydelaunay {

// "None": no array shorter than 2**31 accepts it as an index (mesh_data.NO_INDEX).
inline constexpr Index kNoIndex = INT32_MIN;

// Borrowed input, already checked (check_mesh_data_input says what must hold).
struct MeshDataInput {
    const Index* simplices = nullptr;  // (m, 3) counter-clockwise, domain triangles only
    const Index* neighbors = nullptr;  // (m, 3) the triangle across side i (-1: none), reciprocal
    std::size_t triangles = 0;
    std::size_t points = 0;               // of the mesh
    std::size_t input_points = 0;         // the first points: the original input's
    const Index* pieces = nullptr;        // (k, 2) constraint pieces, lower end first, sorted, distinct
    const Index* piece_source = nullptr;  // (k,) input segment, -1 for a hull piece
    std::size_t piece_count = 0;
    const Index* vertex_markers = nullptr;   // (input_points,)
    const Index* segment_markers = nullptr;  // (segments,)
    std::size_t segments = 0;
};

// Triangle's conventions (python/pydelaunay/mesh_data.py's docstring). Edges: every edge once,
// lower index first, in the order of the side that owns it (the lower row's, or the only
// one's); edge_sides: that side and the edge's other one (-1: none), each as 3 row + i (side i
// is opposite corner i).
struct MeshData {
    std::vector<Index> edges, edge_sides;
    std::vector<Index> edge_source;   // per edge: its piece's source (-1 hull), kNoIndex if none
    std::vector<Index> edge_markers;  // per edge
    std::vector<Index> point_markers;
    std::vector<std::int8_t> point_kind;  // PointKind
    std::vector<Index> point_segment;     // the lowest input segment of SEGMENT, CROSSING points
    // Boundary and constrained edges, in edge order: the edge's row, its ends with its first
    // triangle on the left, the (one or two) triangles and their local sides (kNoIndex: none).
    std::vector<Index> facet_edge, facet_ends, facet_triangles, facet_sides;
};

// std::invalid_argument naming the first index out of range.
void check_mesh_data_input(const MeshDataInput& in);

MeshData mesh_data(const MeshDataInput& in);

}  // namespace pydelaunay
