// `covsim clean`: removes what interrupted work left behind, and only that. A run killed
// before it could save (kill -9, a node lost) leaves a hidden staging folder; `--incomplete`
// also removes run folders marked interrupted or failed. Nothing without covsim's own marks
// is ever touched.
#pragma once

#include "covsim/app/command_line.hpp"

namespace covsim {

/// Adds `clean` ([DIR...] [--incomplete] [--dry-run], default DIR: output) to `covsim`. Its
/// run returns 0, and throws UsageError for a DIR that is not a folder or is too wide to
/// clean, before anything is removed.
Subcommand add_clean_command(CLI::App& covsim);

}  // namespace covsim
