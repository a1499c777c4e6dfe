// Recursive coordinate bisection against brute force: every particle owned by
// the one box that holds it, the boxes tiling the bounds, counts balanced,
// ghost ranks and neighbour ranks as a scan over every box finds them.
#include "core/domain_decomposition.hpp"
#include "core/random.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

using namespace aedem;

namespace {

struct Points {
    std::vector<double> x, y, z;
    std::size_t size() const { return x.size(); }
    Vec3d at(std::size_t i) const { return {x[i], y[i], z[i]}; }
    void add(const Vec3d &p) {
        x.push_back(p.x);
        y.push_back(p.y);
        z.push_back(p.z);
    }
};

Points random_points(std::size_t n, const Box &b, std::uint64_t seed) {
    Random rng(seed);
    Points p;
    for (std::size_t i = 0; i < n; ++i)
        p.add({rng.uniform(b.lo.x, b.hi.x), rng.uniform(b.lo.y, b.hi.y), rng.uniform(b.lo.z, b.hi.z)});
    return p;
}

DomainDecomposition bisect(const Points &p, int ranks, const Box &b) {
    return DomainDecomposition::bisect(p.x, p.y, p.z, ranks, b);
}

bool inside(const Vec3d &p, const Box &b, const Box &bounds) {
    // a box holds its lower faces; its upper faces only where they are the bounds'
    const auto in = [](double v, double lo, double hi, double outer_hi) {
        return v >= lo && (v < hi || (hi == outer_hi && v <= hi));
    };
    return in(p.x, b.lo.x, b.hi.x, bounds.hi.x) && in(p.y, b.lo.y, b.hi.y, bounds.hi.y) &&
           in(p.z, b.lo.z, b.hi.z, bounds.hi.z);
}

double volume(const Box &b) {
    return (b.hi.x - b.lo.x) * (b.hi.y - b.lo.y) * (b.hi.z - b.lo.z);
}

double overlap_volume(const Box &a, const Box &b) {
    const auto o = [](double alo, double ahi, double blo, double bhi) {
        return std::max(0.0, std::min(ahi, bhi) - std::max(alo, blo));
    };
    return o(a.lo.x, a.hi.x, b.lo.x, b.hi.x) * o(a.lo.y, a.hi.y, b.lo.y, b.hi.y) * o(a.lo.z, a.hi.z, b.lo.z, b.hi.z);
}

// The distance between two boxes by their closest points, found per axis by
// clamping (a second way to the one the decomposition uses).
double box_distance(const Box &a, const Box &b) {
    const Vec3d centre{0.5 * (a.lo.x + a.hi.x), 0.5 * (a.lo.y + a.hi.y), 0.5 * (a.lo.z + a.hi.z)};
    // the point of b closest to a's centre, then the point of a closest to it, and back
    Vec3d q = centre;
    for (int it = 0; it < 4; ++it) {
        const Vec3d on_b{std::clamp(q.x, b.lo.x, b.hi.x), std::clamp(q.y, b.lo.y, b.hi.y),
                         std::clamp(q.z, b.lo.z, b.hi.z)};
        q = {std::clamp(on_b.x, a.lo.x, a.hi.x), std::clamp(on_b.y, a.lo.y, a.hi.y),
             std::clamp(on_b.z, a.lo.z, a.hi.z)};
        if (it == 3)
            return norm(on_b - q);
    }
    return 0.0;
}

} // namespace

TEST_CASE("decomposition: each particle owned by the one box that holds it, boxes tiling the bounds, counts balanced") {
    const Box bounds{{0.0, 0.0, 0.0}, {0.05, 0.1, 0.03}}; // unequal sides: cuts along each
    const Points p = random_points(5000, bounds, 7);
    for (int ranks : {1, 2, 3, 4, 5, 7, 16, 33}) {
        CAPTURE(ranks);
        const DomainDecomposition d = bisect(p, ranks, bounds);
        REQUIRE(d.ranks() == ranks);
        double total = 0.0;
        for (int r = 0; r < ranks; ++r) {
            total += volume(d.box(r));
            for (int s = r + 1; s < ranks; ++s)
                CHECK(overlap_volume(d.box(r), d.box(s)) == 0.0);
        }
        CHECK(total == doctest::Approx(volume(bounds)).epsilon(1e-12));
        std::vector<std::size_t> count(static_cast<std::size_t>(ranks), 0);
        for (std::size_t i = 0; i < p.size(); ++i) {
            const int o = d.owner(p.at(i));
            REQUIRE(o >= 0);
            REQUIRE(o < ranks);
            ++count[static_cast<std::size_t>(o)];
            int holders = 0; // brute force: the boxes that hold the point
            for (int r = 0; r < ranks; ++r)
                holders += inside(p.at(i), d.box(r), bounds) ? 1 : 0;
            CHECK(holders == 1);
            CHECK(inside(p.at(i), d.box(o), bounds));
        }
        // each level rounds its share down by less than one particle
        const double levels = std::ceil(std::log2(static_cast<double>(ranks)));
        for (std::size_t c : count)
            CHECK(std::abs(static_cast<double>(c) - 5000.0 / ranks) <= levels + 1.0);
    }
}

