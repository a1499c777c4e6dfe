// Twisting resistance (laws/twisting_resistance.hpp) against closed forms: the
// elastic moment of unequal spheres along the normal, the plastic limit and its
// loss, the dashpot, the spring carried as the normal turns, and a sphere
// spinning about the vertical on a floor, which stops after
// t = I w0 / (mu_t r m g) (I = 2/5 m r^2), its spin energy taken by the limit.
#include "kernels/fast/fast_kernel.hpp"
#include "kernels/reference/reference_kernel.hpp"
#include "laws/contact_addons.hpp"
#include "scene_helpers.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <memory>

using namespace aedem;

namespace {

// Spheres of radii 1 mm and 3 mm along x (n = x).
PairKinematics<double> twisting_pair(Vec3d wa, Vec3d wb) {
    return pair_kinematics(Vec3d{0, 0, 0}, Vec3d{3.999e-3, 0, 0}, Vec3d{}, Vec3d{}, wa, wb, 1e-3, 3e-3);
}

AddOnPair<double> unequal_pair(double ks, double fn) {
    return {ks, fn, 1e-3, 3e-3, 2.0e-5, 5.4e-4};
}

} // namespace

TEST_CASE("twisting law: elastic moment of unequal spheres is -beta ks R_r^2 times the relative spin about n") {
    const TwistingMaterial m{0.5, 2.0, 0.0};
    const double ks = 4e6, dt = 1e-6;
    const double kt = 2.0 * ks * 0.75e-3 * 0.75e-3; // R_r = rA rB / (rA + rB), not the mean or the smaller radius
    // relative spin 7 rad/s about n = x (twist) and 10 rad/s about y (rolling: not resisted here)
    const PairKinematics<double> k = twisting_pair({1, 0, 0}, {8, 10, 0});
    AddOnResult<double> r = TwistingResistance::pair(m, k, unequal_pair(ks, 100.0), Vec3d{}, dt);
    CHECK(r.moment_on_b.x == doctest::Approx(-kt * 7 * dt));
    CHECK(r.moment_on_b.y == 0.0);
    CHECK(r.moment_on_b.z == 0.0);
    CHECK(r.history.x == doctest::Approx(-kt * 7 * dt));
    CHECK(r.strain_energy == doctest::Approx(0.5 * (kt * 7 * dt) * (kt * 7 * dt) / kt));
    CHECK(r.loss == 0.0);
    // ten more steps: the spring grows linearly while below its limit mu_t R_r Fn = 0.5 * 0.75e-3 * 100
    for (int n = 0; n < 10; ++n)
        r = TwistingResistance::pair(m, k, unequal_pair(ks, 100.0), r.history, dt);
    CHECK(r.moment_on_b.x == doctest::Approx(-kt * 7 * 11 * dt));
    // the critical step sees it as a twisting spring
    const AddOnStiffness s = TwistingResistance::stiffness(m, ks, 0.75e-3);
    CHECK(s.twist == doctest::Approx(kt));
    CHECK(s.bend == 0.0);
}

TEST_CASE("twisting law: at the limit the moment is mu_t R_r Fn and the excess is dissipated") {
    const TwistingMaterial m{0.2, 1.0, 0.3}; // the dashpot switches off at the limit
    const double ks = 4e6, fn = 50.0, dt = 1e-6, r_roll = 0.75e-3;
    const double kt = ks * r_roll * r_roll, cap = 0.2 * r_roll * fn;
    const Vec3d old{-0.9 * cap, 0, 0};    // already 90 % loaded against +x spin of B
    const double w = 3 * cap / (kt * dt); // a spin that would load 3 caps in one step
    const PairKinematics<double> k = twisting_pair({0, 0, 0}, {w, 0, 0});
    const AddOnResult<double> r = TwistingResistance::pair(m, k, unequal_pair(ks, fn), old, dt);
    const double trial = -0.9 * cap - kt * w * dt;
    CHECK(r.moment_on_b.x == doctest::Approx(-cap));
    CHECK(r.history.x == doctest::Approx(-cap));
    CHECK(r.loss == doctest::Approx(cap * (std::abs(trial) - cap) / kt));
    CHECK(r.strain_energy == doctest::Approx(0.5 * cap * cap / kt));
}

TEST_CASE("twisting law: the dashpot is 2 zeta sqrt(I_t kt) with I_t of the spheres about their centres") {
    const TwistingMaterial m{1.0, 1.0, 0.4};
    const double ks = 4e6, dt = 1e-6, r_roll = 0.75e-3, w = 5.0;
    const AddOnPair<double> c = unequal_pair(ks, 100.0);
    const double ia = 0.4 * c.mass_a * c.ra * c.ra, ib = 0.4 * c.mass_b * c.rb * c.rb;
    const double kt = ks * r_roll * r_roll, ct = 2 * 0.4 * std::sqrt(ia * ib / (ia + ib) * kt);
    const AddOnResult<double> r = TwistingResistance::pair(m, twisting_pair({0, 0, 0}, {w, 0, 0}), c, Vec3d{}, dt);
    CHECK(r.moment_on_b.x == doctest::Approx(-kt * w * dt - ct * w));
    CHECK(r.history.x == doctest::Approx(-kt * w * dt)); // the dashpot keeps no history
    CHECK(r.loss == doctest::Approx(ct * w * w * dt));
}

