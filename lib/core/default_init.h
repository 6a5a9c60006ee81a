// An allocator whose value-initialization is default-initialization: a
// std::vector<float, DefaultInitAllocator<float>>(n) allocates n floats and writes none of them.
// The framebuffer uses it so that a frame's clear happens once, band by band, on the thread that
// renders the band (raster/rasterizer.cpp), instead of once more serially at allocation.
#pragma once

#include <cstddef>
#include <memory>
#include <new>
#include <utility>
#include <vector>

namespace shadelab {

// Memory aligned to kCacheAlign bytes (a pair of 64-byte cache lines, what the processors'
// adjacent-line prefetchers fetch together). A framebuffer's rows are split between threads (the
// ray tracer's and the rasterizer's bands of rows). malloc's large blocks start 16 bytes into a
// page, so a line at a band's edge holds pixels of two bands, which two threads then take from
// each other: when the ray tracer still cut its image into 32 x 32 tiles, aligning its
// framebuffer took a two-thread frame from 92-94 to 89-90 ms (docs/bench.md, the sixteenth
// session).
inline constexpr size_t kCacheAlign = 128;
template <class T>
struct CacheAlignedAllocator {
    using value_type = T;
    CacheAlignedAllocator() = default;
    template <class U>
    CacheAlignedAllocator(const CacheAlignedAllocator<U>&) noexcept {}  // NOLINT: implicit on purpose
    T* allocate(size_t n) {
        return static_cast<T*>(::operator new(n * sizeof(T), std::align_val_t{kCacheAlign}));
    }
    void deallocate(T* p, size_t) noexcept { ::operator delete(p, std::align_val_t{kCacheAlign}); }
    template <class U>
    bool operator==(const CacheAlignedAllocator<U>&) const noexcept { return true; }
};

template <class T, class Base = std::allocator<T>>
struct DefaultInitAllocator : Base {
    using Base::Base;
    template <class U>
    struct rebind {
        using other = DefaultInitAllocator<U, typename std::allocator_traits<Base>::template rebind_alloc<U>>;
    };
    template <class U>
    void construct(U* p) noexcept(std::is_nothrow_default_constructible_v<U>) {
        ::new (static_cast<void*>(p)) U;  // default-initialization: no write for trivial types
    }
    template <class U, class... Args>
    void construct(U* p, Args&&... args) {
        std::allocator_traits<Base>::construct(static_cast<Base&>(*this), p, std::forward<Args>(args)...);
    }
};

// A vector whose sized constructor and resize() leave the values unwritten.
template <class T>
using UninitVector = std::vector<T, DefaultInitAllocator<T>>;
// The same in memory aligned to kCacheAlign bytes: a framebuffer's arrays, which threads share.
// (Not every array: an aligned block costs more to allocate than malloc's, and a frame's per-band
// and per-vertex arrays are allocated every frame: Gouraud's set-up at 256 slices took 1.5% longer
// with all of them aligned.)
template <class T>
using AlignedUninitVector = std::vector<T, DefaultInitAllocator<T, CacheAlignedAllocator<T>>>;

}  // namespace shadelab
