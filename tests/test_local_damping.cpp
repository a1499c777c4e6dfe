// Local damping against the closed form of one sphere thrown up under
// gravity: while it rises, F v < 0 and the force is strengthened to
// (1 + alpha) m g; while it falls, weakened to (1 - alpha) m g.
//   v_n = v0 - n (1 + alpha) g dt
//   z_n = z0 + n v0 dt - (1 + alpha) g dt^2 n (n + 1) / 2
//   loss after n steps = alpha m g dt (n v0 - (1 + alpha) g dt n^2 / 2)
// (the loss of step k is alpha m g dt times the mean of v_{k-1} and v_k).
#include "kernels/fast/fast_kernel.hpp"
#include "kernels/reference/reference_kernel.hpp"
#include "scene_helpers.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <memory>

using namespace aedem;

namespace {

constexpr double g = 9.81, alpha = 0.3, v0 = 0.37, z0 = 0.01, dt = 1e-4, r = 2e-3;

Scene thrown_sphere() {
    Scene s = test::empty_scene();
    test::add_sphere(s, {0, 0, z0}, r, Motion::free, {0, 0, v0});
    s.gravity = {0, 0, -g};
    s.local_damping = alpha;
    s.dt = dt;
    return s;
}

void check_flight(Scene &s, Kernel &k) {
    const double m = s.particles.mass[0];
    const int rising = static_cast<int>(std::floor(v0 / ((1 + alpha) * g * dt))); // steps with v > 0 before them
    REQUIRE(rising > 50);
    double loss = 0.0;
    for (int n = 1; n <= rising; ++n) {
        k.step(s, false);
        loss += s.totals.viscous_loss;
    }
    const double n = rising;
    CHECK(s.particles.vz[0] == doctest::Approx(v0 - n * (1 + alpha) * g * dt).epsilon(1e-12));
    CHECK(s.particles.z[0] ==
          doctest::Approx(z0 + n * v0 * dt - (1 + alpha) * g * dt * dt * n * (n + 1) / 2).epsilon(1e-12));
    CHECK(loss == doctest::Approx(alpha * m * g * dt * (n * v0 - (1 + alpha) * g * dt * n * n / 2)).epsilon(1e-10));
    // past the apex the pull is weakened: the sphere falls at (1 - alpha) g
    k.step(s, false); // the step across the apex (v changes sign within it)
    for (int q = 0; q < 20; ++q) {
        const double before = s.particles.vz[0];
        REQUIRE(before < 0.0);
        k.step(s, false);
        CHECK(s.particles.vz[0] - before == doctest::Approx(-(1 - alpha) * g * dt).epsilon(1e-9));
        CHECK(s.totals.viscous_loss > 0.0); // damping takes energy while falling too
    }
    // the horizontal components, without force, are not touched
    CHECK(s.particles.vx[0] == 0.0);
    CHECK(s.particles.x[0] == 0.0);
}

} // namespace

TEST_CASE("local damping: a sphere thrown up follows the closed form, in both kernels") {
    SUBCASE("reference") {
        Scene s = thrown_sphere();
        reference::ReferenceKernel k;
        check_flight(s, k);
    }
    SUBCASE("fast, energy budget") {
        Scene s = thrown_sphere();
        fast::FastOptions o;
        o.energy_budget = true;
        std::unique_ptr<Kernel> k = fast::make_fast_kernel(s, o);
        check_flight(s, *k);
    }
}

TEST_CASE("local damping 0 leaves the free flight exact") {
    Scene s = thrown_sphere();
    s.local_damping = 0.0;
    reference::ReferenceKernel k;
    for (int n = 0; n < 100; ++n)
        k.step(s, false);
    CHECK(s.particles.vz[0] == doctest::Approx(v0 - 100 * g * dt).epsilon(1e-12));
    CHECK(s.totals.viscous_loss == 0.0);
}

TEST_CASE("local damping acts on torques too: a bond's twisting moment brakes the spin 1 + alpha times harder") {
    Scene s = test::two_bonded_spheres(r, Motion::fixed, Motion::free);
    s.dt = 1e-8;
    s.particles.wx[1] = 1.0;
    Scene undamped = s;
    s.local_damping = alpha;
    reference::ReferenceKernel k, k0;
    for (int n = 0; n < 3; ++n) {
        k.step(s, false);
        k0.step(undamped, false);
    }
    const double brake = s.particles.wx[1] - 1.0, brake0 = undamped.particles.wx[1] - 1.0;
    REQUIRE(brake0 < 0.0);
    // (the braked spin feeds back into the next moment at order k_twist dt^2 / I, ~1e-7 here)
    CHECK(brake == doctest::Approx((1 + alpha) * brake0).epsilon(1e-5));
    CHECK(s.totals.viscous_loss > 0.0);
    CHECK(undamped.totals.viscous_loss == 0.0);
}
