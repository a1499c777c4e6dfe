#pragma once
// SIGINT, SIGTERM, SIGHUP and SIGPIPE ask aedem to stop where it can keep what
// it has: the stepping loop finishes its step and writes a checkpoint, the
// analysis stops between its phases with its status left `running`, a
// figure script is terminated. The exit code is 4 in every case. A signal is
// the one thing a process gets from outside without asking, so the flag is
// the process's one piece of global state.
#include <atomic>
#include <csignal>

namespace aedem {

// Installs the handlers (idempotent; SA_RESTART, so system calls are not cut short).
void install_stop_handlers();
// Set once one of the signals arrived.
bool stop_requested();
// A reader of stdout that went away is a SIGPIPE waiting for the next write, which may come only at the end of a
// run (the progress line goes to stderr): true, and the stop requested, once stdout is a pipe or socket whose
// reader has closed it.
bool stdout_reader_gone();
const std::atomic<bool> &stop_flag();
// Forgets a stop request that has been acted on (a host process, such as a Python
// interpreter, that goes on after its run was interrupted).
void clear_stop_request();

// The handlers for a scope only: a host process with its own (Python's SIGINT
// raising KeyboardInterrupt) gets them back when the scope ends.
class ScopedStopHandlers {
  public:
    ScopedStopHandlers();
    ~ScopedStopHandlers();
    ScopedStopHandlers(const ScopedStopHandlers &) = delete;
    ScopedStopHandlers &operator=(const ScopedStopHandlers &) = delete;

  private:
    struct sigaction saved_[4];
};

} // namespace aedem
