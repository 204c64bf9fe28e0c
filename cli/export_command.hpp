// `cavopt export`: plot-ready CSV from a results database.
#pragma once

#include <CLI/CLI.hpp>

namespace cavopt {
/// Registers the subcommand; *exit_code is set when it runs.
void AddExportCommand(CLI::App& app, int* exit_code);
}  // namespace cavopt
