// The cyclic loading controller and the Felicity ratio rule.
#include "ae/kaiser.hpp"
#include "sim/loading_protocol.hpp"

#include <doctest/doctest.h>

#include <cmath>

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
