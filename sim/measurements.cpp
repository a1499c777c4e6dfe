#include "sim/measurements.hpp"

#include <algorithm>

namespace aedem {

namespace {
double strain_of(const Scene &s, const LoadFrame &f, const Vec3d &bottom_pos, const Vec3d &top_pos) {
    const Platen &bottom = s.platens[static_cast<std::size_t>(f.bottom)];
    return (f.initial_height - dot(top_pos - bottom_pos, bottom.normal)) / f.initial_height;
}
} // namespace

double platen_strain(const Scene &s, const LoadFrame &f) {
    if (!f.valid()) return 0.0;
    const Platen &bottom = s.platens[static_cast<std::size_t>(f.bottom)];
    const Platen &top = s.platens[static_cast<std::size_t>(f.top)];
    return strain_of(s, f, s.platen_position(bottom), s.platen_position(top));
}

double platen_strain_before_step(const Scene &s, const LoadFrame &f) {
    if (!f.valid()) return 0.0;
    const Platen &bottom = s.platens[static_cast<std::size_t>(f.bottom)];
    const Platen &top = s.platens[static_cast<std::size_t>(f.top)];
    return strain_of(s, f, s.platen_position(bottom) - bottom.velocity * s.dt, s.platen_position(top) - top.velocity * s.dt);
}

double platen_stress(const Scene &s, const LoadFrame &f, int k) {
    if (!f.valid() || k < 0) return 0.0;
    const Platen &p = s.platens[static_cast<std::size_t>(k)];
    return dot(p.force_on_particles, p.normal) / f.area;
}

Observables measure(const Scene &s, const LoadFrame &f, double kinetic_energy, std::int64_t step) {
    Observables o;
    o.step = step;
    o.time = static_cast<double>(step) * s.dt;
    o.strain = platen_strain_before_step(s, f);
    o.stress_top = platen_stress(s, f, f.top);
    o.stress_bottom = platen_stress(s, f, f.bottom);
    o.bonds_broken = static_cast<double>(s.breaks.size());
    o.bond_strain_energy = s.totals.bond_strain_energy;
    o.contact_strain_energy = s.totals.contact_strain_energy;
    o.kinetic_energy = kinetic_energy;
    for (const Platen &p : s.platens) o.platen_work += p.work;
    o.bond_count = static_cast<double>(s.bonds.size());
    o.contact_count = static_cast<double>(s.contacts.size());
    return o;
}

double elastic_modulus(const std::vector<double> &strain, const std::vector<double> &stress) {
    if (stress.empty()) return 0.0;
    const std::size_t peak = static_cast<std::size_t>(std::max_element(stress.begin(), stress.end()) - stress.begin());
    double sx = 0, sy = 0, sxx = 0, sxy = 0, n = 0;
    for (std::size_t k = 0; k < peak; ++k) {
        if (stress[k] < 0.1 * stress[peak] || stress[k] > 0.5 * stress[peak]) continue;
        sx += strain[k]; sy += stress[k]; sxx += strain[k] * strain[k]; sxy += strain[k] * stress[k]; n += 1;
    }
    const double d = n * sxx - sx * sx;
    return n >= 2 && d > 0 ? (n * sxy - sx * sy) / d : 0.0;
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
