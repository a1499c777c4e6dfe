// libFuzzer target: a particle CSV (x,y,z,radius[,motion,v...,w...]) read into
// a scene with bonds from contacts, as `specimen.source = "csv"` does.
#include "app/scene_builder.hpp"
#include "fuzz_common.hpp"

#include <fstream>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size) {
    using namespace aedem;
    static const std::string case_path = [] {
        const std::string p = fuzz::scratch() + "/particles_case.toml";
        std::ofstream f(p);
        f << "[specimen]\nsource = \"csv\"\ncsv = \"particles.csv\"\n[bonds]\nsource = \"contacts\"\n"
             "[platens]\nenabled = false\n[loading]\nend_time = 1e-6\n[integration]\ndt = 1e-9\n";
        return p;
    }();
    fuzz::write_input("particles.csv", data, size);
    fuzz::expect_clean_errors([&] {
        const CaseSpec c = CaseSpec::load(case_path);
        const BuiltScene b = build_scene(c);
        (void)b;
    });
    return 0;
}
