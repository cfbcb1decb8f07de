// The C++ baseline for benchmarks/bench_constrained.py: CGAL's constrained triangulation and
// mesher used the way their manuals show, with no Python in the way. Two commands; each prints one
// JSON line with the best of R in-process timings, in seconds, and the triangles of the best run.
//
//   domain FILE [R]   The "Triangulating a Polygonal Domain" example of the 2D Triangulation
//                     manual: a Constrained_Delaunay_triangulation_2 with Exact_predicates_tag and
//                     a nesting level in the face info. Range insertion of (point, index) pairs,
//                     then every segment (the rings' edges, ring after ring) as a constraint
//                     between the vertices of its end points, mark_domains, and the in-domain
//                     triangles as vertex indices (std::vector<int>): the work of a binding.
//                     FILE (little-endian): int64 n, int64 s, n (x, y) float64 pairs, then s
//                     (i, j) int32 pairs indexing the points.
//   soup FILE [R]     A segment soup with crossings (FILE as for domain): the same triangulation,
//                     range insertion, then each segment as a constraint between its end
//                     points' vertices; Exact_predicates_tag computes each crossing in doubles
//                     as it meets it and inserts it as a vertex (no snap rounding). Out: every
//                     finite triangle as vertex indices (crossing vertices numbered after the input).
//   refine AREA EDGE ANGLE [R]
//                     The unit square meshed by refine_Delaunay_mesh_2 (the 2D Conforming
//                     Triangulations and Meshes manual) with a smallest angle of ANGLE degrees,
//                     under Delaunay_mesh_size_criteria_2 with either an area bound on top
//                     (AreaCriteria, areas <= AREA: "area") or its own edge bound (edges <= EDGE:
//                     "edge"); then the vertex coordinates (std::vector<double>) and the triangles
//                     as vertex indices.
//
// The example inserts each polygon as a point sequence (insert_constraint(first, last, true)); with
// the points already in, that overload would locate every ring point again from an arbitrary face,
// so the rings go in by vertex handle instead, as a binding holding the indices does. Reading the
// file is not timed; building the input containers from it is, and the destruction is not.
// Usage: cgal_cdt_baseline domain FILE [R=3] | soup FILE [R=3] | refine AREA EDGE ANGLE [R=3] | --version

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Delaunay_mesh_face_base_2.h>
#include <CGAL/Delaunay_mesh_size_criteria_2.h>
#include <CGAL/Delaunay_mesh_vertex_base_2.h>
#include <CGAL/Delaunay_mesher_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <CGAL/version.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <fstream>
#include <iostream>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_2;

// The polygon example's types, with the input index as vertex info.
struct FaceInfo2 {
    int nesting_level = -1;
    bool in_domain() const { return nesting_level % 2 == 1; }
};
using DomainVb = CGAL::Triangulation_vertex_base_with_info_2<unsigned, K>;
using DomainFbb = CGAL::Triangulation_face_base_with_info_2<FaceInfo2, K>;
using DomainFb = CGAL::Constrained_triangulation_face_base_2<K, DomainFbb>;
using DomainTds = CGAL::Triangulation_data_structure_2<DomainVb, DomainFb>;
using DomainCdt = CGAL::Constrained_Delaunay_triangulation_2<K, DomainTds, CGAL::Exact_predicates_tag>;

// The mesher example's types, with a vertex index to number the output.
using MeshVb = CGAL::Triangulation_vertex_base_with_info_2<unsigned, K, CGAL::Delaunay_mesh_vertex_base_2<K>>;
using MeshFb = CGAL::Delaunay_mesh_face_base_2<K>;
using MeshTds = CGAL::Triangulation_data_structure_2<MeshVb, MeshFb>;
using MeshCdt = CGAL::Constrained_Delaunay_triangulation_2<K, MeshTds>;

