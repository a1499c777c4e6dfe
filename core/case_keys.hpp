#pragma once
// A case key as declared (path, type, unit, range, default, help) and the
// typed reading of a bound case's values. Declared here, below every layer,
// so that a part with keys of its own (a loading mode) declares and reads
// them in its own file; the case table (io/case_schema) gathers them.
#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace aedem {

enum class KeyType { real, integer, boolean, string, real_array };

struct KeyDef {
    std::string path; // "section.key"
    KeyType type;
    std::string unit; // SI unit, "1" for dimensionless, "" for none
    double min = -1e308, max = 1e308;
    bool min_exclusive = false;
    std::string default_toml;         // default value as a TOML literal
    std::vector<std::string> choices; // allowed strings (string keys), empty = any
    std::size_t array_length = 0;     // real_array: required length, 0 = any
    std::string help;
};

// The values of a case read against the table: typed, range-checked, with
// their defaults. fail() names the file, line and key.
class KeyValues {
  public:
    virtual ~KeyValues() = default;
    virtual double real(const std::string &key) const = 0;
    virtual std::int64_t integer(const std::string &key) const = 0;
    virtual bool boolean(const std::string &key) const = 0;
    virtual const std::string &text(const std::string &key) const = 0;
    virtual const std::vector<double> &reals(const std::string &key) const = 0;
    virtual bool given(const std::string &key) const = 0;
    [[noreturn]] virtual void fail(const std::string &key, const std::string &message) const = 0;
};

// Declarations in one line each.
namespace keys {

inline constexpr double unbounded = 1e308;

inline KeyDef real(std::string path, std::string unit, double lo, double hi, std::string def, std::string help,
                   bool lo_exclusive = false) {
    return KeyDef{std::move(path), KeyType::real, std::move(unit), lo, hi, lo_exclusive, std::move(def), {}, 0,
                  std::move(help)};
}
inline KeyDef positive(std::string path, std::string unit, double hi, std::string def, std::string help) {
    return real(std::move(path), std::move(unit), 0.0, hi, std::move(def), std::move(help), true);
}
inline KeyDef integer(std::string path, double lo, double hi, std::string def, std::string help) {
    return KeyDef{std::move(path), KeyType::integer, "1", lo, hi, false, std::move(def), {}, 0, std::move(help)};
}
inline KeyDef text(std::string path, std::string def, std::vector<std::string> choices, std::string help) {
    return KeyDef{std::move(path), KeyType::string,    "", -unbounded,     unbounded, false,
                  std::move(def),  std::move(choices), 0,  std::move(help)};
}
inline KeyDef flag(std::string path, std::string def, std::string help) {
    return KeyDef{std::move(path), KeyType::boolean, "", -unbounded, unbounded,
                  false,           std::move(def),   {}, 0,          std::move(help)};
}
inline KeyDef vec3(std::string path, std::string unit, double lo, double hi, std::string def, std::string help) {
    return KeyDef{std::move(path), KeyType::real_array, std::move(unit), lo, hi, false, std::move(def), {}, 3,
                  std::move(help)};
}
inline KeyDef reals(std::string path, std::string unit, double lo, double hi, bool lo_exclusive, std::string def,
                    std::string help) {
    return KeyDef{std::move(path), KeyType::real_array, std::move(unit), lo, hi, lo_exclusive, std::move(def), {}, 0,
                  std::move(help)};
}

} // namespace keys

} // namespace aedem
