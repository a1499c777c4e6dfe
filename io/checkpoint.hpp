#pragma once
// OUT/checkpoint.h5: everything a run needs to continue bitwise-identically
// (particle arrays in their current order with half-step velocities, bonds
// with their damage state, contact and platen springs, the break log, the
// loading protocol's state and how many rows each results.h5 column held).
// Written atomically: a temporary file, fsync, rename, fsync of the folder,
// so a kill at any moment leaves either the previous checkpoint or the new one.
//
// The kernel's own state (its neighbour list with the springs, in its order)
// is saved too, so writing a checkpoint does not perturb the run: a run with
// checkpoints is bitwise the run without them.
#include "core/scene.hpp"
#include "io/results_file.hpp"
#include "kernels/kernel.hpp"
#include "sim/loading_protocol.hpp"
#include "sim/simulation.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace aedem {

// The run's own state besides the scene: the stepping loop's, and how many
// rows each results.h5 column held at the checkpoint, with their digest.
struct DriverState : LoopState {
    ColumnMarks columns;
};

// What a resumed run checks it is continuing.
struct CheckpointIdentity {
    std::string version, case_path, case_sha256, kernel; // case_path absolute
    std::vector<std::string> overrides;                  // the --set arguments, one item each
    std::vector<std::string> inputs, input_sha256;       // the files the case names (particle, bond CSVs)
    std::int64_t threads = 1;
    std::uint64_t seed = 0;
    std::int64_t step = 0;
    double wall_seconds = 0.0; // run time spent up to the checkpoint
};

struct Checkpoint {
    CheckpointIdentity identity;
    DriverState state;
    KernelState kernel;
};

void write_checkpoint(const std::string &path, const Scene &scene, const Checkpoint &checkpoint);
// Reads identity and driver state; with a scene, also replaces its dynamic
// state (the scene must have been built from the same case: counts are checked).
Checkpoint read_checkpoint(const std::string &path, Scene *scene = nullptr);

} // namespace aedem
