#include "pydelaunay/delaunay.hpp"

#include <CGAL/natural_neighbor_coordinates_2.h>

#include <algorithm>
#include <iterator>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "pydelaunay/insertion.hpp"
#include "pydelaunay/parallel.hpp"
#include "pydelaunay/spatial_sort.hpp"

namespace pydelaunay {
namespace {

using Face_handle = DelaunayTriangulation::Face_handle;
using Vertex_handle = DelaunayTriangulation::Vertex_handle;
using Locate_type = DelaunayTriangulation::Locate_type;
using Finite_faces_iterator = DelaunayTriangulation::Finite_faces_iterator;

// Below this many faces per thread, writing the neighbour rows is not worth another thread.
constexpr std::size_t kFacesPerThread = 200000;

}  // namespace

DelaunayCore::DelaunayCore(const DelaunayCore& other) {
    std::shared_lock lock(other.mutex_);
    dt_ = other.dt_;  // copies vertex and face infos with the triangulation
    extent_ = other.extent_;
    next_rank_ = other.next_rank_;
    points_ = other.points_;
    numbered_ = other.numbered_;
    order_line();  // handles into the copied triangulation, not the original's
}

FaceArrays DelaunayCore::insert(const double* xy, std::size_t n, Index first_index, Index* vertex_of_point,
                                const Progress& progress) {
    if (n > static_cast<std::size_t>(std::numeric_limits<Index>::max() - first_index))
        throw std::invalid_argument("points: too many points for int32 indices");
    std::unique_lock lock(mutex_);
    extent_.add(xy, n);
    BoundPredicates bound(dt_, extent_);
    // The sorted copy lives only in insert_points, so it is freed before the face arrays are
    // allocated.
    try {
        insert_points(dt_, xy, n, first_index, vertex_of_point, progress,
                      [this](std::size_t, Vertex_handle v, bool fresh) {
                          if (fresh) v->info().rank = next_rank_++;
                      });
    } catch (...) {
        // A Ctrl-C: the caller drops this core, and need not wait for the points so far to be
        // freed (a tenth of a second a million points).
        auto doomed = std::make_unique<DelaunayTriangulation>();
        doomed->swap(dt_);
        free_in_background(std::move(doomed));
        throw;
    }
    points_ = std::max(points_, static_cast<std::size_t>(first_index) + n);
    order_line();
    // Polled as the insertion was, reporting all n in (numbering 8 million faces takes a while).
    std::function<void()> poll;
    if (progress) poll = [&] { progress(n); };
    return number_faces(poll);
}

namespace {

// Splits the m finite faces into one run per thread (runs of at least kFacesPerThread) and
// calls visit(first face, number of faces) for each run, concurrently.
template <class Visit>
void for_each_face_run(const DelaunayTriangulation& dt, std::size_t m, Visit visit) {
    if (m < 2 * kFacesPerThread) return visit(dt.finite_faces_begin(), m);
    // Only now: hardware_concurrency() reads a file in /sys, which would dominate small inputs.
    const std::size_t threads = std::clamp<std::size_t>(m / kFacesPerThread, 1, worker_count(0));
    std::vector<std::thread> pool;
    auto first = dt.finite_faces_begin();
    for (std::size_t t = 0; t + 1 < threads; ++t) {
        const std::size_t count = m * (t + 1) / threads - m * t / threads;
        pool.emplace_back(visit, first, count);
        std::advance(first, count);
    }
    visit(first, m - m * (threads - 1) / threads);  // the last run on this thread
    for (std::thread& worker : pool) worker.join();
}

}  // namespace

// Numbers the finite faces in a spatially coherent order, and writes their vertices and then,
// once every row is known, their neighbours' rows (infinite faces keep row -1). Faces are
// ordered by their latest-inserted vertex (in buckets of a few vertices, counting-sorted): most
// points go in in the last BRIO round, in Hilbert order, and most faces have one of them, so
// nearby triangles get nearby rows and walks over the arrays stay in cache. (In CGAL's own
// face order the faces of the early rounds, which the later ones split and flip, lie far from
// their neighbours.)
FaceArrays DelaunayCore::number_faces(const std::function<void()>& poll) {
    FaceArrays out;
    if (dt_.dimension() < 2) return out;
    if (numbered_)  // a face that has turned infinite may still hold an old row
        for (auto f = dt_.all_faces_begin(); f != dt_.all_faces_end(); ++f) f->info().row = -1;
    numbered_ = true;

    const std::size_t m = dt_.number_of_faces();
    constexpr unsigned kBucketShift = 3;  // 8 ranks a bucket
    const auto bucket_of = [](Face_handle f) {
        return std::max({f->vertex(0)->info().rank, f->vertex(1)->info().rank, f->vertex(2)->info().rank}) >>
               kBucketShift;
    };
    std::vector<Index> next_row((next_rank_ >> kBucketShift) + 2, 0);
    Ticker tick(poll, 1 << 16);
    for (auto f = dt_.finite_faces_begin(); f != dt_.finite_faces_end(); ++f)
        tick(), ++next_row[bucket_of(f) + 1];
    for (std::size_t b = 1; b < next_row.size(); ++b) next_row[b] += next_row[b - 1];

    out.simplices.resize(3 * m);
    out.neighbors.resize(3 * m);
    Index* simplices = out.simplices.data();
    for (auto f = dt_.finite_faces_begin(); f != dt_.finite_faces_end(); ++f) {
        tick();
        const Index row = next_row[bucket_of(f)]++;
        f->info().row = row;
        for (int i = 0; i < 3; ++i) simplices[3 * row + i] = f->vertex(i)->info().index;
    }
    // Once every row is known; in CGAL's order again, not through a row-to-face table (16 more
    // bytes a point at the peak).
    Index* neighbors = out.neighbors.data();
    for_each_face_run(dt_, m, [neighbors](Finite_faces_iterator f, std::size_t count) {
        for (; count > 0; --count, ++f) {
            const Index row = f->info().row;
            for (int i = 0; i < 3; ++i) neighbors[3 * row + i] = f->neighbor(i)->info().row;
        }
    });

    // Around the infinite vertex, counter-clockwise is clockwise along the hull.
    auto circ = dt_.incident_vertices(dt_.infinite_vertex()), done = circ;
    do {
        out.hull_loop.push_back(circ->info().index);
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

void DelaunayCore::order_line() {
    line_.clear();
    if (dt_.dimension() != 1) return;
    for (auto v = dt_.finite_vertices_begin(); v != dt_.finite_vertices_end(); ++v) line_.push_back(v);
    // On a line, lexicographic order is the order along it, and it is decided exactly.
    const auto less_xy = dt_.geom_traits().less_xy_2_object();
    std::sort(line_.begin(), line_.end(),
              [&](Vertex_handle a, Vertex_handle b) { return less_xy(a->point(), b->point()); });
}

// Along the line the distance to p first falls, then rises: binary search for the first
// vertex that is no farther from p than its successor, with exact distance comparisons.
Index DelaunayCore::nearest_on_line(const Point& p) const {
    const auto compare_distance = dt_.geom_traits().compare_distance_2_object();
    std::size_t lo = 0, hi = line_.size() - 1;
    while (lo < hi) {
        const std::size_t mid = lo + (hi - lo) / 2;
        if (compare_distance(p, line_[mid]->point(), line_[mid + 1]->point()) == CGAL::LARGER)
            lo = mid + 1;
        else
            hi = mid;
    }
    return line_[lo]->info().index;
}

void DelaunayCore::nearest_vertex(const double* xy, std::size_t n, Index* out) const {
    std::shared_lock lock(mutex_);
    if (dt_.number_of_vertices() == 0) {
        std::fill(out, out + n, Index{-1});
        return;
    }
    if (dt_.dimension() == 1) {
        for (std::size_t k = 0; k < n; ++k) out[k] = nearest_on_line(point_at(xy, k));
        return;
    }
    Face_handle hint;
    for_each_query(xy, n, [&](std::size_t k) {
        const Vertex_handle v = dt_.nearest_vertex(point_at(xy, k), hint);
        out[k] = v->info().index;
        hint = v->face();
    });
}

void DelaunayCore::natural_neighbor_interpolate(const double* xy, std::size_t n, const double* values,
                                                std::size_t rows, std::size_t width, const double* fill,
                                                double* out) const {
    std::shared_lock lock(mutex_);
    if (rows < points_)
        throw std::invalid_argument("values must have a row per point of the triangulation (" +
                                    std::to_string(points_) + "), got " + std::to_string(rows));
    if (dt_.dimension() < 2) {
        for (std::size_t k = 0; k < n; ++k) std::copy(fill, fill + width, out + width * k);
        return;
    }
    using Coordinate = std::pair<Vertex_handle, double>;
    const auto at = [&](std::size_t k, Face_handle& hint, std::vector<Coordinate>& coordinates) {
        coordinates.clear();
        const auto result = CGAL::natural_neighbor_coordinates_2(
            dt_, point_at(xy, k), std::back_inserter(coordinates), [](const Coordinate& c) { return c; },
            hint);
        double* row = out + width * k;
        if (!result.third || coordinates.empty()) {  // outside the hull
            std::copy(fill, fill + width, row);
            return;
        }
        std::fill(row, row + width, 0.0);
        for (const auto& [v, weight] : coordinates) {
            const double w = weight / result.second;
            const double* value = values + width * static_cast<std::size_t>(v->info().index);
            for (std::size_t c = 0; c < width; ++c) row[c] += w * value[c];
        }
        hint = coordinates.front().first->face();
    };
    constexpr std::size_t kPerSlice = 1 << 12;
    std::vector<std::uint32_t> order;
    if (n >= kSortQueriesFrom) order = hilbert_order(xy, n);
    Watch watch;
    parallel_for(
        n, kPerSlice, worker_count(0),
        [&](std::size_t, std::size_t begin, std::size_t end) {
            Face_handle hint;
            std::vector<Coordinate> coordinates;
            for (std::size_t k = begin; k < end; ++k) at(order.empty() ? k : order[k], hint, coordinates);
        },
        watch);
}

}  // namespace pydelaunay
