#pragma once
// What `aedem resume` checks before it continues a run: that the case and
// every file it names are the ones the run started from.
#include "app/run_setup.hpp"
#include "io/checkpoint.hpp"

#include <string>

namespace aedem {

std::string file_sha256(const std::string &path);

// What `aedem resume` checks it continues: the absolute case path (resume works
// from any folder), the overrides one item each, and every file the case names.
CheckpointIdentity identity_of(const setup::Prepared &p, const RunOptions &o, const std::string &kernel);

// The case file and every input it names exist and are unchanged since the
// run started (sha256); throws CaseError naming the file otherwise.
void check_inputs_unchanged(const CheckpointIdentity &saved, const std::string &case_path);

} // namespace aedem
