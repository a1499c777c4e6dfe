#pragma once
// Uniform cell grid for contact detection. Cells are at least as wide as the
// largest interaction range, so a pair can only touch within 27 neighbouring
// cells. Particles are bucketed with a counting sort (no per-cell allocation).
#include "core/aligned.hpp"
#include "core/contacts.hpp"

#include <cstdint>
#include <vector>

namespace aedem {

struct ParticleStore;

struct PairList {
    std::vector<std::uint32_t> i, j; // i < j, sorted by (i, j)
    std::size_t size() const { return i.size(); }
    void clear() {
        i.clear();
        j.clear();
    }
};

class CellGrid {
  public:
    // Builds the grid over the particles' bounding box. `range` is the largest
    // centre distance that can still interact (2 r_max + margin).
    void build(const ParticleStore &p, double range);

    // All pairs with distance < ri + rj + margin, sorted by (i, j).
    void find_pairs(const ParticleStore &p, double margin, PairList &out) const;

    int cells_x() const { return nx_; }
    int cells_y() const { return ny_; }
    int cells_z() const { return nz_; }
    double cell_size() const { return cell_; }

  private:
    int cell_coord(double v, double lo, int n) const;
    std::size_t cell_of(double x, double y, double z) const;

    double lo_[3] = {0, 0, 0};
    double cell_ = 1.0;
    int nx_ = 1, ny_ = 1, nz_ = 1;
    std::vector<std::uint32_t> cell_start_; // size cells + 1
    std::vector<std::uint32_t> cell_items_; // particle indices grouped by cell
};

// The contact list for a new sorted pair list: pairs present in `old` (also
// sorted by (i, j)) keep their tangential springs, new pairs start at zero;
// each pair's reach and face flag come from `rest` (rA + rB unless bonded at rest).
void carry_springs(const ContactStore &old, const PairList &pairs, const ParticleStore &p, const BondedRest &rest,
                   ContactStore &out);
// Each pair's reach and face flag set again from `rest` (after a checkpoint is read).
void set_reach(ContactStore &c, const ParticleStore &p, const BondedRest &rest);

} // namespace aedem
