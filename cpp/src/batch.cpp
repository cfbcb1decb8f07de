#include "pydelaunay/batch.hpp"

#include <CGAL/exceptions.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "pydelaunay/delaunay.hpp"
#include "pydelaunay/kernel.hpp"
#include "pydelaunay/ragged.hpp"

namespace pydelaunay {

bool is_cgal_failure(const std::exception& e) { return dynamic_cast<const CGAL::Failure_exception*>(&e); }

void clear_failed_sets(const RaggedSets& sets, const std::vector<SetError>& errors,
                       std::vector<Index>& vertex_of_point) {
    for (const SetError& e : errors)
        std::fill_n(vertex_of_point.begin() + sets.offsets[e.set], sets.size(e.set), Index{-1});
}

namespace {

std::string row_values(const Index* row) {
    return "[" + std::to_string(row[0]) + ", " + std::to_string(row[1]) + ", " + std::to_string(row[2]) + "]";
}

[[noreturn]] void bad_row(const std::string& what, Offset row, std::size_t set, const std::string& why = "") {
    throw std::invalid_argument(what + " at row " + std::to_string(row) + " (set " + std::to_string(set) +
                                ")" + why);
}

// Whether the triangle across edge i of row r (in a set whose rows start at `first`) holds that
// edge the other way round and has row r across it (both counter-clockwise: the other's next
// corners are this one's b then a). Its index is in range. Without branches: which corner
// matches is random, and mispredicted branches were most of the check's time.
inline bool pairs_up(const Index* simplices, const Index* neighbors, Offset first, Offset r, int i) {
    static constexpr int next[3] = {1, 2, 0}, prev[3] = {2, 0, 1};
    const Index* s = simplices + 3 * r;
    const Offset across = first + neighbors[3 * r + i];
    const Index *t = simplices + 3 * across, *back = neighbors + 3 * across;
    const auto local = static_cast<Index>(r - first);
    const int match = int(back[1] == local) + 2 * int(back[2] == local);  // 3: two of them
    const int j = match == 3 ? 0 : match;
    return (match != 3) & (back[j] == local) & (t[next[j]] == s[prev[i]]) & (t[prev[j]] == s[next[i]]);
}

// Whether the triangle's corners (rows of xy) are counter-clockwise, exactly: as a
// triangulation's faces are (a triangle of one point three times, or of collinear points, has
// no circumcentre, and the Voronoi diagram built on it divides by its zero area).
bool turns_left(const double* xy, const Index* s) {
    const auto at = [xy](Index v) { return Point(xy[2 * v], xy[2 * v + 1]); };
    return CGAL::orientation(at(s[0]), at(s[1]), at(s[2])) == CGAL::LEFT_TURN;
}

// Every check at once, set by set: whether the batch's triangles are good. (Split over two
// threads it measured no faster on the 2-core machine.)
bool triangles_are_good(const RaggedSets& sets, const Index* simplices, const Offset* simplex_offsets,
                        const Index* neighbors) {
    bool good = true;
    for (std::size_t k = 0; k < sets.count && good; ++k) {
        if (!sets.skipped(k)) {
            const double* xy = sets.set(k);
            for (std::size_t i = 0; i < 2 * sets.size(k); ++i) good &= std::isfinite(xy[i]);
        }
        const Offset first = simplex_offsets[k], rows = simplex_offsets[k + 1] - first;
        const auto n = static_cast<Index>(sets.size(k));
        for (Offset r = first; r < first + rows; ++r) {
            const Index *s = simplices + 3 * r, *nb = neighbors + 3 * r;
            for (int i = 0; i < 3; ++i) good &= (s[i] >= 0) & (s[i] < n) & (nb[i] >= -1) & (nb[i] < rows);
            good &= (s[0] != s[1]) & (s[1] != s[2]) & (s[0] != s[2]);
        }
        if (!good) break;
        for (Offset r = first; r < first + rows; ++r)
            for (int i = 0; i < 3; ++i)
                good &= (neighbors[3 * r + i] < 0) || pairs_up(simplices, neighbors, first, r, i);
        if (!sets.skipped(k))
            for (Offset r = first; r < first + rows && good; ++r)
                good &= turns_left(sets.set(k), simplices + 3 * r);
    }
    return good;
}

}  // namespace

// One fused pass; where it fails, one pass per check, in the order the Python checks ran before
// (each names its own array), for the first bad row of the first check that fails.
void check_batch_triangles(const RaggedSets& sets, const Index* simplices, const Offset* simplex_offsets,
                           const Index* neighbors) {
    if (triangles_are_good(sets, simplices, simplex_offsets, neighbors)) return;
    for (std::size_t k = 0; k < sets.count; ++k) {
        if (sets.skipped(k)) continue;
        const double* xy = sets.set(k);
        for (std::size_t i = 0; i < 2 * sets.size(k); ++i)
            if (!std::isfinite(xy[i]))
                bad_row("points has a non-finite coordinate", sets.offsets[k] + Offset(i / 2), k);
    }
    const auto each_row = [&](auto check) {
        for (std::size_t k = 0; k < sets.count; ++k)
            for (Offset r = simplex_offsets[k]; r < simplex_offsets[k + 1]; ++r) check(k, r);
    };
    each_row([&](std::size_t k, Offset r) {
        const Index* s = simplices + 3 * r;
        const auto n = static_cast<Index>(sets.size(k));
        for (int i = 0; i < 3; ++i)
            if (s[i] < 0 || s[i] >= n)
                bad_row("simplices has an index out of range (" + row_values(s) + ")", r, k);
    });
    each_row([&](std::size_t k, Offset r) {
        const Index* nb = neighbors + 3 * r;
        const Offset rows = simplex_offsets[k + 1] - simplex_offsets[k];
        for (int i = 0; i < 3; ++i)
            if (nb[i] < -1 || nb[i] >= rows)
                bad_row("neighbors has an index out of range (" + row_values(nb) + ")", r, k);
    });
    each_row([&](std::size_t k, Offset r) {
        const Index* s = simplices + 3 * r;
        if (s[0] == s[1] || s[1] == s[2] || s[0] == s[2])
            bad_row("simplices has a triangle with a repeated corner", r, k);
    });
    each_row([&](std::size_t k, Offset r) {
        for (int i = 0; i < 3; ++i)
            if (neighbors[3 * r + i] >= 0 && !pairs_up(simplices, neighbors, simplex_offsets[k], r, i))
                bad_row("neighbors does not match simplices", r, k,
                        ": the triangle across an edge must share it and have this one across it");
    });
    each_row([&](std::size_t k, Offset r) {
        if (!sets.skipped(k) && !turns_left(sets.set(k), simplices + 3 * r))
            bad_row("simplices has a triangle that is not counter-clockwise (" +
                        row_values(simplices + 3 * r) + ")",
                    r, k, ": its corners are collinear, coincide or turn clockwise");
    });
    throw std::logic_error("check_batch_triangles: a check failed and none names a row");
}

void check_vertex_of_point(const std::string& name, const Index* vertex_of_point, const Offset* offsets,
                           std::size_t sets, const std::uint8_t* skip) {
    const auto bad = [&](const std::string& what, Offset row, std::size_t k) {
        throw std::invalid_argument(name + " " + what + " at row " + std::to_string(row) + " (set " +
                                    std::to_string(k) + ")");
    };
    for (std::size_t k = 0; k < sets; ++k) {
        const bool kept = skip == nullptr || skip[k] == 0;
        for (Offset p = offsets[k]; p < offsets[k + 1]; ++p) {
            const Index v = vertex_of_point[p];
            if (v < (kept ? 0 : -1) || v > p - offsets[k])
                bad("has an index out of range (" + std::to_string(v) + ")", p, k);
        }
    }
    for (std::size_t k = 0; k < sets; ++k) {
        if (skip != nullptr && skip[k] != 0) continue;
        for (Offset p = offsets[k]; p < offsets[k + 1]; ++p) {
            const Index v = vertex_of_point[p];
            if (vertex_of_point[offsets[k] + v] != v) bad("names a point that is not kept", p, k);
        }
    }
}

DelaunayBatch triangulate_many(const RaggedSets& sets, unsigned workers, const BatchPoll& poll) {
    workers = worker_count(workers);
    const std::size_t block_size = block_size_for(sets, workers);
    DelaunayBatch out;
    out.vertex_of_point.assign(sets.total(), -1);
    out.dimensions.assign(sets.count, -1);
    RaggedBuilder<Index> simplices(sets.count, block_size, 3), neighbors(sets.count, block_size, 3),
        hulls(sets.count, block_size, 1);

    out.errors =
        for_each_set(sets, block_size, workers, poll, [&](std::size_t k, const std::atomic<bool>& stop) {
            // A large set checks at every progress report whether the batch is being abandoned.
            const Progress check_stop = [&stop](std::size_t) {
                if (stop) throw BatchStopped{};
            };
            DelaunayCore core;
            FaceArrays faces = core.insert(sets.set(k), sets.size(k), 0,
                                           out.vertex_of_point.data() + sets.offsets[k], check_stop);
            out.dimensions[k] = static_cast<std::int8_t>(core.dimension());
            simplices.add(k, faces.simplices);
            neighbors.add(k, faces.neighbors);
            hulls.add(k, faces.hull_loop);
        });
    clear_failed_sets(sets, out.errors, out.vertex_of_point);
    out.simplices = simplices.gather();
    out.neighbors = neighbors.gather_values();
    out.hull_loops = hulls.gather();
    return out;
}

}  // namespace pydelaunay
