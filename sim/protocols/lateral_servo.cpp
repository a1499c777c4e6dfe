// Class II control (Fairhurst & Hudson 1999, the ISRM suggested method for
// the complete stress-strain curve): the platens are servo-controlled on the
// specimen's lateral expansion, which keeps growing at a constant rate
// through the peak, instead of on their own travel. Where the specimen would
// run away (it expands faster than the target), the platens slow down and
// back off: the post-peak curve is the quasi-static one, snap-back included.
// The expansion is the mean of the two lateral gauges (sim/strain_gauges.hpp),
// read every LateralServo::every steps.
#include "sim/protocols/load_protocol.hpp"
#include "sim/strain_gauges.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace aedem {

namespace {

class LateralServo final : public LoadProtocol {
  public:
    LateralServo(const LateralServoSettings &settings, const LoopState &state) : p_(settings) {
        const std::vector<double> *saved = saved_array(state, "servo");
        if (!saved)
            return; // a fresh test
        const std::vector<double> &c = *saved;
        if (c.size() != 2 || !std::isfinite(c[0]) || !(std::abs(c[0]) <= 1.0) || !std::isfinite(c[1]))
            throw std::invalid_argument("the lateral servo's state (servo) is invalid");
        speed_ = c[0];
        expansion_ = c[1];
    }
    bool drive(Scene &s, const LoadFrame &f) override {
        if (s.step % every == 0) {
            const std::array<double, 2> lateral = lateral_strains(f.gauges, gauge_strains(f.gauges, s.particles));
            // compression positive: the lateral gauges' expansion is their negative strain
            expansion_ = -0.5 * (lateral[0] + lateral[1]);
            const double error = p_.lateral_strain_rate * s.time - expansion_;
            // full speed on or behind the target, full reverse one band ahead of it
            speed_ = std::clamp(1.0 + 2.0 * error / p_.band, -1.0, 1.0);
        }
        s.platens[static_cast<std::size_t>(f.top)].velocity = Vec3d{0, 0, -p_.top_speed * speed_};
        s.platens[static_cast<std::size_t>(f.bottom)].velocity = Vec3d{0, 0, p_.bottom_speed * speed_};
        return true;
    }
    bool going(const Scene &s, const LoadFrame &f, std::int64_t total) const override {
        return platen_strain(s, f) < p_.final_strain && expansion_ < p_.final_lateral_strain &&
               s.step < p_.runaway_factor * total;
    }
    void save(LoopState &state) const override { state.protocol.reals["servo"] = {speed_, expansion_}; }
    // the platens' speed as a fraction of the nominal (negative: backing off)
    void label(Observables &obs) const override { obs.loading = speed_; }

  private:
    static constexpr std::int64_t every = 10;
    LateralServoSettings p_;
    double speed_ = 1.0, expansion_ = 0.0;
};

} // namespace

std::unique_ptr<LoadProtocol> make_lateral_servo_protocol(const LateralServoSettings &settings,
                                                          const LoopState &state) {
    return std::make_unique<LateralServo>(settings, state);
}

} // namespace aedem
