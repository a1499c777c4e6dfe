// The halo exchange on every rank of an mpirun, against brute force: each
// rank builds the same global cloud of particles (same seed), keeps the ones
// its box holds, exchanges, and checks what it got against a scan of the
// global cloud (every field, bitwise). Run with any number of ranks; a
// failure on any rank fails the whole run.
#include "core/random.hpp"
#include "mpi/break_log_merge.hpp"
#include "mpi/halo_exchange.hpp"
#include "mpi/pair_ownership.hpp"

#include <doctest/doctest.h>

#include <mpi.h>

#include <algorithm>
#include <map>
#include <type_traits>
#include <vector>

using namespace aedem;

namespace {

int world_rank() {
    int r = 0;
    MPI_Comm_rank(MPI_COMM_WORLD, &r);
    return r;
}
int world_size() {
    int n = 0;
    MPI_Comm_size(MPI_COMM_WORLD, &n);
    return n;
}

const Box bounds{{0.0, 0.0, 0.0}, {0.06, 0.04, 0.1}};

// The global cloud: unequal spheres with every field set, ids shuffled.
ParticleStore cloud(std::size_t n, std::uint64_t seed) {
    Random rng(seed);
    ParticleStore p;
    p.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        p.x[i] = rng.uniform(0.0, 0.06);
        p.y[i] = rng.uniform(0.0, 0.04);
        p.z[i] = rng.uniform(0.0, 0.1);
        p.vx[i] = rng.uniform(-1, 1);
        p.vy[i] = rng.uniform(-1, 1);
        p.vz[i] = rng.uniform(-1, 1);
        p.wx[i] = rng.uniform(-9, 9);
        p.wy[i] = rng.uniform(-9, 9);
        p.wz[i] = rng.uniform(-9, 9);
        p.motion[i] = static_cast<std::uint8_t>(i % 7 == 0 ? Motion::fixed : Motion::free);
        p.set_sphere(i, 1e-3 * rng.uniform(1.0, 2.0), 2650.0);
        p.fx[i] = rng.uniform(-1, 1);
        p.tz[i] = rng.uniform(-1, 1);
    }
    for (std::size_t i = n - 1; i > 0; --i)
        std::swap(p.id[i], p.id[rng.next() % (i + 1)]);
    return p;
}

// The particles of `g` whose positions `owner` gives to this rank, in g's order.
ParticleStore owned_part(const ParticleStore &g, const DomainDecomposition &d) {
    ParticleStore p;
    for (std::size_t i = 0; i < g.size(); ++i) {
        if (d.owner(g.position(i)) != world_rank())
            continue;
        const std::size_t k = p.append();
        p.for_each_named_real([&](const char *name, auto &a) {
            g.for_each_named_real([&](const char *gname, const auto &ga) {
                if (std::string(name) == gname)
                    a[k] = ga[i];
            });
        });
        p.motion[k] = g.motion[i];
        p.id[k] = g.id[i];
    }
    return p;
}

// Every field of local particle k equals global particle i's, bitwise.
void check_same(const ParticleStore &p, std::size_t k, const ParticleStore &g, std::size_t i) {
    std::vector<double> a, b;
    p.for_each_named_real([&](const char *, const auto &v) { a.push_back(v[k]); });
    g.for_each_named_real([&](const char *, const auto &v) { b.push_back(v[i]); });
    CHECK(a == b);
    CHECK(p.motion[k] == g.motion[i]);
    CHECK(p.id[k] == g.id[i]);
}

std::map<std::uint32_t, std::size_t> by_id(const ParticleStore &g) {
    std::map<std::uint32_t, std::size_t> m;
    for (std::size_t i = 0; i < g.size(); ++i)
        m[g.id[i]] = i;
    return m;
}

// Moves the first n particles of p by shift(id).
template <class Shift> void move_by_id(ParticleStore &p, std::size_t n, const Shift &shift) {
    for (std::size_t k = 0; k < n; ++k) {
        const Vec3d step = shift(p.id[k]);
        p.x[k] += step.x;
        p.y[k] += step.y;
        p.z[k] += step.z;
    }
}

// Every two particles of g closer than `distance`, by brute force (global indices, i < j).
std::vector<std::pair<std::size_t, std::size_t>> close_pairs(const ParticleStore &g, double distance) {
    std::vector<std::pair<std::size_t, std::size_t>> out;
    for (std::size_t i = 0; i < g.size(); ++i)
        for (std::size_t j = i + 1; j < g.size(); ++j)
            if (norm(g.position(i) - g.position(j)) < distance)
                out.emplace_back(i, j);
    return out;
}

