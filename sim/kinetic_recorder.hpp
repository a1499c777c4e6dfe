#pragma once
// In-run recorder for the Hazzard & Young (2000) kinetic-energy magnitude:
// after each bond break, the summed kinetic energy of the particles around
// it is followed for a time window; the break's seismic energy is the
// largest rise of that sum above its value at the break. An event's kinetic
// energy (post-processing) is the largest of its breaks'. Runs only when a
// case asks for it, and then only on the particles of the breaks being watched.
#include "core/scene.hpp"

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace aedem::ae {

struct KineticSettings {
    double radius = 0.0;             // particles whose centres are within this of the break (m)
    double window = 0.0;             // how long a break is watched (s)
    std::int64_t interval_steps = 5; // steps between two readings of a watch
};

// A finished watch: row of the break log and its kinetic-energy rise (J).
struct KineticResult {
    std::uint64_t break_row = 0;
    double energy = 0.0;
};

class KineticRecorder {
  public:
    explicit KineticRecorder(const KineticSettings &s) : settings_(s) {}
    // After a step: starts watches for the break records [first, end) and
    // reads the running ones when due; returns the watches that ended.
    std::vector<KineticResult> update(const Scene &scene, std::size_t first_new_break);
    // Every watch still running, as if the run ended now.
    std::vector<KineticResult> finish();
    std::size_t active() const { return watches_.size(); }

    // Checkpoints: the running watches as flat arrays.
    void save(std::map<std::string, std::vector<double>> &reals,
              std::map<std::string, std::vector<std::uint32_t>> &ids) const;
    void restore(const std::map<std::string, std::vector<double>> &reals,
                 const std::map<std::string, std::vector<std::uint32_t>> &ids);

  private:
    struct Watch {
        std::uint64_t break_row;
        double start_time, baseline, peak;
        std::vector<std::uint32_t> ids, index; // particle ids, and where they were last seen
    };
    double kinetic(const ParticleStore &p, Watch &w);

    KineticSettings settings_;
    std::vector<Watch> watches_;
    std::vector<std::uint32_t> index_of_id_;
};

} // namespace aedem::ae
