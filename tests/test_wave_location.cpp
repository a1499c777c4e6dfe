// Location as the analysis does it: the first-lobe picker on pulses in noise,
// the noise level, the speed fit of calibration shots (and a shot along a
// bonded chain against the chain's long-wave speed), the moveout association
// of picks among spurious ones, Geiger with outlier rejection.
#include "ae/location.hpp"
#include "ae/picking.hpp"
#include "ae/wave_speed.hpp"
#include "core/random.hpp"
#include "kernels/reference/reference_kernel.hpp"
#include "scene_helpers.hpp"
#include "sim/active_source.hpp"
#include "sim/softening_recorder.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

using namespace aedem;
using namespace aedem::ae;

namespace {

// a half-sine pulse of height h (sign included) and width w samples, starting at sample t1
void add_pulse(std::vector<double> &x, double t1, double w, double h) {
    for (std::size_t k = 0; k < x.size(); ++k) {
        const double u = (static_cast<double>(k) - t1) / w;
        if (u > 0.0 && u < 1.0)
            x[k] += h * std::sin(std::numbers::pi * u);
    }
}

// twelve sensors on the faces of a 100 mm cube, spread over heights
std::vector<Vec3d> cube_sensors() {
    std::vector<Vec3d> s;
    for (double z : {0.02, 0.05, 0.08}) {
        s.push_back({0.1, 0.03 + 0.3 * z, z});
        s.push_back({0.0, 0.07 - 0.2 * z, z});
        s.push_back({0.02 + 0.5 * z, 0.1, z});
        s.push_back({0.08 - 0.4 * z, 0.0, z});
    }
    return s;
}

} // namespace

TEST_CASE("lobe picker: a fixed share of each pulse's own height, weak pulses and noise left alone") {
    Random rng(3);
    std::vector<double> x(4000);
    for (double &v : x)
        v = rng.normal(0.0, 1.0);
    // a strong positive pulse at 1000.3 (40 samples wide), a negative one at 2500.7, one too weak at 3500
    add_pulse(x, 1000.3, 40.0, 2000.0);
    add_pulse(x, 2500.7, 30.0, -800.0);
    add_pulse(x, 3500.0, 30.0, 7.0);
    const LobePicker p; // trigger 5, quality 10, fraction 0.2
    const std::vector<std::size_t> picks = lobe_picks(x, 0, x.size(), 1.0, p, 10);
    // the sample where a half-sine first reaches 0.2 of its height: t1 + w asin(0.2) / pi, rounded up
    const auto expected = [](double t1, double w) {
        return static_cast<std::size_t>(std::ceil(t1 + w * std::asin(0.2) / std::numbers::pi));
    };
    // noise alone crosses 5 sigma about once in 1.7e6 samples: at most the pulses are picked
    REQUIRE(picks.size() == 2);
    CHECK(picks[0] >= expected(1000.3, 40.0) - 1);
    CHECK(picks[0] <= expected(1000.3, 40.0) + 1);
    CHECK(picks[1] >= expected(2500.7, 30.0) - 1);
    CHECK(picks[1] <= expected(2500.7, 30.0) + 1);
    // the window and the count bound the search
    CHECK(lobe_picks(x, 2000, x.size(), 1.0, p, 10) == std::vector<std::size_t>{picks[1]});
    CHECK(lobe_picks(x, 0, x.size(), 1.0, p, 1) == std::vector<std::size_t>{picks[0]});
}

TEST_CASE("robust noise: the standard deviation of Gaussian noise, a pulse in it or not") {
    Random rng(7);
    std::vector<double> x(20000);
    for (double &v : x)
        v = rng.normal(3.0, 2.5);
    CHECK(robust_noise(x, 0, x.size()) == doctest::Approx(2.5).epsilon(0.03));
    add_pulse(x, 10000.0, 200.0, 1e4); // 1 % of the samples
    CHECK(robust_noise(x, 0, x.size()) == doctest::Approx(2.5).epsilon(0.05));
    CHECK(robust_noise(x, 5, 5) == 0.0);
}

