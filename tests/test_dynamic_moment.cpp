// Dynamic moment tensors (Hazzard & Young 2002): the recorder against a brute
// force of its definition, and single, paired and clustered breaks in a
// pre-strained bonded pack against the closed forms they lie between.
#include "ae/moment_tensor.hpp"
#include "core/critical_timestep.hpp"
#include "core/random.hpp"
#include "core/specimen_generator.hpp"
#include "kernels/fast/fast_kernel.hpp"
#include "scene_helpers.hpp"
#include "sim/moment_recorder.hpp"
#include "sim/source_forces.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <memory>

using namespace aedem;
using namespace aedem::ae;

namespace {

constexpr double edge = 0.06, diameter = 4.3e-3, strain = 2e-4;
const Vec3d middle{0.5 * edge, 0.5 * edge, 0.5 * edge};

// A bonded pack of unequal spheres, stress-free at rest, strained affinely by
// (1 + strain) along x (or in pure shear: x stretched and y shortened by
// strain) with a shell of spheres held, relaxed with local damping; bonds too
// strong to break.
Scene make_strained_pack(bool shear) {
    GeneratorSettings g;
    g.box = {edge, edge, edge};
    g.count = 3000;
    g.seed = 7;
    g.diameter_mean = diameter;
    g.diameter_sd_ratio = 0.1;
    const GeneratedSpecimen spec = generate_specimen(g);
    Scene s = test::empty_scene(30e9, 0.5);
    Random rng(5);
    for (std::size_t i = 0; i < spec.x.size(); ++i)
        test::add_sphere(s, {spec.x[i], spec.y[i], spec.z[i]}, spec.radius[i]);
    bond_pairs(s, spec.contacts, BondRecipe{}, rng);
    for (std::size_t b = 0; b < s.bonds.size(); ++b)
        s.bonds.tensile_strength[b] = s.bonds.shear_strength[b] = 1e12;
    finish_bonds(s);
    rest_contacts_at_bonds(s);
    s.dt = 0.3 * estimate_critical_timestep(s).dt_critical;
    ParticleStore &p = s.particles;
    for (std::size_t i = 0; i < p.size(); ++i) {
        const Vec3d x = p.position(i);
        const double skin = 2.5 * p.radius[i];
        if (std::min({x.x, x.y, x.z}) < skin || std::max({x.x, x.y, x.z}) > edge - skin) {
            p.motion[i] = static_cast<std::uint8_t>(Motion::fixed);
            p.refresh_inverse(i);
        }
        // about the middle, so the bond centres there stay put
        p.x[i] += strain * (x.x - middle.x);
        if (shear)
            p.y[i] -= strain * (x.y - middle.y);
    }
    s.local_damping = 0.7;
    std::unique_ptr<Kernel> k = fast::make_fast_kernel(s);
    for (int n = 0; n < 6000; ++n)
        k->step(s, false);
    return s;
}

// The two packs, made once for all the tests (each test takes a copy).
const Scene &strained_pack(bool shear) {
    if (shear) {
        static const Scene pure_shear = make_strained_pack(true);
        return pure_shear;
    }
    static const Scene uniaxial = make_strained_pack(false);
    return uniaxial;
}

// Lame constants of the pack's interior from its bond forces (Love-Weber
// stress over a central cube, divided by the applied uniaxial strain).
struct Lame {
    double lambda, mu;
};
Lame interior_lame(const Scene &s) {
    const ParticleStore &p = s.particles;
    const double h = 0.3 * edge;
    double sxx = 0.0, syy = 0.0, szz = 0.0;
    for (std::size_t b = 0; b < s.bonds.size(); ++b) {
        const Vec3d xi = p.position(s.bonds.i[b]), xj = p.position(s.bonds.j[b]);
        const Vec3d m = (xi + xj) * 0.5 - middle;
        if (std::max({std::abs(m.x), std::abs(m.y), std::abs(m.z)}) > h)
            continue;
        const Vec3d f = bond_force_on_j(s, b), d = xj - xi;
        sxx -= f.x * d.x; // tension positive
        syy -= f.y * d.y;
        szz -= f.z * d.z;
    }
    const double v = 8.0 * h * h * h;
    const double c11 = sxx / v / strain, c12 = 0.5 * (syy + szz) / v / strain;
    return {c12, 0.5 * (c11 - c12)};
}

// The bond nearest `near` whose axis is nearest `axis`, skipping `not_these`.
std::size_t central_bond(const Scene &s, const Vec3d &axis, const std::vector<std::size_t> &not_these = {},
                         const Vec3d &near = middle) {
    const ParticleStore &p = s.particles;
    std::size_t best = 0;
    double score = 1e300;
    for (std::size_t b = 0; b < s.bonds.size(); ++b) {
        if (std::find(not_these.begin(), not_these.end(), b) != not_these.end())
            continue;
        const Vec3d xi = p.position(s.bonds.i[b]), xj = p.position(s.bonds.j[b]);
        const Vec3d d = xj - xi;
        const double off_axis = 1.0 - std::abs(dot(d, axis)) / norm(d);
        const double sc = norm((xi + xj) * 0.5 - near) / diameter + 10.0 * off_axis;
        if (sc < score) {
            score = sc;
            best = b;
        }
    }
    return best;
}

std::size_t bond_by_id(const Scene &s, std::uint32_t id) {
    for (std::size_t b = 0; b < s.bonds.size(); ++b)
        if (s.bonds.id[b] == id)
            return b;
    return s.bonds.size();
}

MomentSettings settings(double link_distance) {
    MomentSettings m;
    m.link_distance = link_distance;
    m.link_time = 1e-3;
    m.window = 2000 * 1e-8; // set again from dt below
    m.interval_steps = 5;
    return m;
}

// Breaks the bonds (by id) at the next step, then steps `steps` more with the
// recorder; without damping unless `damping` is given. Returns the sources.
std::vector<MomentResult> run_breaks(Scene s, const std::vector<std::uint32_t> &bond_ids, MomentSettings m, int steps,
                                     double damping = 0.0, bool in_shear = false) {
    for (std::uint32_t id : bond_ids) {
        const std::size_t b = bond_by_id(s, id);
        REQUIRE(b < s.bonds.size());
        s.bonds.shear_strength[b] = 1.0;
        if (!in_shear)
            s.bonds.tensile_strength[b] = 1.0;
    }
    s.local_damping = damping;
    m.window = (steps - 10) * s.dt;
    MomentRecorder rec(m);
    std::unique_ptr<Kernel> k = fast::make_fast_kernel(s);
    std::vector<MomentResult> out;
    for (int n = 0; n <= steps; ++n) {
        const std::size_t first = s.breaks.size();
        k->step(s, false);
        for (MomentResult &r : rec.update(s, first, k->contact_pairs(s)))
            out.push_back(std::move(r));
    }
    for (MomentResult &r : rec.finish())
        out.push_back(std::move(r));
    REQUIRE(s.breaks.size() == bond_ids.size());
    return out;
}

double iso_of_tensile_crack(const Lame &l) {
    return 100.0 * (l.lambda + 2.0 * l.mu / 3.0) / (l.lambda + 2.0 * l.mu);
}

} // namespace

