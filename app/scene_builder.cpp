#include "app/scene_builder.hpp"

#include "core/bond_factory.hpp"
#include "core/damping.hpp"
#include "core/fabric.hpp"
#include "io/csv_reader.hpp"
#include "laws/contact_law.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <numbers>
#include <set>
#include <stdexcept>
#include <unordered_map>

namespace aedem {

namespace {

Motion parse_motion(const CsvTable &t, std::size_t r, int c) {
    const std::string &v = t.rows[r][static_cast<std::size_t>(c)];
    if (v == "free" || v == "0")
        return Motion::free;
    if (v == "fixed" || v == "1")
        return Motion::fixed;
    if (v == "driven" || v == "2")
        return Motion::driven;
    throw CsvError(fmt::format("{}: '{}' is not free, fixed or driven", t.where(r, c), v));
}

// Two spheres at (nearly) one centre have no contact normal: the critical
// time step and every force between them would be NaN. A hash of cells the
// size of the tolerance finds them in O(n), lattices included.
void reject_coincident(const CsvTable &t, const ParticleStore &p, int cx) {
    double r_max = 0.0;
    for (double r : p.radius)
        r_max = std::max(r_max, r);
    const double h = 2e-6 * r_max; // the largest tolerance 1e-6 (ra + rb)
    if (!(h > 0.0))
        return;
    struct KeyHash {
        std::size_t operator()(const std::array<std::int64_t, 3> &k) const { // unsigned: wraps, never overflows
            return static_cast<std::size_t>(static_cast<std::uint64_t>(k[0]) * 73856093u ^
                                            static_cast<std::uint64_t>(k[1]) * 19349663u ^
                                            static_cast<std::uint64_t>(k[2]) * 83492791u);
        }
    };
    std::unordered_map<std::array<std::int64_t, 3>, std::vector<std::size_t>, KeyHash> cells;
    // far-off coordinates share the outermost cells (the cast of a larger value is undefined); distances still decide
    const auto index = [h](double c) {
        return static_cast<std::int64_t>(std::clamp(std::floor(c / h), -4.0e15, 4.0e15));
    };
    const auto cell = [&](std::size_t i) {
        return std::array<std::int64_t, 3>{index(p.x[i]), index(p.y[i]), index(p.z[i])};
    };
    for (std::size_t b = 0; b < p.size(); ++b) {
        const std::array<std::int64_t, 3> c = cell(b);
        for (int dx = -1; dx <= 1; ++dx)
            for (int dy = -1; dy <= 1; ++dy)
                for (int dz = -1; dz <= 1; ++dz) {
                    const auto it = cells.find({c[0] + dx, c[1] + dy, c[2] + dz});
                    if (it == cells.end())
                        continue;
                    for (std::size_t a : it->second) {
                        const double tolerance = 1e-6 * (p.radius[a] + p.radius[b]);
                        const double ex = p.x[b] - p.x[a], ey = p.y[b] - p.y[a], ez = p.z[b] - p.z[a];
                        if (ex * ex + ey * ey + ez * ez <= tolerance * tolerance)
                            throw CsvError(
                                fmt::format("{}: the sphere has the centre of the one on line {} (closer than "
                                            "1e-6 of their radii): two spheres cannot share a centre",
                                            t.where(b, cx), t.line_of_row[a]));
                    }
                }
        cells[c].push_back(b);
    }
}

void load_particles_csv(const CaseSpec &spec, Scene &s, double density) {
    const std::string &path = spec.specimen.csv;
    const CsvTable t = read_csv(path, {"x", "y", "z", "radius"}, {"motion", "vx", "vy", "vz", "wx", "wy", "wz"});
    ParticleStore &p = s.particles;
    p.resize(t.rows.size());
    const int cx = t.column("x"), cy = t.column("y"), cz = t.column("z"), cr = t.column("radius");
    const int cm = t.column("motion");
    const int cv[6] = {t.column("vx"), t.column("vy"), t.column("vz"), t.column("wx"), t.column("wy"), t.column("wz")};
    AlignedVector<double> *vel[6] = {&p.vx, &p.vy, &p.vz, &p.wx, &p.wy, &p.wz};
    for (std::size_t r = 0; r < t.rows.size(); ++r) {
        p.x[r] = t.number(r, cx);
        p.y[r] = t.number(r, cy);
        p.z[r] = t.number(r, cz);
        const double radius = t.number(r, cr);
        if (!(radius > 0.0))
            throw CsvError(fmt::format("{}: radius must be > 0, got {}", t.where(r, cr), radius));
        if (cm >= 0)
            p.motion[r] = static_cast<std::uint8_t>(parse_motion(t, r, cm));
        for (int k = 0; k < 6; ++k)
            if (cv[k] >= 0)
                (*vel[k])[r] = t.number(r, cv[k]);
        if (p.motion[r] == static_cast<std::uint8_t>(Motion::fixed))
            for (int k = 0; k < 6; ++k)
                (*vel[k])[r] = 0.0;
        p.set_sphere(r, radius, density);
        if (!std::isfinite(p.mass[r]) || !(p.mass[r] > 0.0))
            throw CsvError(fmt::format("{}: radius {} gives a sphere mass of {} kg, not a finite positive number",
                                       t.where(r, cr), radius, p.mass[r]));
    }
    reject_coincident(t, p, cx);
    // the platens load the box's bottom and top faces, and the stress is the force over its cross-section
    if (spec.platens.enabled) {
        const auto &box = spec.specimen.box;
        for (std::size_t r = 0; r < p.size(); ++r) {
            const double c[3] = {p.x[r], p.y[r], p.z[r]};
            for (int a = 0; a < 3; ++a)
                if (c[a] < 0.0 || c[a] > box[a])
                    throw CsvError(
                        fmt::format("{}: the centre ({:.6g}, {:.6g}, {:.6g}) m lies outside specimen.box "
                                    "[0, {:.6g}] x [0, {:.6g}] x [0, {:.6g}] m, between whose faces the platens "
                                    "load the specimen",
                                    t.where(r, a == 0   ? cx
                                               : a == 1 ? cy
                                                        : cz),
                                    c[0], c[1], c[2], box[0], box[1], box[2]));
        }
    }
}

void load_bonds_csv(const CaseSpec &spec, Scene &s, const BondRecipe &recipe, Random &rng) {
    const std::string &path = spec.bonds.csv;
    const CsvTable t = read_csv(path, {"i", "j"}, {"tensile_strength", "shear_strength"});
    const int ci = t.column("i"), cj = t.column("j");
    const int ct = t.column("tensile_strength"), cs = t.column("shear_strength");
    std::set<std::pair<std::uint32_t, std::uint32_t>> seen;
    const double n = static_cast<double>(s.particles.size());
    for (std::size_t r = 0; r < t.rows.size(); ++r) {
        const double a = t.number(r, ci), b = t.number(r, cj);
        for (auto [v, c] : {std::pair{a, ci}, std::pair{b, cj}})
            if (v < 0 || v >= n || v != std::floor(v))
                throw CsvError(fmt::format("{}: {} is not a particle row (0 to {})", t.where(r, c), v, n - 1));
        if (a == b)
            throw CsvError(fmt::format("{}: a particle cannot bond to itself", t.where(r, cj)));
        const auto ia = static_cast<std::uint32_t>(a), ib = static_cast<std::uint32_t>(b);
        if (!seen.insert({std::min(ia, ib), std::max(ia, ib)}).second)
            throw CsvError(fmt::format("{}: duplicate bond {}-{}", t.where(r, ci), ia, ib));
        double ts = draw_positive_strength(rng, recipe.tensile_mean, recipe.tensile_sd);
        double ss = draw_positive_strength(rng, recipe.shear_mean, recipe.shear_sd);
        if (ct >= 0)
            ts = t.number(r, ct);
        if (cs >= 0)
            ss = t.number(r, cs);
        if (!(ts > 0.0))
            throw CsvError(fmt::format("{}: strength must be > 0", t.where(r, ct)));
        if (!(ss > 0.0))
            throw CsvError(fmt::format("{}: strength must be > 0", t.where(r, cs)));
        add_bond(s, ia, ib, recipe, ts, ss);
    }
}

GeneratorSettings generator_settings(const CaseSpec &spec) {
    const CaseSpec::Specimen &sp = spec.specimen;
    GeneratorSettings g;
    g.box = {sp.box[0], sp.box[1], sp.box[2]};
    if (sp.shape != CaseSpec::Specimen::Shape::box)
        g.shape = SpecimenShape{SpecimenShape::Kind::cylinder, sp.shape == CaseSpec::Specimen::Shape::disc ? 1 : 2};
    g.diameter_mean = sp.diameter_mean;
    g.diameter_sd_ratio = sp.diameter_sd_ratio;
    g.diameter_min_ratio = sp.diameter_min_ratio;
    g.diameter_max_ratio = sp.diameter_max_ratio;
    g.count = sp.count;
    g.solid_fraction = sp.solid_fraction;
    g.seed = spec.case_.seed;
    g.max_sweeps = sp.relax_sweeps;
    g.overlap_tolerance = sp.overlap_tolerance;
    g.contact_gap_ratio = spec.bonds.gap_ratio;
    return g;
}

// The loaded area: the box's or a core's cross-section; a disc's D t, so that
// stress x area is the force of the Brazilian formula (sigma_t = 2 F / (pi D t)).
double loaded_area(const CaseSpec &spec) {
    const auto &box = spec.specimen.box;
    return spec.specimen.shape == CaseSpec::Specimen::Shape::cylinder ? std::numbers::pi * 0.25 * box[0] * box[1]
                                                                      : box[0] * box[1];
}

void add_platens(const CaseSpec &spec, BuiltScene &b) {
    Scene &s = b.scene;
    const auto &box = spec.specimen.box;
    const double friction = spec.platens.friction;
    // A generated packing is shrunk a little to remove its overlaps (see the
    // generator); the platens then touch its lowest and highest spheres, so
    // loading starts at once. CSV scenes keep the box faces.
    double z_low = 0.0, z_high = box[2];
    const ParticleStore &p = s.particles;
    if (b.generated && p.size() > 0) {
        z_low = 1e300;
        z_high = -1e300;
        for (std::size_t i = 0; i < p.size(); ++i) {
            z_low = std::min(z_low, p.z[i] - p.radius[i]);
            z_high = std::max(z_high, p.z[i] + p.radius[i]);
        }
    }
    Platen bottom{"bottom", {0, 0, z_low}, {0, 0, 1}, {0, 0, spec.platens.bottom_velocity}, friction, {}, {}, 0.0};
    Platen top{"top", {0, 0, z_high}, {0, 0, -1}, {0, 0, -spec.platens.top_velocity}, friction, {}, {}, 0.0};
    s.platens = {bottom, top};
    b.frame.bottom = 0;
    b.frame.top = 1;
    b.frame.initial_height = z_high - z_low;
    b.frame.area = loaded_area(spec);
}

// A confined test's side walls: frictionless planes touching the specimen's
// lateral extremes (a membrane carries no shear), and the servo's bounds of
// every wall: the wall contact stiffness and dashpot of each particle of its face layer.
void add_side_walls(const CaseSpec &spec, BuiltScene &b) {
    Scene &s = b.scene;
    const ParticleStore &p = s.particles;
    double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300};
    double dsum = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        const double c[2] = {p.x[i], p.y[i]};
        for (int a = 0; a < 2; ++a) {
            lo[a] = std::min(lo[a], c[a] - p.radius[i]);
            hi[a] = std::max(hi[a], c[a] + p.radius[i]);
        }
        dsum += 2.0 * p.radius[i];
    }
    const Vec3d axes[2] = {{1, 0, 0}, {0, 1, 0}};
    const char *names[4] = {"x_low", "x_high", "y_low", "y_high"};
    for (int w = 0; w < 4; ++w) {
        const int a = w / 2;
        const bool low = w % 2 == 0;
        const Vec3d n = low ? axes[a] : axes[a] * -1.0;
        const Vec3d point = axes[a] * (low ? lo[a] : hi[a]);
        b.frame.sides[static_cast<std::size_t>(w)] = static_cast<int>(s.platens.size());
        s.platens.push_back(Platen{names[w], point, n, {0, 0, 0}, 0.0, {}, {}, 0.0});
    }
    const double layer = 0.5 * dsum / static_cast<double>(std::max<std::size_t>(p.size(), 1)); // half a mean diameter
    ConfinementSettings &c = b.confinement;
    for (int w = 0; w < 6; ++w) {
        const Platen &pl = wall_platen(s, b.frame, w);
        double k = 0.0, damping = 0.0;
        for (std::size_t i = 0; i < p.size(); ++i) {
            const double gap = dot(p.position(i) - pl.point, pl.normal) - p.radius[i];
            if (gap <= layer) {
                const ContactParams<double> cp = ContactParams<double>::wall(s.material, p.radius[i], p.mass[i], 0.0);
                k += cp.kn;
                damping += cp.cn;
            }
        }
        c.stiffness[static_cast<std::size_t>(w)] = k;
        c.damping[static_cast<std::size_t>(w)] = damping;
    }
    const CaseSpec::Confinement &cf = spec.confinement;
    c.pressure = cf.pressure;
    c.tolerance = cf.tolerance;
    c.gain = cf.servo_gain;
    c.max_speed = cf.max_wall_speed;
    c.hold_steps = cf.hold_steps;
    c.top_speed = spec.platens.top_velocity;
    c.bottom_speed = spec.platens.bottom_velocity;
    c.final_strain = spec.loading.final_strain;
    b.confined = true;
    // the platens wait for the hydrostatic stage
    for (int k : {b.frame.bottom, b.frame.top})
        s.platens[static_cast<std::size_t>(k)].velocity = Vec3d{};
}

