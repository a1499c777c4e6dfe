#include "app/stop_signal.hpp"

#include <csignal>

#include <poll.h>
#include <sys/stat.h>
#include <unistd.h>

namespace aedem {

namespace {
std::atomic<bool> flag{false};
static_assert(std::atomic<bool>::is_always_lock_free, "the signal handler needs a lock-free flag");
extern "C" void on_stop_signal(int) {
    flag.store(true);
}

constexpr int stop_signals[4] = {SIGINT, SIGTERM, SIGHUP, SIGPIPE};

void install(struct sigaction *saved) {
    struct sigaction action {};
    action.sa_handler = on_stop_signal;
    sigemptyset(&action.sa_mask);
    action.sa_flags = SA_RESTART;
    // a closed stdout (`aedem run CASE | head -1`) is a request to stop, not a silent death
    for (int k = 0; k < 4; ++k)
        sigaction(stop_signals[k], &action, saved ? &saved[k] : nullptr);
}
} // namespace

void install_stop_handlers() {
    install(nullptr);
}

ScopedStopHandlers::ScopedStopHandlers() {
    install(saved_);
}
ScopedStopHandlers::~ScopedStopHandlers() {
    for (int k = 0; k < 4; ++k)
        sigaction(stop_signals[k], &saved_[k], nullptr);
}

void clear_stop_request() {
    flag.store(false);
}

bool stop_requested() {
    return flag.load();
}

bool stdout_reader_gone() {
    struct stat st {};
    if (fstat(STDOUT_FILENO, &st) != 0 || !(S_ISFIFO(st.st_mode) || S_ISSOCK(st.st_mode)))
        return false;
    pollfd p{STDOUT_FILENO, POLLOUT, 0};
    if (poll(&p, 1, 0) != 1 || !(p.revents & (POLLERR | POLLHUP)))
        return false;
    flag.store(true);
    return true;
}
const std::atomic<bool> &stop_flag() {
    return flag;
}

} // namespace aedem