// held[k]: this rank has item k; every item must be on exactly one rank.
void check_each_on_one_rank(const std::vector<int> &held) {
    std::vector<int> total(held.size(), 0);
    MPI_Allreduce(held.data(), total.data(), static_cast<int>(held.size()), MPI_INT, MPI_SUM, MPI_COMM_WORLD);
    for (int t : total)
        CHECK(t == 1);
}

// The global cloud, its decomposition for this run's ranks, this rank's
// exchange and its owned particles (with their ghosts once built).
struct Split {
    ParticleStore g;
    DomainDecomposition d;
    HaloExchange ex;
    ParticleStore p;
    Split(std::size_t n, std::uint64_t seed, double halo, bool build = true)
        : g(cloud(n, seed)), d(DomainDecomposition::bisect(g.x, g.y, g.z, world_size(), bounds)),
          ex(MPI_COMM_WORLD, d, halo), p(owned_part(g, d)) {
        if (build)
            ex.build(p, p.size());
    }
};

} // namespace

TEST_CASE("halo exchange: each rank receives exactly the particles within the halo of its box, whole") {
    const double halo = 5e-3;
    Split s(4000, 21, halo, false);
    const ParticleStore &g = s.g;
    const DomainDecomposition &d = s.d;
    HaloExchange &ex = s.ex;
    ParticleStore &p = s.p;
    const std::size_t owned = p.size();
    ex.build(p, owned);
    CHECK(ex.owned() == owned);
    CHECK(p.size() == owned + ex.ghosts());
    // brute force: the particles other ranks own within the halo of this box, in (owner, global order)
    std::vector<std::size_t> expected;
    for (int r = 0; r < world_size(); ++r)
        for (std::size_t i = 0; i < g.size(); ++i)
            if (r != world_rank() && d.owner(g.position(i)) == r &&
                distance_to_box(g.position(i), d.box(world_rank())) < halo)
                expected.push_back(i);
    REQUIRE(ex.ghosts() == expected.size());
    for (std::size_t q = 0; q < expected.size(); ++q)
        check_same(p, owned + q, g, expected[q]);
    if (world_size() > 1)
        CHECK(ex.ghosts() > 0);
}

TEST_CASE(
    "halo exchange: forces on ghosts come back to their owners; refreshed ghosts carry their owners' new motion") {
    const double halo = 8e-3;
    Split s(3000, 5, halo);
    ParticleStore &g = s.g, &p = s.p;
    const DomainDecomposition &d = s.d;
    HaloExchange &ex = s.ex;
    const std::size_t owned = ex.owned();
    // forces: a ghost on rank r pushes its owner by a value of (id, r); owners start from zero
    const auto push = [](std::uint32_t id, int r) { return 1e-3 * id + 7.0 * r; };
    for (std::size_t k = 0; k < p.size(); ++k) {
        const bool ghost = k >= owned;
        p.fx[k] = ghost ? push(p.id[k], world_rank()) : 0.0;
        p.tz[k] = ghost ? -push(p.id[k], world_rank()) : 0.0;
    }
    ex.return_forces(p);
    for (std::size_t k = 0; k < owned; ++k) {
        // brute force: the ranks that hold this particle as a ghost, in increasing order (the order of the sum)
        double fx = 0.0, tz = 0.0;
        for (int r = 0; r < world_size(); ++r)
            if (r != world_rank() && distance_to_box(p.position(k), d.box(r)) < halo) {
                fx += push(p.id[k], r);
                tz += -push(p.id[k], r);
            }
        CHECK(p.fx[k] == fx);
        CHECK(p.tz[k] == tz);
    }
    // a step's motion, the same on every rank, applied by the owners only
    const auto moved = [](std::uint32_t id) { return 1e-6 * (static_cast<double>(id % 13) - 6.0); };
    for (std::size_t k = 0; k < owned; ++k) {
        p.x[k] += moved(p.id[k]);
        p.vy[k] *= -0.5;
        p.wz[k] += 3.0;
    }
    for (std::size_t i = 0; i < g.size(); ++i) {
        g.x[i] += moved(g.id[i]);
        g.vy[i] *= -0.5;
        g.wz[i] += 3.0;
    }
    ex.refresh(p);
    const auto index = by_id(g);
    for (std::size_t k = owned; k < p.size(); ++k) {
        const std::size_t i = index.at(p.id[k]);
        CHECK(p.x[k] == g.x[i]);
        CHECK(p.vy[k] == g.vy[i]);
        CHECK(p.wz[k] == g.wz[i]);
    }
}

