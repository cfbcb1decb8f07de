// The C++ baseline for benchmarks/bench_batch.py: a single-threaded loop over many small point
// sets, triangulating each with CGAL's Delaunay_triangulation_2 the way its manual shows, with no
// Python in the way. Reads a ragged batch from a file and prints one JSON line with the best of R
// in-process timings, in seconds, of two paths over the whole batch:
//
//   range_info    per set, a fresh triangulation, range insertion of (point, index) pairs, then
//                 the simplices (vertex indices per finite face) and neighbor face rows appended
//                 to two flat std::vector<int>: the work of a batch binding that returns them.
//   range_plain   per set, a fresh triangulation and range insertion of the plain points, with
//                 no indices and no output: the least work CGAL does per set.
//   range_filtered  range_info with pydelaunay's predicates (FilteredKernel in
//                 cpp/include/pydelaunay/kernel.hpp, bound to the set's extent): the same loop
//                 with the same arithmetic as the batch, so the batch's overhead is the difference.
//
// FILE (little-endian): int64 s, int64 n, then s + 1 int64 offsets (set k is points
// offsets[k] .. offsets[k + 1]), then n (x, y) float64 pairs. Reading the file is not timed;
// building each set's input container from it is. Usage: cgal_batch_baseline FILE [R=3] | --version

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_data_structure_2.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <CGAL/version.h>

#include "pydelaunay/kernel.hpp"

#include <chrono>
#include <cstdint>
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
using FilteredDelaunay = CGAL::Delaunay_triangulation_2<pydelaunay::FilteredKernel, InfoTds>;
using PlainDelaunay = CGAL::Delaunay_triangulation_2<K>;

using Clock = std::chrono::steady_clock;

struct Batch {
    std::vector<std::int64_t> offsets;
    std::vector<double> xy;
    std::size_t sets() const { return offsets.size() - 1; }
};

Batch read_batch(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw std::runtime_error("cannot open " + path);
    std::int64_t header[2];
    in.read(reinterpret_cast<char*>(header), sizeof header);
    Batch b;
    b.offsets.resize(static_cast<std::size_t>(header[0]) + 1);
    b.xy.resize(2 * static_cast<std::size_t>(header[1]));
    in.read(reinterpret_cast<char*>(b.offsets.data()),
            std::streamsize(b.offsets.size() * sizeof(std::int64_t)));
    in.read(reinterpret_cast<char*>(b.xy.data()), std::streamsize(b.xy.size() * sizeof(double)));
    if (!in || b.offsets.back() != header[1]) throw std::runtime_error(path + ": not a batch file");
    return b;
}

struct Run {
    double seconds;
    std::size_t faces;  // finite faces, so the work cannot be optimized away and can be checked
};

// Without a traits to bind (Epick's own), `bind` does nothing.
void bind(const InfoDelaunay&, const double*, std::size_t) {}
void bind(FilteredDelaunay& dt, const double* xy, std::size_t n) {
    pydelaunay::Extent e;
    e.add(xy, n);
    const_cast<pydelaunay::FilteredKernel&>(dt.geom_traits()).bound(e);
}

template <class Delaunay>
Run range_info(const Batch& b) {
    const Clock::time_point start = Clock::now();
    std::vector<int> simplices, neighbors;
    std::vector<std::pair<Point, unsigned>> pairs;
    for (std::size_t k = 0; k < b.sets(); ++k) {
        pairs.clear();
        for (auto i = b.offsets[k]; i < b.offsets[k + 1]; ++i)
            pairs.emplace_back(Point(b.xy[2 * i], b.xy[2 * i + 1]), unsigned(i - b.offsets[k]));
        Delaunay dt;
        bind(dt, b.xy.data() + 2 * b.offsets[k], std::size_t(b.offsets[k + 1] - b.offsets[k]));
        dt.insert(pairs.begin(), pairs.end());
        int row = 0;
        for (auto f = dt.all_faces_begin(); f != dt.all_faces_end(); ++f)
            f->info() = dt.is_infinite(f) ? -1 : row++;
        for (auto f = dt.finite_faces_begin(); f != dt.finite_faces_end(); ++f) {
            for (int i = 0; i < 3; ++i) {
                simplices.push_back(int(f->vertex(i)->info()));
                neighbors.push_back(f->neighbor(i)->info());
            }
        }
    }
    return {std::chrono::duration<double>(Clock::now() - start).count(), simplices.size() / 3};
}

Run range_plain(const Batch& b) {
    const Clock::time_point start = Clock::now();
    std::size_t faces = 0;
    std::vector<Point> points;
    for (std::size_t k = 0; k < b.sets(); ++k) {
        points.clear();
        for (auto i = b.offsets[k]; i < b.offsets[k + 1]; ++i)
            points.emplace_back(b.xy[2 * i], b.xy[2 * i + 1]);
        PlainDelaunay dt;
        dt.insert(points.begin(), points.end());
        faces += dt.number_of_faces();
    }
    return {std::chrono::duration<double>(Clock::now() - start).count(), faces};
}

template <class Path>
Run best_of(int repeats, Path path, const Batch& b) {
    Run best{std::numeric_limits<double>::infinity(), 0};
    for (int r = 0; r < repeats; ++r) {
        const Run run = path(b);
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
        std::cerr << "usage: " << argv[0] << " FILE [REPEATS=3] | --version\n";
        return 2;
    }
    try {
        const int repeats = argc == 3 ? std::max(1, std::atoi(argv[2])) : 3;
        const Batch b = read_batch(argv[1]);
        const Run info = best_of(repeats, range_info<InfoDelaunay>, b);
        const Run plain = best_of(repeats, range_plain, b);
        const Run filtered = best_of(repeats, range_info<FilteredDelaunay>, b);
        std::printf(
            "{\"sets\": %zu, \"range_info\": %.6f, \"range_plain\": %.6f, "
            "\"range_filtered\": %.6f, \"faces\": %zu}\n",
            b.sets(), info.seconds, plain.seconds, filtered.seconds, info.faces);
        return info.faces == plain.faces && info.faces == filtered.faces ? 0 : 1;
    } catch (const std::exception& e) {
        std::cerr << argv[0] << ": " << e.what() << "\n";
        return 1;
    }
}
