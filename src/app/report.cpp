#include "covsim/app/report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <optional>
#include <ostream>
#include <set>
#include <sstream>
#include <tuple>

#include "covsim/app/command_options.hpp"
#include "covsim/core/statistics.hpp"
#include "covsim/io/output_dir.hpp"
#include "covsim/io/report_plots.hpp"
#include "covsim/io/run_log.hpp"
#include "covsim/io/run_results.hpp"
#include "covsim/io/summary_fields.hpp"

namespace fs = std::filesystem;

namespace covsim {
namespace {

using Field = std::optional<double> RunResult::*;

// The summary field, metric or setting, that `field` holds.
const SummaryField& field_of(Field field) {
  for (const std::vector<SummaryField>* table : {&summary_metrics(), &summary_settings()}) {
    for (const SummaryField& m : *table) {
      if (m.value == field) return m;
    }
  }
  throw std::logic_error("a run field that is no summary field of the report");
}

// A field's column heading in report.md: its label and unit, "time to covered [s]".
std::string heading(Field field) {
  const SummaryField& m = field_of(field);
  return std::string(m.label) + (*m.unit == '\0' ? "" : " [" + std::string(m.unit) + "]");
}

// Runs differ in their seed within a group; `seed` is results.csv's own column.
constexpr const char* kSeedKey = "seed";
// The resolved threshold is a column of its own, whether or not it was overridden.
constexpr const char* kThresholdKey = "covered_threshold";

struct Skipped {
  fs::path where;
  std::string why;
};

struct Group {
  std::string id;  ///< g1, g2, ... in the order of the groups
  std::string scene;
  std::map<std::string, std::string> settings;  ///< the overrides but `seed`
  /// Its runs' covered threshold: runs covered at different E are never one group.
  std::optional<double> covered_threshold;
  std::vector<const RunResult*> runs;
};

std::string quoted(const fs::path& p) { return "'" + p.string() + "'"; }

// A CSV field, quoted when it holds a separator, a quote or a line break (RFC 4180).
std::string csv(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string cell(const std::optional<double>& v) { return v ? format_double(*v) : std::string(); }
std::string cell(double v) { return std::isfinite(v) ? format_double(v) : std::string(); }

// A number for people: four significant digits.
std::string short_num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

// What covered means for a run, e.g. "E <= 1 %"; "-" for no threshold.
std::string covered_text(const std::optional<double>& threshold) {
  return threshold ? "E <= " + short_num(100.0 * *threshold) + " %" : std::string("-");
}

// Markdown table cell text: a '|' would end the cell.
std::string md(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '|')
      out += "\\|";
    else if (c == '\n' || c == '\r')
      out += ' ';
    else
      out += c;
  }
  return out;
}

std::string code(const std::string& s) { return "`" + md(s) + "`"; }

std::string settings_text(const std::map<std::string, std::string>& settings,
                          const std::set<std::string>& shown) {
  std::string out;
  for (const auto& [key, value] : settings) {
    if (shown.count(key) == 0) continue;
    out += (out.empty() ? "" : ", ") + key + "=" + value;
  }
  return out;
}

// Shell words joined so that a user can paste the command back.
std::string command_text(const std::vector<std::string>& words) {
  std::string out;
  for (const std::string& w : words) {
    const bool plain = !w.empty() && w.find_first_not_of(
                                         "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMN"
                                         "OPQRSTUVWXYZ0123456789-_./=:,%+@") == std::string::npos;
    std::string word = "'";
    for (char c : w) word += c == '\'' ? std::string("'\\''") : std::string(1, c);
    out += (out.empty() ? "" : " ") + (plain ? w : word + "'");
  }
  return out;
}

// Setting values in a natural order: numbers by value (2 before 10), then text.
bool value_less(const std::string& a, const std::string& b) {
  char* end_a = nullptr;
  char* end_b = nullptr;
  const double x = std::strtod(a.c_str(), &end_a);
  const double y = std::strtod(b.c_str(), &end_b);
  const bool num_a = !a.empty() && *end_a == '\0';
  const bool num_b = !b.empty() && *end_b == '\0';
  if (num_a && num_b && x != y) return x < y;
  if (num_a != num_b) return num_a;
  return a < b;
}

bool group_less(const Group& a, const Group& b, const std::vector<std::string>& keys) {
  if (a.scene != b.scene) return a.scene < b.scene;
  for (const std::string& k : keys) {
    const auto ia = a.settings.find(k);
    const auto ib = b.settings.find(k);
    const bool has_a = ia != a.settings.end();
    const bool has_b = ib != b.settings.end();
    if (has_a != has_b) return !has_a;  // the scene's own value first
    if (has_a && ia->second != ib->second) return value_less(ia->second, ib->second);
  }
  return a.covered_threshold < b.covered_threshold;
}

std::vector<double> values_of(const Group& g, Field field) {
  std::vector<double> v;
  for (const RunResult* r : g.runs) {
    if (const std::optional<double>& x = r->*field; x && std::isfinite(*x)) v.push_back(*x);
  }
  return v;
}

SampleSummary summary_of(const Group& g, Field field) {
  return summarise(values_of(g, field), value_range(field_of(field).kind));
}

// "mean [low, high]" for report.md; the interval needs two values.
std::string mean_ci(const SampleSummary& s) {
  if (s.n == 0) return "-";
  std::string out = short_num(s.mean);
  if (s.n >= 2) out += " [" + short_num(s.mean_ci95_low) + ", " + short_num(s.mean_ci95_high) + "]";
  return out;
}

class Report {
 public:
  Report(std::vector<fs::path> dirs, bool quiet, std::ostream& err)
      : dirs_(std::move(dirs)), quiet_(quiet), err_(err) {}

