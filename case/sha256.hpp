// SHA-256 (FIPS 180-4) of a text: the stable identity of a case and the hash
// of a study file. Computed by Nettle (Debian's nettle-dev), a maintained
// implementation; the digest is the standard one, so it never changes
// between machines or versions.
#pragma once

#include <string>
#include <string_view>

namespace cavopt {

/// Lower-case hex SHA-256 digest of `data`.
std::string Sha256Hex(std::string_view data);

}  // namespace cavopt
