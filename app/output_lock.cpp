#include "app/output_lock.hpp"

#include "io/case_config.hpp"

#include <fmt/format.h>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace aedem {

namespace {

std::string read_holder(int fd) {
    char buffer[512] = {};
    const ssize_t n = pread(fd, buffer, sizeof buffer - 1, 0);
    std::string s = n > 0 ? std::string(buffer, static_cast<std::size_t>(n)) : std::string();
    while (!s.empty() && (s.back() == '\n' || s.back() == '\0'))
        s.pop_back();
    return s.empty() ? "another aedem process" : s;
}

} // namespace

OutputLock::OutputLock(const std::string &folder, const std::string &what) {
    const std::string path = folder + "/.aedem.lock";
    fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0)
        throw CaseError(fmt::format("{}: cannot open the folder's lock file: {}", path, std::strerror(errno)));
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
        const int err = errno;
        const std::string holder = err == EWOULDBLOCK ? read_holder(fd_) : std::string();
        ::close(fd_);
        fd_ = -1;
        if (err == EWOULDBLOCK)
            throw CaseError(fmt::format(
                "{}: in use by {}; wait for it to end or stop it (one writer per output folder)", folder, holder));
        throw CaseError(fmt::format("{}: cannot lock: {}", path, std::strerror(err)));
    }
    const std::string line = fmt::format("PID {} ({})\n", ::getpid(), what);
    if (::ftruncate(fd_, 0) != 0 || ::pwrite(fd_, line.data(), line.size(), 0) != static_cast<ssize_t>(line.size())) {
        // the lock holds without the note; the next writer reads "another aedem process"
    }
}

std::string OutputLock::holder(const std::string &folder) {
    const std::string path = folder + "/.aedem.lock";
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0)
        return {};
    // a shared lock is refused while a writer holds its exclusive one; taken, it goes with the descriptor
    const std::string who = ::flock(fd, LOCK_SH | LOCK_NB) != 0 ? read_holder(fd) : std::string();
    ::close(fd);
    return who;
}

OutputLock::~OutputLock() {
    if (fd_ >= 0)
        ::close(fd_);
}

} // namespace aedem
