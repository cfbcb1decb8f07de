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

// Reports progress to `progress(done)` when it is not None, and turns a pending Ctrl-C into
// KeyboardInterrupt when `check_interrupts` (signals reach only the main thread), taking the
// GIL back for that moment. Neither: no report at all, so other threads never wait for the GIL.
Progress progress_reporter(const py::object& progress, bool check_interrupts) {
    if (progress.is_none() && !check_interrupts) return {};
    return [&progress](std::size_t done) {
        py::gil_scoped_acquire gil;
        if (PyErr_CheckSignals() != 0) throw py::error_already_set();
        if (!progress.is_none()) progress(done);
    };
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
