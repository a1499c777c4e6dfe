// The distributed kernel on every rank of an mpirun against the one-rank fast
// kernel, which every rank also runs on its own copy of the whole scene: a
// bonded pack of unequal spheres squeezed by platens, with friction, bonded
// contacts at rest, local damping and random motion, drifting across the
// cuts between the ranks' boxes. Before any bond breaks the platen forces,
// energies and the gathered particles, bonds and springs must equal the
// one-rank run's to round-off; through failure the break logs must agree.
#include "../scene_helpers.hpp"
#include "core/bond_factory.hpp"
#include "core/random.hpp"
#include "core/specimen_generator.hpp"
#include "kernels/fast/fast_kernel.hpp"
#include "mpi/distributed_kernel.hpp"

#include <doctest/doctest.h>

#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <utility>

using namespace aedem;

namespace {

int world_size() {
    int n = 0;
    MPI_Comm_size(MPI_COMM_WORLD, &n);
    return n;
}

// `drift` along x moves every particle across the cuts normal to x.
Scene pack(double tensile, double shake, double spin, double drift) {
    GeneratorSettings g;
    g.box = {0.064, 0.032, 0.032}; // longest along x: the first cut is normal to the drift
    g.count = 200;
    g.seed = 33;
    g.diameter_sd_ratio = 0.15;
    const GeneratedSpecimen spec = generate_specimen(g);
    Scene s = test::empty_scene(30e9, 0.5);
    s.local_damping = 0.3;
    Random rng(8);
    for (std::size_t i = 0; i < spec.x.size(); ++i)
        test::add_sphere(s, {spec.x[i], spec.y[i], spec.z[i]}, spec.radius[i] * 0.9998, Motion::free,
                         {drift + rng.uniform(-shake, shake), rng.uniform(-shake, shake), rng.uniform(-shake, shake)},
                         {rng.uniform(-spin, spin), rng.uniform(-spin, spin), rng.uniform(-spin, spin)});
    // ids not in storage order: the pair owner rule must not lean on it
    for (std::size_t i = s.particles.size() - 1; i > 0; --i)
        std::swap(s.particles.id[i], s.particles.id[rng.next() % (i + 1)]);
    BondRecipe r;
    r.radius_ratio = 0.7;
    r.tensile_mean = tensile;
    r.tensile_sd = 0.3 * tensile;
    r.shear_mean = tensile;
    r.shear_sd = 0.3 * tensile;
    bond_pairs(s, spec.contacts, r, rng);
    finish_bonds(s);
    rest_contacts_at_bonds(s);
    s.platens = {Platen{"bottom", {0, 0, 0}, {0, 0, 1}, {0, 0, 0.0}, 0.3, {}, {}, 0.0},
                 Platen{"top", {0, 0, 0.032}, {0, 0, -1}, {0, 0, -0.5}, 0.3, {}, {}, 0.0}};
    s.dt = 5e-8;
    return s;
}

double relative(double a, double b, double scale) {
    return std::abs(a - b) / std::max(scale, 1e-300);
}

struct Run {
    Scene whole, reference, local;
    std::unique_ptr<Kernel> one;
    std::unique_ptr<DistributedKernel> many;
    Run(Scene s, const fast::FastOptions &o) : whole(std::move(s)), reference(whole) {
        const fast::Features f = fast::scene_features(whole);
        one = fast::make_fast_kernel(reference, f, o);
        many = std::make_unique<DistributedKernel>(MPI_COMM_WORLD, whole, local, o, f);
    }
};

// Worst relative difference of each particle field (by id) and bond field (by bond id) against the reference.
double scene_difference(const Scene &a, const Scene &b) {
    REQUIRE(a.particles.size() == b.particles.size());
    REQUIRE(a.bonds.size() == b.bonds.size());
    std::map<std::uint32_t, std::size_t> at;
    for (std::size_t i = 0; i < b.particles.size(); ++i)
        at[b.particles.id[i]] = i;
    double worst = 0.0;
    const auto compare = [&](const auto &fa, const auto &fb, const auto &index) {
        double scale = 0.0, diff = 0.0;
        for (std::size_t i = 0; i < fa.size(); ++i) {
            const std::size_t k = index(i);
            scale = std::max(scale, std::abs(fb[k]));
            diff = std::max(diff, std::abs(fa[i] - fb[k]));
        }
        worst = std::max(worst, scale > 0.0 ? diff / scale : diff);
    };
    const auto by_id = [&](std::size_t i) { return at.at(a.particles.id[i]); };
    const ParticleStore &p = a.particles, &q = b.particles;
    compare(p.x, q.x, by_id);
    compare(p.y, q.y, by_id);
    compare(p.z, q.z, by_id);
    compare(p.vx, q.vx, by_id);
    compare(p.vy, q.vy, by_id);
    compare(p.vz, q.vz, by_id);
    compare(p.wx, q.wx, by_id);
    compare(p.wy, q.wy, by_id);
    compare(p.wz, q.wz, by_id);
    std::map<std::uint32_t, std::size_t> bond_at;
    for (std::size_t k = 0; k < b.bonds.size(); ++k)
        bond_at[b.bonds.id[k]] = k;
    const auto by_bond = [&](std::size_t k) {
        const std::size_t m = bond_at.at(a.bonds.id[k]);
        // the same particles at the ends
        CHECK(std::minmax(a.particles.id[a.bonds.i[k]], a.particles.id[a.bonds.j[k]]) ==
              std::minmax(b.particles.id[b.bonds.i[m]], b.particles.id[b.bonds.j[m]]));
        return m;
    };
    compare(a.bonds.fn, b.bonds.fn, by_bond);
    compare(a.bonds.fsx, b.bonds.fsx, by_bond);
    compare(a.bonds.fsy, b.bonds.fsy, by_bond);
    compare(a.bonds.kappa, b.bonds.kappa, by_bond);
    return worst;
}

// Contact springs by the pair's ids (oriented lower id -> higher: the force on the higher).
std::map<std::pair<std::uint32_t, std::uint32_t>, Vec3d> springs(const Scene &s) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, Vec3d> out;
    const ContactStore &c = s.contacts;
    for (std::size_t k = 0; k < c.size(); ++k) {
        std::uint32_t a = s.particles.id[c.i[k]], b = s.particles.id[c.j[k]];
        Vec3d f{c.column(0)[k], c.column(1)[k], c.column(2)[k]};
        if (a > b) {
            std::swap(a, b);
            f = Vec3d{} - f;
        }
        out[{a, b}] = f;
    }
    return out;
}

} // namespace

