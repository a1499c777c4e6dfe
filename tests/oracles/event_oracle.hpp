#pragma once
// O(B^2) oracle for the AE event clustering: the connected components of
// "within Lc in space and Tc in time", found by a breadth-first search over
// every pair, numbered by their first break in time (ties: lowest index).
#include "ae/event_clustering.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace aedem::test {

inline std::vector<std::int64_t> events_by_brute_force(const ae::BreakCatalog &c, const ae::ClusteringParams &p) {
    const std::size_t n = c.size();
    const auto near = [&](std::size_t a, std::size_t b) {
        const double dx = c.x[a] - c.x[b], dy = c.y[a] - c.y[b], dz = c.z[a] - c.z[b];
        return std::abs(c.time[a] - c.time[b]) <= p.duration && dx * dx + dy * dy + dz * dz <= p.length * p.length;
    };
    std::vector<std::int64_t> component(n, -1);
    std::int64_t count = 0;
    for (std::size_t seed = 0; seed < n; ++seed) {
        if (component[seed] >= 0)
            continue;
        std::vector<std::size_t> queue{seed};
        component[seed] = count;
        for (std::size_t q = 0; q < queue.size(); ++q)
            for (std::size_t b = 0; b < n; ++b)
                if (component[b] < 0 && near(queue[q], b)) {
                    component[b] = count;
                    queue.push_back(b);
                }
        ++count;
    }
    // number the components by (earliest time, lowest index at that time)
    std::vector<std::pair<double, std::size_t>> first(static_cast<std::size_t>(count),
                                                      {std::numeric_limits<double>::infinity(), 0});
    for (std::size_t k = 0; k < n; ++k) {
        auto &f = first[static_cast<std::size_t>(component[k])];
        if (c.time[k] < f.first || (c.time[k] == f.first && k < f.second))
            f = {c.time[k], k};
    }
    std::vector<std::size_t> order(static_cast<std::size_t>(count));
    for (std::size_t e = 0; e < order.size(); ++e)
        order[e] = e;
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return first[a] < first[b]; });
    std::vector<std::int64_t> id(static_cast<std::size_t>(count));
    for (std::size_t r = 0; r < order.size(); ++r)
        id[order[r]] = static_cast<std::int64_t>(r);
    std::vector<std::int64_t> out(n);
    for (std::size_t k = 0; k < n; ++k)
        out[k] = id[static_cast<std::size_t>(component[k])];
    return out;
}

} // namespace aedem::test
