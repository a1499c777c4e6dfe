#include "core/specimen_generator.hpp"

#include "core/cell_grid.hpp"
#include "core/random.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace aedem {

namespace {

constexpr double pi = std::numbers::pi;

double component(const Vec3d &v, int a) {
    return a == 0 ? v.x : a == 1 ? v.y : v.z;
}

double sphere_volume_sum(const std::vector<double> &radius, double scale) {
    double v = 0.0;
    for (double r : radius)
        v += 4.0 / 3.0 * pi * std::pow(r * scale, 3);
    return v;
}

// Harmonic overlap energy E = 1/2 sum overlap^2 (pairs and box faces) and its
// forces, over a Verlet list built with a skin.
struct OverlapSystem {
    ParticleStore &p;
    Vec3d box;
    SpecimenShape shape;
    double skin;
    CellGrid grid;
    PairList pairs;
    std::vector<Vec3d> at_build;

    void rebuild() {
        double r_max = 0.0;
        for (double r : p.radius)
            r_max = std::max(r_max, r);
        grid.build(p, 2.0 * r_max + skin);
        grid.find_pairs(p, skin, pairs);
        at_build.resize(p.size());
        for (std::size_t i = 0; i < p.size(); ++i)
            at_build[i] = p.position(i);
    }
    void maybe_rebuild() {
        double worst = 0.0;
        for (std::size_t i = 0; i < p.size(); ++i)
            worst = std::max(worst, norm2(p.position(i) - at_build[i]));
        if (4.0 * worst > 0.25 * skin * skin)
            rebuild(); // moved more than skin/2... conservatively skin/4 each
    }
    double forces_fresh() {
        rebuild();
        return forces();
    }
    // Fills p.f{x,y,z}; returns the largest overlap.
    double forces() {
        std::fill(p.fx.begin(), p.fx.end(), 0.0);
        std::fill(p.fy.begin(), p.fy.end(), 0.0);
        std::fill(p.fz.begin(), p.fz.end(), 0.0);
        double worst = 0.0;
        for (std::size_t k = 0; k < pairs.size(); ++k) {
            const std::uint32_t a = pairs.i[k], b = pairs.j[k];
            const Vec3d d = p.position(b) - p.position(a);
            const double dist = norm(d);
            const double overlap = p.radius[a] + p.radius[b] - dist;
            if (overlap <= 0.0 || dist <= 0.0)
                continue;
            worst = std::max(worst, overlap);
            const Vec3d f = d * (overlap / dist);
            p.add_force(b, f);
            p.add_force(a, -f);
        }
        const double lim[3] = {box.x, box.y, box.z};
        const bool cylinder = shape.kind == SpecimenShape::Kind::cylinder;
        for (std::size_t i = 0; i < p.size(); ++i) {
            const double c[3] = {p.x[i], p.y[i], p.z[i]};
            AlignedVector<double> *f[3] = {&p.fx, &p.fy, &p.fz};
            const double r = p.radius[i];
            for (int d = 0; d < 3; ++d) { // a cylinder's box faces too: its ends, and flats where the box cuts it
                const double lo = r - c[d], hi = c[d] + r - lim[d];
                if (lo > 0.0) {
                    (*f[d])[i] += lo;
                    worst = std::max(worst, lo);
                }
                if (hi > 0.0) {
                    (*f[d])[i] -= hi;
                    worst = std::max(worst, hi);
                }
            }
            if (!cylinder)
                continue;
            Vec3d n;
            const double out = shape.outside(box, p.position(i), r, n);
            if (out > 0.0) {
                p.add_force(i, n * -out);
                worst = std::max(worst, out);
            }
        }
        return worst;
    }
};

} // namespace

double SpecimenShape::diameter(const Vec3d &box) const {
    return axis == 0 ? box.y : box.x;
}

double SpecimenShape::volume(const Vec3d &box) const {
    if (kind == Kind::box)
        return box.x * box.y * box.z;
    const double big_r = 0.5 * diameter(box), length = component(box, axis);
    // the cross-section cut by the box across the axis (a flattened disc: two circular segments off)
    const double half = 0.5 * (axis == 2 ? box.y : box.z); // the box's half-width across the axis and the diameter
    if (half >= big_r)
        return std::numbers::pi * big_r * big_r * length;
    const double segment = big_r * big_r * std::acos(half / big_r) - half * std::sqrt(big_r * big_r - half * half);
    return (std::numbers::pi * big_r * big_r - 2.0 * segment) * length;
}

