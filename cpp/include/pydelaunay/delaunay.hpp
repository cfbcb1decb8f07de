// The Delaunay triangulation core: CGAL's Delaunay_triangulation_2 behind flat arrays.
#pragma once

#include <cstddef>
#include <functional>
#include <shared_mutex>
#include <vector>

#include "pydelaunay/buffer.hpp"
#include "pydelaunay/insertion.hpp"
#include "pydelaunay/kernel.hpp"

namespace pydelaunay {

// Face arrays in the layout of scipy.spatial.Delaunay: counter-clockwise simplices, and
// neighbors[3j + i] the row of the face opposite simplices[3j + i] (-1 on the hull).
struct FaceArrays {
    Buffer<Index> simplices;
    Buffer<Index> neighbors;
    // Counter-clockwise loop of every hull vertex (dimension 2), from whichever vertex CGAL's
    // circulator around the infinite vertex starts at: Delaunay.hull_vertices rotates it to
    // start at its lowest index.
    std::vector<Index> hull_loop;
    // Of the points inserted, for a caller without an array of its own to receive it (the
    // binding); DelaunayCore::insert writes it through its pointer, so a batch has it written
    // straight into the batch's array and leaves this empty.
    std::vector<Index> vertex_of_point;
};

// Thread safety: insert() takes the object exclusively; queries share it, so any number of
// threads may query one object at once.
class DelaunayCore {
  public:
    DelaunayCore() = default;
    DelaunayCore(const DelaunayCore& other);
    DelaunayCore& operator=(const DelaunayCore&) = delete;

    // Inserts n points (x, y interleaved), giving them the indices first_index, first_index+1, ...
    // vertex_of_point[i] receives the index of the point kept at point i's position: i itself,
    // or for an exact duplicate the lowest index that has the same coordinates. Returns the
    // faces of the whole triangulation, numbered afresh.
    FaceArrays insert(const double* xy, std::size_t n, Index first_index, Index* vertex_of_point,
                      const Progress& progress = {});

    int dimension() const;
    std::size_t number_of_vertices() const;

    // Row of a triangle containing each query point (boundary included), -1 outside the hull.
    void find_simplex(const double* xy, std::size_t n, Index* out) const;
    // Index of a nearest vertex for each query point, -1 when the triangulation is empty.
    void nearest_vertex(const double* xy, std::size_t n, Index* out) const;
    // Sibson's natural-neighbour interpolation (CGAL's natural_neighbor_coordinates_2) of the
    // rows of `values` (rows x width, a row per point inserted) at each query point, into row k
    // of `out` (n x width); the row `fill` (width) outside the convex hull, or without a
    // triangle. On every core.
    void natural_neighbor_interpolate(const double* xy, std::size_t n, const double* values, std::size_t rows,
                                      std::size_t width, const double* fill, double* out) const;

  private:
    FaceArrays number_faces(const std::function<void()>& poll = {});  // poll: may throw

    void order_line();
    Index nearest_on_line(const Point& p) const;

    DelaunayTriangulation dt_;
    Extent extent_;           // of every point inserted so far, for the insertion's predicates
    Index next_rank_ = 0;     // the insertion rank the next vertex gets (VertexIndex::rank)
    std::size_t points_ = 0;  // one past the highest index inserted
    bool numbered_ = false;
    // Vertices of a collinear triangulation (dimension 1) in order along the line, for
    // nearest-vertex queries by binary search; empty otherwise.
    std::vector<DelaunayTriangulation::Vertex_handle> line_;
    mutable std::shared_mutex mutex_;
};

}  // namespace pydelaunay
