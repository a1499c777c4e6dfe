// The lock-free break log under contention: every thread appends from inside
// one OpenMP region; no record may be lost, duplicated or torn. Run under
// TSan too (.ci/sanitize).
#include "core/break_log.hpp"

#include <doctest/doctest.h>
#include <omp.h>

#include <set>

using namespace aedem;

TEST_CASE("break log: concurrent appends from every thread lose and duplicate nothing") {
    const std::size_t n = 200000;
    BreakLog log;
    log.reserve(n);
    const int threads = std::max(2, omp_get_max_threads());
#pragma omp parallel for num_threads(threads) schedule(static, 64) // static: every thread surely writes its share
    for (std::size_t k = 0; k < n; ++k) {
        BreakRecord r{};
        r.bond = static_cast<std::uint32_t>(k);
        r.step = static_cast<std::int64_t>(k);
        r.energy = static_cast<double>(k) * 0.5;
        r.i = static_cast<std::uint32_t>(omp_get_thread_num());
        log.append(r);
    }
    REQUIRE(log.size() == n);
    log.sort_since(0);
    std::set<int> writers;
    for (std::size_t k = 0; k < n; ++k) {
        const BreakRecord &r = log[k];
        REQUIRE(r.bond == k); // sorted by bond id: each exactly once
        REQUIRE(r.step == static_cast<std::int64_t>(k));
        REQUIRE(r.energy == static_cast<double>(k) * 0.5); // not torn
        writers.insert(static_cast<int>(r.i));
    }
    CHECK(writers.size() >= 2); // the appends did contend
    BreakRecord extra{};
    CHECK_THROWS_AS(log.append(extra),
                    std::logic_error); // capacity = bonds: an overflow is an error, not a write past the end
}

TEST_CASE("break log: restore puts back a checkpoint's records") {
    BreakLog log;
    log.reserve(10);
    std::vector<BreakRecord> saved(4);
    for (std::size_t k = 0; k < saved.size(); ++k)
        saved[k].bond = static_cast<std::uint32_t>(7 - k);
    log.restore(saved);
    CHECK(log.size() == 4);
    CHECK(log[3].bond == 4);
    CHECK_THROWS_AS(log.restore(std::vector<BreakRecord>(11)), std::logic_error);
}
