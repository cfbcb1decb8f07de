// The array layer every topic shares: index types, and rows of varying length owned (Ragged) or
// borrowed (RaggedView). Plain C++, no CGAL.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "pydelaunay/buffer.hpp"

namespace pydelaunay {

// Point, vertex and triangle indices, as numpy's int32 arrays hold them.
using Index = std::int32_t;
// Offsets into arrays that may outgrow Index: a batch's points, its triangles.
using Offset = std::int64_t;

// Row r is values[width * offsets[r] .. width * offsets[r + 1]) for rows of `width` values each.
// Values default to a Buffer: results are written in full, so are not zeroed first.
template <class T, class O = Index, class Values = Buffer<T>>
struct Ragged {
    std::vector<O> offsets;
    Values values;
};

// Borrowed rows, laid out as in Ragged (scipy's indptr and indices for a graph).
template <class T, class O = Index>
struct RaggedView {
    const O* offsets = nullptr;
    const T* values = nullptr;

    explicit operator bool() const { return offsets != nullptr; }
    const T* begin(std::size_t r) const { return values + offsets[r]; }
    const T* end(std::size_t r) const { return values + offsets[r + 1]; }
};

// A graph in compressed rows: the neighbours of v are row v.
using Graph = RaggedView<Index>;

}  // namespace pydelaunay
