#include "pydelaunay/spatial_sort.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Hilbert_sort_2.h>
#include <CGAL/Spatial_sort_traits_adapter_2.h>
#include <CGAL/property_map.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "pydelaunay/exact.hpp"
#include "pydelaunay/extent.hpp"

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

// Stable LSD radix sort of [first, last) on the keys, 11 bits per pass, through `scratch`
// (room for as many keys).
void radix_sort(HilbertKey* first, HilbertKey* last, HilbertKey* scratch,
                const std::function<void()>& poll = {}) {
    const std::size_t n = static_cast<std::size_t>(last - first);
    // Below this, clearing and scanning the 2048 counts of each pass costs more than comparing
    // (it dominated batches of small sets). A stable sort gives the very same order.
    constexpr std::size_t kRadixFrom = 256;
    if (n < kRadixFrom) {
        std::stable_sort(first, last, [](const HilbertKey& a, const HilbertKey& b) { return a.key < b.key; });
        return;
    }
    HilbertKey* from = first;
    HilbertKey* to = scratch;
    for (unsigned shift = 0; shift < 32; shift += 11) {
        std::array<std::size_t, 2048> count{};
        for (std::size_t i = 0; i < n; ++i) ++count[(from[i].key >> shift) & 2047u];
        std::size_t total = 0;
        for (std::size_t& c : count) total += std::exchange(c, total);
        for (std::size_t i = 0; i < n; ++i) to[count[(from[i].key >> shift) & 2047u]++] = from[i];
        std::swap(from, to);
        if (poll) poll();
    }
    if (from != first) std::copy(from, from + n, first);  // an odd number of passes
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

// Hilbert keys of the points on a 2^16 x 2^16 grid over their bounding box.
constexpr std::size_t kPointsPerPoll = 1 << 16;

std::vector<HilbertKey> hilbert_keys(const double* xy, std::size_t n,
                                     const std::function<void()>& poll = {}) {
    Extent box;
    box.add(xy, n);
    const Quantizer qx(box.xmin, box.xmax), qy(box.ymin, box.ymax);
    std::vector<HilbertKey> items(n);
    for (std::size_t begin = 0; begin < n; begin += kPointsPerPoll) {
        if (poll) poll();
        for (std::size_t i = begin; i < std::min(n, begin + kPointsPerPoll); ++i)
            items[i] = {hilbert_index(qx(xy[2 * i]), qy(xy[2 * i + 1])), static_cast<std::uint32_t>(i)};
    }
    return items;
}

// Sorts [first, last) into Hilbert order and writes the point indices to `out`.
void sort_along_curve(const double* xy, HilbertKey* first, HilbertKey* last, HilbertKey* scratch,
                      std::uint32_t* out, const std::function<void()>& poll = {}) {
    radix_sort(first, last, scratch, poll);
    std::size_t collisions = 0;
    for (HilbertKey* it = first; it != last; ++it) {
        collisions += it != first && it->key == (it - 1)->key;
        out[it - first] = it->index;
    }
    if (collisions > static_cast<std::size_t>(last - first) / 4)
        median_hilbert_sort(xy, out, out + (last - first));
}

}  // namespace

std::vector<std::uint32_t> hilbert_order(const double* xy, std::size_t n, const std::function<void()>& poll) {
    std::vector<HilbertKey> items = hilbert_keys(xy, n, poll), scratch(n);
    std::vector<std::uint32_t> order(n);
    sort_along_curve(xy, items.data(), items.data() + n, scratch.data(), order.data(), poll);
    return order;
}

BrioRounds::BrioRounds(const double* xy, std::size_t n, const std::function<void()>& poll)
    : xy_(xy), order_(n) {
    unsigned max_level = 0;
    for (std::size_t m = n; m >= 4 * kSmallestRound; m /= 4) ++max_level;
    const std::vector<HilbertKey> keyed = hilbert_keys(xy, n, poll);

    // A stable counting pass groups the points by round, highest level first.
    start_.assign(max_level + 2, 0);
    std::vector<unsigned char> round(n);
    for (std::size_t i = 0; i < n; ++i) {
        if (poll && i % kPointsPerPoll == 0) poll();
        round[i] =
            static_cast<unsigned char>(max_level - brio_level(static_cast<std::uint32_t>(i), max_level));
        ++start_[round[i] + 1];
    }
    for (std::size_t r = 1; r < start_.size(); ++r) start_[r] += start_[r - 1];
    std::vector<std::size_t> cursor(start_.begin(), start_.end() - 1);
    items_.resize(n);
    for (std::size_t i = 0; i < n; ++i) items_[cursor[round[i]]++] = keyed[i];
    // Allocated here, not by the thread that sorts: memory a second thread allocates goes to
    // an arena of its own, which keeps it after it is freed.
    std::size_t largest = 0;
    for (std::size_t r = 0; r < rounds(); ++r) largest = std::max(largest, end(r) - begin(r));
    scratch_.resize(largest);
}

void BrioRounds::sort_round(std::size_t r, const std::function<void()>& poll) {
    sort_along_curve(xy_, items_.data() + begin(r), items_.data() + end(r), scratch_.data(),
                     order_.data() + begin(r), poll);
}

}  // namespace pydelaunay