TEST_CASE("decomposition: the same boxes whatever order the particles are stored in") {
    const Box bounds{{-1.0, -1.0, -1.0}, {1.0, 2.0, 1.0}};
    Points p = random_points(3000, bounds, 11);
    const DomainDecomposition a = bisect(p, 6, bounds);
    std::vector<std::size_t> perm(p.size());
    std::iota(perm.begin(), perm.end(), std::size_t{0});
    Random rng(3);
    for (std::size_t i = perm.size() - 1; i > 0; --i)
        std::swap(perm[i], perm[rng.next() % (i + 1)]);
    Points q;
    for (std::size_t i : perm)
        q.add(p.at(i));
    const DomainDecomposition b = bisect(q, 6, bounds);
    for (int r = 0; r < 6; ++r) {
        CHECK(a.box(r).lo.x == b.box(r).lo.x);
        CHECK(a.box(r).hi.x == b.box(r).hi.x);
        CHECK(a.box(r).lo.y == b.box(r).lo.y);
        CHECK(a.box(r).hi.y == b.box(r).hi.y);
        CHECK(a.box(r).lo.z == b.box(r).lo.z);
        CHECK(a.box(r).hi.z == b.box(r).hi.z);
    }
}

TEST_CASE("decomposition: ghost ranks and neighbour ranks as a scan over every box finds them") {
    const Box bounds{{0.0, 0.0, 0.0}, {1.0, 1.0, 2.0}};
    const Points p = random_points(2000, bounds, 5);
    std::vector<int> near;
    for (int ranks : {2, 5, 12}) {
        const DomainDecomposition d = bisect(p, ranks, bounds);
        for (double halo : {0.01, 0.1, 0.6}) {
            CAPTURE(ranks);
            CAPTURE(halo);
            std::vector<std::vector<int>> neighbours(static_cast<std::size_t>(ranks));
            for (int r = 0; r < ranks; ++r) {
                neighbours[static_cast<std::size_t>(r)] = d.neighbours(r, halo);
                std::vector<int> brute;
                for (int s = 0; s < ranks; ++s)
                    if (s != r && box_distance(d.box(r), d.box(s)) < halo)
                        brute.push_back(s);
                CHECK(neighbours[static_cast<std::size_t>(r)] == brute);
            }
            std::size_t ghosts = 0;
            for (std::size_t i = 0; i < p.size(); ++i) {
                const int o = d.owner(p.at(i));
                d.ranks_near(p.at(i), halo, o, near);
                std::vector<int> brute;
                for (int s = 0; s < ranks; ++s)
                    if (s != o && distance_to_box(p.at(i), d.box(s)) < halo)
                        brute.push_back(s);
                CHECK(near == brute);
                ghosts += near.size();
                // a ghost goes only to a rank its owner exchanges with
                for (int s : near) {
                    const auto &nb = neighbours[static_cast<std::size_t>(o)];
                    CHECK(std::find(nb.begin(), nb.end(), s) != nb.end());
                }
            }
            CHECK(ghosts > 0); // the halos are wide enough to hold some
        }
    }
}

