// libFuzzer target: the checkpoint reader. A valid checkpoint of a small
// bonded scene is made once; each input is a list of edits to its datasets
// (set a value, including nan/inf and huge integers; truncate; lengthen;
// replace by text; delete), then `read_checkpoint` and the kernel's
// `restore_state` must either restore or refuse with an aedem error.
// The HDF5 container bytes themselves are not mutated: that would fuzz
// libhdf5's parser, not ours.
#include "app/scene_builder.hpp"
#include "fuzz_common.hpp"
#include "io/checkpoint.hpp"
#include "kernels/fast/fast_kernel.hpp"

#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>

namespace {

using namespace aedem;

struct Template {
    std::string path;
    std::vector<std::string> datasets;
    CaseSpec config;
};

const Template &make_template() {
    static const Template t = [] {
        const std::string dir = fuzz::scratch();
        {
            std::ofstream csv(dir + "/chain.csv");
            csv << "x,y,z,radius,motion,vx,vy,vz\n";
            for (int k = 0; k < 8; ++k)
                csv << 0.01 + 0.007 * k << ",0.05,0.05,0.0035,"
                    << (k == 0   ? "fixed"
                        : k == 7 ? "driven"
                                 : "free")
                    << ",0," << (k == 7 ? 0.05 : 0.0) << ",0\n";
            std::ofstream c(dir + "/chain.toml");
            c << "[specimen]\nsource = \"csv\"\ncsv = \"chain.csv\"\n[bonds]\nsource = \"contacts\"\n"
                 "[platens]\nenabled = false\n[loading]\nend_time = 1e-3\n[integration]\ndt = 5e-8\n";
        }
        Template out{dir + "/template_checkpoint.h5", {}, CaseSpec::load(dir + "/chain.toml")};
        BuiltScene b = build_scene(out.config);
        auto kernel = fast::make_fast_kernel(b.scene);
        for (int k = 0; k < 300; ++k)
            kernel->step(b.scene, k % 50 == 0);
        kernel->sync_contacts(b.scene);
        Checkpoint c;
        c.identity.version = "fuzz";
        c.state.columns["/observables/strain/value"] = ColumnMark{3, 0x9e3779b97f4a7c15ull, true};
        c.kernel = kernel->save_state();
        write_checkpoint(out.path, b.scene, c);
        out.datasets = H5File::open_read_only(out.path).datasets();
        return out;
    }();
    return t;
}

void apply_edit(H5File &f, const std::string &name, std::uint8_t op, std::uint16_t pos, double value) {
    if (op % 6 == 4) {
        f.remove(name);
        return;
    }
    if (op % 6 == 3) {
        f.remove(name);
        f.write_text(name, "fuzz");
        return;
    }
    std::vector<double> v;
    try {
        v = f.read<double>(name);
    } catch (const H5Error &) {
        return; // a text dataset: leave it
    }
    switch (op % 6) {
    case 0:
        if (!v.empty())
            v[pos % v.size()] = value;
        break;
    case 1:
        v.resize(std::min<std::size_t>(pos, v.size()));
        break;
    case 2:
        v.resize(v.size() + 1 + pos % 8, value);
        break;
    case 5:
        if (!v.empty())
            v[pos % v.size()] = op & 8 ? std::numeric_limits<double>::quiet_NaN() : 4.3e9;
        break;
    }
    f.remove(name);
    f.write_array(name, v, "");
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size) {
    const Template &t = make_template();
    const std::string copy = fuzz::scratch() + "/checkpoint.h5";
    // libFuzzer's time-limit signal can interrupt the copy (EINTR): try again then
    for (std::error_code ec;;) {
        std::filesystem::copy_file(t.path, copy, std::filesystem::copy_options::overwrite_existing, ec);
        if (!ec)
            break;
        if (ec != std::errc::interrupted)
            throw std::filesystem::filesystem_error("copy of the template", ec);
    }
    {
        H5File f = H5File::open_existing(copy);
        for (std::size_t k = 0; k + 12 <= size; k += 12) {
            std::uint16_t pos;
            double value;
            std::memcpy(&pos, data + k + 2, 2);
            std::memcpy(&value, data + k + 4, 8);
            apply_edit(f, t.datasets[data[k] % t.datasets.size()], data[k + 1], pos, value);
        }
    }
    fuzz::expect_clean_errors([&] {
        BuiltScene b = build_scene(t.config);
        Checkpoint c = read_checkpoint(copy, &b.scene);
        auto kernel = fast::make_fast_kernel(b.scene);
        kernel->restore_state(b.scene, c.kernel);
    });
    return 0;
}
