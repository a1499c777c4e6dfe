#include "app/active_sources.hpp"

#include "app/kernel_factory.hpp"
#include "sim/active_source.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace aedem {

ActiveShots fire_active_sources(const setup::Prepared &p, const Scene &scene, const SensorLayout &sensors) {
    ActiveShots out;
    const std::size_t shots = std::min(p.spec.sensors.active_sources, sensors.id.size());
    if (shots == 0 || sensors.id.size() < 2)
        return out;
    const auto start = std::chrono::steady_clock::now();
    // the bar wave speed of the particles' own material: faster than the assembly's P wave
    // (its contacts are softer than the grains), so three crossings at it are more than enough
    const double estimate = std::sqrt(p.spec.material.youngs_modulus / p.spec.specimen.density);
    out.steps = active_shot_steps(sensors, estimate, scene.dt);
    out.dt = scene.dt;
    out.speed = 0.01; // small enough to break nothing (a strain of speed / wave speed, about 1e-5 here)
    for (std::size_t k = 0; k < shots; ++k) {
        Scene copy = scene;
        const std::unique_ptr<Kernel> kernel = make_kernel(p.spec, copy, nullptr, 1, LoopSettings{});
        const ActiveShot shot = fire_active_shot(copy, *kernel, sensors, k, out.speed, out.steps);
        out.source.push_back(static_cast<std::int64_t>(k));
        out.records.insert(out.records.end(), shot.normal_velocity.begin(), shot.normal_velocity.end());
    }
    out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return out;
}

void write_active_sources(const ActiveShots &shots, std::size_t sensor_count, H5File &f) {
    if (shots.source.empty())
        return;
    const std::string g = "/sensors/active_source/";
    f.write_array(g + "source", shots.source, "1");
    f.write_array(g + "normal_velocity", shots.records, "m/s", sensor_count);
    f.write_array(g + "steps", std::vector<std::int64_t>{shots.steps}, "1");
    f.write_array(g + "dt", std::vector<double>{shots.dt}, "s");
    f.write_array(g + "speed", std::vector<double>{shots.speed}, "m/s");
    f.set_attribute(g + "normal_velocity", "meaning",
                    "shot after shot, `steps` rows each (one per step, the first one step after the pulse), one column "
                    "per sensor: the face velocity along its outward normal");
    f.set_attribute(g + "source", "rule",
                    "before loading, on a copy of the specimen as built with the platens held, the source sensor's "
                    "particle is given `speed` along its face's inward normal (a pencil-lead break); /analysis/"
                    "location/p_wave_speed is fitted to the first arrivals at the other sensors");
}

} // namespace aedem
