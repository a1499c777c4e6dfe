// Virtual sensors: the choice of surface particles, reading them by id, the
// STA/LTA picker on synthetic pulses in noise, matching picks to events.
#include "ae/picking.hpp"
#include "core/random.hpp"
#include "kernels/kernel.hpp"
#include "scene_helpers.hpp"
#include "sim/kinetic_recorder.hpp"
#include "sim/sensors.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <set>

using namespace aedem;
using namespace aedem::ae;

namespace {

// A jittered 8 x 8 x 8 lattice of 7 mm spheres, ids 0..511 in lattice order.
Scene lattice() {
    Scene s = test::empty_scene();
    Random rng(3);
    for (int i = 0; i < 8; ++i)
        for (int j = 0; j < 8; ++j)
            for (int k = 0; k < 8; ++k)
                test::add_sphere(s,
                                 {0.0035 + 0.007 * i + rng.uniform(-3e-4, 3e-4),
                                  0.0035 + 0.007 * j + rng.uniform(-3e-4, 3e-4), 0.0035 + 0.007 * k},
                                 0.0035 * rng.uniform(0.9, 1.0), Motion::free, {rng.uniform(-1, 1), 0, 0},
                                 {0, 0, rng.uniform(-9, 9)});
    return s;
}

} // namespace

TEST_CASE("sensors: lateral-face particles, spread out, chosen by id whatever the storage order") {
    Scene s = lattice();
    const SensorLayout a = choose_sensors(s.particles, 20, 2);
    REQUIRE(a.id.size() == 20);
    CHECK(std::set<std::uint32_t>(a.id.begin(), a.id.end()).size() == 20);
    double closest = 1e9;
    for (std::size_t q = 0; q < a.id.size(); ++q) {
        const std::uint32_t id = a.id[q];
        const int i = static_cast<int>(id) / 64, j = (static_cast<int>(id) / 8) % 8;
        CHECK((i == 0 || i == 7 || j == 0 || j == 7)); // on an x or y face, never only on a platen face
        for (std::size_t r = 0; r < q; ++r)
            closest = std::min(closest, norm(a.position[q] - a.position[r]));
    }
    // 20 points spread over four 56 mm x 56 mm faces: none closer than two diameters
    MESSAGE("closest pair of sensors: " << closest * 1e3 << " mm");
    CHECK(closest > 0.014);
    // the first sensor sits near the middle of the +x face
    CHECK(a.position[0].x > 0.05);
    CHECK(std::abs(a.position[0].y - 0.028) < 0.007);
    // reversed storage order: same ids, and the recorder reads them by id
    Scene r = test::empty_scene();
    for (std::size_t k = s.particles.size(); k-- > 0;) {
        const ParticleStore &p = s.particles;
        const std::size_t n = test::add_sphere(r, p.position(k), p.radius[k], Motion::free, p.velocity(k), p.spin(k));
        r.particles.id[n] = p.id[k];
    }
    const SensorLayout b = choose_sensors(r.particles, 20, 2);
    CHECK(a.id == b.id);
    REQUIRE(a.normal.size() == b.normal.size());
    for (std::size_t q = 0; q < a.normal.size(); ++q)
        CHECK(norm(a.normal[q] - b.normal[q]) == 0.0);
    SensorRecorder ra(a), rb(a);
    std::vector<double> ka, kb, va, vb;
    ra.record(s.particles, ka, va);
    rb.record(r.particles, kb, vb);
    CHECK(ka == kb);
    CHECK(va == vb);
    CHECK(ka[0] > 0.0);
    // the face normal: outward, along x or y, the face the sensor is nearest to; the
    // normal velocity is the particle's velocity along it (the lattice moves along x only)
    double lo_x = 1e9, hi_x = -1e9, lo_y = 1e9, hi_y = -1e9;
    for (std::size_t i = 0; i < s.particles.size(); ++i) {
        const ParticleStore &p = s.particles;
        lo_x = std::min(lo_x, p.x[i] - p.radius[i]);
        hi_x = std::max(hi_x, p.x[i] + p.radius[i]);
        lo_y = std::min(lo_y, p.y[i] - p.radius[i]);
        hi_y = std::max(hi_y, p.y[i] + p.radius[i]);
    }
    double mean_radius = 0.0;
    for (std::size_t c = 0; c < s.particles.size(); ++c)
        mean_radius += s.particles.radius[c];
    mean_radius /= static_cast<double>(s.particles.size());
    std::size_t faces = 0;
    for (std::size_t q = 0; q < a.id.size(); ++q) {
        const Vec3d n = a.normal[q], x = a.position[q];
        std::size_t i = 0;
        while (s.particles.id[i] != a.id[q])
            ++i;
        const double ri = s.particles.radius[i];
        // gap between the sphere's surface and each lateral face of the bounding box
        const double to_face[4] = {x.x - ri - lo_x, hi_x - x.x - ri, x.y - ri - lo_y, hi_y - x.y - ri};
        const int nearest = static_cast<int>(std::min_element(to_face, to_face + 4) - to_face);
        const Vec3d expected = nearest == 0   ? Vec3d{-1, 0, 0}
                               : nearest == 1 ? Vec3d{1, 0, 0}
                               : nearest == 2 ? Vec3d{0, -1, 0}
                                              : Vec3d{0, 1, 0};
        CHECK(n.x == expected.x);
        CHECK(n.y == expected.y);
        CHECK(n.z == 0.0);
        // the transducer face, found by brute force: the particles whose surface touches the same
        // face of the box (within half a mean radius) and whose centres lie within half the face
        // diameter of the sensor's, in the face's plane; the record is their mass-weighted mean
        double momentum = 0.0, mass = 0.0;
        std::size_t members = 0;
        for (std::size_t c = 0; c < s.particles.size(); ++c) {
            const ParticleStore &p = s.particles;
            const double gap = n.x > 0.5    ? hi_x - p.x[c] - p.radius[c]
                               : n.x < -0.5 ? p.x[c] - p.radius[c] - lo_x
                               : n.y > 0.5  ? hi_y - p.y[c] - p.radius[c]
                                            : p.y[c] - p.radius[c] - lo_y;
            const double in_plane2 = std::abs(n.x) > 0.5 ? std::pow(p.y[c] - x.y, 2) + std::pow(p.z[c] - x.z, 2)
                                                         : std::pow(p.x[c] - x.x, 2) + std::pow(p.z[c] - x.z, 2);
            if (gap <= 0.5 * mean_radius && in_plane2 <= std::pow(0.5 * a.face_diameter, 2)) {
                momentum += p.mass[c] * (p.vx[c] * n.x + p.vy[c] * n.y);
                mass += p.mass[c];
                ++members;
            }
        }
        CHECK(members == a.face_start[q + 1] - a.face_start[q]);
        CHECK(va[q] == doctest::Approx(momentum / mass).epsilon(1e-12));
        faces += members;
    }
    CHECK(a.face_diameter == doctest::Approx(4.0 * mean_radius));
    CHECK(faces > a.id.size()); // the faces hold more than the sensor particles themselves
    // ... and keeps up when the particles are reordered between two reads
    std::reverse(r.particles.id.begin(), r.particles.id.end());
    rb.record(r.particles, kb, vb);
    CHECK(kb.size() == 20);
}

