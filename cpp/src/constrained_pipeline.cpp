// The one constrained pipeline: build, crossing check, conforming, domain, refinement.
#include <charconv>
#include <cstdlib>
#include <string>

#include "pydelaunay/constrained.hpp"

namespace pydelaunay {
namespace {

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

void raise_on_crossings(const ConstrainedCore& core) {
    const std::vector<Crossing> crossings = core.crossings();
    if (crossings.empty()) return;
    const Crossing& c = crossings[0];
    std::string message = "segments " + std::to_string(c.first) + " and " + std::to_string(c.second) +
                          " cross or overlap at (" + python_repr(c.x) + ", " + python_repr(c.y) + ")";
    if (crossings.size() > 1) message += " (and " + std::to_string(crossings.size() - 1) + " more)";
    throw IntersectingConstraints(message);
}

}  // namespace

CdtResult triangulate_constrained(const double* xy, std::size_t n, const Index* segments, std::size_t s,
                                  const Index* sources, const ConstrainedOptions& options) {
    auto core = std::make_unique<ConstrainedCore>();
    CdtResult out;
    out.vertex_of_point.resize(n);
    core->build(xy, n, segments, s, out.vertex_of_point.data(), sources);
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
        const std::size_t budget =
            options.max_points.value_or(static_cast<std::size_t>(core->number_of_points()) + kMaxAddedPoints);
        RefineResult refined;
        core = refined_copy(*core, options.min_angle, options.max_area, options.max_edge, budget,
                            options.lloyd_iterations, refined);
        out.refinement_complete = refined.refinement_complete;
        out.refine_failure = std::move(refined.failure);
    }
    out.arrays = core->arrays();
    out.core = CdtQueries(std::move(core));
    return out;
}

CdtFaceArrays CdtQueries::face_arrays() const { return core_->face_arrays(); }

CdtPieces CdtQueries::constraint_pieces() const { return core_->constraint_pieces(); }

void CdtQueries::find_simplex(const double* xy, std::size_t n, Index* out) const {
    core_->find_simplex(xy, n, out);
}

}  // namespace pydelaunay