// The documented Delaunay_mesh_size_criteria_2 (angle; no edge bound) with an area bound on top.
// Not CGAL's own Delaunay_mesh_area_criteria_2: it is undocumented and in 5.5 its squared sine
// lacks a factor 4 (every angle under 45 degrees is bad, and refinement never ends), it drops the
// angle bound given to it, and it leaves the squared area unscaled in the quality's size.
class AreaCriteria : public CGAL::Delaunay_mesh_size_criteria_2<MeshCdt> {
    using Base = CGAL::Delaunay_mesh_size_criteria_2<MeshCdt>;

  public:
    AreaCriteria(double angle_bound, double area_bound)
        : CGAL::Delaunay_mesh_criteria_2<MeshCdt>(angle_bound),
          Base(angle_bound, 0),
          area_bound_(area_bound) {}

    class Is_bad : public Base::Is_bad {
      public:
        Is_bad(double angle_bound, double area_bound, const MeshCdt::Geom_traits& traits)
            : Base::Is_bad(angle_bound, 0, traits), area_bound_(area_bound) {}
        using Base::Is_bad::operator();
        // As the size criterion does with edge lengths: a size above 1 is too big, and split first.
        CGAL::Mesh_2::Face_badness operator()(const MeshCdt::Face_handle& f, Quality& q) const {
            const CGAL::Mesh_2::Face_badness badness = Base::Is_bad::operator()(f, q);
            q.second =
                CGAL::area(f->vertex(0)->point(), f->vertex(1)->point(), f->vertex(2)->point()) / area_bound_;
            return q.size() > 1 ? CGAL::Mesh_2::IMPERATIVELY_BAD : badness;
        }

      private:
        double area_bound_;
    };

    Is_bad is_bad_object() const { return Is_bad(bound(), area_bound_, traits); }

  private:
    double area_bound_;
};

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
    return std::chrono::duration<double>(Clock::now() - start).count();
}

struct Domain {
    std::vector<Point> points;
    std::vector<std::int32_t> segments;  // (i, j) pairs
};

template <class T>
void read_into(std::ifstream& in, T* data, std::size_t count, const std::string& path) {
    in.read(reinterpret_cast<char*>(data), static_cast<std::streamsize>(count * sizeof(T)));
    if (!in) throw std::runtime_error(path + ": file too short");
}

Domain read_domain(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw std::runtime_error("cannot open " + path);
    std::int64_t sizes[2];
    read_into(in, sizes, 2, path);
    std::vector<double> xy(2 * static_cast<std::size_t>(sizes[0]));
    Domain domain;
    domain.segments.resize(2 * static_cast<std::size_t>(sizes[1]));
    read_into(in, xy.data(), xy.size(), path);
    read_into(in, domain.segments.data(), domain.segments.size(), path);
    for (const std::int32_t i : domain.segments)
        if (i < 0 || i >= sizes[0]) throw std::runtime_error(path + ": segment index out of range");
    domain.points.reserve(xy.size() / 2);
    for (std::size_t i = 0; i < xy.size(); i += 2) domain.points.emplace_back(xy[i], xy[i + 1]);
    return domain;
}

struct Run {
    double seconds;
    std::size_t triangles;     // in the domain, so the work cannot be optimized away and can be checked
    std::size_t vertices = 0;  // soup: input points and crossing points
};

// From the polygon example: the faces reachable from `start` without crossing a constraint get
// nesting level `index`; the constrained edges met on the way go to `border`.
void mark_domains(DomainCdt& ct, DomainCdt::Face_handle start, int index,
                  std::deque<DomainCdt::Edge>& border) {
    if (start->info().nesting_level != -1) return;
    std::deque<DomainCdt::Face_handle> queue{start};
    while (!queue.empty()) {
        const DomainCdt::Face_handle fh = queue.front();
        queue.pop_front();
        if (fh->info().nesting_level != -1) continue;
        fh->info().nesting_level = index;
        for (int i = 0; i < 3; ++i) {
            const DomainCdt::Edge e(fh, i);
            const DomainCdt::Face_handle n = fh->neighbor(i);
            if (n->info().nesting_level != -1) continue;
            if (ct.is_constrained(e))
                border.push_back(e);
            else
                queue.push_back(n);
        }
    }
}

