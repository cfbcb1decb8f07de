// The C++ baseline for benchmarks/bench_delaunay.py: CGAL used the way its manual shows, with no
// Python in the way. Reads n (x, y) float64 pairs (raw little-endian doubles) from a file and
// prints one JSON line with the best of R in-process timings, in seconds, of two paths:
//
//   range_info    range insertion of (point, index) pairs, then the simplices (vertex indices
//                 per finite face) and neighbor face rows as std::vector<int>: the work of a
//                 binding that returns index arrays.
//   sorted_plain  CGAL::spatial_sort, then hinted insertion of plain points one by one, with
//                 no indices and no output: the fastest way CGAL builds the triangulation.
//
// Reading the file is not timed; building each path's input container from it is, and the
// triangulation's destruction is not. Usage: cgal_baseline POINTS.bin [R=3] | --version

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_data_structure_2.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <CGAL/spatial_sort.h>
#include <CGAL/version.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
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

using InfoVertexBase = CGAL::Triangulation_vertex_base_with_info_2<unsigned, K>;
using InfoFaceBase = CGAL::Triangulation_face_base_with_info_2<int, K>;
using InfoTds = CGAL::Triangulation_data_structure_2<InfoVertexBase, InfoFaceBase>;
using InfoDelaunay = CGAL::Delaunay_triangulation_2<K, InfoTds>;
using PlainDelaunay = CGAL::Delaunay_triangulation_2<K>;

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
    return std::chrono::duration<double>(Clock::now() - start).count();
}

std::vector<Point> read_points(const std::string& path) {
    std::ifstream in(path, std::ios::binary | std::ios::ate);
    if (!in) throw std::runtime_error("cannot open " + path);
    const std::streamsize bytes = in.tellg();
    if (bytes % 16 != 0) throw std::runtime_error(path + ": size is not a multiple of 16 bytes");
    std::vector<double> xy(static_cast<std::size_t>(bytes) / sizeof(double));
    in.seekg(0);
    in.read(reinterpret_cast<char*>(xy.data()), bytes);
    std::vector<Point> points;
    points.reserve(xy.size() / 2);
    for (std::size_t i = 0; i < xy.size(); i += 2) points.emplace_back(xy[i], xy[i + 1]);
    return points;
}

struct Run {
    double seconds;
    std::size_t faces;  // finite faces, so the work cannot be optimized away and can be checked
};

Run range_info(const std::vector<Point>& points) {
    const Clock::time_point start = Clock::now();
    std::vector<std::pair<Point, unsigned>> pairs;
    pairs.reserve(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) pairs.emplace_back(points[i], unsigned(i));
    InfoDelaunay dt;
    dt.insert(pairs.begin(), pairs.end());

    int row = 0;
    for (auto f = dt.all_faces_begin(); f != dt.all_faces_end(); ++f)
        f->info() = dt.is_infinite(f) ? -1 : row++;
    std::vector<int> simplices, neighbors;
    simplices.reserve(3 * std::size_t(row));
    neighbors.reserve(3 * std::size_t(row));
    for (auto f = dt.finite_faces_begin(); f != dt.finite_faces_end(); ++f) {
        for (int i = 0; i < 3; ++i) {
            simplices.push_back(int(f->vertex(i)->info()));
            neighbors.push_back(f->neighbor(i)->info());
        }
    }
    return {seconds_since(start), simplices.size() / 3};
}

Run sorted_plain(const std::vector<Point>& points) {
    const Clock::time_point start = Clock::now();
    std::vector<Point> sorted(points);
    CGAL::spatial_sort(sorted.begin(), sorted.end());
    PlainDelaunay dt;
    PlainDelaunay::Face_handle hint;
    for (const Point& p : sorted) {
        const PlainDelaunay::Vertex_handle v = dt.insert(p, hint);
        hint = v->face();
    }
    return {seconds_since(start), dt.number_of_faces()};
}

template <class Path>
Run best_of(int repeats, Path path, const std::vector<Point>& points) {
    Run best{std::numeric_limits<double>::infinity(), 0};
    for (int r = 0; r < repeats; ++r) {
        const Run run = path(points);
        if (run.seconds < best.seconds) best = run;
    }
    return best;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc == 2 && std::string(argv[1]) == "--version") {
        std::printf("%s\n", CGAL_VERSION_STR);
        return 0;
    }
    if (argc < 2 || argc > 3) {
        std::cerr << "usage: " << argv[0] << " POINTS.bin [REPEATS=3] | --version\n";
        return 2;
    }
    try {
        const int repeats = argc == 3 ? std::max(1, std::atoi(argv[2])) : 3;
        const std::vector<Point> points = read_points(argv[1]);
        const Run info = best_of(repeats, range_info, points);
        const Run plain = best_of(repeats, sorted_plain, points);
        std::printf("{\"n\": %zu, \"range_info\": %.6f, \"sorted_plain\": %.6f, \"faces\": %zu}\n",
                    points.size(), info.seconds, plain.seconds, info.faces);
        return info.faces == plain.faces ? 0 : 1;
    } catch (const std::exception& e) {
        std::cerr << argv[0] << ": " << e.what() << "\n";
        return 1;
    }
}