TEST_CASE("wave speed fit: the line through the arrivals, the ones off it dropped") {
    std::vector<double> d, t;
    const double v = 3700.0, t0 = 2e-6;
    for (int k = 0; k < 12; ++k) {
        d.push_back(0.02 + 0.009 * k);
        t.push_back(t0 + d.back() / v);
    }
    t[3] += 2e-5; // a later phase picked
    t[9] -= 1.5e-5;
    const WaveSpeedFit f = fit_wave_speed(d, t, 1e-7);
    CHECK(f.speed == doctest::Approx(v).epsilon(1e-9));
    CHECK(f.intercept == doctest::Approx(t0).epsilon(1e-9));
    CHECK(f.used == 10);
    CHECK(f.kept[3] == 0);
    CHECK(f.kept[9] == 0);
    CHECK(f.rms < 1e-15);
    CHECK(fit_wave_speed({0.1, 0.2}, {1e-5, 2e-5}, 1e-7).speed == 0.0); // two points: no fit
}

TEST_CASE("association and Geiger: the source's exact picks among spurious ones, the late one dropped") {
    const std::vector<Vec3d> s = cube_sensors();
    Random rng(11);
    const double v = 4000.0;
    for (int trial = 0; trial < 10; ++trial) {
        const Vec3d x{rng.uniform(0.01, 0.09), rng.uniform(0.01, 0.09), rng.uniform(0.01, 0.09)};
        const double t0 = 1e-3 + rng.uniform(-5e-6, 5e-6);
        std::vector<Pick> picks;
        std::vector<std::size_t> truth;
        for (std::size_t k = 0; k < s.size(); ++k) {
            if (k == 4) // sensor 4 picked only a later phase
                continue;
            truth.push_back(picks.size());
            picks.push_back({k, t0 + norm(s[k] - x) / v});
            if (k % 3 == 0) // and some sensors a spurious second arrival
                picks.push_back({k, t0 + rng.uniform(2e-5, 6e-5)});
        }
        picks.push_back({4, t0 + norm(s[4] - x) / v + 1.5e-5});
        AssociationSettings a;
        a.speed = v;
        a.tolerance = 1.5e-6;
        a.t0_from = 1e-3 - 2e-5;
        a.t0_to = 1e-3 + 2e-5;
        a.hi = {0.1, 0.1, 0.1};
        const Association as = associate(picks, s, a);
        std::vector<std::size_t> got = as.picks;
        std::sort(got.begin(), got.end());
        CHECK(got == truth);
        CHECK(norm(as.node - x) < 0.0087); // within one cell diagonal (5 mm cells)
        // Geiger on the associated picks plus the late one: it is dropped, the source found
        std::vector<Arrival> arr;
        for (std::size_t q : as.picks)
            arr.push_back({s[picks[q].sensor], picks[q].time});
        arr.push_back({s[4], picks.back().time});
        const RobustLocation l = locate_rejecting(arr, LocationSettings{v}, as.node, as.origin, 6, 1e-6);
        CHECK(l.kept.size() == arr.size() - 1);
        CHECK(std::find(l.kept.begin(), l.kept.end(), arr.size() - 1) == l.kept.end());
        CHECK(norm(l.location.x - x) < 1e-7);
        CHECK(std::abs(l.location.origin_time - t0) < 1e-10);
    }
}

