#pragma once
// Loading protocols (model.md §5): monotonic compression, or load-unload-reload
// cycles to given strain or stress levels, as laboratories do to see the
// Kaiser effect. The controller is asked before every step what the top
// platen's downward speed is; it only reads the measured strain and stress.
#include <cstdint>
#include <vector>

namespace aedem {

struct CyclicLoading {
    enum class Control { strain, stress };
    Control control = Control::strain;
    std::vector<double> peaks;        // strain levels (1) or stresses (Pa), increasing
    double unload_stress_ratio = 0.1; // unload until the stress is this fraction of the leg's peak stress
    double load_speed = 0.03;         // m/s, downward
    double unload_speed = 0.03;       // m/s, upward
    double final_strain = 0.025;      // after the last cycle: load to this strain
};

class LoadController {
  public:
    explicit LoadController(const CyclicLoading &protocol) : p_(protocol) {}
    // The top platen's downward speed for the next step (negative: unloading).
    double speed(double strain, double stress);
    bool done() const { return done_; }
    int cycle() const { return cycle_; } // 0 on first loading, n on the n-th reload
    bool unloading() const { return unloading_; }

    // Everything that changes during a test (checkpoints save and restore it).
    struct State {
        int cycle = 0;
        bool unloading = false, done = false;
        double leg_peak_stress = 0.0;
    };
    State state() const { return {cycle_, unloading_, done_, leg_peak_stress_}; }
    void restore(const State &s) {
        cycle_ = s.cycle;
        unloading_ = s.unloading;
        done_ = s.done;
        leg_peak_stress_ = s.leg_peak_stress;
    }

  private:
    CyclicLoading p_;
    int cycle_ = 0;
    bool unloading_ = false, done_ = false;
    double leg_peak_stress_ = 0.0;
};

} // namespace aedem
