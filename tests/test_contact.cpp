// Contact law: restitution from a head-on collision, and the Coulomb limit.
#include "core/critical_timestep.hpp"
#include "kernels/reference/reference_kernel.hpp"
#include "scene_helpers.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <numbers>

using namespace aedem;

namespace {

double collide(double restitution, bool closed_form) {
    Scene s = test::empty_scene(30e9, restitution);
    if (closed_form)
        s.material.damping_ratio = damping_ratio_closed_form(restitution);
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
        if (touched && s.contacts.size() == 0)
            break;
    }
    REQUIRE(touched);
    const double after = s.particles.vx[1] - s.particles.vx[0];
    return after / (2 * v0);
}

// The no-tension contact on its own, independently of the engine's closed
// form: x'' = -x - 2 zeta x' (omega = 1) from x = 0, x' = 1, integrated by RK4
// until the clamped force x + 2 zeta x' reaches zero; then the spheres fly
// apart at the speed they have, so the restitution is -x' there.
double restitution_by_integration(double zeta) {
    const auto accel = [zeta](double x, double v) { return -x - 2.0 * zeta * v; };
    double x = 0.0, v = 1.0;
    const double h = 1e-5;
    for (int n = 0; n < 10000000; ++n) {
        const double k1x = v, k1v = accel(x, v);
        const double k2x = v + 0.5 * h * k1v, k2v = accel(x + 0.5 * h * k1x, v + 0.5 * h * k1v);
        const double k3x = v + 0.5 * h * k2v, k3v = accel(x + 0.5 * h * k2x, v + 0.5 * h * k2v);
        const double k4x = v + h * k3v, k4v = accel(x + h * k3x, v + h * k3v);
        const double xn = x + h / 6.0 * (k1x + 2 * k2x + 2 * k3x + k4x);
        const double vn = v + h / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v);
        const double f0 = x + 2.0 * zeta * v, f1 = xn + 2.0 * zeta * vn;
        if (n > 0 && f1 <= 0.0)
            return -(v + (vn - v) * f0 / (f0 - f1)); // linear to the crossing
        x = xn;
        v = vn;
    }
    return 0.0;
}

} // namespace

TEST_CASE("contact: restitution e = 0.5 from a head-on collision (no-tension exact damping)") {
    const double e = collide(0.5, false);
    MESSAGE("measured restitution " << e);
    CHECK(std::abs(e - 0.5) < 0.005);
}

TEST_CASE("contact: restitution across e, and the closed-form damping ratio under no tension") {
    for (double target : {0.2, 0.3, 0.7, 0.9}) {
        const double e = collide(target, false);
        CHECK(std::abs(e - target) < 0.01 * target);
    }
    // The closed form assumes a dashpot that may pull; with the compression-only
    // normal force it gives a livelier bounce, which is why it is not the default.
    const double e_closed = collide(0.5, true);
    MESSAGE("closed-form damping ratio measures e = " << e_closed);
    const double e_expected = restitution_by_integration(damping_ratio_closed_form(0.5));
    MESSAGE("the no-tension oscillator integrated on its own gives e = " << e_expected);
    CHECK(e_expected > 0.55); // livelier than the 0.5 the closed form is for
    CHECK(std::abs(e_closed - e_expected) < 0.005);
}

TEST_CASE("contact: tangential spring loads at ks and slides at mu Fn") {
    Scene s = test::empty_scene(30e9, 1.0);
    const double r = 3.5e-3, overlap = 1e-6, v = 0.1;
    test::add_sphere(s, {0, 0, 0}, r, Motion::fixed);
    test::add_sphere(s, {2 * r - overlap, 0, 0}, r, Motion::driven, {0, v, 0});
    finish_bonds(s);
    s.dt = 1e-8;
    s.material.friction = 0.5;
    const double kn = std::numbers::pi * 2.0 * r * 30e9 / 4.0, ks = 0.4 * kn;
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
        if (!slid && n == 10)
            CHECK(std::abs(ft - ks * v * n * s.dt) < 1e-6 * ft + 1e-9 * kn * overlap);
        slid = slid || ft >= 0.5 * fn * (1 - 1e-12);
    }
    CHECK(slid);
    CHECK(max_ratio <= 1.0 + 1e-9);
    CHECK(max_ratio >= 1.0 - 1e-9);
}

TEST_CASE(
    "contact stiffness readings, unequal spheres: pair pi (rA + rB) E0 / 4, series (pi E0 / 4) DA DB / (DA + DB)") {
    const double ra = 3.0e-3, rb = 4.5e-3, overlap = 1e-6, E0 = 30e9;
    const double pair = std::numbers::pi * (ra + rb) * E0 / 4.0;
    const double da = 2 * ra, db = 2 * rb, series = std::numbers::pi * E0 / 4.0 * da * db / (da + db);
    CHECK(series < 0.6 * pair); // the readings are far apart here (for equal spheres: exactly half)
    for (const StiffnessReading reading : {StiffnessReading::pair, StiffnessReading::series}) {
        Scene s = test::empty_scene(E0, 1.0);
        s.material.contact_reading = reading;
        test::add_sphere(s, {0, 0, 0}, ra, Motion::fixed);
        test::add_sphere(s, {ra + rb - overlap, 0, 0}, rb, Motion::fixed);
        // and a sphere on a platen: its own spring pi D E0 / 4 in either reading
        test::add_sphere(s, {0.1, 0, rb - overlap}, rb, Motion::fixed);
        s.platens = {Platen{"bottom", {0, 0, 0}, {0, 0, 1}, {0, 0, 0}, 0.0, {}, {}, 0.0}};
        finish_bonds(s);
        s.dt = 1e-9;
        reference::ReferenceKernel k;
        k.compute_forces(s);
        const double expected = reading == StiffnessReading::series ? series : pair;
        CHECK(std::abs(s.particles.fx[1] - expected * overlap) < 1e-9 * expected * overlap);
        const double wall = std::numbers::pi * db * E0 / 4.0;
        CHECK(std::abs(s.particles.fz[2] - wall * overlap) < 1e-9 * wall * overlap);
    }
}