TEST_CASE("distributed kernel: before the first break every observable equals the one-rank run's to round-off") {
    fast::FastOptions o;
    o.energy_budget = true;
    Run run(pack(2e9, 0.3, 5.0, 10.0), o);
    Scene &ref = run.reference, &local = run.local;
    double worst_force = 0.0, worst_energy = 0.0, worst_ke = 0.0;
    for (int k = 0; k < 2400; ++k) {
        const bool energy = k % 40 == 0;
        const StepReport a = run.one->step(ref, energy);
        const StepReport b = run.many->step(local, energy);
        for (std::size_t q = 0; q < ref.platens.size(); ++q) {
            const double scale = norm(ref.platens[q].force_on_particles);
            worst_force =
                std::max(worst_force, norm(local.platens[q].force_on_particles - ref.platens[q].force_on_particles) /
                                          std::max(scale, 1e-300));
            worst_energy = std::max(
                worst_energy, relative(local.platens[q].work, ref.platens[q].work, std::abs(ref.platens[q].work)));
        }
        if (energy) {
            worst_energy =
                std::max(worst_energy, relative(local.totals.bond_strain_energy, ref.totals.bond_strain_energy,
                                                ref.totals.bond_strain_energy));
            worst_energy =
                std::max(worst_energy, relative(local.totals.contact_strain_energy, ref.totals.contact_strain_energy,
                                                ref.totals.contact_strain_energy));
        }
        worst_energy = std::max(worst_energy, relative(local.totals.viscous_loss, ref.totals.viscous_loss,
                                                       std::max(ref.totals.viscous_loss, 1e-12)));
        worst_ke =
            std::max(worst_ke, relative(b.motion.kinetic_energy, a.motion.kinetic_energy, a.motion.kinetic_energy));
        CHECK(b.motion.max_step_over_radius == doctest::Approx(a.motion.max_step_over_radius).epsilon(1e-9));
        CHECK(b.breaks == a.breaks);
        CHECK(local.step == ref.step);
    }
    REQUIRE(ref.breaks.size() == 0); // the premise: no bond broke
    CHECK(worst_force < 1e-9);
    CHECK(worst_energy < 1e-9);
    CHECK(worst_ke < 1e-9);
    // the split was made again as the particles drifted (more than once: a new split each half skin)
    CHECK(run.many->redistributions() > 1);
    Scene gathered;
    run.one->sync_contacts(ref);
    run.many->gather(local, gathered, 0);
    if (run.many->rank() == 0) {
        CHECK(scene_difference(gathered, ref) < 1e-9);
        const auto s_ref = springs(ref), s_got = springs(gathered);
        REQUIRE(s_ref.size() == s_got.size());
        double scale = 0.0, diff = 0.0;
        for (const auto &[pair, f] : s_ref) {
            REQUIRE(s_got.count(pair) == 1);
            scale = std::max(scale, norm(f));
            diff = std::max(diff, norm(s_got.at(pair) - f));
        }
        CHECK(scale > 0.0); // friction springs are loaded
        CHECK(diff / scale < 1e-9);
        for (std::size_t q = 0; q < ref.platens.size(); ++q)
            CHECK(gathered.platens[q].contacts.size() == ref.platens[q].contacts.size());
    }
}

