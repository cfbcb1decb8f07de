// A point of the plane, and the vector arithmetic the geometry needs. Plain C++.
#pragma once

#include <cstddef>

namespace pydelaunay {

struct Vec {
    double x, y;
};

inline Vec operator-(Vec a, Vec b) { return {a.x - b.x, a.y - b.y}; }
inline Vec operator+(Vec a, Vec b) { return {a.x + b.x, a.y + b.y}; }
inline Vec operator*(double s, Vec a) { return {s * a.x, s * a.y}; }
inline double cross(Vec a, Vec b) { return a.x * b.y - a.y * b.x; }
inline double dot(Vec a, Vec b) { return a.x * b.x + a.y * b.y; }

// Point i of (x, y) interleaved coordinates.
inline Vec at(const double* xy, std::size_t i) { return {xy[2 * i], xy[2 * i + 1]}; }

}  // namespace pydelaunay
