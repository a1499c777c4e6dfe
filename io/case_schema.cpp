#include "io/case_schema.hpp"

#include "laws/contact_addons.hpp"
#include "sim/protocols/load_protocol.hpp"

#include <algorithm>
#include <cctype>

namespace aedem {

namespace {

using keys::flag;
using keys::integer;
using keys::positive;
using keys::real;
using keys::text;
using keys::vec3;

// The keys of what is recorded and analysed: AE, sensors, outputs.
std::vector<KeyDef> recording_keys() {
    return {
        flag("output.ae_analysis", "true",
             "after the run: AE events, magnitudes, b values, Kaiser point into results.h5"),
        real("ae.length_window", "m", 0.0, 1e6, "0", "Lc; 0: the mean particle diameter"),
        real("ae.time_window", "s", 0.0, 1e6, "0", "Tc; 0: Lc / (0.5 Vs), Vs from the measured modulus"),
        real("ae.poisson_ratio", "1", 0.0, 0.5, "0.25",
             "for Vs = sqrt(E / (2 (1 + nu)) / rho_bulk) and Vp; not given: the ratio the specimen's gauges "
             "measure, this default where they measure none"),
        text(
            "ae.magnitude_energy", "\"largest_break\"", {"largest_break", "event_sum"},
            "paper eq. 5's energy: the event's largest single-break energy (the paper's dE_Kmax) or its summed energy"),
        positive("ae.onset_fraction", "1", 1.0, "0.01",
                 "AE onset: cumulative count (energy) reaches this fraction of the total"),
        flag("ae.kinetic_magnitude", "false",
             "record the Hazzard & Young kinetic-energy magnitude of every break and event (in-run)"),
        real("ae.kinetic_radius", "m", 0.0, 1e6, "0",
             "kinetic magnitude: particles within this of a break; 0: ae.length_window, else the mean diameter"),
        real("ae.kinetic_window", "s", 0.0, 1e6, "0",
             "kinetic magnitude: how long a break is watched; 0: ae.time_window, else radius / (0.5 Vs0), Vs0 from the "
             "contact modulus"),
        integer("ae.kinetic_interval_steps", 1, 1e9, "5", "kinetic magnitude: steps between two readings of a watch"),
        integer(
            "sensors.count", 0, 1e6, "0",
            "virtual sensors: surface particles on the lateral faces whose kinetic energy is recorded (paper Fig. 9)"),
        integer("sensors.interval_steps", 1, 1e9, "10", "steps between two sensor samples"),
        real("sensors.face_diameter", "m", 0.0, 1e6, "0",
             "transducer face: the normal velocity is the mean over the surface particles within it; 0: two mean "
             "particle diameters"),
        integer("sensors.active_sources", 0, 1e6, "4",
                "P-wave speed for location: before loading, a pulse at each of the first N sensors is timed at the "
                "others (a pencil-lead calibration); 0: the speed from the measured modulus"),
        integer("sensors.sta_samples", 1, 1e6, "5", "picker: short-term window (samples)"),
        integer("sensors.lta_samples", 1, 1e8, "200", "picker: long-term window (samples) before the short one"),
        positive("sensors.trigger_ratio", "1", 1e12, "4", "picker: a pulse starts where STA/LTA reaches this"),
        positive("sensors.detrigger_ratio", "1", 1e12, "1.5",
                 "picker: re-armed once STA/LTA falls below this (< trigger_ratio)"),
        integer("output.interval_steps", 1, 1e12, "1000", "steps between samples and flushes of results.h5"),
        KeyDef{"output.snapshot_strains",
               KeyType::real_array,
               "1",
               0.0,
               10.0,
               false,
               "[]",
               {},
               0,
               "platen strains at which particles (and bonds, contacts) are written; not given (and no "
               "snapshot_every): 0.04, 0.2, 0.4, 0.6 and 1 of loading.final_strain, the paper's 0.001 to 0.025 in "
               "its case; [] for none"},
        real("output.snapshot_every", "1", 0.0, 10.0, "0",
             "a snapshot every this much platen strain as well (0: none); with it, snapshot_strains not given is []"),
        flag("output.snapshot_bonds", "true", "snapshots hold every bond's force, damage and state"),
        flag("output.snapshot_contacts", "true",
             "snapshots hold the touching contacts and their forces (force chains)"),
        flag("output.energy_budget", "true",
             "sum the dashpot, friction and damage losses every step and write the energy balance (/observables)"),
        flag("output.figures", "true", "after the run: the paper's figures into OUT/figures/ (aedem plot)"),
        flag("output.xdmf", "true", "write results.xdmf beside results.h5 so ParaView opens the snapshots"),
        integer("output.checkpoint_interval_steps", 0, 1e15, "0",
                "steps between checkpoints (OUT/checkpoint.h5); 0: by time only"),
        real("output.checkpoint_minutes", "min", 0.0, 1e9, "5", "wall minutes between checkpoints; 0: by steps only"),
        positive("output.progress_seconds", "s", 1e6, "10", "seconds between progress lines when not on a terminal"),
    };
}

// The optional laws of the pairs no intact bond holds: the residual friction
// of broken faces, and each contact add-on's keys (laws/contact_addons.hpp),
// declared by its law.
std::vector<KeyDef> optional_law_keys() {
    std::vector<KeyDef> out{
        real("material.residual_friction", "1", -1.0, 100.0, "-1",
             "Coulomb coefficient of the faces of a broken bond (Yade JCFpm's residual friction); negative: "
             "material.friction, the faces not told apart"),
    };
    each_addon([&](auto i) {
        for (KeyDef &k : ContactAddOn<i.value>::keys())
            out.push_back(std::move(k));
    });
    return out;
}

// The loading modes' own keys (sim/protocols/), each mode's in its file.
std::vector<KeyDef> loading_mode_keys() {
    std::vector<KeyDef> out;
    for (const LoadingMode &m : loading_modes())
        for (const KeyDef &k : m.keys)
            out.push_back(k);
    return out;
}

// loading.protocol: one choice per mode, its help from theirs.
KeyDef protocol_key() {
    std::vector<std::string> names;
    std::string help = "the loading mode:";
    for (const LoadingMode &m : loading_modes()) {
        names.push_back(m.name);
        help += " " + m.name + ": " + m.help + ";";
    }
    help.back() = '.';
    return text("loading.protocol", "\"monotonic\"", std::move(names), std::move(help));
}

// The dynamic moment-tensor recorder (sim/moment_recorder.hpp).
std::vector<KeyDef> moment_recorder_keys() {
    return {
        flag("ae.dynamic_moments", "false",
             "record dynamic moment tensors (Hazzard & Young: the force changes the broken bonds' particles exert on "
             "their surroundings, in-run); off: the static tensors of the released bond forces only"),
        real("ae.moment_radius", "m", 0.0, 1e6, "0",
             "dynamic moment tensors: also the free particles within this of a break join its source; 0: the broken "
             "bond's two particles"),
        real("ae.moment_window", "s", 0.0, 1e6, "0",
             "dynamic moment tensors: a source is read until this long after its last break; 0: the link time "
             "(ae.time_window, else Lc / (0.5 Vs0), Vs0 from the contact modulus)"),
        integer("ae.moment_interval_steps", 1, 1e9, "5", "dynamic moment tensors: steps between two readings"),
        flag("ae.softening_onsets", "false",
             "record the step each bond first passes its strength (when it sheds most of its energy and radiates, "
             "long before it breaks at alpha): /events/softening, the wave sources location is judged against"),
    };
}

// Published values a case is compared with: ensembles and figures draw them only where a case declares them.
std::vector<KeyDef> reference_keys() {
    return {
        text("reference.source", "\"\"", {},
             "where the reference values come from (e.g. \"Ji & Di 2013\"); \"\": none"),
        real("reference.youngs_modulus", "Pa", 0.0, 1e15, "0", "reference elastic modulus (0: none)"),
        real("reference.peak_strain", "1", 0.0, 10.0, "0", "reference strain at the peak stress (0: none)"),
        real("reference.onset_strain", "1", 0.0, 10.0, "0", "reference AE onset strain (0: none)"),
        real("reference.b_value", "1", 0.0, 100.0, "0", "reference Gutenberg-Richter b (0: none)"),
    };
}

// The model's keys (case, specimen, material, bonds, platens, loading,
// integration, the optional laws), then the recording keys.
// The keys kept in groups of their own, beside make_schema's.
std::vector<KeyDef> (*const key_groups[])() = {optional_law_keys, loading_mode_keys, moment_recorder_keys,
                                               reference_keys, recording_keys};

std::vector<KeyDef> make_schema() {
    std::vector<KeyDef> keys{
        text("case.name", "\"\"", {}, "run name; default: the case file's stem"),
        text("case.description", "\"\"", {}, "free text"),
        integer("case.seed", 0, 9.007e15, "1", "seed of every random draw (packing, strengths)"),

        text("specimen.source", "\"generate\"", {"generate", "csv"}, "generated packing or particles from CSV"),
        text("specimen.csv", "\"\"", {},
             "particle CSV (x,y,z,radius[,motion,vx,vy,vz,wx,wy,wz]), relative to the case file"),
        vec3("specimen.box", "m", 1e-9, 1e6, "[0.1, 0.1, 0.1]", "box edge lengths; the box spans [0, box]"),
        text("specimen.shape", "\"box\"", {"box", "cylinder", "disc"},
             "a generated specimen fills the box, the cylinder inscribed along z (a core: box = [D, D, H]) or along y "
             "(a Brazilian disc: box = [D, t, H], H <= D cutting two flats for the platens)"),
        positive("specimen.diameter_mean", "m", 1e3, "7e-3", "mean sphere diameter"),
        real("specimen.diameter_sd_ratio", "1", 0.0, 1.0, "0.1", "diameter standard deviation / mean"),
        positive("specimen.diameter_min_ratio", "1", 1.0, "0.8", "truncation of the diameter distribution / mean"),
        real("specimen.diameter_max_ratio", "1", 1.0, 100.0, "1.2", "truncation of the diameter distribution / mean"),
        integer("specimen.count", 1, 1e9, "3262", "number of spheres (when solid_fraction = 0)"),
        real("specimen.solid_fraction", "1", 0.0, 0.74, "0",
             "> 0: fill the box to this solid fraction instead of count"),
        positive("specimen.density", "kg/m^3", 1e6, "2500", "sphere density"),
        integer("specimen.relax_sweeps", 1, 1e8, "20000", "relaxation budget of the packing generator"),
        positive("specimen.overlap_tolerance", "1", 1.0, "1e-5", "relaxation target: largest overlap / mean diameter"),

        text("bonds.source", "\"contacts\"", {"contacts", "csv", "none"},
             "bond every touching pair, list them, or none"),
        text("bonds.csv", "\"\"", {}, "bond CSV (i,j: particle rows, 0-based), relative to the case file"),
        real("bonds.gap_ratio", "1", 0.0, 1.0, "1e-3", "pairs with gap <= gap_ratio (rA + rB) are bonded"),
        text("bonds.contact_rest", "\"radii\"", {"radii", "bonded_distance"},
             "a bonded pair's contact is compressed below rA + rB, or below its bonded distance (stress-free start, "
             "the contact engaged with the bond; kept after the break)"),
        positive("bonds.radius_ratio", "1", 10.0, "1.0", "lambda: bond disk radius / min(rA, rB)"),
        positive("bonds.tensile_strength_mean", "Pa", 1e15, "100e6", "mean tensile strength"),
        real("bonds.tensile_strength_sd", "Pa", 0.0, 1e15, "10e6", "tensile strength standard deviation"),
        positive("bonds.shear_strength_mean", "Pa", 1e15, "100e6", "mean shear strength"),
        real("bonds.shear_strength_sd", "Pa", 0.0, 1e15, "10e6", "shear strength standard deviation"),

        positive("damage.alpha", "1", 1e6, "2.0", "breaking strain ratio eps_b / eps_0"),
        real("damage.beta", "1", 0.0, 1.0, "0.2", "residual strength ratio"),
        positive("damage.eps_r_ratio", "1", 1e6, "1.2", "end of softening eps_r / eps_0 (> 1, <= alpha)"),

        positive("material.youngs_modulus", "Pa", 1e16, "30e9", "E0 of contacts and bonds"),
        positive("material.ks_over_kn", "1", 100.0, "0.4", "shear / normal stiffness"),
        text("material.contact_stiffness", "\"pair\"", {"pair", "series"},
             "contact kn from E0: pair, pi (rA + rB) E0 / 4; series, each sphere a spring pi D E0 / 4 and the two in "
             "series"),
        text("material.bond_stiffness", "\"pair\"", {"pair", "series"},
             "bond Kn from E0: pair, E0 A / (rA + rB); series, each sphere a bar E0 A / D and the two in series"),
        real("material.friction", "1", 0.0, 100.0, "0.5", "particle-particle Coulomb coefficient"),
        positive("material.restitution", "1", 1.0, "0.5", "coefficient of restitution of the dashpots"),
        text("material.damping_rule", "\"no_tension_exact\"", {"no_tension_exact", "closed_form"},
             "zeta solved so the no-tension contact gives the restitution exactly, or model.md §3's closed form"),

        flag("platens.enabled", "true", "bottom and top platens: at z = 0 and box.z, or touching a generated specimen"),
        real("platens.friction", "1", 0.0, 100.0, "0.0", "particle-platen Coulomb coefficient"),
        real("platens.top_velocity", "m/s", -1e5, 1e5, "0.03", "downward speed of the top platen"),
        real("platens.bottom_velocity", "m/s", -1e5, 1e5, "0.0", "upward speed of the bottom platen"),

        real("confinement.pressure", "Pa", 0.0, 1e12, "0",
             "> 0: a triaxial test: four frictionless side walls servo-controlled to this stress, after a hydrostatic "
             "stage"),
        real("confinement.tolerance", "1", 0.0, 1.0, "0.02", "each wall held within this fraction of the pressure",
             true),
        real("confinement.servo_gain", "1", 0.0, 1.0, "0.5",
             "fraction of a wall's stress error corrected per step were all its face layer touching", true),
        positive("confinement.max_wall_speed", "m/s", 1e5, "1.0", "the servo's speed limit"),
        integer("confinement.hold_steps", 1, 1e12, "2000",
                "the hydrostatic stage ends after this many steps with all six walls within the tolerance"),
        text(
            "loading.mode", "\"compression\"", {"compression", "direct_tension"},
            "compression between the platens, or direct tension: the end layers gripped (bottom fixed, top pulled up)"),
        positive("loading.grip_velocity", "m/s", 1e5, "0.03", "direct tension: the top grip's upward speed"),
        positive("loading.grip_layer_ratio", "1", 100.0, "1.0",
                 "direct tension: the grips hold the particles whose centres lie within this many mean diameters of "
                 "each end"),
        real("loading.final_strain", "1", 0.0, 1.0, "0.025",
             "stop at this platen strain (platens enabled; direct tension: this elongation)"),
        real("loading.end_time", "s", 0.0, 1e9, "0", "> 0: stop at this time instead of the strain"),
        protocol_key(),

        positive("integration.dt", "s", 1.0, "7.5e-8", "time step"),
        real("integration.dt_ratio", "1", 0.0, 10.0, "0",
             "> 0: dt = dt_ratio x the estimated critical step (instead of integration.dt)"),
        positive("integration.dt_safety", "1", 1.0, "0.8", "refuse dt above dt_safety x the critical step"),
        text("integration.kernel", "\"fast\"", {"fast", "reference"},
             "fast: Verlet list, Morton order, vectorised OpenMP loops; reference: the serial oracle"),
        positive("integration.verlet_skin_ratio", "1", 10.0, "0.1", "Verlet skin / mean diameter (fast kernel)"),
        flag("integration.morton_reorder", "true", "reorder particles along a Morton curve at each Verlet rebuild"),
        text("integration.precision", "\"double\"", {"double", "mixed"},
             "fast kernel's pair arithmetic: double, or mixed (single-precision pair arithmetic; positions, forces and "
             "accumulated bond and spring state double)"),
        flag("integration.deterministic", "false",
             "fast kernel: results bitwise identical for any thread count (fixed work chunks)"),
        integer("integration.deterministic_chunks", 1, 4096, "8",
                "work chunks of the deterministic mode (more threads than chunks do not help)"),
        real("integration.local_damping", "1", 0.0, 0.99, "0.0",
             "alpha of local damping: each force and torque component times 1 - alpha sign(F v) (PFC, Yade; 0: none)"),
        vec3("integration.gravity", "m/s^2", -1e6, 1e6, "[0.0, 0.0, 0.0]", "gravity"),
    };
    for (std::vector<KeyDef> (*group)() : key_groups)
        for (KeyDef &k : group())
            keys.push_back(std::move(k));
    return keys;
}

} // namespace

const std::vector<KeyDef> &case_schema() {
    static const std::vector<KeyDef> schema = make_schema();
    return schema;
}

const KeyDef *find_key(const std::string &path) {
    for (const KeyDef &k : case_schema())
        if (k.path == path)
            return &k;
    return nullptr;
}

namespace {

// Levenshtein distance, case-insensitive: how many letters to change, add or drop.
std::size_t edit_distance(const std::string &a, const std::string &b) {
    std::vector<std::size_t> row(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j)
        row[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
        std::size_t diagonal = row[0];
        row[0] = i;
        for (std::size_t j = 1; j <= b.size(); ++j) {
            const bool same = std::tolower(static_cast<unsigned char>(a[i - 1])) ==
                              std::tolower(static_cast<unsigned char>(b[j - 1]));
            const std::size_t next = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (same ? 0 : 1)});
            diagonal = row[j];
            row[j] = next;
        }
    }
    return row[b.size()];
}

} // namespace

std::string did_you_mean(const std::string &path) {
    // the nearest key, or the key of the same name in another section; none when nothing is close
    const std::string leaf = path.substr(path.rfind('.') + 1);
    const KeyDef *best = nullptr;
    std::size_t best_distance = 0;
    for (const KeyDef &k : case_schema()) {
        const std::size_t d = std::min(edit_distance(path, k.path),
                                       leaf == k.path.substr(k.path.rfind('.') + 1) ? std::size_t{1} : path.size());
        if (!best || d < best_distance) {
            best = &k;
            best_distance = d;
        }
    }
    return best && best_distance <= std::max<std::size_t>(2, path.size() / 5) ? best->path : std::string();
}

bool is_section(const std::string &prefix) {
    for (const KeyDef &k : case_schema())
        if (k.path.rfind(prefix + ".", 0) == 0)
            return true;
    return false;
}

const char *type_name(KeyType t) {
    switch (t) {
    case KeyType::real:
        return "a number";
    case KeyType::integer:
        return "an integer";
    case KeyType::boolean:
        return "true or false";
    case KeyType::string:
        return "a string";
    case KeyType::real_array:
        return "an array of numbers";
    }
    return "?";
}

} // namespace aedem
