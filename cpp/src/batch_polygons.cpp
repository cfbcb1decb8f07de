// The polygon batch: its own translation unit, so that the Mesh_2 headers behind
// ConstrainedCore are compiled once, away from the Delaunay batch.
#include <algorithm>
#include <memory>

#include "pydelaunay/batch.hpp"
#include "pydelaunay/constrained.hpp"
#include "pydelaunay/ragged.hpp"

namespace pydelaunay {
namespace {

void raise_on_crossings(const ConstrainedCore& core) {
    const std::vector<Crossing> crossings = core.crossings();
    if (crossings.empty()) return;
    SetError e;
    e.kind = ErrorKind::intersection;
    e.first = crossings[0].first;
    e.second = crossings[0].second;
    e.x = crossings[0].x;
    e.y = crossings[0].y;
    e.crossings = crossings.size();
    throw e;
}

}  // namespace

PolygonBatch triangulate_polygons(const RaggedSets& polygons, const Index* segments,
                                  const Offset* segment_offsets, const PolygonOptions& options,
                                  unsigned workers, const BatchPoll& poll) {
    workers = worker_count(workers);
    const std::size_t block_size = block_size_for(polygons, workers);
    PolygonBatch out;
    out.vertex_of_point.assign(polygons.total(), -1);
    out.refinement_done.assign(polygons.count, 0);
    out.refine_failed.assign(polygons.count, 0);
    out.conforming_short.assign(polygons.count, 0);
    RaggedBuilder<double> added(polygons.count, block_size, 2);
    RaggedBuilder<Index> simplices(polygons.count, block_size, 3), neighbors(polygons.count, block_size, 3);
    RaggedBuilder<std::uint8_t> constrained(polygons.count, block_size, 3);

    out.errors =
        for_each_set(polygons, block_size, workers, poll, [&](std::size_t k, const std::atomic<bool>&) {
            // Built, checked, marked and refined as triangulate_polygon and refine() do it.
            auto core = std::make_unique<ConstrainedCore>();
            const Offset first_segment = segment_offsets[k];
            core->build(polygons.set(k), polygons.size(k), segments + 2 * first_segment,
                        static_cast<std::size_t>(segment_offsets[k + 1] - first_segment),
                        out.vertex_of_point.data() + polygons.offsets[k]);
            if (options.raise_on_intersection) raise_on_crossings(*core);
            if (options.conforming != Conforming::none && !options.refine) {
                // The bound of triangulate_polygon(conforming=...): midpoint splitting cascades
                // forever at small input angles.
                const std::size_t budget =
                    10 * (polygons.size(k) +
                          static_cast<std::size_t>(segment_offsets[k + 1] - first_segment)) +
                    1000;
                out.conforming_short[k] =
                    !core->make_conforming(options.conforming == Conforming::gabriel, budget);
            }
            core->mark_domain(DomainRule::nesting, nullptr, 0);
            out.refinement_done[k] = 1;
            if (options.refine) {
                const std::size_t budget =
                    static_cast<std::size_t>(core->number_of_points()) + options.max_added_points;
                RefineResult result;
                core = refined_copy(*core, options.min_angle, options.max_area, options.max_edge, budget,
                                    options.lloyd_iterations, result);
                out.refinement_done[k] = result.done;
                out.refine_failed[k] = !result.failure.empty();
            }
            CdtArrays arrays = core->arrays();
            CdtFaceArrays faces = core->face_arrays();
            added.add(k, arrays.added_points);
            simplices.add(k, arrays.simplices);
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
