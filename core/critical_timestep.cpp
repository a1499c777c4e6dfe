#include "core/critical_timestep.hpp"

#include "core/cell_grid.hpp"
#include "core/random.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace aedem {

namespace {

struct Spring {
    std::int64_t a; // -1: a platen
    std::int64_t b;
    Vec3d normal; // from a to b
    double lever_a, lever_b;
    double kn, ks, k_twist, k_bend;
};

struct Dofs {
    std::vector<Vec3d> u, theta;
    explicit Dofs(std::size_t n = 0) : u(n), theta(n) {}
};

// y = M^-1/2 K M^-1/2 z, matrix-free.
void apply_operator(const ParticleStore &p, const std::vector<Spring> &springs, const Dofs &z, Dofs &y) {
    const std::size_t n = p.size();
    Dofs u(n);
    for (std::size_t i = 0; i < n; ++i) {
        u.u[i] = z.u[i] * std::sqrt(p.inv_mass[i]);
        u.theta[i] = z.theta[i] * std::sqrt(p.inv_inertia[i]);
    }
    for (std::size_t i = 0; i < n; ++i)
        y.u[i] = y.theta[i] = Vec3d{};
    for (const Spring &s : springs) {
        const Vec3d la = s.normal * s.lever_a, lb = s.normal * (-s.lever_b);
        Vec3d rel = u.u[s.b] + cross(u.theta[s.b], lb);
        Vec3d phi = u.theta[s.b];
        if (s.a >= 0) {
            rel -= u.u[s.a] + cross(u.theta[s.a], la);
            phi -= u.theta[s.a];
        }
        const double rn = dot(rel, s.normal);
        const Vec3d f = s.normal * (s.kn * rn) + (rel - s.normal * rn) * s.ks;
        const double pn = dot(phi, s.normal);
        const Vec3d m = s.normal * (s.k_twist * pn) + (phi - s.normal * pn) * s.k_bend;
        y.u[s.b] += f;
        y.theta[s.b] += cross(lb, f) + m;
        if (s.a >= 0) {
            y.u[s.a] -= f;
            y.theta[s.a] += cross(la, -f) - m;
        }
    }
    for (std::size_t i = 0; i < n; ++i) {
        y.u[i] *= std::sqrt(p.inv_mass[i]);
        y.theta[i] *= std::sqrt(p.inv_inertia[i]);
    }
}

double dofs_dot(const Dofs &a, const Dofs &b) {
    double s = 0.0;
    for (std::size_t i = 0; i < a.u.size(); ++i)
        s += dot(a.u[i], b.u[i]) + dot(a.theta[i], b.theta[i]);
    return s;
}

double largest_eigenvalue(const ParticleStore &p, const std::vector<Spring> &springs, int &iterations) {
    const std::size_t n = p.size();
    Dofs z(n), y(n);
    Random rng(12345);
    for (std::size_t i = 0; i < n; ++i) {
        z.u[i] = {rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)};
        z.theta[i] = {rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)};
    }
    double lambda = 0.0;
    iterations = 0;
    for (int it = 0; it < 2000; ++it) {
        const double zz = dofs_dot(z, z);
        if (zz <= 0.0)
            return 0.0;
        const double scale = 1.0 / std::sqrt(zz);
        for (std::size_t i = 0; i < n; ++i) {
            z.u[i] *= scale;
            z.theta[i] *= scale;
        }
        apply_operator(p, springs, z, y);
        const double next = dofs_dot(z, y); // Rayleigh quotient
        iterations = it + 1;
        // The Rayleigh quotient approaches the largest eigenvalue from below,
        // which would put dt above the limit. For a symmetric operator and a
        // unit z an eigenvalue lies within |y - theta z| of theta: adding that
        // residual makes the estimate err on the stable side.
        const double residual = std::sqrt(std::max(dofs_dot(y, y) - next * next, 0.0));
        std::swap(z, y);
        if (it > 50 && std::abs(next - lambda) <= 1e-7 * next) {
            lambda = next + residual;
            break;
        }
        lambda = next;
        if (it == 1999)
            lambda = next + residual;
    }
    return lambda;
}

