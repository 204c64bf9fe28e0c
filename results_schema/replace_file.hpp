// Writing an output file so that a failure loses nothing: the text goes to
// "<path>.partial" beside it, which is renamed over the target only when
// complete. An earlier file of that name stays as it was until then.
#pragma once

#include <functional>
#include <ostream>
#include <string>

namespace cavopt {

/// Calls write(stream) on "<path>.partial", then renames it to `path`.
/// Throws std::runtime_error naming the file when it cannot be written;
/// an exception from `write` removes the partial file and propagates.
void ReplaceFile(const std::string& path, const std::function<void(std::ostream&)>& write);

}  // namespace cavopt