TEST_CASE("halo exchange: particles that cross into another box move there with every field") {
    Split s(3000, 9, 6e-3);
    ParticleStore &g = s.g, &p = s.p;
    const DomainDecomposition &d = s.d;
    HaloExchange &ex = s.ex;
    // every particle moves by less than the halo, along a direction that depends on its id
    const auto shift = [](std::uint32_t id) {
        return Vec3d{4e-3 * ((id % 3) - 1.0), 3e-3 * ((id % 5) / 2.0 - 1.0), 2e-3};
    };
    const std::size_t owned = ex.owned();
    move_by_id(p, owned, shift);
    move_by_id(g, g.size(), shift);
    const std::size_t now = ex.migrate(p, owned);
    CHECK(now == p.size());
    // brute force: the particles whose new positions this box holds, whole
    std::size_t expected = 0;
    for (std::size_t i = 0; i < g.size(); ++i)
        expected += d.owner(g.position(i)) == world_rank() ? 1 : 0;
    CHECK(now == expected);
    const auto index = by_id(g);
    for (std::size_t k = 0; k < now; ++k) {
        const std::size_t i = index.at(p.id[k]);
        CHECK(d.owner(p.position(k)) == world_rank());
        check_same(p, k, g, i);
    }
    long total = static_cast<long>(now), all = 0;
    MPI_Allreduce(&total, &all, 1, MPI_LONG, MPI_SUM, MPI_COMM_WORLD);
    CHECK(all == static_cast<long>(g.size())); // none lost, none doubled
    // and the ghosts can be built again from the new owners
    ex.build(p, now);
    CHECK(ex.owned() == now);
}

TEST_CASE("halo exchange: a particle that jumps further than the halo is refused on every rank, without a hang") {
    if (world_size() < 3)
        return; // with two boxes every rank is a partner of every other
    Split s(2000, 4, 1e-3, false);
    ParticleStore &p = s.p;
    const DomainDecomposition &d = s.d;
    HaloExchange &ex = s.ex;
    // rank 0 sends one of its particles to the far corner of the bounds
    if (world_rank() == 0 && p.size() > 0) {
        p.x[0] = 0.0599;
        p.y[0] = 0.0399;
        p.z[0] = 0.0999;
    }
    const bool far_is_partner = [&] {
        const int far = d.owner({0.0599, 0.0399, 0.0999});
        const auto nb = d.neighbours(0, 1e-3);
        return far == 0 || std::find(nb.begin(), nb.end(), far) != nb.end();
    }();
    if (far_is_partner)
        return;
    CHECK_THROWS_AS(ex.migrate(p, p.size()), std::runtime_error);
}

TEST_CASE("pair ownership: every pair shorter than the halo is computed by exactly one rank, which holds both ends") {
    Split s(2500, 13, 6e-3);
    const ParticleStore &g = s.g, &p = s.p;
    const HaloExchange &ex = s.ex;
    // the global pairs: every two particles closer than 5 mm (the same list on every rank), by brute force
    std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
    for (const auto &[i, j] : close_pairs(g, 5e-3))
        pairs.emplace_back(g.id[i], g.id[j]);
    REQUIRE(pairs.size() > 100);
    const LocalIndex local(p.id.data(), p.size());
    std::vector<int> mine(pairs.size(), 0);
    for (std::size_t k = 0; k < pairs.size(); ++k) {
        const std::size_t a = local.find(pairs[k].first), b = local.find(pairs[k].second);
        const std::uint32_t lower = std::min(pairs[k].first, pairs[k].second);
        const std::size_t lower_at = local.find(lower);
        if (lower_at != LocalIndex::npos && lower_at < ex.owned()) {
            // the owner of the lower id holds the other end too (as its own or as a ghost)
            CHECK(a != LocalIndex::npos);
            CHECK(b != LocalIndex::npos);
        }
        if (a != LocalIndex::npos && b != LocalIndex::npos && computes_pair(a, b, p.id.data(), ex.owned()))
            mine[k] = 1;
    }
    check_each_on_one_rank(mine);
}

