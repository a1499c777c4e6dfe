// Steps on 1, 2 and 4 ranks measured in one mpirun job, alternated round by
// round (the machine's load drifts: a ratio is only fair between runs
// interleaved in time). Each trial runs on a sub-communicator of the first n
// ranks while the others sleep (a 1 ms poll, no busy wait) until it ends.
// One OpenMP thread per rank. Timed:
//   fast:      the one-rank fast kernel (rank 0 alone), the baseline;
//   split:     the distributed kernel's step (halo refresh or re-split, forces,
//              force return, integration, sums over the ranks, merged breaks);
//   mirrored:  what `mpirun aedem run` steps: split plus the gather of every
//              particle's motion onto rank 0 for the recorders, here after
//              every step (the bound: a run gathers only on the steps its
//              recorders read particles).
// Scenes: the paper specimen after 20 000 loading steps, and a bonded
// lattice of 46^3 = 97 336 spheres (bench/lattice_specimen.hpp).
// Not Google Benchmark: its iteration counts are chosen per process, and
// ranks must step together. Run: mpirun -np 4 --oversubscribe
// build/bench/mpi_scaling bench/results/mpi_scaling.json (bench/run_mpi_scaling.sh).
#include "kernels/fast/fast_kernel.hpp"
#include "lattice_specimen.hpp"
#include "mpi/distributed_kernel.hpp"
#include "mpi/mirrored_kernel.hpp"

#include <fmt/format.h>
#include <mpi.h>
#include <omp.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>
#include <string>
#include <thread>
#include <vector>

using namespace aedem;

