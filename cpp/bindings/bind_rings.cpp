#include <pybind11/stl.h>

#include "arrays.hpp"
#include "pydelaunay/rings.hpp"

namespace pydelaunay {
namespace {

using OffsetArray = py::array_t<Offset, py::array::c_style>;
using IndexArray = py::array_t<Index, py::array::c_style>;

// The Python layer packs the rings itself; these only guard against callers that skip it.
void require_offsets(const OffsetArray& offsets, Offset end, const char* name) {
    if (offsets.ndim() != 1 || offsets.shape(0) < 1)
        throw std::invalid_argument(std::string(name) + " must have shape (k + 1,)");
    const Offset* o = offsets.data();
    const auto n = offsets.shape(0);
    if (o[0] != 0 || o[n - 1] != end)
        throw std::invalid_argument(std::string(name) + " must run from 0 to its end");
    for (py::ssize_t k = 1; k < n; ++k)
        if (o[k] < o[k - 1]) throw std::invalid_argument(std::string(name) + " must not decrease");
}

std::vector<RingIssue> check_rings_binding(const PointArray& points, const OffsetArray& ring_offsets,
                                           const OffsetArray& polygon_offsets, const IndexArray& shell) {
    require_points(points, "points");
    require_offsets(ring_offsets, static_cast<Offset>(points.shape(0)), "ring_offsets");
    const auto rings = static_cast<Offset>(ring_offsets.shape(0) - 1);
    require_offsets(polygon_offsets, rings, "polygon_offsets");
    if (shell.ndim() != 1 || shell.shape(0) != rings)
        throw std::invalid_argument("shell must have one entry per ring");
    const Offset* polygon = polygon_offsets.data();
    const std::size_t polygons = static_cast<std::size_t>(polygon_offsets.shape(0) - 1);
    for (std::size_t k = 0; k < polygons; ++k)
        for (Offset r = polygon[k]; r < polygon[k + 1]; ++r)
            if (shell.data()[r] < -1 || shell.data()[r] >= polygon[k + 1] - polygon[k])
                throw std::invalid_argument("shell must index a ring of the same polygon, or be -1");
    py::gil_scoped_release release;
    return check_rings(points.data(), ring_offsets.data(), polygon, polygons, shell.data());
}

}  // namespace

void bind_rings(py::module_& m) {
    py::enum_<RingFault>(m, "RingFault")
        .value("crossing", RingFault::crossing)
        .value("overlap", RingFault::overlap)
        .value("outside", RingFault::outside)
        .value("nested", RingFault::nested);
    py::class_<RingIssue>(m, "RingIssue")
        .def_readonly("polygon", &RingIssue::polygon)
        .def_readonly("fault", &RingIssue::fault)
        .def_readonly("ring", &RingIssue::ring)
        .def_readonly("other", &RingIssue::other)
        .def_property_readonly("start_x", [](const RingIssue& i) { return i.from.x; })
        .def_property_readonly("start_y", [](const RingIssue& i) { return i.from.y; })
        .def_property_readonly("end_x", [](const RingIssue& i) { return i.to.x; })
        .def_property_readonly("end_y", [](const RingIssue& i) { return i.to.y; });
    m.def("check_rings", &check_rings_binding, py::arg("points").noconvert(),
          py::arg("ring_offsets").noconvert(), py::arg("polygon_offsets").noconvert(),
          py::arg("shell").noconvert(),
          "Each bad polygon's first ring issue (ascending polygon); see rings.hpp.");
}

}  // namespace pydelaunay
