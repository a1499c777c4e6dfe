#include "sim/active_source.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace aedem {

ActiveShot fire_active_shot(Scene &scene, Kernel &kernel, const SensorLayout &sensors, std::size_t source, double speed,
                            std::int64_t steps) {
    if (source >= sensors.id.size() || sensors.normal.size() != sensors.id.size())
        throw std::invalid_argument("active source: no such sensor");
    for (Platen &p : scene.platens)
        p.velocity = {0.0, 0.0, 0.0};
    ParticleStore &p = scene.particles;
    const std::vector<std::uint32_t> index_of_id = index_by_id(p);
    const std::size_t i = index_of_id.at(sensors.id[source]);
    const Vec3d v = -speed * sensors.normal[source];
    p.vx[i] += v.x;
    p.vy[i] += v.y;
    p.vz[i] += v.z;
    ActiveShot shot;
    shot.source = source;
    shot.dt = scene.dt;
    SensorRecorder recorder(sensors);
    std::vector<double> ke, vn;
    shot.normal_velocity.reserve(static_cast<std::size_t>(std::max<std::int64_t>(steps, 0)) * sensors.id.size());
    for (std::int64_t k = 0; k < steps; ++k) {
        (void)kernel.step(scene, false);
        recorder.record(scene.particles, ke, vn);
        shot.normal_velocity.insert(shot.normal_velocity.end(), vn.begin(), vn.end());
    }
    return shot;
}

std::int64_t active_shot_steps(const SensorLayout &sensors, double speed_estimate, double dt) {
    const double span = sensor_span(sensors.position);
    if (!(speed_estimate > 0.0) || !(dt > 0.0))
        return 0;
    return static_cast<std::int64_t>(std::ceil(3.0 * span / speed_estimate / dt));
}

} // namespace aedem