namespace {

Scene loaded_paper_specimen() {
    Scene s = build_scene(CaseSpec::load(AEDEM_SOURCE_DIR "/cases/ji2013_uniaxial.toml")).scene;
    auto k = fast::make_fast_kernel(s);
    for (int n = 0; n < 20000; ++n)
        k->step(s, false);
    k->sync_contacts(s);
    return s;
}

// Waits for every rank at the end of a trial without spinning a core.
void idle_barrier() {
    MPI_Request r;
    MPI_Ibarrier(MPI_COMM_WORLD, &r);
    int done = 0;
    while (true) {
        MPI_Test(&r, &done, MPI_STATUS_IGNORE);
        if (done)
            return;
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
}

// us per step of `steps` steps on the ranks of `comm` (the slowest rank's time).
template <class Step> double time_steps(MPI_Comm comm, int steps, Step &&step) {
    for (int k = 0; k < 3; ++k)
        step(); // warm: lists built, buffers sized
    MPI_Barrier(comm);
    const double t0 = MPI_Wtime();
    for (int k = 0; k < steps; ++k)
        step();
    double mine = MPI_Wtime() - t0, slowest = 0.0;
    MPI_Allreduce(&mine, &slowest, 1, MPI_DOUBLE, MPI_MAX, comm);
    return 1e6 * slowest / steps;
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n == 0 ? 0.0 : n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::string cpu_name() {
    std::ifstream f("/proc/cpuinfo");
    std::string line;
    while (std::getline(f, line))
        if (line.rfind("model name", 0) == 0)
            return line.substr(line.find(':') + 2);
    return "unknown";
}

} // namespace

int main(int argc, char **argv) {
    MPI_Init(&argc, &argv);
    int rank = 0, world = 1;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &world);
    omp_set_num_threads(1);
    const std::string out = argc > 1 ? argv[1] : "";
    const int rounds = 5;
    struct Case {
        std::string name;
        Scene scene;
        int steps;
    };
    std::vector<Case> cases;
    cases.push_back({"paper specimen (3262 spheres, loaded)", loaded_paper_specimen(), 300});
    cases.push_back({"lattice 46^3 (97 336 spheres)", lattice(46), 20});
    std::vector<int> counts;
    for (int n : {1, 2, 4})
        if (n <= world)
            counts.push_back(n);
    // results[case][kind][ranks] = us per step, one per round
    std::map<std::string, std::map<std::string, std::map<int, std::vector<double>>>> results;
    std::map<std::string, std::map<int, std::array<double, 2>>> held; // owned, ghosts (the most on a rank)
    std::map<std::string, double> halo;
    fast::FastOptions options;
    for (int round = 0; round < rounds; ++round)
        for (Case &c : cases) {
            const fast::Features f = fast::scene_features(c.scene);
            if (rank == 0) { // the baseline, rank 0 alone
                Scene s = c.scene;
                auto k = fast::make_fast_kernel(s, f, options);
                results[c.name]["fast"][1].push_back(time_steps(MPI_COMM_SELF, c.steps, [&] { k->step(s, false); }));
            }
            idle_barrier();
            for (int n : counts) {
                MPI_Comm sub;
                MPI_Comm_split(MPI_COMM_WORLD, rank < n ? 0 : MPI_UNDEFINED, rank, &sub);
                if (sub != MPI_COMM_NULL) {
                    {
                        Scene local;
                        DistributedKernel k(sub, c.scene, local, options, f);
                        const double us = time_steps(sub, c.steps, [&] { k.step(local, false); });
                        if (rank == 0)
                            results[c.name]["split"][n].push_back(us);
                        // what a rank holds: the most owned and ghost particles over the ranks
                        unsigned long long mine[2] = {k.owned(), k.ghosts()}, most[2] = {0, 0};
                        MPI_Allreduce(mine, most, 2, MPI_UNSIGNED_LONG_LONG, MPI_MAX, sub);
                        if (rank == 0) {
                            held[c.name][n] = {static_cast<double>(most[0]), static_cast<double>(most[1])};
                            halo[c.name] = k.halo();
                        }
                    }
                    {
                        Scene whole = c.scene;
                        MirroredKernel k(sub, whole, options, f);
                        const double us = time_steps(sub, c.steps, [&] { k.step(whole, false); });
                        if (rank == 0)
                            results[c.name]["mirrored"][n].push_back(us);
                    }
                    MPI_Comm_free(&sub);
                }
                idle_barrier();
            }
            if (rank == 0)
                std::fprintf(stderr, "round %d: %s done\n", round + 1, c.name.c_str());
        }
    if (rank == 0) {
        std::string json = "{\n  \"context\": {\"cpu\": \"" + cpu_name() +
                           "\", \"cores\": " + std::to_string(std::thread::hardware_concurrency()) +
                           ", \"world_ranks\": " + std::to_string(world) +
                           ", \"threads_per_rank\": 1, \"rounds\": " + std::to_string(rounds) +
                           ", \"note\": \"ranks beyond the cores are oversubscribed\"},\n  \"cases\": [\n";
        for (std::size_t q = 0; q < cases.size(); ++q) {
            const Case &c = cases[q];
            json += "    {\"name\": \"" + c.name + "\", \"particles\": " + std::to_string(c.scene.particles.size()) +
                    ", \"bonds\": " + std::to_string(c.scene.bonds.size()) +
                    ", \"steps_per_trial\": " + std::to_string(c.steps) +
                    fmt::format(", \"halo_m\": {:.6g}", halo[c.name]) + ", \"held_most\": {";
            bool first_held = true;
            for (const auto &[n, h] : held[c.name]) {
                json += fmt::format("{}\"{}\": {{\"owned\": {:.0f}, \"ghosts\": {:.0f}}}", first_held ? "" : ", ", n,
                                    h[0], h[1]);
                first_held = false;
            }
            json += "}, \"us_per_step_median\": {";
            bool first = true;
            for (const auto &[kind, by_ranks] : results[c.name])
                for (const auto &[n, v] : by_ranks) {
                    json += fmt::format("{}\"{}_{}\": {:.1f}", first ? "" : ", ", kind, n, median(v));
                    first = false;
                }
            json += "}, \"us_per_step_rounds\": {";
            first = true;
            for (const auto &[kind, by_ranks] : results[c.name])
                for (const auto &[n, v] : by_ranks) {
                    json += fmt::format("{}\"{}_{}\": [", first ? "" : ", ", kind, n);
                    for (std::size_t k = 0; k < v.size(); ++k)
                        json += fmt::format("{}{:.1f}", k ? ", " : "", v[k]);
                    json += "]";
                    first = false;
                }
            json += q + 1 < cases.size() ? "}},\n" : "}}\n";
        }
        json += "  ]\n}\n";
        if (out.empty())
            std::fputs(json.c_str(), stdout);
        else
            std::ofstream(out) << json;
    }
    MPI_Finalize();
    return 0;
}
