#include "pydelaunay/snap_rounding.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <limits>
#include <tuple>
#include <utility>

#include "pydelaunay/exact.hpp"
#include "pydelaunay/parallel.hpp"

namespace pydelaunay {
namespace {

using Point = CGAL::Epick::Point_2;
using Q = Rational;

// A uniform grid over the points' box. A segment is listed in every cell it meets, widened by
// more than the rounding of the computation (its path sampled every half cell, each step's box
// taken whole), so that two segments that meet, or a segment and a point within a cell of it,
// share a cell.
class Grid {
  public:
    Grid(double xmin, double ymin, double xmax, double ymax, std::size_t items) : x0_(xmin), y0_(ymin) {
        const auto side =
            static_cast<std::size_t>(std::clamp(std::sqrt(static_cast<double>(items)), 1.0, 2048.0));
        nx_ = xmax > xmin ? side : 1;
        ny_ = ymax > ymin ? side : 1;
        // In halves: the extent of the box may overflow where its coordinates do not. At least
        // the smallest double, which the halves of subnormal coordinates round to (they are
        // then a few cells: width 0 made every segment's walk infinitely long).
        constexpr double tiny = std::numeric_limits<double>::denorm_min();
        wx_ = xmax > xmin ? std::max((0.5 * xmax - 0.5 * xmin) / static_cast<double>(nx_), tiny) : 1.0;
        wy_ = ymax > ymin ? std::max((0.5 * ymax - 0.5 * ymin) / static_cast<double>(ny_), tiny) : 1.0;
        const double scale = std::max({std::abs(xmin), std::abs(xmax), std::abs(ymin), std::abs(ymax)});
        margin_ = 16 * DBL_EPSILON * scale + 16 * std::numeric_limits<double>::denorm_min();
    }

    std::size_t cells() const { return nx_ * ny_; }

    std::size_t cell(double x, double y) const { return row(y, y0_, wy_, ny_) * nx_ + row(x, x0_, wx_, nx_); }

    // The cells along a-b, appended to out (with repeats).
    void along(const Point& a, const Point& b, std::vector<std::size_t>& out) const {
        const double dx = std::abs(0.5 * b.x() - 0.5 * a.x()) / wx_,
                     dy = std::abs(0.5 * b.y() - 0.5 * a.y()) / wy_;
        const auto steps =
            static_cast<std::size_t>(std::min(std::ceil(2 * std::max(dx, dy)), 2.0 * double(nx_ + ny_)));
        const auto sample = [&](std::size_t k) {
            const double t = steps ? static_cast<double>(k) / static_cast<double>(steps) : 0.0;
            // In halves, as the grid: no overflow.
            return std::pair{0.5 * a.x() + t * (0.5 * b.x() - 0.5 * a.x()),
                             0.5 * a.y() + t * (0.5 * b.y() - 0.5 * a.y())};
        };
        auto [px, py] = sample(0);
        for (std::size_t k = 0; k <= steps; ++k) {
            const auto [qx, qy] = k ? sample(k) : std::pair{px, py};
            const std::size_t i0 = half_row(std::min(px, qx) - margin_, x0_, wx_, nx_);
            const std::size_t i1 = half_row(std::max(px, qx) + margin_, x0_, wx_, nx_);
            const std::size_t j0 = half_row(std::min(py, qy) - margin_, y0_, wy_, ny_);
            const std::size_t j1 = half_row(std::max(py, qy) + margin_, y0_, wy_, ny_);
            for (std::size_t j = j0; j <= j1; ++j)
                for (std::size_t i = i0; i <= i1; ++i) out.push_back(j * nx_ + i);
            px = qx, py = qy;
        }
    }

  private:
    static std::size_t row(double v, double origin, double width, std::size_t n) {
        return half_row(0.5 * v, origin, width, n);
    }
    // The row of the coordinate whose half is h.
    static std::size_t half_row(double h, double origin, double width, std::size_t n) {
        const double r = std::floor((h - 0.5 * origin) / width);
        if (!(r > 0)) return 0;
        return r >= static_cast<double>(n) ? n - 1 : static_cast<std::size_t>(r);
    }

