#include <pybind11/stl.h>

#include <optional>

#include "arrays.hpp"
#include "pydelaunay/batch.hpp"

namespace pydelaunay {
namespace {

using OffsetArray = py::array_t<Offset, py::array::c_style>;
using IndexArray = py::array_t<Index, py::array::c_style>;
using MaskArray = py::array_t<std::uint8_t, py::array::c_style>;

// The Python layer has checked the offsets; this only guards against callers that skip it.
RaggedSets ragged_sets(const PointArray& points, const OffsetArray& offsets,
                       const std::optional<MaskArray>& skip) {
    require_points(points, "points");
    if (offsets.ndim() != 1 || offsets.shape(0) < 1)
        throw std::invalid_argument("offsets must have shape (s + 1,)");
    RaggedSets sets{points.data(), offsets.data(), static_cast<std::size_t>(offsets.shape(0) - 1), nullptr};
    if (offsets.data()[0] != 0 || sets.total() != static_cast<std::size_t>(points.shape(0)))
        throw std::invalid_argument("offsets must run from 0 to len(points)");
    for (std::size_t k = 0; k < sets.count; ++k)
        if (offsets.data()[k + 1] < offsets.data()[k])
            throw std::invalid_argument("offsets must not decrease");
    if (skip) {
        if (skip->ndim() != 1 || static_cast<std::size_t>(skip->shape(0)) != sets.count)
            throw std::invalid_argument("skip must have one entry per set");
        sets.skip = skip->data();
    }
    return sets;
}

// The errors as bound SetError objects (a list of copies: errors are few).
py::list error_list(const std::vector<SetError>& errors) {
    py::list out;
    for (const SetError& e : errors) out.append(py::cast(e));
    return out;
}

template <class T>
py::array_t<T> rows(std::vector<T>&& values, py::ssize_t width) {
    const auto n = static_cast<py::ssize_t>(values.size()) / width;
    if (width == 1) return to_numpy(std::move(values), {n});
    return to_numpy(std::move(values), {n, width});
}

DelaunayBatch triangulate_many_binding(const PointArray& points, const OffsetArray& offsets,
                                       const std::optional<MaskArray>& skip, unsigned workers,
                                       const py::object& progress, bool check_interrupts) {
    const RaggedSets sets = ragged_sets(points, offsets, skip);
    const BatchPoll poll = progress_reporter(progress, check_interrupts);
    return without_gil([&] { return triangulate_many(sets, workers, poll); });
}

PolygonBatch triangulate_polygons_binding(const PointArray& points, const OffsetArray& point_offsets,
                                          const IndexArray& segments, const OffsetArray& segment_offsets,
                                          const std::optional<MaskArray>& skip,
                                          const ConstrainedOptions& options, unsigned workers,
                                          const py::object& progress, bool check_interrupts) {
    const RaggedSets polygons = ragged_sets(points, point_offsets, skip);
    if (segments.ndim() != 2 || segments.shape(1) != 2)
        throw std::invalid_argument("segments must have shape (s, 2)");
    if (segment_offsets.ndim() != 1 ||
        static_cast<std::size_t>(segment_offsets.shape(0)) != polygons.count + 1 ||
        segment_offsets.data()[0] != 0 || segment_offsets.data()[polygons.count] != segments.shape(0))
        throw std::invalid_argument("segment_offsets must run from 0 to len(segments), one per polygon");
    for (std::size_t k = 0; k < polygons.count; ++k) {
        if (segment_offsets.data()[k + 1] < segment_offsets.data()[k])
            throw std::invalid_argument("segment_offsets must not decrease");
        for (Offset t = 2 * segment_offsets.data()[k]; t < 2 * segment_offsets.data()[k + 1]; ++t)
            if (segments.data()[t] < 0 || static_cast<std::size_t>(segments.data()[t]) >= polygons.size(k))
                throw std::invalid_argument("segments: index out of range in polygon " + std::to_string(k));
    }
    const BatchPoll poll = progress_reporter(progress, check_interrupts);
    py::gil_scoped_release release;
    return triangulate_polygons(polygons, segments.data(), segment_offsets.data(), options, workers, poll);
}

void check_batch_triangles_binding(const PointArray& points, const OffsetArray& point_offsets,
                                   const std::optional<MaskArray>& skip, const IndexArray& simplices,
                                   const OffsetArray& simplex_offsets, const IndexArray& neighbors) {
    const RaggedSets sets = ragged_sets(points, point_offsets, skip);
    if (simplices.ndim() != 2 || simplices.shape(1) != 3)
        throw std::invalid_argument("simplices must have shape (r, 3)");
    if (neighbors.ndim() != 2 || neighbors.shape(0) != simplices.shape(0) || neighbors.shape(1) != 3)
        throw std::invalid_argument("neighbors must have the shape of simplices");
    const Offset* offsets = simplex_offsets.data();
    if (simplex_offsets.ndim() != 1 || static_cast<std::size_t>(simplex_offsets.shape(0)) != sets.count + 1 ||
        offsets[0] != 0 || offsets[sets.count] != simplices.shape(0))
        throw std::invalid_argument("simplex_offsets must run from 0 to len(simplices), one per set");
    for (std::size_t k = 0; k < sets.count; ++k)
        if (offsets[k + 1] < offsets[k]) throw std::invalid_argument("simplex_offsets must not decrease");
    without_gil([&] { check_batch_triangles(sets, simplices.data(), offsets, neighbors.data()); });
}

void check_vertex_of_point_binding(const std::string& name, const IndexArray& vertex_of_point,
                                   const OffsetArray& offsets, const std::optional<MaskArray>& skip) {
    if (vertex_of_point.ndim() != 1 || offsets.ndim() != 1 || offsets.shape(0) < 1 ||
        offsets.data()[0] != 0 || offsets.data()[offsets.shape(0) - 1] != vertex_of_point.shape(0))
        throw std::invalid_argument(name + ": offsets must run from 0 to its length");
    const auto sets = static_cast<std::size_t>(offsets.shape(0) - 1);
    for (std::size_t k = 0; k < sets; ++k)
        if (offsets.data()[k + 1] < offsets.data()[k])
            throw std::invalid_argument("offsets must not decrease");
    if (skip && (skip->ndim() != 1 || static_cast<std::size_t>(skip->shape(0)) != sets))
        throw std::invalid_argument("skip must have one entry per set");
    const std::uint8_t* skipped = skip ? skip->data() : nullptr;
    without_gil([&] { check_vertex_of_point(name, vertex_of_point.data(), offsets.data(), sets, skipped); });
}

void bind_polygon_batch(py::module_& m) {
    py::class_<PolygonBatch> cls(m, "PolygonBatch");
    def_array(cls, "vertex_of_point", &PolygonBatch::vertex_of_point, 1,
              "per input point, local to its polygon");
    def_ragged(cls, "added_points", "added_offsets", &PolygonBatch::added_points, 2);
    def_ragged(cls, "simplices", "simplex_offsets", &PolygonBatch::simplices, 3);
    def_array(cls, "neighbors", &PolygonBatch::neighbors, 3);
    def_array(cls, "is_constrained", &PolygonBatch::is_constrained, 3);
    def_array(cls, "refinement_complete", &PolygonBatch::refinement_complete, 1);
    def_array(cls, "refine_failed", &PolygonBatch::refine_failed, 1);
    def_array(cls, "conforming_complete", &PolygonBatch::conforming_complete, 1);
    cls.def_readonly("errors", &PolygonBatch::errors);
}

}  // namespace

void bind_batch(py::module_& m) {
    py::class_<DelaunayBatch> delaunay(m, "DelaunayBatch", "triangulate_many's result: ragged rows per set.");
    def_array(delaunay, "vertex_of_point", &DelaunayBatch::vertex_of_point, 1, "per point, local to its set");
    def_array(delaunay, "dimensions", &DelaunayBatch::dimensions, 1,
              "per set, -1 for a skipped or failed one");
    def_ragged(delaunay, "simplices", "simplex_offsets", &DelaunayBatch::simplices, 3, "local point indices");
    def_array(delaunay, "neighbors", &DelaunayBatch::neighbors, 3, "local rows, with the simplex offsets");
    def_ragged(delaunay, "hull_loops", "hull_offsets", &DelaunayBatch::hull_loops, 1, "each set's hull loop");
    delaunay.def_property_readonly("errors", [](const DelaunayBatch& b) { return error_list(b.errors); });
    py::enum_<ErrorKind>(m, "ErrorKind")
        .value("value", ErrorKind::value)
        .value("cgal", ErrorKind::cgal)
        .value("memory", ErrorKind::memory)
        .value("intersection", ErrorKind::intersection)
        .value("other", ErrorKind::other);
    py::class_<SetError>(m, "SetError")
        .def_readonly("set", &SetError::set)
        .def_readonly("kind", &SetError::kind)
        .def_readonly("message", &SetError::message);
    bind_polygon_batch(m);
    m.def("triangulate_many", &triangulate_many_binding, py::arg("points").noconvert(),
          py::arg("offsets").noconvert(), py::arg("skip").noconvert() = py::none(), py::arg("workers") = 0,
          py::arg("progress") = py::none(), py::arg("check_interrupts") = false);
    m.def("triangulate_polygons", &triangulate_polygons_binding, py::arg("points").noconvert(),
          py::arg("point_offsets").noconvert(), py::arg("segments").noconvert(),
          py::arg("segment_offsets").noconvert(), py::arg("skip").noconvert() = py::none(),
          py::arg("options"), py::arg("workers") = 0, py::arg("progress") = py::none(),
          py::arg("check_interrupts") = false);
    m.def("check_batch_triangles", &check_batch_triangles_binding, py::arg("points").noconvert(),
          py::arg("point_offsets").noconvert(), py::arg("skip").noconvert(), py::arg("simplices").noconvert(),
          py::arg("simplex_offsets").noconvert(), py::arg("neighbors").noconvert(),
          "Raises ValueError unless a pickled batch's triangles are as the batches make them.");
    m.def("check_vertex_of_point", &check_vertex_of_point_binding, py::arg("name"),
          py::arg("vertex_of_point").noconvert(), py::arg("offsets").noconvert(), py::arg("skip").noconvert(),
          "Raises ValueError unless a pickled batch's vertex_of_point names kept points of its set.");
    m.def("worker_count", &worker_count, py::arg("requested"),
          "Threads a batch uses for `requested` workers: every core for 0.");
}

}  // namespace pydelaunay
