#include "io/case_spec.hpp"

#include "core/damping.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <system_error>

namespace aedem {

namespace {

// A CSV path from the case that names a folder, or that cannot even be looked
// at (too long, say), is refused naming its key. The error_code overload: the
// throwing one would escape as std::filesystem::filesystem_error. A file that
// does not exist is left to the reader, which names it.
void refuse_unusable_csv_path(const CaseConfig &c, const char *key, const std::string &path) {
    std::error_code ec;
    const bool folder = std::filesystem::is_directory(path, ec);
    if (ec && ec != std::errc::no_such_file_or_directory && ec != std::errc::not_a_directory)
        c.fail(key, fmt::format("'{}' cannot be looked at: {}", path, ec.message()));
    if (folder)
        c.fail(key, fmt::format("'{}' is a folder, not a CSV file", path));
}

template <class E>
E choice(const CaseConfig &c, const std::string &key, std::initializer_list<std::pair<const char *, E>> map) {
    const std::string &v = c.text(key);
    for (const auto &[name, value] : map)
        if (v == name)
            return value;
    c.fail(key, fmt::format("\"{}\" is not a known choice", v)); // the key table checked the choices already
}

std::array<double, 3> triple(const std::vector<double> &v) {
    return {v[0], v[1], v[2]};
}

void bind_specimen(const CaseConfig &c, CaseSpec::Specimen &s) {
    using Source = CaseSpec::Specimen::Source;
    s.source = choice<Source>(c, "specimen.source", {{"generate", Source::generate}, {"csv", Source::csv}});
    s.csv = c.text("specimen.csv");
    s.box = triple(c.reals("specimen.box"));
    using Shape = CaseSpec::Specimen::Shape;
    s.shape =
        choice<Shape>(c, "specimen.shape", {{"box", Shape::box}, {"cylinder", Shape::cylinder}, {"disc", Shape::disc}});
    s.diameter_mean = c.real("specimen.diameter_mean");
    s.diameter_sd_ratio = c.real("specimen.diameter_sd_ratio");
    s.diameter_min_ratio = c.real("specimen.diameter_min_ratio");
    s.diameter_max_ratio = c.real("specimen.diameter_max_ratio");
    s.count = c.integer("specimen.count");
    s.solid_fraction = c.real("specimen.solid_fraction");
    s.solid_fraction_given = c.given("specimen.solid_fraction");
    s.density = c.real("specimen.density");
    s.relax_sweeps = static_cast<int>(c.integer("specimen.relax_sweeps"));
    s.overlap_tolerance = c.real("specimen.overlap_tolerance");
    if (s.source == Source::csv) {
        if (s.csv.empty())
            c.fail("specimen.source", "\"csv\" needs specimen.csv");
        if (s.shape != Shape::box)
            c.fail("specimen.shape", "a CSV specimen is what its file holds: only \"box\" (the platens' frame)");
        s.csv = c.resolve_path(s.csv);
        refuse_unusable_csv_path(c, "specimen.csv", s.csv);
    } else {
        if (s.diameter_min_ratio >= s.diameter_max_ratio)
            c.fail("specimen.diameter_min_ratio", "must be below specimen.diameter_max_ratio");
        const double d_max = s.diameter_max_ratio * s.diameter_mean;
        if (std::min({s.box[0], s.box[1], s.box[2]}) < 2.0 * d_max)
            c.fail("specimen.box",
                   fmt::format("every edge must hold at least two of the largest spheres ({} m)", d_max));
        if (s.shape == Shape::cylinder && s.box[0] != s.box[1])
            c.fail("specimen.box", "a cylinder (a core along z) needs box = [D, D, H]: equal x and y");
        if (s.shape == Shape::disc && !(s.box[2] <= s.box[0] && s.box[2] >= 0.9 * s.box[0]))
            c.fail("specimen.box",
                   "a disc (along y, loaded across a diameter) needs box = [D, t, H] with 0.9 D <= H <= D "
                   "(below D the box cuts two flats for the platens)");
    }
}

void bind_bonds(const CaseConfig &c, CaseSpec::Bonds &b) {
    using Source = CaseSpec::Bonds::Source;
    b.source = choice<Source>(c, "bonds.source",
                              {{"contacts", Source::contacts}, {"csv", Source::csv}, {"none", Source::none}});
    b.csv = c.text("bonds.csv");
    b.gap_ratio = c.real("bonds.gap_ratio");
    b.contact_rest =
        choice<CaseSpec::Bonds::ContactRest>(c, "bonds.contact_rest",
                                             {{"radii", CaseSpec::Bonds::ContactRest::radii},
                                              {"bonded_distance", CaseSpec::Bonds::ContactRest::bonded_distance}});
    b.radius_ratio = c.real("bonds.radius_ratio");
    b.tensile_strength_mean = c.real("bonds.tensile_strength_mean");
    b.tensile_strength_sd = c.real("bonds.tensile_strength_sd");
    b.shear_strength_mean = c.real("bonds.shear_strength_mean");
    b.shear_strength_sd = c.real("bonds.shear_strength_sd");
    if (b.source == Source::csv) {
        if (b.csv.empty())
            c.fail("bonds.source", "\"csv\" needs bonds.csv");
        b.csv = c.resolve_path(b.csv);
        refuse_unusable_csv_path(c, "bonds.csv", b.csv);
    }
}

void bind_laws(const CaseConfig &c, CaseSpec &s) {
    s.damage.alpha = c.real("damage.alpha");
    s.damage.beta = c.real("damage.beta");
    s.damage.eps_r_ratio = c.real("damage.eps_r_ratio");
    each_addon([&](auto i) { std::get<i.value>(s.addons) = ContactAddOn<i.value>::bind(c); });
    using Rule = CaseSpec::Material::DampingRule;
    CaseSpec::Material &m = s.material;
    m.youngs_modulus = c.real("material.youngs_modulus");
    m.ks_over_kn = c.real("material.ks_over_kn");
    m.friction = c.real("material.friction");
    m.residual_friction = c.real("material.residual_friction");
    m.restitution = c.real("material.restitution");
    m.damping_rule = choice<Rule>(c, "material.damping_rule",
                                  {{"no_tension_exact", Rule::no_tension_exact}, {"closed_form", Rule::closed_form}});
    const std::initializer_list<std::pair<const char *, StiffnessReading>> readings{
        {"pair", StiffnessReading::pair}, {"series", StiffnessReading::series}};
    m.contact_stiffness = choice<StiffnessReading>(c, "material.contact_stiffness", readings);
    m.bond_stiffness = choice<StiffnessReading>(c, "material.bond_stiffness", readings);
    if (m.damping_rule == Rule::no_tension_exact && m.restitution <= min_restitution_no_tension)
        c.fail("material.restitution", fmt::format("must be above e^-2 = {:.4f} for the no_tension_exact rule "
                                                   "(the dashpot would be overdamped)",
                                                   min_restitution_no_tension));
    if (s.damage.eps_r_ratio <= 1.0)
        c.fail("damage.eps_r_ratio", "must be > 1");
    if (s.damage.alpha < s.damage.eps_r_ratio)
        c.fail("damage.alpha", "must be >= damage.eps_r_ratio");
}

// The loading mode's own checks and keys (sim/protocols/), after the ones every mode shares.
void bind_loading_mode(const CaseConfig &c, CaseSpec &s) {
    CaseSpec::Loading &l = s.loading;
    l.protocol = c.text("loading.protocol");
    const LoadingMode &mode = find_loading_mode(l.protocol);
    const CaseSpec::Platens &p = s.platens;
    const bool tension = l.mode == CaseSpec::Loading::Mode::direct_tension;
    l.bound = mode.bind(LoadingCase{c, p.enabled, tension, s.confinement.enabled(), p.top_velocity, p.bottom_velocity,
                                    l.final_strain, l.end_time});
    // what a mode forgot to refuse: the confined test and direct tension run their own loading
    if (l.protocol != "monotonic" && s.confinement.enabled())
        c.fail("confinement.pressure", fmt::format("a confined test is not combined with \"{}\"", l.protocol));
    if (l.protocol != "monotonic" && tension)
        c.fail("loading.protocol", fmt::format("\"{}\" is not combined with direct tension", l.protocol));
    for (const LoadingMode &other : loading_modes())
        if (&other != &mode)
            for (const KeyDef &k : other.keys)
                c.set_aside(k.path); // app/plausibility warns when one is given
}

void bind_loading(const CaseConfig &c, CaseSpec &s) {
    CaseSpec::Platens &p = s.platens;
    p.enabled = c.boolean("platens.enabled");
    p.friction = c.real("platens.friction");
    p.top_velocity = c.real("platens.top_velocity");
    p.bottom_velocity = c.real("platens.bottom_velocity");
    CaseSpec::Loading &l = s.loading;
    l.final_strain = c.real("loading.final_strain");
    l.end_time = c.real("loading.end_time");
    using Mode = CaseSpec::Loading::Mode;
    l.mode =
        choice<Mode>(c, "loading.mode", {{"compression", Mode::compression}, {"direct_tension", Mode::direct_tension}});
    l.grip_velocity = c.real("loading.grip_velocity");
    l.grip_layer_ratio = c.real("loading.grip_layer_ratio");
    if (l.mode == Mode::direct_tension) {
        if (p.enabled)
            c.fail("loading.mode", "direct tension grips the end layers: set platens.enabled = false");
    } else if (l.end_time <= 0.0 && !(p.enabled && p.top_velocity + p.bottom_velocity > 0.0)) {
        c.fail("loading.end_time", "must be > 0 when the platens do not approach each other");
    }
    CaseSpec::Confinement &cf = s.confinement;
    cf.pressure = c.real("confinement.pressure");
    cf.tolerance = c.real("confinement.tolerance");
    cf.servo_gain = c.real("confinement.servo_gain");
    cf.max_wall_speed = c.real("confinement.max_wall_speed");
    cf.hold_steps = c.integer("confinement.hold_steps");
    if (cf.enabled() && l.mode == Mode::direct_tension)
        c.fail("confinement.pressure", "direct tension is not confined");
    if (cf.enabled() && s.specimen.shape != CaseSpec::Specimen::Shape::box)
        c.fail("confinement.pressure",
               "the confining walls are planes for a box specimen: a membrane for cylinders and "
               "discs is not built (specimen.shape = \"box\")");
    if (cf.enabled()) {
        if (!p.enabled)
            c.fail("confinement.pressure", "a confined test needs the platens");
        if (l.end_time > 0.0)
            c.fail("loading.end_time", "a confined test ends at loading.final_strain");
        if (!(p.top_velocity + p.bottom_velocity > 0.0))
            c.fail("platens.top_velocity", "the platens must approach each other after the hydrostatic stage");
    }
    bind_loading_mode(c, s);
}

void bind_integration(const CaseConfig &c, CaseSpec::Integration &i) {
    using Kernel = CaseSpec::Integration::Kernel;
    using Precision = CaseSpec::Integration::Precision;
    i.dt = c.real("integration.dt");
    i.dt_ratio = c.real("integration.dt_ratio");
    i.dt_safety = c.real("integration.dt_safety");
    i.local_damping = c.real("integration.local_damping");
    i.kernel = choice<Kernel>(c, "integration.kernel", {{"fast", Kernel::fast}, {"reference", Kernel::reference}});
    i.verlet_skin_ratio = c.real("integration.verlet_skin_ratio");
    i.morton_reorder = c.boolean("integration.morton_reorder");
    i.precision =
        choice<Precision>(c, "integration.precision", {{"double", Precision::double_}, {"mixed", Precision::mixed}});
    i.deterministic = c.boolean("integration.deterministic");
    i.deterministic_chunks = static_cast<int>(c.integer("integration.deterministic_chunks"));
    i.gravity = triple(c.reals("integration.gravity"));
    if (i.precision != Precision::double_ && i.kernel == Kernel::reference)
        throw CaseError(fmt::format("{}: the reference kernel is the double-precision oracle; \"{}\" needs "
                                    "integration.kernel = \"fast\"",
                                    c.locate("integration.precision"), c.text("integration.precision")));
}

void bind_ae(const CaseConfig &c, CaseSpec::Ae &a, CaseSpec::Sensors &s) {
    a.length_window = c.real("ae.length_window");
    a.time_window = c.real("ae.time_window");
    a.poisson_ratio = c.real("ae.poisson_ratio");
    a.poisson_ratio_given = c.given("ae.poisson_ratio");
    a.onset_fraction = c.real("ae.onset_fraction");
    a.magnitude_from_largest_break = c.text("ae.magnitude_energy") == "largest_break";
    a.kinetic_magnitude = c.boolean("ae.kinetic_magnitude");
    a.kinetic_radius = c.real("ae.kinetic_radius");
    a.kinetic_window = c.real("ae.kinetic_window");
    a.kinetic_interval_steps = c.integer("ae.kinetic_interval_steps");
    a.dynamic_moments = c.boolean("ae.dynamic_moments");
    a.softening_onsets = c.boolean("ae.softening_onsets");
    a.moment_radius = c.real("ae.moment_radius");
    a.moment_window = c.real("ae.moment_window");
    a.moment_interval_steps = c.integer("ae.moment_interval_steps");
    s.count = static_cast<std::size_t>(c.integer("sensors.count"));
    s.interval_steps = c.integer("sensors.interval_steps");
    s.face_diameter = c.real("sensors.face_diameter");
    s.active_sources = static_cast<std::size_t>(c.integer("sensors.active_sources"));
    s.sta_samples = static_cast<int>(c.integer("sensors.sta_samples"));
    s.lta_samples = static_cast<int>(c.integer("sensors.lta_samples"));
    s.trigger_ratio = c.real("sensors.trigger_ratio");
    s.detrigger_ratio = c.real("sensors.detrigger_ratio");
    if (!(s.detrigger_ratio < s.trigger_ratio))
        throw CaseError(fmt::format("{}: must be below sensors.trigger_ratio ({}), or the picker never re-arms",
                                    c.locate("sensors.detrigger_ratio"), s.trigger_ratio));
}

void bind_reference(const CaseConfig &c, CaseSpec::Reference &r) {
    r.source = c.text("reference.source");
    r.youngs_modulus = c.real("reference.youngs_modulus");
    r.peak_strain = c.real("reference.peak_strain");
    r.onset_strain = c.real("reference.onset_strain");
    r.b_value = c.real("reference.b_value");
}

void bind_output(const CaseConfig &c, CaseSpec::Output &o) {
    o.ae_analysis = c.boolean("output.ae_analysis");
    o.interval_steps = c.integer("output.interval_steps");
    // snapshots follow the case's own end, not the paper's strains: fractions of the final strain unless told
    const double every = c.real("output.snapshot_every"), final_strain = c.real("loading.final_strain");
    const std::vector<double> named = c.reals("output.snapshot_strains");
    if (c.given("output.snapshot_strains"))
        o.snapshot_strains = named;
    else if (every <= 0.0)
        for (double fraction : default_snapshot_fractions)
            o.snapshot_strains.push_back(fraction * final_strain);
    if (every > 0.0) {
        if (final_strain / every > 1000.0)
            c.fail("output.snapshot_every", fmt::format("{} snapshots to loading.final_strain {}: at most 1000",
                                                        final_strain / every, final_strain));
        for (int k = 1; k * every <= final_strain * (1.0 + 1e-12); ++k)
            o.snapshot_strains.push_back(k * every);
    }
    std::sort(o.snapshot_strains.begin(), o.snapshot_strains.end());
    o.snapshot_strains.erase(std::unique(o.snapshot_strains.begin(), o.snapshot_strains.end()),
                             o.snapshot_strains.end());
    o.snapshot_bonds = c.boolean("output.snapshot_bonds");
    o.snapshot_contacts = c.boolean("output.snapshot_contacts");
    o.energy_budget = c.boolean("output.energy_budget");
    o.figures = c.boolean("output.figures");
    o.xdmf = c.boolean("output.xdmf");
    o.checkpoint_interval_steps = c.integer("output.checkpoint_interval_steps");
    o.checkpoint_minutes = c.real("output.checkpoint_minutes");
    o.progress_seconds = c.real("output.progress_seconds");
}

} // namespace

CaseSpec CaseSpec::bind(std::shared_ptr<const CaseConfig> config) {
    const CaseConfig &c = *config;
    CaseSpec s;
    s.config_ = std::move(config);
    s.case_.name = c.name();
    s.case_.description = c.text("case.description");
    s.case_.seed = static_cast<std::uint64_t>(c.integer("case.seed"));
    (void)c.text("case.name"); // bound through c.name(), which falls back to the file's stem
    // in the order of the old checks, so a case with several errors names the same one first
    bind_ae(c, s.ae, s.sensors);
    bind_integration(c, s.integration);
    bind_laws(c, s);
    bind_specimen(c, s.specimen);
    bind_bonds(c, s.bonds);
    bind_loading(c, s);
    bind_output(c, s.output);
    bind_reference(c, s.reference);
    return s;
}

CaseSpec CaseSpec::load(const std::string &path, const std::vector<std::string> &overrides) {
    return bind(std::make_shared<const CaseConfig>(CaseConfig::load(path, overrides)));
}

CaseSpec CaseSpec::parse(const std::string &text, const std::string &path, const std::vector<std::string> &overrides) {
    return bind(std::make_shared<const CaseConfig>(CaseConfig::parse(text, path, overrides)));
}

} // namespace aedem
