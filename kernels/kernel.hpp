#pragma once
// What the run driver steps. One virtual call per step; everything inside a
// kernel's step is a plain loop chosen at construction.
#include "core/leapfrog.hpp"
#include "core/scene.hpp"

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace aedem {

// A kernel's own state that a bitwise continuation needs (neighbour lists and
// their springs), as named arrays a checkpoint stores as they are.
struct KernelState {
    std::map<std::string, std::vector<double>> reals;
    std::map<std::string, std::vector<std::uint32_t>> indices;
};

struct StepReport {
    LeapfrogResult motion;
    std::size_t breaks = 0;
};

class Kernel {
  public:
    virtual ~Kernel() = default;
    // Forces, torques and bond state at the current positions; logs breaks but
    // leaves the topology alone. With `energy`, fills scene.totals' energies.
    virtual void compute_forces(Scene &scene, bool energy) = 0;
    // One full step: forces, leapfrog, topology update, clock.
    virtual StepReport step(Scene &scene, bool energy) = 0;
    // Writes the kernel's contact state into scene.contacts and each platen's
    // contacts (canonical form: touching pairs only), for output and checks.
    virtual void sync_contacts(Scene &scene) = 0;
    virtual std::string name() const = 0;
    // Checkpoints: what the kernel keeps between steps besides the scene, and
    // putting it back into a kernel made for the restored scene.
    virtual KernelState save_state() const { return {}; }
    virtual void restore_state(const Scene &, const KernelState &) {}
};

} // namespace aedem
