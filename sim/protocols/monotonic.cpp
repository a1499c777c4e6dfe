// Monotonic loading: the platens (or grips) keep the speeds the scene was
// built with, and the test ends after LoopSettings::total_steps (the final
// strain or end time).
#include "sim/protocols/load_protocol.hpp"

namespace aedem {

namespace {

class Monotonic final : public LoadProtocol {
  public:
    bool drive(Scene &, const LoadFrame &) override { return true; }
    bool going(const Scene &s, const LoadFrame &, std::int64_t total) const override { return s.step < total; }
};

BoundLoading bind_monotonic(const LoadingCase &) {
    return [](const LoadFrame &, double planned_end) { return FramedLoading{planned_end, {}}; };
}

} // namespace

std::unique_ptr<LoadProtocol> make_monotonic_protocol() {
    return std::make_unique<Monotonic>();
}

LoadingMode monotonic_mode() {
    return {"monotonic", "the platens (or grips) at their speeds to loading.final_strain or loading.end_time",
            "",          "",
            {},          bind_monotonic};
}

} // namespace aedem
