#pragma once
// Small programmatic scenes for the tests.
#include "core/bond_factory.hpp"
#include "core/damping.hpp"
#include "core/scene.hpp"

namespace aedem::test {

inline Scene empty_scene(double youngs = 30e9, double restitution = 1.0) {
    Scene s;
    s.material.youngs_modulus = youngs;
    s.material.ks_over_kn = 0.4;
    s.material.friction = 0.5;
    s.material.damping_ratio = damping_ratio_no_tension(restitution);
    return s;
}

inline std::size_t add_sphere(Scene &s, Vec3d x, double r, Motion motion = Motion::free, Vec3d v = {}, Vec3d w = {},
                              double density = 2500.0) {
    ParticleStore &p = s.particles;
    const std::size_t k = p.append();
    p.motion[k] = static_cast<std::uint8_t>(motion);
    p.x[k] = x.x;
    p.y[k] = x.y;
    p.z[k] = x.z;
    p.vx[k] = v.x;
    p.vy[k] = v.y;
    p.vz[k] = v.z;
    p.wx[k] = w.x;
    p.wy[k] = w.y;
    p.wz[k] = w.z;
    p.set_sphere(k, r, density);
    return k;
}

// A block of nx x ny x nz touching spheres of radius r, the centres at odd multiples of r from the origin.
inline void add_block(Scene &s, int nx, int ny, int nz, double r) {
    for (int k = 0; k < nz; ++k)
        for (int i = 0; i < nx; ++i)
            for (int j = 0; j < ny; ++j)
                add_sphere(s, {r + 2 * r * i, r + 2 * r * j, r + 2 * r * k}, r);
}

// Two spheres of radius r along x, A at the origin, B at distance 2r + gap.
inline Scene two_bonded_spheres(double r, Motion a, Motion b, double tensile = 100e6, double shear = 100e6,
                                double gap = 0.0) {
    Scene s = empty_scene();
    add_sphere(s, {0, 0, 0}, r, a);
    add_sphere(s, {2 * r + gap, 0, 0}, r, b);
    add_bond(s, 0, 1, BondRecipe{}, tensile, shear);
    finish_bonds(s);
    return s;
}

// Two touching spheres of radii ra and rb bonded with disk radius lambda min(ra, rb),
// A at the origin and B along the unit vector `axis`; dt 1e-8 s.
inline Scene bonded_pair(double ra, double rb, double lambda, Vec3d axis, Motion a, Motion b, double tensile,
                         double shear) {
    Scene s = empty_scene();
    add_sphere(s, {0, 0, 0}, ra, a);
    add_sphere(s, axis * (ra + rb), rb, b);
    BondRecipe recipe;
    recipe.radius_ratio = lambda;
    add_bond(s, 0, 1, recipe, tensile, shear);
    finish_bonds(s);
    s.dt = 1e-8;
    return s;
}

} // namespace aedem::test
