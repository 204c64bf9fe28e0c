// SHA-256 (FIPS 180-4), used for the stable identity of a case and the hash
// of a study file. No crypto library is among the project's dependencies and
// the hash must not change between machines or versions, so it is here.
#pragma once

#include <string>
#include <string_view>

namespace cavopt {

/// Lower-case hex SHA-256 digest of `data`.
std::string Sha256Hex(std::string_view data);

}  // namespace cavopt
