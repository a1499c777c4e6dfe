#include "ae/event_clustering.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <set>
#include <unordered_map>

namespace aedem::ae {

namespace {

struct UnionFind {
    std::vector<std::size_t> parent;
    explicit UnionFind(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
    std::size_t find(std::size_t a) {
        while (parent[a] != a)
            a = parent[a] = parent[parent[a]];
        return a;
    }
    // The smaller root wins, so the labelling does not depend on the union order.
    void unite(std::size_t a, std::size_t b) {
        a = find(a);
        b = find(b);
        if (a != b)
            parent[std::max(a, b)] = std::min(a, b);
    }
};

bool linked(const BreakCatalog &c, std::size_t a, std::size_t b, const ClusteringParams &p) {
    const double dx = c.x[a] - c.x[b], dy = c.y[a] - c.y[b], dz = c.z[a] - c.z[b];
    return std::abs(c.time[a] - c.time[b]) <= p.duration && dx * dx + dy * dy + dz * dz <= p.length * p.length;
}

// Groups by union-find roots over the time-sorted order.
EventCatalog collect(const BreakCatalog &c, const std::vector<std::size_t> &order, UnionFind &uf) {
    EventCatalog out;
    const std::size_t n = c.size();
    out.event_of_break.assign(n, -1);
    std::unordered_map<std::size_t, std::int64_t> id_of_root;
    std::vector<std::set<std::uint32_t>> particles;
    for (std::size_t k : order) {
        const std::size_t root = uf.find(k);
        auto [it, fresh] = id_of_root.emplace(root, static_cast<std::int64_t>(out.events.size()));
        if (fresh) {
            AeEvent e;
            e.id = it->second;
            e.start_time = c.time[k];
            out.events.push_back(e);
            particles.emplace_back();
        }
        AeEvent &e = out.events[static_cast<std::size_t>(it->second)];
        out.event_of_break[k] = e.id;
        e.end_time = std::max(e.end_time, c.time[k]);
        ++e.break_count;
        e.x += c.x[k];
        e.y += c.y[k];
        e.z += c.z[k];
        e.energy += c.energy[k];
        e.energy_max = std::max(e.energy_max, c.energy[k]);
        (c.mode.empty() || c.mode[k] == 0 ? e.tensile : e.shear) += 1;
        if (!c.i.empty()) {
            particles[static_cast<std::size_t>(e.id)].insert(c.i[k]);
            particles[static_cast<std::size_t>(e.id)].insert(c.j[k]);
        }
    }
    // growth rows: group the time-ordered breaks by event
    std::vector<std::vector<std::size_t>> members(out.events.size());
    for (std::size_t k : order)
        members[static_cast<std::size_t>(out.event_of_break[k])].push_back(k);
    for (std::size_t ev = 0; ev < members.size(); ++ev) {
        std::set<std::uint32_t> seen;
        std::int64_t broken = 0;
        for (std::size_t k : members[ev]) {
            if (!c.i.empty()) {
                seen.insert(c.i[k]);
                seen.insert(c.j[k]);
            }
            out.growth.event.push_back(static_cast<std::int64_t>(ev));
            out.growth.time.push_back(c.time[k] - out.events[ev].start_time);
            out.growth.particles.push_back(static_cast<std::int64_t>(seen.size()));
            out.growth.breaks.push_back(++broken);
        }
    }
    for (AeEvent &e : out.events) {
        const double m = static_cast<double>(e.break_count);
        e.x /= m;
        e.y /= m;
        e.z /= m;
        e.particle_count = static_cast<std::int64_t>(particles[static_cast<std::size_t>(e.id)].size());
    }
    return out;
}

std::vector<std::size_t> time_order(const BreakCatalog &c) {
    std::vector<std::size_t> order(c.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return c.time[a] < c.time[b]; });
    return order;
}

} // namespace

EventCatalog cluster_breaks(const BreakCatalog &c, const ClusteringParams &p) {
    const std::vector<std::size_t> order = time_order(c);
    UnionFind uf(c.size());
    const double cell = p.length > 0.0 ? p.length : 1.0;
    // Far-off coordinates (a lab catalogue may hold anything finite) share the
    // outermost cells instead of overflowing the cast; `linked` still compares
    // exact distances, so sharing a cell merges nothing.
    const auto coord = [cell](double v) {
        constexpr double limit = 4.0e18; // below 2^62: a neighbour's index +-1 cannot overflow either
        const double q = std::floor(v / cell);
        return static_cast<std::int64_t>(q < -limit ? -limit : (q > limit ? limit : q));
    };
    const auto key = [](std::int64_t a, std::int64_t b, std::int64_t d) {
        return (static_cast<std::uint64_t>(a) * 73856093ULL) ^ (static_cast<std::uint64_t>(b) * 19349663ULL) ^
               (static_cast<std::uint64_t>(d) * 83492791ULL);
    };
    struct Bucket {
        std::vector<std::size_t> items; // time-sorted
        std::size_t first = 0;          // items before it left the window
        std::int64_t cx, cy, cz;
    };
    std::unordered_map<std::uint64_t, std::vector<Bucket>> grid;
    for (std::size_t k : order) {
        const std::int64_t cx = coord(c.x[k]), cy = coord(c.y[k]), cz = coord(c.z[k]);
        for (std::int64_t dz = -1; dz <= 1; ++dz)
            for (std::int64_t dy = -1; dy <= 1; ++dy)
                for (std::int64_t dx = -1; dx <= 1; ++dx) {
                    auto it = grid.find(key(cx + dx, cy + dy, cz + dz));
                    if (it == grid.end())
                        continue;
                    for (Bucket &b : it->second) {
                        if (b.cx != cx + dx || b.cy != cy + dy || b.cz != cz + dz)
                            continue; // hash collision
                        while (b.first < b.items.size() && c.time[k] - c.time[b.items[b.first]] > p.duration)
                            ++b.first;
                        for (std::size_t q = b.first; q < b.items.size(); ++q)
                            if (linked(c, k, b.items[q], p))
                                uf.unite(k, b.items[q]);
                    }
                }
        std::vector<Bucket> &slot = grid[key(cx, cy, cz)];
        auto own = std::find_if(slot.begin(), slot.end(),
                                [&](const Bucket &b) { return b.cx == cx && b.cy == cy && b.cz == cz; });
        if (own == slot.end()) {
            slot.push_back(Bucket{{}, 0, cx, cy, cz});
            own = slot.end() - 1;
        }
        own->items.push_back(k);
    }
    return collect(c, order, uf);
}

} // namespace aedem::ae
