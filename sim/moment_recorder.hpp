#pragma once
// In-run recorder of dynamic moment tensors (Hazzard & Young 2002, 2004; PFC's
// AE scheme): a source is the particles of its broken bonds (and, with a
// radius, their neighbours); from the moment a particle joins it, the change
// of every bond and contact force it exerts on particles outside, times the
// lever arm from the centre of the break it joined by, is summed into a tensor
// that is read as the source goes on; the source's tensor is the one of the
// largest scalar moment. (Hazzard & Young take the arms from the event's
// centroid; from each break's centre, the tensor of breaks that do not
// interact is the sum of theirs, and a region's net force, which its motion
// makes non-zero, adds no term growing with the breaks' distance.) A break within the link distance and time of one of
// a source's breaks joins it (and merges the sources it links), so one source grows with its event. Runs only when a
// case asks for it.
#include "ae/moment_tensor.hpp"
#include "core/scene.hpp"
#include "sim/source_forces.hpp"

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace aedem::ae {

struct MomentSettings {
    double radius = 0.0;        // also the particles whose centres lie within this of a break (m); 0: its own two
    double link_distance = 0.0; // a break joins a source that has a break within this distance (m)
    double link_time = 0.0;     // and at most this long before it (s)
    double window = 0.0;        // a source is read until this long after its last break (s)
    std::int64_t interval_steps = 5;
};

struct MomentResult {
    std::vector<std::uint64_t> rows; // its breaks' rows in the break log, ascending
    MomentTensor tensor{};           // at its largest scalar moment (N m)
    double m0 = 0.0;                 // that scalar moment (ae::decompose)
    double peak_time = 0.0;          // s
    std::uint32_t particles = 0;
};

class MomentRecorder {
  public:
    explicit MomentRecorder(const MomentSettings &s) : settings_(s) {}
    // Whether update() reads forces this step: after a break, and every interval while a source is open.
    bool reads(const Scene &s, std::size_t first_new_break) const {
        return first_new_break < s.breaks.size() || (!sources_.empty() && s.step % settings_.interval_steps == 0);
    }
    // After a step: joins the breaks [first, end) to sources, reads them if
    // reads() says so, with the contacts of `contacts` (Kernel::contact_pairs);
    // returns the sources that ended.
    std::vector<MomentResult> update(const Scene &s, std::size_t first_new_break, const ContactStore &contacts);
    // Every source still open, as if the run ended now.
    std::vector<MomentResult> finish();
    std::size_t active() const { return sources_.size(); }

    void save(std::map<std::string, std::vector<double>> &reals,
              std::map<std::string, std::vector<std::uint32_t>> &ids) const;
    void restore(const std::map<std::string, std::vector<double>> &reals,
                 const std::map<std::string, std::vector<std::uint32_t>> &ids);

  private:
    struct Force {
        Vec3d base{}, last{}, lever{}; // at joining (or 0 for a contact made later), at the last reading, its arm
    };
    using Key = std::pair<std::uint64_t, std::uint8_t>; // pair of ids, bond (0) or contact (1)
    struct Source {
        std::vector<std::uint64_t> rows;
        std::vector<Vec3d> at;                  // its breaks' centres
        std::vector<double> times;              // and times
        std::vector<std::uint32_t> ids, joined; // member ids (sorted); those not read yet
        std::vector<Vec3d> centre;              // per member, the centre of the break it joined by
        std::map<Key, Force> forces;            // boundary forces by pair, with their baselines
        MomentTensor offset{};                  // what forces that became internal had added
        MomentTensor peak{};
        double peak_m0 = 0.0, peak_time = 0.0, last_break = 0.0;
        void add_member(std::uint32_t id, const Vec3d &break_centre, bool fresh);
        const Vec3d &centre_of(std::uint32_t id) const;
    };
    void join(const Scene &s, std::size_t row);
    void read(const Scene &s, const ContactStore &contacts);
    MomentResult result(const Source &src) const;

    MomentSettings settings_;
    std::vector<Source> sources_;
    std::vector<std::uint32_t> index_of_id_;
    // a reading's scratch (kept: no allocation per reading)
    std::vector<std::uint8_t> any_, inside_;
    std::vector<std::uint32_t> bonds_, contacts_;
    std::vector<BoundaryForce> now_;
};

} // namespace aedem::ae
