#include "app/active_sources.hpp"

#include "app/kernel_factory.hpp"
#include "sim/active_source.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace aedem {

double record_active_sources(const setup::Prepared &p, const Scene &scene, const SensorLayout &sensors, H5File &f) {
    const std::size_t shots = std::min(p.spec.sensors.active_sources, sensors.id.size());
    if (shots == 0 || sensors.id.size() < 2)
        return 0.0;
    const auto start = std::chrono::steady_clock::now();
    // the bar wave speed of the particles' own material: faster than the assembly's P wave
    // (its contacts are softer than the grains), so three crossings at it are more than enough
    const double estimate = std::sqrt(p.spec.material.youngs_modulus / p.spec.specimen.density);
    const std::int64_t steps = active_shot_steps(sensors, estimate, scene.dt);
    std::vector<std::int64_t> source;
    std::vector<double> records;
    for (std::size_t k = 0; k < shots; ++k) {
        Scene copy = scene;
        const std::unique_ptr<Kernel> kernel = make_kernel(p.spec, copy, nullptr, 1, LoopSettings{});
        // small enough to break nothing (a strain of speed / wave speed, about 1e-5 here), large beside round-off
        const ActiveShot shot = fire_active_shot(copy, *kernel, sensors, k, 0.01, steps);
        source.push_back(static_cast<std::int64_t>(k));
        records.insert(records.end(), shot.normal_velocity.begin(), shot.normal_velocity.end());
    }
    const std::string g = "/sensors/active_source/";
    f.write_array(g + "source", source, "1");
    f.write_array(g + "normal_velocity", records, "m/s", sensors.id.size());
    f.write_array(g + "steps", std::vector<std::int64_t>{steps}, "1");
    f.write_array(g + "dt", std::vector<double>{scene.dt}, "s");
    f.write_array(g + "speed", std::vector<double>{0.01}, "m/s");
    f.set_attribute(g + "normal_velocity", "meaning",
                    "shot after shot, `steps` rows each (one per step, the first one step after the pulse), one column "
                    "per sensor: the face velocity along its outward normal");
    f.set_attribute(g + "source", "rule",
                    "before loading, on a copy of the specimen as built with the platens held, the source sensor's "
                    "particle is given `speed` along its face's inward normal (a pencil-lead break); /analysis/"
                    "location/p_wave_speed is fitted to the first arrivals at the other sensors");
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

} // namespace aedem