    double x0_, y0_, wx_, wy_, margin_;
    std::size_t nx_, ny_;
};

// Compressed rows: rows[r] is items[offsets[r], offsets[r + 1]).
struct Rows {
    std::vector<std::size_t> offsets;
    std::vector<Index> items;
};

Rows rows_of(std::size_t rows, const std::vector<std::pair<std::size_t, Index>>& pairs) {
    Rows out;
    out.offsets.assign(rows + 1, 0);
    for (const auto& [r, item] : pairs) ++out.offsets[r + 1];
    for (std::size_t r = 0; r < rows; ++r) out.offsets[r + 1] += out.offsets[r];
    out.items.resize(pairs.size());
    std::vector<std::size_t> next(out.offsets.begin(), out.offsets.end() - 1);
    for (const auto& [r, item] : pairs) out.items[next[r]++] = item;
    return out;
}

// Whether the segment a-b meets the cell of the double point h: the closed box of the points
// that round to h (halfway to the neighbouring doubles). Exact: the boxes overlap, and the box's
// corners are not all strictly on one side of the segment's line.
bool pierces(const Point& a, const Point& b, const Point& h) {
    // A quick no for what is clearly further than a cell: a cell is at most an ulp of h wide,
    // well within this margin of the computed distance's error. Overflow or underflow: exact.
    const double scale = std::max({std::abs(a.x()), std::abs(a.y()), std::abs(b.x()), std::abs(b.y()),
                                   std::abs(h.x()), std::abs(h.y())});
    const double margin = 64 * DBL_EPSILON * scale + 64 * std::numeric_limits<double>::denorm_min();
    if (h.x() < std::min(a.x(), b.x()) - margin || h.x() > std::max(a.x(), b.x()) + margin ||
        h.y() < std::min(a.y(), b.y()) - margin || h.y() > std::max(a.y(), b.y()) + margin)
        return false;
    const double ux = b.x() - a.x(), uy = b.y() - a.y();
    const double cross = ux * (h.y() - a.y()) - uy * (h.x() - a.x()), length = std::hypot(ux, uy);
    if (std::isfinite(cross) && std::isfinite(length) && length > 0 && scale > 1e-280 && scale < 1e280 &&
        std::abs(cross) > margin * length)
        return false;
    const Q lox = (Q(std::nextafter(h.x(), -HUGE_VAL)) + Q(h.x())) / 2;
    const Q hix = (Q(h.x()) + Q(std::nextafter(h.x(), HUGE_VAL))) / 2;
    const Q loy = (Q(std::nextafter(h.y(), -HUGE_VAL)) + Q(h.y())) / 2;
    const Q hiy = (Q(h.y()) + Q(std::nextafter(h.y(), HUGE_VAL))) / 2;
    const Q ax(a.x()), ay(a.y()), bx(b.x()), by(b.y());
    if (CGAL::max(ax, bx) < lox || CGAL::min(ax, bx) > hix || CGAL::max(ay, by) < loy ||
        CGAL::min(ay, by) > hiy)
        return false;
    const Q qx = bx - ax, qy = by - ay;
    int positive = 0, negative = 0;
    for (const Q* x : {&lox, &hix})
        for (const Q* y : {&loy, &hiy}) {
            const CGAL::Sign side = CGAL::sign(qx * (*y - ay) - qy * (*x - ax));
            positive += side == CGAL::POSITIVE;
            negative += side == CGAL::NEGATIVE;
        }
    return positive < 4 && negative < 4;
}

// The exact crossing of a-b and c-d (which cross properly), rounded to the nearest doubles.
Point rounded_crossing(const Point& a, const Point& b, const Point& c, const Point& d) {
    const Q ax(a.x()), ay(a.y()), bx(b.x()), by(b.y()), cx(c.x()), cy(c.y()), dx(d.x()), dy(d.y());
    const Q t =
        ((cx - ax) * (dy - cy) - (cy - ay) * (dx - cx)) / ((bx - ax) * (dy - cy) - (by - ay) * (dx - cx));
    return {nearest_double(ax + t * (bx - ax)), nearest_double(ay + t * (by - ay))};
}

bool cross_properly(const Point& a, const Point& b, const Point& c, const Point& d) {
    const auto o1 = CGAL::orientation(a, b, c), o2 = CGAL::orientation(a, b, d);
    if (o1 == CGAL::COLLINEAR || o1 == o2 || o2 == CGAL::COLLINEAR) return false;
    const auto o3 = CGAL::orientation(c, d, a), o4 = CGAL::orientation(c, d, b);
    return o3 != CGAL::COLLINEAR && o4 != CGAL::COLLINEAR && o3 != o4;
}

}  // namespace

SnapRounding snap_round(const double* xy, std::size_t n, const Index* vertex_of_point, const Index* segments,
                        std::size_t s, const std::vector<double>& extra, const std::function<void()>& poll) {
    // Polls every so many segments, cells and pairs (each takes microseconds).
    Ticker segment_tick(poll, 1024), cell_tick(poll, 4096), pair_tick(poll, 1024), chain_tick(poll, 256);
    const auto at = [&](Index i) { return Point(xy[2 * i], xy[2 * i + 1]); };
    SnapRounding out;
    double xmin = HUGE_VAL, ymin = HUGE_VAL, xmax = -HUGE_VAL, ymax = -HUGE_VAL;
    for (std::size_t i = 0; i < n; ++i) {
        xmin = std::min(xmin, xy[2 * i]), xmax = std::max(xmax, xy[2 * i]);
        ymin = std::min(ymin, xy[2 * i + 1]), ymax = std::max(ymax, xy[2 * i + 1]);
    }
    if (n == 0) return out;
    const Grid grid(xmin, ymin, xmax, ymax, std::max(s, n));

    // The cells of each segment.
    std::vector<std::pair<std::size_t, Index>> listed;
    std::vector<std::size_t> cells;
    for (std::size_t t = 0; t < s; ++t) {
        segment_tick();
        cells.clear();
        grid.along(at(segments[2 * t]), at(segments[2 * t + 1]), cells);
        std::sort(cells.begin(), cells.end());
        cells.erase(std::unique(cells.begin(), cells.end()), cells.end());
        for (std::size_t c : cells) listed.emplace_back(c, static_cast<Index>(t));
    }
    const Rows by_cell = rows_of(grid.cells(), listed);

    // Proper crossings of the pairs that share a cell, each pair once.
    std::vector<std::pair<Index, Index>> pairs;
    for (std::size_t c = 0; c < grid.cells(); ++c)
        for (std::size_t i = by_cell.offsets[c]; i < by_cell.offsets[c + 1]; ++i)
            for (std::size_t j = (cell_tick(), i + 1); j < by_cell.offsets[c + 1]; ++j)
                pairs.emplace_back(std::min(by_cell.items[i], by_cell.items[j]),
                                   std::max(by_cell.items[i], by_cell.items[j]));
    std::sort(pairs.begin(), pairs.end());
    pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
    std::vector<Point> hot;  // the rounded crossings and extra points, then the added ones
    // The cell of a rounded crossing holds the crossing: both segments pierce it, no test needed.
    std::vector<std::pair<Index, Point>> known;
    for (const auto& [t, u] : pairs) {
        pair_tick();
        const Point a = at(segments[2 * t]), b = at(segments[2 * t + 1]);
        const Point c = at(segments[2 * u]), d = at(segments[2 * u + 1]);
        if (!cross_properly(a, b, c, d)) continue;
        const Point p = rounded_crossing(a, b, c, d);
        known.insert(known.end(), {{t, p}, {u, p}});
        hot.push_back(p);
    }
    std::sort(known.begin(), known.end(), [](const auto& p, const auto& q) {
        return std::tuple{p.first, p.second.x(), p.second.y()} <
               std::tuple{q.first, q.second.x(), q.second.y()};
    });
    for (std::size_t k = 0; 2 * k + 1 < extra.size(); ++k) hot.emplace_back(extra[2 * k], extra[2 * k + 1]);

    // Hot pixels: the input points (first copies), and the rounded crossings that are none.
    std::vector<std::tuple<double, double, Index>> inputs;
    for (std::size_t i = 0; i < n; ++i)
        if (vertex_of_point[i] == static_cast<Index>(i))
            inputs.emplace_back(xy[2 * i], xy[2 * i + 1], static_cast<Index>(i));
    std::sort(inputs.begin(), inputs.end());
    const auto compare = [](const Point& p, const Point& q) {
        return std::pair{p.x(), p.y()} < std::pair{q.x(), q.y()};
    };
    std::sort(hot.begin(), hot.end(), compare);
    hot.erase(std::unique(hot.begin(), hot.end()), hot.end());
    std::vector<Point> pixel;  // by id: input point i at i (where it is a first copy), added j at n + j
    std::vector<Index> pixel_id;
    for (const auto& [x, y, i] : inputs) pixel.emplace_back(x, y), pixel_id.push_back(i);
    for (const Point& p : hot) {
        const auto found =
            std::lower_bound(inputs.begin(), inputs.end(), std::tuple{p.x(), p.y(), Index(-1)});
        if (found != inputs.end() && std::get<0>(*found) == p.x() && std::get<1>(*found) == p.y()) continue;
        pixel_id.push_back(static_cast<Index>(n + out.added.size() / 2));
        pixel.push_back(p);
        out.added.insert(out.added.end(), {p.x(), p.y()});
    }
    std::vector<std::pair<std::size_t, Index>> placed;
    placed.reserve(pixel.size());
    for (std::size_t k = 0; k < pixel.size(); ++k)
        placed.emplace_back(grid.cell(pixel[k].x(), pixel[k].y()), static_cast<Index>(k));
    const Rows pixels_by_cell = rows_of(grid.cells(), placed);

    // Each segment's chain: the pixels it pierces, in order along it.
    out.chain_offsets.assign(1, 0);
    std::vector<Index> pierced;
    for (std::size_t t = 0; t < s; ++t) {
        chain_tick();
        const Point a = at(segments[2 * t]), b = at(segments[2 * t + 1]);
        cells.clear();
        grid.along(a, b, cells);
        std::sort(cells.begin(), cells.end());
        cells.erase(std::unique(cells.begin(), cells.end()), cells.end());
        pierced.clear();
        const auto first = std::lower_bound(known.begin(), known.end(), static_cast<Index>(t),
                                            [](const auto& p, Index t) { return p.first < t; });
        auto last = first;
        while (last != known.end() && last->first == static_cast<Index>(t)) ++last;
        const auto crosses_here = [&](const Point& h) {
            return std::binary_search(
                first, last, std::pair{static_cast<Index>(t), h}, [](const auto& p, const auto& q) {
                    return std::pair{p.second.x(), p.second.y()} < std::pair{q.second.x(), q.second.y()};
                });
        };
        for (std::size_t c : cells)
            for (std::size_t k = pixels_by_cell.offsets[c]; k < pixels_by_cell.offsets[c + 1]; ++k) {
                const Point& h = pixel[pixels_by_cell.items[k]];
                if (h == a || h == b || crosses_here(h) || pierces(a, b, h))
                    pierced.push_back(pixels_by_cell.items[k]);
            }
        // Cells are columns times rows: along the segment, columns come in its x direction and,
        // within a column, rows in its y direction.
        const double sx = b.x() > a.x() ? 1 : b.x() < a.x() ? -1 : 0;
        const double sy = b.y() > a.y() ? 1 : b.y() < a.y() ? -1 : 0;
        std::sort(pierced.begin(), pierced.end(), [&](Index p, Index q) {
            return std::pair{sx * pixel[p].x(), sy * pixel[p].y()} <
                   std::pair{sx * pixel[q].x(), sy * pixel[q].y()};
        });
        for (Index k : pierced) out.chain.push_back(pixel_id[k]);
        out.chain_offsets.push_back(static_cast<Index>(out.chain.size()));
    }
    return out;
}

}  // namespace pydelaunay
