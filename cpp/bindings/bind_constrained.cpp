#include <pybind11/stl.h>

#include <optional>

#include "arrays.hpp"
#include "pydelaunay/constrained.hpp"

namespace pydelaunay {
namespace {

using IndexArray = py::array_t<Index, py::array::c_style>;

DomainRule domain_rule(const std::string& name) {
    if (name == "hull") return DomainRule::hull;
    if (name == "enclosed") return DomainRule::enclosed;
    if (name == "nesting") return DomainRule::nesting;
    throw std::invalid_argument("domain must be 'hull', 'enclosed' or 'nesting', not '" + name + "'");
}

template <class T>
py::array_t<T> column(std::vector<T>&& values, py::ssize_t width) {
    const auto rows = static_cast<py::ssize_t>(values.size()) / width;
    if (width == 1) return to_numpy(std::move(values), {rows});
    return to_numpy(std::move(values), {rows, width});
}

py::array_t<Index> build(ConstrainedCore& self, const PointArray& points, const IndexArray& segments,
                         const std::optional<IndexArray>& sources) {
    require_points(points, "points");
    if (segments.ndim() != 2 || segments.shape(1) != 2)
        throw std::invalid_argument("segments must have shape (s, 2)");
    const auto n = static_cast<std::size_t>(points.shape(0));
    const auto s = static_cast<std::size_t>(segments.shape(0));
    for (std::size_t k = 0; k < 2 * s; ++k)
        if (segments.data()[k] < 0 || static_cast<std::size_t>(segments.data()[k]) >= n)
            throw std::invalid_argument("segments: index out of range in row " + std::to_string(k / 2));
    if (sources && (sources->ndim() != 1 || static_cast<std::size_t>(sources->shape(0)) != s))
        throw std::invalid_argument("sources must have one entry per segment");
    std::vector<Index> vertex_of_point(n);
    {
        py::gil_scoped_release release;
        self.build(points.data(), n, segments.data(), s, vertex_of_point.data(),
                   sources ? sources->data() : nullptr);
    }
    return to_numpy(std::move(vertex_of_point), {static_cast<py::ssize_t>(n)});
}

py::list crossings(const ConstrainedCore& self) {
    const std::vector<Crossing> found = without_gil([&] { return self.crossings(); });
    py::list out;
    for (const Crossing& c : found) out.append(py::make_tuple(c.first, c.second, c.x, c.y));
    return out;
}

std::vector<Index> mark_domain(ConstrainedCore& self, const std::string& rule, const PointArray& seeds) {
    require_points(seeds, "holes");
    const DomainRule r = domain_rule(rule);
    py::gil_scoped_release release;
    return self.mark_domain(r, seeds.data(), static_cast<std::size_t>(seeds.shape(0)));
}

py::dict arrays(ConstrainedCore& self) {
    CdtArrays a = without_gil([&] { return self.arrays(); });
    py::dict out;
    out["added_points"] = column(std::move(a.added_points), 2);
    out["simplices"] = column(std::move(a.simplices), 3);
    out["outside"] = column(std::move(a.outside), 1);
    return out;
}

py::dict face_arrays(const ConstrainedCore& self) {
    CdtFaceArrays a = without_gil([&] { return self.face_arrays(); });
    py::dict out;
    out["neighbors"] = column(std::move(a.neighbors), 3);
    out["is_constrained"] = column(std::move(a.is_constrained), 3);
    out["region"] = column(std::move(a.region), 1);
    return out;
}

py::dict constraint_pieces(const ConstrainedCore& self) {
    CdtPieces a = without_gil([&] { return self.constraint_pieces(); });
    py::dict out;
    out["constraint_edges"] = column(std::move(a.edges), 2);
    out["constraint_source"] = column(std::move(a.source), 1);
    return out;
}

py::array_t<Index> find_simplex(const ConstrainedCore& self, const PointArray& xi) {
    require_points(xi, "xi");
    const auto n = static_cast<std::size_t>(xi.shape(0));
    std::vector<Index> out(n);
    {
        py::gil_scoped_release release;
        self.find_simplex(xi.data(), n, out.data());
    }
    return to_numpy(std::move(out), {static_cast<py::ssize_t>(n)});
}

}  // namespace

void bind_constrained(py::module_& m) {
    py::class_<ConstrainedCore>(m, "ConstrainedCore")
        .def(py::init<>())
        .def("copy",
             [](const ConstrainedCore& self) {
                 py::gil_scoped_release release;
                 return new ConstrainedCore(self);
             })
        .def("build", &build, py::arg("points").noconvert(), py::arg("segments").noconvert(),
             py::arg("sources").noconvert() = py::none())
        .def("crossings", &crossings)
        .def("mark_domain", &mark_domain, py::arg("rule"), py::arg("holes").noconvert())
        .def("arrays", &arrays)
        .def("face_arrays", &face_arrays)
        .def("constraint_pieces", &constraint_pieces)
        .def("find_simplex", &find_simplex, py::arg("xi").noconvert())
        .def(
            "make_conforming",
            [](ConstrainedCore& self, bool gabriel, std::size_t max_points) {
                py::gil_scoped_release release;
                return self.make_conforming(gabriel, max_points);
            },
            py::arg("gabriel"), py::arg("max_points"))
        .def(
            "refined",
            [](const ConstrainedCore& self, double min_angle, double max_area, double max_edge,
               std::size_t max_points, int lloyd_iterations) {
                RefineResult result;
                std::unique_ptr<ConstrainedCore> core = without_gil([&] {
                    return refined_copy(self, min_angle, max_area, max_edge, max_points, lloyd_iterations,
                                        result);
                });
                return py::make_tuple(py::cast(std::move(core)), result.done, result.failure);
            },
            py::arg("min_angle"), py::arg("max_area"), py::arg("max_edge"), py::arg("max_points"),
            py::arg("lloyd_iterations"))
        .def_property_readonly("number_of_points", &ConstrainedCore::number_of_points);
}

}  // namespace pydelaunay