  // Finds and reads the runs; throws BadInput when there is nothing to report.
  void read() {
    std::set<fs::path> seen;
    std::size_t folders = 0;
    for (const fs::path& dir : dirs_) {
      const std::vector<fs::path> found = find_run_folders(dir);
      if (found.empty()) {
        throw BadInput("no covsim run folder (one holding a " + std::string(kRunMarker) +
                       " marker) below " + quoted(dir));
      }
      for (const fs::path& f : found) {
        std::error_code ec;
        const fs::path key = fs::weakly_canonical(f, ec);
        if (!seen.insert(ec ? f : key).second) continue;  // reached through two DIRs
        ++folders;
        try {
          runs_.push_back(read_run_result(f));
        } catch (const OtherSchemaError& e) {
          skipped_.push_back({f, e.what()});
          ++other_schema_;
        } catch (const RunReadError& e) {
          skipped_.push_back({f, e.what()});
        }
      }
    }
    if (runs_.empty()) {
      const std::string n = std::to_string(folders) + " run folder" + (folders == 1 ? "" : "s");
      std::string why =
          "no run to report below " + dirs_text() + ": " +
          (other_schema_ == folders ? "the summaries of all " + n + " are of another schema"
                                    : "all " + n + " were skipped") +
          ":";
      for (const Skipped& s : skipped_) why += "\n  " + s.why;
      throw BadInput(why);
    }
    for (const Skipped& s : skipped_) err_ << "covsim: warning: skipped: " << s.why << '\n';
    if (!quiet_) {
      err_ << "covsim: " << folders << " run folder" << (folders == 1 ? "" : "s") << " below "
           << dirs_text() << ": " << runs_.size() << " read, " << skipped_.size() << " skipped\n";
    }
  }

  // Writes the report into `dir`, a staging folder that becomes `report_dir`.
  void write(const fs::path& dir, const fs::path& report_dir) {
    std::error_code ec;
    report_dir_ = fs::weakly_canonical(fs::absolute(report_dir), ec);
    if (ec) report_dir_ = fs::absolute(report_dir).lexically_normal();
    group_runs();
    write_file_atomic(dir / "results.csv", results_csv());
    write_file_atomic(dir / "groups.csv", groups_csv());
    ReportPlotInputs plots;
    plots.dir = dir;
    const auto [names, axis] = box_names();
    plots.name_axis = axis;
    for (std::size_t k = 0; k < groups_.size(); ++k)
      plots.groups.push_back(plot_group(groups_[k], names[k]));
    const ReportPlots drawn = write_report_plots(plots);
    for (const std::string& w : drawn.warnings) warnings_.push_back(w);
    for (const std::string& w : warnings_) err_ << "covsim: warning: " << w << '\n';
    write_file_atomic(dir / "report.md", markdown(drawn.files));
  }

  std::size_t complete_runs() const {
    std::size_t n = 0;
    for (const Group& g : groups_) n += g.runs.size();
    return n;
  }
  std::size_t groups() const { return groups_.size(); }

