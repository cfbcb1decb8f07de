// Insertion orders for point sets: Hilbert curve order, optionally in BRIO rounds.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace pydelaunay {

// A permutation of [0, n) that visits the n points (x, y interleaved in `xy`) along a Hilbert
// curve. With `brio`, the points are first split into biased randomized insertion rounds
// (Amenta, Choi and Rote): a random quarter goes before the rest, recursively, and each round
// is in Hilbert order. The rounds are drawn from a fixed seed, so the order is deterministic.
std::vector<std::uint32_t> spatial_order(const double* xy, std::size_t n, bool brio);

}  // namespace pydelaunay
