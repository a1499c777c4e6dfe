// An undamped elastic bonded cluster: energy and momentum drift, Newton's
// third law for forces and torques.
#include "core/critical_timestep.hpp"
#include "core/random.hpp"
#include "core/specimen_generator.hpp"
#include "kernels/reference/reference_kernel.hpp"
#include "scene_helpers.hpp"
#include "sim/measurements.hpp"

#include <doctest/doctest.h>

#include <cmath>

using namespace aedem;

namespace {

Scene elastic_cluster() {
    GeneratorSettings g;
    g.box = {0.03, 0.03, 0.03};
    g.count = 70;
    g.seed = 5;
    GeneratedSpecimen spec = generate_specimen(g);
    Scene s = test::empty_scene(30e9, 1.0); // restitution 1: no dashpots
    s.material.friction = 0.0;
    Random rng(9);
    for (std::size_t i = 0; i < spec.x.size(); ++i)
        test::add_sphere(s, {spec.x[i], spec.y[i], spec.z[i]}, spec.radius[i], Motion::free,
                         {rng.uniform(-1e-3, 1e-3), rng.uniform(-1e-3, 1e-3), rng.uniform(-1e-3, 1e-3)},
                         {rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)});
    BondRecipe strong;
    strong.tensile_mean = strong.shear_mean = 1e15;
    strong.tensile_sd = strong.shear_sd = 0.0;
    bond_pairs(s, spec.contacts, strong, rng);
    finish_bonds(s);
    s.dt = 0.2 * estimate_critical_timestep(s).dt_critical;
    return s;
}

} // namespace

TEST_CASE("elastic cluster: total force and torque vanish to round-off") {
    Scene s = elastic_cluster();
    REQUIRE(s.bonds.size() > 100);
    reference::ReferenceKernel k;
    for (int n = 0; n < 200; ++n)
        k.step(s);
    k.compute_forces(s);
    Vec3d force{}, torque{};
    double scale = 0.0;
    for (std::size_t i = 0; i < s.particles.size(); ++i) {
        const Vec3d f{s.particles.fx[i], s.particles.fy[i], s.particles.fz[i]};
        force += f;
        torque += cross(s.particles.position(i), f) + Vec3d{s.particles.tx[i], s.particles.ty[i], s.particles.tz[i]};
        scale = std::max(scale, norm(f));
    }
    MESSAGE("|sum F| = " << norm(force) << " N, |sum torque| = " << norm(torque) << " N m, max |F| = " << scale);
    CHECK(norm(force) < 1e-12 * scale * s.particles.size());
    CHECK(norm(torque) < 1e-12 * scale * 0.03 * s.particles.size());
}

TEST_CASE("elastic cluster: energy and momentum drift over 20000 undamped steps") {
    Scene s = elastic_cluster();
    reference::ReferenceKernel k;
    const Momentum m0 = total_momentum(s.particles);
    double e0 = 0.0, emin = 1e300, emax = 0.0;
    for (int n = 0; n < 20000; ++n) {
        const StepReport r = k.step(s);
        const double e = r.motion.kinetic_energy + s.totals.bond_strain_energy + s.totals.contact_strain_energy;
        if (n == 0)
            e0 = e;
        emin = std::min(emin, e);
        emax = std::max(emax, e);
    }
    const Momentum m1 = total_momentum(s.particles);
    double p_scale = 0.0;
    for (std::size_t i = 0; i < s.particles.size(); ++i)
        p_scale += s.particles.mass[i] * 1e-3;
    const double drift = (emax - emin) / e0;
    MESSAGE("energy band (max - min) / E0 = "
            << drift << ", E0 = " << e0 << " J; |dP| = " << norm(m1.linear - m0.linear)
            << " kg m/s; |dL| = " << norm(m1.angular - m0.angular) << " kg m^2/s; breaks " << s.breaks.size());
    CHECK(s.breaks.size() == 0);
    CHECK(drift < 1e-2);
    CHECK(norm(m1.linear - m0.linear) < 1e-12 * p_scale);
    CHECK(norm(m1.angular - m0.angular) < 1e-6 * p_scale * 0.03);
}
