// Two bonded spheres against the closed forms of SPEC 4.
#include "kernels/reference/reference_kernel.hpp"
#include "scene_helpers.hpp"

#include <doctest/doctest.h>

#include <cmath>

using namespace aedem;

namespace {

constexpr double pi = 3.14159265358979323846;
constexpr double r = 3.5e-3, E0 = 30e9;
const double R = r, A = pi * R * R, I = pi * R * R * R * R / 4, J = pi * R * R * R * R / 2;
const double L = 2 * r, Kn = E0 * A / L, Ks = 0.4 * Kn;

double rel(double a, double b) { return std::abs(a - b) / std::abs(b); }

// Independent statement of paper Fig. 2 (not DamageLaw): alpha 2, beta 0.2, eps_r 1.2.
double g_paper(double kappa) {
    if (kappa <= 1.0) return kappa;
    if (kappa <= 1.2) return 1.0 - 0.8 * (kappa - 1.0) / 0.2;
    return 0.2;
}

} // namespace

TEST_CASE("bond: constants are the SPEC 4 closed forms") {
    Scene s = test::two_bonded_spheres(r, Motion::fixed, Motion::driven);
    CHECK(rel(s.bonds.kn[0], Kn) < 1e-12);
    CHECK(rel(s.bonds.kn[0], pi * 2 * r * E0 / 4) < 1e-12); // equals pi Dp E0 / 4 for equal spheres
    CHECK(rel(s.bonds.ks[0], Ks) < 1e-12);
    CHECK(rel(s.bonds.k_twist[0], Ks * J / A) < 1e-12);
    CHECK(rel(s.bonds.k_bend[0], Kn * I / A) < 1e-12);
}

TEST_CASE("bond: normal stiffness under pull") {
    Scene s = test::two_bonded_spheres(r, Motion::fixed, Motion::driven);
    s.dt = 1e-8;
    s.particles.vx[1] = 1e-3; // pull B away
    reference::ReferenceKernel k;
    for (int n = 0; n < 10; ++n) k.step(s);
    k.compute_forces(s);
    const double u = s.particles.x[1] - 2 * r;
    CHECK(rel(s.particles.fx[1], -Kn * u) < 1e-9);
    CHECK(rel(s.particles.fx[0], Kn * u) < 1e-9);
}

TEST_CASE("bond: shear stiffness") {
    Scene s = test::two_bonded_spheres(r, Motion::fixed, Motion::driven);
    s.dt = 1e-8;
    s.particles.vy[1] = 1e-4;
    reference::ReferenceKernel k;
    for (int n = 0; n < 10; ++n) k.step(s);
    k.compute_forces(s); // the spring has seen 11 increments of v dt; B has moved 10
    const double u = 11 * 1e-4 * 1e-8;
    CHECK(rel(-s.bonds.fsy[0], Ks * u) < 1e-9);
    CHECK(rel(-s.particles.fy[1], Ks * u) < 1e-9);
}

TEST_CASE("bond: twisting stiffness") {
    Scene s = test::two_bonded_spheres(r, Motion::driven, Motion::driven);
    s.dt = 1e-8;
    s.particles.wx[1] = 0.5;
    s.particles.wx[0] = -0.5; // relative twist rate 1 rad/s about n
    reference::ReferenceKernel k;
    for (int n = 0; n < 10; ++n) k.step(s);
    const double theta = 10 * 1.0 * 1e-8;
    CHECK(rel(-s.bonds.mn[0], Ks * J / A * theta) < 1e-9);
    CHECK(rel(-s.particles.tx[1], Ks * J / A * theta) < 1e-9);
}

