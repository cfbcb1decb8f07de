// Exact rational arithmetic on doubles: what crossings and snap rounding compute. The backend is
// chosen at configure time (PYDELAUNAY_EXACT in cmake/PydelaunayCGAL.cmake): GMP's rationals
// (CGAL::Gmpq), or, in a build with CGAL_DISABLE_GMP, CGAL's exact rational over
// Boost.Multiprecision's cpp_int. benchmarks/bench_exact.py measures the two.
#pragma once

#ifdef CGAL_DISABLE_GMP
#include <CGAL/Exact_rational.h>
#include <CGAL/boost_mp.h>

#include <boost/multiprecision/cpp_int.hpp>
#else
#include <CGAL/Gmpq.h>
#endif

#include <cmath>
#include <cstdint>

#ifdef CGAL_DISABLE_GMP
namespace CGAL {

// A double as a cpp_int fraction, exactly. CGAL 5.5 splits it through doubles, whose
// denominator overflows for the smallest doubles (2**1074 for a subnormal one: Boost then
// throws "Cannot convert a non-finite number to an integer"), and this is what Epick's exact
// predicates and the exact rationals make of every double. Declared before any use in every
// file: kernel.hpp includes this header.
template <>
struct Split_double<boost::multiprecision::cpp_int> {
    void operator()(double d, boost::multiprecision::cpp_int& num,
                    boost::multiprecision::cpp_int& den) const {
        den = 1;
        if (d == 0 || !std::isfinite(d)) {
            num = boost::multiprecision::cpp_int(d);  // 0, or Boost's error for inf and NaN
            return;
        }
        int exponent;
        const double mantissa = std::frexp(d, &exponent);  // |mantissa| in [0.5, 1)
        num = static_cast<std::int64_t>(std::ldexp(mantissa, 53));
        exponent -= 53;
        if (exponent >= 0)
            num <<= exponent;
        else
            den <<= -exponent;
    }
};

}  // namespace CGAL
#endif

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
    // Equal or neighbouring doubles, but for Boost's below the normal doubles: [0, DBL_MIN].
    // So narrowed, halving the interval (at most about 1000 steps, there, and none for GMP).
    auto [lo, hi] = CGAL::to_interval(q);
    while (lo != hi && std::nextafter(lo, hi) != hi) {
        const double mid = lo / 2 + hi / 2;
        if (mid == lo || mid == hi) break;  // (no such pair of doubles: a guard against a loop)
        const CGAL::Comparison_result side = CGAL::compare(q, Rational(mid));
        if (side == CGAL::EQUAL) return mid;
        (side == CGAL::SMALLER ? hi : lo) = mid;
    }
    if (lo == hi) return lo;
    const CGAL::Comparison_result side = CGAL::compare(q, (Rational(lo) + Rational(hi)) / 2);
    if (side != CGAL::EQUAL) return side == CGAL::SMALLER ? lo : hi;
    int exponent;
    return std::fmod(std::ldexp(std::frexp(lo, &exponent), 53), 2.0) == 0 ? lo : hi;
}

}  // namespace pydelaunay
