#pragma once
// Messages to the terminal that never throw. fmt::print throws when a write
// fails, and a reader that went away (`aedem run CASE | head -1`) must cost
// the run its progress lines only, not its checkpoint and results.
#include <fmt/format.h>

#include <cstdio>
#include <string>
#include <utility>

namespace aedem {

template <class... A> void say_to(std::FILE *f, fmt::format_string<A...> format, A &&...args) noexcept {
    try {
        const std::string s = fmt::format(format, std::forward<A>(args)...);
        std::fwrite(s.data(), 1, s.size(), f);
    } catch (...) {
    }
}

template <class... A> void say(fmt::format_string<A...> format, A &&...args) noexcept {
    say_to(stdout, format, std::forward<A>(args)...);
}

} // namespace aedem