 private:
  // A run folder as the report names it: relative to the report folder, so that it still
  // leads to the run from wherever the report is read and after the sweep folder, report and
  // all, is moved or copied elsewhere.
  std::string shown(const fs::path& folder) const {
    std::error_code ec;
    fs::path f = fs::weakly_canonical(fs::absolute(folder), ec);
    if (ec) f = fs::absolute(folder).lexically_normal();
    const fs::path rel = f.lexically_relative(report_dir_);
    return rel.empty() ? f.string() : rel.string();
  }

  std::string dirs_text() const {
    std::string out;
    for (const fs::path& d : dirs_) out += (out.empty() ? "" : ", ") + quoted(d);
    return out;
  }

  void group_runs() {
    std::sort(runs_.begin(), runs_.end(),
              [](const RunResult& a, const RunResult& b) { return a.folder < b.folder; });
    std::set<std::string> keys;
    for (const RunResult& r : runs_) {
      for (const auto& kv : r.overrides) keys.insert(kv.first);
    }
    keys.erase(kSeedKey);
    keys_.assign(keys.begin(), keys.end());
    for (const std::string& k : keys_)
      if (k != kThresholdKey) csv_keys_.push_back(k);
    // A key given the same value to every complete run does not tell groups apart:
    // report.md says it once instead of in every row. One that only unfinished runs were
    // given is neither.
    for (const std::string& k : keys_) {
      std::set<std::string> values;
      bool everywhere = true;
      for (const RunResult& r : runs_) {
        if (r.status != RunStatus::complete) continue;
        const auto it = r.overrides.find(k);
        everywhere = everywhere && it != r.overrides.end();
        if (it != r.overrides.end()) values.insert(it->second);
      }
      if (values.empty()) continue;
      (everywhere && values.size() == 1 ? common_ : varying_).insert(k);
    }
    // A scene file edited between runs may change its threshold under the same overrides.
    using GroupKey =
        std::tuple<std::string, std::map<std::string, std::string>, std::optional<double>>;
    std::map<GroupKey, std::size_t> index;
    for (const RunResult& r : runs_) {
      if (r.status != RunStatus::complete) continue;
      std::map<std::string, std::string> settings = r.overrides;
      settings.erase(kSeedKey);
      const auto [it, added] =
          index.emplace(GroupKey{r.scene, settings, r.covered_threshold}, groups_.size());
      if (added) groups_.push_back({"", r.scene, settings, r.covered_threshold, {}});
      groups_[it->second].runs.push_back(&r);
    }
    std::sort(groups_.begin(), groups_.end(),
              [this](const Group& a, const Group& b) { return group_less(a, b, keys_); });
    for (std::size_t k = 0; k < groups_.size(); ++k) {
      Group& g = groups_[k];
      g.id = "g" + std::to_string(k + 1);
      std::map<std::string, const RunResult*> by_hash;
      for (const RunResult* r : g.runs) {
        group_of_[r] = g.id;
        const auto [it, added] = by_hash.emplace(r->scene_hash, r);
        if (!added) {
          warnings_.push_back(g.id + " holds the same run twice (scene hash " +
                              r->scene_hash.substr(0, 8) + "): " + quoted(it->second->folder) +
                              " and " + quoted(r->folder) + "; both are counted");
        }
      }
    }
  }

  std::string results_csv() const {
    std::ostringstream s;
    s << "folder,status,scene,seed,scene_hash";
    for (const std::string& k : csv_keys_) s << ',' << csv(k);
    s << ',' << kThresholdKey;
    for (const SummaryField& m : summary_metrics()) s << ',' << m.name;
    s << ",group\n";
    for (const RunResult& r : runs_) {
      s << csv(shown(r.folder)) << ',' << to_string(r.status) << ',' << csv(r.scene) << ','
        << r.seed << ',' << csv(r.scene_hash);
      for (const std::string& k : csv_keys_) {
        const auto it = r.overrides.find(k);
        s << ',' << (it == r.overrides.end() ? std::string() : csv(it->second));
      }
      s << ',' << cell(r.covered_threshold);
      for (const SummaryField& m : summary_metrics()) s << ',' << cell(r.*m.value);
      const auto g = group_of_.find(&r);
      s << ',' << (g == group_of_.end() ? std::string() : g->second) << '\n';
    }
    return s.str();
  }

