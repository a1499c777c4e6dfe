#pragma once
// Two break logs compared record by record (the kernel-equivalence tests).
#include "core/break_log.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace aedem::test {

// The break log in (step, bond id) order: which bond broke when, between
// which particles, in which mode, exactly; its stresses, energy and place to
// `tolerance` of the largest magnitude.
inline void check_same_breaks(const BreakLog &ref, const BreakLog &opt, double tolerance) {
    const auto sorted = [](const BreakLog &log) {
        std::vector<BreakRecord> v;
        for (std::size_t k = 0; k < log.size(); ++k)
            v.push_back(log[k]);
        std::sort(v.begin(), v.end(), [](const BreakRecord &a, const BreakRecord &b) {
            return a.step != b.step ? a.step < b.step : a.bond < b.bond;
        });
        return v;
    };
    const std::vector<BreakRecord> a = sorted(ref), b = sorted(opt);
    REQUIRE(a.size() == b.size());
    double sigma_scale = 0.0, energy_scale = 0.0, force_scale = 0.0;
    for (const BreakRecord &r : a) {
        sigma_scale = std::max({sigma_scale, std::abs(r.sigma), std::abs(r.tau)});
        energy_scale = std::max(energy_scale, r.energy);
        force_scale = std::max(force_scale, norm(r.force));
    }
    for (std::size_t k = 0; k < a.size(); ++k) {
        CHECK(a[k].step == b[k].step);
        CHECK(a[k].bond == b[k].bond);
        CHECK(a[k].i == b[k].i);
        CHECK(a[k].j == b[k].j);
        CHECK(a[k].mode == b[k].mode);
        CHECK(std::abs(a[k].sigma - b[k].sigma) <= tolerance * sigma_scale);
        CHECK(std::abs(a[k].tau - b[k].tau) <= tolerance * sigma_scale);
        CHECK(std::abs(a[k].energy - b[k].energy) <= tolerance * energy_scale);
        CHECK(std::abs(a[k].x - b[k].x) <= tolerance * 0.04);
        CHECK(std::abs(a[k].z - b[k].z) <= tolerance * 0.04);
        // the released force and the branch vector behind the moment tensors
        CHECK(norm(a[k].force - b[k].force) <= tolerance * force_scale);
        CHECK(norm(a[k].branch - b[k].branch) <= tolerance * 0.04);
    }
    CHECK((a.empty() || force_scale > 0.0));
}

} // namespace aedem::test
