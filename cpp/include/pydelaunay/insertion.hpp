// Inserting points into a CGAL triangulation in BRIO order, with their input indices.
#pragma once

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <exception>
#include <functional>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

#include "pydelaunay/kernel.hpp"
#include "pydelaunay/spatial_sort.hpp"

namespace pydelaunay {

// Called with the number of points inserted so far, every kProgressEvery points. It may
// throw to stop the insertion (a Ctrl-C); the triangulation then holds only some of the
// points and the caller must discard it or rebuild it.
using Progress = std::function<void(std::size_t done)>;
constexpr std::size_t kProgressEvery = 1 << 16;

// From this many points on, a second thread sorts the later BRIO rounds while the first
// inserts the earlier ones.
constexpr std::size_t kPipelineFrom = 50000;

// Runs prepare(0), prepare(1), ... on a thread of its own (or, unpipelined, on demand in
// wait_for), and lets the caller wait until a round is prepared. The destructor joins the
// thread, so an exception on either side leaves no thread behind; one thrown by prepare is
// rethrown by wait_for.
class RoundPipeline {
  public:
    RoundPipeline(std::size_t rounds, bool pipelined, std::function<void(std::size_t)> prepare);
    ~RoundPipeline();
    RoundPipeline(const RoundPipeline&) = delete;
    RoundPipeline& operator=(const RoundPipeline&) = delete;

    // Until `round` is prepared, calling poll (if any) every few milliseconds meanwhile.
    void wait_for(std::size_t round, const std::function<void()>& poll = {});

  private:
    void run();

    const std::size_t rounds_;
    std::function<void(std::size_t)> prepare_;
    std::mutex mutex_;
    std::condition_variable ready_cv_;
    std::size_t ready_ = 0;
    std::exception_ptr error_;
    bool stop_ = false;
    std::thread worker_;
};

// Binds a triangulation's FilteredKernel to an extent for the guard's lifetime (and unbinds it
// however the scope is left): for an insertion, the extent of every vertex and every point to
// be inserted.
template <class Triangulation>
class BoundPredicates {
  public:
    BoundPredicates(const Triangulation& t, const Extent& e)
        : traits_(const_cast<FilteredKernel&>(t.geom_traits())) {
        traits_.bound(e);
    }
    ~BoundPredicates() { traits_.unbound(); }
    BoundPredicates(const BoundPredicates&) = delete;
    BoundPredicates& operator=(const BoundPredicates&) = delete;

  private:
    FilteredKernel& traits_;  // the triangulation's own copy, which it owns non-const
};

// Inserts the n points (x, y interleaved) into `t` with indices first_index, ... in BRIO
// order, each with the previous vertex as its locate hint, and calls on_vertex(i, v, fresh) with
// the vertex of every point i (fresh: a new vertex, not an existing one at a duplicate's
// position), in insertion order. vertex_of_point[i] receives the index of the point kept at point
// i's position: i itself, or for an exact duplicate the lowest index with the same
// coordinates, whose index the vertex then carries.
template <class Triangulation, class OnVertex>
void insert_points(Triangulation& t, const double* xy, std::size_t n, Index first_index,
                   Index* vertex_of_point, const Progress& progress, OnVertex on_vertex) {
    std::size_t reported = 0;
    std::function<void()> poll;  // while sorting, or waiting for a round's sort: the count reported last
    if (progress) poll = [&] { progress(reported); };
    BrioRounds brio(xy, n, poll);
    const std::vector<std::uint32_t>& order = brio.order();
    std::vector<Point> sorted(n);
    // Set when this function is left (by then every round was waited for, unless a poll threw):
    // the worker's sort then stops at its next pass, so that joining it need not wait for a
    // whole round (a tenth of a second for 3 million points).
    std::atomic<bool> abandoned{false};
    const std::function<void()> check_abandoned = [&abandoned] {
        if (abandoned.load(std::memory_order_relaxed)) throw std::runtime_error("insertion abandoned");
    };
    RoundPipeline rounds(brio.rounds(), n >= kPipelineFrom, [&](std::size_t r) {
        brio.sort_round(r, check_abandoned);
        for (std::size_t k = brio.begin(r); k < brio.end(r); ++k) sorted[k] = point_at(xy, order[k]);
    });

    struct RaiseOnExit {
        std::atomic<bool>& flag;
        ~RaiseOnExit() { flag.store(true, std::memory_order_relaxed); }
    } raise_on_exit{abandoned};  // destroyed before `rounds`, whose destructor joins
    for (std::size_t i = 0; i < n; ++i) vertex_of_point[i] = first_index + static_cast<Index>(i);
    // A duplicate is mapped to the index its vertex carries; if it has the lower index it
    // takes the vertex over. Chains this leaves are resolved once all points are in.
    std::vector<Index> duplicates;
    typename Triangulation::Face_handle hint;
    for (std::size_t r = 0; r < brio.rounds(); ++r) {
        rounds.wait_for(r, poll);
        for (std::size_t k = brio.begin(r); k < brio.end(r); ++k) {
            if (progress && k % kProgressEvery == 0 && k > 0) progress(reported = k);
            const Index index = first_index + static_cast<Index>(order[k]);
            const std::size_t before = t.number_of_vertices();
            const auto v = t.insert(sorted[k], hint);
            hint = v->face();
            const bool fresh = t.number_of_vertices() != before;
            on_vertex(order[k], v, fresh);
            if (fresh) {
                v->info().index = index;
                continue;
            }
            const Index kept = std::min(index, v->info().index);
            const Index other = std::max(index, v->info().index);
            v->info().index = kept;
            vertex_of_point[other - first_index] = kept;
            duplicates.push_back(other);
        }
    }
    for (Index d : duplicates) {
        Index r = vertex_of_point[d - first_index];
        while (r >= first_index && vertex_of_point[r - first_index] != r)
            r = vertex_of_point[r - first_index];
        vertex_of_point[d - first_index] = r;
    }
}

}  // namespace pydelaunay
