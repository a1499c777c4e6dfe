// Rolling resistance (laws/rolling_resistance.hpp) against closed forms: the
// elastic moment of unequal spheres, the plastic limit and its loss, the spring
// carried by the pair's rigid spin, and a sphere rolling on a plane, which
// stops where its kinetic energy 7/10 m v^2 is spent by the limit moment
// mu_r r m g over the rolled distance: d = 0.7 v^2 / (mu_r g).
#include "kernels/fast/fast_kernel.hpp"
#include "kernels/reference/reference_kernel.hpp"
#include "laws/rolling_resistance.hpp"
#include "scene_helpers.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <memory>

using namespace aedem;

namespace {

// Spheres of radii 1 mm and 3 mm along x, B spinning about y relative to A.
PairKinematics<double> rolling_pair(Vec3d wa, Vec3d wb) {
    return pair_kinematics(Vec3d{0, 0, 0}, Vec3d{3.999e-3, 0, 0}, Vec3d{}, Vec3d{}, wa, wb, 1e-3, 3e-3);
}

} // namespace

TEST_CASE("rolling law: elastic moment of unequal spheres is -beta ks R_r^2 times the tangential relative rotation") {
    const RollingMaterial m{0.5, 2.0, 0.0};
    const double ks = 4e6, ra = 1e-3, rb = 3e-3, dt = 1e-6;
    const double r_roll = rolling_radius(ra, rb);
    CHECK(r_roll == doctest::Approx(0.75e-3)); // not the mean radius (2 mm) nor the smaller (1 mm)
    const RollingParams<double> p = RollingParams<double>::make(m, ks, r_roll, 1.0);
    CHECK(p.kr == doctest::Approx(2.0 * 4e6 * 0.75e-3 * 0.75e-3));
    // relative spin 10 rad/s about y (rolling) and 7 rad/s about x = n (twist: not resisted here)
    const PairKinematics<double> k = rolling_pair({0, 0, 0}, {7, 10, 0});
    const RollingResult<double> r = rolling_law(k, p, 100.0, Vec3d{}, dt);
    CHECK(!r.at_limit);
    CHECK(r.moment_on_b.x == doctest::Approx(0.0).epsilon(1e-12));
    CHECK(r.moment_on_b.y == doctest::Approx(-p.kr * 10 * dt));
    CHECK(r.moment_on_b.z == doctest::Approx(0.0).epsilon(1e-12));
    CHECK(r.strain_energy == doctest::Approx(0.5 * (p.kr * 10 * dt) * (p.kr * 10 * dt) / p.kr));
    CHECK(r.plastic_loss == 0.0);
}

TEST_CASE("rolling law: the moment is capped at mu_r R_r Fn and the excess is dissipated") {
    const RollingMaterial m{0.2, 1.0, 0.0};
    const double ks = 4e6, fn = 3.0, dt = 1e-6;
    const double r_roll = rolling_radius(1e-3, 3e-3);
    const RollingParams<double> p = RollingParams<double>::make(m, ks, r_roll, 1.0);
    const double cap = 0.2 * r_roll * fn;
    // a spring already at 0.9 of the cap, loaded further by a rotation worth 0.5 of it
    const Vec3d old{0, -0.9 * cap, 0};
    const double w = 0.5 * cap / (p.kr * dt);
    const RollingResult<double> r = rolling_law(rolling_pair({0, 0, 0}, {0, w, 0}), p, fn, old, dt);
    CHECK(r.at_limit);
    CHECK(norm(r.moment_on_b) == doctest::Approx(cap));
    CHECK(r.moment_on_b.y < 0.0);
    CHECK(r.spring.y == doctest::Approx(-cap)); // the history is the capped moment
    CHECK(r.plastic_loss == doctest::Approx(cap * (1.4 * cap - cap) / p.kr));
    // a dashpot acts only while the spring holds
    const RollingParams<double> damped = RollingParams<double>::make({0.2, 1.0, 0.5}, ks, r_roll, 2e-9);
    CHECK(damped.cr == doctest::Approx(2 * 0.5 * std::sqrt(2e-9 * damped.kr)));
    CHECK(rolling_law(rolling_pair({0, 0, 0}, {0, w, 0}), damped, fn, old, dt).viscous_power == 0.0);
    const RollingResult<double> held = rolling_law(rolling_pair({0, 0, 0}, {0, 1.0, 0}), damped, fn, Vec3d{}, dt);
    CHECK(!held.at_limit);
    CHECK(held.viscous_power == doctest::Approx(damped.cr * 1.0));
    CHECK(held.moment_on_b.y == doctest::Approx(-damped.kr * dt - damped.cr));
}