// From the polygon example: nesting levels from the infinite face (0) inwards; odd is in.
void mark_domains(DomainCdt& cdt) {
    for (const DomainCdt::Face_handle f : cdt.all_face_handles()) f->info().nesting_level = -1;
    std::deque<DomainCdt::Edge> border;
    mark_domains(cdt, cdt.infinite_face(), 0, border);
    while (!border.empty()) {
        const DomainCdt::Edge e = border.front();
        border.pop_front();
        const DomainCdt::Face_handle n = e.first->neighbor(e.second);
        if (n->info().nesting_level == -1) mark_domains(cdt, n, e.first->info().nesting_level + 1, border);
    }
}

// The points by range insertion, then the segments as constraints between their vertices;
// returns the vertex of each point.
std::vector<DomainCdt::Vertex_handle> insert_domain(const Domain& domain, DomainCdt& cdt) {
    std::vector<std::pair<Point, unsigned>> pairs;
    pairs.reserve(domain.points.size());
    for (std::size_t i = 0; i < domain.points.size(); ++i) pairs.emplace_back(domain.points[i], unsigned(i));
    cdt.insert(pairs.begin(), pairs.end());
    std::vector<DomainCdt::Vertex_handle> vertex(domain.points.size());
    for (const DomainCdt::Vertex_handle v : cdt.finite_vertex_handles()) vertex[v->info()] = v;
    for (std::size_t k = 0; k < domain.segments.size(); k += 2)
        cdt.insert_constraint(vertex[domain.segments[k]], vertex[domain.segments[k + 1]]);
    return vertex;
}

Run triangulate_soup(const Domain& soup) {
    const Clock::time_point start = Clock::now();
    DomainCdt cdt;
    const std::vector<DomainCdt::Vertex_handle> vertex = insert_domain(soup, cdt);
    // Crossing vertices have no index yet: they are numbered after the input points.
    unsigned index = unsigned(soup.points.size());
    for (const DomainCdt::Vertex_handle v : cdt.finite_vertex_handles()) v->info() = index++;
    for (std::size_t i = 0; i < vertex.size(); ++i) vertex[i]->info() = unsigned(i);
    std::vector<int> simplices;
    simplices.reserve(3 * cdt.number_of_faces());
    for (const DomainCdt::Face_handle f : cdt.finite_face_handles())
        for (int i = 0; i < 3; ++i) simplices.push_back(int(f->vertex(i)->info()));
    return {seconds_since(start), simplices.size() / 3, cdt.number_of_vertices()};
}

Run triangulate_domain(const Domain& domain) {
    const Clock::time_point start = Clock::now();
    DomainCdt cdt;
    insert_domain(domain, cdt);
    mark_domains(cdt);

    std::vector<int> simplices;
    simplices.reserve(3 * cdt.number_of_faces());
    for (const DomainCdt::Face_handle f : cdt.finite_face_handles())
        if (f->info().in_domain())
            for (int i = 0; i < 3; ++i) simplices.push_back(int(f->vertex(i)->info()));
    return {seconds_since(start), simplices.size() / 3};
}

template <class Criteria>
Run refine_square(const Criteria& criteria) {
    const Clock::time_point start = Clock::now();
    MeshCdt cdt;
    const MeshCdt::Vertex_handle corners[4] = {cdt.insert(Point(0, 0)), cdt.insert(Point(1, 0)),
                                               cdt.insert(Point(1, 1)), cdt.insert(Point(0, 1))};
    for (int i = 0; i < 4; ++i) cdt.insert_constraint(corners[i], corners[(i + 1) % 4]);
    CGAL::refine_Delaunay_mesh_2(cdt, criteria);

    std::vector<double> xy;
    xy.reserve(2 * cdt.number_of_vertices());
    unsigned index = 0;
    for (const MeshCdt::Vertex_handle v : cdt.finite_vertex_handles()) {
        v->info() = index++;
        xy.push_back(v->point().x());
        xy.push_back(v->point().y());
    }
    std::vector<int> simplices;
    simplices.reserve(3 * cdt.number_of_faces());
    for (const MeshCdt::Face_handle f : cdt.finite_face_handles())
        if (f->is_in_domain())
            for (int i = 0; i < 3; ++i) simplices.push_back(int(f->vertex(i)->info()));
    return {seconds_since(start), simplices.size() / 3};
}

