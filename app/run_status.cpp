#include "app/run_status.hpp"

#include "app/output_lock.hpp"
#include "app/run_setup.hpp"
#include "io/case_config.hpp"
#include "io/checkpoint.hpp"
#include "io/console.hpp"
#include "io/h5_writer.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <unistd.h>

#include <cmath>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <optional>

namespace aedem {

namespace {

std::string status_path(const std::string &folder) {
    return folder + "/status.toml";
}

std::int64_t unix_now() {
    return static_cast<std::int64_t>(std::time(nullptr));
}

// A TOML basic string, also a JSON string: quotes, backslashes and control characters escaped.
std::string quoted(const std::string &s) {
    std::string out = "\"";
    for (const char c : s) {
        if (c == '"' || c == '\\')
            out += {'\\', c};
        else if (static_cast<unsigned char>(c) < 0x20)
            out += fmt::format("\\u{:04x}", static_cast<unsigned>(static_cast<unsigned char>(c)));
        else
            out += c;
    }
    return out + "\"";
}

void write_record(const std::string &folder, const RunRecord &r) {
    const std::string path = status_path(folder), partial = path + ".partial";
    {
        std::ofstream f(partial, std::ios::binary | std::ios::trunc);
        f << "# written by the run for `aedem status`; replaced at its samples and at its end\n"
          << "state = " << quoted(r.state) << "\ncase = " << quoted(r.case_path) << "\nversion = " << quoted(r.version)
          << "\ncommand = " << quoted(r.command) << "\npid = " << r.pid << "\nstep = " << r.step
          << "\nsteps_total = " << r.steps_total << "\nfirst_step = " << r.first_step
          << fmt::format("\nstrain = {:.17g}\ntime = {:.17g}\n", r.strain, r.time) << "breaks = " << r.breaks
          << "\nevents = " << r.events
          << fmt::format("\nwall_before = {:.6f}\nprocess_seconds = {:.6f}\nsteps_per_second = {:.6g}\n"
                         "eta_seconds = {:.6g}\n",
                         r.wall_before, r.process_seconds, r.steps_per_second, r.eta_seconds)
          << "updated = " << r.updated << "\n";
        if (!f)
            return; // the run's results matter more than its status note: a full disk costs only the note
    }
    std::error_code ec;
    std::filesystem::rename(partial, path, ec);
}

std::optional<RunRecord> read_record(const std::string &folder) {
    const std::string path = status_path(folder);
    if (!std::filesystem::exists(path))
        return std::nullopt;
    toml::table t;
    try {
        t = toml::parse_file(path);
    } catch (const toml::parse_error &e) {
        throw CaseError(fmt::format("{}:{}: not a status record: {}", path, e.source().begin.line, e.description()));
    }
    RunRecord r;
    r.state = t["state"].value_or(std::string("unknown"));
    r.case_path = t["case"].value_or(std::string());
    r.version = t["version"].value_or(std::string());
    r.command = t["command"].value_or(std::string());
    r.pid = t["pid"].value_or(0L);
    r.step = t["step"].value_or(std::int64_t{0});
    r.steps_total = t["steps_total"].value_or(std::int64_t{0});
    r.first_step = t["first_step"].value_or(std::int64_t{0});
    r.strain = t["strain"].value_or(0.0);
    r.time = t["time"].value_or(0.0);
    r.breaks = static_cast<std::size_t>(t["breaks"].value_or(std::int64_t{0}));
    r.events = t["events"].value_or(std::int64_t{-1});
    r.wall_before = t["wall_before"].value_or(0.0);
    r.process_seconds = t["process_seconds"].value_or(0.0);
    r.steps_per_second = t["steps_per_second"].value_or(0.0);
    r.eta_seconds = t["eta_seconds"].value_or(0.0);
    r.updated = t["updated"].value_or(std::int64_t{0});
    return r;
}

std::string duration(double s) {
    if (!std::isfinite(s) || s < 0.0)
        return "unknown";
    if (s < 120.0)
        return fmt::format("{:.0f} s", s);
    if (s < 7200.0)
        return fmt::format("{:.0f} min {:.0f} s", std::floor(s / 60.0), std::fmod(s, 60.0));
    return fmt::format("{:.0f} h {:.0f} min", std::floor(s / 3600.0), std::floor(std::fmod(s, 3600.0) / 60.0));
}

// What became of the run: running, completed, interrupted, stopped, killed.
struct Verdict {
    std::string kind, detail, next;
};

Verdict judge(const std::string &folder, const RunRecord &r, const std::string &holder) {
    const std::string cpath = setup::checkpoint_path(folder);
    const bool checkpoint = std::filesystem::exists(cpath);
    std::string resume = checkpoint ? fmt::format("continue with: aedem resume {}", folder) : std::string();
    if (checkpoint && holder.empty()) {
        try {
            resume += fmt::format(" (its checkpoint is at step {})", read_checkpoint(cpath).identity.step);
        } catch (const H5Error &) {
            resume += " (its checkpoint cannot be read: resume says why)";
        }
    }
    if (!holder.empty())
        return {"running", fmt::format("{} holds the folder", holder), ""};
    if (r.state == "running")
        return {"killed",
                fmt::format("the record says running but no process holds the folder: the run was killed or "
                            "crashed (last record {} ago)",
                            duration(static_cast<double>(unix_now() - r.updated))),
                checkpoint ? resume : "no checkpoint: run the case again"};
    if (r.state == "completed")
        return {"completed", "the run reached its end", ""};
    if (r.state.rfind("interrupted", 0) == 0)
        return {"interrupted", r.state, resume};
    return {"stopped", r.state, resume};
}

std::string json_number(double v) {
    return std::isfinite(v) ? fmt::format("{:.9g}", v) : "null";
}

} // namespace

StatusWriter::StatusWriter(std::string folder, RunRecord base)
    : folder_(std::move(folder)), r_(std::move(base)), start_(std::chrono::steady_clock::now()), last_(start_) {
    r_.pid = static_cast<long>(::getpid());
    last_step_ = r_.first_step = r_.step;
    r_.state = "running";
    r_.updated = unix_now();
    write_record(folder_, r_);
}

void StatusWriter::update(std::int64_t step, double strain, double time, std::size_t breaks, bool now_anyway) {
    const auto now = std::chrono::steady_clock::now();
    const double since = std::chrono::duration<double>(now - last_).count();
    if (since < 1.0 && !now_anyway)
        return;
    if (since > 0.0 && step > last_step_)
        r_.steps_per_second = static_cast<double>(step - last_step_) / since;
    last_ = now;
    last_step_ = step;
    r_.step = step;
    r_.strain = strain;
    r_.time = time;
    r_.breaks = breaks;
    r_.process_seconds = std::chrono::duration<double>(now - start_).count();
    r_.eta_seconds = r_.steps_per_second > 0.0 && step < r_.steps_total
                         ? static_cast<double>(r_.steps_total - step) / r_.steps_per_second
                         : 0.0;
    r_.updated = unix_now();
    write_record(folder_, r_);
}

void StatusWriter::ended(const std::string &state, std::int64_t step, double strain, double time, std::size_t breaks) {
    update(step, strain, time, breaks, true);
    r_.state = state;
    r_.eta_seconds = 0.0;
    write_record(folder_, r_);
}

void record_events(const std::string &folder, std::size_t events) {
    std::optional<RunRecord> r;
    try {
        r = read_record(folder);
    } catch (const CaseError &) {
        return;
    }
    if (!r)
        return;
    r->events = static_cast<std::int64_t>(events);
    r->updated = unix_now();
    write_record(folder, *r);
}

int print_status(const std::string &folder, bool json) {
    namespace fs = std::filesystem;
    if (!fs::is_directory(folder))
        throw CaseError(fmt::format("{}: no such folder", folder));
    const std::optional<RunRecord> found = read_record(folder);
    if (!found)
        throw CaseError(fmt::format("{}: no status.toml: not the folder of an aedem run (or of one from before "
                                    "aedem recorded its status; its results.h5 holds the status attribute)",
                                    folder));
    const RunRecord &r = *found;
    const std::string holder = OutputLock::holder(folder);
    const Verdict v = judge(folder, r, holder);
    const double pct =
        r.steps_total > 0 ? 100.0 * static_cast<double>(r.step) / static_cast<double>(r.steps_total) : 100.0;
    const double age = static_cast<double>(unix_now() - r.updated);
    const double wall = r.wall_before + r.process_seconds;
    if (json) {
        say("{{\"folder\": {}, \"state\": {}, \"detail\": {}, \"next\": {}, \"case\": {}, \"version\": {}, "
            "\"command\": {}, \"pid\": {}, \"step\": {}, \"steps_total\": {}, \"percent\": {}, \"strain\": {}, "
            "\"time\": {}, \"breaks\": {}, \"events\": {}, \"steps_per_second\": {}, \"eta_seconds\": {}, "
            "\"wall_seconds\": {}, \"record_age_seconds\": {}}}\n",
            quoted(folder), quoted(v.kind), quoted(v.detail), quoted(v.next), quoted(r.case_path), quoted(r.version),
            quoted(r.command), r.pid, r.step, r.steps_total, json_number(pct), json_number(r.strain),
            json_number(r.time), r.breaks, r.events >= 0 ? fmt::format("{}", r.events) : std::string("null"),
            json_number(v.kind == "running" ? r.steps_per_second : 0.0),
            json_number(v.kind == "running" ? r.eta_seconds : 0.0), json_number(wall), json_number(age));
        return 0;
    }
    say("run             {} (case {}, aedem {})\n", folder, r.case_path, r.version);
    say("state           {}: {}\n", v.kind, v.detail);
    say("progress        step {} of {} ({:.1f} %), strain {:.5f}, t = {:.6g} s (recorded {} ago)\n", r.step,
        r.steps_total, pct, r.strain, r.time, duration(age));
    if (v.kind == "running")
        say("rate            {:.0f} steps/s over the last record's interval; ETA {} (wall time, at that rate)\n",
            r.steps_per_second, duration(r.eta_seconds));
    say("wall time       {} so far{}\n", duration(wall),
        r.wall_before > 0.0 ? fmt::format(" ({} before the last resume)", duration(r.wall_before)) : std::string());
    if (r.events >= 0)
        say("AE              {} breaks, {} events\n", r.breaks, r.events);
    else
        say("AE              {} breaks so far; events are clustered by the analysis when the run ends\n", r.breaks);
    if (!v.next.empty())
        say("next            {}\n", v.next);
    return 0;
}

} // namespace aedem
