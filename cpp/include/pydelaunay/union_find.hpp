// Disjoint sets over 0 .. n - 1, for merging what belongs together (cocircular triangles, a
// spanning tree's components, points within rounding of each other). Plain C++.
#pragma once

#include <cstddef>
#include <numeric>
#include <vector>

#include "pydelaunay/index.hpp"

namespace pydelaunay {

class UnionFind {
  public:
    explicit UnionFind(std::size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), 0); }

    Index find(Index x) {
        while (parent_[x] != x) x = parent_[x] = parent_[parent_[x]];  // path halving keeps trees flat
        return x;
    }

    // a's set joins b's: b's root stays the root.
    void join(Index a, Index b) { parent_[find(a)] = find(b); }

  private:
    std::vector<Index> parent_;
};

}  // namespace pydelaunay
