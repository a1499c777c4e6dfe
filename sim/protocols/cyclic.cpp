// Load-unload-reload cycles (model.md §5, the Kaiser effect): before each
// step the controller sets the top platen's speed from the measured strain
// and stress; the test ends when the last cycle's final loading is done
// (or at 20 x the estimated steps, a runaway's stop).
#include "sim/protocols/load_protocol.hpp"

namespace aedem {

namespace {

class Cyclic final : public LoadProtocol {
  public:
    Cyclic(const CyclicLoading &cycles, const LoopState &state) : controller_(cycles) {
        controller_.restore(state.controller);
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
    void save(LoopState &state) const override { state.controller = controller_.state(); }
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
