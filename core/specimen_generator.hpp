#pragma once
// Seeded random dense packing inside a box (or a cylinder), against its faces (model.md §1):
// radius expansion with geometric relaxation of overlaps, then a final
// uniform shrink so that no pair overlaps (zero locked-in stress).
#include "core/particles.hpp"

#include <cstdint>
#include <utility>
#include <vector>

namespace aedem {

// The container the spheres are packed against: a box, or a cylinder along
// `axis` whose diameter is the box's x width (y for an axis along x), cut by
// the box's faces: a core along z (box [D, D, H]), a disc along y (box
// [D, t, H], H <= D: below D the box cuts two flats for the platens).
struct SpecimenShape {
    enum class Kind { box, cylinder } kind = Kind::box;
    int axis = 2;
    double diameter(const Vec3d &box) const;
    double volume(const Vec3d &box) const;
    // How far the sphere at c with radius r reaches out of the container (<= 0 inside), and the
    // outward unit normal of the nearest container wall.
    double outside(const Vec3d &box, const Vec3d &c, double r, Vec3d &normal) const;
};

struct GeneratorSettings {
    Vec3d box{0.1, 0.1, 0.1}; // edge lengths (m); the box spans [0, box]
    SpecimenShape shape;
    double diameter_mean = 7e-3; // m
    double diameter_sd_ratio = 0.1;
    double diameter_min_ratio = 0.8, diameter_max_ratio = 1.2;
    std::int64_t count = 3262;   // used when solid_fraction <= 0
    double solid_fraction = 0.0; // > 0: draw spheres until this fraction is reached
    std::uint64_t seed = 1;
    int max_sweeps = 20000;          // FIRE iteration budget
    double overlap_tolerance = 1e-5; // stop relaxing below max overlap / mean diameter
    double contact_gap_ratio = 1e-3; // pairs with gap <= this x (rA + rB) before the shrink are contacts
};

struct GeneratorReport {
    std::size_t count = 0;
    double solid_fraction = 0.0; // after the final shrink
    double porosity = 0.0;
    double largest_overlap_relaxed = 0.0; // of the first relaxation at full size, / mean diameter
    double largest_overlap = 0.0;         // after the shrink (m); 0 unless limited by round-off
    double shrink_factor = 1.0;           // final radii / drawn radii (jamming bisection and overlap removal)
    int sweeps = 0;
    double seconds = 0.0;
};

struct GeneratedSpecimen {
    std::vector<double> x, y, z, radius;
    std::vector<std::pair<std::uint32_t, std::uint32_t>> contacts; // of the relaxed packing, i < j
    GeneratorReport report;
};

// Truncated normal diameters, by rejection.
std::vector<double> draw_diameters(const GeneratorSettings &s, std::uint64_t seed);

GeneratedSpecimen generate_specimen(const GeneratorSettings &s);

} // namespace aedem
