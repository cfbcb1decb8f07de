// Exact rational arithmetic on doubles: what crossings and snap rounding compute. The backend is
// chosen at configure time (PYDELAUNAY_EXACT in cmake/PydelaunayCGAL.cmake): GMP's rationals
// (CGAL::Gmpq), or, in a build with CGAL_DISABLE_GMP, CGAL's exact rational over
// Boost.Multiprecision's cpp_int. benchmarks/bench_exact.py measures the two.
#pragma once

#ifdef CGAL_DISABLE_GMP
#include <CGAL/Exact_rational.h>
#else
#include <CGAL/Gmpq.h>
#endif

#include <cmath>

namespace pydelaunay {

#ifdef CGAL_DISABLE_GMP
using Rational = CGAL::Exact_rational;
inline constexpr const char* kExactArithmetic = "boost";
#else
using Rational = CGAL::Gmpq;
inline constexpr const char* kExactArithmetic = "gmp";
#endif

// The double nearest to q (ties to even).
inline double nearest_double(const Rational& q) {
    const auto [lo, hi] = CGAL::to_interval(q);  // equal, or neighbouring doubles
    if (lo == hi) return lo;
    const CGAL::Comparison_result side = CGAL::compare(q, (Rational(lo) + Rational(hi)) / 2);
    if (side != CGAL::EQUAL) return side == CGAL::SMALLER ? lo : hi;
    int exponent;
    return std::fmod(std::ldexp(std::frexp(lo, &exponent), 53), 2.0) == 0 ? lo : hi;
}

}  // namespace pydelaunay
