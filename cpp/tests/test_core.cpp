// Tests of the plain C++ core through its headers, without Python: the properties a Delaunay
// triangulation must have by the theory, decided with CGAL's exact predicates.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <cstddef>
#include <set>
#include <utility>
#include <vector>

#include "pydelaunay/constrained.hpp"
#include "pydelaunay/constrained_pipeline.hpp"
#include "pydelaunay/delaunay.hpp"
#include "pydelaunay/kernel.hpp"

using namespace pydelaunay;

namespace {

// (x, y) interleaved, x fastest.
std::vector<double> grid(int nx, int ny) {
    std::vector<double> xy;
    for (int y = 0; y < ny; ++y)
        for (int x = 0; x < nx; ++x) {
            xy.push_back(x);
            xy.push_back(y);
        }
    return xy;
}

Point point(const std::vector<double>& xy, Index i) {
    return point_at(xy.data(), static_cast<std::size_t>(i));
}

template <class Simplices>
std::set<std::pair<Index, Index>> edges_of(const Simplices& simplices) {
    std::set<std::pair<Index, Index>> edges;
    for (std::size_t j = 0; j < simplices.size(); j += 3)
        for (std::size_t i = 0; i < 3; ++i) {
            const Index a = simplices[j + i], b = simplices[j + (i + 1) % 3];
            edges.emplace(std::min(a, b), std::max(a, b));
        }
    return edges;
}

struct Built {
    std::vector<double> xy;
    std::vector<Index> vertex_of_point;
    FaceArrays faces;
};

Built triangulate(DelaunayCore& core, std::vector<double> xy) {
    const std::size_t n = xy.size() / 2;
    std::vector<Index> vertex_of_point(n);
    FaceArrays faces = core.insert(xy.data(), n, 0, vertex_of_point.data());
    return {std::move(xy), std::move(vertex_of_point), std::move(faces)};
}

}  // namespace

TEST_CASE("a grid's Delaunay triangulation: counter-clockwise, empty circles, Euler's relations") {
    DelaunayCore core;
    const Built b = triangulate(core, grid(6, 5));
    const std::size_t n = 30, h = b.faces.hull_loop.size();
    const auto& s = b.faces.simplices;

    CHECK(core.dimension() == 2);
    CHECK(core.number_of_vertices() == n);
    CHECK(h == 18);  // every boundary point of the grid, the collinear ones included
    CHECK(s.size() / 3 == 2 * n - 2 - h);
    CHECK(edges_of(s).size() == 3 * n - 3 - h);

    const Kernel kernel;
    for (std::size_t j = 0; j < s.size(); j += 3) {
        const Point p = point(b.xy, s[j]), q = point(b.xy, s[j + 1]), r = point(b.xy, s[j + 2]);
        CHECK(kernel.orientation_2_object()(p, q, r) == CGAL::LEFT_TURN);
        for (Index v = 0; v < static_cast<Index>(n); ++v)  // grids are cocircular: boundary allowed
            CHECK(kernel.side_of_oriented_circle_2_object()(p, q, r, point(b.xy, v)) !=
                  CGAL::ON_POSITIVE_SIDE);
    }
}

TEST_CASE("neighbors are symmetric and -1 exactly across the hull") {
    DelaunayCore core;
    const Built b = triangulate(core, grid(4, 4));
    const auto& s = b.faces.simplices;
    const auto& nb = b.faces.neighbors;
    std::size_t on_hull = 0;
    for (std::size_t j = 0; j < nb.size() / 3; ++j)
        for (std::size_t i = 0; i < 3; ++i) {
            const Index k = nb[3 * j + i];
            if (k < 0) {
                ++on_hull;
                continue;
            }
            const auto* back = &nb[3 * static_cast<std::size_t>(k)];
            CHECK(std::count(back, back + 3, static_cast<Index>(j)) == 1);
            // The vertex opposite the shared edge is not a vertex of the neighbour.
            const auto* other = &s[3 * static_cast<std::size_t>(k)];
            CHECK(std::count(other, other + 3, s[3 * j + i]) == 0);
        }
    CHECK(on_hull == b.faces.hull_loop.size());
}

TEST_CASE("an exact duplicate maps to the lowest index with its coordinates") {
    std::vector<double> xy = grid(3, 3);
    const std::array<double, 6> again{2, 2, 0, 0, 2, 2};  // points 8, 0 and 8 again
    xy.insert(xy.end(), again.begin(), again.end());
    DelaunayCore core;
    const Built b = triangulate(core, xy);
    CHECK(core.number_of_vertices() == 9);
    for (Index i = 0; i < 9; ++i) CHECK(b.vertex_of_point[static_cast<std::size_t>(i)] == i);
    CHECK(b.vertex_of_point[9] == 8);
    CHECK(b.vertex_of_point[10] == 0);
    CHECK(b.vertex_of_point[11] == 8);
}

TEST_CASE("collinear points make a triangulation of dimension 1 without triangles") {
    DelaunayCore core;
    const Built b = triangulate(core, {0, 0, 2, 2, 1, 1, 3, 3});
    CHECK(core.dimension() == 1);
    CHECK(b.faces.simplices.empty());
}

