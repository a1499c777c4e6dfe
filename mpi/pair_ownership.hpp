#pragma once
// Which rank computes a pair (a bond or a contact) whose particles two ranks
// hold: the owner of its particle with the lower id, so each pair is computed
// once whatever the decomposition, and its history (a bond's state, a
// contact's spring) lives with it there. Its force on the other particle, a
// ghost when another rank owns it, goes back through HaloExchange::return_forces.
#include "core/pair_owner.hpp"

#include <cstddef>
#include <cstdint>
#include <unordered_map>
#include <vector>

namespace aedem {

// The local index of every particle id a rank holds (owned and ghosts).
class LocalIndex {
  public:
    LocalIndex(const std::uint32_t *id, std::size_t n) {
        at_.reserve(n);
        for (std::size_t i = 0; i < n; ++i)
            at_.emplace(id[i], i);
    }
    // npos when this rank does not hold the particle
    std::size_t find(std::uint32_t id) const {
        const auto it = at_.find(id);
        return it == at_.end() ? npos : it->second;
    }
    static constexpr std::size_t npos = static_cast<std::size_t>(-1);

  private:
    std::unordered_map<std::uint32_t, std::size_t> at_;
};

} // namespace aedem
