#pragma once
// The typed key table of case files: every key a case may set, with its type,
// unit, allowed range and default. Anything not in this table is an error.
#include <string>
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

const std::vector<KeyDef> &case_schema();
const KeyDef *find_key(const std::string &path);
// The key a misspelt path most likely means ("" when none is close): for "did you mean".
std::string did_you_mean(const std::string &path);
// Whether `prefix` names a section (a table) of the schema.
bool is_section(const std::string &prefix);
const char *type_name(KeyType t);

} // namespace aedem
