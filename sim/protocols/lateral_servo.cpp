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

struct LateralServoSettings {
    double lateral_strain_rate = 0.0;  // 1/s, the target expansion's growth
    double band = 2e-4;                // expansion ahead of the target at which the platens back off at full speed
    double top_speed = 0.0;            // m/s, the top platen's nominal downward speed
    double bottom_speed = 0.0;         // m/s, the bottom platen's nominal upward speed
    double final_strain = 0.025;       // the test ends at this platen strain,
    double final_lateral_strain = 0.0; // or at this expansion,
    double runaway_factor = 50.0;      // or after this many times the constant-rate test's steps
};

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
        set_platen_speeds(s, f, p_.top_speed, p_.bottom_speed, speed_);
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

std::vector<KeyDef> lateral_servo_keys() {
    return {
        keys::real("loading.lateral_strain_rate", "1/s", 0.0, 1e6, "0",
                   "lateral_servo: the lateral gauges' expansion grows at this rate; 0: 0.25 x the platens' nominal "
                   "axial strain rate"),
        keys::positive("loading.servo_band", "1", 1.0, "2e-4",
                       "lateral_servo: expansion ahead of the target at which the platens back off at full speed"),
        keys::positive("loading.final_lateral_strain", "1", 10.0, "0.02",
                       "lateral_servo: the test also ends when the lateral expansion reaches this"),
    };
}

BoundLoading bind_lateral_servo(const LoadingCase &c) {
    const KeyValues &k = c.keys;
    require_platen_servo(c, "lateral_servo",
                         "a lateral servo ends at loading.final_strain or loading.final_lateral_strain");
    LateralServoSettings p;
    p.top_speed = c.top_speed;
    p.bottom_speed = c.bottom_speed;
    p.band = k.real("loading.servo_band");
    p.final_strain = c.final_strain;
    p.final_lateral_strain = k.real("loading.final_lateral_strain");
    const double rate = k.real("loading.lateral_strain_rate");
    return [p, rate](const LoadFrame &frame, double planned_end) {
        if (!frame.gauges.valid())
            throw std::invalid_argument("\"lateral_servo\" reads the lateral gauges, and this specimen is too small "
                                        "for them (each gauge layer needs 3 particles in the middle half)");
        LateralServoSettings q = p;
        const double axial_rate = (q.top_speed + q.bottom_speed) / frame.initial_height;
        // a Poisson ratio of 0.25: about the elastic stage's pace at the platens' nominal speed
        q.lateral_strain_rate = rate > 0.0 ? rate : 0.25 * axial_rate;
        return FramedLoading{planned_end,
                             [q](const LoopState &state) { return std::make_unique<LateralServo>(q, state); }};
    };
}

} // namespace

LoadingMode lateral_servo_mode() {
    return {"lateral_servo",
            "Class II: the platens servo-controlled on the lateral expansion, which grows at a constant rate",
            "lateral_servo_compression",
            "its gauges are read from the whole specimen",
            lateral_servo_keys(),
            bind_lateral_servo};
}

} // namespace aedem
