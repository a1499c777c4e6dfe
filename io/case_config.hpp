#pragma once
// A case file read against the key table: every key typed, range-checked and
// located (file:line:column), defaults filled in, `--set key=value` applied.
#include "io/case_schema.hpp"

#include <cstdint>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace aedem {

// Bad input: the message already names file, line, column and key.
struct CaseError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

struct ConfigValue {
    KeyType type = KeyType::real;
    double real = 0.0;
    std::int64_t integer = 0;
    bool boolean = false;
    std::string text;
    std::vector<double> reals;
    std::string where;  // "file:line:column", "--set", or "default"
    bool given = false; // set by the case or the command line
};

class CaseConfig final : public KeyValues {
  public:
    static CaseConfig load(const std::string &path, const std::vector<std::string> &overrides = {});
    // A case given as text (a script's dictionary): `path` names it in messages,
    // its folder is where relative paths start, and its stem is the default name.
    static CaseConfig parse(const std::string &text, const std::string &path,
                            const std::vector<std::string> &overrides = {});

    double real(const std::string &key) const override;
    std::int64_t integer(const std::string &key) const override;
    bool boolean(const std::string &key) const override;
    const std::string &text(const std::string &key) const override;
    const std::vector<double> &reals(const std::string &key) const override;
    bool given(const std::string &key) const override;
    // "file:line:column: key 'k'" for error messages about a key's value.
    std::string locate(const std::string &key) const;
    [[noreturn]] void fail(const std::string &key, const std::string &message) const override;
    // A key the binding leaves unread on purpose (another loading mode's): not reported by unread_keys().
    void set_aside(const std::string &key) const { read_.insert(key); }

    const std::string &path() const { return path_; }
    const std::string &case_text() const { return case_text_; }
    const std::string &name() const { return name_; }
    // The file sets no key and nothing was overridden: every value is its default (the paper's case).
    bool sets_nothing() const { return sets_nothing_; }
    // Every key with its final value, as TOML.
    std::string resolved_toml() const;
    // A path given in the case, resolved against the case file's folder.
    std::string resolve_path(const std::string &relative) const;
    // Keys of the table that no one has read yet (a binding that forgets a key shows here).
    std::vector<std::string> unread_keys() const;

  private:
    const ConfigValue &get(const std::string &key, KeyType type) const;
    std::string path_, case_text_, name_;
    bool sets_nothing_ = false;
    std::map<std::string, ConfigValue> values_;
    mutable std::set<std::string> read_;
    friend struct CaseLoader;
};

} // namespace aedem
