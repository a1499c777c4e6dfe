#include "app/run_driver.hpp"

#include "app/analysis_console.hpp"
#include "app/case_run.hpp"
#include "app/figures.hpp"
#include "app/output_lock.hpp"
#include "app/stop_signal.hpp"
#include "io/ae_analysis.hpp"
#include "io/case_config.hpp"
#include "io/console.hpp"
#include "io/csv_reader.hpp"
#include "io/h5_writer.hpp"

#include <fmt/format.h>

#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>

namespace aedem {

namespace {

// A report that could not be written (stdout on a full device) is said on stderr, never lost silently; the
// run's files hold every value of it.
int reported(int code) {
    errno = 0;
    if ((std::fflush(stdout) != 0 || std::ferror(stdout)) && errno != EPIPE) { // EPIPE: the reader chose to stop
        say_to(stderr,
               "aedem: warning: the report could not be written to stdout ({}); a run's results.h5 "
               "holds every value of it\n",
               std::strerror(errno ? errno : EIO));
        return code == exit_ok ? static_cast<int>(exit_io_error) : code;
    }
    return code;
}

template <class F> int guarded(F &&f) {
    try {
        return reported(f());
    } catch (const CaseError &e) {
        say_to(stderr, "aedem: error: {}\n", e.what());
        return exit_bad_input;
    } catch (const CsvError &e) {
        say_to(stderr, "aedem: error: {}\n", e.what());
        return exit_bad_input;
    } catch (const H5Error &e) {
        say_to(stderr, "aedem: output error: {}\n", e.what());
        return exit_io_error;
    } catch (const AnalysisInterrupted &e) {
        say_to(stderr, "aedem: {}\n", e.what());
        return exit_interrupted;
    } catch (const std::filesystem::filesystem_error &e) {
        say_to(stderr, "aedem: error: {}\n", e.what());
        return exit_bad_input;
    } catch (const std::invalid_argument &e) {
        say_to(stderr, "aedem: error: {}\n", e.what());
        return exit_bad_input;
    } catch (const std::out_of_range &e) { // a dataset shorter than its meaning (a damaged file)
        say_to(stderr, "aedem: error: an input holds fewer values than it should: {}\n", e.what());
        return exit_bad_input;
    } catch (const std::bad_alloc &) {
        say_to(stderr, "aedem: error: out of memory (is the scene or an input far larger than intended?)\n");
        return exit_bad_input;
    } catch (const std::length_error &e) { // a scene too large for a message between ranks
        say_to(stderr, "aedem: error: {}\n", e.what());
        return exit_bad_input;
    } catch (const std::runtime_error &e) { // the run cannot go on (under mpirun: refused on every rank alike)
        say_to(stderr, "aedem: stopped: {}\n", e.what());
        return exit_instability;
    }
}

// The run to its end, then what follows it (both run and resume).
int run_whole(std::unique_ptr<CaseRun> run) {
    if (!run) {
        say_to(stderr, "aedem: stopped before the run began; nothing written\n");
        return static_cast<int>(exit_interrupted);
    }
    (void)run->advance();
    return run->finish();
}

} // namespace

int validate_case(const RunOptions &o) {
    return guarded([&] {
        const CaseReport report = check_case(o, true);
        if (!report.dt_error.empty()) {
            say_to(stderr, "aedem: error: {}\n", report.dt_error);
            return static_cast<int>(exit_bad_input);
        }
        return static_cast<int>(exit_ok);
    });
}

int run_case(const RunOptions &o) {
    return guarded([&] { return run_whole(CaseRun::start(o)); });
}

int resume_run(const std::string &folder, int threads_override, bool fixed_threads) {
    return guarded([&] { return run_whole(CaseRun::resume(folder, threads_override, fixed_threads)); });
}

int analyze(const std::string &input, const std::string &out_dir, const AnalysisSettings &settings) {
    return guarded([&] {
        // a catalogue by its extension, in any case (B.CSV, events.txt); anything else is a results file
        std::string ext = std::filesystem::path(input).extension().string();
        for (char &c : ext)
            c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
        const bool csv = ext == ".csv" || ext == ".txt";
        if (!std::filesystem::exists(input))
            throw CaseError(fmt::format("{}: no such file", input));
        const std::string folder = csv ? (out_dir.empty() ? std::string(".") : out_dir)
                                       : std::filesystem::absolute(input).parent_path().string();
        if (csv && !out_dir.empty())
            (void)create_out_folder(out_dir); // as `run` makes its --out
        if (!std::filesystem::is_directory(folder))
            throw CaseError(fmt::format("--out {}: no such folder", folder));
        // analysing a results.h5 writes into it: not while its run (or another analysis) writes
        const OutputLock lock(folder, "aedem analyze " + input);
        AnalysisSettings s = settings;
        s.cancel = &stop_flag();
        print_summary(csv ? analyze_catalogue(input, folder, s) : analyze_results_file(input, s));
        if (!csv)
            return static_cast<int>(exit_ok);
        // a catalogue's figures (a run's come with `aedem plot`); the analysis stands if they fail
        const int figures = plot_figures(folder);
        if (figures == script_stopped)
            return static_cast<int>(exit_interrupted);
        if (figures != 0)
            say_to(stderr, "aedem: the catalogue's figures could not all be drawn; analysis.h5 is complete\n");
        return static_cast<int>(exit_ok);
    });
}

int plot_run(const std::string &folder, const std::string &only) {
    return guarded([&] {
        if (!std::filesystem::is_directory(folder))
            throw CaseError(fmt::format("{}: no such folder", folder));
        const OutputLock lock(folder, "aedem plot " + folder);
        const int code = plot_figures(folder, only);
        if (code == script_stopped)
            return static_cast<int>(exit_interrupted);
        return code == 0 ? static_cast<int>(exit_ok) : static_cast<int>(exit_bad_input);
    });
}

void print_keys() {
    for (const KeyDef &k : case_schema())
        say("{:34} {:20} {:8} default {:24} {}\n", k.path, type_name(k.type), k.unit, k.default_toml, k.help);
}

} // namespace aedem
