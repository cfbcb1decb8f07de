#include "pydelaunay/predicates.hpp"

#include "pydelaunay/kernel.hpp"

namespace pydelaunay {
void orient2d(const double* a, const double* b, const double* c, std::size_t n, std::int8_t* out) {
    const auto orientation = Kernel().orientation_2_object();
    for (std::size_t k = 0; k < n; ++k)
        out[k] = static_cast<std::int8_t>(orientation(point_at(a, k), point_at(b, k), point_at(c, k)));
}

void incircle(const double* a, const double* b, const double* c, const double* d, std::size_t n,
              std::int8_t* out) {
    const auto side = Kernel().side_of_oriented_circle_2_object();
    for (std::size_t k = 0; k < n; ++k)
        out[k] =
            static_cast<std::int8_t>(side(point_at(a, k), point_at(b, k), point_at(c, k), point_at(d, k)));
}

void in_diametral_circle(const double* a, const double* b, const double* c, std::size_t n, std::int8_t* out) {
    const auto side = Kernel().side_of_bounded_circle_2_object();
    for (std::size_t k = 0; k < n; ++k)  // CGAL's bounded side is +1, its unbounded side -1
        out[k] = static_cast<std::int8_t>(side(point_at(a, k), point_at(b, k), point_at(c, k)));
}

}  // namespace pydelaunay
