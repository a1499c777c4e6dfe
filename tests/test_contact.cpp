// Contact law: restitution from a head-on collision, and the Coulomb limit.
#include "core/critical_timestep.hpp"
#include "kernels/reference/reference_kernel.hpp"
#include "scene_helpers.hpp"

#include <doctest/doctest.h>

#include <cmath>

using namespace aedem;

namespace {

double collide(double restitution, bool closed_form) {
    Scene s = test::empty_scene(30e9, restitution);
    if (closed_form) s.material.damping_ratio = damping_ratio_closed_form(restitution);
    const double r = 3.5e-3, v0 = 0.5;
    test::add_sphere(s, {0, 0, 0}, r, Motion::free, {v0, 0, 0});
    test::add_sphere(s, {2 * r + 1e-6, 0, 0}, 0.8 * r, Motion::free, {-v0, 0, 0}); // unequal masses
    finish_bonds(s);
    s.dt = estimate_critical_timestep(s).dt_critical / 200.0;
    reference::ReferenceKernel k;
    bool touched = false;
    for (int n = 0; n < 200000; ++n) {
        k.step(s);
        touched = touched || s.contacts.size() > 0;
        if (touched && s.contacts.size() == 0) break;
    }
    REQUIRE(touched);
    const double after = s.particles.vx[1] - s.particles.vx[0];
    return after / (2 * v0);
}

} // namespace

TEST_CASE("contact: restitution e = 0.5 from a head-on collision (no-tension exact damping)") {
    const double e = collide(0.5, false);
    MESSAGE("measured restitution " << e);
    CHECK(std::abs(e - 0.5) < 0.005);
}

TEST_CASE("contact: restitution across e, and SPEC's closed form under no tension") {
    for (double target : {0.2, 0.3, 0.7, 0.9}) {
        const double e = collide(target, false);
        CHECK(std::abs(e - target) < 0.01 * target);
    }
    // The closed form assumes a dashpot that may pull; with the compression-only
    // normal force it gives a livelier bounce, which is why it is not the default.
    const double e_closed = collide(0.5, true);
    MESSAGE("closed-form damping ratio measures e = " << e_closed);
    CHECK(std::abs(e_closed - restitution_no_tension(damping_ratio_closed_form(0.5))) < 0.005);
}

TEST_CASE("contact: tangential spring loads at ks and slides at mu Fn") {
    Scene s = test::empty_scene(30e9, 1.0);
    const double r = 3.5e-3, overlap = 1e-6, v = 0.1;
    test::add_sphere(s, {0, 0, 0}, r, Motion::fixed);
    test::add_sphere(s, {2 * r - overlap, 0, 0}, r, Motion::driven, {0, v, 0});
    finish_bonds(s);
    s.dt = 1e-8;
    s.material.friction = 0.5;
    const double kn = contact_normal_stiffness(30e9, r, r), ks = 0.4 * kn;
    reference::ReferenceKernel k;
    bool slid = false;
    double max_ratio = 0.0;
    for (int n = 1; n <= 5000; ++n) {
        k.step(s);
        const Vec3d d = s.particles.position(1) - s.particles.velocity(1) * s.dt; // where the force was computed
        const Vec3d normal = d * (1.0 / norm(d));
        const Vec3d f{s.particles.fx[1], s.particles.fy[1], s.particles.fz[1]};
        const double fn = dot(f, normal);
        const double ft = norm(f - normal * fn);
        max_ratio = std::max(max_ratio, ft / (0.5 * std::abs(fn)));
        if (!slid && n == 10) CHECK(std::abs(ft - ks * v * n * s.dt) < 1e-6 * ft + 1e-9 * kn * overlap);
        slid = slid || ft >= 0.5 * fn * (1 - 1e-12);
    }
    CHECK(slid);
    CHECK(max_ratio <= 1.0 + 1e-9);
    CHECK(max_ratio >= 1.0 - 1e-9);
}
