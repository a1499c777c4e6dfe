#pragma once
// Verlet neighbour list: candidate pairs within rA + rB + skin, rebuilt when a
// particle has moved more than half the skin since the last build (then no
// pair can have come into contact unseen). Each candidate carries the
// tangential spring of its contact, zeroed while the pair is apart, and the
// springs of persisting pairs are carried across rebuilds by a sorted merge.
#include "core/cell_grid.hpp"
#include "core/contacts.hpp"
#include "core/particles.hpp"

#include <vector>

namespace aedem {

class VerletList {
  public:
    explicit VerletList(double skin = 0.0) : skin_(skin) {}
    double skin() const { return skin_; }
    void set_skin(double skin) { skin_ = skin; }

    bool needs_rebuild(const ParticleStore &p) const;
    // Largest distance a particle has moved since the last build (infinite before the first).
    double max_displacement(const ParticleStore &p) const;
    // Rebuilds from the particles, carrying each persisting pair's spring
    // from the current list (which must hold current particle indices). The
    // search reaches rest.max_gap further, so a pair bonded at rest with a gap
    // is a candidate whenever it can touch.
    void build(const ParticleStore &p, const BondedRest &rest);
    // Starts from a given contact state (e.g. the scene's) before the first build.
    void seed(const ContactStore &contacts) { pairs_ = contacts; }
    // Candidate pairs (i < j, sorted) with their springs.
    ContactStore &pairs() { return pairs_; }
    const ContactStore &pairs() const { return pairs_; }
    std::size_t builds() const { return builds_; }

    // The list as built (candidate pairs and the positions of the build):
    // saved by checkpoints so a resumed run continues with the same list.
    struct State {
        ContactStore pairs;
        AlignedVector<double> x0, y0, z0;
        bool built = false;
    };
    State state() const { return {pairs_, x0_, y0_, z0_, built_}; }
    void restore(const State &s) {
        pairs_ = s.pairs;
        x0_ = s.x0;
        y0_ = s.y0;
        z0_ = s.z0;
        built_ = s.built;
    }

  private:
    double skin_;
    bool built_ = false;
    std::size_t builds_ = 0;
    ContactStore pairs_, next_;
    AlignedVector<double> x0_, y0_, z0_;
    CellGrid grid_;
    PairList found_;
};

} // namespace aedem
