// Distances between points of (x, y) interleaved coordinates, and the visit marks of searches
// over the Delaunay graph: shared by graphs, neighbours and the empty circle. Distances are
// computed in double precision; callers scale extreme coordinates by a power of two first, so
// that squares neither overflow nor underflow. Plain C++.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "pydelaunay/index.hpp"

namespace pydelaunay {

constexpr double kInf = std::numeric_limits<double>::infinity();

inline double squared_distance(const double* p, const double* q) {
    const double dx = p[0] - q[0], dy = p[1] - q[1];
    return dx * dx + dy * dy;
}

inline double squared_distance(const double* xy, Index i, Index j) {
    return squared_distance(xy + 2 * static_cast<std::size_t>(i), xy + 2 * static_cast<std::size_t>(j));
}

// The distance reported: sqrt(dx² + dy²), in units of a power of two near the larger
// difference where the squares could underflow or overflow (scaling by it is exact), so
// that a distance of 1e-158 keeps its precision among points a unit apart.
inline double pair_distance(const double* p, const double* q) {
    const double dx = p[0] - q[0], dy = p[1] - q[1];
    const double m = std::max(std::abs(dx), std::abs(dy));
    if ((m >= 0x1p-400 && m <= 0x1p400) || m == 0) return std::sqrt(dx * dx + dy * dy);
    int e;
    std::frexp(m, &e);
    const double sx = std::ldexp(dx, -e), sy = std::ldexp(dy, -e);
    return std::ldexp(std::sqrt(sx * sx + sy * sy), e);
}

inline double pair_distance(const double* xy, Index i, Index j) {
    return pair_distance(xy + 2 * static_cast<std::size_t>(i), xy + 2 * static_cast<std::size_t>(j));
}

// Marks vertices as seen by one search, without clearing between searches.
class Visited {
  public:
    explicit Visited(std::size_t n) : stamp_(n, 0) {}
    void next() { ++current_; }
    // True the first time v is seen in the current search.
    bool first(Index v) {
        auto& s = stamp_[static_cast<std::size_t>(v)];
        if (s == current_) return false;
        s = current_;
        return true;
    }

  private:
    std::vector<std::uint32_t> stamp_;  // half the cache lines of 64-bit stamps
    std::uint32_t current_ = 0;
};

}  // namespace pydelaunay
