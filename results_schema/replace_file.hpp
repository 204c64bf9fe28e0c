// Writing an output file so that a failure loses nothing and the output
// lands nowhere else (issue 33): the text goes to a new file beside the
// target, created exclusively under a unique name (never opened through a
// symlink, never shared by two writers), renamed over the target only when
// complete. An earlier file of that name stays as it was until then.
// Refused before anything is written: a target that is a symbolic link or
// exists and is not a regular file (a device, a FIFO, a folder), and a
// target that is one of the protected inputs or of their companion files
// (`-wal`, `-shm`, `-journal`, `.lock`), by name or by identity.
#pragma once

#include <functional>
#include <ostream>
#include <string>
#include <vector>

namespace cavopt {

/// Calls write(stream) on a fresh "<path>.partial-XXXXXX" beside `path`,
/// then renames it to `path`. Throws std::runtime_error naming the file when
/// it cannot or must not be written (see above; `protected_inputs` are the
/// databases the output is made from); an exception from `write` removes
/// the partial file and propagates.
void ReplaceFile(const std::string& path, const std::function<void(std::ostream&)>& write,
                 const std::vector<std::string>& protected_inputs = {});

/// Throws std::runtime_error if ReplaceFile would refuse `path` (the check
/// alone, for a command that wants to fail before its work).
void CheckOutputPath(const std::string& path, const std::vector<std::string>& protected_inputs);

}  // namespace cavopt
