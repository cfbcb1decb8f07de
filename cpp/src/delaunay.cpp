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
}

void DelaunayCore::insert(const double* xy, std::size_t n, Index first_index, Index* vertex_of_point) {
    if (n > static_cast<std::size_t>(std::numeric_limits<Index>::max() - first_index))
        throw std::invalid_argument("points: too many points for int32 indices");
    std::unique_lock lock(mutex_);

    std::vector<Point> sorted;
    std::vector<std::uint32_t> order = spatial_order(xy, n, /*brio=*/true);
    sorted.reserve(n);
    for (std::uint32_t i : order) sorted.push_back(point_at(xy, i));

    // For a duplicate, keep the lowest index: a point is first mapped to the index its
    // vertex carries when it is inserted, and chains are resolved once all are in.
    Face_handle hint;
    for (std::size_t k = 0; k < n; ++k) {
        const Index index = first_index + static_cast<Index>(order[k]);
        const std::size_t before = dt_.number_of_vertices();
        const Vertex_handle v = dt_.insert(sorted[k], hint);
        hint = v->face();
        if (dt_.number_of_vertices() != before) {
            v->info() = index;
            vertex_of_point[order[k]] = index;
        } else if (index < v->info()) {
            if (v->info() >= first_index) vertex_of_point[v->info() - first_index] = index;
            vertex_of_point[order[k]] = index;
            v->info() = index;
        } else {
            vertex_of_point[order[k]] = v->info();
        }
    }
    for (std::size_t i = 0; i < n; ++i) {
        Index r = vertex_of_point[i];
        while (r >= first_index && vertex_of_point[r - first_index] != r) r = vertex_of_point[r - first_index];
        vertex_of_point[i] = r;
    }
    number_faces();
}

void DelaunayCore::number_faces() {
    Index row = 0;
    for (auto f = dt_.all_faces_begin(); f != dt_.all_faces_end(); ++f)
        f->info() = dt_.is_infinite(f) ? -1 : row++;
}

int DelaunayCore::dimension() const {
    std::shared_lock lock(mutex_);
    return dt_.dimension();
}

std::size_t DelaunayCore::number_of_vertices() const {
    std::shared_lock lock(mutex_);
    return dt_.number_of_vertices();
}

FaceArrays DelaunayCore::face_arrays() const {
    std::shared_lock lock(mutex_);
    FaceArrays out;
    if (dt_.dimension() < 2) return out;
    out.simplices.reserve(3 * dt_.number_of_faces());
    out.neighbors.reserve(3 * dt_.number_of_faces());
    for (auto f = dt_.finite_faces_begin(); f != dt_.finite_faces_end(); ++f) {
        for (int i = 0; i < 3; ++i) {
            out.simplices.push_back(f->vertex(i)->info());
            out.neighbors.push_back(f->neighbor(i)->info());
        }
    }
    // Around the infinite vertex, counter-clockwise is clockwise along the hull.
    auto circ = dt_.incident_vertices(dt_.infinite_vertex()), done = circ;
    do {
        out.hull_vertices.push_back(circ->info());
    } while (--circ != done);
    return out;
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
        out[k] = f->info();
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
