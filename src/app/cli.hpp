// The command line of `covsim`. Parses arguments and runs; main() only forwards to it.
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

namespace covsim {

/// Exit codes: 0 success, 1 run failure (I/O, disk), 2 bad input (usage or scene file).
int cli_main(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

}  // namespace covsim
