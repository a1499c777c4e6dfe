#include "sim/kinetic_recorder.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <unordered_map>

namespace aedem::ae {

namespace {

// Particles bucketed by cells of edge `cell`, for the neighbourhoods of the
// breaks of one step (built only on steps that broke bonds).
struct Buckets {
    double cell;
    std::unordered_map<std::int64_t, std::vector<std::uint32_t>> items;
    static std::int64_t key(std::int64_t a, std::int64_t b, std::int64_t c) {
        return (a & 0x1fffff) | ((b & 0x1fffff) << 21) | ((c & 0x1fffff) << 42);
    }
    std::int64_t coord(double v) const {
        return static_cast<std::int64_t>(std::floor(std::clamp(v / cell, -1e6, 1e6)));
    }
    Buckets(const ParticleStore &p, double edge) : cell(edge) {
        for (std::size_t i = 0; i < p.size(); ++i)
            items[key(coord(p.x[i]), coord(p.y[i]), coord(p.z[i]))].push_back(static_cast<std::uint32_t>(i));
    }
};

} // namespace

double KineticRecorder::kinetic(const ParticleStore &p, Watch &w) {
    double sum = 0.0;
    for (std::size_t k = 0; k < w.ids.size(); ++k) {
        // the particles may have been reordered since the last reading
        if (w.index[k] >= p.size() || p.id[w.index[k]] != w.ids[k]) {
            const auto known = [&] {
                return w.ids[k] < index_of_id_.size() && p.id[index_of_id_[w.ids[k]]] == w.ids[k];
            };
            if (!known())
                index_of_id_ = index_by_id(p);
            if (!known())
                throw std::invalid_argument("kinetic recorder: a watched particle id is not in the scene");
            w.index[k] = index_of_id_[w.ids[k]];
        }
        sum += p.kinetic_energy(w.index[k]);
    }
    return sum;
}

std::vector<KineticResult> KineticRecorder::update(const Scene &s, std::size_t first) {
    const ParticleStore &p = s.particles;
    const double r2 = settings_.radius * settings_.radius;
    if (first < s.breaks.size()) {
        const Buckets b(p, std::max(settings_.radius, 1e-12));
        for (std::size_t row = first; row < s.breaks.size(); ++row) {
            const BreakRecord &br = s.breaks[row];
            Watch w{row, br.time, 0.0, 0.0, {}, {}};
            const std::int64_t cx = b.coord(br.x), cy = b.coord(br.y), cz = b.coord(br.z);
            for (std::int64_t dx = -1; dx <= 1; ++dx)
                for (std::int64_t dy = -1; dy <= 1; ++dy)
                    for (std::int64_t dz = -1; dz <= 1; ++dz) {
                        const auto it = b.items.find(Buckets::key(cx + dx, cy + dy, cz + dz));
                        if (it == b.items.end())
                            continue;
                        for (std::uint32_t i : it->second) {
                            const double ex = p.x[i] - br.x, ey = p.y[i] - br.y, ez = p.z[i] - br.z;
                            if (ex * ex + ey * ey + ez * ez > r2)
                                continue;
                            if (p.motion[i] != static_cast<std::uint8_t>(Motion::free))
                                continue;
                            w.ids.push_back(p.id[i]);
                            w.index.push_back(i);
                        }
                    }
            // ids in ascending order: the sum does not depend on the storage order
            std::vector<std::size_t> order(w.ids.size());
            for (std::size_t k = 0; k < order.size(); ++k)
                order[k] = k;
            std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t c) { return w.ids[a] < w.ids[c]; });
            Watch sorted{row, br.time, 0.0, 0.0, {}, {}};
            for (std::size_t k : order) {
                sorted.ids.push_back(w.ids[k]);
                sorted.index.push_back(w.index[k]);
            }
            sorted.baseline = sorted.peak = kinetic(p, sorted);
            watches_.push_back(std::move(sorted));
        }
    }
    std::vector<KineticResult> done;
    if (s.step % settings_.interval_steps != 0)
        return done;
    std::size_t kept = 0;
    for (std::size_t k = 0; k < watches_.size(); ++k) {
        Watch &w = watches_[k];
        w.peak = std::max(w.peak, kinetic(p, w));
        if (s.time - w.start_time >= settings_.window) {
            done.push_back({w.break_row, w.peak - w.baseline});
        } else {
            if (kept != k)
                watches_[kept] = std::move(w);
            ++kept;
        }
    }
    watches_.resize(kept);
    return done;
}

std::vector<KineticResult> KineticRecorder::finish() {
    std::vector<KineticResult> done;
    for (const Watch &w : watches_)
        done.push_back({w.break_row, w.peak - w.baseline});
    watches_.clear();
    return done;
}

void KineticRecorder::save(std::map<std::string, std::vector<double>> &reals,
                           std::map<std::string, std::vector<std::uint32_t>> &ids) const {
    std::vector<double> row, start, base, peak;
    std::vector<std::uint32_t> count, members;
    for (const Watch &w : watches_) {
        row.push_back(static_cast<double>(w.break_row));
        start.push_back(w.start_time);
        base.push_back(w.baseline);
        peak.push_back(w.peak);
        count.push_back(static_cast<std::uint32_t>(w.ids.size()));
        members.insert(members.end(), w.ids.begin(), w.ids.end());
    }
    reals["kinetic_row"] = row;
    reals["kinetic_start"] = start;
    reals["kinetic_baseline"] = base;
    reals["kinetic_peak"] = peak;
    ids["kinetic_count"] = count;
    ids["kinetic_members"] = members;
}

void KineticRecorder::restore(const std::map<std::string, std::vector<double>> &reals,
                              const std::map<std::string, std::vector<std::uint32_t>> &ids) {
    const auto get = [](const auto &m, const char *name) -> const auto & {
        const auto it = m.find(name);
        if (it == m.end())
            throw std::invalid_argument(std::string("kinetic recorder state: ") + name + " is missing");
        return it->second;
    };
    const auto &row = get(reals, "kinetic_row");
    const auto &start = get(reals, "kinetic_start");
    const auto &base = get(reals, "kinetic_baseline");
    const auto &peak = get(reals, "kinetic_peak");
    const auto &count = get(ids, "kinetic_count");
    const auto &members = get(ids, "kinetic_members");
    const std::size_t n = row.size();
    if (start.size() != n || base.size() != n || peak.size() != n || count.size() != n)
        throw std::invalid_argument("kinetic recorder state: arrays differ in length");
    watches_.clear();
    std::size_t at = 0;
    for (std::size_t k = 0; k < n; ++k) {
        if (!(row[k] >= 0.0 && row[k] < 1e15) || !std::isfinite(start[k]) || !std::isfinite(base[k]) ||
            !std::isfinite(peak[k]) || count[k] > members.size() - at)
            throw std::invalid_argument("kinetic recorder state: a watch is malformed");
        Watch w{static_cast<std::uint64_t>(row[k]), start[k], base[k], peak[k], {}, {}};
        w.ids.assign(members.begin() + static_cast<std::ptrdiff_t>(at),
                     members.begin() + static_cast<std::ptrdiff_t>(at + count[k]));
        w.index.assign(w.ids.size(), 0xffffffffu); // looked up at the first reading
        at += count[k];
        watches_.push_back(std::move(w));
    }
}

} // namespace aedem::ae
