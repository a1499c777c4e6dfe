#pragma once
// A loading mode as the stepping loop sees it: what it does to the scene
// before each step, when the test has ended, what of it a checkpoint keeps,
// and its columns of a sample. One file per mode (monotonic.cpp, cyclic.cpp,
// confined.cpp, lateral_servo.cpp; direct tension and the Brazilian disc are monotonic on their
// own frames), made by make_load_protocol from the loop's settings.
#include "sim/simulation.hpp"

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace aedem {

class LoadProtocol {
  public:
    virtual ~LoadProtocol() = default;
    // Before each step: sets the loading for it (platen or wall speeds).
    // False: the test ended here, before the step.
    virtual bool drive(Scene &s, const LoadFrame &f) = 0;
    // Asked before each step: the test goes on. `total`: LoopSettings::total_steps.
    virtual bool going(const Scene &s, const LoadFrame &f, std::int64_t total) const = 0;
    // What changes during the test, into the loop's state (a checkpoint, a pause).
    virtual void save(LoopState &) const {}
    // The protocol's columns of a sample (cycle, loading direction, stage).
    virtual void label(Observables &) const {}
};

// The array `name` a protocol saved (a resumed run's state, or a paused one's), or null in a fresh test.
inline const std::vector<double> *saved_array(const LoopState &state, const std::string &name) {
    const auto it = state.protocol.reals.find(name);
    return it == state.protocol.reals.end() ? nullptr : &it->second;
}

std::unique_ptr<LoadProtocol> make_monotonic_protocol();
std::unique_ptr<LoadProtocol> make_cyclic_protocol(const CyclicLoading &cycles, const LoopState &state);
std::unique_ptr<LoadProtocol> make_confined_protocol(const ConfinementSettings &settings, const LoopState &state);
std::unique_ptr<LoadProtocol> make_lateral_servo_protocol(const LateralServoSettings &settings, const LoopState &state);

// The protocol the settings ask for, restored from `state` (a resumed run's).
std::unique_ptr<LoadProtocol> make_load_protocol(const LoopSettings &settings, const LoopState &state);

} // namespace aedem