TEST_CASE("decomposition: a lattice with ties at the cuts, and more ranks than particles") {
    Points lattice; // every coordinate repeated: ties everywhere
    for (int i = 0; i < 6; ++i)
        for (int j = 0; j < 6; ++j)
            for (int k = 0; k < 6; ++k)
                lattice.add({i * 1.0, j * 1.0, k * 1.0});
    const Box bounds{{0.0, 0.0, 0.0}, {5.0, 5.0, 5.0}};
    for (int ranks : {2, 3, 8}) {
        const DomainDecomposition d = bisect(lattice, ranks, bounds);
        std::vector<int> count(static_cast<std::size_t>(ranks), 0);
        for (std::size_t i = 0; i < lattice.size(); ++i) {
            const int o = d.owner(lattice.at(i));
            CHECK(inside(lattice.at(i), d.box(o), bounds));
            ++count[static_cast<std::size_t>(o)];
        }
        CHECK(std::accumulate(count.begin(), count.end(), 0) == 216);
        for (int c : count)
            CHECK(c == 216 / ranks); // the cuts fall between whole planes here
    }
    Points few;
    few.add({0.1, 0.2, 0.3});
    few.add({0.9, 0.8, 0.7});
    const DomainDecomposition d = bisect(few, 8, {{0, 0, 0}, {1, 1, 1}});
    CHECK(d.ranks() == 8);
    CHECK(d.owner(few.at(0)) != d.owner(few.at(1)));
    double total = 0.0;
    for (int r = 0; r < 8; ++r)
        total += volume(d.box(r));
    CHECK(total == doctest::Approx(1.0));
}

TEST_CASE("decomposition: with the outer faces open, a particle far outside the bounds lies in its owner's box") {
    const Box bounds{{0.0, 0.0, 0.0}, {1.0, 1.0, 2.0}};
    const Points p = random_points(500, bounds, 9);
    const DomainDecomposition closed = bisect(p, 6, bounds), open = closed.open_outer_faces();
    Random rng(3);
    for (int k = 0; k < 200; ++k) {
        // a fragment flown off up to 5 box lengths, and a neighbour of it within 0.05
        const Vec3d a{rng.uniform(-5.0, 6.0), rng.uniform(-5.0, 6.0), rng.uniform(-5.0, 7.0)};
        const Vec3d b = a + Vec3d{rng.uniform(-0.03, 0.03), rng.uniform(-0.03, 0.03), rng.uniform(-0.03, 0.03)};
        CHECK(open.owner(a) == closed.owner(a)); // the same cuts
        CHECK(distance_to_box(a, open.box(open.owner(a))) == 0.0);
        // the halo argument: b is within 0.1 of the box that owns a, so a ghost there
        CHECK(distance_to_box(b, open.box(open.owner(a))) < 0.1);
    }
    // inner faces kept, outer ones at infinity, and opening twice changes nothing
    for (int r = 0; r < 6; ++r) {
        const Box &c = closed.box(r), &o = open.box(r);
        CHECK((o.lo.x == c.lo.x || (c.lo.x == bounds.lo.x && o.lo.x == -std::numeric_limits<double>::infinity())));
        CHECK((o.hi.z == c.hi.z || (c.hi.z == bounds.hi.z && o.hi.z == std::numeric_limits<double>::infinity())));
        CHECK(open.open_outer_faces().box(r).lo.y == o.lo.y);
    }
    // the closed boxes fail it: some fragment's neighbour is far from the box that owns the fragment
    bool closed_fails = false;
    for (double x = -3.0; x < 4.0 && !closed_fails; x += 0.25)
        for (double y = -3.0; y < 4.0 && !closed_fails; y += 0.25) {
            const Vec3d a{x, y, 3.5};
            closed_fails = distance_to_box(a, closed.box(closed.owner(a))) > 0.1;
        }
    CHECK(closed_fails);
}

TEST_CASE("decomposition: bad input is refused, naming what is wrong") {
    Points p = random_points(10, {{0, 0, 0}, {1, 1, 1}}, 2);
    CHECK_THROWS_WITH_AS(bisect(p, 0, {{0, 0, 0}, {1, 1, 1}}), "domain decomposition: 0 ranks", std::invalid_argument);
    p.x[4] = 1.5;
    CHECK_THROWS_WITH_AS(bisect(p, 2, {{0, 0, 0}, {1, 1, 1}}),
                         "domain decomposition: particle 4 lies outside the bounds", std::invalid_argument);
    p.x[4] = std::nan("");
    CHECK_THROWS_WITH_AS(bisect(p, 2, {{0, 0, 0}, {1, 1, 1}}),
                         "domain decomposition: particle 4 lies outside the bounds", std::invalid_argument);
}