TEST_CASE("find_simplex finds the triangle of a point inside, -1 outside the hull") {
    DelaunayCore core;
    const Built b = triangulate(core, grid(3, 3));
    const auto& s = b.faces.simplices;
    const std::array<double, 4> queries{0.3, 0.1, 5, 5};
    std::array<Index, 2> found{};
    core.find_simplex(queries.data(), 2, found.data());
    REQUIRE(found[0] >= 0);
    const Kernel kernel;
    const Point q(queries[0], queries[1]);
    const std::size_t j = 3 * static_cast<std::size_t>(found[0]);
    for (std::size_t i = 0; i < 3; ++i)
        CHECK(kernel.orientation_2_object()(point(b.xy, s[j + i]), point(b.xy, s[j + (i + 1) % 3]), q) !=
              CGAL::RIGHT_TURN);
    CHECK(found[1] == -1);
}

TEST_CASE("a constrained square keeps a segment that is not a Delaunay edge") {
    // Points 4 and 5 are far apart across the square's middle, where 6 and 7 are close: the
    // Delaunay triangulation joins 6 and 7, the constraint forces 4-5 instead.
    const std::vector<double> xy{0, 0, 4, 0, 4, 4, 0, 4, 0.5, 2, 3.5, 2, 2, 1.5, 2, 2.5};
    const std::vector<Index> segments{0, 1, 1, 2, 2, 3, 3, 0, 4, 5};
    ConstrainedOptions options;  // the hull is the domain; crossings raise
    options.on_intersection = IntersectionPolicy::raise_;
    const CdtResult result =
        triangulate_constrained(xy.data(), 8, segments.data(), segments.size() / 2, nullptr, options);
    CHECK(result.vertex_of_point == std::vector<Index>{0, 1, 2, 3, 4, 5, 6, 7});
    const CdtArrays& arrays = result.arrays;
    CHECK(arrays.added_points.empty());
    CHECK(arrays.points_outside_domain.empty());
    CHECK(arrays.simplices.size() / 3 == 2 * 8 - 2 - 4);  // Euler, four hull vertices
    const auto edges = edges_of(arrays.simplices);
    CHECK(edges.count({4, 5}) == 1);
    CHECK(edges.count({6, 7}) == 0);

    const CdtPieces pieces = result.core.constraint_pieces();
    CHECK(pieces.constraint_source.size() == 5);
    bool found = false;
    for (std::size_t c = 0; c < pieces.constraint_source.size(); ++c)
        if (pieces.constraint_edges[2 * c] == 4 && pieces.constraint_edges[2 * c + 1] == 5)
            found = pieces.constraint_source[c] == 4;
    CHECK(found);
}

TEST_CASE("crossing segments are split at their exact crossing, or raise when asked") {
    // The square's diagonals cross at (2, 2), a double: the crossing is exactly that point.
    const std::vector<double> xy{0, 0, 4, 0, 4, 4, 0, 4};
    const std::vector<Index> diagonals{0, 2, 1, 3};
    ConstrainedOptions options;
    const CdtResult split = triangulate_constrained(xy.data(), 4, diagonals.data(), 2, nullptr, options);
    CHECK(split.arrays.added_points == std::vector<double>{2, 2});
    CHECK(split.arrays.simplices.size() / 3 == 4);
    CHECK(split.core.constraint_pieces().constraint_source.size() == 4);  // two pieces each

    options.on_intersection = IntersectionPolicy::raise_;
    CHECK_THROWS_WITH_AS(triangulate_constrained(xy.data(), 4, diagonals.data(), 2, nullptr, options),
                         "segments 0 and 1 cross or overlap at (2.0, 2.0)", IntersectingConstraints);
}

TEST_CASE("the constrained face base checks index()'s argument in every build") {
    // CGAL checks that a face is asked about its own vertex or neighbour only with assertions
    // on; a mesher that broke the triangulation would then go on on it. CheckedFaceBase
    // checks it in release builds too, as CGAL's assertion (what refine() catches).
    using Face_handle = ConstrainedTriangulation::Face_handle;
    using Vertex_handle = ConstrainedTriangulation::Vertex_handle;
    ConstrainedTriangulation ct;
    const auto a = ct.insert(Point(0, 0)), b = ct.insert(Point(1, 0)), c = ct.insert(Point(0, 1));
    const auto d = ct.insert(Point(1, 1));
    Face_handle f = ct.finite_faces_begin();
    int i;
    Vertex_handle outside;
    for (const auto v : {a, b, c, d})
        if (!f->has_vertex(v, i)) outside = v;
    REQUIRE(outside != Vertex_handle());
    CHECK_THROWS_WITH_AS(f->index(outside), doctest::Contains("v == V[2]"), CGAL::Failure_exception);
    CHECK(f->index(f->vertex(2)) == 2);
    const Face_handle g = ct.infinite_face();
    if (!f->has_neighbor(g))
        CHECK_THROWS_WITH_AS(f->index(g), doctest::Contains("n == N[2]"), CGAL::Failure_exception);
}