TEST_CASE("bond: bending stiffness") {
    Scene s = test::two_bonded_spheres(r, Motion::driven, Motion::driven);
    s.dt = 1e-8;
    // Opposite spins about z bend the bond without sliding its contact point.
    s.particles.wz[1] = 0.5;
    s.particles.wz[0] = -0.5;
    reference::ReferenceKernel k;
    for (int n = 0; n < 10; ++n) k.step(s);
    const double theta = 10 * 1.0 * 1e-8;
    CHECK(rel(-s.bonds.msz[0], Kn * I / A * theta) < 1e-9);
    CHECK(std::abs(s.bonds.fsy[0]) < 1e-9 * Kn * I / A * theta / r);
    CHECK(rel(-s.particles.tz[1], Kn * I / A * theta) < 1e-9);
}

TEST_CASE("bond: breaks in tension at the drawn strength, tensile mode, g(kappa) point by point") {
    const double sigma_c = 87.5e6, tau_c = 123e6;
    Scene s = test::two_bonded_spheres(r, Motion::fixed, Motion::driven, sigma_c, tau_c);
    s.dt = 1e-8;
    const double speed = 1e-2; // 1e-10 m per step against ~1e-7 m to eps_0: slow
    s.particles.vx[1] = speed;
    reference::ReferenceKernel k;
    int checked = 0;
    double worst = 0.0;
    for (int n = 0; n < 2000000 && s.breaks.size() == 0; ++n) {
        k.step(s);
        if (s.breaks.size() != 0) break;
        const double transmitted = -s.particles.fx[1] / A; // tensile stress the bond carries
        worst = std::max(worst, std::abs(transmitted / sigma_c - g_paper(s.bonds.kappa[0])));
        ++checked;
    }
    MESSAGE("tension: g(kappa) checked at " << checked << " steps, worst |error| " << worst);
    CHECK(checked > 1000);
    CHECK(worst < 1e-9);
    REQUIRE(s.breaks.size() == 1);
    const BreakRecord &b = s.breaks[0];
    CHECK(b.mode == BreakMode::tensile);
    const double step_sigma = Kn * speed * s.dt / A;
    CHECK(b.sigma > 2.0 * sigma_c);
    CHECK(b.sigma < 2.0 * sigma_c + 2 * step_sigma);
    CHECK(s.bonds.size() == 0);
    // energy just before the break: (1 - D) Fn^2 / (2 Kn) with D = 1 - beta / kappa
    const double fn = b.sigma * A;
    CHECK(rel(b.energy, 0.2 / (b.sigma / sigma_c) * fn * fn / (2 * Kn)) < 1e-3);
}

TEST_CASE("bond: breaks in shear at the drawn strength, shear mode, g(kappa) point by point") {
    const double sigma_c = 140e6, tau_c = 61e6;
    Scene s = test::two_bonded_spheres(r, Motion::fixed, Motion::driven, sigma_c, tau_c);
    s.dt = 1e-8;
    const double speed = 1e-2;
    s.particles.vy[1] = speed;
    reference::ReferenceKernel k;
    int checked = 0;
    double worst = 0.0;
    for (int n = 0; n < 4000000 && s.breaks.size() == 0; ++n) {
        const Vec3d before = s.particles.position(1) - s.particles.position(0);
        k.step(s);
        if (s.breaks.size() != 0) break;
        const Vec3d normal = before * (1.0 / norm(before));
        const Vec3d f = {s.particles.fx[1], s.particles.fy[1], s.particles.fz[1]};
        const Vec3d tangential = f - normal * dot(f, normal);
        worst = std::max(worst, std::abs(norm(tangential) / A / tau_c - g_paper(s.bonds.kappa[0])));
        ++checked;
    }
    MESSAGE("shear: g(kappa) checked at " << checked << " steps, worst |error| " << worst);
    CHECK(checked > 1000);
    CHECK(worst < 1e-9);
    REQUIRE(s.breaks.size() == 1);
    CHECK(s.breaks[0].mode == BreakMode::shear);
    CHECK(s.breaks[0].tau > 2.0 * tau_c);
    CHECK(s.breaks[0].tau < 2.0 * tau_c * (1 + 1e-4));
}
