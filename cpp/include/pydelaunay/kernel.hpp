// The one CGAL kernel and triangulation type the core is built on.
#pragma once

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_data_structure_2.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <cstddef>
#include <cstdint>

namespace pydelaunay {

using Index = std::int32_t;

// Exact predicates, inexact constructions: every orientation and in-circle test is exact.
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_2;

// A vertex's index into `points`: input points keep theirs; points CGAL adds (constraint
// crossings, refinement) start at -1 and are numbered after the input. (CGAL leaves a bare
// int info uninitialized.)
struct VertexIndex {
    Index index = -1;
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
using DelaunayTriangulation = CGAL::Delaunay_triangulation_2<Kernel, Tds>;

// Point i of an array of (x, y) pairs.
inline Point point_at(const double* xy, std::size_t i) { return Point(xy[2 * i], xy[2 * i + 1]); }

}  // namespace pydelaunay