// Direct tension: the particles whose centres lie within grip_layer_ratio
// mean diameters of the specimen's bottom are fixed, those near its top are
// driven upwards; the frame measures the grips' separation and forces.
void add_grips(const CaseSpec &spec, BuiltScene &b) {
    ParticleStore &p = b.scene.particles;
    double lo = 1e300, hi = -1e300, dsum = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        lo = std::min(lo, p.z[i] - p.radius[i]);
        hi = std::max(hi, p.z[i] + p.radius[i]);
        dsum += 2.0 * p.radius[i];
    }
    const double layer = spec.loading.grip_layer_ratio * dsum / static_cast<double>(std::max<std::size_t>(p.size(), 1));
    const double v = spec.loading.grip_velocity;
    for (std::size_t i = 0; i < p.size(); ++i) {
        const bool bottom = p.z[i] - lo <= layer, top = hi - p.z[i] <= layer;
        if (!bottom && !top)
            continue;
        p.motion[i] = static_cast<std::uint8_t>(bottom ? Motion::fixed : Motion::driven);
        p.vx[i] = p.vy[i] = p.wx[i] = p.wy[i] = p.wz[i] = 0.0;
        p.vz[i] = bottom ? 0.0 : v;
        p.refresh_inverse(i); // fixed and driven: no inverse mass
        (bottom ? b.touching_bottom : b.touching_top) += 1;
    }
    b.frame.tension = true;
    b.frame.grip_velocity = v;
    b.frame.initial_height = hi - lo;
    b.frame.area = loaded_area(spec);
}

