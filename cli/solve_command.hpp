// `cavopt solve`: one case from the command line.
#pragma once

#include <CLI/CLI.hpp>

namespace cavopt {
/// Registers the subcommand; *exit_code is set when it runs.
void AddSolveCommand(CLI::App& app, int* exit_code);
}  // namespace cavopt
