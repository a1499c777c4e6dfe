#pragma once
// Append-only log of bond breaks (model.md §6). Every bond breaks at most once, so
// storage for all of them is reserved up front and an atomic cursor makes
// appends lock-free and safe from inside an OpenMP parallel region.
#include <algorithm>
#include <atomic>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "core/vec3.hpp"

namespace aedem {

enum class BreakMode : std::uint8_t { tensile = 0, shear = 1 };

struct BreakRecord {
    std::int64_t step;
    double time;        // s
    std::uint32_t bond; // permanent bond id
    std::uint32_t i, j; // permanent particle ids
    double x, y, z;     // bond centre (m)
    BreakMode mode;
    double sigma, tau; // effective stresses at the break (Pa)
    double energy;     // strain energy released: bond energy just before the break (J)
    Vec3d force;       // force the bond exerted on j just before the break, dashpots excluded (N)
    Vec3d branch;      // x_j - x_i at the break (m): with `force`, the force dipole the break removes
};

class BreakLog {
  public:
    BreakLog() = default;
    BreakLog(const BreakLog &o) : records_(o.records_), cursor_(o.cursor_.load()) {}
    BreakLog &operator=(const BreakLog &o) {
        records_ = o.records_;
        cursor_.store(o.cursor_.load());
        return *this;
    }
    void reserve(std::size_t capacity) {
        records_.assign(capacity, BreakRecord{});
        cursor_.store(0, std::memory_order_relaxed);
    }
    void append(const BreakRecord &r) {
        const std::size_t slot = cursor_.fetch_add(1, std::memory_order_relaxed);
        if (slot >= records_.size())
            throw std::logic_error("break log overflow: more breaks than bonds");
        records_[slot] = r;
    }
    // Orders the records appended since `from` by bond id, so that the log
    // does not depend on which thread appended first.
    void sort_since(std::size_t from) {
        std::sort(records_.begin() + static_cast<std::ptrdiff_t>(from),
                  records_.begin() + static_cast<std::ptrdiff_t>(size()),
                  [](const BreakRecord &a, const BreakRecord &b) { return a.bond < b.bond; });
    }
    // Replaces the log with `records` (restoring a checkpoint); capacity unchanged.
    void restore(const std::vector<BreakRecord> &records) {
        if (records.size() > records_.size())
            throw std::logic_error("break log restore: more records than capacity");
        std::copy(records.begin(), records.end(), records_.begin());
        cursor_.store(records.size(), std::memory_order_release);
    }
    // Replaces the records from `from` on with `records` (a step's breaks
    // merged from several logs); outside any parallel region.
    void replace_since(std::size_t from, const std::vector<BreakRecord> &records) {
        if (from > size() || from + records.size() > records_.size())
            throw std::logic_error("break log: replacing beyond the records or the capacity");
        std::copy(records.begin(), records.end(), records_.begin() + static_cast<std::ptrdiff_t>(from));
        cursor_.store(from + records.size(), std::memory_order_release);
    }
    std::size_t capacity() const { return records_.size(); }
    std::size_t size() const { return cursor_.load(std::memory_order_acquire); }
    const BreakRecord &operator[](std::size_t k) const { return records_[k]; }

  private:
    std::vector<BreakRecord> records_;
    std::atomic<std::size_t> cursor_{0};
};

} // namespace aedem