TEST_CASE("rolling law: a pair spinning rigidly about its normal turns the spring and keeps its size") {
    const RollingParams<double> p = RollingParams<double>::make({1.0, 1.0, 0.0}, 4e6, 0.75e-3, 1.0);
    const Vec3d old{0, 2e-4, 0};
    const double spin = 1e4, dt = 1e-6; // both spheres 1e4 rad/s about n = x: no relative rotation
    const RollingResult<double> r = rolling_law(rolling_pair({spin, 0, 0}, {spin, 0, 0}), p, 10.0, old, dt);
    CHECK(norm(r.moment_on_b) == doctest::Approx(2e-4).epsilon(1e-12));
    CHECK(r.moment_on_b.z == doctest::Approx(2e-4 * spin * dt).epsilon(1e-6)); // turned by spin dt about x
}

namespace {

constexpr double g = 9.81, r = 2e-3, v0 = 0.01, mu_r = 0.1;

// A sphere rolling without slip along x on a floor (a platen), resting at its
// weight's overlap.
Scene rolling_sphere(double coefficient) {
    Scene s = test::empty_scene(30e9, 0.5);
    s.material.friction = 1.0;
    s.addon<RollingResistance>() = RollingMaterial{coefficient, 1.0, 0.5};
    s.platens = {Platen{"floor", {0, 0, 0}, {0, 0, 1}, {0, 0, 0}, 1.0, {}, {}, 0.0}};
    const double kn = wall_normal_stiffness(s.material, r);
    test::add_sphere(s, {0, 0, 0}, r, Motion::free, {v0, 0, 0}, {0, v0 / r, 0});
    s.particles.z[0] = r - s.particles.mass[0] * g / kn;
    s.gravity = {0, 0, -g};
    s.dt = 2e-7;
    return s;
}

struct Rolled {
    double distance, speed, rolling_loss, kinetic0;
};

Rolled roll(Kernel &k, Scene &s, int steps) {
    Rolled out{0, 0, 0, 0};
    const ParticleStore &p = s.particles;
    out.kinetic0 = 0.5 * p.mass[0] * v0 * v0 + 0.5 * (0.4 * p.mass[0] * r * r) * (v0 / r) * (v0 / r);
    for (int n = 0; n < steps; ++n) {
        k.step(s, false);
        out.rolling_loss += s.totals.addon_loss[addon_index<RollingResistance>];
    }
    out.distance = p.x[0];
    out.speed = std::abs(p.vx[0]);
    return out;
}

} // namespace

TEST_CASE("rolling resistance: a sphere rolling on a plane stops at d = 0.7 v^2 / (mu_r g), its energy spent by the "
          "limit moment, in both kernels") {
    const double d = 0.7 * v0 * v0 / (mu_r * g); // 71.4 um
    const double t_stop = v0 / (mu_r * g / 1.4); // 14.3 ms at a = mu_r g / 1.4
    const int steps = static_cast<int>(1.5 * t_stop / 2e-7);
    for (bool fast : {false, true}) {
        Scene s = rolling_sphere(mu_r);
        std::unique_ptr<Kernel> k;
        if (fast) {
            fast::FastOptions o;
            o.energy_budget = true;
            k = fast::make_fast_kernel(s, o);
            CHECK(k->name().find("rolling") != std::string::npos);
        } else {
            k = std::make_unique<reference::ReferenceKernel>();
        }
        const Rolled out = roll(*k, s, steps);
        INFO(k->name());
        MESSAGE(k->name() << ": stopped after " << out.distance * 1e6 << " um (closed form " << d * 1e6 << "), speed "
                          << out.speed << " m/s, rolling loss " << out.rolling_loss << " J of " << out.kinetic0
                          << " J");
        CHECK(out.distance == doctest::Approx(d).epsilon(1e-3)); // measured 1.4e-5 off
        CHECK(out.speed < 1e-3 * v0);
        // the ledger's rolling term took the kinetic energy (measured 1.4e-5 above it: the settling's gravity work)
        CHECK(out.rolling_loss == doctest::Approx(out.kinetic0).epsilon(1e-3));
    }
    // without rolling resistance it rolls on at v0
    Scene free = rolling_sphere(0.0);
    reference::ReferenceKernel rk;
    const Rolled on = roll(rk, free, steps);
    CHECK(on.distance == doctest::Approx(v0 * steps * 2e-7).epsilon(0.01));
    CHECK(on.rolling_loss == 0.0);
}
