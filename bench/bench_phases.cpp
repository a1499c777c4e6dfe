// The parts of a step measured one by one (bond, contact and platen loops,
// clearing, gathering + integration, barrier wait, neighbour check and
// rebuild, topology change), fast kernel (double and mixed-precision pair
// arithmetic) at 1 and 2 threads against the
// reference kernel in the same run, on the lattice specimens from 3375 to
// 10^6 spheres; and the pieces that run rarely, timed directly: the Verlet
// build against the reference kernel's per-step cell-grid search, the Morton
// reorder of every array, and break-log appends from every thread.
#include "core/break_log.hpp"
#include "core/cell_grid.hpp"
#include "core/morton.hpp"
#include "core/verlet_list.hpp"
#include "kernels/fast/fast_kernel.hpp"
#include "kernels/reference/reference_kernel.hpp"
#include "lattice_specimen.hpp"

#include <benchmark/benchmark.h>
#include <omp.h>

#include <map>
#include <memory>

namespace {

using namespace aedem;

const Scene &specimen(int n) {
    static std::map<int, Scene> cache;
    auto it = cache.find(n);
    if (it == cache.end())
        it = cache.emplace(n, lattice(n)).first;
    return it->second;
}

std::size_t touching(const Scene &s) {
    std::size_t c = 0;
    for (std::size_t k = 0; k < s.contacts.size(); ++k) {
        const std::size_t a = s.contacts.i[k], b = s.contacts.j[k];
        c += norm(s.particles.position(b) - s.particles.position(a)) < s.particles.radius[a] + s.particles.radius[b];
    }
    return c;
}

void report(benchmark::State &state, const Scene &s, const PhaseTimes &sum) {
    const double n = static_cast<double>(state.iterations());
    const auto us = [n](double seconds) { return 1e6 * seconds / n; };
    state.counters["particles"] = static_cast<double>(s.particles.size());
    state.counters["bonds"] = static_cast<double>(s.bonds.size());
    state.counters["us_rebuild"] = us(sum.rebuild);
    state.counters["us_zero"] = us(sum.zero);
    state.counters["us_bonds"] = us(sum.bonds);
    state.counters["us_contacts"] = us(sum.contacts);
    state.counters["us_platens"] = us(sum.platens);
    state.counters["us_wait"] = us(sum.wait);
    state.counters["us_integrate"] = us(sum.integrate);
    state.counters["us_topology"] = us(sum.topology);
    state.counters["us_total"] = us(sum.total);
    state.counters["us_other"] = us(sum.total - sum.rebuild - sum.zero - sum.bonds - sum.contacts - sum.platens -
                                    sum.wait - sum.integrate - sum.topology);
    // per item: thread 0's share of the items is 1 / threads of them
    const double share = static_cast<double>(state.range(1));
    state.counters["ns_per_bond"] =
        1e3 * us(sum.bonds) * share / std::max<double>(1.0, static_cast<double>(s.bonds.size()));
    state.counters["particle_steps_per_s"] =
        benchmark::Counter(static_cast<double>(s.particles.size()) * n, benchmark::Counter::kIsRate);
}

PhaseTimes add(PhaseTimes a, const PhaseTimes &b) {
    a.rebuild += b.rebuild;
    a.zero += b.zero;
    a.bonds += b.bonds;
    a.contacts += b.contacts;
    a.platens += b.platens;
    a.wait += b.wait;
    a.integrate += b.integrate;
    a.topology += b.topology;
    a.total += b.total;
    return a;
}

// args: lattice edge n, threads
void phases(benchmark::State &state, bool mixed) {
    omp_set_num_threads(static_cast<int>(state.range(1)));
    Scene s = specimen(static_cast<int>(state.range(0)));
    fast::FastOptions o;
    o.mixed_precision = mixed;
    auto k = fast::make_fast_kernel(s, o);
    for (int w = 0; w < 20; ++w)
        k->step(s, false); // lists built, caches warm
    PhaseTimes sum;
    for (auto _ : state)
        sum = add(sum, k->profile_step(s));
    k->sync_contacts(s);
    report(state, s, sum);
    state.counters["contacts"] = static_cast<double>(touching(s));
    state.counters["ns_per_contact"] = 1e9 * sum.contacts * static_cast<double>(state.range(1)) /
                                       static_cast<double>(state.iterations()) /
                                       std::max<double>(1.0, static_cast<double>(touching(s)));
}
void phases_fast(benchmark::State &state) {
    phases(state, false);
}
void phases_fast_mixed(benchmark::State &state) {
    phases(state, true);
}
// 3: the tiny scene (27 spheres); 15: the paper's size; 48: 110 592 spheres; 100: 10^6
BENCHMARK(phases_fast)
    ->ArgsProduct({{3, 15, 32, 48, 64, 100}, {1, 2}})
    ->Unit(benchmark::kMicrosecond)
    ->MinTime(1.0)
    ->UseRealTime();
BENCHMARK(phases_fast_mixed)
    ->ArgsProduct({{15, 64}, {1, 2}})
    ->Unit(benchmark::kMicrosecond)
    ->MinTime(1.0)
    ->UseRealTime();

void phases_reference(benchmark::State &state) {
    Scene s = specimen(static_cast<int>(state.range(0)));
    reference::ReferenceKernel k;
    k.step(s, false);
    PhaseTimes sum;
    for (auto _ : state)
        sum = add(sum, k.profile_step(s));
    report(state, s, sum);
    state.counters["contacts"] = static_cast<double>(touching(s));
    state.counters["ns_per_contact"] = 1e9 * sum.contacts / static_cast<double>(state.iterations()) /
                                       std::max<double>(1.0, static_cast<double>(touching(s)));
}
BENCHMARK(phases_reference)
    ->ArgsProduct({{15, 32, 64}, {1}})
    ->Unit(benchmark::kMicrosecond)
    ->MinTime(1.0)
    ->UseRealTime();

// The neighbour search: the fast kernel's Verlet build (with its skin, run
// once every few hundred steps) against the reference kernel's cell-grid
// search (run every step).
void neighbour_verlet_build(benchmark::State &state) {
    const Scene &s = specimen(static_cast<int>(state.range(0)));
    VerletList v(0.1 * 7e-3);
    for (auto _ : state) {
        v.build(s.particles, s.bonded_rest);
        benchmark::DoNotOptimize(v.pairs().size());
    }
    state.counters["candidates"] = static_cast<double>(v.pairs().size());
    state.counters["ns_per_particle"] =
        benchmark::Counter(static_cast<double>(s.particles.size()) * static_cast<double>(state.iterations()),
                           benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(neighbour_verlet_build)->Arg(15)->Arg(32)->Arg(64)->Arg(100)->Unit(benchmark::kMicrosecond)->MinTime(1.0);

void neighbour_cell_grid_reference(benchmark::State &state) {
    const Scene &s = specimen(static_cast<int>(state.range(0)));
    CellGrid g;
    PairList pairs;
    for (auto _ : state) {
        g.build(s.particles, 2.0 * 0.0035 * 1.01);
        g.find_pairs(s.particles, 0.0, pairs);
        benchmark::DoNotOptimize(pairs.size());
    }
    state.counters["ns_per_particle"] =
        benchmark::Counter(static_cast<double>(s.particles.size()) * static_cast<double>(state.iterations()),
                           benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(neighbour_cell_grid_reference)
    ->Arg(15)
    ->Arg(32)
    ->Arg(64)
    ->Arg(100)
    ->Unit(benchmark::kMicrosecond)
    ->MinTime(1.0);

// Morton order and the permutation of every particle array and bond endpoint
// (what each Verlet rebuild does), on a shuffled copy so there is work to do.
void morton_reorder(benchmark::State &state) {
    Scene base = specimen(static_cast<int>(state.range(0)));
    for (auto _ : state) {
        state.PauseTiming();
        Scene s = base;
        state.ResumeTiming();
        const std::vector<std::uint32_t> order = morton_order(s.particles, 2.0 * 0.0035 * 1.01);
        benchmark::DoNotOptimize(reorder_scene(s, order).size());
    }
    state.counters["ns_per_particle"] =
        benchmark::Counter(static_cast<double>(base.particles.size()) * static_cast<double>(state.iterations()),
                           benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(morton_reorder)->Arg(15)->Arg(32)->Arg(64)->Arg(100)->Unit(benchmark::kMicrosecond)->MinTime(1.0);

// Break-log appends from inside one parallel region (the kernel's pattern),
// 1 and 2 threads: ns per record.
void break_log_append(benchmark::State &state) {
    const int threads = static_cast<int>(state.range(0));
    const std::size_t n = 100000;
    BreakLog log;
    for (auto _ : state) {
        state.PauseTiming();
        log.reserve(n);
        state.ResumeTiming();
#pragma omp parallel for num_threads(threads) schedule(static)
        for (std::size_t k = 0; k < n; ++k) {
            BreakRecord r{};
            r.bond = static_cast<std::uint32_t>(k);
            log.append(r);
        }
    }
    state.counters["ns_per_append"] =
        benchmark::Counter(static_cast<double>(n) * static_cast<double>(state.iterations()),
                           benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(break_log_append)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond)->MinTime(1.0)->UseRealTime();

} // namespace

BENCHMARK_MAIN();
