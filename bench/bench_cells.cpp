// Contact detection: the cell grid against the O(N^2) oracle.
#include "core/cell_grid.hpp"
#include "core/particles.hpp"
#include "core/specimen_generator.hpp"
#include "oracles/pair_oracle.hpp"

#include <benchmark/benchmark.h>

namespace {

aedem::ParticleStore packing(std::int64_t count) {
    aedem::GeneratorSettings g;
    const double edge = 0.1 * std::cbrt(static_cast<double>(count) / 3262.0);
    g.box = {edge, edge, edge};
    g.count = count;
    const aedem::GeneratedSpecimen s = aedem::generate_specimen(g);
    aedem::ParticleStore p;
    p.resize(s.x.size());
    for (std::size_t i = 0; i < s.x.size(); ++i) {
        p.x[i] = s.x[i];
        p.y[i] = s.y[i];
        p.z[i] = s.z[i];
        p.radius[i] = s.radius[i];
    }
    return p;
}

void cell_grid_pairs(benchmark::State &state) {
    const aedem::ParticleStore p = packing(state.range(0));
    aedem::CellGrid grid;
    aedem::PairList pairs;
    double r_max = 0;
    for (double r : p.radius)
        r_max = std::max(r_max, r);
    for (auto _ : state) {
        grid.build(p, 2 * r_max);
        grid.find_pairs(p, 0.0, pairs);
        benchmark::DoNotOptimize(pairs.i.data());
    }
    state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(cell_grid_pairs)->Arg(1000)->Arg(3262)->Arg(10000)->Unit(benchmark::kMicrosecond);

void brute_force_pairs(benchmark::State &state) {
    const aedem::ParticleStore p = packing(state.range(0));
    aedem::PairList pairs;
    for (auto _ : state) {
        aedem::test::find_pairs_brute_force(p, 0.0, pairs);
        benchmark::DoNotOptimize(pairs.i.data());
    }
    state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(brute_force_pairs)->Arg(1000)->Arg(3262)->Unit(benchmark::kMicrosecond);

} // namespace

BENCHMARK_MAIN();
