// `cavopt merge` and `cavopt submit`: a study beyond one machine (issue 14),
// as shards merged into one database, on a Slurm cluster or by hand.
#pragma once

#include <CLI/CLI.hpp>

namespace cavopt {
/// Registers the subcommands; *exit_code is set when one runs.
void AddClusterCommands(CLI::App& app, int* exit_code);
}  // namespace cavopt
