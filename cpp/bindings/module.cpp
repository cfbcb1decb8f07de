// pydelaunay._core: registers the exception mapping, then each topic's bindings.
#include <CGAL/exceptions.h>
#include <pybind11/pybind11.h>

#include "pydelaunay/exact.hpp"

namespace py = pybind11;

namespace pydelaunay {
void bind_batch(py::module_& m);
void bind_constrained(py::module_& m);
void bind_delaunay(py::module_& m);
void bind_empty_circle(py::module_& m);
void bind_graphs(py::module_& m);
void bind_mesh_data(py::module_& m);
void bind_neighbors(py::module_& m);
void bind_predicates(py::module_& m);
void bind_rings(py::module_& m);
void bind_voronoi(py::module_& m);
}  // namespace pydelaunay

PYBIND11_MODULE(_core, m) {
    m.doc() = "pydelaunay's compiled core over CGAL. Use the pydelaunay package, not this module.";
    // std::invalid_argument -> ValueError and std::bad_alloc -> MemoryError are pybind11's own.
    py::register_exception<CGAL::Failure_exception>(m, "CGALError", PyExc_RuntimeError);
    // Which exact arithmetic the build uses: "gmp" or "boost" (cmake/PydelaunayCGAL.cmake).
    m.attr("EXACT_ARITHMETIC") = pydelaunay::kExactArithmetic;
    pydelaunay::bind_delaunay(m);
    pydelaunay::bind_constrained(m);
    pydelaunay::bind_mesh_data(m);
    pydelaunay::bind_predicates(m);
    pydelaunay::bind_rings(m);
    pydelaunay::bind_graphs(m);
    pydelaunay::bind_neighbors(m);
    pydelaunay::bind_empty_circle(m);
    pydelaunay::bind_voronoi(m);
    pydelaunay::bind_batch(m);
}
