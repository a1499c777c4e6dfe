#pragma once
// The wave speed measured the way a laboratory calibrates its array before a
// test: a pulse made at one transducer (a pencil-lead break) is timed at the
// others. Here a velocity given to one sensor particle, into the specimen,
// with the specimen at rest and the platens held; the sensors' face velocities
// are recorded at every step. The picking and the fit are the analysis's
// (ae/wave_speed.hpp), so a results file can be analysed again.
#include "kernels/kernel.hpp"
#include "sim/sensors.hpp"

#include <cstdint>
#include <vector>

namespace aedem {

struct ActiveShot {
    std::size_t source = 0;              // the sensor whose particle was given the pulse
    double dt = 0.0;                     // s, the interval of the records
    std::vector<double> normal_velocity; // [step][sensor] (m/s), the first row one step after the pulse
};

// One shot on `scene` (a copy the caller made: it is changed) stepped by
// `kernel` (made for that copy) for `steps` steps. The source particle's
// velocity becomes `speed` along its face's inward normal; the platens are
// held where they are.
ActiveShot fire_active_shot(Scene &scene, Kernel &kernel, const SensorLayout &sensors, std::size_t source, double speed,
                            std::int64_t steps);

// Steps that let a pulse cross the sensor array three times at `speed_estimate`
// (m/s): room for a speed a third of the estimate, and for the pick after the arrival.
std::int64_t active_shot_steps(const SensorLayout &sensors, double speed_estimate, double dt);

} // namespace aedem
