#include "io/figures.hpp"

#include <fmt/format.h>

#include <spawn.h>
#include <sys/wait.h>

#include <cstdio>
#include <vector>

extern char **environ;

namespace aedem {

int plot_figures(const std::string &folder, const std::string &only) {
    const std::string python = "/usr/bin/python3";
    const std::string script = std::string(AEDEM_PYTHON_DIR) + "/plot.py";
    std::vector<std::string> args{python, script, folder};
    if (!only.empty()) {
        args.push_back("--only");
        args.push_back(only);
    }
    std::vector<char *> argv;
    for (std::string &a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    std::fflush(stdout);
    pid_t pid = 0;
    if (posix_spawn(&pid, python.c_str(), nullptr, nullptr, argv.data(), environ) != 0) {
        fmt::print(stderr, "aedem: cannot start {} for the figures (install python3-matplotlib python3-h5py)\n", python);
        return 127;
    }
    int status = 0;
    if (waitpid(pid, &status, 0) < 0) return 127;
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128;
}

} // namespace aedem
