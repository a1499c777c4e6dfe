// libFuzzer target: a laboratory AE catalogue (time,x,y,z,energy|magnitude
// [,strain,stress]) through `aedem analyze` (events, G-R, b(t), Kaiser point).
#include "fuzz_common.hpp"
#include "io/ae_analysis.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size) {
    using namespace aedem;
    const std::string path = fuzz::write_input("catalogue.csv", data, size);
    fuzz::expect_clean_errors([&] {
        AnalysisSettings s;
        s.lc = 0.01; // cluster, so the event code is exercised too
        (void)analyze_catalogue(path, fuzz::scratch(), s);
    });
    return 0;
}
