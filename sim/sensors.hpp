#pragma once
// Virtual AE sensors (paper Fig. 9): surface particles whose kinetic energy is
// recorded during the run, as a laboratory records transducers on the faces.
#include "core/particles.hpp"

#include <cstdint>
#include <vector>

namespace aedem {

struct SensorLayout {
    std::vector<std::uint32_t> id; // particle ids, in the order of choice
    std::vector<Vec3d> position;   // at the choice (m)
};

// `count` free particles on the faces parallel to `axis` (the loading axis:
// the platens cover the other two), spread by farthest-point sampling: the
// first is the candidate nearest the middle of the +x face (the +y face for a
// loading axis of x), each next one the candidate farthest from all chosen so
// far (ties: lowest id). Every prefix of the list is itself spread out, so
// "the first k sensors" is a fair smaller array. Candidates: outer surface
// within half a mean radius of the specimen's bounding box face.
// Fewer candidates than `count`: all of them.
SensorLayout choose_sensors(const ParticleStore &p, std::size_t count, int axis = 2);

// Reads the sensors' kinetic energy (translational + rotational, J) by
// particle id, whatever order the particles are in now.
class SensorRecorder {
  public:
    explicit SensorRecorder(const SensorLayout &layout);
    std::size_t size() const { return id_.size(); }
    void record(const ParticleStore &p, std::vector<double> &kinetic_energy);

  private:
    std::vector<std::uint32_t> id_, index_;
};

} // namespace aedem