TEST_CASE("halo exchange: bonds move with their particles to the rank that computes them, every field kept") {
    Split s(3000, 17, 6e-3);
    ParticleStore &g = s.g, &p = s.p;
    HaloExchange &ex = s.ex;
    // the global bonds: every two particles closer than 3.5 mm, each with its own state (the same on every rank)
    BondStore all;
    Random rng(8);
    for (const auto &[i, j] : close_pairs(g, 3.5e-3)) {
        const std::size_t k = all.size();
        all.resize(k + 1);
        all.i[k] = g.id[i];
        all.j[k] = g.id[j];
        all.id[k] = static_cast<std::uint32_t>(7 * k + 3); // ids unrelated to the order
        all.for_each_named_real([&](const char *, auto &a) { a[k] = rng.uniform(-1, 1); });
    }
    REQUIRE(all.size() > 50);
    // this rank's bonds: those whose lower-id end it owns, ends by id
    const auto owns_id = [&](std::uint32_t id) {
        for (std::size_t k = 0; k < ex.owned(); ++k)
            if (p.id[k] == id)
                return true;
        return false;
    };
    BondStore mine;
    for (std::size_t k = 0; k < all.size(); ++k) {
        if (!owns_id(std::min(all.i[k], all.j[k])))
            continue;
        const std::size_t q = mine.size();
        mine.resize(q + 1);
        std::size_t f = 0;
        std::vector<double> v;
        all.for_each_array([&](const auto &a) { v.push_back(static_cast<double>(a[k])); });
        mine.for_each_array(
            [&](auto &a) { a[q] = static_cast<typename std::decay_t<decltype(a)>::value_type>(v[f++]); });
    }
    // the particles move together (some into other boxes; the bonds keep about their lengths), migrate, and the
    // ghosts are built again
    const auto shift = [](std::uint32_t id) {
        return Vec3d{2.5e-3 + 1e-4 * (id % 3), -1.5e-3 + 1e-4 * (id % 5), 1e-3};
    };
    const std::size_t before = ex.owned();
    move_by_id(p, before, shift);
    move_by_id(g, g.size(), shift);
    ex.build(p, ex.migrate(p, before));
    const std::vector<std::uint32_t> had(mine.id.begin(), mine.id.end());
    ex.move_bonds(mine, p);
    long arrived = 0, arrived_anywhere = 0; // bonds this rank did not compute before: the move is exercised
    for (std::uint32_t id : mine.id)
        arrived += std::find(had.begin(), had.end(), id) == had.end() ? 1 : 0;
    MPI_Allreduce(&arrived, &arrived_anywhere, 1, MPI_LONG, MPI_SUM, MPI_COMM_WORLD);
    if (world_size() > 1)
        CHECK(arrived_anywhere > 0);
    // each bond on exactly one rank, the one that computes it, with its ends and every field
    std::map<std::uint32_t, std::size_t> global;
    for (std::size_t k = 0; k < all.size(); ++k)
        global[all.id[k]] = k;
    std::vector<int> held(all.size(), 0);
    for (std::size_t q = 0; q < mine.size(); ++q) {
        CHECK((q == 0 || mine.id[q - 1] < mine.id[q])); // bond id order
        const std::size_t k = global.at(mine.id[q]);
        held[k] = 1;
        CHECK(computes_pair(mine.i[q], mine.j[q], p.id.data(), ex.owned()));
        CHECK(p.id[mine.i[q]] == all.i[k]);
        CHECK(p.id[mine.j[q]] == all.j[k]);
        std::vector<double> a, b;
        mine.for_each_named_real([&](const char *, const auto &v) { a.push_back(v[q]); });
        all.for_each_named_real([&](const char *, const auto &v) { b.push_back(v[k]); });
        CHECK(a == b);
    }
    check_each_on_one_rank(held);
}