TEST_CASE("STA/LTA picker: synthetic pulses in exponential noise, detection rate and timing error") {
    double previous_rate = 1.0;
    for (double amplitude : {30.0, 8.0, 3.0}) {
        Random rng(11);
        const std::size_t n = 200000;
        std::vector<double> rec(n);
        for (double &v : rec)
            v = -std::log(1.0 - rng.uniform()); // mean 1, like a particle's thermal KE
        std::vector<std::size_t> onsets;
        for (std::size_t t = 400; t + 400 < n; t += 400 + static_cast<std::size_t>(rng.uniform(0, 400)))
            onsets.push_back(t);
        for (std::size_t t : onsets)
            for (std::size_t k = 0; k < 40; ++k)
                rec[t + k] += amplitude * std::exp(-static_cast<double>(k) / 6.0);
        const std::vector<std::size_t> picks = sta_lta_picks(rec, PickerSettings{5, 200, 4.0, 1.5});
        std::size_t found = 0, q = 0;
        std::vector<double> delay;
        for (std::size_t t : onsets) {
            while (q < picks.size() && picks[q] < t)
                ++q;
            if (q < picks.size() && picks[q] <= t + 10) {
                ++found;
                delay.push_back(static_cast<double>(picks[q] - t));
            }
        }
        const double rate = static_cast<double>(found) / static_cast<double>(onsets.size());
        const double false_picks = static_cast<double>(picks.size() - found);
        std::sort(delay.begin(), delay.end());
        const double median_delay = delay.empty() ? -1.0 : delay[delay.size() / 2];
        MESSAGE("pulse amplitude " << amplitude << " x noise: " << onsets.size() << " pulses, detected " << rate
                                   << ", false picks " << false_picks << ", median delay " << median_delay
                                   << " samples (max " << (delay.empty() ? -1.0 : delay.back()) << ")");
        if (amplitude > 20) {
            CHECK(rate >= 0.98);
            CHECK(median_delay <= 1.0);
            CHECK(false_picks <= 0.02 * static_cast<double>(onsets.size()));
        } else if (amplitude > 5) {
            CHECK(rate >= 0.9);
            CHECK(median_delay <= 3.0);
        }
        CHECK(rate <= previous_rate); // weaker pulses: fewer picks (at 3 x noise STA/LTA = 4 is rarely reached)
        previous_rate = rate;
    }
    // a silent record gives no pick; a constant one neither
    CHECK(sta_lta_picks(std::vector<double>(1000, 0.0), PickerSettings{}).empty());
    CHECK(sta_lta_picks(std::vector<double>(1000, 2.0), PickerSettings{}).empty());
}

