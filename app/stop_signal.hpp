#pragma once
// SIGINT, SIGTERM, SIGHUP and SIGPIPE ask aedem to stop where it can keep what
// it has: the stepping loop finishes its step and writes a checkpoint, the
// analysis stops between its phases with its status left `running`, a
// figure script is terminated. The exit code is 4 in every case. A signal is
// the one thing a process gets from outside without asking, so the flag is
// the process's one piece of global state.
#include <atomic>

namespace aedem {

// Installs the handlers (idempotent; SA_RESTART, so system calls are not cut short).
void install_stop_handlers();
// Set once one of the signals arrived.
bool stop_requested();
const std::atomic<bool> &stop_flag();

} // namespace aedem
