// An allocator whose value-initialization is default-initialization: a
// std::vector<float, DefaultInitAllocator<float>>(n) allocates n floats and writes none of them.
// The framebuffer uses it so that a frame's clear happens once, band by band, on the thread that
// renders the band (raster/rasterizer.cpp), instead of once more serially at allocation.
#pragma once

#include <memory>
#include <new>
#include <utility>
#include <vector>

namespace shadelab {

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

}  // namespace shadelab
