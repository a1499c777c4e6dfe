#pragma once
// Shared by the libFuzzer targets: a private scratch folder, writing the
// input to a file there, and the rule that only aedem's documented error
// types may escape (the CLI turns exactly those into exit code 1 or 5; any
// other exception, a crash or a sanitizer report is a finding).
#include "io/case_spec.hpp"
#include "io/csv_reader.hpp"
#include "io/h5_writer.hpp"

#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

namespace aedem::fuzz {

inline const std::string &scratch() {
    static const std::string dir = [] {
        const std::string d =
            (std::filesystem::temp_directory_path() / ("aedem_fuzz_" + std::to_string(::getpid()))).string();
        std::filesystem::create_directories(d);
        return d;
    }();
    return dir;
}

inline std::string write_input(const std::string &name, const std::uint8_t *data, std::size_t size) {
    const std::string path = scratch() + "/" + name;
    std::ofstream f(path, std::ios::binary | std::ios::trunc);
    f.write(reinterpret_cast<const char *>(data), static_cast<std::streamsize>(size));
    return path;
}

template <class F> void expect_clean_errors(F &&f) {
    try {
        f();
    } catch (const CaseError &) {
    } catch (const CsvError &) {
    } catch (const H5Error &) {
    } catch (const std::invalid_argument &) {
    }
}

} // namespace aedem::fuzz