void set_end(const CaseSpec &spec, BuiltScene &b) {
    const double dt = b.scene.dt;
    b.final_strain = spec.loading.final_strain;
    b.end_time = spec.loading.end_time;
    if (b.end_time <= 0.0 && b.frame.tension)
        b.end_time = b.final_strain * b.frame.initial_height / spec.loading.grip_velocity;
    else if (b.end_time <= 0.0) // the binding checked that the platens approach each other
        b.end_time =
            b.final_strain * b.frame.initial_height / (spec.platens.top_velocity + spec.platens.bottom_velocity);
    try {
        b.loading = spec.loading.bound(b.frame, b.end_time);
    } catch (const std::invalid_argument &e) {
        spec.fail("loading.protocol", e.what());
    }
    b.end_time = b.loading.end_time;
    // a confined test's estimate: the hydrostatic stage's hold (and about as long again to reach the
    // pressure), then the loading
    if (b.confined)
        b.end_time += 2.0 * static_cast<double>(spec.confinement.hold_steps) * dt;
    const double steps = std::ceil(b.end_time / dt - 1e-9);
    if (steps > 1e13)
        spec.fail("integration.dt", fmt::format("{:.3g} steps to the end: dt is too small", steps));
    b.steps_to_end = static_cast<std::int64_t>(steps);
}

} // namespace

