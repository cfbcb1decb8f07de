// The one constrained pipeline: build, crossing check, conforming, domain, refinement.
#include <algorithm>
#include <charconv>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "pydelaunay/constrained.hpp"

namespace pydelaunay {

// x as Python's repr() prints it (the shortest digits that read back as x, in positional
// notation for decimal exponents -4 to 15, as 1e-05 or 1.5e+16 beyond): the crossing message
// is the one Python printed before it moved here, and tests and users match it.
std::string python_repr(double x) {
    char buffer[64];
    const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, x, std::chars_format::scientific);
    (void)ec;                                   // 64 characters always suffice
    const std::string scientific(buffer, end);  // [-]d[.ddd]e(+|-)xx
    const std::size_t e = scientific.find('e');
    const bool negative = scientific[0] == '-';
    std::string digits = scientific.substr(negative, e - negative);
    if (digits.size() > 1) digits.erase(1, 1);  // the decimal point
    const int exponent = std::atoi(scientific.c_str() + e + 1);
    std::string out = negative ? "-" : "";
    if (exponent < -4 || exponent >= 16) {
        out += digits.substr(0, 1);
        if (digits.size() > 1) out += "." + digits.substr(1);
        const int magnitude = std::abs(exponent);
        out +=
            std::string(exponent < 0 ? "e-" : "e+") + (magnitude < 10 ? "0" : "") + std::to_string(magnitude);
    } else if (exponent < 0) {
        out += "0." + std::string(static_cast<std::size_t>(-exponent - 1), '0') + digits;
    } else {
        const auto whole = static_cast<std::size_t>(exponent) + 1;
        if (digits.size() <= whole)
            out += digits + std::string(whole - digits.size(), '0') + ".0";
        else
            out += digits.substr(0, whole) + "." + digits.substr(whole);
    }
    return out;
}

namespace {

void raise_on_crossings(const ConstrainedCore& core) {
    const std::vector<Crossing> crossings = core.crossings();
    if (crossings.empty()) return;
    const Crossing& c = crossings[0];
    std::string message = "segments " + std::to_string(c.first) + " and " + std::to_string(c.second) +
                          " cross or overlap at (" + python_repr(c.x) + ", " + python_repr(c.y) + ")";
    if (crossings.size() > 1) message += " (and " + std::to_string(crossings.size() - 1) + " more)";
    throw IntersectingConstraints(message);
}

// n with a comma between groups of three digits, as Python's f"{n:,}".
std::string grouped(std::size_t n) {
    std::string digits = std::to_string(n);
    for (std::size_t at = digits.size(); at > 3; at -= 3) digits.insert(at - 3, ",");
    return digits;
}

// The refusal of bounds that need more points than the default budget, naming the bound that
// asks for the smaller triangles.
[[noreturn]] void throw_beyond_budget(const ConstrainedOptions& options, const RefineResult& refused,
                                      std::size_t budget) {
    const std::string& reason = refused.estimate_reason;
    const bool by_area =
        options.max_area > 0 &&
        !(options.max_edge > 0 && 0.433 * options.max_edge < options.max_area / options.max_edge);
    const std::string bound = refused.estimate_by_field ? options.area_field->name
                              : by_area                 ? "max_area=" + python_repr(options.max_area)
                                                        : "max_edge=" + python_repr(options.max_edge);
    char digits[32];
    std::snprintf(digits, sizeof digits, "%.2g", refused.estimated_points);
    if (!reason.empty())
        throw std::invalid_argument("min_angle=" + python_repr(options.min_angle) + " asks for about " +
                                    digits + " points, more than the default point budget (" +
                                    grouped(budget) + "), for " + reason +
                                    ": pass max_points to refine up to a budget, or a smaller min_angle");
    throw std::invalid_argument(bound + " asks for about " + digits +
                                " points, more than the default point budget (" + grouped(budget) +
                                "): pass max_points to refine up to a budget, or choose a larger bound");
}

}  // namespace