double SpecimenShape::outside(const Vec3d &box, const Vec3d &c, double r, Vec3d &normal) const {
    if (kind == Kind::box) { // the nearest face
        double worst = -1e300;
        for (int a = 0; a < 3; ++a) {
            const double lo = r - component(c, a), hi = component(c, a) + r - component(box, a);
            Vec3d e{a == 0 ? 1.0 : 0.0, a == 1 ? 1.0 : 0.0, a == 2 ? 1.0 : 0.0};
            if (lo > worst) {
                worst = lo;
                normal = e * -1.0;
            }
            if (hi > worst) {
                worst = hi;
                normal = e;
            }
        }
        return worst;
    }
    const Vec3d centre = box * 0.5;
    Vec3d radial = c - centre;
    if (axis == 0)
        radial.x = 0.0;
    else if (axis == 1)
        radial.y = 0.0;
    else
        radial.z = 0.0;
    const double rho = norm(radial), big_r = 0.5 * diameter(box);
    normal = rho > 0.0 ? radial * (1.0 / rho) : Vec3d{axis == 0 ? 0.0 : 1.0, axis == 0 ? 1.0 : 0.0, 0.0};
    return rho + r - big_r;
}

namespace {

// FIRE minimisation (Bitzek et al. 2006) of the overlap energy, unit masses
// and stiffness. Stops when the largest overlap or the largest net force is
// below `tol`, or the largest net force below 1e-3 tol (the packing is either
// overlap-free or jammed in equilibrium).
int fire_relax(OverlapSystem &sys, double tol, int max_iterations, double &worst_overlap) {
    ParticleStore &p = sys.p;
    const std::size_t n = p.size();
    for (auto *a : {&p.vx, &p.vy, &p.vz})
        std::fill(a->begin(), a->end(), 0.0);
    double dt = 0.05, alpha = 0.1;
    const double dt_max = 0.2;
    int positive = 0, it = 0;
    sys.rebuild();
    worst_overlap = sys.forces();
    for (; it < max_iterations; ++it) {
        double fmax2 = 0.0, power = 0.0, v2 = 0.0, f2 = 0.0;
        for (std::size_t i = 0; i < n; ++i) {
            const Vec3d f{p.fx[i], p.fy[i], p.fz[i]}, v = p.velocity(i);
            fmax2 = std::max(fmax2, norm2(f));
            power += dot(f, v);
            v2 += norm2(v);
            f2 += norm2(f);
        }
        // Overlap-free, or jammed: net forces far below the overlaps they balance.
        if (worst_overlap < tol || std::sqrt(fmax2) < 1e-3 * tol)
            break;
        const double mix = f2 > 0.0 ? alpha * std::sqrt(v2 / f2) : 0.0;
        if (power > 0.0) {
            for (std::size_t i = 0; i < n; ++i) {
                p.vx[i] = (1.0 - alpha) * p.vx[i] + mix * p.fx[i];
                p.vy[i] = (1.0 - alpha) * p.vy[i] + mix * p.fy[i];
                p.vz[i] = (1.0 - alpha) * p.vz[i] + mix * p.fz[i];
            }
            if (++positive > 5) {
                dt = std::min(dt * 1.1, dt_max);
                alpha *= 0.99;
            }
        } else {
            positive = 0;
            dt *= 0.5;
            alpha = 0.1;
            for (auto *a : {&p.vx, &p.vy, &p.vz})
                std::fill(a->begin(), a->end(), 0.0);
        }
        // semi-implicit Euler step with unit mass
        for (std::size_t i = 0; i < n; ++i) {
            p.vx[i] += dt * p.fx[i];
            p.vy[i] += dt * p.fy[i];
            p.vz[i] += dt * p.fz[i];
            p.x[i] += dt * p.vx[i];
            p.y[i] += dt * p.vy[i];
            p.z[i] += dt * p.vz[i];
        }
        sys.maybe_rebuild();
        worst_overlap = sys.forces();
    }
    return it;
}

} // namespace

