// A confined (triaxial) test: a hydrostatic stage, then axial loading with
// the side walls servo-controlled to the confining pressure; the test ends at
// the confinement's final strain (or at 20 x the estimated steps).
#include "sim/protocols/load_protocol.hpp"

namespace aedem {

namespace {

class Confined final : public LoadProtocol {
  public:
    Confined(const ConfinementSettings &settings, const LoopState &state) : servo_(settings) {
        servo_.restore(state.confinement);
    }
    bool drive(Scene &s, const LoadFrame &f) override {
        servo_.update(s, f);
        return true;
    }
    bool going(const Scene &s, const LoadFrame &f, std::int64_t total) const override {
        return !servo_.done(s, f) && s.step < 20 * total;
    }
    void save(LoopState &state) const override { state.confinement = servo_.state(); }
    void label(Observables &obs) const override { obs.stage = servo_.hydrostatic() ? 0.0 : 1.0; }

  private:
    ConfinementController servo_;
};

} // namespace

std::unique_ptr<LoadProtocol> make_confined_protocol(const ConfinementSettings &settings, const LoopState &state) {
    return std::make_unique<Confined>(settings, state);
}

} // namespace aedem
