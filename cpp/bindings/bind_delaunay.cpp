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

// Into `out` (q x width, C order), as the core's interpolation writes it.
void natural_neighbor_interpolate(const DelaunayCore& self, const PointArray& xi,
                                  const py::array_t<double, py::array::c_style>& values,
                                  const py::array_t<double, py::array::c_style>& fill,
                                  py::array_t<double, py::array::c_style>& out) {
    require_points(xi, "xi");
    if (values.ndim() != 2 || out.ndim() != 2 || out.shape(0) != xi.shape(0) ||
        out.shape(1) != values.shape(1))
        throw std::invalid_argument("values must be (n, k) and out (q, k) for q queries");
    if (fill.ndim() != 1 || fill.shape(0) != values.shape(1))
        throw std::invalid_argument("fill must have a value per column of values");
    const auto n = static_cast<std::size_t>(xi.shape(0));
    const auto rows = static_cast<std::size_t>(values.shape(0)),
               width = static_cast<std::size_t>(values.shape(1));
    double* target = out.mutable_data();
    py::gil_scoped_release release;
    self.natural_neighbor_interpolate(xi.data(), n, values.data(), rows, width, fill.data(), target);
}

FaceArrays insert(DelaunayCore& self, const PointArray& points, Index first_index, const py::object& progress,
                  bool check_interrupts) {
    require_points(points, "points");
    const std::size_t n = static_cast<std::size_t>(points.shape(0));
    const Progress report = progress_reporter(progress, check_interrupts);
    std::vector<Index> vertex_of_point(n);
    FaceArrays out = without_gil(
        [&] { return self.insert(points.data(), n, first_index, vertex_of_point.data(), report); });
    out.vertex_of_point = std::move(vertex_of_point);
    return out;
}

}  // namespace

void bind_delaunay(py::module_& m) {
    py::class_<FaceArrays> faces(m, "FaceArrays",
                                 "DelaunayCore.insert's result: the faces, as scipy.spatial lays them out.");
    def_array(faces, "simplices", &FaceArrays::simplices, 3, "(m, 3) counter-clockwise triangles");
    def_array(faces, "neighbors", &FaceArrays::neighbors, 3,
              "(m, 3) the row opposite each corner, -1 on the hull");
    def_array(faces, "hull_loop", &FaceArrays::hull_loop, 1, "the counter-clockwise loop of hull vertices");
    def_array(faces, "vertex_of_point", &FaceArrays::vertex_of_point, 1, "the vertex of each point inserted");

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
        .def("nearest_vertex", &run_query<&DelaunayCore::nearest_vertex>, py::arg("xi").noconvert())
        .def("natural_neighbor_interpolate", &natural_neighbor_interpolate, py::arg("xi").noconvert(),
             py::arg("values").noconvert(), py::arg("fill").noconvert(), py::arg("out").noconvert());
}

}  // namespace pydelaunay
