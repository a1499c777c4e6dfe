#pragma once
// The array's calibration shots (sim/active_source.hpp) before a run's first
// step, written to /sensors/active_source/ of its results file.
#include "app/run_setup.hpp"
#include "io/h5_writer.hpp"
#include "sim/sensors.hpp"

namespace aedem {

// The first sensors.active_sources sensors fire in turn, each on its own copy
// of the scene as built (the run's own scene is not touched). Nothing when the
// case has no sensors or asks for no shots. Seconds of wall time spent.
double record_active_sources(const setup::Prepared &p, const Scene &scene, const SensorLayout &sensors, H5File &f);

} // namespace aedem
