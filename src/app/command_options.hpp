// The CLI11 side of covsim's commands, included only by the src/app files that define a
// command: value checks that word every command's messages alike, the help layout, and the
// translation of CLI11's parse errors into covsim's messages (which name the option and the
// value, and suggest what a mistyped name was meant to be).
#pragma once

#include <CLI/CLI.hpp>
#include <memory>
#include <string>

namespace covsim {

/// A decimal integer in [min, max]; otherwise `'0' is not an integer in [1, 256]`.
CLI::Validator integer_in(int min, int max);

/// A folder to write: any name but the empty one.
CLI::Validator folder_name();

/// The help of every command: `usage: covsim CMD ARGS [options]` first, the description,
/// the arguments and options, the footer (exit statuses). A command's description starts
/// with its one-line summary, which `covsim --help` lists; its own help shows the rest.
std::shared_ptr<CLI::Formatter> help_formatter();

/// The command that parsing `covsim` (the root App) chose, also after a failed parse, or
/// nullptr when none was.
const CLI::App* chosen_command(const CLI::App& covsim);

/// What was wrong with a command line that `covsim` failed to parse, in covsim's words (the
/// option or argument named, with its value, and the closest name suggested for an unknown
/// command or option), and the command whose --help tells more (empty: covsim's own).
struct UsageProblem {
  std::string command, message;
};
UsageProblem usage_problem(const CLI::App& covsim, const CLI::ParseError& e);

}  // namespace covsim
