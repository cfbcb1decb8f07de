// The bounding box of points given as x, y interleaved: no CGAL here.
#pragma once

#include <algorithm>
#include <cstddef>
#include <limits>

namespace pydelaunay {

// The smallest axis-aligned box around some points; empty at first.
struct Extent {
    double xmin = std::numeric_limits<double>::infinity(), ymin = xmin;
    double xmax = -std::numeric_limits<double>::infinity(), ymax = xmax;

    // Grows the box around n points (x, y interleaved).
    void add(const double* xy, std::size_t n) {
        for (std::size_t i = 0; i < n; ++i) {
            xmin = std::min(xmin, xy[2 * i]);
            xmax = std::max(xmax, xy[2 * i]);
            ymin = std::min(ymin, xy[2 * i + 1]);
            ymax = std::max(ymax, xy[2 * i + 1]);
        }
    }
};

}  // namespace pydelaunay