TEST_CASE("distributed kernel: a particle that crosses into another rank's box keeps its bonds and springs") {
    if (world_size() < 2)
        return; // one rank: nothing to cross
    fast::FastOptions o;
    Run run(pack(2e9, 0.05, 5.0, 6.0), o);
    // which rank holds each particle id at the start and at the end
    const auto owners = [&] {
        std::vector<double> mine(run.whole.particles.size() + 1, -1.0);
        for (std::size_t i = 0; i < run.many->owned(); ++i)
            mine[run.local.particles.id[i]] = run.many->rank();
        std::vector<double> all(mine.size());
        MPI_Allreduce(mine.data(), all.data(), static_cast<int>(mine.size()), MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
        return all;
    };
    const std::vector<double> before = owners();
    for (int k = 0; k < 1500; ++k) {
        run.one->step(run.reference, false);
        run.many->step(run.local, false);
    }
    const std::vector<double> after = owners();
    int crossed = 0;
    for (std::size_t id = 0; id < run.whole.particles.size(); ++id)
        crossed += before[id] != after[id] ? 1 : 0;
    CHECK(crossed > 0);
    REQUIRE(run.reference.breaks.size() == 0);
    // every bond on exactly one rank, with the state of the one-rank run's
    unsigned long long bonds = run.local.bonds.size(), total = 0;
    MPI_Allreduce(&bonds, &total, 1, MPI_UNSIGNED_LONG_LONG, MPI_SUM, MPI_COMM_WORLD);
    CHECK(total == run.reference.bonds.size());
    Scene gathered;
    run.one->sync_contacts(run.reference);
    run.many->gather(run.local, gathered, 0);
    if (run.many->rank() == 0) {
        CHECK(scene_difference(gathered, run.reference) < 1e-9);
        CHECK(springs(gathered).size() == springs(run.reference).size());
    }
}

TEST_CASE("distributed kernel: through failure the merged break log is the one-rank run's") {
    fast::FastOptions o;
    Run run(pack(4e6, 1.5, 50.0, 1.0), o);
    for (int k = 0; k < 1500; ++k) {
        run.one->step(run.reference, false);
        run.many->step(run.local, false);
    }
    const BreakLog &a = run.reference.breaks, &b = run.local.breaks;
    REQUIRE(a.size() > 10); // the premise: bonds broke
    // every rank holds the whole log; while the runs agree to round-off the
    // same bonds break on the same steps, in the same order
    REQUIRE(b.size() == a.size());
    for (std::size_t k = 0; k < a.size(); ++k) {
        CHECK(b[k].bond == a[k].bond);
        CHECK(b[k].step == a[k].step);
        CHECK(b[k].energy == doctest::Approx(a[k].energy).epsilon(1e-6));
    }
    unsigned long long bonds = run.local.bonds.size(), total = 0;
    MPI_Allreduce(&bonds, &total, 1, MPI_UNSIGNED_LONG_LONG, MPI_SUM, MPI_COMM_WORLD);
    CHECK(total == run.reference.bonds.size());
}

TEST_CASE("distributed kernel: a part made again from the gathered scene and its layout goes on bit for bit") {
    fast::FastOptions o;
    o.energy_budget = true;
    Run run(pack(6e6, 1.0, 30.0, 6.0), o); // drifting across the cuts (new splits) and breaking
    const fast::Features f = fast::scene_features(run.whole);
    for (int k = 0; k < 700; ++k)
        run.many->step(run.local, k % 50 == 0);
    // what a checkpoint holds: the whole scene (here gathered on every rank, as every rank reads the file) and each
    // rank's layout; a sync of contacts on the way, as the checkpoint makes one
    run.many->sync_contacts(run.local);
    Scene whole;
    for (int r = 0; r < world_size(); ++r) {
        Scene got;
        run.many->gather(run.local, got, r);
        if (r == run.many->rank())
            whole = std::move(got);
    }
    const KernelState layout = run.many->layout_state(run.local);
    Scene local;
    DistributedKernel again(MPI_COMM_WORLD, whole, local, o, f, &run.many->decomposition(), &layout);
    CHECK(again.owned() == run.many->owned());
    CHECK(again.ghosts() == run.many->ghosts());
    const std::size_t splits = run.many->redistributions();
    int differ = 0;
    for (int k = 0; k < 900; ++k) {
        const bool energy = k % 50 == 0;
        const StepReport a = run.many->step(run.local, energy);
        const StepReport b = again.step(local, energy);
        differ += a.motion.kinetic_energy != b.motion.kinetic_energy ||
                  a.motion.external_work != b.motion.external_work ||
                  run.local.totals.bond_strain_energy != local.totals.bond_strain_energy ||
                  run.local.platens[1].force_on_particles.z != local.platens[1].force_on_particles.z;
    }
    CHECK(differ == 0);
    CHECK(run.many->redistributions() > splits); // a new split came after the copy was made
    REQUIRE(run.local.breaks.size() > 5);        // and bonds broke
    REQUIRE(local.breaks.size() == run.local.breaks.size());
    for (std::size_t k = 0; k < local.breaks.size(); ++k) {
        CHECK(local.breaks[k].bond == run.local.breaks[k].bond);
        CHECK(local.breaks[k].energy == run.local.breaks[k].energy);
    }
    Scene a, b;
    run.many->gather(run.local, a, 0);
    again.gather(local, b, 0);
    if (run.many->rank() == 0) {
        CHECK(scene_difference(a, b) == 0.0);
        const auto sa = springs(a), sb = springs(b);
        REQUIRE(sa.size() == sb.size());
        int unequal = 0;
        for (const auto &[pair, fa] : sa) {
            const auto it = sb.find(pair);
            unequal += it == sb.end() || fa.x != it->second.x || fa.y != it->second.y || fa.z != it->second.z;
        }
        CHECK(unequal == 0);
    }
}

TEST_CASE("distributed kernel: a layout that does not fit the scene is refused on every rank") {
    fast::FastOptions o;
    Run run(pack(2e9, 0.05, 1.0, 0.0), o);
    const fast::Features f = fast::scene_features(run.whole);
    for (int k = 0; k < 5; ++k)
        run.many->step(run.local, false); // the lists built
    KernelState layout = run.many->layout_state(run.local);
    Scene local;
    const auto claim = [&](std::uint32_t id) {
        layout.indices["owned_ids"].push_back(id);
        for (const char *a : {"split_x", "split_y", "split_z"})
            layout.reals[a].push_back(0.0);
    };
    SUBCASE("an id twice on one rank") {
        if (run.many->rank() == 0)
            claim(layout.indices["owned_ids"].front());
        CHECK_THROWS_AS(DistributedKernel(MPI_COMM_WORLD, run.whole, local, o, f, &run.many->decomposition(), &layout),
                        std::invalid_argument);
    }
    SUBCASE("an id owned by two ranks") {
        if (world_size() < 2)
            return;
        std::uint32_t theirs = run.many->rank() == 1 ? layout.indices["owned_ids"].front() : 0;
        MPI_Bcast(&theirs, 1, MPI_UINT32_T, 1, MPI_COMM_WORLD);
        if (run.many->rank() == 0)
            claim(theirs);
        CHECK_THROWS_AS(DistributedKernel(MPI_COMM_WORLD, run.whole, local, o, f, &run.many->decomposition(), &layout),
                        std::invalid_argument);
    }
    SUBCASE("split positions cut short") {
        if (run.many->rank() == world_size() - 1)
            layout.reals["split_y"].pop_back();
        CHECK_THROWS_AS(DistributedKernel(MPI_COMM_WORLD, run.whole, local, o, f, &run.many->decomposition(), &layout),
                        std::invalid_argument);
    }
    SUBCASE("a list naming a particle the part does not hold") {
        std::vector<std::uint32_t> &j = layout.indices["inner.verlet_j"];
        REQUIRE(!j.empty());
        if (run.many->rank() == 0)
            j.back() = 1000000;
        CHECK_THROWS_AS(DistributedKernel(MPI_COMM_WORLD, run.whole, local, o, f, &run.many->decomposition(), &layout),
                        std::invalid_argument);
    }
}
