#include "pydelaunay/delaunay.hpp"

#include <mutex>
#include <stdexcept>

#include "pydelaunay/spatial_sort.hpp"

namespace pydelaunay {
namespace {

using Face_handle = DelaunayTriangulation::Face_handle;
using Vertex_handle = DelaunayTriangulation::Vertex_handle;
using Locate_type = DelaunayTriangulation::Locate_type;

// Query batches at least this large are walked in Hilbert order, so each walk starts near
// its target instead of crossing the triangulation.
constexpr std::size_t kSortQueriesFrom = 64;

// Runs visit(k) for every query k, in Hilbert order when the batch is large.
template <class Visit>
void for_each_query(const double* xy, std::size_t n, Visit visit) {
    if (n < kSortQueriesFrom) {
        for (std::size_t k = 0; k < n; ++k) visit(k);
        return;
    }
    for (std::uint32_t k : spatial_order(xy, n, /*brio=*/false)) visit(k);
}

}  // namespace

DelaunayCore::DelaunayCore(const DelaunayCore& other) {
    std::shared_lock lock(other.mutex_);
    dt_ = other.dt_;  // copies vertex and face infos with the triangulation
    numbered_ = other.numbered_;
}

FaceArrays DelaunayCore::insert(const double* xy, std::size_t n, Index first_index,
                               Index* vertex_of_point) {
    if (n > static_cast<std::size_t>(std::numeric_limits<Index>::max() - first_index))
        throw std::invalid_argument("points: too many points for int32 indices");
    std::unique_lock lock(mutex_);
    insert_points(xy, n, first_index, vertex_of_point);
    return number_faces();
}

// The sorted copy lives only here, so it is freed before the face arrays are allocated.
void DelaunayCore::insert_points(const double* xy, std::size_t n, Index first_index,
                                 Index* vertex_of_point) {
    const std::vector<std::uint32_t> order = spatial_order(xy, n, /*brio=*/true);
    std::vector<Point> sorted;
    sorted.reserve(n);
    for (std::uint32_t i : order) sorted.push_back(point_at(xy, i));

    for (std::size_t i = 0; i < n; ++i) vertex_of_point[i] = first_index + static_cast<Index>(i);
    // A duplicate is mapped to the index its vertex carries; if it has the lower index it
    // takes the vertex over. Chains this leaves are resolved once all points are in.
    std::vector<Index> duplicates;
    Face_handle hint;
    for (std::size_t k = 0; k < n; ++k) {
        const Index index = first_index + static_cast<Index>(order[k]);
        const std::size_t before = dt_.number_of_vertices();
        const Vertex_handle v = dt_.insert(sorted[k], hint);
        hint = v->face();
        if (dt_.number_of_vertices() != before) {
            v->info() = index;
            continue;
        }
        const Index kept = std::min(index, v->info());
        const Index other = std::max(index, v->info());
        v->info() = kept;
        vertex_of_point[other - first_index] = kept;
        duplicates.push_back(other);
    }
    for (Index d : duplicates) {
        Index r = vertex_of_point[d - first_index];
        while (r >= first_index && vertex_of_point[r - first_index] != r)
            r = vertex_of_point[r - first_index];
        vertex_of_point[d - first_index] = r;
    }
}

// One pass over the faces numbers the finite ones, writes their vertices, and links each pair
// of neighbours when the second of the two is reached. Infinite neighbours stay -1.
FaceArrays DelaunayCore::number_faces() {
    FaceArrays out;
    if (dt_.dimension() < 2) return out;
    if (numbered_)  // after an earlier numbering, rows left in faces would read as reached
        for (auto f = dt_.all_faces_begin(); f != dt_.all_faces_end(); ++f) f->info().row = -1;
    numbered_ = true;
    const std::size_t m = dt_.number_of_faces();
    out.simplices.reserve(3 * m);
    out.neighbors.reserve(3 * m);
    Index row = 0;
    for (auto f = dt_.finite_faces_begin(); f != dt_.finite_faces_end(); ++f, ++row) {
        f->info().row = row;
        for (int i = 0; i < 3; ++i) {
            out.simplices.push_back(f->vertex(i)->info());
            out.neighbors.push_back(-1);
        }
        for (int i = 0; i < 3; ++i) {
            const Face_handle g = f->neighbor(i);
            if (g->info().row >= 0) {
                out.neighbors[3 * row + i] = g->info().row;
                out.neighbors[3 * g->info().row + g->index(f)] = row;
            }
        }
    }
    // Around the infinite vertex, counter-clockwise is clockwise along the hull.
    auto circ = dt_.incident_vertices(dt_.infinite_vertex()), done = circ;
    do {
        out.hull_vertices.push_back(circ->info());
    } while (--circ != done);
    return out;
}

int DelaunayCore::dimension() const {
    std::shared_lock lock(mutex_);
    return dt_.dimension();
}

std::size_t DelaunayCore::number_of_vertices() const {
    std::shared_lock lock(mutex_);
    return dt_.number_of_vertices();
}

void DelaunayCore::find_simplex(const double* xy, std::size_t n, Index* out) const {
    std::shared_lock lock(mutex_);
    if (dt_.dimension() < 2) {
        std::fill(out, out + n, Index{-1});
        return;
    }
    Face_handle hint;
    for_each_query(xy, n, [&](std::size_t k) {
        Locate_type lt;
        int li;
        Face_handle f = dt_.locate(point_at(xy, k), lt, li, hint);
        if (lt == DelaunayTriangulation::OUTSIDE_CONVEX_HULL) {
            out[k] = -1;
            return;
        }
        if (dt_.is_infinite(f)) {  // on the hull boundary: take the finite face there
            if (lt == DelaunayTriangulation::EDGE) {
                f = f->neighbor(li);
            } else {
                auto faces = dt_.incident_faces(f->vertex(li));
                while (dt_.is_infinite(faces)) ++faces;
                f = faces;
            }
        }
        out[k] = f->info().row;
        hint = f;
    });
}

void DelaunayCore::nearest_vertex(const double* xy, std::size_t n, Index* out) const {
    std::shared_lock lock(mutex_);
    if (dt_.number_of_vertices() == 0) {
        std::fill(out, out + n, Index{-1});
        return;
    }
    Face_handle hint;
    for_each_query(xy, n, [&](std::size_t k) {
        const Vertex_handle v = dt_.nearest_vertex(point_at(xy, k), hint);
        out[k] = v->info();
        hint = v->face();
    });
}

}  // namespace pydelaunay
