// Exact rational arithmetic on doubles (CGAL's Gmpq): what crossings and snap rounding compute.
#pragma once

#include <CGAL/Gmpq.h>

#include <cmath>

namespace pydelaunay {

// The double nearest to q (ties to even).
inline double nearest_double(const CGAL::Gmpq& q) {
    const auto [lo, hi] = CGAL::to_interval(q);  // equal, or neighbouring doubles
    if (lo == hi) return lo;
    const CGAL::Comparison_result side = CGAL::compare(q, (CGAL::Gmpq(lo) + CGAL::Gmpq(hi)) / 2);
    if (side != CGAL::EQUAL) return side == CGAL::SMALLER ? lo : hi;
    int exponent;
    return std::fmod(std::ldexp(std::frexp(lo, &exponent), 53), 2.0) == 0 ? lo : hi;
}

}  // namespace pydelaunay
