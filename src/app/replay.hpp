// `covsim replay RUN`: the run folder RUN played back as one HTML page (io/replay_page.hpp),
// RUN/replay.html unless --out names another file.
#pragma once

#include <filesystem>

#include "covsim/app/command_line.hpp"

namespace covsim {

/// Adds `replay` (RUN [--out FILE] [--overwrite]) to `covsim`. Its run returns 0 once the page
/// is written whole (a temporary sibling renamed into place); bad input, exit 2: RUN is no run
/// folder, one of its files is missing or does not read, FILE exists without --overwrite, or
/// FILE lies in a run folder (RUN's or another) whose marker lists another size for it, or
/// lists no such file: covsim would no longer take that folder for its own.
Subcommand add_replay_command(CLI::App& covsim);

/// Writes the page of the run folder `run` to `file` whole, its robots in covsim's palette
/// (as in the videos and heatmaps); throws ReplayInputError (io/replay_page.hpp) when a file
/// of the run is missing or does not read.
void write_replay_page(const std::filesystem::path& run, const std::filesystem::path& file);

}  // namespace covsim
