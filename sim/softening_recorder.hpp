#pragma once
// When each bond starts to soften: the step its loading ratio first passes 1
// (its strength). Under the elastic-damage law that is when a bond sheds most
// of its energy (its force falls to beta of the peak while kappa goes from 1
// to eps_r / eps_0), and so when it radiates; the break at kappa = alpha, often
// much later, releases only the residual. A laboratory's sensors hear the
// first; the paper's AE count takes the second. Kept apart from the breaks.
#include "core/scene.hpp"

#include <cstdint>
#include <vector>

namespace aedem {

struct SofteningOnset {
    std::int64_t step = 0;
    double time = 0.0;
    std::uint32_t bond = 0, i = 0, j = 0; // the bond's id, its particles' ids
    Vec3d x{};                            // the bond's midpoint (m)
};

class SofteningRecorder {
  public:
    // Bonds already past their strength (a resumed run, a damaged scene) have had their onset.
    explicit SofteningRecorder(const BondStore &bonds);
    // The bonds whose onset was this step: kappa > 1 and not seen before.
    const std::vector<SofteningOnset> &scan(const Scene &s);

  private:
    std::vector<std::uint8_t> seen_; // by bond id
    std::vector<SofteningOnset> found_;
};

} // namespace aedem
