// Argument parsing shared by the commands of `covsim`: every command reports a bad argument
// the same way (UsageError, exit 2).
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace covsim {

/// A bad command line: exit 2, with the command's usage hint.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// The value after option args[i]; advances i. Throws UsageError when there is none.
std::string need_value(const std::vector<std::string>& args, std::size_t& i);

/// A decimal integer in [min, max] given to option `opt`.
int parse_int(const std::string& opt, const std::string& v, int min, int max);

/// `--name=VALUE` as `--name VALUE` for the options in `valued`; any other `--name=...` is an
/// error (that option takes no value).
std::vector<std::string> split_equals(const std::vector<std::string>& args,
                                      const std::vector<std::string>& valued);

}  // namespace covsim
