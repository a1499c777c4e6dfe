#pragma once
// Domain decomposition in space for running one scene on many ranks:
// recursive coordinate bisection (RCB). The region is cut across its longest
// side at the coordinate that gives each side a share of the particles equal
// to its share of the ranks, and each side is cut again until every rank has
// one box; so any rank count works and every box holds the same number of
// particles to within one per level. A particle belongs to the rank whose box
// holds it; it is a ghost on every other rank whose box lies within the halo
// (the interaction range plus the Verlet skin) of it. Pure geometry: no
// communication, no global state, the same answer on every rank given the
// same positions.
#include "core/vec3.hpp"

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace aedem {

struct Box {
    Vec3d lo, hi;
};

// Distance from p to the box (0 inside it).
double distance_to_box(const Vec3d &p, const Box &b);

// The halo a decomposition needs: the longest centre distance at which two
// particles interact (a contact's reach, 2 r_max plus the largest gap of a
// pair bonded at rest, widened by a tenth for an intact bond's stretch
// before its damage law breaks it) plus the Verlet skin. A pair that can
// interact before the next re-split then has both particles on the rank
// that computes it.
inline double halo_width(double r_max, double max_gap, double skin) {
    return 1.1 * (2.0 * r_max + max_gap) + skin;
}

class DomainDecomposition {
  public:
    // Bisects `bounds` (which must hold every particle) for `ranks` ranks,
    // balanced by the count of the particles x, y, z (equal lengths).
    // Throws std::invalid_argument for fewer than one rank or a particle
    // outside `bounds`.
    static DomainDecomposition bisect(std::span<const double> x, std::span<const double> y, std::span<const double> z,
                                      int ranks, const Box &bounds);

    // The cuts and boxes as numbers (a checkpoint keeps them, so a resumed
    // run splits the scene as the interrupted one did), and back; a list
    // that is not one throws std::invalid_argument.
    std::vector<double> to_values() const;
    static DomainDecomposition from_values(std::span<const double> values);

    // The same cuts with the outer faces of the boxes (those on the bounds)
    // moved to infinity: a particle that leaves the bounds (a fragment
    // flying off) then still lies in its owner's box, so the halo keeps
    // holding every particle it can interact with. For a run; idempotent.
    DomainDecomposition open_outer_faces() const;

    int ranks() const { return static_cast<int>(boxes_.size()); }
    const Box &box(int rank) const { return boxes_[static_cast<std::size_t>(rank)]; }
    // The rank whose box holds p (a point on a cut belongs to the upper side;
    // one outside the bounds to the nearest box along each cut).
    int owner(const Vec3d &p) const;
    // The ranks other than `except` whose boxes lie closer than `halo` to p,
    // in increasing order, into `out` (cleared first).
    void ranks_near(const Vec3d &p, double halo, int except, std::vector<int> &out) const;
    // The ranks other than `rank` whose boxes lie closer than `halo` to its
    // box: the ranks it exchanges ghosts with.
    std::vector<int> neighbours(int rank, double halo) const;

  private:
    struct Node {
        int axis = -1;              // -1: a leaf
        double cut = 0.0;           // below: `lower`, at or above: `upper`
        int lower = -1, upper = -1; // child nodes
        int rank = -1;              // a leaf's rank
    };
    int split(std::vector<std::uint32_t> &order, std::size_t begin, std::size_t end, int rank0, int rank1,
              const Box &box, std::span<const double> x, std::span<const double> y, std::span<const double> z);
    void near(int node, const Vec3d &p, double halo, int except, std::vector<int> &out) const;

    std::vector<Node> nodes_; // nodes_[0] is the root
    std::vector<Box> boxes_;  // by rank
};

} // namespace aedem
