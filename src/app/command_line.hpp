// What every command of `covsim` shares: the errors that make bad input exit 2, the one place
// where whatever a command throws becomes its exit status and message, and the shape in which
// a command is handed to the command line (src/app/cli.cpp). Free of CLI11, so that the
// commands' own headers, and what includes them, do not pull it in.
#pragma once

#include <exception>
#include <functional>
#include <iosfwd>
#include <stdexcept>
#include <string>
#include <vector>

namespace CLI {
class App;
}  // namespace CLI

namespace covsim {

/// A bad command line: exit 2, with a hint to the command's --help.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Input that is well typed but refused once looked at (a folder that holds no run): exit 2,
/// without the hint, which would not help.
struct BadInput : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// A command of covsim: its options, bound on `app` (a subcommand of the command line's
/// CLI::App), and what runs it once they are parsed, returning the exit status.
struct Subcommand {
  CLI::App* app = nullptr;
  std::function<int(std::ostream& out, std::ostream& err)> run;
};

/// The exit status of `covsim <command>` that ended by throwing `e`, said on `err` as
/// `covsim <command>: ...` (`covsim: ...` when no command was chosen): 2 for bad input
/// (UsageError, with `covsim: see 'covsim <command> --help'`; SceneError; BadInput;
/// OutputRefused), 1 for anything else (the run failed).
int exit_status(const std::string& command, const std::exception_ptr& e, std::ostream& err);

/// The candidate that `word` is most likely a typo of (a letter wrong, missing, extra or two
/// swapped; or the start of it), or empty when none is close. Leading dashes are ignored.
std::string did_you_mean(const std::string& word, const std::vector<std::string>& candidates);

}  // namespace covsim
