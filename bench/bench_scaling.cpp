// Scaling from the paper's size to 10^6 particles, and the arithmetic bound.
//
// Specimens: bonded spheres on a jittered simple cubic lattice (n^3 spheres of
// the paper's 7 mm, each bonded to its 6 neighbours, agitated by random
// velocities and spins so bonds and contacts are loaded), built directly: the packing generator is
// not what is measured and would take minutes at 10^6 spheres. The paper's
// material, damage law and time step.
//
// bond_law_l1: the bond loop's arithmetic alone (kinematics + bond law + the
// force results) over 128 bonds whose data sit in L1, so memory plays no part:
// the bound a bond loop on this CPU cannot beat. The README quotes our full
// step's ns per bond against it. contact_law_l1: the same for the contact law.
#include "app/scene_builder.hpp"
#include "core/bond_factory.hpp"
#include "core/random.hpp"
#include "io/case_config.hpp"
#include "kernels/fast/fast_kernel.hpp"
#include "kernels/reference/reference_kernel.hpp"
#include "lattice_specimen.hpp"
#include "laws/bond_law.hpp"
#include "laws/contact_law.hpp"

#include <benchmark/benchmark.h>
#include <omp.h>

#include <fstream>
#include <map>
#include <memory>
#include <numbers>

namespace {

using namespace aedem;

const Scene &lattice_cached(int n) {
    static std::map<int, std::unique_ptr<Scene>> cache;
    auto &slot = cache[n];
    if (!slot)
        slot = std::make_unique<Scene>(lattice(n));
    return *slot;
}

double resident_bytes() {
    std::ifstream f("/proc/self/statm");
    double pages = 0, resident = 0;
    f >> pages >> resident;
    return resident * 4096.0;
}

void report(benchmark::State &state, const Scene &s) {
    state.counters["particles"] = static_cast<double>(s.particles.size());
    state.counters["bonds"] = static_cast<double>(s.bonds.size());
    state.counters["particle_steps_per_s"] = benchmark::Counter(
        static_cast<double>(s.particles.size()) * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
    state.counters["ns_per_bond_step"] =
        benchmark::Counter(static_cast<double>(s.bonds.size()) * static_cast<double>(state.iterations()),
                           benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

// n = 3, 15, 32, 48, 64, 100: 27 (the tiny scene), 3375 (the paper's size), 32 768, 110 592, 262 144 and
// 1 000 000 spheres.
void lattice_step_fast(benchmark::State &state) {
    const int n = static_cast<int>(state.range(0));
    omp_set_num_threads(static_cast<int>(state.range(1)));
    const double before = resident_bytes();
    Scene s = lattice_cached(n);
    auto k = fast::make_fast_kernel(s);
    k->step(s, false);
    const double bytes = resident_bytes() - before;
    for (auto _ : state)
        k->step(s, false);
    report(state, s);
    state.counters["contacts"] = [&] {
        k->sync_contacts(s);
        return static_cast<double>(s.contacts.size());
    }();
    // the scene copy, the kernel's lists and scratch: what a run of this size holds
    state.counters["bytes_per_particle"] = bytes / static_cast<double>(s.particles.size());
}
BENCHMARK(lattice_step_fast)
    ->ArgsProduct({{3, 15, 32, 48, 64, 100}, {1, 2}})
    ->Unit(benchmark::kMicrosecond)
    ->MinTime(1.0)
    ->UseRealTime();

void lattice_step_reference(benchmark::State &state) {
    const int n = static_cast<int>(state.range(0));
    Scene s = lattice_cached(n);
    reference::ReferenceKernel k;
    for (auto _ : state)
        k.step(s, false);
    report(state, s);
}
BENCHMARK(lattice_step_reference)
    ->Arg(15)
    ->Arg(32)
    ->Arg(64)
    ->Unit(benchmark::kMicrosecond)
    ->MinTime(1.0)
    ->UseRealTime();

// The bond arithmetic alone on data in L1 (128 bonds, about 30 kB), with the
// pair arithmetic in Real (float: the mixed-precision kernel's, from double
// positions and state).
template <class Real> void bond_law_l1(benchmark::State &state) {
    const Scene &paper = paper_material();
    const DamageLaw law = paper.damage;
    const double dt = paper.dt;
    constexpr std::size_t nb = 128;
    Random rng(5);
    struct Soa {
        double ax[nb], ay[nb], az[nb], bx[nb], by[nb], bz[nb], vx[nb], vy[nb], vz[nb], wx[nb], wy[nb], wz[nb];
        double fn[nb], fsx[nb], fsy[nb], fsz[nb], mn[nb], msx[nb], msy[nb], msz[nb], kappa[nb];
        double ofx[nb], ofy[nb], ofz[nb], oe[nb];
    };
    auto d = std::make_unique<Soa>();
    for (std::size_t b = 0; b < nb; ++b) {
        d->ax[b] = d->ay[b] = d->az[b] = 0.0;
        d->bx[b] = 7e-3 * (1.0 - 1e-4 * rng.uniform(0, 1));
        d->by[b] = 1e-5 * rng.uniform(-1, 1);
        d->bz[b] = 1e-5 * rng.uniform(-1, 1);
        d->vx[b] = 1e-3 * rng.uniform(-1, 1);
        d->vy[b] = 1e-3 * rng.uniform(-1, 1);
        d->vz[b] = 1e-3 * rng.uniform(-1, 1);
        d->wx[b] = rng.uniform(-1, 1);
        d->wy[b] = rng.uniform(-1, 1);
        d->wz[b] = rng.uniform(-1, 1);
        d->fn[b] = d->fsx[b] = d->fsy[b] = d->fsz[b] = d->mn[b] = d->msx[b] = d->msy[b] = d->msz[b] = d->kappa[b] = 0.0;
    }
    const double r = 3.5e-3, kn = std::numbers::pi * 2 * r * paper.material.youngs_modulus / 4.0;
    const BondConstants<Real> c{Real(7e-3), Real(r),    Real(kn * 0.5), Real(0.4 * kn * 0.5),
                                Real(1e-3), Real(1e-3), Real(1e8),      Real(1e8),
                                Real(1.0),  Real(1.0)};
    Soa *p = d.get();
    for (auto _ : state) {
#pragma GCC ivdep
        for (std::size_t b = 0; b < nb; ++b) {
            const double dx = p->bx[b] - p->ax[b], dy = p->by[b] - p->ay[b], dz = p->bz[b] - p->az[b];
            const double d2 = dx * dx + dy * dy + dz * dz;
            const Vec3<Real> vb{Real(p->vx[b]), Real(p->vy[b]), Real(p->vz[b])},
                wb{Real(p->wx[b]), Real(p->wy[b]), Real(p->wz[b])};
            const PairKinematics<Real> k = [&]() AEDEM_INLINE_LAMBDA {
                if constexpr (std::is_same_v<Real, double>)
                    return pair_kinematics(Vec3d{p->ax[b], p->ay[b], p->az[b]}, Vec3d{p->bx[b], p->by[b], p->bz[b]},
                                           Vec3d{}, vb, Vec3d{}, wb, r, r);
                else
                    return split_kinematics(dx, dy, dz, d2, Vec3<Real>{}, vb, Vec3<Real>{}, wb, r, r);
            }();
            const BondState<double> old{
                p->fn[b], {p->fsx[b], p->fsy[b], p->fsz[b]}, p->mn[b], {p->msx[b], p->msy[b], p->msz[b]}, p->kappa[b]};
            const BondResult<Real, double> res = [&]() AEDEM_INLINE_LAMBDA {
                if constexpr (std::is_same_v<Real, double>)
                    return bond_law(k, c, old, law, dt, k.overlap > 0);
                else
                    return bond_law(k, c, old, law, Real(dt), split_compression(7e-3, d2, k.distance), k.overlap > 0);
            }();
            // the state is not written back: every pass sees the same input (a steady, branch-free workload)
            p->ofx[b] = res.force_on_b.x;
            p->ofy[b] = res.force_on_b.y;
            p->ofz[b] = res.force_on_b.z;
            p->oe[b] = res.energy_before + res.state.fn + res.moment_on_b.x;
        }
        benchmark::DoNotOptimize(p->ofx[0]);
        benchmark::ClobberMemory();
    }
    state.counters["ns_per_bond"] =
        benchmark::Counter(static_cast<double>(nb) * static_cast<double>(state.iterations()),
                           benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(bond_law_l1<double>)->MinTime(1.0);
BENCHMARK(bond_law_l1<float>)->MinTime(1.0);

// The same for the contact law (kinematics with levers, friction, dashpots)
// over 128 touching pairs in L1.
template <class Real> void contact_law_l1(benchmark::State &state) {
    const Scene &paper = paper_material();
    const MaterialParams m = paper.material;
    const double dt = paper.dt;
    constexpr std::size_t nc = 128;
    Random rng(6);
    struct Soa {
        double bx[nc], by[nc], bz[nc], vx[nc], vy[nc], vz[nc], wx[nc], wy[nc], wz[nc], sx[nc], sy[nc], sz[nc];
        double ofx[nc], ofy[nc], ofz[nc], oe[nc];
    };
    auto d = std::make_unique<Soa>();
    for (std::size_t c = 0; c < nc; ++c) {
        d->bx[c] = 7e-3 * (1.0 - 1e-4 * rng.uniform(0, 1));
        d->by[c] = 1e-5 * rng.uniform(-1, 1);
        d->bz[c] = 1e-5 * rng.uniform(-1, 1);
        d->vx[c] = 1e-3 * rng.uniform(-1, 1);
        d->vy[c] = 1e-3 * rng.uniform(-1, 1);
        d->vz[c] = 1e-3 * rng.uniform(-1, 1);
        d->wx[c] = rng.uniform(-1, 1);
        d->wy[c] = rng.uniform(-1, 1);
        d->wz[c] = rng.uniform(-1, 1);
        d->sx[c] = 0.0;
        d->sy[c] = 1e-2 * rng.uniform(-1, 1);
        d->sz[c] = 1e-2 * rng.uniform(-1, 1);
    }
    const double r = 3.5e-3, mass = 2650.0 * 4.0 / 3.0 * std::numbers::pi * r * r * r;
    Soa *p = d.get();
    for (auto _ : state) {
#pragma GCC ivdep
        for (std::size_t c = 0; c < nc; ++c) {
            const double dx = p->bx[c], dy = p->by[c], dz = p->bz[c];
            const Vec3<Real> vb{Real(p->vx[c]), Real(p->vy[c]), Real(p->vz[c])},
                wb{Real(p->wx[c]), Real(p->wy[c]), Real(p->wz[c])};
            const PairKinematics<Real> k = [&]() AEDEM_INLINE_LAMBDA {
                if constexpr (std::is_same_v<Real, double>)
                    return contact_kinematics(Vec3d{}, Vec3d{dx, dy, dz}, Vec3d{}, vb, Vec3d{}, wb, r, r, 2 * r);
                else
                    return split_kinematics(dx, dy, dz, dx * dx + dy * dy + dz * dz, Vec3<Real>{}, vb, Vec3<Real>{}, wb,
                                            r, r, 2 * r);
            }();
            const ContactParams<Real> cp = ContactParams<Real>::pair(
                m, r, r, effective_mass(Real(1 / mass), Real(1 / mass), Real(mass), Real(mass)),
                static_cast<Real>(m.friction));
            const ContactResult<Real, double> res = contact_law(k, cp, Vec3d{p->sx[c], p->sy[c], p->sz[c]}, Real(dt));
            p->ofx[c] = res.force_on_b.x;
            p->ofy[c] = res.force_on_b.y;
            p->ofz[c] = res.force_on_b.z;
            p->oe[c] = res.shear_spring.x + res.shear_spring.y + res.shear_spring.z + (k.lever_b.x * res.force_on_b.y);
        }
        benchmark::DoNotOptimize(p->ofx[0]);
        benchmark::ClobberMemory();
    }
    state.counters["ns_per_contact"] =
        benchmark::Counter(static_cast<double>(nc) * static_cast<double>(state.iterations()),
                           benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(contact_law_l1<double>)->MinTime(1.0);
BENCHMARK(contact_law_l1<float>)->MinTime(1.0);

} // namespace

BENCHMARK_MAIN();