TEST_CASE("halo exchange: contact springs move with their pairs, still the force on the pair's second particle") {
    Split s(3000, 23, 6e-3);
    ParticleStore &g = s.g, &p = s.p;
    HaloExchange &ex = s.ex;
    // the global springs, ends by id in either order (a spring is the force on its j)
    // a wider history than the shear spring's: every declared column travels and flips
    ContactStore all;
    HistoryLayout layout = shear_only_layout();
    layout.push_back({"extra_x", "1"});
    layout.push_back({"extra_y", "1"});
    all.history.set_layout(layout, 0);
    Random rng(12);
    for (const auto &[i, j] : close_pairs(g, 3.5e-3)) {
        const bool flip = rng.uniform(0, 1) < 0.5;
        all.push(flip ? g.id[j] : g.id[i], flip ? g.id[i] : g.id[j], rng.uniform(1e-3, 4e-3));
        for (std::size_t h = 0; h < all.history.width(); ++h)
            all.column(h).back() = rng.uniform(-1, 1);
    }
    REQUIRE(all.size() > 50);
    const LocalIndex before(p.id.data(), ex.owned());
    ContactStore mine = ContactStore::like(all);
    for (std::size_t k = 0; k < all.size(); ++k)
        if (before.find(std::min(all.i[k], all.j[k])) != LocalIndex::npos)
            mine.push(all.i[k], all.j[k], all.history, k, all.reach[k]);
    const auto shift = [](std::uint32_t id) {
        return Vec3d{-2.5e-3 + 1e-4 * (id % 3), 1.5e-3, -1e-3 + 1e-4 * (id % 5)};
    };
    const std::size_t owned = ex.owned();
    move_by_id(p, owned, shift);
    move_by_id(g, g.size(), shift);
    ex.build(p, ex.migrate(p, owned));
    ex.move_springs(mine, p);
    std::map<std::uint64_t, std::size_t> global;
    for (std::size_t k = 0; k < all.size(); ++k)
        global[BondedRest::key_of(all.i[k], all.j[k])] = k;
    std::vector<int> held(all.size(), 0);
    for (std::size_t q = 0; q < mine.size(); ++q) {
        CHECK(mine.i[q] < mine.j[q]);
        if (q > 0)
            CHECK((mine.i[q - 1] < mine.i[q] || (mine.i[q - 1] == mine.i[q] && mine.j[q - 1] < mine.j[q])));
        CHECK(computes_pair(mine.i[q], mine.j[q], p.id.data(), ex.owned()));
        const std::size_t k = global.at(BondedRest::key_of(p.id[mine.i[q]], p.id[mine.j[q]]));
        held[k] = 1;
        const double sign = p.id[mine.j[q]] == all.j[k] ? 1.0 : -1.0; // the ends swapped: the force on the other one
        REQUIRE(mine.history.width() == 5);
        for (std::size_t h = 0; h < 5; ++h)
            CHECK(mine.column(h)[q] == sign * all.column(h)[k]);
        CHECK(mine.reach[q] == all.reach[k]);
    }
    check_each_on_one_rank(held);
}

TEST_CASE("break log merge: every rank's breaks on the root, in (step, bond id) order, as one rank logs them") {
    // the run's breaks (the same list on every rank): steps with several breaks, bond ids unrelated to the order
    Random rng(31);
    std::vector<BreakRecord> all;
    for (std::uint32_t k = 0; k < 400; ++k) {
        BreakRecord r{};
        r.step = static_cast<std::int64_t>(rng.next() % 60);
        r.time = 7.5e-8 * static_cast<double>(r.step);
        r.bond = (k * 2654435761u) % 100003u;
        r.i = k;
        r.j = k + 1;
        r.x = rng.uniform(0, 1);
        r.sigma = rng.uniform(1e6, 1e7);
        r.energy = rng.uniform(0, 1e-3);
        r.mode = k % 3 == 0 ? BreakMode::shear : BreakMode::tensile;
        r.force = {rng.uniform(-1, 1), 0.0, 1.0};
        all.push_back(r);
    }
    // a decomposition's share of them, appended in a rank's own order; two records left before `from`
    BreakLog log;
    log.reserve(all.size() + 2);
    log.append(BreakRecord{});
    log.append(BreakRecord{});
    for (const BreakRecord &r : all)
        if (static_cast<int>(r.bond % 7) % world_size() == world_rank())
            log.append(r);
    const std::vector<BreakRecord> merged = merge_break_logs(MPI_COMM_WORLD, log, 2, 0);
    if (world_rank() != 0) {
        CHECK(merged.empty());
        return;
    }
    // brute force: one rank's log, step by step, a step's breaks by bond id
    std::vector<BreakRecord> expected;
    for (std::int64_t step = 0; step < 60; ++step) {
        std::vector<BreakRecord> now;
        for (const BreakRecord &r : all)
            if (r.step == step)
                now.push_back(r);
        std::sort(now.begin(), now.end(), [](const BreakRecord &a, const BreakRecord &b) { return a.bond < b.bond; });
        expected.insert(expected.end(), now.begin(), now.end());
    }
    REQUIRE(merged.size() == expected.size());
    const auto same = [](const BreakRecord &a, const BreakRecord &b) { // field by field (padding is not compared)
        return a.step == b.step && a.time == b.time && a.bond == b.bond && a.i == b.i && a.j == b.j && a.x == b.x &&
               a.y == b.y && a.z == b.z && a.mode == b.mode && a.sigma == b.sigma && a.tau == b.tau &&
               a.energy == b.energy && a.force.x == b.force.x && a.force.y == b.force.y && a.force.z == b.force.z &&
               a.branch.x == b.branch.x && a.branch.y == b.branch.y && a.branch.z == b.branch.z;
    };
    for (std::size_t k = 0; k < merged.size(); ++k)
        CHECK(same(merged[k], expected[k]));
}