// An unbonded contact, with the rotational springs of the contact add-ons
// (laws/contact_addons.hpp; a bonded pair's contact has none while its bond holds).
Spring pair_spring(const Scene &s, std::int64_t a, std::int64_t b, const Vec3d &normal, double ra, double rb,
                   bool addons = true) {
    const double kn = contact_normal_stiffness(s.material, ra, rb), ks = s.material.ks_over_kn * kn;
    const AddOnStiffness k = addons ? addon_stiffness(s.addons, ks, rolling_radius(ra, rb)) : AddOnStiffness{};
    return Spring{a, b, normal, ra, rb, kn, ks, k.twist, k.bend};
}

} // namespace

TimestepEstimate estimate_critical_timestep(const Scene &s, double gap_ratio) {
    const ParticleStore &p = s.particles;
    std::vector<Spring> springs;
    // Bonded pairs: bond springs plus the contact spring they get once compressed.
    std::vector<std::pair<std::uint32_t, std::uint32_t>> bonded;
    for (std::size_t b = 0; b < s.bonds.size(); ++b) {
        const std::uint32_t i = s.bonds.i[b], j = s.bonds.j[b];
        const Vec3d d = p.position(j) - p.position(i);
        Spring sp = pair_spring(s, i, j, d * (1.0 / norm(d)), p.radius[i], p.radius[j], false);
        sp.kn += s.bonds.kn[b];
        sp.ks += s.bonds.ks[b];
        sp.k_twist = s.bonds.k_twist[b];
        sp.k_bend = s.bonds.k_bend[b];
        springs.push_back(sp);
        bonded.emplace_back(std::min(i, j), std::max(i, j));
    }
    std::sort(bonded.begin(), bonded.end());
    double r_max = 0.0, r_min = 1e300;
    std::size_t lightest = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        r_max = std::max(r_max, p.radius[i]);
        if (p.radius[i] < r_min) {
            r_min = p.radius[i];
            lightest = i;
        }
    }
    if (p.size() > 0) {
        CellGrid grid;
        const double margin = gap_ratio * 2.0 * r_max;
        grid.build(p, 2.0 * r_max + margin);
        PairList pairs;
        grid.find_pairs(p, margin, pairs);
        for (std::size_t k = 0; k < pairs.size(); ++k) {
            const auto key = std::make_pair(pairs.i[k], pairs.j[k]);
            if (std::binary_search(bonded.begin(), bonded.end(), key))
                continue;
            const Vec3d d = p.position(key.second) - p.position(key.first);
            springs.push_back(
                pair_spring(s, key.first, key.second, d * (1.0 / norm(d)), p.radius[key.first], p.radius[key.second]));
        }
        for (const Platen &pl : s.platens) {
            const Vec3d origin = s.platen_position(pl);
            for (std::size_t i = 0; i < p.size(); ++i) {
                const double gap = dot(p.position(i) - origin, pl.normal) - p.radius[i];
                if (gap > gap_ratio * 2.0 * p.radius[i])
                    continue;
                const double kn = wall_normal_stiffness(s.material, p.radius[i]), ks = s.material.ks_over_kn * kn;
                const AddOnStiffness k = addon_stiffness(s.addons, ks, p.radius[i]);
                springs.push_back(Spring{-1, static_cast<std::int64_t>(i), pl.normal, p.radius[i], p.radius[i], kn, ks,
                                         k.twist, k.bend});
            }
        }
    }
    TimestepEstimate e;
    e.springs = springs.size();
    double lambda = largest_eigenvalue(p, springs, e.iterations);
    // Floor: the lightest free particle touching a twin, so that a scene with
    // no contacts yet (a sphere falling onto a platen) still gets a limit.
    if (p.size() > 0) {
        ParticleStore twin;
        twin.resize(2);
        for (std::size_t k = 0; k < 2; ++k) {
            twin.radius[k] = p.radius[lightest];
            twin.mass[k] = p.mass[lightest];
            twin.inv_mass[k] = 1.0 / p.mass[lightest];
            twin.inv_inertia[k] = 1.0 / (0.4 * p.mass[lightest] * r_min * r_min);
        }
        twin.x[1] = 2.0 * r_min;
        std::vector<Spring> one{pair_spring(s, 0, 1, Vec3d{1, 0, 0}, r_min, r_min)};
        int it = 0;
        lambda = std::max(lambda, largest_eigenvalue(twin, one, it));
    }
    const double zeta = s.material.damping_ratio;
    e.damping_factor = std::sqrt(1.0 + zeta * zeta) - zeta;
    e.omega_max = std::sqrt(std::max(lambda, 0.0));
    e.dt_critical = e.omega_max > 0.0 ? 2.0 / e.omega_max * e.damping_factor : 1e300;
    return e;
}

} // namespace aedem