TEST_CASE("calibration shot: along a bonded chain the fitted speed is the chain's long-wave speed") {
    // 121 spheres in a line, bonded to their neighbours, a gap so that no contact engages: a linear chain of
    // springs k and masses m, whose long waves travel at a sqrt(k / m) (a the spacing)
    const double r = 1e-3, gap = 1e-6, a = 2.0 * r + gap;
    Scene s = test::empty_scene();
    for (int k = 0; k <= 120; ++k)
        test::add_sphere(s, {a * k, 0.0, 0.0}, r);
    for (std::uint32_t k = 0; k < 120; ++k)
        add_bond(s, k, k + 1, BondRecipe{}, 1e12, 1e12);
    finish_bonds(s);
    const double kn = s.bonds.kn[0], m = s.particles.mass[0], c = a * std::sqrt(kn / m);
    s.dt = 0.05 * std::sqrt(m / kn);
    SensorLayout layout;
    for (std::uint32_t k = 0; k <= 120; k += 20) {
        layout.id.push_back(s.particles.id[k]);
        layout.position.push_back(s.particles.position(k));
        layout.normal.push_back({-1.0, 0.0, 0.0}); // the source's inward normal is +x, into the chain
    }
    reference::ReferenceKernel kernel;
    const std::int64_t steps = active_shot_steps(layout, c, s.dt);
    const ActiveShot shot = fire_active_shot(s, kernel, layout, 0, 1e-3, steps);
    const std::size_t ns = layout.id.size();
    std::vector<double> d, t;
    for (std::size_t q = 1; q < ns; ++q) {
        std::vector<double> acc(static_cast<std::size_t>(steps) - 1);
        for (std::size_t k = 0; k + 1 < static_cast<std::size_t>(steps); ++k)
            acc[k] = (shot.normal_velocity[(k + 1) * ns + q] - shot.normal_velocity[k * ns + q]) / s.dt;
        const std::size_t on = first_arrival(acc, LobePicker{});
        REQUIRE(on < acc.size());
        d.push_back(norm(layout.position[q] - layout.position[0]));
        t.push_back(static_cast<double>(on) * s.dt);
    }
    const WaveSpeedFit f = fit_wave_speed(d, t, 4.0 * s.dt);
    INFO("fitted ", f.speed, " m/s, chain ", c, " m/s");
    CHECK(f.used == ns - 1);
    CHECK(f.speed ==
          doctest::Approx(c).epsilon(0.03)); // 1.9 %: the 0.2-of-peak pick runs a little ahead on a dispersive chain
}

TEST_CASE("softening onsets: the step a bond first passes its strength, once, before its break") {
    const double r = 1e-3, strength = 2e6;
    Scene s = test::two_bonded_spheres(r, Motion::fixed, Motion::driven, strength, 1e12);
    s.dt = 1e-8;
    s.particles.vx[1] = 0.05; // pull B away along the bond
    const double kn = s.bonds.kn[0], area = std::numbers::pi * s.bonds.disk_radius[0] * s.bonds.disk_radius[0];
    const double rest = s.bonds.rest_distance[0];
    SofteningRecorder recorder(s.bonds);
    reference::ReferenceKernel k;
    std::vector<SofteningOnset> onsets;
    std::int64_t expected = -1;
    for (int n = 0; n < 4000 && s.breaks.size() == 0; ++n) {
        // the step's forces see the positions before it: its normal stress, tension positive
        const double stress = kn * (s.particles.x[1] - s.particles.x[0] - rest) / area;
        if (expected < 0 && stress > strength)
            expected = s.step + 1; // the recorder reads after the step
        k.step(s);
        const std::vector<SofteningOnset> &found = recorder.scan(s);
        onsets.insert(onsets.end(), found.begin(), found.end());
    }
    REQUIRE(expected > 0);
    REQUIRE(onsets.size() == 1);
    CHECK(onsets[0].step == expected);
    CHECK(onsets[0].bond == 0);
    CHECK(onsets[0].x.x == doctest::Approx(0.5 * (s.particles.x[0] + 2.0 * r + 0.05 * s.dt * expected)).epsilon(1e-6));
    REQUIRE(s.breaks.size() == 1); // it broke at kappa = alpha, long after
    CHECK(s.breaks[0].step > onsets[0].step + 10);
    // a recorder made for a scene whose bond has softened already records nothing more
    Scene again = test::two_bonded_spheres(r, Motion::fixed, Motion::driven, strength, 1e12);
    again.bonds.kappa[0] = 1.5;
    SofteningRecorder late(again.bonds);
    CHECK(late.scan(again).empty());
}
