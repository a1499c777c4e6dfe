#pragma once
// OUT/results.xdmf: an XDMF 2 sidecar that points into results.h5 so that
// ParaView opens the run directly: per snapshot, the particles as points
// (radius, velocity, damage), the bonds and the touching contacts (force
// chains) as lines with their forces, in a temporal collection.
#include "io/results_file.hpp"

#include <string>

namespace aedem {

// Rewrites `xdmf_path` (atomically: temporary file, then rename) for the
// snapshots `results` holds; `h5_name` is results.h5 as seen from the sidecar.
void write_xdmf(const std::string &xdmf_path, const std::string &h5_name, const ResultsFile &results);

} // namespace aedem
