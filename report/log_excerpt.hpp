// The end of a text file (an Ipopt log): what a failed case's reader needs
// first, without putting a whole log into the report.
#pragma once

#include <string>

namespace cavopt {

/// The last `max_lines` lines of `path`, read from its last `max_bytes`
/// bytes at most; "" with *found = false when the file cannot be read.
std::string LogExcerpt(const std::string& path, int max_lines, bool* found,
                       long max_bytes = 64 * 1024);

}  // namespace cavopt
