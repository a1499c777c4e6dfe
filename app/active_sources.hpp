#pragma once
// The array's calibration shots (sim/active_source.hpp) before a run's first
// step, written to /sensors/active_source/ of its results file.
#include "app/run_setup.hpp"
#include "io/h5_writer.hpp"
#include "sim/sensors.hpp"

#include <cstdint>
#include <vector>

namespace aedem {

// The first sensors.active_sources sensors fire in turn, each on its own copy
// of the scene (the run's own scene is not touched): call it before the run's
// kernel is made, on the scene as built (under mpirun, rank 0's whole scene,
// stepped on one rank). None when the case has no sensors or asks for no shots.
struct ActiveShots {
    std::vector<std::int64_t> source;
    std::vector<double> records; // shot after shot, steps rows of one value per sensor
    std::int64_t steps = 0;
    double dt = 0.0, speed = 0.0, seconds = 0.0;
};
ActiveShots fire_active_sources(const setup::Prepared &p, const Scene &scene, const SensorLayout &sensors);
// Into /sensors/active_source/ of the results file (nothing when there were none).
void write_active_sources(const ActiveShots &shots, std::size_t sensor_count, H5File &f);

} // namespace aedem
