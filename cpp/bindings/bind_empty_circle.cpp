#include "arrays.hpp"
#include "pydelaunay/empty_circle.hpp"
#include "views.hpp"

namespace pydelaunay {
namespace {

Circumcircles circumcircles_of(const PointArray& points, const IndexArray& simplices,
                               const py::object& progress, bool check_interrupts) {
    require_points(points, "points");
    if (simplices.ndim() != 2 || simplices.shape(1) != 3)
        throw std::invalid_argument("simplices must have shape (m, 3)");
    TriangulationView tri;  // no walks: the neighbours are not needed
    tri.xy = points.data();
    tri.n = static_cast<std::size_t>(points.shape(0));
    tri.simplices = simplices.data();
    tri.m = static_cast<std::size_t>(simplices.shape(0));
    Watch watch(progress_reporter(progress, check_interrupts));
    return without_gil([&] { return circumcircles(tri, watch); });
}

// The walk turns around vertices in the triangles when there are any, else (collinear points)
// follows the compressed rows.
Crossings voronoi_crossings_of(const PointArray& points, const IndexArray& simplices,
                               const IndexArray& neighbors, const IndexArray& indptr,
                               const IndexArray& indices, const PointArray& a, const PointArray& b,
                               const IndexArray& start, bool check_interrupts) {
    const TriangulationView tri = triangulation(points, simplices, neighbors);
    require_points(a, "a");
    require_points(b, "b");
    const std::size_t s = static_cast<std::size_t>(a.shape(0));
    if (static_cast<std::size_t>(b.shape(0)) != s || static_cast<std::size_t>(start.size()) != s)
        throw std::invalid_argument("voronoi_crossings: inconsistent array shapes");
    const Graph g = graph(indptr, indices);
    Watch watch(progress_reporter(py::none(), check_interrupts));
    return without_gil([&] {
        const Stars stars = tri.m ? Stars(tri) : Stars(g);
        return voronoi_crossings(tri.xy, stars, a.data(), b.data(), start.data(), s, watch);
    });
}

}  // namespace

void bind_empty_circle(py::module_& m) {
    py::class_<Circumcircles> circles(m, "Circumcircles", "The circumcircle of each triangle.");
    def_array(circles, "centers", &Circumcircles::centers, 2, "(m, 2)");
    def_array(circles, "radii", &Circumcircles::radii, 1, "(m,)");

    py::class_<Crossings> crossings(m, "Crossings", "Each segment start and Voronoi-edge crossing.");
    def_array(crossings, "centers", &Crossings::centers, 2, "(c, 2) candidate centres");
    def_array(crossings, "radii", &Crossings::radii, 1, "(c,) distance to the nearest point(s)");
    def_array(crossings, "sites", &Crossings::sites, 2,
              "(c, 2) the two points equidistant there (-1 for a start)");

    m.def("circumcircles", &circumcircles_of, py::arg("points").noconvert(), py::arg("simplices").noconvert(),
          py::arg("progress") = py::none(), py::arg("check_interrupts") = false);
    m.def("voronoi_crossings", &voronoi_crossings_of, py::arg("points").noconvert(),
          py::arg("simplices").noconvert(), py::arg("neighbors").noconvert(), py::arg("indptr").noconvert(),
          py::arg("indices").noconvert(), py::arg("a").noconvert(), py::arg("b").noconvert(),
          py::arg("start").noconvert(), py::arg("check_interrupts") = false);
}

}  // namespace pydelaunay