  std::string groups_csv() const {
    std::ostringstream s;
    s << "group,scene";
    for (const std::string& k : csv_keys_) s << ',' << csv(k);
    s << ',' << kThresholdKey
      << ",runs,metric,n,mean,std,mean_ci95_low,mean_ci95_high,min,median,median_ci95_low,"
         "median_ci95_high,median_ci95_level,max\n";
    for (const Group& g : groups_) {
      for (const SummaryField& m : summary_metrics()) {
        const SampleSummary st = summarise(values_of(g, m.value), value_range(m.kind));
        s << g.id << ',' << csv(g.scene);
        for (const std::string& k : csv_keys_) {
          const auto it = g.settings.find(k);
          s << ',' << (it == g.settings.end() ? std::string() : csv(it->second));
        }
        s << ',' << cell(g.covered_threshold) << ',' << g.runs.size() << ',' << m.name << ','
          << st.n << ',' << cell(st.mean) << ',' << cell(st.stdev) << ',' << cell(st.mean_ci95_low)
          << ',' << cell(st.mean_ci95_high) << ',' << cell(st.min) << ',' << cell(st.median) << ','
          << cell(st.median_ci95.low) << ',' << cell(st.median_ci95.high) << ','
          << cell(st.median_ci95.level) << ',' << cell(st.max) << '\n';
      }
    }
    return s.str();
  }

  // The groups' names under their boxes, a line for each thing that tells them apart (the
  // scene where there are several or nothing else, the value of each setting that differs;
  // the plots add the covered threshold where groups differ in nothing else), and what the
  // lines are, for the x axis. Values alone fit under a box, where "controller=isotropic"
  // would run into the next one.
  std::pair<std::vector<std::string>, std::string> box_names() const {
    std::set<std::string> scenes;
    for (const Group& g : groups_) scenes.insert(g.scene);
    std::vector<std::string> names(groups_.size());
    std::string axis;
    const auto add_line = [&](const std::string& what, const auto& value_of) {
      axis += (axis.empty() ? "" : " / ") + what;
      for (std::size_t k = 0; k < groups_.size(); ++k)
        names[k] += (names[k].empty() ? "" : "\n") + value_of(groups_[k]);
    };
    if (scenes.size() > 1 || varying_.empty())
      add_line("scene", [](const Group& g) { return g.scene; });
    for (const std::string& key : varying_) {
      add_line(key, [&key](const Group& g) {
        const auto it = g.settings.find(key);
        return it == g.settings.end() ? std::string("(scene's)") : it->second;
      });
    }
    return {names, axis};
  }

  ReportPlotGroup plot_group(const Group& g, const std::string& name) {
    ReportPlotGroup p;
    p.label = g.id;
    p.name = name;
    p.settings = settings_text(g.settings, varying_);
    p.runs = g.runs.size();
    p.covered = g.covered_threshold ? covered_text(g.covered_threshold) : std::string();
    std::vector<Series> series;
    for (const RunResult* r : g.runs) {
      try {
        series.push_back(read_error_series(r->folder));
      } catch (const RunReadError& e) {
        warnings_.push_back(std::string(e.what()) + ": left out of " + g.id + "'s E(t)");
      }
    }
    p.error = series_band(series);
    p.error_runs = series.size();
    p.time_to_covered = values_of(g, &RunResult::time_to_covered);
    p.min_pair_distance = values_of(g, &RunResult::min_pair_distance);
    p.min_obstacle_clearance = values_of(g, &RunResult::min_obstacle_clearance);
    std::set<double> radii;
    for (const RunResult* r : g.runs) {
      if (r->r) radii.insert(*r->r);
    }
    if (radii.size() == 1) p.r = *radii.begin();
    return p;
  }

  std::string markdown(const std::vector<std::string>& plots) const {
    std::ostringstream s;
    markdown_header(s);
    markdown_groups(s);
    markdown_plots(s, plots);
    markdown_unfinished(s, RunStatus::interrupted);
    markdown_unfinished(s, RunStatus::failed);
    if (!skipped_.empty()) {
      s << "## Skipped folders\n\n| folder | reason |\n| --- | --- |\n";
      for (const Skipped& k : skipped_) {
        s << "| " << code(shown(k.where)) << " | " << md(k.why) << " |\n";
      }
      s << "\n";
    }
    if (!warnings_.empty()) {
      s << "## Warnings\n\n";
      for (const std::string& w : warnings_) s << "- " << md(w) << "\n";
      s << "\n";
    }
    return s.str();
  }

