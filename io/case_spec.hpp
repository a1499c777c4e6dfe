#pragma once
// A case as typed values: the key table bound once to a struct, so code past
// io/ reads `spec.material.youngs_modulus`, never a key string, and a
// misspelt field fails to compile. The checks that need several keys
// together (a cyclic protocol's peaks against its end strain, ...) run when
// the case is bound; errors name file:line:column and key as the key table does.
#include "io/case_config.hpp"
#include "laws/contact_addons.hpp"
#include "laws/damage_law.hpp"
#include "laws/material.hpp"
#include "sim/protocols/load_protocol.hpp"

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace aedem {

// Snapshots of a case that names no strains: these fractions of its final strain (the paper's 0.001, 0.005,
// 0.010, 0.015 and 0.025 in the paper's case, which ends at 0.025).
inline constexpr double default_snapshot_fractions[] = {0.04, 0.2, 0.4, 0.6, 1.0};

struct CaseSpec {
    struct Case {
        std::string name; // the case file's stem unless given
        std::string description;
        std::uint64_t seed = 1;
    };
    struct Specimen {
        enum class Source { generate, csv } source = Source::generate;
        std::string csv; // resolved against the case file's folder
        std::array<double, 3> box{};
        enum class Shape { box, cylinder, disc } shape = Shape::box;
        double diameter_mean = 0.0, diameter_sd_ratio = 0.0, diameter_min_ratio = 0.0, diameter_max_ratio = 0.0;
        std::int64_t count = 0;
        double solid_fraction = 0.0;
        bool solid_fraction_given = false; // a packing failure blames the key the user set
        double density = 0.0;
        int relax_sweeps = 0;
        double overlap_tolerance = 0.0;
    };
    struct Bonds {
        enum class Source { contacts, csv, none } source = Source::contacts;
        std::string csv; // resolved against the case file's folder
        double gap_ratio = 0.0, radius_ratio = 1.0;
        enum class ContactRest { radii, bonded_distance } contact_rest = ContactRest::radii;
        double tensile_strength_mean = 0.0, tensile_strength_sd = 0.0;
        double shear_strength_mean = 0.0, shear_strength_sd = 0.0;
    };
    struct Material {
        double youngs_modulus = 0.0, ks_over_kn = 0.0, friction = 0.0, restitution = 0.0;
        double residual_friction = -1.0; // negative: the faces of a broken bond slide as any contact
        enum class DampingRule { no_tension_exact, closed_form } damping_rule = DampingRule::no_tension_exact;
        StiffnessReading contact_stiffness = StiffnessReading::pair, bond_stiffness = StiffnessReading::pair;
    };
    struct Platens {
        bool enabled = true;
        double friction = 0.0, top_velocity = 0.0, bottom_velocity = 0.0;
    };
    struct Confinement {
        double pressure = 0.0, tolerance = 0.0, servo_gain = 0.0, max_wall_speed = 0.0;
        std::int64_t hold_steps = 0;
        bool enabled() const { return pressure > 0.0; }
    };
    struct Loading {
        double final_strain = 0.0, end_time = 0.0;
        std::string protocol = "monotonic"; // the loading mode (sim/protocols/), its keys read into `bound`
        BoundLoading bound;
        enum class Mode { compression, direct_tension } mode = Mode::compression;
        double grip_velocity = 0.0, grip_layer_ratio = 0.0;
    };
    struct Integration {
        double dt = 0.0, dt_ratio = 0.0, dt_safety = 0.0;
        enum class Kernel { fast, reference } kernel = Kernel::fast;
        double verlet_skin_ratio = 0.0;
        bool morton_reorder = true;
        enum class Precision { double_, mixed } precision = Precision::double_;
        bool deterministic = false;
        int deterministic_chunks = 8;
        std::array<double, 3> gravity{};
        double local_damping = 0.0;
    };
    struct Ae {
        double length_window = 0.0, time_window = 0.0, poisson_ratio = 0.0, onset_fraction = 0.0;
        bool poisson_ratio_given = false;         // else the analysis uses the measured ratio
        bool magnitude_from_largest_break = true; // else from the event's summed energy
        bool kinetic_magnitude = false;
        double kinetic_radius = 0.0, kinetic_window = 0.0;
        std::int64_t kinetic_interval_steps = 1;
        bool dynamic_moments = false;  // the moment-tensor recorder
        bool softening_onsets = false; // the softening-onset recorder
        double moment_radius = 0.0, moment_window = 0.0;
        std::int64_t moment_interval_steps = 5;
    };
    struct Sensors {
        std::size_t count = 0;
        std::int64_t interval_steps = 1;
        double face_diameter = 0.0; // 0: two mean particle diameters
        std::size_t active_sources = 0;
        int sta_samples = 1, lta_samples = 1;
        double trigger_ratio = 0.0, detrigger_ratio = 0.0;
    };
    struct Output {
        bool ae_analysis = true;
        std::int64_t interval_steps = 1;
        std::vector<double> snapshot_strains; // ascending, resolved (the fractions, snapshot_every)
        bool snapshot_bonds = true, snapshot_contacts = true, energy_budget = true, figures = true, xdmf = true;
        std::int64_t checkpoint_interval_steps = 0;
        double checkpoint_minutes = 0.0;
        double progress_seconds = 0.0;
    };

    // published values the case is compared with (0 / "": none); ensembles and figures read them from
    // /parameters/resolved_config and draw only what is declared
    struct Reference {
        std::string source;
        double youngs_modulus = 0.0, peak_strain = 0.0, onset_strain = 0.0, b_value = 0.0;
    };

    Case case_;
    Specimen specimen;
    Bonds bonds;
    DamageLaw damage;      // the law's own parameters, bound once (laws/damage_law.hpp)
    AddOnMaterials addons; // the contact add-ons' (laws/contact_addons.hpp), each bound by its law
    Material material;
    Platens platens;
    Confinement confinement;
    Loading loading;
    Integration integration;
    Ae ae;
    Reference reference;
    Sensors sensors;
    Output output;

    // The key table's values bound once (the checks across keys included).
    static CaseSpec bind(std::shared_ptr<const CaseConfig> config);
    static CaseSpec load(const std::string &path, const std::vector<std::string> &overrides = {});
    static CaseSpec parse(const std::string &text, const std::string &path,
                          const std::vector<std::string> &overrides = {});
    // The key table behind the values: for the stored configuration and for
    // locating an error found later (while the scene is built) in the case file.
    const CaseConfig &config() const { return *config_; }
    [[noreturn]] void fail(const std::string &key, const std::string &message) const { config_->fail(key, message); }
    std::string locate(const std::string &key) const { return config_->locate(key); }

  private:
    std::shared_ptr<const CaseConfig> config_;
};

} // namespace aedem
