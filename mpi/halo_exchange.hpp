#pragma once
// The particles one rank exchanges with the others under a domain
// decomposition (core/domain_decomposition.hpp), over MPI:
// - build: every owned particle within the halo of another rank's box goes
//   there whole (every field, its id included) and is appended after that
//   rank's owned particles as a ghost; the lists are kept;
// - refresh: the ghosts' positions, velocities and spins again from their
//   owners, through the kept lists (each step);
// - return_forces: the forces and torques a rank computed on its ghosts are
//   sent back and added to their owners' (each step);
// - migrate: owned particles whose position left the rank's box go whole to
//   the rank that owns it now (between rebuilds a particle moves less than
//   the halo, so that is always an exchange partner; anything else is
//   refused).
// A rank's ParticleStore holds its owned particles first, then its ghosts.
// Messages go to the exchange partners only (point to point), received in
// increasing rank order, so the ghosts' order does not depend on timing.
#include "core/bonds.hpp"
#include "core/contacts.hpp"
#include "core/domain_decomposition.hpp"
#include "core/particles.hpp"

#include <mpi.h>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace aedem {

// Contact pairs in the contact list's order: i < j (a spring whose ends swap
// is negated: it stays the force on j), sorted by (i, j).
void order_contact_pairs(ContactStore &c);

class HaloExchange {
  public:
    HaloExchange(MPI_Comm comm, const DomainDecomposition &d, double halo);

    int rank() const { return rank_; }
    const std::vector<int> &partners() const { return partners_; }
    std::size_t owned() const { return owned_; }
    std::size_t ghosts() const { return ghosts_; }

    // p holds `owned` owned particles (anything after them is dropped); the
    // ghosts are appended.
    void build(ParticleStore &p, std::size_t owned);
    // The ghosts' x, v, w from their owners (after build, same lists).
    void refresh(ParticleStore &p);
    // p.f and p.t on the ghosts sent to their owners and added there; the
    // ghosts' entries are left as they were.
    void return_forces(ParticleStore &p);
    // Owned particles outside this rank's box to their owners now; the
    // arrivals appended to the owned ones. Drops the ghosts: build again after.
    // Returns the new owned count.
    std::size_t migrate(ParticleStore &p, std::size_t owned);
    // The bonds this rank computed, with their ends given by particle id (in
    // i and j), each to the rank that computes it now (the owner of its
    // lower-id end: mpi/pair_ownership.hpp), with every field; after migrate
    // and build, so that end is held here, owned or as a ghost. On return
    // `b` holds the bonds this rank computes, ends as local indices of p, in
    // bond id order. A bond whose other end this rank does not hold (longer
    // than the halo) is refused on every rank.
    void move_bonds(BondStore &b, const ParticleStore &p);
    // The same for contact springs: `c` holds this rank's pairs with their
    // ends as particle ids (i and j; the spring is the force on j). On return
    // the pairs this rank computes, ends as local indices with i < j (a
    // spring whose ends swap is negated: it stays the force on j), sorted by
    // (i, j) as the contact list keeps them.
    void move_springs(ContactStore &c, const ParticleStore &p);

  private:
    // Hands each pair of `s` (ends as ids) to the rank that computes it now and
    // turns the ends of the pairs this rank keeps or receives into local
    // indices; `what` names a pair in a refusal.
    template <class Store> void move_pairs(Store &s, const ParticleStore &p, int tag, const char *what);
    // The place of `rank` in partners_, or partners_.size() when it is not one.
    std::size_t partner_index(int rank) const;
    // One message per partner: the doubles of `out[k]` to partners_[k], and
    // into `in[k]` from it (sizes exchanged first when `sized`).
    void exchange(std::vector<std::vector<double>> &out, std::vector<std::vector<double>> &in, bool sized, int tag);

    MPI_Comm comm_;
    const DomainDecomposition &d_;
    double halo_;
    int rank_ = 0;
    std::vector<int> partners_;
    std::vector<std::vector<std::uint32_t>> send_; // per partner: the owned particles it holds as ghosts
    std::vector<std::size_t> recv_begin_; // per partner: where its ghosts start in the store (and one past the last)
    std::size_t owned_ = 0, ghosts_ = 0;
};

} // namespace aedem
