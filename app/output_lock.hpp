#pragma once
// One writer per output folder. Every command that writes into OUT (run,
// resume, analyze of a results.h5, plot) holds an exclusive lock on
// OUT/.aedem.lock for its whole life; a second writer is refused at once,
// naming the holder. The kernel drops the lock when the process ends in any
// way (kill -9 included), so a stale lock file never blocks.
#include <string>

namespace aedem {

class OutputLock {
  public:
    // Takes the lock or throws CaseError naming the holder's PID and command.
    // `what` is this process's command, written into the lock file for the
    // next one to read.
    OutputLock(const std::string &folder, const std::string &what);
    // The process holding OUT's lock ("PID n (command)"), or "" when none does (`aedem status`).
    static std::string holder(const std::string &folder);
    ~OutputLock();
    OutputLock(const OutputLock &) = delete;
    OutputLock &operator=(const OutputLock &) = delete;

  private:
    int fd_ = -1;
};

} // namespace aedem
