#include "sim/sensors.hpp"

#include <algorithm>
#include <limits>

namespace aedem {

namespace {
double coordinate(const ParticleStore &p, std::size_t i, int axis) { return axis == 0 ? p.x[i] : axis == 1 ? p.y[i] : p.z[i]; }
} // namespace

SensorLayout choose_sensors(const ParticleStore &p, std::size_t count, int axis) {
    SensorLayout out;
    const std::size_t n = p.size();
    if (n == 0 || count == 0) return out;
    double lo[3], hi[3], rsum = 0.0;
    for (int a = 0; a < 3; ++a) {
        lo[a] = std::numeric_limits<double>::max();
        hi[a] = std::numeric_limits<double>::lowest();
    }
    for (std::size_t i = 0; i < n; ++i) {
        rsum += p.radius[i];
        for (int a = 0; a < 3; ++a) {
            lo[a] = std::min(lo[a], coordinate(p, i, a) - p.radius[i]);
            hi[a] = std::max(hi[a], coordinate(p, i, a) + p.radius[i]);
        }
    }
    const double tolerance = 0.5 * rsum / static_cast<double>(n);
    std::vector<std::size_t> candidates;
    for (std::size_t i = 0; i < n; ++i) {
        if (p.motion[i] != static_cast<std::uint8_t>(Motion::free)) continue;
        bool on_face = false;
        for (int a = 0; a < 3; ++a) {
            if (a == axis) continue;
            const double c = coordinate(p, i, a);
            on_face = on_face || c - p.radius[i] <= lo[a] + tolerance || c + p.radius[i] >= hi[a] - tolerance;
        }
        if (on_face) candidates.push_back(i);
    }
    // ids, not indices, break ties: the choice does not depend on the storage order
    std::sort(candidates.begin(), candidates.end(), [&](std::size_t a, std::size_t b) { return p.id[a] < p.id[b]; });
    if (candidates.empty()) return out;
    const int face_axis = axis == 0 ? 1 : 0;
    Vec3d target{0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), 0.5 * (lo[2] + hi[2])};
    (face_axis == 0 ? target.x : target.y) = hi[face_axis];
    std::vector<double> nearest(candidates.size(), std::numeric_limits<double>::max());
    std::size_t pick = 0;
    double best = std::numeric_limits<double>::max();
    for (std::size_t q = 0; q < candidates.size(); ++q) {
        const double d = norm2(p.position(candidates[q]) - target);
        if (d < best) { best = d; pick = q; }
    }
    while (out.id.size() < std::min(count, candidates.size())) {
        const std::size_t i = candidates[pick];
        out.id.push_back(p.id[i]);
        out.position.push_back(p.position(i));
        double far = -1.0;
        std::size_t next = pick;
        for (std::size_t q = 0; q < candidates.size(); ++q) {
            nearest[q] = std::min(nearest[q], norm2(p.position(candidates[q]) - p.position(i)));
            if (nearest[q] > far) { far = nearest[q]; next = q; }
        }
        pick = next;
    }
    return out;
}

SensorRecorder::SensorRecorder(const SensorLayout &layout) : id_(layout.id), index_(layout.id.size(), 0) {}

void SensorRecorder::record(const ParticleStore &p, std::vector<double> &ke) {
    // The particles may have been reordered since the last call: look them up again then.
    bool current = true;
    for (std::size_t k = 0; k < id_.size() && current; ++k) current = index_[k] < p.size() && p.id[index_[k]] == id_[k];
    if (!current) {
        const std::vector<std::uint32_t> index_of_id = index_by_id(p);
        for (std::size_t k = 0; k < id_.size(); ++k) index_[k] = index_of_id[id_[k]];
    }
    ke.resize(id_.size());
    for (std::size_t k = 0; k < id_.size(); ++k) {
        const std::size_t i = index_[k];
        ke[k] = p.kinetic_energy(i);
    }
}

} // namespace aedem
