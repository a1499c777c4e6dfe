#include "sim/measurements.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace aedem {

namespace {
double strain_of(const Scene &s, const LoadFrame &f, const Vec3d &bottom_pos, const Vec3d &top_pos) {
    const Platen &bottom = s.platens[static_cast<std::size_t>(f.bottom)];
    return (f.initial_height - dot(top_pos - bottom_pos, bottom.normal)) / f.initial_height;
}
} // namespace

double platen_strain(const Scene &s, const LoadFrame &f) {
    if (!f.valid())
        return 0.0;
    if (f.tension)
        return f.grip_velocity * s.time / f.initial_height;
    const Platen &bottom = s.platens[static_cast<std::size_t>(f.bottom)];
    const Platen &top = s.platens[static_cast<std::size_t>(f.top)];
    return strain_of(s, f, s.platen_position(bottom), s.platen_position(top));
}

double platen_strain_before_step(const Scene &s, const LoadFrame &f) {
    if (!f.valid())
        return 0.0;
    if (f.tension)
        return f.grip_velocity * (s.time - s.dt) / f.initial_height;
    const Platen &bottom = s.platens[static_cast<std::size_t>(f.bottom)];
    const Platen &top = s.platens[static_cast<std::size_t>(f.top)];
    return strain_of(s, f, s.platen_position(bottom) - bottom.velocity * s.dt,
                     s.platen_position(top) - top.velocity * s.dt);
}

namespace {
int platen_of(const LoadFrame &f, int wall) {
    return wall < 4 ? f.sides[static_cast<std::size_t>(wall)] : wall == 4 ? f.bottom : f.top;
}
} // namespace

double wall_separation(const Scene &s, int lo, int hi) {
    const Platen &a = s.platens[static_cast<std::size_t>(lo)], &b = s.platens[static_cast<std::size_t>(hi)];
    return dot(s.platen_position(b) - s.platen_position(a), a.normal);
}

double wall_area(const Scene &s, const LoadFrame &f, int wall) {
    const double lx = wall_separation(s, f.sides[0], f.sides[1]), ly = wall_separation(s, f.sides[2], f.sides[3]);
    const double lz = wall_separation(s, f.bottom, f.top);
    return wall < 2 ? ly * lz : wall < 4 ? lx * lz : lx * ly;
}

double wall_stress(const Scene &s, const LoadFrame &f, int wall) {
    const Platen &p = s.platens[static_cast<std::size_t>(platen_of(f, wall))];
    return dot(p.force_on_particles, p.normal) / wall_area(s, f, wall);
}

Platen &wall_platen(Scene &s, const LoadFrame &f, int wall) {
    return s.platens[static_cast<std::size_t>(platen_of(f, wall))];
}

double platen_stress(const Scene &s, const LoadFrame &f, int k) {
    if (!f.valid() || k < 0)
        return 0.0;
    const Platen &p = s.platens[static_cast<std::size_t>(k)];
    return dot(p.force_on_particles, p.normal) / f.area;
}

Observables measure(const Scene &s, const LoadFrame &f, double kinetic_energy, std::int64_t step) {
    Observables o;
    o.step = step;
    o.time = static_cast<double>(step) * s.dt;
    o.strain = platen_strain_before_step(s, f);
    if (f.tension) {
        // the specimen pulls the top grip down and the bottom grip up
        const ParticleStore &p = s.particles;
        double top = 0.0, bottom = 0.0;
        for (std::size_t i = 0; i < p.size(); ++i) {
            if (p.motion[i] == static_cast<std::uint8_t>(Motion::driven))
                top -= p.fz[i];
            else if (p.motion[i] == static_cast<std::uint8_t>(Motion::fixed))
                bottom += p.fz[i];
        }
        o.stress_top = top / f.area;
        o.stress_bottom = bottom / f.area;
    } else {
        o.stress_top = platen_stress(s, f, f.top);
        o.stress_bottom = platen_stress(s, f, f.bottom);
    }
    o.bonds_broken = static_cast<double>(s.breaks.size());
    o.bond_strain_energy = s.totals.bond_strain_energy;
    o.contact_strain_energy = s.totals.contact_strain_energy;
    o.kinetic_energy = kinetic_energy;
    for (const Platen &p : s.platens)
        o.platen_work += p.work;
    o.bond_count = static_cast<double>(s.bonds.size());
    o.contact_count = static_cast<double>(s.contacts.size());
    if (f.confined()) {
        o.confining_stress_x = 0.5 * (wall_stress(s, f, 0) + wall_stress(s, f, 1));
        o.confining_stress_y = 0.5 * (wall_stress(s, f, 2) + wall_stress(s, f, 3));
    }
    if (f.gauges.valid()) {
        const std::array<double, 3> e = gauge_strains(f.gauges, s.particles);
        const std::array<double, 2> lateral = lateral_strains(f.gauges, e);
        o.gauge_axial_strain = e[static_cast<std::size_t>(f.gauges.axis)];
        o.lateral_strain_x = lateral[0];
        o.lateral_strain_y = lateral[1];
        o.volumetric_strain = e[0] + e[1] + e[2];
    } else {
        o.gauge_axial_strain = o.lateral_strain_x = o.lateral_strain_y = o.volumetric_strain =
            std::numeric_limits<double>::quiet_NaN();
    }
    return o;
}

