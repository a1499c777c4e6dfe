#pragma once
// Making parallel bonds: constants from model.md §4, strengths drawn per bond.
#include "core/random.hpp"
#include "core/scene.hpp"

#include <utility>
#include <vector>

namespace aedem {

struct BondRecipe {
    double radius_ratio = 1.0;                      // lambda
    double tensile_mean = 100e6, tensile_sd = 10e6; // Pa
    double shear_mean = 100e6, shear_sd = 10e6;     // Pa
};

// Draw from N(mean, sd), redrawn while <= 0 (model.md §4).
double draw_positive_strength(Random &rng, double mean, double sd);

// Adds one bond between particle indices a and b, at rest at their current distance.
void add_bond(Scene &scene, std::uint32_t a, std::uint32_t b, const BondRecipe &recipe, double tensile_strength,
              double shear_strength);

// Bonds every pair whose gap is at most gap_ratio * (rA + rB). Returns the count.
std::size_t bond_touching_pairs(Scene &scene, double gap_ratio, const BondRecipe &recipe, Random &rng);

// Bonds the given pairs (particle indices).
std::size_t bond_pairs(Scene &scene, const std::vector<std::pair<std::uint32_t, std::uint32_t>> &pairs,
                       const BondRecipe &recipe, Random &rng);

// Reserves the break log for every bond now present (each breaks at most once).
void finish_bonds(Scene &scene);

// Every bonded pair's contact is compressed from its bonded distance from now
// on (BondedRest), broken or not: the specimen is stress-free and its contact
// and bond springs engage together. Call once, after the bonds are made.
void rest_contacts_at_bonds(Scene &scene);

// Every pair bonded now keeps the memory of its bond (BondedRest::face_key):
// once the bond is broken, the pair's contact slides with the faces' friction
// (MaterialParams::residual_friction). Call once, after the bonds are made.
void keep_bonded_faces(Scene &scene);

} // namespace aedem
