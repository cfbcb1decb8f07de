// Large output arrays that are written in full before they are read: resize() leaves their
// elements uninitialized instead of zeroing them first (which, for the hundreds of megabytes of
// a million-point result, costs as much as a pass that computes them).
#pragma once

#include <memory>
#include <new>
#include <utility>
#include <vector>

namespace pydelaunay {

template <class T>
struct UninitializedAllocator : std::allocator<T> {
    template <class U>
    struct rebind {
        using other = UninitializedAllocator<U>;
    };
    UninitializedAllocator() = default;
    template <class U>
    UninitializedAllocator(const UninitializedAllocator<U>&) noexcept {}

    template <class U>
    void construct(U* p) noexcept {
        ::new (static_cast<void*>(p)) U;  // default-initialized: for numbers, left as it is
    }
    template <class U, class... Args>
    void construct(U* p, Args&&... args) {
        ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
    }
};

template <class T>
using Buffer = std::vector<T, UninitializedAllocator<T>>;

}  // namespace pydelaunay
