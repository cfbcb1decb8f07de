// The polygon batch: its own translation unit, so that the Mesh_2 headers behind
// ConstrainedCore are compiled once, away from the Delaunay batch.
#include <algorithm>

#include "pydelaunay/batch.hpp"
#include "pydelaunay/constrained_pipeline.hpp"
#include "pydelaunay/ragged.hpp"

namespace pydelaunay {

PolygonBatch triangulate_polygons(const RaggedSets& polygons, const Index* segments,
                                  const Offset* segment_offsets, const ConstrainedOptions& options,
                                  unsigned workers, const BatchPoll& poll) {
    workers = worker_count(workers);
    const std::size_t block_size = block_size_for(polygons, workers);
    PolygonBatch out;
    out.vertex_of_point.assign(polygons.total(), -1);
    out.refinement_complete.assign(polygons.count, 0);
    out.refine_failed.assign(polygons.count, 0);
    out.conforming_complete.assign(polygons.count, 1);
    RaggedBuilder<double> added(polygons.count, block_size, 2);
    RaggedBuilder<Index> simplices(polygons.count, block_size, 3), neighbors(polygons.count, block_size, 3);
    RaggedBuilder<std::uint8_t> constrained(polygons.count, block_size, 3);

    out.errors =
        for_each_set(polygons, block_size, workers, poll, [&](std::size_t k, const std::atomic<bool>& stop) {
            const Offset first_segment = segment_offsets[k];
            // A long refinement checks every few milliseconds whether the batch is being abandoned.
            const PipelineProgress check_stop = [&stop](std::size_t, std::size_t) {
                if (stop) throw BatchStopped{};
            };
            CdtResult result;
            try {
                result =
                    triangulate_constrained(polygons.set(k), polygons.size(k), segments + 2 * first_segment,
                                            static_cast<std::size_t>(segment_offsets[k + 1] - first_segment),
                                            nullptr, options, check_stop);
            } catch (const IntersectingConstraints& e) {
                SetError error;
                error.kind = ErrorKind::intersection;
                error.message = e.what();
                throw error;
            }
            std::copy(result.vertex_of_point.begin(), result.vertex_of_point.end(),
                      out.vertex_of_point.begin() + polygons.offsets[k]);
            out.refinement_complete[k] = result.refinement_complete;
            out.refine_failed[k] = !result.refine_failure.empty();
            out.conforming_complete[k] = result.conforming_complete;
            CdtFaceArrays faces = result.core.face_arrays();
            added.add(k, result.arrays.added_points);
            simplices.add(k, result.arrays.simplices);
            neighbors.add(k, faces.neighbors);
            constrained.add(k, faces.is_constrained);
        });
    clear_failed_sets(polygons, out.errors, out.vertex_of_point);
    out.added_points = added.gather();
    out.simplices = simplices.gather();
    out.neighbors = neighbors.gather_values();
    out.is_constrained = constrained.gather_values();
    return out;
}

}  // namespace pydelaunay
