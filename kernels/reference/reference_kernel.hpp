#pragma once
// The reference kernel: serial, double precision, plain loops over the SoA
// arrays. Contacts are found from scratch every step with the cell grid. It is
// the oracle every optimised kernel is tested against, so it stays obvious.
#include "core/cell_grid.hpp"
#include "core/leapfrog.hpp"
#include "core/scene.hpp"
#include "kernels/kernel.hpp"

#include <vector>

namespace aedem::reference {

class ReferenceKernel final : public Kernel {
  public:
    // Energies are always summed here: the reference does not optimise.
    void compute_forces(Scene &scene, bool energy = true) override;
    StepReport step(Scene &scene, bool energy = true) override;
    PhaseTimes profile_step(Scene &scene) override;
    void sync_contacts(Scene &) override {} // its contact state is the canonical one
    std::string name() const override { return "reference"; }

  private:
    void start_step(Scene &scene); // the contacts' layout fitted, the bonded pairs listed
    void detect_contacts(Scene &scene);
    void bond_forces(Scene &scene);
    void contact_forces(Scene &scene);
    void platen_forces(Scene &scene);
    void remove_broken_bonds(Scene &scene);

    CellGrid grid_;
    PairList pairs_;
    ContactStore next_contacts_;
    WallContactStore next_wall_contacts_;
    std::vector<std::uint8_t> bond_alive_;
    // With rolling resistance: the pairs bonded at the start of the step, by
    // (smaller, larger) particle index, sorted. Their contacts do not resist
    // rolling (the bond carries the moment), including a bond breaking now.
    std::vector<std::uint64_t> bonded_pairs_;
    bool bonded(std::size_t a, std::size_t b) const;
    std::size_t breaks_this_step_ = 0;
};

} // namespace aedem::reference