TEST_CASE("picks to events: travel-time window, latest qualifying event, detection rate by sensor count") {
    // two events 1 ms apart at the origin; a sensor 0.1 m away; speed 1000 m/s: 0.1 ms travel
    const std::vector<EventWindow> events{{1e-3, 1.01e-3, 0, 0, 0}, {2e-3, 2.0e-3, 0, 0, 0}, {5e-3, 5e-3, 0.1, 0, 0}};
    const MatchRule rule{1000.0, 0.0};
    const std::vector<double> picks{0.5e-3, 1.05e-3, 1.10e-3, 1.12e-3, 2.05e-3, 5.0e-3};
    const std::vector<std::int64_t> m = match_picks(picks, 0.1, 0, 0, events, rule);
    CHECK(m == std::vector<std::int64_t>{-1, 0, 0, -1, 1, 2}); // 1.12 ms: after end 1.01 ms + 0.1 ms of travel
    std::vector<std::vector<std::uint8_t>> detected{{1, 0, 0}, {0, 1, 0}, {0, 1, 1}};
    CHECK(detection_rate(detected, {1, 2, 3}, {1, 1, 1}) == std::vector<double>{1.0 / 3, 2.0 / 3, 1.0});
    CHECK(detection_rate(detected, {1, 3}, {0, 0, 1}) == std::vector<double>{0.0, 1.0});
}

TEST_CASE("kinetic recorder: the rise of the kinetic energy around a break, by id, across a checkpoint") {
    Scene s = test::empty_scene();
    for (int k = 0; k < 5; ++k)
        test::add_sphere(s, {0.007 * k, 0, 0}, 0.0035); // at rest
    s.breaks.reserve(4);
    s.dt = 1e-7;
    BreakRecord br{};
    br.time = 0.0;
    br.x = 0.0035; // between particles 0 and 1: 0 and 1 within 0.008, 2 at 0.0105 is not
    s.breaks.append(br);
    ae::KineticRecorder rec(ae::KineticSettings{0.008, 1e-6, 1});
    CHECK(rec.update(s, 0).empty());
    REQUIRE(rec.active() == 1);
    // particle 1 speeds up, then slows down; particle 2 (outside) moves a lot
    const double m = s.particles.mass[1];
    s.particles.vx[1] = 2.0;
    s.particles.vx[2] = 50.0;
    s.step = 1;
    s.time = 1e-7;
    CHECK(rec.update(s, 1).empty());
    // a checkpoint here, restored into a fresh recorder over reordered particles
    KernelState saved;
    rec.save(saved.reals, saved.indices);
    ae::KineticRecorder back(ae::KineticSettings{0.008, 1e-6, 1});
    back.restore(saved.reals, saved.indices);
    std::swap(s.particles.vx[0], s.particles.vx[1]); // particle id 1 now sits at index 0 ...
    std::swap(s.particles.id[0], s.particles.id[1]);
    std::swap(s.particles.mass[0], s.particles.mass[1]);
    s.particles.vx[0] = 1.0; // ... and slows to 1 m/s
    s.step = 11;
    s.time = 1.1e-6;
    const std::vector<ae::KineticResult> done = back.update(s, 1);
    REQUIRE(done.size() == 1);
    CHECK(done[0].break_row == 0);
    CHECK(done[0].energy == doctest::Approx(0.5 * m * 4.0)); // the peak (2 m/s), not the last reading
    CHECK(back.active() == 0);
    { // a malformed checkpoint is refused, not read past its end
        KernelState bad = saved;
        bad.indices["kinetic_count"] = {99};
        ae::KineticRecorder r2(ae::KineticSettings{0.008, 1e-6, 1});
        CHECK_THROWS_AS(r2.restore(bad.reals, bad.indices), std::invalid_argument);
    }
}
