#pragma once
#include "core/inline.hpp"
// Geometry and relative motion of two spheres at their contact (or bond) point.
#include "core/vec3.hpp"

namespace aedem {

template <class T> struct PairKinematics {
    Vec3<T> normal;   // unit vector from A to B
    T distance;       // centre distance
    T overlap;        // rA + rB - distance (negative: gap)
    Vec3<T> lever_a;  // contact point minus centre of A
    Vec3<T> lever_b;  // contact point minus centre of B
    Vec3<T> v_rel;    // velocity of B's contact point relative to A's
    Vec3<T> v_normal_part; // normal part of v_rel
    Vec3<T> v_tangent;     // tangential part of v_rel
    T v_normal;            // v_rel . n, positive when separating
    Vec3<T> w_rel;         // wB - wA
    T mean_spin_normal;    // (wA + wB)/2 . n, rigid spin of the pair about n
};

// The contact point sits in the middle of the overlap (or gap), so each lever
// is its radius minus half the overlap.
template <class T>
AEDEM_INLINE PairKinematics<T> pair_kinematics(const Vec3<T> &xa, const Vec3<T> &xb,
                                         const Vec3<T> &va, const Vec3<T> &vb,
                                         const Vec3<T> &wa, const Vec3<T> &wb, T ra, T rb) {
    PairKinematics<T> k;
    const Vec3<T> d = xb - xa;
    k.distance = norm(d);
    k.normal = d * (T(1) / k.distance);
    k.overlap = ra + rb - k.distance;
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

// Carries a tangential vector (shear spring, bending moment) into the new
// contact plane: drop its normal part, keep its length, then turn it with the
// pair's rigid spin about n. The spin angle per step is ~1e-6 rad, so the
// second-order rotation is exact to round-off and avoids sin/cos in the loop.
template <class T>
AEDEM_INLINE Vec3<T> rotate_into_plane(const Vec3<T> &s, const Vec3<T> &n, T spin_angle) {
    const T len2 = norm2(s);
    Vec3<T> p = s - n * dot(s, n);
    const T plen2 = norm2(p);
    p *= plen2 > T(0) ? std::sqrt(len2 / plen2) : T(0); // p is zero when plen2 is
    const T c = T(1) - T(0.5) * spin_angle * spin_angle;
    return p * c + cross(n, p) * spin_angle;
}

} // namespace aedem

namespace aedem {

// A sphere (as B) against a plane (as A) whose unit normal points towards the
// sphere; the plane moves rigidly with `plane_velocity` and does not spin.
template <class T>
AEDEM_INLINE PairKinematics<T> wall_kinematics(const Vec3<T> &normal, T gap_to_centre,
                                         const Vec3<T> &plane_velocity, const Vec3<T> &v,
                                         const Vec3<T> &w, T r) {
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
