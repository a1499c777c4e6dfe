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
    std::vector<Vec3d> normal;     // outward unit normal of the face each sits on
    // the transducer face of sensor k: particle ids face_id[face_start[k] .. face_start[k + 1])
    std::vector<std::uint32_t> face_start, face_id;
    double face_diameter = 0.0; // m
};

// `count` free particles on the faces parallel to `axis` (the loading axis:
// the platens cover the other two), spread by farthest-point sampling: the
// first is the candidate nearest the middle of the +x face (the +y face for a
// loading axis of x), each next one the candidate farthest from all chosen so
// far (ties: lowest id). Every prefix of the list is itself spread out, so
// "the first k sensors" is a fair smaller array. Candidates: outer surface
// within half a mean radius of the specimen's bounding box face.
// Fewer candidates than `count`: all of them.
// Each sensor's face: the candidates on its face whose centres lie within
// face_diameter / 2 of the sensor's, measured in the face's plane (the sensor
// itself among them); face_diameter 0: two mean diameters.
SensorLayout choose_sensors(const ParticleStore &p, std::size_t count, int axis = 2, double face_diameter = 0.0);

// Reads, by particle id whatever order the particles are in now, the
// sensors' kinetic energy (translational + rotational, J) and the
// mass-weighted mean velocity of each sensor's face along its outward normal
// (m/s), what a transducer glued to the face senses: its derivative is the
// picker's record (docs/ae.md).
// The largest distance between two sensors (m): the longest straight path a wave crosses the array by.
double sensor_span(const std::vector<Vec3d> &positions);

class SensorRecorder {
  public:
    explicit SensorRecorder(const SensorLayout &layout);
    std::size_t size() const { return id_.size(); }
    void record(const ParticleStore &p, std::vector<double> &kinetic_energy, std::vector<double> &normal_velocity);

  private:
    std::vector<std::uint32_t> id_, index_;
    std::vector<Vec3d> normal_;
    std::vector<std::uint32_t> face_start_, face_id_, face_index_;
    void look_up(const ParticleStore &p);
};

} // namespace aedem
