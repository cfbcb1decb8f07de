#include <pybind11/stl.h>

#include <cmath>
#include <optional>
#include <string>
#include <utility>

#include "arrays.hpp"
#include "pydelaunay/constrained_pipeline.hpp"

namespace pydelaunay {
namespace {

using IndexArray = py::array_t<Index, py::array::c_style>;

CdtResult triangulate(const PointArray& points, const IndexArray& segments, const ConstrainedOptions& options,
                      const std::optional<IndexArray>& sources, const py::object& progress,
                      bool check_interrupts) {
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
    const PipelineProgress report = progress_total_reporter(progress, check_interrupts);
    py::gil_scoped_release release;
    return triangulate_constrained(points.data(), n, segments.data(), s, sources ? sources->data() : nullptr,
                                   options, report);
}

py::array_t<Index> find_simplex(const CdtQueries& self, const PointArray& xi) {
    require_points(xi, "xi");
    const auto n = static_cast<std::size_t>(xi.shape(0));
    std::vector<Index> out(n);
    {
        py::gil_scoped_release release;
        self.find_simplex(xi.data(), n, out.data());
    }
    return to_numpy(std::move(out), {static_cast<py::ssize_t>(n)});
}

// values: (points, a) per point of the triangulation, in its point rows. The queries are the
// `rows` of xi, and their values are written into those rows of out (of xi's length and
// values' width): no copies of the picked points and values. Returns out.
py::array_t<double> interpolate_rows(const CdtQueries& self, const PointArray& xi, const PointArray& values,
                                     const IndexArray& rows, py::array_t<double, py::array::c_style> out) {
    require_points(xi, "xi");
    if (values.ndim() != 2) throw std::invalid_argument("values must have shape (n, a)");
    const auto n = static_cast<std::size_t>(xi.shape(0)), width = static_cast<std::size_t>(values.shape(1));
    if (rows.ndim() != 1) throw std::invalid_argument("rows must have shape (k,)");
    if (out.ndim() != 2 || static_cast<std::size_t>(out.shape(0)) != n ||
        static_cast<std::size_t>(out.shape(1)) != width || !out.writeable())
        throw std::invalid_argument("out must be a writeable array of shape (len(xi), values.shape[1])");
    const auto k = static_cast<std::size_t>(rows.shape(0));
    for (std::size_t r = 0; r < k; ++r)
        if (rows.data()[r] < 0 || static_cast<std::size_t>(rows.data()[r]) >= n)
            throw std::invalid_argument("rows: index out of range in row " + std::to_string(r));
    double* into = out.mutable_data();
    {
        py::gil_scoped_release release;
        self.interpolate(xi.data(), k, values.data(), static_cast<std::size_t>(values.shape(0)), width, into,
                         rows.data());
    }
    return out;
}

// The area field from numpy arrays, checked: the Python layer validates first, and this keeps
// any caller that skips it from reading out of range.
AreaField make_area_field(const PointArray& points, const IndexArray& triangles, const PointArray& max_area,
                          std::string name) {
    require_points(points, "AreaField points");
    if (triangles.ndim() != 2 || triangles.shape(1) != 3)
        throw std::invalid_argument("AreaField triangles must have shape (m, 3)");
    const auto n = static_cast<std::size_t>(points.shape(0)),
               m = static_cast<std::size_t>(triangles.shape(0));
    if (max_area.ndim() != 1 || static_cast<std::size_t>(max_area.shape(0)) != m)
        throw std::invalid_argument("AreaField max_area must have shape (m,): one bound per triangle");
    for (std::size_t k = 0; k < 2 * n; ++k)
        if (!std::isfinite(points.data()[k]))
            throw std::invalid_argument("AreaField points: not finite in row " + std::to_string(k / 2));
    for (std::size_t k = 0; k < 3 * m; ++k)
        if (triangles.data()[k] < 0 || static_cast<std::size_t>(triangles.data()[k]) >= n)
            throw std::invalid_argument("AreaField triangles: index out of range in row " +
                                        std::to_string(k / 3));
    AreaField field;
    field.points.assign(points.data(), points.data() + 2 * n);
    field.triangles.assign(triangles.data(), triangles.data() + 3 * m);
    field.max_area.assign(max_area.data(), max_area.data() + m);
    field.name = std::move(name);
    return field;
}

void bind_area_field(py::module_& m) {
    py::class_<AreaField> field(m, "AreaField");
    field.def(py::init(&make_area_field), py::arg("points").noconvert(), py::arg("triangles").noconvert(),
              py::arg("max_area").noconvert(), py::arg("name") = "triangle_max_area",
              "A bound on triangle areas per background triangle (<= 0 or NaN: none there).");
    def_array(field, "points", &AreaField::points, 2, "(n, 2) the background's points");
    def_array(field, "triangles", &AreaField::triangles, 3, "(m, 3) the background's triangles");
    def_array(field, "max_area", &AreaField::max_area, 1, "(m,) the bound in each background triangle");
    field.def_readonly("name", &AreaField::name, "what messages call the field");
}

void bind_options(py::module_& m) {
    py::enum_<DomainRule>(m, "DomainRule")
        .value("hull", DomainRule::hull)
        .value("enclosed", DomainRule::enclosed)
        .value("nesting", DomainRule::nesting);
    py::enum_<Conforming>(m, "Conforming")
        .value("none", Conforming::none)
        .value("delaunay", Conforming::delaunay)
        .value("gabriel", Conforming::gabriel);
    py::enum_<IntersectionPolicy>(m, "IntersectionPolicy")
        .value("split", IntersectionPolicy::split)
        .value("raise_", IntersectionPolicy::raise_);
    py::class_<ConstrainedOptions>(m, "ConstrainedOptions")
        .def(py::init<>())
        .def_readwrite("domain", &ConstrainedOptions::domain)
        .def_readwrite("conforming", &ConstrainedOptions::conforming)
        .def_readwrite("on_intersection", &ConstrainedOptions::on_intersection)
        .def_property(
            "holes",
            [](const ConstrainedOptions& self) {
                return to_numpy(std::vector<double>(self.holes),
                                {static_cast<py::ssize_t>(self.holes.size() / 2), 2});
            },
            [](ConstrainedOptions& self, const PointArray& seeds) {
                require_points(seeds, "holes");
                self.holes.assign(seeds.data(), seeds.data() + 2 * seeds.shape(0));
            },
            "hole seeds, (h, 2)")
        .def_readwrite("refine", &ConstrainedOptions::refine)
        .def_readwrite("min_angle", &ConstrainedOptions::min_angle)
        .def_readwrite("max_area", &ConstrainedOptions::max_area)
        .def_readwrite("max_edge", &ConstrainedOptions::max_edge)
        // A copy each way: a view into the options would outlive a field set again.
        .def_property(
            "area_field", [](const ConstrainedOptions& self) { return self.area_field; },
            [](ConstrainedOptions& self, std::optional<AreaField> field) {
                self.area_field = std::move(field);
            },
            "the area bound that varies over the domain, or None")
        .def_readwrite("max_points", &ConstrainedOptions::max_points)
        .def_readwrite("lloyd_iterations", &ConstrainedOptions::lloyd_iterations);
    m.attr("MAX_ADDED_POINTS") = kMaxAddedPoints;
    m.def("conforming_budget", &conforming_budget, py::arg("points"), py::arg("segments"),
          "The most points conforming adds to points and segments.");
}

void bind_results(py::module_& m) {
    py::class_<CdtArrays> arrays(m, "CdtArrays");
    def_array(arrays, "added_points", &CdtArrays::added_points, 2, "(x, y) of the points CGAL added");
    def_array(arrays, "simplices", &CdtArrays::simplices, 3, "the domain's triangles");
    def_array(arrays, "points_outside_domain", &CdtArrays::points_outside_domain, 1);
    py::class_<CdtFaceArrays> faces(m, "CdtFaceArrays");
    def_array(faces, "neighbors", &CdtFaceArrays::neighbors, 3);
    def_array(faces, "is_constrained", &CdtFaceArrays::is_constrained, 3);
    def_array(faces, "region", &CdtFaceArrays::region, 1);
    py::class_<CdtPieces> pieces(m, "CdtPieces");
    def_array(pieces, "constraint_edges", &CdtPieces::constraint_edges, 2);
    def_array(pieces, "constraint_source", &CdtPieces::constraint_source, 1);
    py::class_<CdtResult> result(m, "CdtResult");
    result.def_readonly("core", &CdtResult::core);
    def_array(result, "vertex_of_point", &CdtResult::vertex_of_point, 1);
    result.def_readonly("arrays", &CdtResult::arrays);
    def_array(result, "holes_outside_domain", &CdtResult::holes_outside_domain, 1);
    result.def_readonly("conforming_complete", &CdtResult::conforming_complete)
        .def_readonly("refinement_complete", &CdtResult::refinement_complete)
        .def_readonly("refinement_stalled", &CdtResult::refinement_stalled)
        .def_readonly("refine_failure", &CdtResult::refine_failure);
}

}  // namespace

void bind_constrained(py::module_& m) {
    py::register_exception<IntersectingConstraints>(m, "IntersectingConstraintsError", PyExc_ValueError)
        .attr("__doc__") = "Two input segments cross or overlap, and on_intersection='raise' was asked for.";
    bind_area_field(m);
    bind_options(m);
    py::class_<CdtQueries>(m, "CdtQueries")
        .def("face_arrays",
             [](const CdtQueries& self) { return without_gil([&] { return self.face_arrays(); }); })
        .def("constraint_pieces",
             [](const CdtQueries& self) { return without_gil([&] { return self.constraint_pieces(); }); })
        .def("find_simplex", &find_simplex, py::arg("xi").noconvert())
        .def("interpolate", &interpolate_rows, py::arg("xi").noconvert(), py::arg("values").noconvert(),
             py::arg("rows").noconvert(), py::arg("out").noconvert());
    bind_results(m);
    m.def("triangulate_constrained", &triangulate, py::arg("points").noconvert(),
          py::arg("segments").noconvert(), py::arg("options"), py::arg("sources").noconvert() = py::none(),
          py::arg("progress") = py::none(), py::arg("check_interrupts") = false,
          "The constrained pipeline: build, crossing check, conforming, domain, refinement.");
}

}  // namespace pydelaunay