std::vector<double> draw_diameters(const GeneratorSettings &s, std::uint64_t seed) {
    Random rng(seed);
    const double lo = s.diameter_min_ratio * s.diameter_mean, hi = s.diameter_max_ratio * s.diameter_mean;
    const double sd = s.diameter_sd_ratio * s.diameter_mean;
    std::vector<double> d;
    auto draw = [&] {
        for (;;) {
            const double v = sd > 0.0 ? rng.normal(s.diameter_mean, sd) : s.diameter_mean;
            if (v >= lo && v <= hi)
                return v;
        }
    };
    if (s.solid_fraction > 0.0) {
        const double target = s.solid_fraction * s.shape.volume(s.box);
        double vol = 0.0;
        while (vol < target) {
            d.push_back(draw());
            vol += pi / 6.0 * std::pow(d.back(), 3);
        }
    } else {
        for (std::int64_t k = 0; k < s.count; ++k)
            d.push_back(draw());
    }
    return d;
}

GeneratedSpecimen generate_specimen(const GeneratorSettings &s) {
    const auto start = std::chrono::steady_clock::now();
    const std::vector<double> diameters = draw_diameters(s, s.seed);
    const std::size_t n = diameters.size();
    ParticleStore p;
    p.resize(n);
    Random rng(s.seed ^ 0x5bd1e995ULL);
    for (std::size_t i = 0; i < n; ++i)
        p.radius[i] = 0.5 * diameters[i];
    const std::vector<double> full_radius(p.radius.begin(), p.radius.end());
    const double full_fraction = sphere_volume_sum(full_radius, 1.0) / s.shape.volume(s.box);
    if (full_fraction > 0.74)
        throw std::invalid_argument(std::string("the spheres fill more than 74% of the ") +
                                    (s.shape.kind == SpecimenShape::Kind::box ? "box" : "cylinder") +
                                    ": no packing exists");
    // Start dilute (solid fraction 0.2) at random places, grow to full size.
    double scale = std::min(1.0, std::cbrt(0.2 / full_fraction));
    for (std::size_t i = 0; i < n; ++i) {
        const double r = full_radius[i] * scale;
        Vec3d normal;
        for (int tries = 0; tries < 1000; ++tries) { // a cylinder: inside it, by rejection
            p.x[i] = rng.uniform(r, s.box.x - r);
            p.y[i] = rng.uniform(r, s.box.y - r);
            p.z[i] = rng.uniform(r, s.box.z - r);
            if (s.shape.outside(s.box, p.position(i), r, normal) <= 0.0)
                break;
        }
    }
    GeneratorReport rep;
    const double tol = s.overlap_tolerance * s.diameter_mean;
    OverlapSystem sys{p, s.box, s.shape, 0.2 * s.diameter_mean, {}, {}, {}};
    // Grow in a few stages (a fast quench from random positions at full size
    // leaves large overlaps to resolve at once), then relax at full size.
    int iterations = 0;
    double worst = 0.0;
    const int stages = 8;
    const int stage_budget = std::max(1, s.max_sweeps / (4 * stages));
    for (int stage = 1; stage <= stages; ++stage) {
        const double f = scale + (1.0 - scale) * stage / stages;
        for (std::size_t i = 0; i < n; ++i)
            p.radius[i] = full_radius[i] * f;
        const int budget = stage == stages ? std::max(1, s.max_sweeps - iterations) : stage_budget;
        iterations += fire_relax(sys, stage == stages ? tol : 1e-3 * s.diameter_mean, budget, worst);
    }
    rep.largest_overlap_relaxed = worst / s.diameter_mean;
    // Jammed with overlaps: find, by bisection on a common radius factor, the
    // largest spheres that still relax free of overlaps. That packing is at
    // the jamming point: its contacts close within the tolerance and it
    // touches the box faces all over (flat faces for the platens), where a
    // plain shrink of the jammed packing would open gaps of the overlap size.
    // Small overlaps (<= 1e-3 of the diameter) are removed by the final shrink
    // alone; larger ones would open visible gaps, so they go to the bisection.
    if (worst > 1e-3 * s.diameter_mean) {
        double hi = 1.0, lo = std::max(0.5, 1.0 - 3.0 * worst / s.diameter_mean);
        std::vector<double> keep_x, keep_y, keep_z;
        bool have_lo = false;
        const auto relax_at = [&](double f) {
            for (std::size_t i = 0; i < n; ++i)
                p.radius[i] = full_radius[i] * f;
            iterations += fire_relax(sys, tol, std::max(1, s.max_sweeps / 4), worst);
            return worst < tol;
        };
        for (int attempt = 0; attempt < 6 && !have_lo; ++attempt) {
            if (relax_at(lo))
                have_lo = true;
            else {
                hi = lo;
                lo = std::max(0.5, 1.0 - 2.0 * (1.0 - lo));
            }
        }
        if (have_lo) {
            keep_x.assign(p.x.begin(), p.x.end());
            keep_y.assign(p.y.begin(), p.y.end());
            keep_z.assign(p.z.begin(), p.z.end());
            for (int it = 0; it < 12 && hi - lo > 2e-5; ++it) {
                const double mid = 0.5 * (lo + hi);
                if (relax_at(mid)) {
                    lo = mid;
                    keep_x.assign(p.x.begin(), p.x.end());
                    keep_y.assign(p.y.begin(), p.y.end());
                    keep_z.assign(p.z.begin(), p.z.end());
                } else {
                    hi = mid;
                    std::copy(keep_x.begin(), keep_x.end(), p.x.begin());
                    std::copy(keep_y.begin(), keep_y.end(), p.y.begin());
                    std::copy(keep_z.begin(), keep_z.end(), p.z.begin());
                }
            }
            for (std::size_t i = 0; i < n; ++i)
                p.radius[i] = full_radius[i] * lo;
            std::copy(keep_x.begin(), keep_x.end(), p.x.begin());
            std::copy(keep_y.begin(), keep_y.end(), p.y.begin());
            std::copy(keep_z.begin(), keep_z.end(), p.z.begin());
            worst = sys.forces_fresh();
        }
    }
    rep.sweeps = iterations;

    // The contacts of the relaxed packing (within the bonding tolerance):
    // these pairs are the ones the paper bonds.
    GeneratedSpecimen out;
    double r_max = 0.0;
    for (double r : p.radius)
        r_max = std::max(r_max, r);
    const double margin = s.contact_gap_ratio * 2.0 * r_max;
    sys.grid.build(p, 2.0 * r_max + margin);
    sys.grid.find_pairs(p, margin, sys.pairs);
    double shrink = 1.0;
    for (std::size_t k = 0; k < sys.pairs.size(); ++k) {
        const std::uint32_t a = sys.pairs.i[k], b = sys.pairs.j[k];
        const double dist = norm(p.position(b) - p.position(a));
        const double reach = p.radius[a] + p.radius[b];
        shrink = std::min(shrink, dist / reach);
        if (dist - reach <= s.contact_gap_ratio * reach)
            out.contacts.emplace_back(a, b);
    }
    // Shrink every radius by the same factor so that nothing overlaps: the
    // bonds are then made at rest and the specimen holds no locked-in stress.
    const double lim[3] = {s.box.x, s.box.y, s.box.z};
    const bool cylinder = s.shape.kind == SpecimenShape::Kind::cylinder;
    for (std::size_t i = 0; i < n; ++i) {
        const double c[3] = {p.x[i], p.y[i], p.z[i]};
        for (int d = 0; d < 3; ++d)
            shrink = std::min({shrink, c[d] / p.radius[i], (lim[d] - c[d]) / p.radius[i]});
        if (cylinder) { // the curved wall: rho + shrink r <= R
            Vec3d normal;
            const double rho_minus_big_r = s.shape.outside(s.box, p.position(i), 0.0, normal);
            shrink = std::min(shrink, -rho_minus_big_r / p.radius[i]);
        }
    }
    shrink *= 1.0 - 1e-12; // round-off margin

    out.x.assign(p.x.begin(), p.x.end());
    out.y.assign(p.y.begin(), p.y.end());
    out.z.assign(p.z.begin(), p.z.end());
    out.radius.resize(n);
    for (std::size_t i = 0; i < n; ++i)
        out.radius[i] = p.radius[i] * shrink;
    rep.shrink_factor = n ? out.radius[0] / full_radius[0] : 1.0;
    rep.count = n;
    rep.solid_fraction = sphere_volume_sum(out.radius, 1.0) / s.shape.volume(s.box);
    rep.porosity = 1.0 - rep.solid_fraction;
    double final_worst = 0.0;
    for (std::size_t k = 0; k < sys.pairs.size(); ++k) {
        const std::uint32_t a = sys.pairs.i[k], b = sys.pairs.j[k];
        const double dist = norm(p.position(b) - p.position(a));
        final_worst = std::max(final_worst, out.radius[a] + out.radius[b] - dist);
    }
    rep.largest_overlap = final_worst;
    rep.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    out.report = rep;
    return out;
}

} // namespace aedem
