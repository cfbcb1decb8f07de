#include <pybind11/stl.h>

#include "arrays.hpp"
#include "pydelaunay/delaunay.hpp"

namespace pydelaunay {
namespace {

using QueryFn = void (DelaunayCore::*)(const double*, std::size_t, Index*) const;

// A vectorized query over (q, 2) points, run without the GIL.
template <QueryFn query>
py::array_t<Index> run_query(const DelaunayCore& self, const PointArray& xi) {
    require_points(xi, "xi");
    const std::size_t n = static_cast<std::size_t>(xi.shape(0));
    std::vector<Index> out(n);
    {
        py::gil_scoped_release release;
        (self.*query)(xi.data(), n, out.data());
    }
    return to_numpy(std::move(out), {static_cast<py::ssize_t>(n)});
}

// Returns (vertex_of_point, simplices, neighbors, hull_vertices).
py::tuple insert(DelaunayCore& self, const PointArray& points, Index first_index, const py::object& progress,
                 bool check_interrupts) {
    require_points(points, "points");
    const std::size_t n = static_cast<std::size_t>(points.shape(0));
    std::vector<Index> vertex_of_point(n);
    const Progress report = progress_reporter(progress, check_interrupts);
    FaceArrays faces;
    {
        py::gil_scoped_release release;
        faces = self.insert(points.data(), n, first_index, vertex_of_point.data(), report);
    }
    const auto m = static_cast<py::ssize_t>(faces.simplices.size() / 3);
    const auto h = static_cast<py::ssize_t>(faces.hull_vertices.size());
    return py::make_tuple(to_numpy(std::move(vertex_of_point), {static_cast<py::ssize_t>(n)}),
                          to_numpy(std::move(faces.simplices), {m, 3}),
                          to_numpy(std::move(faces.neighbors), {m, 3}),
                          to_numpy(std::move(faces.hull_vertices), {h}));
}

}  // namespace

void bind_delaunay(py::module_& m) {
    py::class_<DelaunayCore>(m, "DelaunayCore")
        .def(py::init<>())
        .def("copy",
             [](const DelaunayCore& self) {
                 py::gil_scoped_release release;
                 return new DelaunayCore(self);
             })
        .def("insert", &insert, py::arg("points").noconvert(), py::arg("first_index"),
             py::arg("progress") = py::none(), py::arg("check_interrupts") = false)
        .def_property_readonly_static("progress_every", [](const py::object&) { return kProgressEvery; })
        .def_property_readonly("dimension", &DelaunayCore::dimension)
        .def_property_readonly("number_of_vertices", &DelaunayCore::number_of_vertices)
        .def("find_simplex", &run_query<&DelaunayCore::find_simplex>, py::arg("xi").noconvert())
        .def("nearest_vertex", &run_query<&DelaunayCore::nearest_vertex>, py::arg("xi").noconvert());
}

}  // namespace pydelaunay
