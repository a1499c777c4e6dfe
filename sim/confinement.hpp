#pragma once
// Confinement of a box specimen, the triaxial test: four frictionless side
// walls whose speeds a servo sets before every step so that each holds the
// confining stress. A hydrostatic stage comes first (the platens servo-
// controlled to the same stress) and ends once all six walls have held it
// within the tolerance for a stated number of steps; then the top platen
// loads at its speed while the side walls keep the confinement.
//
// The servo (PFC's, with the dashpots): a wall moves into the specimen at
// v = gain (p - sigma) A / (K dt + C), at most max_speed, sigma its stress
// over its current area A. K and C bound the stiffness and the dashpot
// coefficient of the wall's contacts from above (every particle of its face
// layer touching). A step's move changes the wall's force by K v dt through
// the springs and by C v at once through the dashpots, so the wall corrects
// at most `gain` of its stress error per step and the loop stays stable
// whatever the specimen's own compliance (without C in the bound, the
// dashpots alone turned it into a two-step oscillation).
#include "core/scene.hpp"
#include "sim/measurements.hpp"

#include <array>
#include <cstdint>

namespace aedem {

struct ConfinementSettings {
    double pressure = 0.0;                      // Pa
    double tolerance = 0.02;                    // each wall within this fraction of the pressure
    double gain = 0.5;                          // see above
    double max_speed = 1.0;                     // m/s
    std::int64_t hold_steps = 2000;             // the hydrostatic stage's end: all six walls within tolerance this long
    double top_speed = 0.0, bottom_speed = 0.0; // the platens' loading speeds after it (m/s, towards each other)
    double final_strain = 0.0;                  // the test ends at this platen strain
    std::array<double, 6> stiffness{};          // K of the walls x-, x+, y-, y+, bottom, top (N/m)
    std::array<double, 6> damping{};            // C of the same walls (N s/m)
};

class ConfinementController {
  public:
    explicit ConfinementController(const ConfinementSettings &settings) : p_(settings) {}
    // Sets the walls' velocities for the next step from their measured stresses.
    void update(Scene &s, const LoadFrame &f);
    bool hydrostatic() const { return stage_ == 0; }
    bool done(const Scene &s, const LoadFrame &f) const {
        return stage_ == 1 && platen_strain(s, f) >= p_.final_strain;
    }

    struct State {
        int stage = 0;         // 0 hydrostatic, 1 axial loading
        std::int64_t held = 0; // hydrostatic: consecutive steps with every wall within tolerance
    };
    State state() const { return {stage_, held_}; }
    void restore(const State &s) {
        stage_ = s.stage;
        held_ = s.held;
    }

  private:
    ConfinementSettings p_;
    int stage_ = 0;
    std::int64_t held_ = 0;
};

} // namespace aedem
