// Insertion orders for point sets: Hilbert curve order, optionally in BRIO rounds.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

namespace pydelaunay {

// A point's index with its key: its cell's position along the Hilbert curve.
struct HilbertKey {
    std::uint32_t key;
    std::uint32_t index;
};

// A permutation of [0, n) that visits the n points (x, y interleaved in `xy`) along a
// Hilbert curve.
std::vector<std::uint32_t> hilbert_order(const double* xy, std::size_t n,
                                         const std::function<void()>& poll = {});

// From how many query points a batch of point locations is taken in Hilbert order.
constexpr std::size_t kSortQueriesFrom = 64;

// Runs visit(k) for every query point k, in Hilbert order when the batch is large, so that
// each point-location walk starts near its target instead of crossing the triangulation.
template <class Visit>
void for_each_query(const double* xy, std::size_t n, Visit visit) {
    if (n < kSortQueriesFrom) {
        for (std::size_t k = 0; k < n; ++k) visit(k);
        return;
    }
    for (std::uint32_t k : hilbert_order(xy, n)) visit(k);
}

// Biased randomized insertion order (Amenta, Choi and Rote): a random quarter of the points
// goes before the rest, recursively, and each round is in Hilbert order. The rounds are
// drawn from a fixed seed, so the order is deterministic. Rounds are sorted one at a time
// by sort_round(), so that sorting later rounds can overlap inserting earlier ones (from one
// other thread: the rounds share one scratch buffer).
class BrioRounds {
  public:
    // poll, if given, is called every 65,536 points and may throw (a Ctrl-C).
    BrioRounds(const double* xy, std::size_t n, const std::function<void()>& poll = {});

    std::size_t rounds() const { return start_.size() - 1; }
    std::size_t begin(std::size_t round) const { return start_[round]; }
    std::size_t end(std::size_t round) const { return start_[round + 1]; }

    // Sorts the round into Hilbert order; afterwards order()[begin(round) .. end(round)) holds
    // the indices of its points.
    void sort_round(std::size_t round, const std::function<void()>& poll = {});  // poll: may throw
    const std::vector<std::uint32_t>& order() const { return order_; }

  private:
    const double* xy_;
    std::vector<HilbertKey> items_;    // grouped by round
    std::vector<HilbertKey> scratch_;  // for one round's radix sort
    std::vector<std::size_t> start_;
    std::vector<std::uint32_t> order_;
};

}  // namespace pydelaunay