TEST_CASE("twisting law: the spring follows the turning normal with its size, and flips with the pair's ends") {
    const TwistingMaterial m{1.0, 1.0, 0.0};
    const double ks = 4e6, dt = 1e-6;
    // the pair's normal is now x; the spring was along a normal 0.1 rad away, on its negative side
    const Vec3d old{-2e-4 * std::cos(0.1), -2e-4 * std::sin(0.1), 0};
    const AddOnResult<double> r =
        TwistingResistance::pair(m, twisting_pair({3, 0, 0}, {3, 0, 0}), unequal_pair(ks, 10.0), old, dt);
    CHECK(r.history.x == doctest::Approx(-2e-4).epsilon(1e-12)); // carried, not projected (that gives cos 0.1 of it)
    CHECK(r.history.y == 0.0);
    // the same contact seen from the other sphere: every column flips sign, so does the moment on its B
    const PairKinematics<double> swapped = pair_kinematics(Vec3d{3.999e-3, 0, 0}, Vec3d{0, 0, 0}, Vec3d{}, Vec3d{},
                                                           Vec3d{3, 0, 0}, Vec3d{3, 0, 0}, 3e-3, 1e-3);
    const AddOnPair<double> c = unequal_pair(ks, 10.0);
    const AddOnResult<double> q =
        TwistingResistance::pair(m, swapped, {c.ks, c.fn, c.rb, c.ra, c.mass_b, c.mass_a}, old * -1.0, dt);
    CHECK(q.history.x == doctest::Approx(-r.history.x).epsilon(1e-12));
}

namespace {

constexpr double g = 9.81, radius = 2e-3, w0 = 20.0, mu_t = 0.1;

// A sphere spinning about the vertical on a floor (a platen), resting at its weight's overlap.
Scene spinning_sphere(double coefficient) {
    Scene s = test::empty_scene(30e9, 0.5);
    s.material.friction = 1.0;
    s.addon<TwistingResistance>() = TwistingMaterial{coefficient, 1.0, 0.5};
    s.platens = {Platen{"floor", {0, 0, 0}, {0, 0, 1}, {0, 0, 0}, 1.0, {}, {}, 0.0}};
    const double kn = wall_normal_stiffness(s.material, radius);
    test::add_sphere(s, {0, 0, 0}, radius, Motion::free, {0, 0, 0}, {0, 0, w0});
    s.particles.z[0] = radius - s.particles.mass[0] * g / kn;
    s.gravity = {0, 0, -g};
    s.dt = 2e-7;
    return s;
}

} // namespace

TEST_CASE("twisting resistance: a sphere spinning on a floor stops at t = I w0 / (mu_t r m g), its spin energy taken "
          "by the limit, in both kernels") {
    Scene probe = spinning_sphere(mu_t);
    const double mass = probe.particles.mass[0], inertia = 0.4 * mass * radius * radius;
    const double t_stop = inertia * w0 / (mu_t * radius * mass * g); // 16.3 ms
    const double kinetic0 = 0.5 * inertia * w0 * w0;
    const int steps = static_cast<int>(1.5 * t_stop / 2e-7);
    for (bool fast : {false, true}) {
        Scene s = spinning_sphere(mu_t);
        std::unique_ptr<Kernel> k;
        if (fast) {
            fast::FastOptions o;
            o.energy_budget = true;
            k = fast::make_fast_kernel(s, o);
            CHECK(k->name().find("twisting,") != std::string::npos);
            CHECK(k->name().find("rolling,") == std::string::npos);
        } else {
            k = std::make_unique<reference::ReferenceKernel>();
        }
        double loss = 0.0, stopped_at = -1.0;
        for (int n = 0; n < steps; ++n) {
            k->step(s, false);
            loss += s.totals.addon_loss[addon_index<TwistingResistance>];
            if (stopped_at < 0 && std::abs(s.particles.wz[0]) < 1e-3 * w0)
                stopped_at = s.time;
        }
        INFO(k->name());
        MESSAGE(k->name() << ": stopped after " << stopped_at * 1e3 << " ms (closed form " << t_stop * 1e3
                          << "), twisting loss " << loss << " J of " << kinetic0 << " J");
        CHECK(stopped_at == doctest::Approx(t_stop).epsilon(2e-3));
        CHECK(std::abs(s.particles.wz[0]) < 1e-3 * w0); // and stays stopped: the spring holds it
        CHECK(loss == doctest::Approx(kinetic0).epsilon(1e-3));
    }
    // without twisting resistance it spins on (the Coulomb contact exerts no moment about the normal)
    Scene free = spinning_sphere(0.0);
    reference::ReferenceKernel rk;
    for (int n = 0; n < steps; ++n)
        rk.step(free, false);
    CHECK(free.particles.wz[0] == doctest::Approx(w0).epsilon(1e-9));
}
