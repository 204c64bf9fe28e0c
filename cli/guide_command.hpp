// `cavopt guide`: one closed-loop guidance simulation (spec §10, Chapter 6).
#pragma once

#include <CLI/CLI.hpp>

namespace cavopt {
/// Registers the subcommand; *exit_code is set when it runs.
void AddGuideCommand(CLI::App& app, int* exit_code);
}  // namespace cavopt
