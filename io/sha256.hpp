#pragma once
// SHA-256 of a text (OpenSSL's libcrypto): the case text's fingerprint stored
// in every output file and checked when a run is resumed.
#include <string>

namespace aedem {

std::string sha256_hex(const std::string &text);

} // namespace aedem
