#pragma once
// The typed key table of case files: every key a case may set, with its type,
// unit, allowed range and default. Anything not in this table is an error.
// A loading mode declares its own keys (sim/protocols/), gathered here.
#include "core/case_keys.hpp"

#include <string>
#include <vector>

namespace aedem {

const std::vector<KeyDef> &case_schema();
const KeyDef *find_key(const std::string &path);
// The key a misspelt path most likely means ("" when none is close): for "did you mean".
std::string did_you_mean(const std::string &path);
// Whether `prefix` names a section (a table) of the schema.
bool is_section(const std::string &prefix);
const char *type_name(KeyType t);

} // namespace aedem
