// The thread governor against step times it is fed: it keeps the count that
// steps fastest, needs a margin to switch, tries again after its period and
// follows a load that comes and goes.
#include "sim/thread_governor.hpp"

#include <doctest/doctest.h>

#include <functional>

using aedem::ThreadGovernor;

namespace {

// Steps `seconds_total` of run time where a step on t threads takes cost(t) s;
// returns the steps run with each candidate.
void drive(ThreadGovernor &g, const std::function<double(int)> &cost, double seconds_total) {
    for (double t = 0.0; t < seconds_total;) {
        const double dt = cost(g.threads());
        t += dt;
        g.record(dt);
    }
}

ThreadGovernor::Settings quick() {
    ThreadGovernor::Settings s;
    s.window_seconds = 0.01;
    s.window_steps = 10;
    s.first_period = 0.5;
    s.max_period = 4.0;
    return s;
}

} // namespace

TEST_CASE("thread governor: the candidates are the threads asked for, halved down to one") {
    CHECK(ThreadGovernor(8).candidates() == std::vector<int>{8, 4, 2, 1});
    CHECK(ThreadGovernor(6).candidates() == std::vector<int>{6, 3, 1});
    CHECK(ThreadGovernor(2).candidates() == std::vector<int>{2, 1});
    ThreadGovernor one(1);
    CHECK(one.candidates() == std::vector<int>{1});
    for (int k = 0; k < 100; ++k)
        CHECK(one.record(1e-3) == 1);
}

TEST_CASE("thread governor: a quiet machine keeps every thread; a busy one drops to the faster count") {
    SUBCASE("quiet: 2 threads step in 0.6 of the time of 1") {
        ThreadGovernor g(2, quick());
        drive(
            g, [](int t) { return t == 2 ? 0.6e-3 : 1e-3; }, 20.0);
        CHECK(g.threads() == 2);
        CHECK(g.switches() == 0);
        // the trials of 1 thread are a small part of the run
        CHECK(g.steps_with()[1] < g.steps_with()[0] / 20);
    }
    SUBCASE("busy: 2 threads wait for a descheduled partner, 3 x slower") {
        ThreadGovernor g(2, quick());
        drive(
            g, [](int t) { return t == 2 ? 3e-3 : 1e-3; }, 20.0);
        CHECK(g.threads() == 1);
        CHECK(g.switches() == 1);
        CHECK(g.steps_with()[0] < g.steps_with()[1] / 20);
    }
}

TEST_CASE("thread governor: with slow steps (a large scene) the trials stay a small share of the run") {
    ThreadGovernor g(2); // the run's settings
    // 0.2 s per step on 2 threads, 3 x that on 1: each trial of 1 thread costs 4 steps of 0.6 s
    double spent_on_one = 0.0, total = 0.0;
    for (int n = 0; n < 3000; ++n) {
        const double dt = g.threads() == 2 ? 0.2 : 0.6;
        total += dt;
        if (g.threads() == 1)
            spent_on_one += dt;
        g.record(dt);
    }
    CHECK(g.threads() == 2);
    CHECK(spent_on_one < 0.05 * total);
}

TEST_CASE("thread governor: a count within the margin does not take over") {
    ThreadGovernor g(2, quick());
    drive(
        g, [](int t) { return t == 2 ? 1.0e-3 : 0.97e-3; }, 10.0); // 3 % faster: below the 5 % margin
    CHECK(g.threads() == 2);
    CHECK(g.switches() == 0);
}

TEST_CASE("thread governor: the load comes and goes, the choice follows") {
    ThreadGovernor g(2, quick());
    double clock = 0.0;
    const auto cost = [&clock](int t) {
        const bool busy = clock >= 10.0 && clock < 30.0;
        const double dt = t == 2 ? (busy ? 3e-3 : 0.6e-3) : 1e-3;
        clock += dt;
        return dt;
    };
    drive(g, cost, 10.0);
    CHECK(g.threads() == 2);
    drive(g, cost, 20.0); // busy from 10 s to 30 s
    CHECK(g.threads() == 1);
    drive(g, cost, 20.0); // quiet again
    CHECK(g.threads() == 2);
    CHECK(g.switches() == 2);
    CHECK(g.summary().find("switches") != std::string::npos);
}
