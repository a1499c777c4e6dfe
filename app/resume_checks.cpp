#include "app/resume_checks.hpp"

#include "core/version.hpp"
#include "io/sha256.hpp"

#include <fmt/format.h>

#include <filesystem>
#include <fstream>

namespace aedem {

std::string file_sha256(const std::string &path) {
    std::ifstream in(path, std::ios::binary);
    if (!in)
        throw CaseError(fmt::format("{}: cannot read", path));
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    return sha256_hex(text);
}

CheckpointIdentity identity_of(const setup::Prepared &p, const RunOptions &o, const std::string &kernel) {
    CheckpointIdentity id;
    id.version = version_string;
    id.case_path = std::filesystem::weakly_canonical(std::filesystem::absolute(p.spec.config().path())).string();
    id.case_sha256 = sha256_hex(p.spec.config().case_text());
    id.overrides = o.sets;
    id.kernel = kernel;
    id.threads = o.threads;
    id.seed = p.built.seed;
    for (const std::string &csv :
         {p.spec.specimen.source == CaseSpec::Specimen::Source::csv ? p.spec.specimen.csv : std::string(),
          p.spec.bonds.source == CaseSpec::Bonds::Source::csv ? p.spec.bonds.csv : std::string()}) {
        if (csv.empty())
            continue;
        id.inputs.push_back(std::filesystem::weakly_canonical(std::filesystem::absolute(csv)).string());
        id.input_sha256.push_back(file_sha256(csv));
    }
    return id;
}

void check_inputs_unchanged(const CheckpointIdentity &saved, const std::string &case_path) {
    if (!std::filesystem::exists(case_path))
        throw CaseError(fmt::format("{}: the run's case file is gone (restore it to resume)", case_path));
    if (file_sha256(case_path) != saved.case_sha256)
        throw CaseError(fmt::format("{}: the case file changed since the run started (sha256 differs); "
                                    "restore it or start a new run",
                                    case_path));
    for (std::size_t k = 0; k < saved.inputs.size(); ++k) {
        const std::string &input = saved.inputs[k];
        if (!std::filesystem::exists(input))
            throw CaseError(
                fmt::format("{}: named by the case, gone since the run started; restore it to resume", input));
        if (file_sha256(input) != saved.input_sha256[k])
            throw CaseError(fmt::format("{}: named by the case, changed since the run started (sha256 differs); "
                                        "restore it or start a new run",
                                        input));
    }
}

} // namespace aedem
