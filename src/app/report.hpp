// `covsim report DIR...`: merges every run folder below the given folders (the runs of a
// sweep, of many seeds) into one report folder: results.csv (a row per run), groups.csv
// (statistics per group of seeds), plots across the seeds and report.md putting them
// together. Complete runs are grouped; interrupted and failed ones are listed, never
// averaged in; folders that cannot be read are listed with the reason. The report folder is
// staged and renamed into place whole, with the marker .covsim-report (kReportFolder): it
// replaces an earlier report and nothing else.
#pragma once

#include "covsim/app/command_line.hpp"

namespace covsim {

/// Adds `report` (DIR... [--out DIR] [--quiet]) to `covsim`. Its run returns 0 once the report
/// is written, and throws for an I/O failure (nothing replaced: exit 1) and for bad input
/// (exit 2: a DIR that is missing or a file or holds no run folder, no run of summary
/// schema 2, an --out that is not new, empty or an earlier report).
Subcommand add_report_command(CLI::App& covsim);

}  // namespace covsim
