#pragma once
// The material the pair laws are made of, and the one place each spring's
// stiffness is derived from it (model.md §3 and §4). The kernels, the
// critical time step, the bond factory and the output all ask here.
#include "core/inline.hpp"

#include <algorithm>
#include <numbers>

namespace aedem {

struct MaterialParams {
    double youngs_modulus = 30e9; // E0 (Pa)
    double ks_over_kn = 0.4;
    double friction = 0.5;        // particle-particle
    double damping_ratio = 0.0;   // zeta of the contact dashpots
};

// Contact normal stiffness kn = pi Dp E0 / 4 with Dp = rA + rB (model.md §3).
AEDEM_INLINE double contact_normal_stiffness(const MaterialParams &m, double ra, double rb) {
    return std::numbers::pi * (ra + rb) * m.youngs_modulus / 4.0;
}

// A sphere on a rigid platen: Dp = 2r (model.md §3).
AEDEM_INLINE double wall_normal_stiffness(const MaterialParams &m, double r) {
    return contact_normal_stiffness(m, r, r);
}

// Cross-section of the bond disk of radius R (model.md §4).
template <class T> AEDEM_INLINE T disk_area(T radius) { return std::numbers::pi_v<T> * radius * radius; }
template <class T> AEDEM_INLINE T disk_bending_inertia(T radius) {
    return std::numbers::pi_v<T> * radius * radius * radius * radius / T(4);
}
template <class T> AEDEM_INLINE T disk_polar_inertia(T radius) { return T(2) * disk_bending_inertia(radius); }

// The springs of a parallel bond between spheres of radii ra and rb
// (model.md §4): disk radius R = lambda min(ra, rb), Kn = E0 A / L with
// L = ra + rb, Ks = ks/kn Kn, twisting Ks J / A, bending Kn I / A.
struct BondStiffness {
    double disk_radius;
    double kn, ks;          // N/m
    double k_twist, k_bend; // N m / rad
};

AEDEM_INLINE BondStiffness bond_stiffness(const MaterialParams &m, double radius_ratio, double ra, double rb) {
    BondStiffness b;
    b.disk_radius = radius_ratio * std::min(ra, rb);
    const double area = disk_area(b.disk_radius), I = disk_bending_inertia(b.disk_radius);
    const double J = 2.0 * I;
    const double length = ra + rb;
    b.kn = m.youngs_modulus * area / length;
    b.ks = m.ks_over_kn * b.kn;
    b.k_twist = b.ks * J / area;
    b.k_bend = b.kn * I / area;
    return b;
}

} // namespace aedem
