#pragma once
#include "core/inline.hpp"
// Geometry and relative motion of two spheres at their contact (or bond) point.
#include "core/vec3.hpp"

#include <type_traits>

namespace aedem {

template <class T> struct PairKinematics {
    Vec3<T> normal;        // unit vector from A to B
    T distance;            // centre distance
    T overlap;             // rA + rB - distance (negative: gap)
    Vec3<T> lever_a;       // contact point minus centre of A
    Vec3<T> lever_b;       // contact point minus centre of B
    Vec3<T> v_rel;         // velocity of B's contact point relative to A's
    Vec3<T> v_normal_part; // normal part of v_rel
    Vec3<T> v_tangent;     // tangential part of v_rel
    T v_normal;            // v_rel . n, positive when separating
    Vec3<T> w_rel;         // wB - wA
    T mean_spin_normal;    // (wA + wB)/2 . n, rigid spin of the pair about n
};

// The same from the relative position d = xB - xA, its length and the
// overlap. The mixed-precision kernel forms d, the distance and the overlap
// from double positions (the overlap as a difference of squares, exact before
// it is rounded) and the rest in single precision.
template <class T>
AEDEM_INLINE PairKinematics<T> relative_kinematics(const Vec3<T> &d, T distance, T overlap, const Vec3<T> &va,
                                                   const Vec3<T> &vb, const Vec3<T> &wa, const Vec3<T> &wb, T ra,
                                                   T rb) {
    PairKinematics<T> k;
    k.distance = distance;
    k.normal = d * (T(1) / k.distance);
    k.overlap = overlap;
    // The contact point sits in the middle of the overlap (or gap), so each
    // lever is its radius minus half the overlap.
    k.lever_a = k.normal * (ra - T(0.5) * k.overlap);
    k.lever_b = k.normal * (-(rb - T(0.5) * k.overlap));
    k.v_rel = (vb + cross(wb, k.lever_b)) - (va + cross(wa, k.lever_a));
    k.v_normal = dot(k.v_rel, k.normal);
    k.v_normal_part = k.normal * k.v_normal;
    k.v_tangent = k.v_rel - k.v_normal_part;
    k.w_rel = wb - wa;
    k.mean_spin_normal = T(0.5) * dot(wa + wb, k.normal);
    return k;
}

template <class T>
AEDEM_INLINE PairKinematics<T> pair_kinematics(const Vec3<T> &xa, const Vec3<T> &xb, const Vec3<T> &va,
                                               const Vec3<T> &vb, const Vec3<T> &wa, const Vec3<T> &wb, T ra, T rb) {
    const Vec3<T> d = xb - xa;
    const T distance = norm(d);
    return relative_kinematics(d, distance, ra + rb - distance, va, vb, wa, wb, ra, rb);
}

// A contact compressed from centre distance `reach` (rA + rB, or a bonded
// pair's rest distance): overlap = reach - distance, and the difference
// reach - rA - rB is shared evenly by the two levers, so the contact point
// still sits in the middle of the overlap and the levers span the distance.
template <class T>
AEDEM_INLINE PairKinematics<T> contact_kinematics(const Vec3<T> &xa, const Vec3<T> &xb, const Vec3<T> &va,
                                                  const Vec3<T> &vb, const Vec3<T> &wa, const Vec3<T> &wb, T ra, T rb,
                                                  T reach) {
    const Vec3<T> d = xb - xa;
    const T distance = norm(d);
    const T half_extra = T(0.5) * (reach - (ra + rb)); // exactly 0 for reach = ra + rb
    return relative_kinematics(d, distance, reach - distance, va, vb, wa, wb, ra + half_extra, rb + half_extra);
}

// The kinematics in T of a pair whose positions are double (mixed precision):
// the separation d and its square d2 come in double, the overlap is formed
// as (reach^2 - d2) / (reach + distance), whose numerator is exact in double,
// so it keeps T's relative precision (rA + rB - distance in T would keep
// only the digits of the overlap's ratio to the distance); the rest in T.
// `reach` as in contact_kinematics.
template <class T>
AEDEM_INLINE PairKinematics<T> split_kinematics(double dx, double dy, double dz, double d2, const Vec3<T> &va,
                                                const Vec3<T> &vb, const Vec3<T> &wa, const Vec3<T> &wb, double ra,
                                                double rb, double reach) {
    const T distance = std::sqrt(static_cast<T>(d2));
    const T overlap = static_cast<T>(reach * reach - d2) / (static_cast<T>(reach) + distance);
    const double half_extra = 0.5 * (reach - (ra + rb));
    return relative_kinematics(Vec3<T>{static_cast<T>(dx), static_cast<T>(dy), static_cast<T>(dz)}, distance, overlap,
                               va, vb, wa, wb, static_cast<T>(ra + half_extra), static_cast<T>(rb + half_extra));
}

template <class T>
AEDEM_INLINE PairKinematics<T> split_kinematics(double dx, double dy, double dz, double d2, const Vec3<T> &va,
                                                const Vec3<T> &vb, const Vec3<T> &wa, const Vec3<T> &wb, double ra,
                                                double rb) {
    return split_kinematics(dx, dy, dz, d2, va, vb, wa, wb, ra, rb, ra + rb);
}

// The one touching test of a pair's contact, for both kernels and for the
// bond's dashpot switch: centre distance squared (dx^2 + dy^2 + dz^2 of
// xB - xA, in that order) below the reach squared. A pair bonded at rest
// starts exactly at its reach, so every place must decide alike.
AEDEM_INLINE bool contact_touches(double dx, double dy, double dz, double reach) {
    return dx * dx + dy * dy + dz * dz < reach * reach;
}

// A bond's rest distance - centre distance, formed the same way.
template <class T> AEDEM_INLINE T split_compression(double rest, double d2, T distance) {
    return static_cast<T>(rest * rest - d2) / (static_cast<T>(rest) + distance);
}

// Carries a tangential vector (shear spring, bending moment) into the new
// contact plane: drop its normal part, keep its length, then turn it with the
// pair's rigid spin about n. The spin angle per step is ~1e-6 rad, so the
// second-order rotation is exact to round-off and avoids sin/cos in the loop.
template <class T> AEDEM_INLINE Vec3<T> rotate_into_plane(const Vec3<T> &s, const Vec3<T> &n, T spin_angle) {
    const T len2 = norm2(s);
    Vec3<T> p = s - n * dot(s, n);
    const T plen2 = norm2(p);
    p *= plen2 > T(0) ? std::sqrt(len2 / plen2) : T(0); // p is zero when plen2 is
    const T c = T(1) - T(0.5) * spin_angle * spin_angle;
    return p * c + cross(n, p) * spin_angle;
}

// rotate_into_plane(s, n, a) - s, written so that its round-off is relative to
// the (small) change rather than to |s|: with |p| scaled back to |s|,
// p scale c - s = -n (s.n) + p ((scale - 1) c + (c - 1)), and
// scale - 1 = (s.n)^2 / (|p|^2 (scale + 1)).
template <class T> AEDEM_INLINE Vec3<T> turn_increment(const Vec3<T> &s, const Vec3<T> &n, T spin_angle) {
    const T sn = dot(s, n);
    const Vec3<T> p = s - n * sn;
    const T plen2 = norm2(p);
    const T safe = plen2 > T(0) ? plen2 : T(1);
    const T scale = plen2 > T(0) ? std::sqrt(norm2(s) / safe) : T(0);
    const T scale_minus_1 = plen2 > T(0) ? sn * sn / (safe * (scale + T(1))) : T(0); // p = 0: the result is -s anyway
    const T c_minus_1 = T(-0.5) * spin_angle * spin_angle;
    return p * (scale_minus_1 * (T(1) + c_minus_1) + c_minus_1) - n * sn + cross(n, p) * (scale * spin_angle);
}

template <class U, class T> AEDEM_INLINE constexpr Vec3<U> vec_cast(const Vec3<T> &v) {
    return {static_cast<U>(v.x), static_cast<U>(v.y), static_cast<U>(v.z)};
}

// A tangential history (shear spring, bending moment) carried into the new
// plane, less `decrement`. Stored in S, computed in T: when S is
// wider (mixed precision: double state, single-precision arithmetic), the
// step's increment is formed in T and added in S, so the history accumulates
// in double and T's round-off is relative to one step's change.
template <class T, class S>
AEDEM_INLINE Vec3<S> carry_tangential(const Vec3<S> &old, const Vec3<T> &n, T spin_angle, const Vec3<T> &decrement) {
    if constexpr (std::is_same_v<T, S>)
        return rotate_into_plane(old, n, spin_angle) - decrement;
    else
        return old + vec_cast<S>(turn_increment(vec_cast<T>(old), n, spin_angle) - decrement);
}

} // namespace aedem

namespace aedem {

// A sphere (as B) against a plane (as A) whose unit normal points towards the
// sphere; the plane moves rigidly with `plane_velocity` and does not spin.
template <class T>
AEDEM_INLINE PairKinematics<T> wall_kinematics(const Vec3<T> &normal, T gap_to_centre, const Vec3<T> &plane_velocity,
                                               const Vec3<T> &v, const Vec3<T> &w, T r) {
    PairKinematics<T> k;
    k.normal = normal;
    k.distance = gap_to_centre;
    k.overlap = r - gap_to_centre;
    k.lever_b = normal * (-(r - T(0.5) * k.overlap));
    k.lever_a = Vec3<T>{};
    k.v_rel = v + cross(w, k.lever_b) - plane_velocity;
    k.v_normal = dot(k.v_rel, normal);
    k.v_normal_part = normal * k.v_normal;
    k.v_tangent = k.v_rel - k.v_normal_part;
    k.w_rel = w;
    k.mean_spin_normal = T(0.5) * dot(w, normal);
    return k;
}

} // namespace aedem
