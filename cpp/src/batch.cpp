#include "pydelaunay/batch.hpp"

#include <CGAL/exceptions.h>

#include <algorithm>

#include "pydelaunay/delaunay.hpp"
#include "pydelaunay/ragged.hpp"

namespace pydelaunay {

bool is_cgal_failure(const std::exception& e) { return dynamic_cast<const CGAL::Failure_exception*>(&e); }

void clear_failed_sets(const RaggedSets& sets, const std::vector<SetError>& errors,
                       std::vector<Index>& vertex_of_point) {
    for (const SetError& e : errors)
        std::fill_n(vertex_of_point.begin() + sets.offsets[e.set], sets.size(e.set), Index{-1});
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
