// The cyclic loading controller, the Felicity ratio rule and the lateral servo's control law.
#include "ae/kaiser.hpp"
#include "io/case_config.hpp"
#include "scene_helpers.hpp"
#include "sim/loading_protocol.hpp"
#include "sim/protocols/load_protocol.hpp"
#include "sim/strain_gauges.hpp"

#include <doctest/doctest.h>

#include <array>
#include <cmath>
#include <memory>

using namespace aedem;

TEST_CASE("load controller: strain-controlled cycles, then loading to the end strain") {
    CyclicLoading p;
    p.peaks = {0.002, 0.004};
    p.unload_stress_ratio = 0.1;
    p.load_speed = 0.03;
    p.unload_speed = 0.06;
    p.final_strain = 0.006;
    LoadController c(p);
    CHECK(c.speed(0.0, 0.0) == 0.03);
    CHECK(c.speed(0.0019, 50e6) == 0.03);
    CHECK(c.speed(0.0020, 52e6) == -0.06); // peak reached: unload
    CHECK(c.unloading());
    CHECK(c.speed(0.0015, 20e6) == -0.06);
    CHECK(c.speed(0.0012, 5.3e6) == -0.06); // not yet at 10 % of 52 MPa
    CHECK(c.speed(0.0011, 5.2e6) == 0.03);  // reload
    CHECK(c.cycle() == 1);
    CHECK(!c.unloading());
    CHECK(c.speed(0.0041, 90e6) == -0.06);
    CHECK(c.speed(0.0030, 8.9e6) == 0.03);
    CHECK(c.cycle() == 2);
    CHECK(c.speed(0.0059, 100e6) == 0.03);
    CHECK(!c.done());
    CHECK(c.speed(0.0060, 100e6) == 0.0);
    CHECK(c.done());
}

TEST_CASE("load controller: stress control, and the end strain stops an unreachable stress level") {
    CyclicLoading p;
    p.control = CyclicLoading::Control::stress;
    p.peaks = {50e6, 200e6};
    p.final_strain = 0.01;
    LoadController c(p);
    CHECK(c.speed(0.001, 49e6) > 0.0);
    CHECK(c.speed(0.0012, 50e6) < 0.0);
    CHECK(c.speed(0.0008, 1e6) > 0.0);
    CHECK(c.speed(0.009, 120e6) > 0.0); // 200 MPa never comes
    CHECK(c.speed(0.010, 60e6) == 0.0);
    CHECK(c.done());
    // an unloading that cannot lower the stress ends at zero strain
    CyclicLoading q;
    q.peaks = {0.001};
    LoadController d(q);
    d.speed(0.001, 10e6);
    CHECK(d.unloading());
    CHECK(d.speed(0.0, 9e6) > 0.0);
}

TEST_CASE("Felicity ratio: AE resuming at, above and below the previous maximum") {
    // samples: load to 10 MPa (cycle 0), unload, reload (cycle 1) to 20 MPa
    const std::vector<double> t{0, 1, 2, 3, 4, 5, 6, 7, 8};
    const std::vector<double> stress{0, 5e6, 10e6, 5e6, 1e6, 5e6, 10e6, 15e6, 20e6};
    const std::vector<double> cycle{0, 0, 0, 0, 1, 1, 1, 1, 1};
    const std::vector<double> loading{1, 1, 1, -1, 1, 1, 1, 1, 1};
    // events: during first loading, then on the reload from t = 6.0 (10 MPa)
    const std::vector<double> events{1.5, 1.8, 2.0, 6.0, 6.2, 6.4, 7.0};
    const auto f = ae::felicity_ratios(events, t, stress, cycle, loading, 3);
    REQUIRE(f.size() == 1);
    CHECK(f[0].cycle == 1);
    CHECK(f[0].reload_time == 4.0);
    CHECK(f[0].previous_max_stress == 10e6);
    CHECK(f[0].events_on_leg == 4);
    CHECK(f[0].onset_stress == doctest::Approx(12e6)); // third reload event at t = 6.4
    CHECK(f[0].ratio == doctest::Approx(1.2));
    const auto early = ae::felicity_ratios({4.5, 4.6, 4.7}, t, stress, cycle, loading, 3);
    CHECK(early[0].ratio == doctest::Approx(3.8e6 / 10e6)); // AE before the previous maximum: Kaiser effect broken
    const auto none = ae::felicity_ratios({1.0}, t, stress, cycle, loading, 3);
    CHECK(std::isnan(none[0].ratio)); // AE did not resume: no ratio, not a 0 that reads like one
}

