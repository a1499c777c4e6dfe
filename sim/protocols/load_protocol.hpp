#pragma once
// A loading mode as the stepping loop sees it: what it does to the scene
// before each step, when the test has ended, what of it a checkpoint keeps,
// and its columns of a sample. One file per mode (sim/protocols/*.cpp)
// declares a LoadingMode: its name in loading.protocol, its keys, how it
// checks and binds a case, its test kind; load_protocol.cpp lists them. The confined test (confined.cpp) is made
// from the confinement's settings, direct tension and the Brazilian disc are
// monotonic on their own frames.
#include "core/case_keys.hpp"
#include "sim/simulation.hpp"

#include <cstdint>
#include <functional>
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

// The axial stress a servo reads: the mean of the two platens' (Pa, compression positive).
inline double mean_platen_stress(const Scene &s, const LoadFrame &f) {
    return 0.5 * (platen_stress(s, f, f.top) + platen_stress(s, f, f.bottom));
}

// Both platens at `fraction` of their nominal speeds towards each other (negative: apart).
inline void set_platen_speeds(Scene &s, const LoadFrame &f, double top_speed, double bottom_speed, double fraction) {
    s.platens[static_cast<std::size_t>(f.top)].velocity = Vec3d{0, 0, -top_speed * fraction};
    s.platens[static_cast<std::size_t>(f.bottom)].velocity = Vec3d{0, 0, bottom_speed * fraction};
}

// The loading as the case states it, for a mode to check and read its keys.
struct LoadingCase {
    const KeyValues &keys;
    bool platens = true;                        // platens.enabled
    bool tension = false;                       // loading.mode = "direct_tension"
    bool confined = false;                      // confinement.pressure > 0
    double top_speed = 0.0, bottom_speed = 0.0; // m/s, the platens' nominal speeds towards each other
    double final_strain = 0.0;                  // loading.final_strain
    double end_time = 0.0;                      // loading.end_time (0: the test ends at its strain)
};

// What a mode that servo-controls both platens in unconfined compression and
// ends by its own rule refuses: no platens, direct tension, confinement, an
// end time (`ends` says what ends it instead). Fails naming the key.
void require_platen_servo(const LoadingCase &c, const std::string &name, const std::string &ends);

// A mode placed on the specimen's frame: the test's estimated duration (the
// progress, and a runaway's stop at a multiple of it) and its protocol,
// made fresh or from a saved state.
struct FramedLoading {
    double end_time = 0.0; // s
    ProtocolMaker make;
};

// A mode bound to a case (its keys read and checked): placed on the frame
// once the specimen is built. `planned_end`: loading.end_time, else the
// time the platens (or grips) take to the final strain at their nominal
// speeds. Throws std::invalid_argument for a frame it cannot run on (the
// message says why).
using BoundLoading = std::function<FramedLoading(const LoadFrame &frame, double planned_end)>;

struct LoadingMode {
    std::string name;                          // its loading.protocol value
    std::string help;                          // its line in loading.protocol's help
    std::string test_kind;                     // /parameters/test_kind ("": the frame's, as for monotonic loading)
    std::string one_rank;                      // not empty: why it runs on one rank only (refused under mpirun)
    std::vector<KeyDef> keys;                  // its own keys
    BoundLoading (*bind)(const LoadingCase &); // fails through LoadingCase::keys, naming the key
};

// Every mode, monotonic first.
const std::vector<LoadingMode> &loading_modes();
// The mode of that name (one of loading_modes(); the case table allows no other).
const LoadingMode &find_loading_mode(const std::string &name);

std::unique_ptr<LoadProtocol> make_monotonic_protocol();
std::unique_ptr<LoadProtocol> make_confined_protocol(const ConfinementSettings &settings, const LoopState &state);

// The protocol the settings ask for, restored from `state` (a resumed run's):
// the confined test's, else the bound mode's, else monotonic loading.
std::unique_ptr<LoadProtocol> make_load_protocol(const LoopSettings &settings, const LoopState &state);

} // namespace aedem
