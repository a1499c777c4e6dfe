#pragma once
// 64-byte aligned vectors for the structure-of-arrays storage, so every array
// starts on a cache line and SIMD loads never straddle one at the start.
#include <cstddef>
#include <cstdlib>
#include <new>
#include <vector>

namespace aedem {

template <class T, std::size_t Alignment = 64> struct AlignedAllocator {
    using value_type = T;
    AlignedAllocator() noexcept = default;
    template <class U> AlignedAllocator(const AlignedAllocator<U, Alignment> &) noexcept {}
    template <class U> struct rebind { using other = AlignedAllocator<U, Alignment>; };

    T *allocate(std::size_t n) {
        std::size_t bytes = ((n * sizeof(T) + Alignment - 1) / Alignment) * Alignment;
        if (bytes == 0)
            bytes = Alignment;
        void *p = std::aligned_alloc(Alignment, bytes);
        if (!p)
            throw std::bad_alloc();
        return static_cast<T *>(p);
    }
    void deallocate(T *p, std::size_t) noexcept { std::free(p); }
    template <class U> bool operator==(const AlignedAllocator<U, Alignment> &) const noexcept { return true; }
};

template <class T> using AlignedVector = std::vector<T, AlignedAllocator<T>>;

} // namespace aedem
