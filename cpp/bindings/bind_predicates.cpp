#include "arrays.hpp"
#include "pydelaunay/predicates.hpp"

namespace pydelaunay {
namespace {

using Signs = py::array_t<std::int8_t>;

// The Python layer broadcasts the arguments to one (k, 2) shape first.
std::size_t common_length(std::initializer_list<const PointArray*> arrays) {
    const PointArray& first = **arrays.begin();
    for (const PointArray* a : arrays) {
        require_points(*a, "points");
        if (a->shape(0) != first.shape(0)) throw std::invalid_argument("points must have equal lengths");
    }
    return static_cast<std::size_t>(first.shape(0));
}

using ThreePointPredicate = void (*)(const double*, const double*, const double*, std::size_t, std::int8_t*);

template <ThreePointPredicate predicate>
Signs three_point_signs(const PointArray& a, const PointArray& b, const PointArray& c) {
    const std::size_t n = common_length({&a, &b, &c});
    std::vector<std::int8_t> out(n);
    {
        py::gil_scoped_release release;
        predicate(a.data(), b.data(), c.data(), n, out.data());
    }
    return to_numpy(std::move(out), {static_cast<py::ssize_t>(n)});
}

Signs incircle_array(const PointArray& a, const PointArray& b, const PointArray& c, const PointArray& d) {
    const std::size_t n = common_length({&a, &b, &c, &d});
    std::vector<std::int8_t> out(n);
    {
        py::gil_scoped_release release;
        incircle(a.data(), b.data(), c.data(), d.data(), n, out.data());
    }
    return to_numpy(std::move(out), {static_cast<py::ssize_t>(n)});
}

}  // namespace

void bind_predicates(py::module_& m) {
    m.def("orient2d", &three_point_signs<&orient2d>, py::arg("a").noconvert(), py::arg("b").noconvert(),
          py::arg("c").noconvert());
    m.def("incircle", &incircle_array, py::arg("a").noconvert(), py::arg("b").noconvert(),
          py::arg("c").noconvert(), py::arg("d").noconvert());
    m.def("in_diametral_circle", &three_point_signs<&in_diametral_circle>, py::arg("a").noconvert(),
          py::arg("b").noconvert(), py::arg("c").noconvert());
}

}  // namespace pydelaunay
