// Exact geometric predicates, vectorized over arrays of points.
#pragma once

#include <cstddef>
#include <cstdint>

namespace pydelaunay {

// out[k] = sign of the orientation of (a[k], b[k], c[k]): +1 counter-clockwise, -1 clockwise,
// 0 collinear. Points are (x, y) interleaved.
void orient2d(const double* a, const double* b, const double* c, std::size_t n, std::int8_t* out);

// out[k] = +1 when d[k] lies inside the circle through a[k], b[k], c[k] taken counter-clockwise,
// -1 outside, 0 on it (the sign flips when a, b, c are clockwise), as in Shewchuk's incircle.
void incircle(const double* a, const double* b, const double* c, const double* d, std::size_t n,
              std::int8_t* out);

// out[k] = +1 when c[k] lies inside the circle with diameter a[k]b[k], -1 outside, 0 on it:
// the Gabriel test.
void in_diametral_circle(const double* a, const double* b, const double* c, std::size_t n, std::int8_t* out);

}  // namespace pydelaunay
