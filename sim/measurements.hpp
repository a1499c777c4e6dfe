#pragma once
// Macroscopic measurements of a loading test (model.md §5): strain from the platen
// approach, axial stress from each platen's force over the initial area.
#include "core/scene.hpp"
#include "sim/strain_gauges.hpp"

#include <array>
#include <vector>

namespace aedem {

struct LoadFrame {
    int top = -1, bottom = -1;                // platen indices, -1 if absent
    double initial_height = 0.0;              // H0 (m)
    double area = 0.0;                        // loaded area (m^2)
    StrainGauges gauges;                      // on the specimen (not valid(): no gauge strains)
    std::array<int, 4> sides{-1, -1, -1, -1}; // a confined test's side walls x-, x+, y-, y+ (platen indices)
    // direct tension: no platens; the specimen's driven particles (the top grip, pulled up at grip_velocity)
    // and fixed ones (the bottom grip); strain is the elongation and stress the tension, both positive
    bool tension = false;
    double grip_velocity = 0.0;
    bool valid() const { return (tension || (top >= 0 && bottom >= 0)) && initial_height > 0.0 && area > 0.0; }
    bool confined() const { return valid() && sides[0] >= 0; }
};

struct Observables {
    std::int64_t step = 0;
    double time = 0.0;
    double strain = 0.0;                // platen approach / H0 (direct tension: the grips' separation's growth / H0)
    double stress_top = 0.0;            // Pa, compression positive (direct tension: the grip's tension, positive)
    double stress_bottom = 0.0;         // Pa, compression positive (direct tension: as the top)
    double bonds_broken = 0.0;          // cumulative count
    double bond_strain_energy = 0.0;    // J (paper eq. 3, intact bonds)
    double contact_strain_energy = 0.0; // J
    double kinetic_energy = 0.0;        // J, translational + rotational
    double platen_work = 0.0;           // J, work done by the platens on the particles
    double bond_count = 0.0;
    double contact_count = 0.0;
    // the specimen's own gauges (compression positive; NaN without valid gauges)
    double gauge_axial_strain = 0.0, lateral_strain_x = 0.0, lateral_strain_y = 0.0;
    double volumetric_strain = 0.0; // the three gauge strains summed
    // a confined test: the side walls' mean stress per axis (Pa, compression positive) and the stage
    double confining_stress_x = 0.0, confining_stress_y = 0.0;
    double stage = 1.0;   // 0 hydrostatic, 1 axial loading
    double cycle = 0.0;   // loading protocol: 0 first loading, n the n-th reload
    double loading = 1.0; // +1 loading, -1 unloading
    // The energy budget (cumulative J; filled by the run driver when it keeps one):
    double viscous_loss = 0.0;                    // dashpots
    double friction_loss = 0.0;                   // Coulomb slip
    std::array<double, addon_count> addon_loss{}; // each contact add-on's (laws/contact_addons.hpp)
    double damage_loss = 0.0;                     // damage growth of intact bonds
    double broken_bond_energy = 0.0;              // strain energy of the bonds when they broke
    // energy in (initial + platens + gravity) - kinetic - stored - losses - broken_bond_energy
    double energy_residual = 0.0;
};

double platen_strain(const Scene &scene, const LoadFrame &frame);
// The strain one step earlier: that of the force evaluation a step has just done.
double platen_strain_before_step(const Scene &scene, const LoadFrame &frame);
// Compressive stress the particles put on platen k (force along its inward normal / area).
double platen_stress(const Scene &scene, const LoadFrame &frame, int platen);

// A confined test's walls: 0 to 3 the sides x-, x+, y-, y+, 4 the bottom and 5 the top platen.
// Distance between two walls (platen indices lo, hi) along lo's inward normal.
double wall_separation(const Scene &scene, int lo, int hi);
// The face's current area (the other two pairs' separations, m^2).
double wall_area(const Scene &scene, const LoadFrame &frame, int wall);
// Compressive stress the particles put on the wall over its current area (Pa).
double wall_stress(const Scene &scene, const LoadFrame &frame, int wall);
Platen &wall_platen(Scene &scene, const LoadFrame &frame, int wall);

// The state of the force evaluation of step `step` (which a kernel step has
// just done; the scene's clock has moved on by one step since).
Observables measure(const Scene &scene, const LoadFrame &frame, double kinetic_energy, std::int64_t step);

// Least-squares slope of y against x over the linear stage: the samples
// before the stress peak whose stress lies between 10 % and 50 % of the peak
// (non-finite pairs left out). NaN if fewer than two samples qualify.
double linear_stage_slope(const std::vector<double> &x, const std::vector<double> &y,
                          const std::vector<double> &stress);

// Elastic modulus of the linear stage: the slope of stress against strain.
// NaN if fewer than two samples qualify or the slope is not positive: what
// cannot be measured is never a 0 that reads like a value.
double elastic_modulus(const std::vector<double> &strain, const std::vector<double> &stress);

// The largest stress of a run and whether the specimen failed there. A peak is
// reached when it lies before the last `peak_tail_fraction` of the run's time
// and the stress falls by at least `peak_drop_fraction` of it afterwards; a
// peak not reached is the largest stress sampled so far and its strain: lower
// bounds of the strength and the peak strain, to be reported as such.
inline constexpr double peak_tail_fraction = 0.1, peak_drop_fraction = 0.05;
struct PeakReading {
    double stress = 0.0, strain = 0.0, time = 0.0; // the largest stress sampled (Pa), its strain and time
    std::size_t sample = 0;
    bool reached = false;
    double drop = 0.0; // (peak - lowest stress after it) / peak
};
// Samples [from, n) of equally long series; NaN stress everywhere without samples.
PeakReading read_peak(const std::vector<double> &time, const std::vector<double> &strain,
                      const std::vector<double> &stress, std::size_t from = 0);

// The elastic constants and the dilatancy onset from the specimen's interior
// gauges (sim/strain_gauges.hpp; compression positive).
struct GaugeReadings {
    double poisson_ratio = 0.0; // -d(lateral strain) / d(axial gauge strain) over the linear stage
    double modulus = 0.0;       // d(stress) / d(axial gauge strain) over the linear stage (Pa)
    // The onset of dilatancy: where the volumetric strain stops growing (compaction turns to dilation)
    // before the stress peak, the crack damage threshold of Martin & Chandler (1994). NaN when the
    // volumetric strain still grows at the peak.
    double dilatancy_strain = 0.0, dilatancy_stress = 0.0;
};
// NaN everywhere for empty gauge series; lateral: the mean of the two lateral gauges. `tension`: the
// stress is a tension (positive), so the modulus is -d(stress)/d(axial gauge strain) and a
// dilatancy onset has no meaning (NaN).
GaugeReadings read_gauges(const std::vector<double> &strain, const std::vector<double> &stress,
                          const std::vector<double> &axial_gauge, const std::vector<double> &lateral,
                          const std::vector<double> &volumetric, bool tension = false);

struct Momentum {
    Vec3d linear, angular; // angular about the origin, spin included
};
Momentum total_momentum(const ParticleStore &p);

} // namespace aedem