TEST_CASE("dynamic moment tensor: the recorder's bookkeeping equals a brute force of its definition") {
    Scene s = strained_pack(false); // a copy
    const std::size_t b = central_bond(s, {1, 0, 0});
    s.bonds.tensile_strength[b] = s.bonds.shear_strength[b] = 1.0;
    s.local_damping = 0.0;
    MomentSettings m = settings(diameter);
    m.radius = 1.2 * diameter; // neighbours too: the candidate lists and joins matter
    m.window = 1.0;
    MomentRecorder rec(m);
    std::unique_ptr<Kernel> k = fast::make_fast_kernel(s);
    std::vector<std::uint8_t> inside;
    std::vector<BoundaryForce> base, now;
    Vec3d centre{};
    MomentTensor peak{};
    double peak_m0 = 0.0;
    for (int n = 0; n <= 600; ++n) {
        const std::size_t first = s.breaks.size();
        k->step(s, false);
        const bool reads = rec.reads(s, first);
        if (reads)
            k->sync_contacts(s); // the brute force reads the scene's copy, the recorder the kernel's own pairs
        REQUIRE(rec.update(s, first, k->contact_pairs(s)).empty());
        if (first == 0 && s.breaks.size() == 1) { // the brute force's region and baseline, by its own rule
            const BreakRecord &br = s.breaks[0];
            centre = {br.x, br.y, br.z};
            inside.assign(s.particles.size(), 0);
            for (std::size_t i = 0; i < s.particles.size(); ++i)
                inside[i] = s.particles.id[i] == br.i || s.particles.id[i] == br.j ||
                            (s.particles.motion[i] == static_cast<std::uint8_t>(Motion::free) &&
                             norm(s.particles.position(i) - centre) <= m.radius);
            boundary_forces(s, s.contacts, inside, base);
        }
        if (reads && !base.empty()) {
            boundary_forces(s, s.contacts, inside, now); // every bond and contact scanned
            MomentTensor t{};
            const auto add = [&t](const Vec3d &g, const Vec3d &r, double sign) {
                const double v[6] = {g.x * r.x,
                                     g.y * r.y,
                                     g.z * r.z,
                                     0.5 * (g.x * r.y + g.y * r.x),
                                     0.5 * (g.x * r.z + g.z * r.x),
                                     0.5 * (g.y * r.z + g.z * r.y)};
                for (std::size_t c = 0; c < 6; ++c)
                    t[c] += sign * v[c];
            };
            for (const BoundaryForce &f : now)
                add(f.force, f.point - centre, 1.0);
            for (const BoundaryForce &f : base) {
                const auto same = std::find_if(now.begin(), now.end(), [&](const BoundaryForce &o) {
                    return o.pair == f.pair && o.kind == f.kind;
                });
                add(f.force, (same == now.end() ? f.point : same->point) - centre, -1.0);
            }
            const double m0 = decompose(t).m0;
            if (m0 > peak_m0) {
                peak_m0 = m0;
                peak = t;
            }
        }
    }
    const std::vector<MomentResult> r = rec.finish();
    REQUIRE(r.size() == 1);
    CHECK(r[0].rows == std::vector<std::uint64_t>{0});
    CHECK(r[0].particles == static_cast<std::uint32_t>(std::count(inside.begin(), inside.end(), 1)));
    CHECK(r[0].particles > 2);
    REQUIRE(peak_m0 > 0.0);
    CHECK(r[0].m0 == doctest::Approx(peak_m0).epsilon(1e-9));
    for (std::size_t c = 0; c < 6; ++c)
        CHECK(r[0].tensor[c] == doctest::Approx(peak[c]).epsilon(1e-9).scale(peak_m0));
}

