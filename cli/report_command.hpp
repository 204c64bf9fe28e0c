// `cavopt report`: a results database as one self-contained HTML page.
#pragma once

#include <CLI/CLI.hpp>

namespace cavopt {
/// Registers the subcommand; *exit_code is set when it runs.
void AddReportCommand(CLI::App& app, int* exit_code);
}  // namespace cavopt
