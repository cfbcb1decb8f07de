#include "pydelaunay/neighbors.hpp"

#include <algorithm>
#include <functional>
#include <utility>

#include "pydelaunay/distance.hpp"
#include "pydelaunay/parallel.hpp"

namespace pydelaunay {
namespace {

using Entry = std::pair<double, Index>;  // (distance, index): ties go to lower indices

class KnnSearch {
  public:
    KnnSearch(const double* xy, Graph graph, Graph groups, const Index* label, std::size_t n, std::size_t k)
        : xy_(xy), graph_(graph), groups_(groups), label_(label), k_(k), visited_(n) {}

    void run(const double* q, Index start, Index exclude, Index* out_index, double* out_distance) {
        visited_.next();
        heap_.clear();
        found_.clear();
        push(q, start, kInf);
        // Pops come nearest first, and the next nearest point is always a neighbour of a popped
        // one; once k points are found, only ties with the k-th can still join.
        double kth = kInf;
        while (!heap_.empty()) {
            std::pop_heap(heap_.begin(), heap_.end(), std::greater<>());
            const auto [d, v] = heap_.back();
            heap_.pop_back();
            if (d > kth) break;
            if (!groups_) {  // no duplicates: each vertex is its one point
                if (v != exclude) found_.emplace_back(d, label_ ? label_[v] : v);
            } else {
                for (Index g = groups_.offsets[v]; g < groups_.offsets[v + 1]; ++g)
                    if (groups_.values[g] != exclude) found_.emplace_back(d, groups_.values[g]);
            }
            if (found_.size() >= k_) kth = d;
            for (Index e = graph_.offsets[v]; e < graph_.offsets[v + 1]; ++e) push(q, graph_.values[e], kth);
        }
        const std::size_t take = std::min(k_, found_.size());
        std::partial_sort(found_.begin(), found_.begin() + static_cast<std::ptrdiff_t>(take), found_.end());
        for (std::size_t i = 0; i < k_; ++i) {
            out_index[i] = i < take ? found_[i].second : -1;
            out_distance[i] = i < take ? found_[i].first : kInf;
        }
    }

  private:
    // Points beyond `bound` (the k-th distance, once k are found) can never be reported.
    void push(const double* q, Index v, double bound) {
        if (!visited_.first(v)) return;
        // Ordered by the distance reported, not its square: squares an ulp apart can have one
        // square root, and then the tie must go to the lower index.
        const double d = pair_distance(q, xy_ + 2 * static_cast<std::size_t>(v));
        if (d > bound) return;
        heap_.emplace_back(d, v);
        std::push_heap(heap_.begin(), heap_.end(), std::greater<>());
    }

    const double* xy_;
    Graph graph_, groups_;
    const Index* label_;
    std::size_t k_;
    Visited visited_;
    std::vector<Entry> heap_, found_;
};

// Nearest neighbours along the edges that for_each_edge(edge) passes to edge(a, b). The
// winner does not depend on the order of the edges.
template <class ForEachEdge>
KnnResult nearest_along(const double* xy, std::size_t n, ForEachEdge for_each_edge) {
    KnnResult out;
    out.indices.assign(n, -1);
    out.distances.assign(n, kInf);
    Index* nearest = out.indices.data();
    double* distance = out.distances.data();
    auto offer = [&](Index v, Index w, double d) {
        if (d < distance[v] || (d == distance[v] && w < nearest[v])) distance[v] = d, nearest[v] = w;
    };
    for_each_edge([&](Index a, Index b) {
        const double d = pair_distance(xy, a, b);  // ties as reported: see KnnSearch
        offer(a, b, d);
        offer(b, a, d);
    });
    return out;
}

}  // namespace

KnnResult nearest_by_edges(const double* xy, const Index* edges, std::size_t m, std::size_t n) {
    return nearest_along(xy, n, [&](auto edge) {
        for (std::size_t e = 0; e < m; ++e) edge(edges[2 * e], edges[2 * e + 1]);
    });
}

KnnResult nearest_by_triangles(const TriangulationView& tri) {
    return nearest_along(tri.xy, tri.n, [&](auto edge) {
        tri.for_each_edge([&](const TriangleEdge& e) { edge(e.from, e.to); });
    });
}

KnnResult knn(const double* xy, std::size_t n, Graph graph, Graph groups, const Index* label,
              const KnnQuery& query, std::size_t k, unsigned threads, Watch& watch) {
    const std::size_t q = query.count;
    KnnResult out;
    out.indices.resize(q * k);
    out.distances.resize(q * k);
    // Below a thousand queries or so a slice, starting a thread costs more than it saves.
    auto work = [&](std::size_t lo, std::size_t hi) {
        KnnSearch search(xy, graph, groups, label, n, k);
        WatchTally tally(watch, 64);  // a query takes a microsecond or two
        for (std::size_t j = lo; j < hi; ++j) {
            tally.step();
            const std::size_t i = query.order ? static_cast<std::size_t>(query.order[j]) : j;
            search.run(query.xy + 2 * i, query.start[i], query.exclude ? query.exclude[i] : -1,
                       out.indices.data() + i * k, out.distances.data() + i * k);
        }
    };
    parallel_for(
        q, 1024, threads, [&](std::size_t, std::size_t lo, std::size_t hi) { work(lo, hi); }, watch);
    return out;
}

}  // namespace pydelaunay
