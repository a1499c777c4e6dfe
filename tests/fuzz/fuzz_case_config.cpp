// libFuzzer target: the case-file parser and key table (TOML text in, a
// typed configuration or a CaseError naming file:line:column out).
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size) {
    const std::string path = aedem::fuzz::write_input("case.toml", data, size);
    aedem::fuzz::expect_clean_errors([&] {
        const aedem::CaseSpec c = aedem::CaseSpec::load(path, {"output.interval_steps=10"});
        (void)c.config().resolved_toml();
    });
    return 0;
}
