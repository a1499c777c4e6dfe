#pragma once
// Progress report: a live line on a terminal, plain periodic lines otherwise.
#include <chrono>
#include <cstdint>
#include <cstdio>

namespace aedem {

class Progress {
  public:
    Progress(std::int64_t total_steps, double plain_interval_seconds, std::FILE *out = stderr);
    void update(std::int64_t step, double strain);
    void finish(std::int64_t step, double strain);

  private:
    void print(std::int64_t step, double strain, bool final);
    std::int64_t total_;
    double plain_interval_;
    std::FILE *out_;
    bool terminal_;
    std::chrono::steady_clock::time_point start_, last_;
};

} // namespace aedem
