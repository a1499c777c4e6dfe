#include "app/run_setup.hpp"

#include "app/case_run.hpp"
#include "app/plausibility.hpp"
#include "core/version.hpp"
#include "io/console.hpp"
#include "io/sha256.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

namespace aedem::setup {

Prepared prepare(const RunOptions &o) {
    // every value checked when bound, before the (possibly long) scene build
    Prepared p{o.case_text.empty() ? CaseSpec::load(o.case_path, o.sets)
                                   : CaseSpec::parse(o.case_text, o.case_path, o.sets),
               {},
               0.0,
               {}};
    p.built = build_scene(p.spec);
    p.warnings = plausibility_warnings(p.spec, p.built); // refuses a scene that cannot be meant, before the rest
    if (const std::size_t wanted = p.spec.sensors.count; wanted > 0) {
        const std::size_t found = choose_sensors(p.built.scene.particles, wanted).id.size();
        if (found < wanted)
            p.spec.fail("sensors.count", fmt::format("{} sensors asked, but the specimen has only {} free particles on "
                                                     "its side faces to carry them",
                                                     wanted, found));
    }
    p.dt_limit = p.spec.integration.dt_safety * p.built.estimate.dt_critical;
    return p;
}

void print_warnings(const Prepared &p, bool quiet) {
    if (quiet)
        return;
    for (const std::string &w : p.warnings)
        say_to(stderr, "aedem: warning: {}\n", w);
}

std::string output_folder(const RunOptions &o, const CaseSpec &spec) {
    namespace fs = std::filesystem;
    if (o.out_dir.empty()) {
        fs::create_directories(fs::path("out") / spec.case_.name);
        return (fs::path("out") / spec.case_.name).string();
    }
    return create_out_folder(o.out_dir);
}

void check_writable(const std::string &folder) {
    const std::string probe = folder + "/.aedem_write_test";
    std::ofstream f(probe);
    if (!f)
        throw CaseError(fmt::format("--out {}: the folder is not writable", folder));
    f.close();
    std::filesystem::remove(probe);
}

std::string test_kind(const Prepared &p) {
    const BuiltScene &b = p.built;
    if (p.spec.specimen.shape == CaseSpec::Specimen::Shape::disc)
        return "brazilian";
    if (b.frame.tension)
        return "direct_tension";
    if (b.confined)
        return "confined_compression";
    if (const std::string &kind = find_loading_mode(p.spec.loading.protocol).test_kind; !kind.empty())
        return kind;
    return b.scene.platens.empty() ? "none" : "uniaxial_compression";
}

RunMetadata metadata(const Prepared &p, const RunOptions &o) {
    RunMetadata m;
    m.case_path = p.spec.config().path();
    m.case_text = p.spec.config().case_text();
    m.case_sha256 = sha256_hex(m.case_text);
    m.resolved_config = p.spec.config().resolved_toml();
    m.version = version_string;
    m.argv = o.argv;
    m.seed = p.built.seed;
    m.threads = o.threads;
    m.test_kind = test_kind(p);
    const BuiltScene &b = p.built;
    m.derived["particle_count"] = {static_cast<double>(b.scene.particles.size()), "1"};
    m.derived["bond_count"] = {static_cast<double>(b.scene.bonds.size()), "1"};
    m.derived["mean_diameter"] = {b.mean_diameter, "m"};
    m.derived["density"] = {p.spec.specimen.density, "kg/m^3"};
    m.derived["mean_coordination"] = {b.mean_coordination, "1"};
    m.derived["bond_fabric_min_eigenvalue"] = {b.fabric[0], "1"};
    m.derived["bond_fabric_max_eigenvalue"] = {b.fabric[2], "1"};
    m.derived["dt"] = {b.scene.dt, "s"};
    m.derived["dt_critical"] = {p.built.estimate.dt_critical, "s"};
    m.derived["damping_ratio"] = {b.scene.material.damping_ratio, "1"};
    m.derived["steps_to_end"] = {static_cast<double>(b.steps_to_end), "1"};
    if (p.spec.platens.enabled)
        m.derived["platen_speed_over_wave_speed"] = {loading_speed_over_wave(p.spec), "1"};
    m.warnings = p.warnings;
    m.derived["initial_height"] = {b.frame.initial_height, "m"};
    m.derived["loaded_area"] = {b.frame.area, "m^2"};
    m.derived["particles_touching_bottom"] = {static_cast<double>(b.touching_bottom), "1"};
    m.derived["particles_touching_top"] = {static_cast<double>(b.touching_top), "1"};
    if (p.spec.specimen.shape == CaseSpec::Specimen::Shape::disc) {
        m.derived["disc_diameter"] = {p.spec.specimen.box[0], "m"};
        m.derived["disc_thickness"] = {p.spec.specimen.box[1], "m"};
    }
    if (b.frame.tension) {
        m.derived["direct_tension"] = {1.0, "1"};
        m.derived["grip_velocity"] = {b.frame.grip_velocity, "m/s"};
    }
    if (b.confined) {
        m.derived["confining_pressure"] = {b.confinement.pressure, "Pa"};
        m.derived["confining_tolerance"] = {b.confinement.tolerance, "1"};
        const char *sides[4] = {"x_low", "x_high", "y_low", "y_high"};
        for (int w = 0; w < 4; ++w)
            m.derived[std::string("particles_touching_") + sides[w]] = {
                static_cast<double>(b.touching_sides[static_cast<std::size_t>(w)]), "1"};
    }
    if (b.generated) {
        m.derived["solid_fraction"] = {b.generator.solid_fraction, "1"};
        m.derived["porosity"] = {b.generator.porosity, "1"};
        m.derived["largest_initial_overlap"] = {b.generator.largest_overlap, "m"};
        m.derived["relaxed_overlap_ratio"] = {b.generator.largest_overlap_relaxed, "1"};
        m.derived["generator_seconds"] = {b.generator.seconds, "s"};
    }
    return m;
}

double rest_energy(const ParticleStore &p) {
    double e = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i)
        e += p.kinetic_energy(i);
    return e;
}

