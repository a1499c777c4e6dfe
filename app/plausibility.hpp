#pragma once
// Values a case may hold but a user rarely means: a Young's modulus or a
// strength many orders from rock (units off), a loading fast against the
// specimen's wave speed, a strength spread that truncates its distribution.
// Each gives a warning naming the key and the likely unit; what cannot be
// meant (a bonded specimen with no bonds, a packing that is not one) is
// refused. Runs after the case is typed and the scene built.
#include "app/scene_builder.hpp"
#include "io/case_spec.hpp"

#include <string>
#include <vector>

namespace aedem {

// The ranges warned outside of (stated in docs/running.md).
struct PlausibleRanges {
    double modulus_lo = 1e8, modulus_hi = 1e12;   // Pa: rock's E0 is 1 to 200 GPa
    double strength_lo = 1e5, strength_hi = 1e10; // Pa: rock's bond strengths 1 MPa to 1 GPa
    double density_lo = 500, density_hi = 2e4;    // kg/m^3: rock 1500 to 5000
    double sd_over_mean = 1.0 / 3.0;              // above: 0.1 % of draws negative, redrawn
    // platen speed / sqrt(E0 / density): above, a strain of 0.01 takes fewer
    // than 10 crossings of the specimen by an elastic wave
    double speed_over_wave = 1e-3;
    double solid_fraction_lo = 0.3; // a generated packing below this is not one (refused)
};

// The warnings, each "FILE:LINE:COLUMN: key: what" (empty: none). Throws
// CaseError for a case that cannot be meant.
std::vector<std::string> plausibility_warnings(const CaseSpec &spec, const BuiltScene &built,
                                               const PlausibleRanges &ranges = {});

// The loading's fastest platen speed over sqrt(E0 / density) (stored in /parameters/derived).
double loading_speed_over_wave(const CaseSpec &spec);

} // namespace aedem
