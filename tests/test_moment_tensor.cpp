// Moment tensors of breaks: the engine's break records of a bond broken in
// tension and one broken in shear, decomposed, against closed forms.
#include "ae/moment_tensor.hpp"
#include "core/random.hpp"
#include "kernels/reference/reference_kernel.hpp"
#include "scene_helpers.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

using namespace aedem;
using namespace aedem::ae;

namespace {

constexpr double pi = std::numbers::pi;
// unequal spheres and lambda != 1, the bond along an oblique axis
constexpr double ra = 3.0e-3, rb = 4.5e-3, lambda = 0.7, E0 = 30e9;
const double R = lambda * ra, A = pi * R * R, Kn = E0 * A / (ra + rb);
const Vec3d axis = Vec3d{2.0, 1.0, -1.5} * (1.0 / std::sqrt(4.0 + 1.0 + 2.25));

// eigenvalues of the symmetric tensor (xx, yy, zz, xy, xz, yz), largest first, by
// the trigonometric solution of its characteristic cubic (Smith 1961): a second
// method beside the library's iterative solver
std::array<double, 3> cubic_eigenvalues(const MomentTensor &m) {
    const double q = (m[0] + m[1] + m[2]) / 3.0;
    const double off = m[3] * m[3] + m[4] * m[4] + m[5] * m[5];
    const double p =
        std::sqrt(((m[0] - q) * (m[0] - q) + (m[1] - q) * (m[1] - q) + (m[2] - q) * (m[2] - q) + 2.0 * off) / 6.0);
    const double b0 = (m[0] - q) / p, b1 = (m[1] - q) / p, b2 = (m[2] - q) / p;
    const double bxy = m[3] / p, bxz = m[4] / p, byz = m[5] / p;
    const double det = b0 * (b1 * b2 - byz * byz) - bxy * (bxy * b2 - byz * bxz) + bxz * (bxy * byz - b1 * bxz);
    const double phi = std::acos(std::clamp(det / 2.0, -1.0, 1.0)) / 3.0;
    const double e1 = q + 2.0 * p * std::cos(phi), e3 = q + 2.0 * p * std::cos(phi + 2.0 * pi / 3.0);
    return {e1, 3.0 * q - e1 - e3, e3};
}

Scene oblique_pair(double sigma_c, double tau_c) {
    return test::bonded_pair(ra, rb, lambda, axis, Motion::fixed, Motion::driven, sigma_c, tau_c);
}

// The paper's damage law at a break: D = 1 - beta / kappa (beta 0.2), so the
// bond held (1 - D) of its effective force just before.
double kept_before_break(double kappa_old) {
    return 0.2 / kappa_old;
}

double dot3(const Vec3d &a, const Vec3d &b) {
    return dot(a, b);
}

} // namespace

TEST_CASE("moment tensor: a bond broken in tension opens along the bond (ISO + CLVD, T axis on the bond)") {
    const double sigma_c = 64e6;
    Scene s = oblique_pair(sigma_c, 300e6);
    const Vec3d v = axis * 0.05;
    s.particles.vx[1] = v.x;
    s.particles.vy[1] = v.y;
    s.particles.vz[1] = v.z;
    reference::ReferenceKernel k;
    double kappa_old = 0.0;
    for (int n = 0; n < 2000000 && s.breaks.size() == 0; ++n) {
        kappa_old = s.bonds.size() ? s.bonds.kappa[0] : kappa_old;
        k.step(s);
    }
    REQUIRE(s.breaks.size() == 1);
    const BreakRecord &b = s.breaks[0];
    CHECK(b.mode == BreakMode::tensile);
    // the released force: (1 - D_before) Kn u towards A, u the opening beyond the rest length
    const double u = norm(b.branch) - (ra + rb);
    const double released = kept_before_break(kappa_old) * Kn * u;
    CHECK(std::abs(norm(b.force) - released) < 1e-6 * released);
    CHECK(dot3(b.force, axis) < 0.0);
    const SourceDecomposition d = decompose(break_moment_tensor(b.force, b.branch));
    // a force dipole along the bond: eigenvalues (F L, 0, 0), ISO 1/3 and CLVD 2/3 of M0, no double couple
    CHECK(d.iso == doctest::Approx(100.0 / 3.0).epsilon(1e-6));
    CHECK(d.clvd == doctest::Approx(200.0 / 3.0).epsilon(1e-6));
    CHECK(std::abs(d.dc) < 1e-6);
    CHECK(d.type == SourceType::tensile);
    CHECK(std::abs(dot3(d.t_axis, axis)) > 1.0 - 1e-9);
    CHECK(d.m0 == doctest::Approx(released * norm(b.branch)).epsilon(1e-6));
    CHECK(d.mw == doctest::Approx(2.0 / 3.0 * (std::log10(released * norm(b.branch)) - 9.1)).epsilon(1e-9));
}

