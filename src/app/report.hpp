// `covsim report DIR...`: merges every run folder below the given folders (the runs of a
// sweep, of many seeds) into one report folder: results.csv (a row per run), groups.csv
// (statistics per group of seeds), plots across the seeds and report.md putting them
// together. Complete runs are grouped; interrupted and failed ones are listed, never
// averaged in; folders that cannot be read are listed with the reason. The report folder is
// staged and renamed into place whole, with the marker .covsim-report (kReportFolder): it
// replaces an earlier report and nothing else.
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

namespace covsim {

/// `covsim report ...` after the word `report`: DIR... [--out DIR] [--quiet] [-h|--help].
/// Returns the exit status: 0 the report is written, 1 an I/O failure (nothing replaced),
/// 2 bad input (usage, a DIR that is missing or a file or holds no run folder, no run of
/// summary schema 2, an --out that is not new, empty or an earlier report), said on `err`.
int report_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

}  // namespace covsim
