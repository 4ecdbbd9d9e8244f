// `covsim clean`: removes what interrupted work left behind, and only that. A run killed
// before it could save (kill -9, a node lost) leaves a hidden staging folder; `--incomplete`
// also removes run folders marked interrupted or failed. Nothing without covsim's own marks
// is ever touched.
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

namespace covsim {

/// `covsim clean [DIR...] [--incomplete] [--dry-run]` after the word `clean` (default DIR:
/// output); returns the exit status. Throws UsageError for bad arguments.
int clean_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

}  // namespace covsim
