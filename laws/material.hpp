#pragma once
// The material the pair laws are made of, and the one place each spring's
// stiffness is derived from it (model.md §3 and §4). The kernels, the
// critical time step, the bond factory and the output all ask here.
#include "core/inline.hpp"

#include <algorithm>
#include <cstdint>
#include <numbers>

namespace aedem {

// How E0 becomes a pair's normal stiffness (model.md §3, §4, §8). The paper
// calls pi D E0 / 4 the *particle* stiffness: that is a bar of the sphere's
// diameter D and cross-section pi D^2 / 4.
enum class StiffnessReading : std::uint8_t {
    pair,   // one spring for the pair: contact pi (rA + rB) E0 / 4, bond E0 A / (rA + rB)
    series, // one per sphere, in series: contact (pi E0 / 4) DA DB / (DA + DB), bond E0 A / (DA + DB)
};

struct MaterialParams {
    double youngs_modulus = 30e9; // E0 (Pa)
    double ks_over_kn = 0.4;
    double friction = 0.5; // particle-particle
    // The faces of a broken bond (Yade JCFpm's residual friction); acts only on
    // the pairs the scene keeps as faces (BondedRest::face_key), none unless
    // the case gives it.
    double residual_friction = 0.5;
    double damping_ratio = 0.0; // zeta of the contact dashpots
    StiffnessReading contact_reading = StiffnessReading::pair;
    StiffnessReading bond_reading = StiffnessReading::pair;
};

// Contact normal stiffness (model.md §3): pi (rA + rB) E0 / 4 for the pair
// reading; the two spheres' springs pi D E0 / 4 in series for the series
// reading, (pi E0 / 2) rA rB / (rA + rB), half the pair value for equal spheres.
AEDEM_INLINE double contact_normal_stiffness(const MaterialParams &m, double ra, double rb) {
    const double pair = std::numbers::pi * (ra + rb) * m.youngs_modulus / 4.0;
    const double series = std::numbers::pi * m.youngs_modulus / 2.0 * (ra * rb / (ra + rb));
    return m.contact_reading == StiffnessReading::series ? series : pair;
}

// A sphere on a rigid platen: the sphere's own spring pi D E0 / 4 with
// D = 2r, in either reading (the platen adds no compliance).
AEDEM_INLINE double wall_normal_stiffness(const MaterialParams &m, double r) {
    return std::numbers::pi * (r + r) * m.youngs_modulus / 4.0;
}

// Cross-section of the bond disk of radius R (model.md §4).
template <class T> AEDEM_INLINE T disk_area(T radius) {
    return std::numbers::pi_v<T> * radius * radius;
}
template <class T> AEDEM_INLINE T disk_bending_inertia(T radius) {
    return std::numbers::pi_v<T> * radius * radius * radius * radius / T(4);
}
template <class T> AEDEM_INLINE T disk_polar_inertia(T radius) {
    return T(2) * disk_bending_inertia(radius);
}

// The springs of a parallel bond between spheres of radii ra and rb
// (model.md §4): disk radius R = lambda min(ra, rb), Kn = E0 A / L with
// L = ra + rb (pair reading) or 2 (ra + rb) (series: each sphere a bar of
// its diameter), Ks = ks/kn Kn, twisting Ks J / A, bending Kn I / A.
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
    // the bar's length: the centre distance, or both diameters in series
    const double length = m.bond_reading == StiffnessReading::series ? 2.0 * (ra + rb) : ra + rb;
    b.kn = m.youngs_modulus * area / length;
    b.ks = m.ks_over_kn * b.kn;
    b.k_twist = b.ks * J / area;
    b.k_bend = b.kn * I / area;
    return b;
}

} // namespace aedem
