#include "sim/sensors.hpp"

#include <algorithm>
#include <limits>

namespace aedem {

namespace {
double coordinate(const ParticleStore &p, std::size_t i, int axis) {
    return axis == 0 ? p.x[i] : axis == 1 ? p.y[i] : p.z[i];
}
} // namespace

SensorLayout choose_sensors(const ParticleStore &p, std::size_t count, int axis, double face_diameter) {
    SensorLayout out;
    const std::size_t n = p.size();
    if (n == 0 || count == 0)
        return out;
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
    out.face_diameter = face_diameter > 0.0 ? face_diameter : 4.0 * rsum / static_cast<double>(n);
    std::vector<std::size_t> candidates;
    for (std::size_t i = 0; i < n; ++i) {
        if (p.motion[i] != static_cast<std::uint8_t>(Motion::free))
            continue;
        bool on_face = false;
        for (int a = 0; a < 3; ++a) {
            if (a == axis)
                continue;
            const double c = coordinate(p, i, a);
            on_face = on_face || c - p.radius[i] <= lo[a] + tolerance || c + p.radius[i] >= hi[a] - tolerance;
        }
        if (on_face)
            candidates.push_back(i);
    }
    // ids, not indices, break ties: the choice does not depend on the storage order
    std::sort(candidates.begin(), candidates.end(), [&](std::size_t a, std::size_t b) { return p.id[a] < p.id[b]; });
    if (candidates.empty())
        return out;
    const int face_axis = axis == 0 ? 1 : 0;
    Vec3d target{0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), 0.5 * (lo[2] + hi[2])};
    (face_axis == 0 ? target.x : target.y) = hi[face_axis];
    std::vector<double> nearest(candidates.size(), std::numeric_limits<double>::max());
    std::size_t pick = 0;
    double best = std::numeric_limits<double>::max();
    for (std::size_t q = 0; q < candidates.size(); ++q) {
        const double d = norm2(p.position(candidates[q]) - target);
        if (d < best) {
            best = d;
            pick = q;
        }
    }
    const std::size_t wanted = std::min(count, candidates.size());
    while (out.id.size() < wanted) {
        const std::size_t i = candidates[pick];
        out.id.push_back(p.id[i]);
        out.position.push_back(p.position(i));
        // the lateral face it is nearest to
        double gap = std::numeric_limits<double>::max();
        Vec3d normal{};
        for (int a = 0; a < 3; ++a) {
            if (a == axis)
                continue;
            const double c = coordinate(p, i, a);
            for (const double side : {-1.0, 1.0}) {
                const double g = side > 0 ? hi[a] - (c + p.radius[i]) : (c - p.radius[i]) - lo[a];
                if (g < gap) {
                    gap = g;
                    normal = Vec3d{};
                    (a == 0 ? normal.x : a == 1 ? normal.y : normal.z) = side;
                }
            }
        }
        out.normal.push_back(normal);
        // the face: candidates on the same face within the face's radius, in the face's plane
        out.face_start.push_back(static_cast<std::uint32_t>(out.face_id.size()));
        const int face_axis_k = std::abs(normal.x) > 0.5 ? 0 : std::abs(normal.y) > 0.5 ? 1 : 2;
        const double side = face_axis_k == 0 ? normal.x : face_axis_k == 1 ? normal.y : normal.z;
        const double radius2 = 0.25 * out.face_diameter * out.face_diameter;
        for (std::size_t q : candidates) {
            const double c = coordinate(p, q, face_axis_k);
            const bool same_face = side > 0 ? c + p.radius[q] >= hi[face_axis_k] - tolerance
                                            : c - p.radius[q] <= lo[face_axis_k] + tolerance;
            Vec3d d = p.position(q) - p.position(i);
            (face_axis_k == 0 ? d.x : face_axis_k == 1 ? d.y : d.z) = 0.0;
            if (q == i || (same_face && norm2(d) <= radius2))
                out.face_id.push_back(p.id[q]);
        }
        double far = -1.0;
        std::size_t next = pick;
        for (std::size_t q = 0; q < candidates.size(); ++q) {
            nearest[q] = std::min(nearest[q], norm2(p.position(candidates[q]) - p.position(i)));
            if (nearest[q] > far) {
                far = nearest[q];
                next = q;
            }
        }
        pick = next;
    }
    out.face_start.push_back(static_cast<std::uint32_t>(out.face_id.size()));
    return out;
}

double sensor_span(const std::vector<Vec3d> &positions) {
    double span = 0.0;
    for (const Vec3d &a : positions)
        for (const Vec3d &b : positions)
            span = std::max(span, norm(a - b));
    return span;
}

SensorRecorder::SensorRecorder(const SensorLayout &layout)
    : id_(layout.id), index_(layout.id.size(), 0), normal_(layout.normal), face_start_(layout.face_start),
      face_id_(layout.face_id), face_index_(layout.face_id.size(), 0) {
    normal_.resize(id_.size());
    if (face_start_.size() != id_.size() + 1) { // a layout without faces: each sensor is its own face
        face_start_.clear();
        face_id_ = id_;
        for (std::uint32_t k = 0; k <= id_.size(); ++k)
            face_start_.push_back(k);
        face_index_.assign(face_id_.size(), 0);
    }
}

void SensorRecorder::look_up(const ParticleStore &p) {
    // The particles may have been reordered since the last call: look them up again then.
    bool current = true;
    for (std::size_t k = 0; k < id_.size() && current; ++k)
        current = index_[k] < p.size() && p.id[index_[k]] == id_[k];
    for (std::size_t k = 0; k < face_id_.size() && current; ++k)
        current = face_index_[k] < p.size() && p.id[face_index_[k]] == face_id_[k];
    if (current)
        return;
    const std::vector<std::uint32_t> index_of_id = index_by_id(p);
    for (std::size_t k = 0; k < id_.size(); ++k)
        index_[k] = index_of_id[id_[k]];
    for (std::size_t k = 0; k < face_id_.size(); ++k)
        face_index_[k] = index_of_id[face_id_[k]];
}

void SensorRecorder::record(const ParticleStore &p, std::vector<double> &ke, std::vector<double> &vn) {
    look_up(p);
    ke.resize(id_.size());
    vn.resize(id_.size());
    for (std::size_t k = 0; k < id_.size(); ++k) {
        ke[k] = p.kinetic_energy(index_[k]);
        double momentum = 0.0, mass = 0.0;
        for (std::uint32_t q = face_start_[k]; q < face_start_[k + 1]; ++q) {
            const std::size_t i = face_index_[q];
            momentum += p.mass[i] * dot(p.velocity(i), normal_[k]);
            mass += p.mass[i];
        }
        vn[k] = mass > 0.0 ? momentum / mass : 0.0;
    }
}

} // namespace aedem
