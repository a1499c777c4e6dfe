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
        const double stress = 0.5 * (platen_stress(s, f, f.top) + platen_stress(s, f, f.bottom));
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

} // namespace

std::unique_ptr<LoadProtocol> make_cyclic_protocol(const CyclicLoading &cycles, const LoopState &state) {
    return std::make_unique<Cyclic>(cycles, state);
}

} // namespace aedem
