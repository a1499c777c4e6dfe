#pragma once
// Case file -> Scene: the specimen (generated or from CSV), bonds, platens,
// material and loading, with every semantic error located in the case file.
#include "core/critical_timestep.hpp"
#include "core/scene.hpp"
#include "core/specimen_generator.hpp"
#include "io/case_spec.hpp"
#include "sim/confinement.hpp"
#include "sim/measurements.hpp"
#include "sim/protocols/load_protocol.hpp"

#include <array>

namespace aedem {

struct BuiltScene {
    Scene scene;
    LoadFrame frame;
    bool generated = false;
    GeneratorReport generator;
    double mean_diameter = 0.0;     // m, of the particles actually present
    double mean_coordination = 0.0; // bonds per particle x 2
    std::array<double, 3> fabric{}; // bond fabric eigenvalues, 1/3 each when isotropic
    std::size_t touching_bottom = 0,
                touching_top = 0; // particles within the bond gap of each platen (direct tension: in each grip)
    std::array<std::size_t, 4> touching_sides{}; // a confined test: of each side wall (x-, x+, y-, y+)
    double final_strain = 0.0;
    double end_time = 0.0;         // s
    std::int64_t steps_to_end = 0; // a mode that ends itself: an estimate (the protocol decides when it ends)
    TimestepEstimate estimate;     // the critical step of the scene as built (dt is decided from it)
    FramedLoading loading;         // the case's loading mode on this frame (sim/protocols/)
    bool confined = false;
    ConfinementSettings confinement;
    std::uint64_t seed = 0;
};

BuiltScene build_scene(const CaseSpec &spec);

} // namespace aedem
