// Critical time step: the estimate against the stability limit found by
// running, and the run driver's refusal and instability stop.
#include "core/critical_timestep.hpp"
#include "kernels/reference/reference_kernel.hpp"
#include "scene_helpers.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <numbers>

using namespace aedem;

namespace {

// A small bonded cluster whose contacts are all closed (slight overlaps), so
// the linearisation behind the estimate holds exactly.
Scene pressed_pair_chain(double overlap) {
    Scene s = test::empty_scene(30e9, 1.0);
    const double r = 3.5e-3;
    double x = 0.0;
    for (int k = 0; k < 4; ++k) {
        const double rk = r * (1 - 0.1 * k);
        if (k > 0)
            x += s.particles.radius[k - 1] + rk - overlap;
        test::add_sphere(s, {x, 0.0, 0.0}, rk);
    }
    for (std::uint32_t k = 0; k + 1 < 4; ++k) {
        add_bond(s, k, k + 1, BondRecipe{}, 1e15, 1e15);
        // pre-tension the bond so it balances the contact's push: static equilibrium
        const double kn = std::numbers::pi * (s.particles.radius[k] + s.particles.radius[k + 1]) * 30e9 / 4.0;
        s.bonds.rest_distance[k] -= kn * overlap / s.bonds.kn[k];
    }
    finish_bonds(s);
    return s;
}

// Runs with tiny random velocities; true if the motion stays bounded.
bool stable(Scene s, double dt, int steps) {
    s.dt = dt;
    Random rng(3);
    for (std::size_t i = 0; i < s.particles.size(); ++i) {
        // every degree of freedom: a mode that starts at exactly zero stays there
        for (auto *v : {&s.particles.vx, &s.particles.vy, &s.particles.vz})
            (*v)[i] = rng.uniform(-1e-7, 1e-7);
        for (auto *w : {&s.particles.wx, &s.particles.wy, &s.particles.wz})
            (*w)[i] = rng.uniform(-1e-4, 1e-4);
    }
    reference::ReferenceKernel k;
    for (int n = 0; n < steps; ++n) {
        const StepReport r = k.step(s);
        if (!r.motion.finite || r.motion.max_step_over_radius > 1e-6)
            return false; // ~1e4 x the start
    }
    return true;
}

} // namespace

TEST_CASE("critical dt: the estimate sits at the true stability limit") {
    Scene s = pressed_pair_chain(1e-6);
    const TimestepEstimate e = estimate_critical_timestep(s);
    REQUIRE(e.dt_critical > 0.0);
    // bisection on the real integrator
    double lo = 0.5 * e.dt_critical, hi = 2.0 * e.dt_critical;
    REQUIRE(stable(s, lo, 20000));
    REQUIRE(!stable(s, hi, 20000));
    for (int it = 0; it < 24; ++it) { // resolves the limit to 1e-7
        const double mid = 0.5 * (lo + hi);
        (stable(s, mid, 20000) ? lo : hi) = mid;
    }
    MESSAGE("estimate " << e.dt_critical << " s, bisection " << lo << " s, ratio " << e.dt_critical / lo);
    CHECK(e.dt_critical <= lo);        // at or below the true limit (the estimator errs on the stable side)
    CHECK(e.dt_critical >= lo * 0.98); // and not far below it
}

TEST_CASE("critical dt: a scene without contacts still gets a limit from a twin contact") {
    Scene s = test::empty_scene();
    test::add_sphere(s, {0, 0, 0.01}, 1e-3);
    finish_bonds(s);
    const TimestepEstimate e = estimate_critical_timestep(s);
    const double m = s.particles.mass[0], kn = std::numbers::pi * 2e-3 * 30e9 / 4.0;
    // a twin pair's normal mode alone: omega^2 = 2 kn / m
    CHECK(e.dt_critical <= 2.0 / std::sqrt(2.0 * kn / m));
    CHECK(e.dt_critical > 0.3 * 2.0 / std::sqrt(2.0 * kn / m));
}
