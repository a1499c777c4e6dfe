// A confined (triaxial) test: a hydrostatic stage, then axial loading with
// the side walls servo-controlled to the confining pressure; the test ends at
// the confinement's final strain (or at 20 x the estimated steps).
#include "sim/protocols/load_protocol.hpp"

#include <cmath>
#include <stdexcept>

namespace aedem {

namespace {

class Confined final : public LoadProtocol {
  public:
    Confined(const ConfinementSettings &settings, const LoopState &state) : servo_(settings) {
        const std::vector<double> *saved = saved_array(state, "confinement");
        if (!saved)
            return; // a fresh test
        const std::vector<double> &c = *saved;
        if (c.size() != 2 || (c[0] != 0.0 && c[0] != 1.0) || !(c[1] >= 0.0 && c[1] < 9e15 && c[1] == std::floor(c[1])))
            throw std::invalid_argument("the confined protocol's state (confinement) is invalid");
        servo_.restore(ConfinementController::State{static_cast<int>(c[0]), static_cast<std::int64_t>(c[1])});
    }
    bool drive(Scene &s, const LoadFrame &f) override {
        servo_.update(s, f);
        return true;
    }
    bool going(const Scene &s, const LoadFrame &f, std::int64_t total) const override {
        return !servo_.done(s, f) && s.step < 20 * total;
    }
    // the stage (0 hydrostatic, 1 axial) and the steps the walls have held the pressure
    void save(LoopState &state) const override {
        const ConfinementController::State c = servo_.state();
        state.protocol.reals["confinement"] = {static_cast<double>(c.stage), static_cast<double>(c.held)};
    }
    void label(Observables &obs) const override { obs.stage = servo_.hydrostatic() ? 0.0 : 1.0; }

  private:
    ConfinementController servo_;
};

} // namespace

std::unique_ptr<LoadProtocol> make_confined_protocol(const ConfinementSettings &settings, const LoopState &state) {
    return std::make_unique<Confined>(settings, state);
}

} // namespace aedem
