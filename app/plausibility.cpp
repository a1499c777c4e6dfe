#include "app/plausibility.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace aedem {

namespace {

// Below the range: the prefix that brings v into [lo, hi] if one does ("meant 30 GPa?"), else "".
std::string likely_unit(double v, double lo, double hi, const char *base) {
    const std::pair<double, const char *> prefixes[] = {{1e9, "G"}, {1e6, "M"}, {1e3, "k"}};
    for (const auto &[factor, prefix] : prefixes)
        if (v * factor >= lo && v * factor <= hi)
            return fmt::format("; meant {:g} {}{} ({:g} {})?", v, prefix, base, v * factor, base);
    return "";
}

double bar_wave_speed(const CaseSpec &spec) {
    return std::sqrt(spec.material.youngs_modulus / spec.specimen.density);
}

} // namespace

double loading_speed_over_wave(const CaseSpec &spec) {
    return std::max(std::abs(spec.platens.top_velocity), std::abs(spec.platens.bottom_velocity)) / bar_wave_speed(spec);
}

std::vector<std::string> plausibility_warnings(const CaseSpec &spec, const BuiltScene &built,
                                               const PlausibleRanges &r) {
    std::vector<std::string> out;
    const auto warn = [&](const std::string &key, const std::string &what) {
        out.push_back(fmt::format("{}: {}", spec.locate(key), what));
    };
    const auto range = [&](const std::string &key, double v, double lo, double hi, const char *unit, const char *what) {
        if (v >= lo && v <= hi)
            return;
        warn(key, fmt::format("{:g} {} is far from {} ({:g} to {:g} {}){}", v, unit, what, lo, hi, unit,
                              likely_unit(v, lo, hi, unit)));
    };
    // a key of another loading mode than the case's: most likely loading.protocol was meant to change
    for (const LoadingMode &m : loading_modes())
        if (m.name != spec.loading.protocol)
            for (const KeyDef &k : m.keys)
                if (spec.config().given(k.path))
                    warn(k.path, fmt::format("belongs to loading.protocol = \"{}\" and is not used by \"{}\"", m.name,
                                             spec.loading.protocol));
    range("material.youngs_modulus", spec.material.youngs_modulus, r.modulus_lo, r.modulus_hi, "Pa",
          "a rock's Young's modulus");
    range("specimen.density", spec.specimen.density, r.density_lo, r.density_hi, "kg/m^3", "a rock's density");
    const CaseSpec::Bonds &b = spec.bonds;
    if (b.source != CaseSpec::Bonds::Source::none) {
        range("bonds.tensile_strength_mean", b.tensile_strength_mean, r.strength_lo, r.strength_hi, "Pa",
              "a rock bond's strength");
        range("bonds.shear_strength_mean", b.shear_strength_mean, r.strength_lo, r.strength_hi, "Pa",
              "a rock bond's strength");
        const auto spread = [&](const std::string &key, double sd, double mean) {
            if (sd > r.sd_over_mean * mean)
                warn(key, fmt::format("{:g} Pa is {:.2g} of the mean {:g} Pa: {:.1f} % of the normal draws are "
                                      "negative and drawn again, so the strengths are not the normal distribution "
                                      "asked for",
                                      sd, sd / mean, mean, 100.0 * 0.5 * std::erfc(mean / sd / std::sqrt(2.0))));
        };
        spread("bonds.tensile_strength_sd", b.tensile_strength_sd, b.tensile_strength_mean);
        spread("bonds.shear_strength_sd", b.shear_strength_sd, b.shear_strength_mean);
    }
    if (spec.platens.enabled) {
        const double ratio = loading_speed_over_wave(spec);
        if (ratio > r.speed_over_wave) {
            const bool top = std::abs(spec.platens.top_velocity) >= std::abs(spec.platens.bottom_velocity);
            warn(top ? "platens.top_velocity" : "platens.bottom_velocity",
                 fmt::format("{:g} m/s is {:.2g} of the bar wave speed sqrt(E0 / density) = {:.3g} m/s: a strain of "
                             "0.01 takes {:.2g} wave crossings of the specimen (quasi-static loading needs about 10 or "
                             "more, a speed below {:g} of the wave speed)",
                             top ? spec.platens.top_velocity : spec.platens.bottom_velocity, ratio,
                             bar_wave_speed(spec), 0.01 / ratio, r.speed_over_wave));
        }
    }
    // what cannot be meant: refused
    if (built.generated && built.generator.solid_fraction < r.solid_fraction_lo)
        spec.fail(spec.specimen.solid_fraction_given ? "specimen.solid_fraction" : "specimen.box",
                  fmt::format("the generated packing's solid fraction is {:.4f}, not a packing (random packings of "
                              "spheres hold 0.55 to 0.64; refused below {}): the box is too large for specimen.count, "
                              "or the diameter too small",
                              built.generator.solid_fraction, r.solid_fraction_lo));
    if (built.generated && b.source == CaseSpec::Bonds::Source::contacts && built.scene.bonds.size() == 0 &&
        built.scene.particles.size() > 1)
        spec.fail("bonds.source", "a bonded specimen with no bonds: no two generated spheres touch within the bond "
                                  "gap (bonds.gap_ratio); set bonds.source = \"none\" for a granular specimen");
    return out;
}

} // namespace aedem
