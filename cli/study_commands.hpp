// `cavopt validate`, `cavopt plan`, `cavopt run`, `cavopt status` and the
// internal `cavopt worker`: study files into a results database.
#pragma once

#include <CLI/CLI.hpp>

namespace cavopt {
/// Registers the subcommands; *exit_code is set when one runs.
void AddStudyCommands(CLI::App& app, int* exit_code);
}  // namespace cavopt
