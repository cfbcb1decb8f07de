#include "pydelaunay/spatial_sort.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Hilbert_sort_2.h>
#include <CGAL/Spatial_sort_traits_adapter_2.h>
#include <CGAL/property_map.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace pydelaunay {
namespace {

constexpr unsigned kGridBits = 16;
constexpr std::size_t kSmallestRound = 64;

std::uint32_t interleave_bits(std::uint32_t x) {
    x = (x | (x << 8)) & 0x00FF00FFu;
    x = (x | (x << 4)) & 0x0F0F0F0Fu;
    x = (x | (x << 2)) & 0x33333333u;
    x = (x | (x << 1)) & 0x55555555u;
    return x;
}

// Index of cell (x, y) of a 2^16 x 2^16 grid along the Hilbert curve: the branch-free
// prefix-scan formulation (public domain, "Fast Hilbert curve generation" by rawrunprotected).
std::uint32_t hilbert_index(std::uint32_t x, std::uint32_t y) {
    std::uint32_t A, B, C, D;
    {
        const std::uint32_t a = x ^ y;
        const std::uint32_t b = 0xFFFFu ^ a;
        const std::uint32_t c = 0xFFFFu ^ (x | y);
        const std::uint32_t d = x & (y ^ 0xFFFFu);
        A = a | (b >> 1);
        B = (a >> 1) ^ a;
        C = ((c >> 1) ^ (b & (d >> 1))) ^ c;
        D = ((a & (c >> 1)) ^ (d >> 1)) ^ d;
    }
    for (unsigned shift : {2u, 4u}) {
        const std::uint32_t a = A, b = B, c = C, d = D;
        A = (a & (a >> shift)) ^ (b & (b >> shift));
        B = (a & (b >> shift)) ^ (b & ((a ^ b) >> shift));
        C ^= (a & (c >> shift)) ^ (b & (d >> shift));
        D ^= (b & (c >> shift)) ^ ((a ^ b) & (d >> shift));
    }
    {
        const std::uint32_t a = A, b = B, c = C, d = D;
        C ^= (a & (c >> 8)) ^ (b & (d >> 8));
        D ^= (b & (c >> 8)) ^ ((a ^ b) & (d >> 8));
    }
    const std::uint32_t a = C ^ (C >> 1);
    const std::uint32_t b = D ^ (D >> 1);
    const std::uint32_t i0 = x ^ y;
    const std::uint32_t i1 = b | (0xFFFFu ^ (i0 | a));
    return (interleave_bits(i1) << 1) | interleave_bits(i0);
}

std::uint64_t splitmix64(std::uint64_t z) {
    z += 0x9E3779B97F4A7C15ull;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

// BRIO level of point i: P(level >= k) = 4^-k, capped. Higher levels are inserted first.
unsigned brio_level(std::uint32_t i, unsigned max_level) {
    const std::uint64_t h = splitmix64(i) | (1ull << 63);
    const unsigned level = static_cast<unsigned>(__builtin_ctzll(h)) / 2;
    return std::min(level, max_level);
}

struct Keyed {
    std::uint32_t key;
    std::uint32_t index;
};

// Stable LSD radix sort on 32-bit keys, 11 bits per pass.
void radix_sort(std::vector<Keyed>& items) {
    std::vector<Keyed> scratch(items.size());
    for (unsigned shift = 0; shift < 32; shift += 11) {
        std::array<std::size_t, 2048> count{};
        for (const Keyed& k : items) ++count[(k.key >> shift) & 2047u];
        std::size_t total = 0;
        for (std::size_t& c : count) total += std::exchange(c, total);
        for (const Keyed& k : items) scratch[count[(k.key >> shift) & 2047u]++] = k;
        items.swap(scratch);
    }
}

// Maps [lo, hi] onto [0, 2^16); halves first so that hi - lo cannot overflow.
struct Quantizer {
    double lo, scale;
    Quantizer(double lo_, double hi_) : lo(lo_) {
        const double half_width = 0.5 * hi_ - 0.5 * lo_;
        scale = half_width > 0 ? 0.5 * ((1u << kGridBits) - 1) / half_width : 0.0;
        if (!std::isfinite(scale)) scale = 0.0;
    }
    std::uint32_t operator()(double v) const {
        const double q = (0.5 * v - 0.5 * lo) * 2.0 * scale;
        return static_cast<std::uint32_t>(std::clamp(q, 0.0, double((1u << kGridBits) - 1)));
    }
};

// Points that the 2^16 grid cannot tell apart (a tight cluster beside a far outlier) leave
// the grid order arbitrary; CGAL's adaptive median Hilbert sort has no such blind spot.
void median_hilbert_sort(const double* xy, std::uint32_t* begin, std::uint32_t* end) {
    using K = CGAL::Exact_predicates_inexact_constructions_kernel;
    const auto* points = reinterpret_cast<const K::Point_2*>(xy);
    static_assert(sizeof(K::Point_2) == 2 * sizeof(double), "Point_2 must be two doubles");
    using Map = CGAL::Pointer_property_map<K::Point_2>::const_type;
    using Traits = CGAL::Spatial_sort_traits_adapter_2<K, Map>;
    CGAL::Hilbert_sort_2<Traits, CGAL::Hilbert_sort_median_policy> sort(
        Traits(CGAL::make_property_map(points)));
    sort(begin, end);
}

}  // namespace

std::vector<std::uint32_t> spatial_order(const double* xy, std::size_t n, bool brio) {
    std::vector<std::uint32_t> order(n);
    if (n == 0) return order;

    double xmin = std::numeric_limits<double>::infinity(), xmax = -xmin;
    double ymin = xmin, ymax = -xmin;
    for (std::size_t i = 0; i < n; ++i) {
        xmin = std::min(xmin, xy[2 * i]);
        xmax = std::max(xmax, xy[2 * i]);
        ymin = std::min(ymin, xy[2 * i + 1]);
        ymax = std::max(ymax, xy[2 * i + 1]);
    }
    const Quantizer qx(xmin, xmax), qy(ymin, ymax);

    std::vector<Keyed> items(n);
    for (std::size_t i = 0; i < n; ++i)
        items[i] = {hilbert_index(qx(xy[2 * i]), qy(xy[2 * i + 1])), static_cast<std::uint32_t>(i)};
    radix_sort(items);

    std::size_t collisions = 0;
    for (std::size_t i = 1; i < n; ++i) collisions += items[i].key == items[i - 1].key;
    const bool grid_too_coarse = collisions > n / 4;

    unsigned max_level = 0;
    if (brio)
        for (std::size_t m = n; m >= 4 * kSmallestRound; m /= 4) ++max_level;

    // Stable counting pass by level, highest first: each round stays in Hilbert order.
    std::vector<std::size_t> round_start(max_level + 2, 0);
    for (const Keyed& k : items) ++round_start[max_level - brio_level(k.index, max_level) + 1];
    for (unsigned r = 1; r <= max_level + 1; ++r) round_start[r] += round_start[r - 1];
    std::vector<std::size_t> cursor(round_start.begin(), round_start.end() - 1);
    for (const Keyed& k : items) order[cursor[max_level - brio_level(k.index, max_level)]++] = k.index;

    if (grid_too_coarse)
        for (unsigned r = 0; r <= max_level; ++r)
            median_hilbert_sort(xy, order.data() + round_start[r], order.data() + round_start[r + 1]);
    return order;
}

}  // namespace pydelaunay
