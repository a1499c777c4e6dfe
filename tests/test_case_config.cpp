// Case files: typed keys, defaults, overrides, and the resolved configuration.
#include "io/case_config.hpp"
#include "io/case_spec.hpp"

#include <doctest/doctest.h>

#include <cstdio>
#include <fstream>
#include <memory>
#include <string>

using namespace aedem;

namespace {
std::string write_case(const std::string &name, const std::string &text) {
    const std::string path = "/tmp/aedem_test_" + name + ".toml";
    std::ofstream(path) << text;
    return path;
}
} // namespace

TEST_CASE("case config: defaults, given values, overrides") {
    const std::string path = write_case("basic", "[specimen]\ncount = 100\n[material]\nfriction = 0.3\n");
    const CaseConfig c = CaseConfig::load(path, {"material.friction=0.25", "specimen.source=generate"});
    CHECK(c.integer("specimen.count") == 100);
    CHECK(c.given("specimen.count"));
    CHECK(c.real("material.friction") == 0.25);
    CHECK(!c.given("integration.dt"));
    CHECK(c.real("integration.dt") == 7.5e-8);
    CHECK(c.name() == "aedem_test_basic");
    CHECK(c.locate("specimen.count").find(path + ":2:9") == 0);
    CHECK(c.locate("material.friction").find("--set") == 0);
}

TEST_CASE("case config: the resolved configuration reads back to the same values") {
    const std::string path =
        write_case("resolved", "[specimen]\ncount = 123\nbox = [0.05, 0.06, 0.07]\n[integration]\ndt = 3.3e-8\n");
    const CaseConfig a = CaseConfig::load(path);
    const std::string again = write_case("resolved_again", a.resolved_toml());
    const CaseConfig b = CaseConfig::load(again);
    for (const KeyDef &k : case_schema()) {
        if (k.path == "case.name")
            continue;
        switch (k.type) {
        case KeyType::real:
            CHECK(a.real(k.path) == b.real(k.path));
            break;
        case KeyType::integer:
            CHECK(a.integer(k.path) == b.integer(k.path));
            break;
        case KeyType::boolean:
            CHECK(a.boolean(k.path) == b.boolean(k.path));
            break;
        case KeyType::string:
            CHECK(a.text(k.path) == b.text(k.path));
            break;
        case KeyType::real_array:
            CHECK(a.reals(k.path) == b.reals(k.path));
            break;
        }
    }
    CHECK(b.text("case.name") == "aedem_test_resolved");
}

TEST_CASE("case config: every default is in range and every key documented") {
    for (const KeyDef &k : case_schema()) {
        CHECK(!k.help.empty());
        CHECK(k.path.find('.') != std::string::npos);
    }
    const std::string path = write_case("empty", "");
    CHECK_NOTHROW(CaseConfig::load(path)); // defaults alone pass their own ranges
}

TEST_CASE("case config: errors name file, line, column and key") {
    const std::string path = write_case("bad", "[bonds]\ngap_ratio = 2.0\n");
    try {
        CaseConfig::load(path);
        FAIL("expected an error");
    } catch (const CaseError &e) {
        const std::string m = e.what();
        CHECK(m.find(path + ":2:13: key 'bonds.gap_ratio'") == 0);
        CHECK(m.find("out of range") != std::string::npos);
    }
    CHECK_THROWS_AS(CaseConfig::load("/nonexistent/case.toml"), CaseError);
    CHECK_THROWS_AS(CaseConfig::load(path, {"nonsense"}), CaseError);
}

TEST_CASE("case spec: the binding reads every key of the table, typed, with the checks across keys") {
    const std::string path = write_case("spec", "[specimen]\ncount = 150\n[material]\nfriction = 0.3\n"
                                                "[integration]\nprecision = \"mixed\"\n");
    auto config = std::make_shared<const CaseConfig>(CaseConfig::load(path, {"loading.final_strain=0.01"}));
    const CaseSpec spec = CaseSpec::bind(config);
    const std::vector<std::string> unread = config->unread_keys();
    for (const std::string &k : unread)
        MESSAGE("not bound: " << k);
    CHECK(unread.empty()); // a key added to the table but not to CaseSpec shows here
    CHECK(spec.specimen.count == 150);
    CHECK(spec.material.friction == 0.3);
    CHECK(spec.loading.final_strain == 0.01);
    CHECK(spec.integration.precision == CaseSpec::Integration::Precision::mixed);
    CHECK(spec.integration.kernel == CaseSpec::Integration::Kernel::fast);
    CHECK(spec.case_.name == "aedem_test_spec");
    // snapshots follow the case's final strain (0.01 here), not the paper's 0.001 ... 0.025
    const std::vector<double> expected{0.0004, 0.002, 0.004, 0.006, 0.01};
    REQUIRE(spec.output.snapshot_strains.size() == expected.size());
    for (std::size_t k = 0; k < expected.size(); ++k)
        CHECK(spec.output.snapshot_strains[k] == doctest::Approx(expected[k]).epsilon(1e-12));
    const auto snapshots = [&](std::vector<std::string> sets) {
        sets.push_back("loading.final_strain=0.01");
        return CaseSpec::bind(std::make_shared<const CaseConfig>(CaseConfig::load(path, sets))).output.snapshot_strains;
    };
    const std::vector<double> every = snapshots({"output.snapshot_every=0.003"});
    REQUIRE(every.size() == 3);
    CHECK(every[2] == doctest::Approx(0.009).epsilon(1e-12));
    CHECK(snapshots({"output.snapshot_strains=[]"}).empty());
    CHECK(snapshots({"output.snapshot_strains=[0.005]", "output.snapshot_every=0.004"}) ==
          std::vector<double>{0.004, 0.005, 0.008});

    // a check across keys names the key and where it was set
    const std::string cyclic = write_case("spec_cyclic", "[loading]\nfinal_strain = 0.01\nprotocol = \"cyclic\"\n"
                                                         "cycle_peaks = [0.004, 0.012]\n");
    try {
        (void)CaseSpec::load(cyclic);
        FAIL("expected an error");
    } catch (const CaseError &e) {
        const std::string m = e.what();
        CHECK(m.find(cyclic + ":4:15: key 'loading.cycle_peaks'") == 0);
        CHECK(m.find("below loading.final_strain") != std::string::npos);
    }
    // the reference kernel is double only
    CHECK_THROWS_AS(CaseSpec::load(path, {"integration.kernel=reference"}), CaseError);
}
