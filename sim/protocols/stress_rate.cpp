// Load control (ASTM D7012's constant stress rate; ISRM's 0.5 to 1 MPa/s in
// a laboratory): the platens are servo-controlled on the axial stress, which
// is to grow at loading.stress_rate. Up to the peak the test is the strain-
// controlled one at a rate the specimen sets; past it a load-controlled
// machine cannot hold the falling stress, the platens run at full speed and
// the failure is sudden, as in the laboratory. The test ends when the stress
// has fallen below loading.end_stress_ratio of its peak, or at the final
// strain (or after 20 x the constant-rate test's steps, a runaway's stop).
#include "sim/protocols/load_protocol.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace aedem {

namespace {

struct StressRateSettings {
    double rate = 0.0;           // Pa/s, the target stress's growth
    double band = 1e6;           // Pa: the stress behind (ahead of) the target at which the platens run (back off)
    double end_ratio = 0.5;      // the test ends once the stress falls below this fraction of its peak
    double top_speed = 0.0;      // m/s, the top platen's full downward speed
    double bottom_speed = 0.0;   // m/s, the bottom platen's full upward speed
    double final_strain = 0.025; // or at this platen strain
    static constexpr double runaway_factor = 20.0;
};

class StressRate final : public LoadProtocol {
  public:
    StressRate(const StressRateSettings &settings, const LoopState &state) : p_(settings) {
        const std::vector<double> *saved = saved_array(state, "stress_servo");
        if (!saved)
            return; // a fresh test
        const std::vector<double> &c = *saved;
        if (c.size() != 2 || !(std::abs(c[0]) <= 1.0) || !(c[1] >= 0.0 && std::isfinite(c[1])))
            throw std::invalid_argument("the stress-rate servo's state (stress_servo) is invalid");
        speed_ = c[0];
        peak_ = c[1];
    }
    // False once the stress has fallen below end_ratio of a peak above two bands (not the platens' first touch):
    // the test ends before this step (so no checkpoint follows a failure: the state needs no stress).
    bool drive(Scene &s, const LoadFrame &f) override {
        const double stress = mean_platen_stress(s, f);
        peak_ = std::max(peak_, stress);
        if (peak_ > 2.0 * p_.band && stress < p_.end_ratio * peak_)
            return false;
        // proportional within one band of the target, full speed (or full reverse) beyond it
        speed_ = std::clamp((p_.rate * s.time - stress) / p_.band, -1.0, 1.0);
        set_platen_speeds(s, f, p_.top_speed, p_.bottom_speed, speed_);
        return true;
    }
    bool going(const Scene &s, const LoadFrame &f, std::int64_t total) const override {
        return platen_strain(s, f) < p_.final_strain &&
               static_cast<double>(s.step) < StressRateSettings::runaway_factor * static_cast<double>(total);
    }
    void save(LoopState &state) const override { state.protocol.reals["stress_servo"] = {speed_, peak_}; }
    // the platens' speed as a fraction of the full one (negative: backing off)
    void label(Observables &obs) const override { obs.loading = speed_; }

  private:
    StressRateSettings p_;
    double speed_ = 1.0, peak_ = 0.0;
};

std::vector<KeyDef> stress_rate_keys() {
    return {
        keys::real("loading.stress_rate", "Pa/s", 0.0, 1e15, "0",
                   "stress_rate: the axial stress the platens are servo-controlled on grows at this rate (> 0)"),
        keys::positive("loading.stress_band", "Pa", 1e12, "1e6",
                       "stress_rate: the stress behind the target at which the platens run at full speed "
                       "(platens.top_velocity, bottom_velocity); proportional within it"),
        keys::positive("loading.end_stress_ratio", "1", 1.0, "0.5",
                       "stress_rate: the test ends when the stress has fallen below this fraction of its peak"),
    };
}

BoundLoading bind_stress_rate(const LoadingCase &c) {
    const KeyValues &k = c.keys;
    require_platen_servo(c, "stress_rate", "a stress-rate test ends after its peak or at loading.final_strain");
    StressRateSettings p;
    p.rate = k.real("loading.stress_rate");
    if (!(p.rate > 0.0))
        k.fail("loading.stress_rate", "\"stress_rate\" needs a stress rate > 0 (Pa/s)");
    p.band = k.real("loading.stress_band");
    p.end_ratio = k.real("loading.end_stress_ratio");
    p.top_speed = c.top_speed;
    p.bottom_speed = c.bottom_speed;
    p.final_strain = c.final_strain;
    return [p](const LoadFrame &, double planned_end) {
        return FramedLoading{planned_end,
                             [p](const LoopState &state) { return std::make_unique<StressRate>(p, state); }};
    };
}

} // namespace

LoadingMode stress_rate_mode() {
    return {"stress_rate",
            "load control: the platens servo-controlled on the axial stress, which grows at a constant rate",
            "stress_rate_compression",
            "",
            stress_rate_keys(),
            bind_stress_rate};
}

} // namespace aedem