  std::size_t count(RunStatus status) const {
    return static_cast<std::size_t>(std::count_if(
        runs_.begin(), runs_.end(), [status](const RunResult& r) { return r.status == status; }));
  }

  void markdown_header(std::ostream& s) const {
    std::set<std::string> hosts;
    std::string first_start;
    std::string last_end;
    for (const RunResult& r : runs_) {
      hosts.insert(r.host);
      // ISO 8601 UTC times order as text.
      if (first_start.empty() || r.started_at < first_start) first_start = r.started_at;
      if (last_end.empty() || r.ended_at > last_end) last_end = r.ended_at;
    }
    s << "# covsim report\n\nRuns below";
    for (std::size_t i = 0; i < dirs_.size(); ++i) {
      s << (i > 0 ? "," : "") << " " << code(dirs_[i].string());
    }
    s << ": " << runs_.size() + skipped_.size() << " run folders; " << complete_runs()
      << " complete in " << groups_.size() << " group" << (groups_.size() == 1 ? "" : "s") << ", "
      << count(RunStatus::interrupted) << " interrupted, " << count(RunStatus::failed)
      << " failed, " << skipped_.size() << " skipped. Started " << first_start << " to " << last_end
      << " on ";
    std::string host_list;
    for (const std::string& h : hosts) host_list += (host_list.empty() ? "" : ", ") + code(h);
    s << host_list << ".\n\n";
    if (!common_.empty()) {
      s << "Every complete run was given "
        << code(settings_text(groups_.front().runs.front()->overrides, common_)) << ".\n\n";
    }
  }

  void markdown_groups(std::ostream& s) const {
    s << "## Groups\n\n";
    if (groups_.empty()) {
      s << "No complete run: nothing to group.\n\n";
      return;
    }
    s << "A group is the complete runs of one scene with the same overrides apart from the seed "
         "and the same covered threshold";
    if (!varying_.empty()) {
      std::string keys;
      for (const std::string& k : varying_) keys += (keys.empty() ? "" : ", ") + code(k);
      s << " (the settings that differ: " << keys << ")";
    }
    s << ". Each cell is the mean over the group's runs with its 95 % confidence interval "
         "[low, high] (Student t with n - 1 degrees of freedom; none for a single run), cut to "
         "the values the metric can take: [0, 1] for a fraction, 0 and above for a time, a "
         "count or a distance; times to E <= a level are over the runs that reached it. "
         "Covered is E at or below the scene's own `covered_threshold`, given per group; "
         "E <= 1 % and E <= 0.1 % mean the same in every group. "
         "[groups.csv](groups.csv) has n, std, min, median and max for every metric, and the "
         "median's 95 % interval from order statistics (for 6 runs or more), "
         "[results.csv](results.csv) one row per run, its folder relative to this one.\n\n";
    std::set<std::optional<double>> thresholds;
    for (const Group& g : groups_) thresholds.insert(g.covered_threshold);
    if (thresholds.size() > 1) {
      std::string list;
      for (const std::optional<double>& t : thresholds)
        list += (list.empty() ? "" : ", ") + covered_text(t);
      s << "The groups are covered at different E (" << list
        << "): compare them by E <= 1 % or E <= 0.1 %, not by covered.\n\n";
    }
    // Before each time, how many of the group's runs got there.
    s << "| group | scene | settings | runs | " << heading(&RunResult::covered_threshold)
      << " | covered | " << heading(&RunResult::time_to_covered) << " | E <= 1 % | "
      << heading(&RunResult::time_to_E_1pct) << " | E <= 0.1 % | "
      << heading(&RunResult::time_to_E_tenth_pct) << " | "
      << field_of(&RunResult::final_uncovered_fraction).name << " | " << heading(&RunResult::wall_s)
      << " |\n"
      << "| --- | --- | --- | ---: | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | "
         "---: |\n";
    for (const Group& g : groups_) {
      const SampleSummary covered = summary_of(g, &RunResult::time_to_covered);
      const SampleSummary one = summary_of(g, &RunResult::time_to_E_1pct);
      const SampleSummary tenth = summary_of(g, &RunResult::time_to_E_tenth_pct);
      const std::string runs = "/" + std::to_string(g.runs.size());
      s << "| " << g.id << " | " << md(g.scene) << " | " << md(settings_text(g.settings, varying_))
        << " | " << g.runs.size() << " | " << covered_text(g.covered_threshold) << " | "
        << covered.n << runs << " | " << mean_ci(covered) << " | " << one.n << runs << " | "
        << mean_ci(one) << " | " << tenth.n << runs << " | " << mean_ci(tenth) << " | "
        << mean_ci(summary_of(g, &RunResult::final_uncovered_fraction)) << " | "
        << mean_ci(summary_of(g, &RunResult::wall_s)) << " |\n";
    }
    s << "\nSafety: the same means and intervals, and the lowest over the group's runs.\n\n"
      << "| group | " << heading(&RunResult::min_pair_distance) << " | lowest | "
      << heading(&RunResult::min_obstacle_clearance) << " | lowest | "
      << heading(&RunResult::contacts) << " | " << heading(&RunResult::violations) << " |\n"
      << "| --- | ---: | ---: | ---: | ---: | ---: | ---: |\n";
    for (const Group& g : groups_) {
      const SampleSummary pair = summary_of(g, &RunResult::min_pair_distance);
      const SampleSummary clear = summary_of(g, &RunResult::min_obstacle_clearance);
      s << "| " << g.id << " | " << mean_ci(pair) << " | "
        << (pair.n > 0 ? short_num(pair.min) : "-") << " | " << mean_ci(clear) << " | "
        << (clear.n > 0 ? short_num(clear.min) : "-") << " | "
        << mean_ci(summary_of(g, &RunResult::contacts)) << " | "
        << mean_ci(summary_of(g, &RunResult::violations)) << " |\n";
    }
    s << "\n";
  }