BuiltScene build_scene(const CaseSpec &spec) {
    BuiltScene b;
    Scene &s = b.scene;
    b.seed = spec.case_.seed;
    s.dt = spec.integration.dt;
    const auto &g = spec.integration.gravity;
    s.gravity = {g[0], g[1], g[2]};
    s.local_damping = spec.integration.local_damping;
    s.material.youngs_modulus = spec.material.youngs_modulus;
    s.material.ks_over_kn = spec.material.ks_over_kn;
    s.material.friction = spec.material.friction;
    const bool faces_apart = spec.material.residual_friction >= 0.0;
    s.material.residual_friction = faces_apart ? spec.material.residual_friction : spec.material.friction;
    s.material.contact_reading = spec.material.contact_stiffness;
    s.material.bond_reading = spec.material.bond_stiffness;
    const double e = spec.material.restitution;
    s.material.damping_ratio = spec.material.damping_rule == CaseSpec::Material::DampingRule::closed_form
                                   ? damping_ratio_closed_form(e)
                                   : damping_ratio_no_tension(e);
    s.damage = spec.damage;
    s.addons = spec.addons;

    const double density = spec.specimen.density;
    std::vector<std::pair<std::uint32_t, std::uint32_t>> packing_contacts;
    if (spec.specimen.source == CaseSpec::Specimen::Source::generate) {
        const GeneratorSettings gs = generator_settings(spec);
        GeneratedSpecimen packing;
        try {
            packing = generate_specimen(gs);
        } catch (const std::invalid_argument &ex) {
            spec.fail(spec.specimen.solid_fraction_given ? "specimen.solid_fraction" : "specimen.count", ex.what());
        }
        s.particles.resize(packing.x.size());
        for (std::size_t i = 0; i < packing.x.size(); ++i) {
            s.particles.x[i] = packing.x[i];
            s.particles.y[i] = packing.y[i];
            s.particles.z[i] = packing.z[i];
            s.particles.set_sphere(i, packing.radius[i], density);
        }
        b.generated = true;
        b.generator = packing.report;
        packing_contacts = std::move(packing.contacts);
    } else {
        load_particles_csv(spec, s, density);
    }
    if (spec.platens.enabled)
        add_platens(spec, b);
    else {
        const auto &box = spec.specimen.box;
        b.frame.initial_height = box[2];
        b.frame.area = loaded_area(spec);
    }
    if (spec.confinement.enabled())
        add_side_walls(spec, b);
    if (spec.loading.mode == CaseSpec::Loading::Mode::direct_tension)
        add_grips(spec, b);
    // placed on the specimen as built: a resumed run rebuilds it, so its gauges are the run's
    b.frame.gauges = place_strain_gauges(s.particles);

    BondRecipe recipe;
    recipe.radius_ratio = spec.bonds.radius_ratio;
    recipe.tensile_mean = spec.bonds.tensile_strength_mean;
    recipe.tensile_sd = spec.bonds.tensile_strength_sd;
    recipe.shear_mean = spec.bonds.shear_strength_mean;
    recipe.shear_sd = spec.bonds.shear_strength_sd;
    Random strength_rng(b.seed * 0x9e3779b97f4a7c15ULL + 7);
    using BondSource = CaseSpec::Bonds::Source;
    const double gap_ratio = spec.bonds.gap_ratio;
    if (spec.bonds.source == BondSource::contacts && b.generated)
        bond_pairs(s, packing_contacts, recipe, strength_rng);
    else if (spec.bonds.source == BondSource::contacts)
        bond_touching_pairs(s, gap_ratio, recipe, strength_rng);
    else if (spec.bonds.source == BondSource::csv)
        load_bonds_csv(spec, s, recipe, strength_rng);
    finish_bonds(s);
    if (spec.bonds.contact_rest == CaseSpec::Bonds::ContactRest::bonded_distance)
        rest_contacts_at_bonds(s);
    if (faces_apart)
        keep_bonded_faces(s);

    double dsum = 0.0;
    for (double r : s.particles.radius)
        dsum += 2.0 * r;
    b.mean_diameter = s.particles.size() ? dsum / static_cast<double>(s.particles.size()) : 0.0;
    b.mean_coordination =
        s.particles.size() ? 2.0 * static_cast<double>(s.bonds.size()) / static_cast<double>(s.particles.size()) : 0.0;
    b.fabric = bond_fabric_eigenvalues(s);
    const auto touching_of = [&](int k) {
        const Platen &pl = s.platens[static_cast<std::size_t>(k)];
        std::size_t touching = 0;
        for (std::size_t i = 0; i < s.particles.size(); ++i) {
            const double gap = dot(s.particles.position(i) - pl.point, pl.normal) - s.particles.radius[i];
            if (gap <= gap_ratio * 2.0 * s.particles.radius[i])
                ++touching;
        }
        return touching;
    };
    if (b.frame.bottom >= 0)
        b.touching_bottom = touching_of(b.frame.bottom);
    if (b.frame.top >= 0)
        b.touching_top = touching_of(b.frame.top);
    for (std::size_t w = 0; w < 4; ++w) // a confined test's side walls
        if (b.frame.sides[w] >= 0)
            b.touching_sides[w] = touching_of(b.frame.sides[w]);
    // dt is decided here, once: the case's integration.dt, or dt_ratio x the critical step
    b.estimate = estimate_critical_timestep(s);
    if (!std::isfinite(b.estimate.dt_critical) || b.estimate.dt_critical <= 0.0)
        throw CaseError(fmt::format("{}: the critical time step is {} (coincident spheres, or a stiffness or mass that "
                                    "is not finite?); the scene cannot be integrated",
                                    spec.config().path(), b.estimate.dt_critical));
    if (spec.integration.dt_ratio > 0.0)
        s.dt = spec.integration.dt_ratio * b.estimate.dt_critical;
    set_end(spec, b);
    s.fit_contact_history(); // a resume reads the rolling spring's columns into these
    return b;
}

} // namespace aedem
