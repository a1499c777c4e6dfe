// What a step would exchange between ranks: the domain decomposition of the
// benchmarks' lattice specimens (n^3 spheres of 7 mm, the paper's grain) for
// a range of rank counts, and for each rank the particles it owns, the ghost
// copies it holds and sends (every particle within the halo of another rank's
// box: the interaction range plus the Verlet skin), the ranks it exchanges
// with, and the bonds whose ends it shares with another rank. Counted on real
// decompositions, not estimated; tools/comm_model.py turns them into bytes,
// messages and projected scaling.
//
// Usage: comm_counts [--edges 22,47,100,216,464] [--ranks 1,2,4,...,1024] > counts.json (2 minutes)
#include "core/domain_decomposition.hpp"
#include "core/random.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

using namespace aedem;

namespace {

std::vector<int> parse_list(const char *text) {
    std::vector<int> out;
    std::string s(text);
    std::size_t at = 0;
    while (at <= s.size()) {
        const std::size_t comma = s.find(',', at);
        const std::string item = s.substr(at, comma == std::string::npos ? std::string::npos : comma - at);
        char *end = nullptr;
        const long v = std::strtol(item.c_str(), &end, 10);
        if (item.empty() || *end != '\0' || v < 1) {
            std::fprintf(stderr, "comm_counts: '%s' is not a list of positive integers\n", text);
            std::exit(2);
        }
        out.push_back(static_cast<int>(v));
        if (comma == std::string::npos)
            break;
        at = comma + 1;
    }
    return out;
}

} // namespace

int main(int argc, char **argv) {
    std::vector<int> edges{22, 47, 100, 216, 464}, ranks{1, 2, 4, 8, 16, 32, 64, 128, 256, 512, 1024};
    for (int a = 1; a < argc; ++a) {
        const std::string arg = argv[a];
        if ((arg == "--edges" || arg == "--ranks") && a + 1 < argc)
            (arg == "--edges" ? edges : ranks) = parse_list(argv[++a]);
        else {
            std::fprintf(stderr, "usage: comm_counts [--edges n,n,...] [--ranks p,p,...]\n");
            return 2;
        }
    }
    const double d = 7e-3;                            // spacing and diameter
    const double r_max = 0.5 * d * 1.01;              // the lattice specimens' radii vary by 1 %
    const double skin = 0.1 * d;                      // the fast kernel's Verlet skin: 0.1 of the mean diameter
    const double halo = halo_width(r_max, 0.0, skin); // as the distributed kernel sets it
    std::printf("{\n \"spacing\": %.6g,\n \"halo\": %.6g,\n \"cases\": [", d, halo);
    bool first = true;
    std::vector<int> near;
    for (int n : edges) {
        const std::size_t count = static_cast<std::size_t>(n) * n * n;
        std::vector<double> x(count), y(count), z(count);
        Random rng(99);
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j)
                for (int k = 0; k < n; ++k) {
                    const std::size_t q = (static_cast<std::size_t>(i) * n + j) * n + k;
                    x[q] = d * i + 0.005 * d * rng.uniform(-1, 1);
                    y[q] = d * j + 0.005 * d * rng.uniform(-1, 1);
                    z[q] = d * k + 0.005 * d * rng.uniform(-1, 1);
                }
        const Box bounds{{-d, -d, -d}, {d * n, d * n, d * n}};
        for (int p : ranks) {
            const DomainDecomposition dd = DomainDecomposition::bisect(x, y, z, p, bounds);
            std::vector<long> owned(static_cast<std::size_t>(p)), held(static_cast<std::size_t>(p)),
                sent(static_cast<std::size_t>(p)), shared_bonds(static_cast<std::size_t>(p));
            std::vector<int> owner(count);
            for (std::size_t q = 0; q < count; ++q) {
                const Vec3d at{x[q], y[q], z[q]};
                const int o = dd.owner(at);
                owner[q] = o;
                ++owned[static_cast<std::size_t>(o)];
                dd.ranks_near(at, halo, o, near);
                sent[static_cast<std::size_t>(o)] += static_cast<long>(near.size());
                for (int s : near)
                    ++held[static_cast<std::size_t>(s)];
            }
            // the lattice's bonds (6 neighbours) whose ends two ranks own: each computed once, by the owner of its
            // lower index
            for (int i = 0; i < n; ++i)
                for (int j = 0; j < n; ++j)
                    for (int k = 0; k < n; ++k) {
                        const std::size_t q = (static_cast<std::size_t>(i) * n + j) * n + k;
                        const std::size_t next[3] = {i + 1 < n ? q + static_cast<std::size_t>(n) * n : q,
                                                     j + 1 < n ? q + static_cast<std::size_t>(n) : q,
                                                     k + 1 < n ? q + 1 : q};
                        for (std::size_t m : next)
                            if (m != q && owner[m] != owner[q])
                                ++shared_bonds[static_cast<std::size_t>(owner[q])];
                    }
            long most_neighbours = 0, sum_neighbours = 0;
            for (int r = 0; r < p; ++r) {
                const long nb = static_cast<long>(dd.neighbours(r, halo).size());
                most_neighbours = std::max(most_neighbours, nb);
                sum_neighbours += nb;
            }
            const auto most = [](const std::vector<long> &v) { return *std::max_element(v.begin(), v.end()); };
            const auto total = [](const std::vector<long> &v) {
                long t = 0;
                for (long e : v)
                    t += e;
                return t;
            };
            std::printf("%s\n  {\"spheres\": %zu, \"ranks\": %d, \"owned_max\": %ld, \"ghosts_held_max\": %ld, "
                        "\"ghosts_held_total\": %ld, \"ghosts_sent_max\": %ld, \"neighbours_max\": %ld, "
                        "\"neighbours_mean\": %.4g, \"shared_bonds_max\": %ld, \"shared_bonds_total\": %ld}",
                        first ? "" : ",", count, p, most(owned), most(held), total(held), most(sent), most_neighbours,
                        static_cast<double>(sum_neighbours) / p, most(shared_bonds), total(shared_bonds));
            std::fflush(stdout);
            first = false;
        }
    }
    std::printf("\n ]\n}\n");
    return 0;
}