namespace {

CdtResult pipeline(const double* xy, std::size_t n, const Index* segments, std::size_t s,
                   const Index* sources, const ConstrainedOptions& options, const PipelineProgress& reported,
                   std::unique_ptr<ConstrainedCore>& core) {
    // What was reported last, for the passes that poll without a count of their own.
    std::pair<std::size_t, std::size_t> last{0, n + s};
    PipelineProgress progress;
    if (reported)
        progress = [&](std::size_t done, std::size_t total) {
            last = {done, total};
            reported(done, total);
        };
    core = std::make_unique<ConstrainedCore>();
    CdtResult out;
    out.vertex_of_point.resize(n);
    const std::size_t input = n + s;
    Progress build_progress;
    if (progress) build_progress = [&](std::size_t done) { progress(done, input); };
    core->build(xy, n, segments, s, out.vertex_of_point.data(), sources, build_progress);
    if (options.on_intersection == IntersectionPolicy::raise_) raise_on_crossings(*core);
    // Refinement starts from the unconformed triangulation: its meshes conform anyway (the mesher
    // leaves no constrained edge encroached), and CGAL 5.5's mesher can crash on split points
    // rounded off their edge.
    if (options.conforming != Conforming::none && !options.refine)
        out.conforming_complete =
            core->make_conforming(options.conforming == Conforming::gabriel, conforming_budget(n, s));
    out.holes_outside_domain =
        core->mark_domain(options.domain, options.holes.data(), options.holes.size() / 2);
    if (options.refine) {
        // Crossings first, then the mesher's points: a refined mesh starts with the points of
        // the triangulation it refines.
        core->number_new_points();
        const auto built = static_cast<std::size_t>(core->number_of_points());
        RefineParameters parameters;
        parameters.min_angle = options.min_angle;
        parameters.max_area = options.max_area;
        parameters.max_edge = options.max_edge;
        if (options.area_field) parameters.area_field = &*options.area_field;
        parameters.max_points = options.max_points.value_or(built + kMaxAddedPoints);
        parameters.refuse_beyond_budget = !options.max_points;
        parameters.lloyd_iterations = options.lloyd_iterations;
        RefinePoll poll;
        if (progress)
            poll = [&](std::size_t points, std::size_t estimate) {
                const std::size_t added = points > built ? points - built : 0;
                progress(input + added, input + std::max(added, estimate > built ? estimate - built : 0));
            };
        RefineResult refined;
        core = refined_copy(*core, parameters, poll, refined);
        if (refined.beyond_budget) throw_beyond_budget(options, refined, parameters.max_points);
        out.refinement_complete = refined.refinement_complete;
        out.refinement_stalled = refined.stalled;
        out.refine_failure = std::move(refined.failure);
    }
    // Polled as the last report said (the passes over a large mesh take a while).
    out.arrays = core->arrays(progress ? std::function<void()>([&] { progress(last.first, last.second); })
                                       : std::function<void()>());
    out.core = CdtQueries(std::move(core));
    return out;
}

}  // namespace

CdtResult triangulate_constrained(const double* xy, std::size_t n, const Index* segments, std::size_t s,
                                  const Index* sources, const ConstrainedOptions& options,
                                  const PipelineProgress& reported) {
    // A Ctrl-C (a throw from a poll) frees the mesh so far on a thread of its own.
    std::unique_ptr<ConstrainedCore> core;
    try {
        return pipeline(xy, n, segments, s, sources, options, reported, core);
    } catch (...) {
        free_in_background(std::move(core));
        throw;
    }
}

CdtFaceArrays CdtQueries::face_arrays() const { return core_->face_arrays(); }

CdtPieces CdtQueries::constraint_pieces() const { return core_->constraint_pieces(); }

void CdtQueries::find_simplex(const double* xy, std::size_t n, Index* out) const {
    core_->find_simplex(xy, n, out);
}

void CdtQueries::interpolate(const double* xy, std::size_t n, const double* values, std::size_t rows,
                             std::size_t width, double* out, const Index* pick) const {
    core_->interpolate(xy, n, values, rows, width, out, pick);
}

}  // namespace pydelaunay