TEST_CASE("moment tensor: a bond broken in shear is a double couple with P and T at 45 degrees to the bond") {
    const double tau_c = 61e6;
    Scene s = oblique_pair(300e6, tau_c);
    // slide B across the bond, perpendicular to it
    const Vec3d across = Vec3d{1.0, -2.0, 0.0} * (1.0 / std::sqrt(5.0));
    REQUIRE(std::abs(dot3(across, axis)) < 1e-12);
    const Vec3d v = across * 0.05;
    s.particles.vx[1] = v.x;
    s.particles.vy[1] = v.y;
    s.particles.vz[1] = v.z;
    reference::ReferenceKernel k;
    for (int n = 0; n < 4000000 && s.breaks.size() == 0; ++n)
        k.step(s);
    REQUIRE(s.breaks.size() == 1);
    const BreakRecord &b = s.breaks[0];
    CHECK(b.mode == BreakMode::shear);
    const SourceDecomposition d = decompose(break_moment_tensor(b.force, b.branch));
    MESSAGE("shear break: iso " << d.iso << " %, clvd " << d.clvd << " %, dc " << d.dc << " %");
    // the sliding lengthens the pair a little (its normal force is small next to the shear force)
    CHECK(d.dc > 90.0);
    CHECK(d.type == SourceType::shear);
    const Vec3d n = b.branch * (1.0 / norm(b.branch));
    CHECK(std::abs(std::abs(dot3(d.t_axis, n)) - std::sqrt(0.5)) < 0.05);
    CHECK(std::abs(std::abs(dot3(d.p_axis, n)) - std::sqrt(0.5)) < 0.05);
    // null axis normal to both the bond and the slip
    CHECK(std::abs(dot3(d.b_axis, n)) < 0.05);
}

TEST_CASE("moment tensor decomposition: percentages add to 100 and the parts rebuild the eigenvalues (Vavrycuk 2015)") {
    Random rng(17);
    for (int trial = 0; trial < 200; ++trial) {
        MomentTensor m;
        for (double &c : m)
            c = rng.uniform(-1.0, 1.0);
        const SourceDecomposition d = decompose(m);
        CHECK(std::abs(d.iso) + std::abs(d.clvd) + d.dc == doctest::Approx(100.0).epsilon(1e-9));
        CHECK(d.dc >= -1e-12);
        const std::array<double, 3> ev = cubic_eigenvalues(m);
        CHECK(d.iso == doctest::Approx(100.0 * (m[0] + m[1] + m[2]) / 3.0 / d.m0).epsilon(1e-9));
        // the parts rebuild the eigenvalues: ISO (1, 1, 1), DC (1, 0, -1), CLVD (1, -1/2, -1/2)
        // when positive, |CLVD| (1/2, 1/2, -1) when negative (Vavrycuk 2015, eq. 13)
        const double iso_m = d.iso * d.m0 / 100.0, clvd_m = d.clvd * d.m0 / 100.0, dc_m = d.dc * d.m0 / 100.0;
        const double e_clvd[3] = {clvd_m >= 0 ? clvd_m : -0.5 * clvd_m, clvd_m >= 0 ? -0.5 * clvd_m : -0.5 * clvd_m,
                                  clvd_m >= 0 ? -0.5 * clvd_m : clvd_m};
        const double e_dc[3] = {dc_m, 0.0, -dc_m};
        for (int k = 0; k < 3; ++k)
            CHECK(iso_m + e_clvd[k] + e_dc[k] == doctest::Approx(ev[static_cast<std::size_t>(k)]).epsilon(1e-9));
        for (int k = 0; k < 3; ++k)
            CHECK(d.eigenvalue[static_cast<std::size_t>(k)] ==
                  doctest::Approx(ev[static_cast<std::size_t>(k)]).epsilon(1e-9));
    }
    // the three pure sources
    const SourceDecomposition dc = decompose({0, 0, 0, 1, 0, 0}); // eigenvalues 1, 0, -1
    CHECK(dc.dc == doctest::Approx(100.0));
    const SourceDecomposition iso = decompose({2, 2, 2, 0, 0, 0});
    CHECK(iso.iso == doctest::Approx(100.0));
    const SourceDecomposition clvd = decompose({2, -1, -1, 0, 0, 0});
    CHECK(clvd.clvd == doctest::Approx(100.0));
    CHECK(std::isnan(decompose({std::nan(""), 0, 0, 0, 0, 0}).mw));
}
