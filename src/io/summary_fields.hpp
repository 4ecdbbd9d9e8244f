// The numbers of summary.json that `covsim report` reads, declared once: where each is in the
// summary, its name in results.csv and groups.csv, its label and unit in report.md, its
// meaning and the values it takes. The reader (run_results.cpp), the report, a test of the
// writer and docs/summary-reference.md all come from this table.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "covsim/core/statistics.hpp"
#include "covsim/io/run_results.hpp"

namespace covsim {

/// What a field's values are, which says how a group of runs merges it: a null is left out
/// of the group's statistics, and the mean's interval is cut to the values the kind takes.
enum class SummaryKind {
  time,      ///< s from the start, >= 0; null where the run never got there
  fraction,  ///< in [0, 1]
  count,     ///< a whole number >= 0
  amount,    ///< a real >= 0: a distance, an energy, a duration
  /// A real of either sign: a robot's centre inside an obstacle (the kinematic world lets it
  /// in) has a negative clearance.
  signed_real,
};

struct SummaryField {
  /// The keys from summary.json's top down; one key may hold a dot ("0.1%").
  std::vector<std::string> path;
  const char* name;   ///< results.csv's column and groups.csv's metric
  const char* label;  ///< report.md's words for it
  const char* unit;   ///< empty for a fraction or a count
  SummaryKind kind;
  const char* doc;
  std::optional<double> RunResult::*value;  ///< where read_run_result puts it
  /// False for a field added within schema 2: null where an earlier covsim did not write it.
  bool always_written = true;
};

/// The metrics a report merges over a group's runs, in results.csv's column order.
const std::vector<SummaryField>& summary_metrics();

/// The numbers that say what a run was asked for (its covered threshold, its r): read with
/// the metrics, but they group and annotate runs rather than being merged.
const std::vector<SummaryField>& summary_settings();

/// `path` joined with dots, as error messages and the reference name it
/// (coverage.time_to_E.0.1%).
std::string dotted(const SummaryField& f);

/// The values a field of `kind` can take, for its statistics.
ValueRange value_range(SummaryKind kind);

/// docs/summary-reference.md: every field of both tables with its path, kind, unit and meaning.
std::string summary_reference_markdown();

}  // namespace covsim
