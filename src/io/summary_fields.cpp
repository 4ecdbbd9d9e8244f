#include "covsim/io/summary_fields.hpp"

#include <sstream>

namespace covsim {
namespace {

const char* kind_text(SummaryKind kind) {
  switch (kind) {
    case SummaryKind::time:
      return "time >= 0, null if never";
    case SummaryKind::fraction:
      return "fraction in [0, 1]";
    case SummaryKind::count:
      return "count >= 0";
    case SummaryKind::amount:
      return "real >= 0";
    case SummaryKind::signed_real:
      return "real";
  }
  return "real";
}

void table(std::ostream& md, const std::vector<SummaryField>& fields) {
  md << "| name | summary.json | label | kind | unit | meaning |\n"
     << "| --- | --- | --- | --- | --- | --- |\n";
  for (const SummaryField& f : fields) {
    md << "| `" << f.name << "` | `" << dotted(f) << "` | " << f.label << " | " << kind_text(f.kind)
       << " | " << f.unit << " | " << f.doc
       << (f.always_written ? "" : "; null in the summaries of a covsim before it") << " |\n";
  }
}

}  // namespace

const std::vector<SummaryField>& summary_metrics() {
  using K = SummaryKind;
  static const std::vector<SummaryField> fields = {
      {{"coverage", "time_to_covered"},
       "time_to_covered",
       "time to covered",
       "s",
       K::time,
       "first time E <= the run's `covered_threshold`",
       &RunResult::time_to_covered},
      {{"coverage", "time_to_E", "1%"},
       "time_to_E_1pct",
       "time to E <= 1 %",
       "s",
       K::time,
       "first time E <= 1 %",
       &RunResult::time_to_E_1pct},
      {{"coverage", "time_to_E", "0.1%"},
       "time_to_E_0.1pct",
       "time to E <= 0.1 %",
       "s",
       K::time,
       "first time E <= 0.1 %",
       &RunResult::time_to_E_tenth_pct},
      {{"coverage", "time_to_E", "0"},
       "time_to_E_0",
       "time to E = 0",
       "s",
       K::time,
       "first time no cell of D is left uncovered",
       &RunResult::time_to_E_zero},
      {{"coverage", "E_180"},
       "E_180",
       "E at 180 s",
       "",
       K::fraction,
       "E at t = 180 s, the comparisons' horizon; a run that stopped covered before holds its "
       "final E, one cut short otherwise is null",
       &RunResult::E_180,
       false},
      {{"coverage", "final_uncovered_fraction"},
       "final_uncovered_fraction",
       "final E",
       "",
       K::fraction,
       "E at the end of the run",
       &RunResult::final_uncovered_fraction},
      {{"safety", "min_pair_distance"},
       "min_pair_distance",
       "min pair distance",
       "m",
       K::amount,
       "the least distance between two robots' centres over the run; null with one robot",
       &RunResult::min_pair_distance},
      {{"safety", "min_obstacle_clearance"},
       "min_obstacle_clearance",
       "min obstacle clearance",
       "m",
       K::signed_real,
       "the least distance from a robot's centre to an obstacle's surface over the run, "
       "negative inside one; null without obstacles",
       &RunResult::min_obstacle_clearance},
      {{"safety", "contacts"},
       "contacts",
       "contacts",
       "",
       K::count,
       "times two bodies started touching (robot, obstacle or wall)",
       &RunResult::contacts},
      {{"safety", "violations"},
       "violations",
       "violations of r",
       "",
       K::count,
       "times a pair distance or an obstacle clearance fell below r",
       &RunResult::violations},
      {{"motion", "distance_travelled"},
       "distance",
       "distance travelled",
       "m",
       K::amount,
       "the path lengths of all robots together",
       &RunResult::distance,
       false},
      {{"motion", "control_energy"},
       "control_energy",
       "control energy",
       "(m^2 + rad^2)/s",
       K::amount,
       "the integral of u^2 + omega^2 of the applied commands over time, all robots together",
       &RunResult::control_energy,
       false},
      {{"sim_time"},
       "sim_time",
       "simulated time",
       "s",
       K::amount,
       "how far the run simulated (less than `time.duration` when it stopped covered or early)",
       &RunResult::sim_time},
      {{"wall_s"},
       "wall_s",
       "wall time",
       "s",
       K::amount,
       "wall-clock seconds from the run's start until it wrote its outputs",
       &RunResult::wall_s},
  };
  return fields;
}

const std::vector<SummaryField>& summary_settings() {
  static const std::vector<SummaryField> fields = {
      {{"coverage", "covered_threshold"},
       "covered_threshold",
       "covered at",
       "",
       SummaryKind::fraction,
       "the E at or below which the run counts as covered: the scene's `covered_threshold`",
       &RunResult::covered_threshold},
      {{"safety", "r"},
       "r",
       "r",
       "m",
       SummaryKind::amount,
       "the avoidance radius `avoidance.r`",
       &RunResult::r},
  };
  return fields;
}

std::string dotted(const SummaryField& f) {
  std::string out;
  for (const std::string& key : f.path) out += (out.empty() ? "" : ".") + key;
  return out;
}

ValueRange value_range(SummaryKind kind) {
  switch (kind) {
    case SummaryKind::fraction:
      return {0.0, 1.0};
    case SummaryKind::time:
    case SummaryKind::count:
    case SummaryKind::amount:
      return {0.0};
    case SummaryKind::signed_real:
      return {};
  }
  return {};
}

std::string summary_reference_markdown() {
  std::ostringstream md;
  md << "# summary.json reference\n\n"
     << "Generated from the field table in `src/io/summary_fields.cpp` (`covsim "
        "summary-reference`\n"
     << "prints it; a test fails when this file and the table disagree, another when a run's\n"
     << "`summary.json` lacks one of its fields). These are the numbers of a run's "
        "`summary.json`\n"
     << "(schema 2) that `covsim report` reads ([Sweeps and reports](sweeps-and-reports.md#"
        "reports));\n"
     << "[What a run gives](getting-started.md#what-a-run-gives) describes the rest of the "
        "file. A\n"
     << "summary.json path joins the keys with dots: `coverage.time_to_E.0.1%` is the key "
        "`0.1%` in\n"
     << "`coverage.time_to_E`. Null is JSON's null, an empty cell in the CSV files.\n\n"
     << "## Metrics\n\n"
     << "Each is a column of `results.csv`, in this order, and a `metric` of `groups.csv`, "
        "merged\n"
     << "over a group's complete runs: a run where it is null is left out (a time is over the "
        "runs\n"
     << "that got there), and the mean's 95 % interval is cut to the values of its kind.\n\n";
  table(md, summary_metrics());
  md << "\n## Run settings\n\n"
     << "What a run was asked for, not merged: `covered_threshold` is a column of `results.csv` "
        "and\n"
     << "`groups.csv` and sets groups apart (runs covered at different E are never one group); "
        "`r` is\n"
     << "the dashed line of the minimum pair distance plot.\n\n";
  table(md, summary_settings());
  return md.str();
}

}  // namespace covsim