  void markdown_plots(std::ostream& s, const std::vector<std::string>& plots) const {
    if (groups_.empty()) return;
    s << "## Plots\n\n";
    if (plots.empty()) {
      s << "No plots: see the warnings below.\n\n";
      return;
    }
    const auto has = [&plots](const std::string& f) {
      return std::find(plots.begin(), plots.end(), f) != plots.end();
    };
    if (has("plot_error_band.png")) {
      s << "![E(t) per group](plot_error_band.png)\n\n"
        << "E(t) of each group: the median over its runs (line) and the band from quartile 1 "
           "to quartile 3 (type-7 quantiles). The runs are aligned on the union of their "
           "record times, each interpolated linearly between the rows of its global.csv; a "
           "run that ended before the others (stopped when covered) holds its final E there, "
           "which it could not have exceeded: coverage only accumulates. The numbers are in "
           "[error_band.csv](error_band.csv).\n\n";
    }
    const char* const kBoxes =
        "Boxes from quartile 1 to 3 with a black line at the median, whiskers to the "
        "minimum and maximum, a dot per run, each box named by what sets its group apart";
    if (has("plot_time_to_covered.png")) {
      s << "![time to covered per group](plot_time_to_covered.png)\n\n"
        << kBoxes << "; only the runs that reached covered (under each box how many of the "
        << "group's runs did, and its threshold where the groups' differ).\n\n";
    }
    if (has("plot_min_pair_distance.png")) {
      s << "![minimum pair distance per group](plot_min_pair_distance.png)\n\n"
        << kBoxes << "; the dashed red line is the group's avoidance radius r.\n\n";
    }
    if (has("plot_min_obstacle_clearance.png")) {
      s << "![minimum obstacle clearance per group](plot_min_obstacle_clearance.png)\n\n"
        << kBoxes << ".\n\n";
    }
    s << "[report.gp](report.gp) draws them: `gnuplot report.gp`.\n\n";
  }

  // The interrupted or the failed runs, with the command that runs each again.
  void markdown_unfinished(std::ostream& s, RunStatus status) const {
    const bool interrupted = status == RunStatus::interrupted;
    s << "## " << (interrupted ? "Interrupted" : "Failed") << " runs (not in the statistics)\n\n";
    if (count(status) == 0) {
      s << "None.\n\n";
      return;
    }
    s << "| folder | scene | seed | settings | simulated [s] | "
      << (interrupted ? "stopped by" : "failure") << " | command |\n"
      << "| --- | --- | ---: | --- | ---: | --- | --- |\n";
    for (const RunResult& r : runs_) {
      if (r.status != status) continue;
      std::set<std::string> given;
      for (const auto& kv : r.overrides) given.insert(kv.first);
      given.erase(kSeedKey);
      s << "| " << code(shown(r.folder)) << " | " << md(r.scene) << " | " << r.seed << " | "
        << md(settings_text(r.overrides, given)) << " | "
        << (r.sim_time ? short_num(*r.sim_time) : "-") << " | " << md(r.stop_reason) << " | "
        << (r.command_line.empty() ? "" : code(command_text(r.command_line))) << " |\n";
    }
    s << "\n";
  }

