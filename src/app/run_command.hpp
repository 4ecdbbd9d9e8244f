// `covsim run SCENE [options]`: its options and what runs a scene from them.
#pragma once

#include <string>
#include <vector>

#include "covsim/app/command_line.hpp"

namespace covsim {

/// Adds `run` to `covsim`. `args` is the whole command line after `covsim`, kept as the run's
/// provenance (summary.json's command_line).
Subcommand add_run_command(CLI::App& covsim, const std::vector<std::string>& args);

}  // namespace covsim