TEST_CASE("lateral servo (Class II): the platens' speed follows the gauges' expansion against its target") {
    // a block of spheres 5 x 5 across and 7 high; the lateral gauges are 4 mm long, so moving the far
    // half of the block by u along x and y expands them by u / 4 mm
    Scene s = test::empty_scene();
    const double r = 1e-3, d = 2.0 * r;
    test::add_block(s, 5, 5, 7, r);
    s.platens = {Platen{"bottom", {0, 0, 0}, {0, 0, 1}, {0, 0, 0}, 0.0, {}, {}, 0.0},
                 Platen{"top", {0, 0, 7 * d}, {0, 0, -1}, {0, 0, 0}, 0.0, {}, {}, 0.0}};
    LoadFrame frame{1, 0, 7 * d, 5 * d * 5 * d, place_strain_gauges(s.particles), {-1, -1, -1, -1}};
    REQUIRE(frame.gauges.valid());
    const std::vector<double> x0(s.particles.x.begin(), s.particles.x.end()),
        y0(s.particles.y.begin(), s.particles.y.end());
    const auto expand_to = [&](double expansion) {
        const double u = expansion * 4e-3;
        for (std::size_t i = 0; i < s.particles.size(); ++i) {
            s.particles.x[i] = x0[i] + (x0[i] > 5e-3 ? u : 0.0);
            s.particles.y[i] = y0[i] + (y0[i] > 5e-3 ? u : 0.0);
        }
    };
    // the mode as a case binds it: its keys read, then placed on the frame
    const CaseConfig keys = CaseConfig::parse("[loading]\nprotocol = \"lateral_servo\"\nlateral_strain_rate = 0.1\n"
                                              "servo_band = 2e-4\nfinal_lateral_strain = 0.02\n",
                                              "servo.toml");
    const LoadingMode &mode = find_loading_mode("lateral_servo");
    CHECK(mode.test_kind == "lateral_servo_compression");
    const BoundLoading bound = mode.bind(LoadingCase{keys, true, false, false, 0.03, 0.01, 0.025, 0.0});
    const FramedLoading framed = bound(frame, 0.5);
    CHECK(framed.end_time == 0.5); // ends by its own rule; the constant-rate test's time for the progress
    LoopSettings settings;
    settings.protocol = framed.make;
    LoopState state;
    std::unique_ptr<LoadProtocol> servo = make_load_protocol(settings, state);
    s.time = 0.01; // the target expansion 1e-3
    const auto speeds_at = [&](LoadProtocol &p, std::int64_t step, double expansion) {
        s.step = step;
        expand_to(expansion);
        REQUIRE(p.drive(s, frame));
        return std::array<double, 2>{s.platens[1].velocity.z, s.platens[0].velocity.z};
    };
    const auto near = [](std::array<double, 2> v, double top, double bottom) {
        return std::abs(v[0] - top) < 1e-12 && std::abs(v[1] - bottom) < 1e-12;
    };
    CHECK(near(speeds_at(*servo, 0, 0.5e-3), -0.03, 0.01)); // behind the target: full speed
    CHECK(near(speeds_at(*servo, 10, 1e-3), -0.03, 0.01));  // on it
    // ahead by a quarter of the band: half speed; by half of it: at rest; by the band or more: full reverse
    CHECK(near(speeds_at(*servo, 20, 1.05e-3), -0.015, 0.005));
    CHECK(near(speeds_at(*servo, 30, 1.1e-3), 0.0, 0.0));
    CHECK(near(speeds_at(*servo, 40, 1.5e-3), 0.03, -0.01));
    // between readings (every 10 steps) the speed is kept
    CHECK(near(speeds_at(*servo, 45, 0.0), 0.03, -0.01));
    // a checkpoint keeps what a resumed test reads before its next reading
    servo->save(state);
    std::unique_ptr<LoadProtocol> resumed = make_load_protocol(settings, state);
    CHECK(near(speeds_at(*resumed, 47, 0.0), 0.03, -0.01));
    CHECK(near(speeds_at(*resumed, 50, 1.05e-3), -0.015, 0.005));
    CHECK(resumed->going(s, frame, 1000));
    // the end: the expansion reaches final_lateral_strain, or the platens the final strain
    speeds_at(*resumed, 60, 0.02);
    CHECK_FALSE(resumed->going(s, frame, 1000));
    speeds_at(*resumed, 70, 1e-3);
    CHECK(resumed->going(s, frame, 1000));
    s.platens[1].travel = {0, 0, -0.026 * 7 * d};
    CHECK_FALSE(resumed->going(s, frame, 1000));
    Observables obs;
    resumed->label(obs);
    CHECK(obs.loading == 1.0);
}