// More threads than cores wait on each other at every barrier of every step.
void warn_oversubscribed(int threads) {
    const int cores = omp_get_num_procs();
    if (threads > cores)
        say_to(stderr,
               "aedem: warning: {} threads on {} cores: the threads share cores and wait for each other at every "
               "step (many times slower); use --threads {} or fewer\n",
               threads, cores, cores);
}

std::string checkpoint_path(const std::string &folder) {
    return folder + "/checkpoint.h5";
}

// A checkpoint's size before one is written: the particles', bonds' and contacts' state in doubles.
std::uint64_t checkpoint_estimate(const Scene &s) {
    return 64 * 1024 + 8 * (30 * s.particles.size() + 25 * s.bonds.size() + 8 * s.contacts.size());
}

// The clustering's time window as a run can know it for a length window:
// Tc = length / (0.5 Vs0) unless the case gives it (the modulus is measured only
// after the run: the contact modulus E0 bounds it from above).
double run_time_window(const Prepared &p, double length) {
    const CaseSpec::Ae &a = p.spec.ae;
    if (a.time_window > 0.0)
        return a.time_window;
    const Scene &s = p.built.scene;
    const ParticleStore &ps = s.particles;
    const double density = ps.size() ? ps.mass[0] / (4.0 / 3.0 * std::numbers::pi * std::pow(ps.radius[0], 3)) : 1.0;
    const double solid = p.built.generated ? p.built.generator.solid_fraction : 1.0;
    const double g = s.material.youngs_modulus / (2.0 * (1.0 + a.poisson_ratio));
    return length / (0.5 * std::sqrt(g / (density * solid)));
}

// The kinetic-magnitude recorder's radius and window (see the case keys).
ae::KineticSettings kinetic_settings(const Prepared &p) {
    const CaseSpec::Ae &a = p.spec.ae;
    ae::KineticSettings k;
    k.interval_steps = a.kinetic_interval_steps;
    k.radius = a.kinetic_radius > 0.0  ? a.kinetic_radius
               : a.length_window > 0.0 ? a.length_window
                                       : p.built.mean_diameter;
    k.window = a.kinetic_window > 0.0 ? a.kinetic_window : run_time_window(p, k.radius);
    return k;
}

// The moment-tensor recorder's sources: linked by the clustering's windows (see the case keys).
ae::MomentSettings moment_settings(const Prepared &p) {
    const CaseSpec::Ae &a = p.spec.ae;
    ae::MomentSettings m;
    const double lc = a.length_window > 0.0 ? a.length_window : p.built.mean_diameter;
    const double tc = run_time_window(p, lc);
    m.radius = a.moment_radius;
    m.link_distance = lc;
    m.link_time = tc;
    m.window = a.moment_window > 0.0 ? a.moment_window : tc;
    m.interval_steps = a.moment_interval_steps;
    return m;
}

LoopSettings loop_settings(const Prepared &p, const OutputContent &content) {
    LoopSettings l;
    l.total_steps = p.built.steps_to_end;
    l.samples = Schedule::steps(p.spec.output.interval_steps);
    l.energy_budget = content.energy_budget;
    l.protocol = p.built.loading.make;
    if (p.built.confined)
        l.confinement = p.built.confinement;
    l.snapshots.at_strains = p.spec.output.snapshot_strains;
    l.sensors = content.sensors;
    l.sensor_rows = Schedule::steps(p.spec.sensors.interval_steps);
    if (content.kinetic_magnitude)
        l.kinetic = kinetic_settings(p);
    if (content.dynamic_moments)
        l.moments = moment_settings(p);
    l.softening = content.softening;
    return l;
}

OutputContent output_content(const CaseSpec &spec, const Scene &scene, const LoadFrame &frame) {
    OutputContent c;
    c.gauges = frame.gauges.valid();
    c.confined = frame.confined();
    const CaseSpec::Sensors &sn = spec.sensors;
    c.sensors = choose_sensors(scene.particles, sn.count, 2, sn.face_diameter);
    c.kinetic_magnitude = spec.ae.kinetic_magnitude;
    c.dynamic_moments = spec.ae.dynamic_moments;
    c.softening = spec.ae.softening_onsets && scene.bonds.size() > 0;
    c.picker = ae::PickerSettings{sn.sta_samples, sn.lta_samples, sn.trigger_ratio, sn.detrigger_ratio};
    c.enabled = !spec.output.snapshot_strains.empty();
    c.bonds = spec.output.snapshot_bonds;
    c.contacts = spec.output.snapshot_contacts;
    c.energy_budget = spec.output.energy_budget;
    return c;
}

} // namespace aedem::setup
