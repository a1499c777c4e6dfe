// The output schedule: steps, strains (each once, in order), wall time, and any of them together.
#include "sim/schedule.hpp"

#include <doctest/doctest.h>

#include <vector>

using namespace aedem;

TEST_CASE("a schedule by steps fires at the multiples only") {
    Trigger t(Schedule::steps(7));
    std::vector<std::int64_t> fired;
    for (std::int64_t k = 0; k < 30; ++k)
        if (t.due(k))
            fired.push_back(k);
    CHECK(fired == std::vector<std::int64_t>{0, 7, 14, 21, 28});
    CHECK(t.scheduled());
    CHECK_FALSE(Trigger(Schedule{}).scheduled());
    CHECK_FALSE(Trigger(Schedule{}).due(0));
}

TEST_CASE("a schedule at strains fires once per strain, one per call, and resumes from its next strain") {
    const Schedule s{0, {0.001, 0.002, 0.0025}, 0.0};
    Trigger t(s);
    CHECK_FALSE(t.due(1, 0.0005));
    CHECK(t.due(2, 0.0010)); // reached exactly
    CHECK(t.next_strain() == 1);
    CHECK_FALSE(t.due(3, 0.0015));
    // a jump past two strains fires on two consecutive calls, not once
    CHECK(t.due(4, 0.0030));
    CHECK(t.due(5, 0.0030));
    CHECK(t.next_strain() == 3);
    CHECK_FALSE(t.due(6, 1.0));
    Trigger resumed(s, 2); // a checkpoint's index: the first two strains were written
    CHECK_FALSE(resumed.due(7, 0.0021));
    CHECK(resumed.due(8, 0.0026));
}

TEST_CASE("a schedule by wall time fires when the interval has passed and restarts when fired") {
    Trigger never(Schedule{0, {}, 1e6});
    CHECK(never.scheduled());
    CHECK_FALSE(never.due(1));
    Trigger always(Schedule{0, {}, 1e-12});
    volatile double spin = 0.0;
    for (int k = 0; k < 1000; ++k)
        spin = spin + 1.0; // some time passes
    CHECK(always.due(1));
    // steps and time together: either fires
    Trigger both(Schedule{5, {}, 1e6});
    CHECK(both.due(10));
    CHECK_FALSE(both.due(11));
}