  std::vector<fs::path> dirs_;
  fs::path report_dir_;  ///< absolute, symbolic links resolved
  bool quiet_ = false;
  std::ostream& err_;
  std::vector<RunResult> runs_;
  std::vector<Skipped> skipped_;
  std::size_t other_schema_ = 0;
  std::vector<std::string> keys_;      ///< every override key of any run but `seed`, sorted
  std::vector<std::string> csv_keys_;  ///< keys_ but covered_threshold, a column of its own
  std::set<std::string> common_;       ///< keys every complete run was given with one value
  std::set<std::string> varying_;      ///< the other keys of complete runs: the swept settings
  std::vector<Group> groups_;
  std::map<const RunResult*, std::string> group_of_;
  std::vector<std::string> warnings_;
};

constexpr const char* kDescription =
    "merge the runs below DIR...: tables, plots, report.md\n"
    "\n"
    "Merges every covsim run folder below the DIRs (the runs of a sweep, of many seeds) into\n"
    "one report folder: results.csv (a row per run), groups.csv (per group of runs of one\n"
    "scene with the same overrides apart from the seed and one covered threshold: n, mean,\n"
    "std, the mean's and the median's 95 % confidence intervals), plots across the seeds\n"
    "and report.md. Each group says the E it counts as covered; E <= 1 % and E <= 0.1 % are\n"
    "counted for all alike. Run folders are named relative to the report folder.\n"
    "Interrupted and failed runs are listed, never averaged in; summaries of another schema\n"
    "are skipped and listed.\n";

constexpr const char* kFooter = "exit status: 0 done, 1 I/O failure, 2 bad input";

struct ReportArgs {
  std::vector<std::string> dirs;
  std::string out;
  bool quiet = false;
  CLI::Option* out_option = nullptr;
};

int report(const ReportArgs& a, std::ostream& out, std::ostream& err) {
  const std::vector<fs::path> dirs(a.dirs.begin(), a.dirs.end());
  fs::path out_dir = a.out;
  if (a.out_option->count() == 0) {
    if (dirs.size() > 1) throw UsageError("--out DIR is needed with more than one folder");
    out_dir = dirs.front() / "report";
  }
  for (const fs::path& d : dirs) {
    std::error_code ec;
    const fs::file_status st = fs::status(d, ec);
    if (st.type() == fs::file_type::not_found) throw BadInput(quoted(d) + " does not exist");
    if (st.type() != fs::file_type::directory) throw BadInput(quoted(d) + " is not a folder");
  }
  // Refused before any run is read, and checked again when the report is put in place.
  if (const std::string why = output_refusal(out_dir, true, kReportFolder); !why.empty())
    throw OutputRefused(why);

  Report report(dirs, a.quiet, err);
  report.read();
  StagedDir staged(out_dir, true, kReportFolder);
  report.write(staged.path(), out_dir);
  if (const std::string kept = staged.commit(); !kept.empty())
    err << "covsim report: warning: " << kept << '\n';
  out << "covsim: report of " << report.complete_runs() << " complete run"
      << (report.complete_runs() == 1 ? "" : "s") << " in " << report.groups() << " group"
      << (report.groups() == 1 ? "" : "s") << " in " << out_dir.string() << '\n';
  return 0;
}

}  // namespace

Subcommand add_report_command(CLI::App& covsim) {
  CLI::App* app = covsim.add_subcommand("report", kDescription);
  app->footer(kFooter);
  const auto a = std::make_shared<ReportArgs>();
  app->add_option("DIR", a->dirs, "folders of runs, looked into at any depth")->required();
  a->out_option = app->add_option("--out", a->out,
                                  "the report folder (default DIR/report with one DIR;\n"
                                  "required with more); it must be new, empty, or an\n"
                                  "earlier report, which is replaced")
                      ->type_name("DIR")
                      ->check(folder_name());
  app->add_flag("--quiet", a->quiet, "no progress output");
  return {app, [a](std::ostream& out, std::ostream& err) { return report(*a, out, err); }};
}

}  // namespace covsim