TEST_CASE("dynamic moment tensor: a tensile break opens along the bond, between the bond's dipole and a crack") {
    const Scene s = strained_pack(false);
    const Lame lame = interior_lame(s);
    const double nu = lame.lambda / (2.0 * (lame.lambda + lame.mu));
    const double iso_crack = iso_of_tensile_crack(lame);
    const std::size_t b = central_bond(s, {1, 0, 0});
    const Vec3d axis = s.particles.position(s.bonds.j[b]) - s.particles.position(s.bonds.i[b]);
    const std::vector<MomentResult> r = run_breaks(s, {s.bonds.id[b]}, settings(diameter), 1500);
    REQUIRE(r.size() == 1);
    const SourceDecomposition d = decompose(r[0].tensor);
    MESSAGE("pack nu " << nu << ": tensile crack iso " << iso_crack << " %; dynamic iso " << d.iso << " %, clvd "
                       << d.clvd << " %, dc " << d.dc << " %");
    // the pack is isotropic enough for the closed forms: the lateral stresses agree
    CHECK(nu > 0.1);
    CHECK(nu < 0.4);
    CHECK(d.type == SourceType::tensile);
    CHECK(d.dc < 10.0);
    // a bond dipole alone is iso 1/3 (test "moment tensor: a bond broken in tension"), a crack in the pack's
    // continuum iso_crack: the neighbours' response adds some of the lateral part, not all of it
    CHECK(d.iso > 100.0 / 3.0);
    CHECK(d.iso < iso_crack);
    CHECK(std::abs(dot(d.t_axis, axis)) / norm(axis) > std::cos(10.0 * 3.14159265358979 / 180.0));
}