TEST_CASE("stress rate (load control): the platens' speed follows the stress against its target, the test ends "
          "after the peak") {
    Scene s = test::empty_scene();
    const double h = 0.1, area = 0.01;
    s.platens = {Platen{"bottom", {0, 0, 0}, {0, 0, 1}, {0, 0, 0}, 0.0, {}, {}, 0.0},
                 Platen{"top", {0, 0, h}, {0, 0, -1}, {0, 0, 0}, 0.0, {}, {}, 0.0}};
    const LoadFrame frame{1, 0, h, area, {}, {-1, -1, -1, -1}};
    const std::string text = "[loading]\nprotocol = \"stress_rate\"\nstress_rate = 1e9\nstress_band = 1e6\n"
                             "end_stress_ratio = 0.5\n";
    const CaseConfig keys = CaseConfig::parse(text, "rate.toml");
    const LoadingMode &mode = find_loading_mode("stress_rate");
    CHECK(mode.test_kind == "stress_rate_compression");
    LoopSettings settings;
    settings.protocol = mode.bind(LoadingCase{keys, true, false, false, 0.03, 0.01, 0.025, 0.0})(frame, 0.5).make;
    LoopState state;
    std::unique_ptr<LoadProtocol> servo = make_load_protocol(settings, state);
    s.time = 0.01; // the target: 10 MPa
    // the stress the platens measure: each pushes on the particles with sigma x area
    const auto speeds_at = [&](LoadProtocol &p, double stress) {
        s.platens[0].force_on_particles = {0, 0, stress * area};
        s.platens[1].force_on_particles = {0, 0, -stress * area};
        const bool on = p.drive(s, frame);
        return std::array<double, 3>{s.platens[1].velocity.z, s.platens[0].velocity.z, on ? 1.0 : 0.0};
    };
    const auto near = [](std::array<double, 3> v, double top, double bottom, bool on) {
        return std::abs(v[0] - top) < 1e-12 && std::abs(v[1] - bottom) < 1e-12 && (v[2] != 0.0) == on;
    };
    // a fresh test: a stress far below half its small peak is the platens' first touch, not a failure
    CHECK(near(speeds_at(*servo, 1.5e6), -0.03, 0.01, true));
    CHECK(near(speeds_at(*servo, 0.2e6), -0.03, 0.01, true));
    // a band or more behind the target: full speed; half a band: half; on it: at rest; ahead: backing off
    CHECK(near(speeds_at(*servo, 8e6), -0.03, 0.01, true));
    CHECK(near(speeds_at(*servo, 9.5e6), -0.015, 0.005, true));
    CHECK(near(speeds_at(*servo, 10e6), 0.0, 0.0, true));
    CHECK(near(speeds_at(*servo, 10.25e6), 0.0075, -0.0025, true));
    CHECK(near(speeds_at(*servo, 12e6), 0.03, -0.01, true));
    CHECK(servo->going(s, frame, 1000));
    Observables obs;
    servo->label(obs);
    CHECK(obs.loading == -1.0);
    // a checkpoint keeps the peak: the resumed test ends where the stress falls below half of 12 MPa
    servo->save(state);
    std::unique_ptr<LoadProtocol> resumed = make_load_protocol(settings, state);
    CHECK(near(speeds_at(*resumed, 6.1e6), -0.03, 0.01, true));
    CHECK(resumed->going(s, frame, 1000));
    CHECK(near(speeds_at(*resumed, 5.9e6), -0.03, 0.01, false));
    // or at the final strain, or at 20 x the planned steps
    std::unique_ptr<LoadProtocol> fresh = make_load_protocol(settings, LoopState{});
    speeds_at(*fresh, 1e6);
    CHECK(fresh->going(s, frame, 1000));
    s.platens[1].travel = {0, 0, -0.026 * h};
    CHECK_FALSE(fresh->going(s, frame, 1000));
    s.platens[1].travel = {0, 0, 0};
    s.step = 20000;
    CHECK_FALSE(fresh->going(s, frame, 1000));
    // a damaged state is refused
    state.protocol.reals["stress_servo"] = {2.0, 1e6};
    CHECK_THROWS_AS(make_load_protocol(settings, state), std::invalid_argument);
    // the case's checks name their keys
    const auto refused = [&](const std::string &extra, bool platens, double end_time) {
        const CaseConfig k = CaseConfig::parse("[loading]\nprotocol = \"stress_rate\"\n" + extra, "bad.toml");
        try {
            (void)mode.bind(LoadingCase{k, platens, false, false, 0.03, 0.0, 0.025, end_time});
        } catch (const CaseError &e) {
            return std::string(e.what());
        }
        return std::string();
    };
    CHECK(refused("", true, 0.0).find("key 'loading.stress_rate'") != std::string::npos);
    CHECK(refused("stress_rate = 1e9\n", true, 1.0).find("key 'loading.end_time'") != std::string::npos);
    CHECK(refused("stress_rate = 1e9\n", false, 0.0).find("key 'loading.protocol'") != std::string::npos);
    CHECK(refused("stress_rate = 1e9\n", true, 0.0).empty());
}