double linear_stage_slope(const std::vector<double> &x, const std::vector<double> &y,
                          const std::vector<double> &stress) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const std::size_t n_all = std::min({x.size(), y.size(), stress.size()});
    if (n_all == 0)
        return nan;
    const std::size_t peak = static_cast<std::size_t>(
        std::max_element(stress.begin(), stress.begin() + static_cast<std::ptrdiff_t>(n_all)) - stress.begin());
    double sx = 0, sy = 0, sxx = 0, sxy = 0, n = 0;
    for (std::size_t k = 0; k < peak; ++k) {
        if (stress[k] < 0.1 * stress[peak] || stress[k] > 0.5 * stress[peak])
            continue;
        if (!std::isfinite(x[k]) || !std::isfinite(y[k]))
            continue;
        sx += x[k];
        sy += y[k];
        sxx += x[k] * x[k];
        sxy += x[k] * y[k];
        n += 1;
    }
    const double d = n * sxx - sx * sx;
    return n >= 2 && d > 0 ? (n * sxy - sx * sy) / d : nan;
}

double elastic_modulus(const std::vector<double> &strain, const std::vector<double> &stress) {
    const double e = linear_stage_slope(strain, stress, stress);
    return e > 0.0 ? e : std::numeric_limits<double>::quiet_NaN();
}

PeakReading read_peak(const std::vector<double> &time, const std::vector<double> &strain,
                      const std::vector<double> &stress, std::size_t from) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    PeakReading p;
    const std::size_t n = std::min({time.size(), strain.size(), stress.size()});
    p.stress = p.strain = p.time = p.drop = nan;
    std::size_t peak = n;
    for (std::size_t k = from; k < n; ++k)
        if (std::isfinite(stress[k]) && (peak == n || stress[k] > stress[peak]))
            peak = k;
    if (peak == n)
        return p;
    p.sample = peak;
    p.stress = stress[peak];
    p.time = time[peak];
    double lowest = stress[peak];
    for (std::size_t k = peak + 1; k < n; ++k)
        if (std::isfinite(stress[k]))
            lowest = std::min(lowest, stress[k]);
    p.drop = p.stress > 0.0 ? (p.stress - lowest) / p.stress : nan;
    const double t0 = time[from], t1 = time[n - 1];
    p.reached = p.stress > 0.0 && time[peak] < t1 - peak_tail_fraction * (t1 - t0) && p.drop >= peak_drop_fraction;
    p.strain = strain[peak];
    return p;
}

GaugeReadings read_gauges(const std::vector<double> &strain, const std::vector<double> &stress,
                          const std::vector<double> &axial_gauge, const std::vector<double> &lateral,
                          const std::vector<double> &volumetric, bool tension) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    GaugeReadings g{nan, nan, nan, nan};
    if (axial_gauge.empty() || stress.empty())
        return g;
    g.poisson_ratio = -linear_stage_slope(axial_gauge, lateral, stress);
    g.modulus = (tension ? -1.0 : 1.0) * linear_stage_slope(axial_gauge, stress, stress);
    if (tension)
        return g;
    const std::size_t n = std::min({strain.size(), stress.size(), volumetric.size()});
    if (n == 0)
        return g;
    const std::size_t peak = static_cast<std::size_t>(
        std::max_element(stress.begin(), stress.begin() + static_cast<std::ptrdiff_t>(n)) - stress.begin());
    std::size_t top = 0;
    for (std::size_t k = 1; k <= peak; ++k)
        if (std::isfinite(volumetric[k]) && volumetric[k] > volumetric[top])
            top = k;
    // a reversal, not the round-off of a curve still climbing at the peak
    if (top < peak && volumetric[peak] < volumetric[top] - 0.01 * std::abs(volumetric[top])) {
        g.dilatancy_strain = strain[top];
        g.dilatancy_stress = stress[top];
    }
    return g;
}

Momentum total_momentum(const ParticleStore &p) {
    Momentum m;
    for (std::size_t i = 0; i < p.size(); ++i) {
        const Vec3d lin = p.velocity(i) * p.mass[i];
        m.linear += lin;
        m.angular += cross(p.position(i), lin) + p.spin(i) * p.inertia(i);
    }
    return m;
}

} // namespace aedem