TEST_CASE("dynamic moment tensor: a bond broken in shear is mostly a double couple") {
    const Scene s = strained_pack(true);
    // in pure shear along x and y the bonds at 45 degrees between them carry shear; of those near the
    // middle, the one whose shear force is largest against its normal force
    std::size_t b = s.bonds.size();
    double best = 0.0;
    for (std::size_t q = 0; q < s.bonds.size(); ++q) {
        const Vec3d xi = s.particles.position(s.bonds.i[q]), xj = s.particles.position(s.bonds.j[q]);
        if (norm((xi + xj) * 0.5 - middle) > 2.0 * diameter)
            continue;
        const double shear = norm(Vec3d{s.bonds.fsx[q], s.bonds.fsy[q], s.bonds.fsz[q]});
        const double ratio = shear / (std::abs(s.bonds.fn[q]) + 1e-3 * shear);
        if (ratio > best) {
            best = ratio;
            b = q;
        }
    }
    REQUIRE(b < s.bonds.size());
    const std::vector<MomentResult> r = run_breaks(s, {s.bonds.id[b]}, settings(diameter), 1500, 0.0, true);
    REQUIRE(r.size() == 1);
    const SourceDecomposition d = decompose(r[0].tensor);
    MESSAGE("shear break: dynamic iso " << d.iso << " %, clvd " << d.clvd << " %, dc " << d.dc << " %");
    CHECK(d.dc >= 60.0);
    CHECK(d.type == SourceType::shear);
    // T and P along the applied tension (x) and compression (y), the null axis along z
    CHECK(std::abs(d.t_axis.x) > 0.9);
    CHECK(std::abs(d.p_axis.y) > 0.9);
    CHECK(std::abs(d.b_axis.z) > 0.9);
}

