// Load-unload-reload cycles (model.md §5, the Kaiser effect): before each
// step the controller sets the top platen's speed from the measured strain
// and stress; the test ends when the last cycle's final loading is done
// (or at 20 x the estimated steps, a runaway's stop).
#include "sim/protocols/load_protocol.hpp"

#include <cmath>
#include <stdexcept>

namespace aedem {

namespace {

class Cyclic final : public LoadProtocol {
  public:
    Cyclic(const CyclicLoading &cycles, const LoopState &state) : controller_(cycles) {
        const std::vector<double> *saved = saved_array(state, "controller");
        if (!saved)
            return; // a fresh test
        const std::vector<double> &c = *saved;
        if (c.size() != 4 || !(c[0] >= 0.0 && c[0] < 1e9 && c[0] == std::floor(c[0])) || !std::isfinite(c[3]))
            throw std::invalid_argument("the cyclic protocol's state (controller) is invalid");
        controller_.restore(LoadController::State{static_cast<int>(c[0]), c[1] != 0.0, c[2] != 0.0, c[3]});
    }
    bool drive(Scene &s, const LoadFrame &f) override {
        const double stress = mean_platen_stress(s, f);
        s.platens[static_cast<std::size_t>(f.top)].velocity =
            Vec3d{0, 0, -controller_.speed(platen_strain(s, f), stress)};
        return !controller_.done();
    }
    bool going(const Scene &s, const LoadFrame &, std::int64_t total) const override {
        return !controller_.done() && s.step < 20 * total;
    }
    // cycle, unloading, done, the leg's peak stress (Pa)
    void save(LoopState &state) const override {
        const LoadController::State c = controller_.state();
        state.protocol.reals["controller"] = {static_cast<double>(c.cycle), c.unloading ? 1.0 : 0.0, c.done ? 1.0 : 0.0,
                                              c.leg_peak_stress};
    }
    void label(Observables &obs) const override {
        obs.cycle = controller_.cycle();
        obs.loading = controller_.unloading() ? -1.0 : 1.0;
    }

  private:
    LoadController controller_;
};

std::vector<KeyDef> cyclic_keys() {
    return {
        keys::text("loading.cycle_control", "\"strain\"", {"strain", "stress"},
                   "cyclic: the cycle peaks are strains or stresses"),
        keys::reals("loading.cycle_peaks", "1 or Pa", 0.0, 1e12, true, "[]",
                    "cyclic: increasing peak levels of the cycles (strain, or stress in Pa)"),
        keys::real("loading.unload_stress_ratio", "1", 0.0, 1.0, "0.1",
                   "cyclic: unload until the stress falls to this fraction of the cycle's peak"),
        keys::positive("loading.unload_velocity", "m/s", 1e5, "0.03",
                       "cyclic: upward speed of the top platen while unloading"),
    };
}

BoundLoading bind_cyclic(const LoadingCase &c) {
    const KeyValues &k = c.keys;
    if (c.tension)
        k.fail("loading.mode", "direct tension and a cyclic protocol are not combined");
    if (c.confined)
        k.fail("confinement.pressure", "confinement and a cyclic protocol are not combined");
    if (!c.platens)
        k.fail("loading.protocol", "\"cyclic\" needs the platens");
    if (c.end_time > 0.0)
        k.fail("loading.end_time", "a cyclic protocol ends at loading.final_strain");
    CyclicLoading p;
    p.control =
        k.text("loading.cycle_control") == "stress" ? CyclicLoading::Control::stress : CyclicLoading::Control::strain;
    p.peaks = k.reals("loading.cycle_peaks");
    p.unload_stress_ratio = k.real("loading.unload_stress_ratio");
    p.unload_speed = k.real("loading.unload_velocity");
    p.load_speed = c.top_speed;
    p.final_strain = c.final_strain;
    if (p.peaks.empty())
        k.fail("loading.protocol", "\"cyclic\" needs loading.cycle_peaks with at least one peak");
    for (std::size_t i = 1; i < p.peaks.size(); ++i)
        if (!(p.peaks[i] > p.peaks[i - 1]))
            k.fail("loading.cycle_peaks", "the peaks must increase");
    if (p.control == CyclicLoading::Control::strain && p.peaks.back() >= p.final_strain)
        k.fail("loading.cycle_peaks", "strain peaks must stay below loading.final_strain");
    if (!(c.top_speed > 0.0))
        k.fail("platens.top_velocity", "must be > 0 for a cyclic protocol");
    if (c.bottom_speed != 0.0)
        k.fail("platens.bottom_velocity", "must be 0 for a cyclic protocol");
    return [p](const LoadFrame &frame, double) {
        // estimate for progress: every strain peak loaded and about unloaded again
        double travel = p.final_strain;
        if (p.control == CyclicLoading::Control::strain)
            for (double peak : p.peaks)
                travel += 2.0 * peak * (p.load_speed / p.unload_speed + 1.0) / 2.0;
        else
            travel *= 2.0;
        return FramedLoading{travel * frame.initial_height / p.load_speed,
                             [p](const LoopState &state) { return std::make_unique<Cyclic>(p, state); }};
    };
}

} // namespace

LoadingMode cyclic_mode() {
    return {"cyclic",
            "load-unload-reload cycles to loading.cycle_peaks, then to final_strain (the Kaiser effect)",
            "cyclic_compression",
            "",
            cyclic_keys(),
            bind_cyclic};
}

} // namespace aedem
