#include "app/figures.hpp"

#include "io/console.hpp"

#include <fmt/format.h>

#include "app/stop_signal.hpp"

#include <csignal>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <vector>

extern char **environ;

namespace aedem {

namespace {

bool executable(const std::string &path) {
    return !path.empty() && access(path.c_str(), X_OK) == 0;
}

int run_python(std::vector<std::string> args, const ScriptHost &host = {}) {
    const std::string python = python_interpreter(host);
    args.insert(args.begin(), python);
    std::vector<char *> argv;
    for (std::string &a : args)
        argv.push_back(a.data());
    argv.push_back(nullptr);
    std::fflush(stdout);
    pid_t pid = 0;
    // spawnp: a bare "python3" is looked up on PATH
    if (posix_spawnp(&pid, python.c_str(), nullptr, nullptr, argv.data(), environ) != 0) {
        say_to(stderr, "aedem: cannot start {} for the figures (install python3-matplotlib python3-h5py)\n", python);
        return 127;
    }
    // polled, so a stop request (SIGTERM to aedem alone) ends the script too
    int status = 0;
    bool stopped = false;
    for (;;) {
        const pid_t done = waitpid(pid, &status, WNOHANG);
        if (done == pid)
            break;
        if (done < 0)
            return 127;
        if (!stopped && stop_requested()) {
            kill(pid, SIGTERM);
            stopped = true;
        }
        usleep(20000);
    }
    if (stopped)
        return script_stopped;
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128;
}

} // namespace

std::string scripts_folder(const ScriptHost &host) {
    if (!host.tools.empty())
        return host.tools;
    std::error_code ec;
    const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
    if (!ec) {
        const std::filesystem::path installed = self.parent_path() / AEDEM_TOOLS_FROM_BINARY;
        if (std::filesystem::is_regular_file(installed / "plot.py", ec))
            return installed.lexically_normal().string();
    }
    return AEDEM_SOURCE_TOOLS;
}

std::string python_interpreter(const ScriptHost &host) {
    if (!host.python.empty())
        return host.python;
    if (const char *env = std::getenv("AEDEM_PYTHON"); env && *env)
        return env;
    if (executable(AEDEM_CONFIGURED_PYTHON))
        return AEDEM_CONFIGURED_PYTHON;
    return "python3";
}

int plot_figures(const std::string &folder, const std::string &only, const ScriptHost &host) {
    std::vector<std::string> args{scripts_folder(host) + "/plot.py", folder};
    if (!only.empty()) {
        args.push_back("--only");
        args.push_back(only);
    }
    return run_python(args, host);
}

int run_with_self(const std::string &script, const std::vector<std::string> &args) {
    // the tool runs this very binary
    const std::string self = std::filesystem::read_symlink("/proc/self/exe").string();
    std::vector<std::string> all{scripts_folder() + "/" + script, self};
    all.insert(all.end(), args.begin(), args.end());
    return run_python(all);
}

int run_study(const std::string &study, const std::string &out_dir) {
    std::vector<std::string> args{study};
    if (!out_dir.empty()) {
        args.push_back("--out");
        args.push_back(out_dir);
    }
    return run_with_self("study.py", args);
}

} // namespace aedem