template <class Path>
Run best_of(int repeats, Path path) {
    Run best{std::numeric_limits<double>::infinity(), 0};
    for (int r = 0; r < repeats; ++r) {
        const Run run = path();
        if (run.seconds < best.seconds) best = run;
    }
    return best;
}

int repeats_at(int argc, char** argv, int i) { return argc > i ? std::max(1, std::atoi(argv[i])) : 3; }

// CGAL's angle bound B is the squared sine of the smallest angle (0.125 is about 20.7 degrees).
double squared_sine(double degrees) {
    const double s = std::sin(degrees * M_PI / 180.0);
    return s * s;
}

void domain_command(int argc, char** argv) {
    const Domain domain = read_domain(argv[2]);
    const Run run = best_of(repeats_at(argc, argv, 3), [&] { return triangulate_domain(domain); });
    std::printf("{\"n\": %zu, \"segments\": %zu, \"seconds\": %.6f, \"triangles\": %zu}\n",
                domain.points.size(), domain.segments.size() / 2, run.seconds, run.triangles);
}

void soup_command(int argc, char** argv) {
    const Domain soup = read_domain(argv[2]);
    const Run run = best_of(repeats_at(argc, argv, 3), [&] { return triangulate_soup(soup); });
    std::printf("{\"n\": %zu, \"segments\": %zu, \"seconds\": %.6f, \"triangles\": %zu, \"vertices\": %zu}\n",
                soup.points.size(), soup.segments.size() / 2, run.seconds, run.triangles, run.vertices);
}

void refine_command(int argc, char** argv) {
    const double area = std::atof(argv[2]), edge = std::atof(argv[3]),
                 bound = squared_sine(std::atof(argv[4]));
    const int repeats = repeats_at(argc, argv, 5);
    const AreaCriteria by_area(bound, area);
    const CGAL::Delaunay_mesh_size_criteria_2<MeshCdt> by_edge(bound, edge);
    const Run a = best_of(repeats, [&] { return refine_square(by_area); });
    const Run e = best_of(repeats, [&] { return refine_square(by_edge); });
    std::printf(
        "{\"area\": {\"seconds\": %.6f, \"triangles\": %zu}, "
        "\"edge\": {\"seconds\": %.6f, \"triangles\": %zu}}\n",
        a.seconds, a.triangles, e.seconds, e.triangles);
}

}  // namespace

int main(int argc, char** argv) {
    const std::string command = argc > 1 ? argv[1] : "";
    try {
        if (command == "--version" && argc == 2) {
            std::printf("%s\n", CGAL_VERSION_STR);
        } else if (command == "domain" && (argc == 3 || argc == 4)) {
            domain_command(argc, argv);
        } else if (command == "soup" && (argc == 3 || argc == 4)) {
            soup_command(argc, argv);
        } else if (command == "refine" && (argc == 5 || argc == 6)) {
            refine_command(argc, argv);
        } else {
            std::cerr << "usage: " << argv[0]
                      << " domain FILE [REPEATS=3] | soup FILE [REPEATS=3] | refine AREA EDGE ANGLE "
                         "[REPEATS=3] | --version\n";
            return 2;
        }
        return 0;
    } catch (const std::exception& e) {
        std::cerr << argv[0] << ": " << e.what() << "\n";
        return 1;
    }
}