TEST_CASE("dynamic moment tensor: two breaks apart in one source add up, and M0 grows with the breaks") {
    const Scene s = strained_pack(false);
    const std::size_t b1 = central_bond(s, {1, 0, 0}, {}, middle - Vec3d{0, 3.0 * diameter, 0});
    // a second bond along x six diameters away in y: linked only by a long link distance
    std::size_t b2 = s.bonds.size();
    double best = 1e300;
    for (std::size_t b = 0; b < s.bonds.size(); ++b) {
        const Vec3d xi = s.particles.position(s.bonds.i[b]), xj = s.particles.position(s.bonds.j[b]);
        const Vec3d d = xj - xi, c = (xi + xj) * 0.5 - (middle + Vec3d{0, 3.0 * diameter, 0});
        const double sc = norm(c) / diameter + 10.0 * (1.0 - std::abs(d.x) / norm(d));
        if (sc < best) {
            best = sc;
            b2 = b;
        }
    }
    const std::uint32_t id1 = s.bonds.id[b1], id2 = s.bonds.id[b2];
    const int steps = 3000;
    const double damping = 0.7; // the tensors settle to their static values
    const MomentResult one = run_breaks(s, {id1}, settings(diameter), steps, damping).at(0);
    const MomentResult two = run_breaks(s, {id2}, settings(diameter), steps, damping).at(0);
    const std::vector<MomentResult> apart = run_breaks(s, {id1, id2}, settings(diameter), steps, damping);
    const std::vector<MomentResult> joint = run_breaks(s, {id1, id2}, settings(10.0 * diameter), steps, damping);
    REQUIRE(apart.size() == 2);
    REQUIRE(joint.size() == 1);
    CHECK(joint[0].rows.size() == 2);
    const double scale = one.m0 + two.m0;
    for (std::size_t c = 0; c < 6; ++c)
        CHECK(joint[0].tensor[c] == doctest::Approx(one.tensor[c] + two.tensor[c]).epsilon(0.03).scale(scale));
    // a cluster of neighbouring breaks: one source, its M0 growing with them
    std::vector<std::uint32_t> cluster;
    std::vector<std::size_t> taken;
    double previous = 0.0;
    for (int n = 1; n <= 4; ++n) {
        taken.push_back(central_bond(s, {1, 0, 0}, taken));
        cluster.push_back(s.bonds.id[taken.back()]);
        const std::vector<MomentResult> r = run_breaks(s, cluster, settings(4.0 * diameter), 1500, damping);
        REQUIRE(r.size() == 1);
        MESSAGE(n << " breaks: M0 " << r[0].m0 << " N m");
        CHECK(r[0].m0 > previous);
        previous = r[0].m0;
    }
}

TEST_CASE("dynamic moment tensor: a recorder saved and restored mid-source goes on bit for bit") {
    Scene s = strained_pack(false); // a copy
    const std::size_t b = central_bond(s, {1, 0, 0});
    s.bonds.tensile_strength[b] = s.bonds.shear_strength[b] = 1.0;
    const std::size_t b2 = central_bond(s, {1, 0, 0}, {b});
    s.bonds.tensile_strength[b2] = s.bonds.shear_strength[b2] = 1.0;
    s.local_damping = 0.0;
    MomentSettings m = settings(2.0 * diameter);
    m.window = 400 * s.dt;
    MomentRecorder straight(m), resumed(m);
    std::unique_ptr<Kernel> k = fast::make_fast_kernel(s);
    std::vector<MomentResult> a, c;
    for (int n = 0; n <= 800; ++n) {
        const std::size_t first = s.breaks.size();
        k->step(s, false);
        const ContactStore &pairs = k->contact_pairs(s);
        for (MomentResult &r : straight.update(s, first, pairs))
            a.push_back(r);
        if (n < 100) {
            for (MomentResult &r : resumed.update(s, first, pairs))
                c.push_back(r);
        } else if (n == 100) {
            REQUIRE(resumed.active() == 1);
            std::map<std::string, std::vector<double>> reals;
            std::map<std::string, std::vector<std::uint32_t>> ids;
            resumed.update(s, first, pairs);
            resumed.save(reals, ids);
            MomentRecorder fresh(m);
            fresh.restore(reals, ids);
            resumed = fresh;
        } else {
            for (MomentResult &r : resumed.update(s, first, pairs))
                c.push_back(r);
        }
    }
    REQUIRE(a.size() == 1);
    REQUIRE(c.size() == 1);
    CHECK(a[0].rows == c[0].rows);
    CHECK(a[0].m0 == c[0].m0);
    CHECK(a[0].tensor == c[0].tensor);
    CHECK(a[0].peak_time == c[0].peak_time);
    // a damaged state is refused, not read
    std::map<std::string, std::vector<double>> reals;
    std::map<std::string, std::vector<std::uint32_t>> ids;
    MomentRecorder open(m);
    Scene t = s;
    open.update(t, 0, t.contacts);
    open.save(reals, ids);
    ids["moment_counts"].push_back(1);
    CHECK_THROWS_AS(MomentRecorder(m).restore(reals, ids), std::invalid_argument);
}
