#pragma once
// Small helpers of the fast kernel's loops (for its member definitions only:
// included into the two precisions' translation units, in an unnamed namespace).
#include "kernels/fast/fast_kernel_impl.hpp"

#include <stdexcept>

namespace aedem::fast {

namespace {

// This thread's share [begin, end) of n items under a static partition.
inline void chunk(std::size_t n, int t, int threads, std::size_t &begin, std::size_t &end) {
    begin = n * static_cast<std::size_t>(t) / static_cast<std::size_t>(threads);
    end = n * static_cast<std::size_t>(t + 1) / static_cast<std::size_t>(threads);
}

template <class A> inline void grow(A &a, std::size_t n) {
    if (a.size() < n)
        a.resize(n);
}

template <class Real> inline constexpr bool is_mixed = !std::is_same_v<Real, double>;

template <class T> AEDEM_INLINE Vec3<T> vec_of(const double *x, const double *y, const double *z, std::size_t i) {
    return {static_cast<T>(x[i]), static_cast<T>(y[i]), static_cast<T>(z[i])};
}
// Fields k, k+1, k+2 of entry q of a block's field arrays.
template <class T, std::size_t N> AEDEM_INLINE Vec3<T> field3(const double (*f)[N], std::size_t k, std::size_t q) {
    return {static_cast<T>(f[k][q]), static_cast<T>(f[k + 1][q]), static_cast<T>(f[k + 2][q])};
}
// Three consecutive fields of a packed record from offset o.
template <class T> AEDEM_INLINE Vec3<T> vec_of(const double *rec, std::size_t o) {
    return {static_cast<T>(rec[o]), static_cast<T>(rec[o + 1]), static_cast<T>(rec[o + 2])};
}

// total += a[i0] + ... + a[i1 - 1], in index order, summed in a local: through
// the reference (which may alias the array) every add would be a load and a store.
template <class T> inline void add_in_order(double &total, const T *a, std::size_t i0, std::size_t i1) {
    double sum = total;
    for (std::size_t i = i0; i < i1; ++i)
        sum += a[i];
    total = sum;
}

// Calls f(i) for every i in [i0, i1) whose flag is set, in order, testing
// eight flags at a time (a step breaks a few bonds of thousands to millions).
template <class F> inline void for_each_set_flag(const std::uint8_t *flags, std::size_t i0, std::size_t i1, F &&f) {
    std::size_t i = i0;
    for (; i + 8 <= i1; i += 8) {
        std::uint64_t word;
        std::memcpy(&word, flags + i, 8);
        if (word == 0)
            continue;
        for (std::size_t q = i; q < i + 8; ++q)
            if (flags[q])
                f(q);
    }
    for (; i < i1; ++i)
        if (flags[i])
            f(i);
}

template <bool Rotation> inline Vec3d spin_of(const ParticleStore &p, std::size_t i) {
    if constexpr (Rotation)
        return {p.wx[i], p.wy[i], p.wz[i]};
    return Vec3d{};
}

} // namespace

} // namespace aedem::fast
