// Moving numpy arrays across the boundary: validated views in, capsule-owned vectors out.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstddef>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace pydelaunay {

namespace py = pybind11;

using PointArray = py::array_t<double, py::array::c_style>;

// The Python layer validates first; this only guards against callers that skip it.
inline void require_points(const PointArray& a, const char* name) {
    if (a.ndim() != 2 || a.shape(1) != 2)
        throw std::invalid_argument(std::string(name) + " must have shape (n, 2)");
}

// Hands the vector's buffer to numpy without copying; the capsule frees it with the array.
template <class T, class A>
py::array_t<T> to_numpy(std::vector<T, A>&& values, std::vector<py::ssize_t> shape) {
    auto* owner = new std::vector<T, A>(std::move(values));
    py::capsule capsule(owner, [](void* p) { delete static_cast<std::vector<T, A>*>(p); });
    return py::array_t<T>(std::move(shape), owner->data(), capsule);
}

// A read-only numpy view of `values` as rows of `width` ((rows,) for width 1), kept alive by
// `owner`, the Python object that holds them: nothing is copied.
template <class Vector>
py::array_t<typename Vector::value_type> readonly_view(const Vector& values, py::ssize_t width,
                                                       const py::object& owner) {
    const auto rows = static_cast<py::ssize_t>(values.size()) / width;
    std::vector<py::ssize_t> shape{rows};
    if (width != 1) shape.push_back(width);
    py::array_t<typename Vector::value_type> out(std::move(shape), values.data(), owner);
    py::detail::array_proxy(out.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
    return out;
}

// Exposes the vector field `field` of a bound result class as a read-only array property (a
// view into the C++ object, see readonly_view). One line per field (PythonCDT's def_array):
//     py::class_<FaceArrays> cls(m, "FaceArrays");
//     def_array(cls, "simplices", &FaceArrays::simplices, 3, "(m, 3) counter-clockwise triangles");
template <class Owner, class Vector>
void def_array(py::class_<Owner>& cls, const char* name, Vector Owner::*field, py::ssize_t width,
               const char* doc = nullptr) {
    cls.def_property_readonly(
        name,
        [field, width](const py::object& self) {
            return readonly_view(self.cast<const Owner&>().*field, width, self);
        },
        doc);
}

// The same for a ragged field (anything with `values` and `offsets` vectors): two properties,
// the rows of `width` values and their offsets (set k's rows are offsets[k] to offsets[k + 1]).
template <class Owner, class Rows>
void def_ragged(py::class_<Owner>& cls, const char* values_name, const char* offsets_name, Rows Owner::*field,
                py::ssize_t width, const char* doc = nullptr) {
    cls.def_property_readonly(
        values_name,
        [field, width](const py::object& self) {
            return readonly_view((self.cast<const Owner&>().*field).values, width, self);
        },
        doc);
    cls.def_property_readonly(offsets_name, [field](const py::object& self) {
        return readonly_view((self.cast<const Owner&>().*field).offsets, 1, self);
    });
}

// Reports progress(done) when `progress` is not None, and turns a pending Ctrl-C into
// KeyboardInterrupt when `check_interrupts` (signals reach only the main thread), taking the GIL
// back for that moment. Neither: no report at all, so other threads never wait for the GIL.
// Serves both Progress (insertions) and BatchPoll (batches, done = sets). Without a callback
// it keeps no reference to `progress` (which may then be a temporary).
inline std::function<void(std::size_t)> progress_reporter(const py::object& progress, bool check_interrupts) {
    if (progress.is_none() && !check_interrupts) return {};
    if (progress.is_none())
        return [](std::size_t) {
            py::gil_scoped_acquire gil;
            if (PyErr_CheckSignals() != 0) throw py::error_already_set();
        };
    return [&progress](std::size_t done) {
        py::gil_scoped_acquire gil;
        if (PyErr_CheckSignals() != 0) throw py::error_already_set();
        if (!progress.is_none()) progress(done);
    };
}

// The same for work reported with its (estimated) total: progress(done, total).
inline std::function<void(std::size_t, std::size_t)> progress_total_reporter(const py::object& progress,
                                                                             bool check_interrupts) {
    if (progress.is_none() && !check_interrupts) return {};
    return [&progress](std::size_t done, std::size_t total) {
        py::gil_scoped_acquire gil;
        if (PyErr_CheckSignals() != 0) throw py::error_already_set();
        if (!progress.is_none()) progress(done, total);
    };
}

// Runs f with the GIL released; what it returns is plain C++, handed back with the GIL held.
template <class F>
auto without_gil(F&& f) {
    py::gil_scoped_release release;
    return f();
}

}  // namespace pydelaunay
