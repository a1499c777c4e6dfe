#pragma once
#include "core/inline.hpp"
// A plain 3-vector templated on the scalar. The per-pair laws are written with
// it so the same code compiles into scalar reference loops and into SIMD lanes
// (no Eigen expression templates in the hot path: they defeat `omp simd`).
#include <cmath>

namespace aedem {

template <class T> struct Vec3 {
    T x{}, y{}, z{};
    constexpr Vec3() = default;
    constexpr Vec3(T x_, T y_, T z_) : x(x_), y(y_), z(z_) {}
    constexpr Vec3 &operator+=(const Vec3 &o) {
        x += o.x;
        y += o.y;
        z += o.z;
        return *this;
    }
    constexpr Vec3 &operator-=(const Vec3 &o) {
        x -= o.x;
        y -= o.y;
        z -= o.z;
        return *this;
    }
    constexpr Vec3 &operator*=(T s) {
        x *= s;
        y *= s;
        z *= s;
        return *this;
    }
};

template <class T> AEDEM_INLINE constexpr Vec3<T> operator+(Vec3<T> a, const Vec3<T> &b) {
    return a += b;
}
template <class T> AEDEM_INLINE constexpr Vec3<T> operator-(Vec3<T> a, const Vec3<T> &b) {
    return a -= b;
}
template <class T> AEDEM_INLINE constexpr Vec3<T> operator-(const Vec3<T> &a) {
    return {-a.x, -a.y, -a.z};
}
template <class T> AEDEM_INLINE constexpr Vec3<T> operator*(Vec3<T> a, T s) {
    return a *= s;
}
template <class T> AEDEM_INLINE constexpr Vec3<T> operator*(T s, Vec3<T> a) {
    return a *= s;
}
template <class T> AEDEM_INLINE constexpr T dot(const Vec3<T> &a, const Vec3<T> &b) {
    return a.x * b.x + a.y * b.y + a.z * b.z;
}
template <class T> AEDEM_INLINE constexpr Vec3<T> cross(const Vec3<T> &a, const Vec3<T> &b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
template <class T> AEDEM_INLINE constexpr T norm2(const Vec3<T> &a) {
    return dot(a, a);
}
template <class T> AEDEM_INLINE T norm(const Vec3<T> &a) {
    return std::sqrt(dot(a, a));
}

using Vec3d = Vec3<double>;

} // namespace aedem
