#include "app/progress.hpp"

#include "io/console.hpp"

#include <fmt/format.h>

#include <unistd.h>

#include <algorithm>

namespace aedem {

Progress::Progress(std::int64_t total, double plain_interval, std::FILE *out)
    : total_(total), plain_interval_(plain_interval), out_(out), terminal_(isatty(fileno(out)) != 0),
      start_(std::chrono::steady_clock::now()), last_(start_) {}

void Progress::update(std::int64_t step, double strain) {
    const auto now = std::chrono::steady_clock::now();
    const double since = std::chrono::duration<double>(now - last_).count();
    if (since < (terminal_ ? 0.5 : plain_interval_))
        return;
    last_ = now;
    print(step, strain, false);
}

void Progress::finish(std::int64_t step, double strain) {
    print(step, strain, true);
}

void Progress::print(std::int64_t step, double strain, bool final) {
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const double rate = elapsed > 0 ? static_cast<double>(step) / elapsed : 0.0;
    const double eta =
        rate > 0 && step < total_ ? static_cast<double>(total_ - step) / rate : 0.0; // cyclic: total is an estimate
    const double pct =
        total_ > 0 ? std::min(100.0, 100.0 * static_cast<double>(step) / static_cast<double>(total_)) : 100.0;
    const std::string line =
        fmt::format("step {}/{} ({:.1f}%)  strain {:.5f}  {:.0f} steps/s  elapsed {:.0f} s  ETA {:.0f} s", step, total_,
                    pct, strain, rate, elapsed, eta);
    if (terminal_)
        say_to(out_, "\r{}\x1b[K{}", line, final ? "\n" : "");
    else
        say_to(out_, "{}\n", line);
    std::fflush(out_);
}

} // namespace aedem
