// `covsim report` over synthetic run folders with known numbers: results.csv row by row, its
// folders relative to the report wherever it was made, groups.csv statistics (Student t
// intervals within what each metric can be, the median's from order statistics, time to
// covered over the runs that reached it), the comparison table drawn from them, boxes named
// by their groups' settings, E(t) bands of runs that end at different times, interrupted and
// failed runs listed but never averaged in, and every kind of bad input refused with exit 2
// and its name.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "covsim/app/cli.hpp"
#include "covsim/io/output_dir.hpp"
#include "covsim/io/plots.hpp"
#include "covsim/io/run_log.hpp"
#include "support/files.hpp"

namespace covsim {
namespace {

namespace fs = std::filesystem;

struct FakeRun {
  std::string status = "complete";
  std::string scene = "small";
  std::int64_t seed = 1;
  std::map<std::string, std::string> overrides;
  double covered_threshold = 0.01;
  std::optional<double> time_to_covered;
  std::optional<double> time_to_E_1pct;
  std::optional<double> time_to_E_tenth_pct;
  double final_uncovered_fraction = 0.0;
  std::optional<double> E_180;
  std::optional<double> distance;  ///< written with control_energy = 2 x distance
  std::optional<double> min_pair_distance = 2.0;
  std::optional<double> min_obstacle_clearance;
  std::int64_t contacts = 0;
  std::int64_t violations = 0;
  double sim_time = 10.0;
  double wall_s = 1.0;
  std::string stop_reason;
  std::vector<std::pair<double, double>> E = {{0, 1}, {10, 0.5}};
  std::string hash;  ///< default: from scene, seed and overrides
};

void write(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

bool has(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) out.push_back(line);
  return out;
}

std::vector<std::string> fields(const std::string& line) {
  std::vector<std::string> out;
  std::istringstream in(line);
  std::string f;
  while (std::getline(in, f, ',')) out.push_back(f);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

using GroupsTable =
    std::map<std::pair<std::string, std::string>, std::map<std::string, std::string>>;

// groups.csv as (group, metric) -> column name -> cell.
GroupsTable groups_table(const fs::path& file) {
  const std::vector<std::string> rows = lines(read_file(file));
  GroupsTable out;
  if (rows.empty()) return out;
  const std::vector<std::string> header = fields(rows[0]);
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const std::vector<std::string> f = fields(rows[i]);
    std::map<std::string, std::string> row;
    for (std::size_t c = 0; c < header.size() && c < f.size(); ++c) row[header[c]] = f[c];
    out[{row["group"], row["metric"]}] = row;
  }
  return out;
}

std::string cell(const GroupsTable& t, const std::string& group, const std::string& metric,
                 const std::string& column) {
  const auto row = t.find({group, metric});
  if (row == t.end()) return "<no row " + group + " " + metric + ">";
  const auto c = row->second.find(column);
  return c == row->second.end() ? "<no column " + column + ">" : c->second;
}

double number(const std::string& s) { return std::stod(s); }

class ReportCommand : public ::testing::Test {
 protected:
  void SetUp() override { fs::create_directories(root_ / "sweep"); }

  // A run folder as covsim run writes it: marker, summary.json (schema 2), global.csv.
  static void make_run(const fs::path& dir, const FakeRun& r, std::int64_t schema = 2) {
    fs::create_directories(dir);
    write(dir / kRunMarker, "covsim run\nstatus: " + r.status + "\n");
    JsonObject overrides;
    std::vector<std::string> command = {"covsim", "run", "scenes/" + r.scene + ".yaml"};
    for (const auto& [k, v] : r.overrides) {
      overrides.add(k, v);
      command.insert(command.end(), {"--set", k + "=" + v});
    }
    JsonObject reached;
    if (r.time_to_E_1pct)
      reached.add("1%", *r.time_to_E_1pct);
    else
      reached.add_null("1%");
    if (r.time_to_E_tenth_pct)
      reached.add("0.1%", *r.time_to_E_tenth_pct);
    else
      reached.add_null("0.1%");
    reached.add_null("0");
    JsonObject coverage;
    coverage.add("final_uncovered_fraction", r.final_uncovered_fraction);
    if (r.time_to_covered)
      coverage.add("time_to_covered", *r.time_to_covered);
    else
      coverage.add_null("time_to_covered");
    coverage.add("covered_threshold", r.covered_threshold);
    coverage.add("time_to_E", reached);
    if (r.E_180) coverage.add("E_180", *r.E_180);
    JsonObject safety;
    safety.add("r", 1.5);
    safety.add("min_pair_distance", r.min_pair_distance.value_or(NAN));
    safety.add("min_obstacle_clearance", r.min_obstacle_clearance.value_or(NAN));
    safety.add("contacts", r.contacts).add("violations", r.violations);
    std::string hash = r.hash;
    if (hash.empty()) {
      hash = r.scene + "-" + std::to_string(r.seed);
      for (const auto& [k, v] : r.overrides) hash += "-" + k + "=" + v;
    }
    JsonObject s;
    s.add("schema_version", schema).add("status", r.status);
    if (r.status == "failed")
      s.add("failure", r.stop_reason);
    else
      s.add_null("failure");
    if (r.status == "interrupted")
      s.add("interrupted_by", r.stop_reason);
    else
      s.add_null("interrupted_by");
    s.add("scene", r.scene).add("scene_hash", hash).add("command_line", command);
    s.add("overrides", overrides).add("host", "node7");
    s.add("started_at", "2025-01-02T03:04:05Z").add("ended_at", "2025-01-02T03:05:00Z");
    s.add("seed", r.seed).add("sim_time", r.sim_time).add("wall_s", r.wall_s);
    s.add("coverage", coverage).add("safety", safety);
    if (r.distance) {
      JsonObject motion;
      motion.add("distance_travelled", *r.distance).add("control_energy", 2.0 * *r.distance);
      s.add("motion", motion);
    }
    write(dir / "summary.json", s.dump() + "\n");
    std::string global = std::string(kGlobalHeader) + "\n";
    for (const auto& [t, e] : r.E)
      global += format_double(t) + "," + format_double(e) + ",2,inf,0\n";
    write(dir / "global.csv", global);
  }

  int report(const std::vector<std::string>& args) {
    out_.str("");
    err_.str("");
    std::vector<std::string> a{"report"};
    a.insert(a.end(), args.begin(), args.end());
    return cli_main(a, out_, err_);
  }

  const TempDir temp_{"report_" + test_name()};
  const fs::path root_ = temp_.path();
  std::ostringstream out_;
  std::ostringstream err_;
};

FakeRun run_of(const std::string& k_u, std::int64_t seed, std::optional<double> covered,
               double final_uncovered_fraction, double pair) {
  FakeRun r;
  r.overrides = {{"coverage.k_u", k_u}, {"seed", std::to_string(seed)}};
  r.seed = seed;
  r.time_to_covered = covered;
  r.time_to_E_1pct = covered;
  r.final_uncovered_fraction = final_uncovered_fraction;
  r.min_pair_distance = pair;
  return r;
}

TEST_F(ReportCommand, ResultsRowsAndGroupStatistics) {
  const fs::path sweep = root_ / "sweep";
  // k_u = 10 and k_u = 2: the groups order by value, 2 first.
  FakeRun with_motion = run_of("10", 1, 15.0, 0.001, 1.0);
  with_motion.E_180 = 0.002;
  with_motion.distance = 40.0;
  make_run(sweep / "k-10_seed-1", with_motion);
  make_run(sweep / "k-10_seed-2", run_of("10", 2, std::nullopt, 0.25, 3.0));
  make_run(sweep / "k-2_seed-1", run_of("2", 1, 10.0, 0.0, 2.0));
  make_run(sweep / "k-2_seed-2", run_of("2", 2, 20.0, 0.0, 2.5));
  make_run(sweep / "nested" / "k-2_seed-3", run_of("2", 3, 30.0, 0.0, 1.5));
  // A run being written (a hidden staging folder) is no run yet.
  make_run(sweep / ".k-2_seed-4.partial-otherhost-1-0", run_of("2", 4, 99.0, 0.0, 0.1));

  ASSERT_EQ(report({sweep.string()}), 0) << err_.str();
  const fs::path out = sweep / "report";
  EXPECT_TRUE(has(out_.str(), "5 complete runs in 2 groups")) << out_.str();
  EXPECT_TRUE(fs::is_regular_file(out / ".covsim-report"));

  const std::vector<std::string> rows = lines(read_file(out / "results.csv"));
  ASSERT_EQ(rows.size(), 6u);
  EXPECT_EQ(rows[0],
            "folder,status,scene,seed,scene_hash,coverage.k_u,covered_threshold,time_to_covered,"
            "time_to_E_1pct,time_to_E_0.1pct,time_to_E_0,E_180,final_uncovered_fraction,"
            "min_pair_distance,min_obstacle_clearance,contacts,violations,distance,"
            "control_energy,sim_time,wall_s,group");
  // Folders relative to the report folder, sweep/report.
  EXPECT_EQ(rows[1],
            "../k-10_seed-1"
            ",complete,small,1,small-1-coverage.k_u=10-seed=1,10,0.01,15,15,,,0.002,"
            "0.001,1,,0,0,40,80,10,1,g2");
  // Never covered, and a summary of schema 2 written before E_180 and motion: empty cells,
  // not 0 or null.
  EXPECT_EQ(rows[2],
            "../k-10_seed-2"
            ",complete,small,2,small-2-coverage.k_u=10-seed=2,10,0.01,,,,,,0.25,3,,0,"
            "0,,,10,1,g2");
  EXPECT_EQ(fields(rows[5])[0], "../nested/k-2_seed-3");
  EXPECT_EQ(fields(rows[5]).back(), "g1");

  auto g = groups_table(out / "groups.csv");
  // g1: k_u = 2, times 10, 20, 30: mean 20, std 10, t(0.975, 2) = 4.302652729749464.
  const auto& t1 = g[{"g1", "time_to_covered"}];
  EXPECT_EQ(t1.at("coverage.k_u"), "2");
  EXPECT_EQ(t1.at("runs"), "3");
  EXPECT_EQ(t1.at("n"), "3");
  EXPECT_EQ(number(t1.at("mean")), 20.0);
  EXPECT_EQ(number(t1.at("std")), 10.0);
  const double half = 4.302652729749464 * 10.0 / std::sqrt(3.0);
  EXPECT_EQ(t1.at("mean_ci95_low"), "0");  // 20 - half = -4.84 s: no time is negative
  EXPECT_NEAR(number(t1.at("mean_ci95_high")), 20.0 + half, 1e-9);
  EXPECT_EQ(t1.at("median"), "20");
  EXPECT_EQ(t1.at("median_ci95_low"), "");  // 3 runs are too few for one
  EXPECT_EQ(t1.at("median_ci95_level"), "");
  // g2: one of two runs reached covered: n = 1, no spread, no interval.
  const auto& t2 = g[{"g2", "time_to_covered"}];
  EXPECT_EQ(t2.at("runs"), "2");
  EXPECT_EQ(t2.at("n"), "1");
  EXPECT_EQ(t2.at("mean"), "15");
  EXPECT_EQ(t2.at("std"), "");
  EXPECT_EQ(t2.at("mean_ci95_low"), "");
  // Final E counts every run: mean of 0.001 and 0.25. t(0.975, 1) = 12.7 takes the interval
  // to -1.46 and 1.71; a fraction's is cut to [0, 1].
  const auto& e2 = g[{"g2", "final_uncovered_fraction"}];
  EXPECT_EQ(e2.at("n"), "2");
  EXPECT_DOUBLE_EQ(number(e2.at("mean")), 0.1255);
  EXPECT_EQ(e2.at("mean_ci95_low"), "0");
  EXPECT_EQ(e2.at("mean_ci95_high"), "1");
  // A distance's is cut at 0 only.
  const auto& p2 = g[{"g2", "min_pair_distance"}];
  EXPECT_EQ(p2.at("mean_ci95_low"), "0");
  EXPECT_NEAR(number(p2.at("mean_ci95_high")),
              2.0 + 12.706204736174698 * std::sqrt(2.0) / std::sqrt(2.0), 1e-9);
  EXPECT_EQ(number(cell(g, "g1", "min_pair_distance", "min")), 1.5);
  EXPECT_EQ(cell(g, "g1", "min_obstacle_clearance", "n"), "0");  // no obstacles

  const std::string md = read_file(out / "report.md");
  EXPECT_TRUE(has(md, "| g1 | small | coverage.k_u=2 | 3 | E <= 1 % | 3/3 | 20 [")) << md;
  EXPECT_TRUE(has(md, "| g2 | small | coverage.k_u=10 | 2 | E <= 1 % | 1/2 | 15 |")) << md;
  EXPECT_TRUE(has(md, "| final_uncovered_fraction |")) << md;
  EXPECT_TRUE(has(md, " | 0.1255 [0, 1] | ")) << md;
}

// Runs of scenes with different thresholds (crowded covers at 1 %, panagou2015 at 0.1 %) are
// covered at different E: the report says each group's threshold, keeps runs of different
// thresholds apart, and counts E <= 1 % and E <= 0.1 %, which mean the same everywhere.
TEST_F(ReportCommand, GroupsCoveredAtDifferentThresholdsSayWhichAndCountEachLevel) {
  const fs::path sweep = root_ / "sweep";
  for (std::int64_t seed : {1, 2}) {
    FakeRun crowded = run_of("2", seed, 20.0 * static_cast<double>(seed), 0.005, 2.0);
    crowded.scene = "crowded";
    crowded.time_to_E_tenth_pct = std::nullopt;  // covered at 1 %, never at 0.1 %
    make_run(sweep / ("crowded_" + std::to_string(seed)), crowded);
    FakeRun paper = run_of("2", seed, 300.0, 0.0005, 2.0);
    paper.scene = "panagou2015";
    paper.covered_threshold = 0.001;
    paper.time_to_E_1pct = 200.0;
    paper.time_to_E_tenth_pct = 300.0;
    make_run(sweep / ("paper_" + std::to_string(seed)), paper);
  }
  // The same scene and overrides at another threshold (the file edited in between).
  FakeRun edited = run_of("2", 3, 250.0, 0.0005, 2.0);
  edited.scene = "panagou2015";
  edited.covered_threshold = 0.01;
  make_run(sweep / "paper_3", edited);

  ASSERT_EQ(report({sweep.string()}), 0) << err_.str();
  const fs::path out = sweep / "report";
  EXPECT_TRUE(has(out_.str(), "5 complete runs in 3 groups")) << out_.str();
  const std::string md = read_file(out / "report.md");
  EXPECT_TRUE(has(md, "| g1 | crowded |  | 2 | E <= 1 % | 2/2 | 30 [")) << md;
  EXPECT_TRUE(has(md, "| E <= 1 % | 2/2 | 30 [")) << md;
  // crowded: covered in both runs, E <= 0.1 % in neither.
  EXPECT_TRUE(has(md, " | 0/2 | - | 0.005 [")) << md;
  EXPECT_TRUE(has(md,
                  "| g2 | panagou2015 |  | 2 | E <= 0.1 % | 2/2 | 300 [300, 300] | 2/2 | "
                  "200 [200, 200] | 2/2 | 300 [300, 300] |"))
      << md;
  EXPECT_TRUE(has(md, "| g3 | panagou2015 |  | 1 | E <= 1 % | 1/1 | 250 |")) << md;
  EXPECT_TRUE(has(md, "The groups are covered at different E (E <= 0.1 %, E <= 1 %)")) << md;

  const std::vector<std::string> rows = lines(read_file(out / "results.csv"));
  ASSERT_EQ(rows.size(), 6u);
  const std::vector<std::string> header = fields(rows[0]);
  const auto column = [&header](const std::string& name) {
    return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  ASSERT_LT(column("covered_threshold"), header.size());
  ASSERT_LT(column("time_to_E_0.1pct"), header.size());
  std::map<std::string, std::string> threshold_of;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const std::vector<std::string> f = fields(rows[i]);
    threshold_of[fs::path(f[0]).filename().string()] = f[column("covered_threshold")];
  }
  EXPECT_EQ(threshold_of["crowded_1"], "0.01");
  EXPECT_EQ(threshold_of["paper_1"], "0.001");
  EXPECT_EQ(threshold_of["paper_3"], "0.01");

  auto g = groups_table(out / "groups.csv");
  EXPECT_EQ(cell(g, "g1", "time_to_covered", "covered_threshold"), "0.01");
  EXPECT_EQ(cell(g, "g2", "time_to_covered", "covered_threshold"), "0.001");
  EXPECT_EQ(cell(g, "g3", "time_to_covered", "covered_threshold"), "0.01");
  EXPECT_EQ(cell(g, "g1", "time_to_E_0.1pct", "n"), "0");
  EXPECT_EQ(cell(g, "g2", "time_to_E_0.1pct", "n"), "2");
  EXPECT_EQ(cell(g, "g2", "time_to_E_0.1pct", "mean"), "300");

  if (gnuplot_available()) {
    // Two boxes of one scene are told apart by what their groups count as covered.
    const std::string gp = read_file(out / "report.gp");
    EXPECT_TRUE(has(gp,
                    "set xtics (\"crowded\\nE <= 1 %%\" 1, \"panagou2015\\nE <= 0.1 %%\" 2, "
                    "\"panagou2015\\nE <= 1 %%\" 3) noenhanced"))
        << gp;
    EXPECT_TRUE(has(gp, "set xlabel \"scene / covered at\" offset 0,-1 noenhanced")) << gp;
  }
}

// A threshold given with --set is the same column as the scene's own, not a second one.
TEST_F(ReportCommand, AnOverriddenThresholdIsOneColumn) {
  const fs::path sweep = root_ / "sweep";
  FakeRun a = run_of("2", 1, 10.0, 0.0, 2.0);
  a.overrides["covered_threshold"] = "0.001";
  a.covered_threshold = 0.001;
  make_run(sweep / "a", a);
  make_run(sweep / "b", run_of("2", 2, 20.0, 0.0, 2.0));
  ASSERT_EQ(report({sweep.string()}), 0) << err_.str();
  const std::vector<std::string> header =
      fields(lines(read_file(sweep / "report" / "results.csv"))[0]);
  EXPECT_EQ(std::count(header.begin(), header.end(), "covered_threshold"), 1);
  const std::string md = read_file(sweep / "report" / "report.md");
  EXPECT_TRUE(has(md, "| g2 | small | covered_threshold=0.001 | 1 | E <= 0.1 % |")) << md;
  EXPECT_TRUE(has(md, "| g1 | small |  | 1 | E <= 1 % |")) << md;
}

// A report names each run folder relative to itself: the same text wherever covsim report
// ran and however the folders were given, and it leads to the run from the report folder.
TEST_F(ReportCommand, FoldersAreRelativeToTheReportFromAnyWorkingFolder) {
  make_run(root_ / "sweep" / "a", run_of("2", 1, 10.0, 0.0, 2.0));
  FakeRun stopped = run_of("2", 2, std::nullopt, 0.5, 2.0);
  stopped.status = "interrupted";
  stopped.stop_reason = "SIGINT";
  make_run(root_ / "sweep" / "b", stopped);
  fs::create_directories(root_ / "elsewhere" / "deeper");
  const fs::path one = root_ / "elsewhere" / "reports" / "one";
  const fs::path two = root_ / "elsewhere" / "reports" / "two";
  const fs::path started_in = fs::current_path();
  fs::current_path(root_ / "elsewhere" / "deeper");
  const int relative = report({"../../sweep", "--out", "../reports/one", "--quiet"});
  fs::current_path(root_);
  const int absolute = report({(root_ / "sweep").string(), "--out", two.string(), "--quiet"});
  fs::current_path(started_in);
  ASSERT_EQ(relative, 0) << err_.str();
  ASSERT_EQ(absolute, 0) << err_.str();
  const auto folders = [](const fs::path& report_dir) {
    std::vector<std::string> out;
    const std::vector<std::string> rows = lines(read_file(report_dir / "results.csv"));
    for (std::size_t i = 1; i < rows.size(); ++i) out.push_back(fields(rows[i])[0]);
    return out;
  };
  EXPECT_EQ(folders(one), (std::vector<std::string>{"../../../sweep/a", "../../../sweep/b"}));
  EXPECT_EQ(folders(two), folders(one));
  for (const std::string& f : folders(one)) {
    EXPECT_TRUE(fs::is_regular_file(one / f / "summary.json")) << f;
  }
  EXPECT_TRUE(has(read_file(one / "report.md"), "| `../../../sweep/b` | small | 2 |"))
      << read_file(one / "report.md");
}

// Counts, fractions and times are never negative: no interval says they may be. The median
// has a 95 % interval from order statistics once a group has 6 runs, none before.
TEST_F(ReportCommand, IntervalsStayWithinWhatEachMetricCanBe) {
  for (std::int64_t seed = 1; seed <= 6; ++seed) {
    FakeRun r = run_of("2", seed, 10.0 * static_cast<double>(seed), 0.0, 2.0);
    r.contacts = seed == 6 ? 16 : 0;
    make_run(root_ / "sweep" / ("s" + std::to_string(seed)), r);
  }
  ASSERT_EQ(report({(root_ / "sweep").string(), "--quiet"}), 0) << err_.str();
  const GroupsTable g = groups_table(root_ / "sweep" / "report" / "groups.csv");
  // Contacts 0, 0, 0, 0, 0, 16: mean 2.67, std sqrt(384 / 9), t interval [-4.19, 9.52].
  EXPECT_NEAR(number(cell(g, "g1", "contacts", "mean")), 16.0 / 6.0, 1e-12);
  EXPECT_EQ(cell(g, "g1", "contacts", "mean_ci95_low"), "0");
  EXPECT_NEAR(number(cell(g, "g1", "contacts", "mean_ci95_high")),
              16.0 / 6.0 + 2.570581835636314 * std::sqrt(384.0 / 9.0) / std::sqrt(6.0), 1e-9);
  EXPECT_EQ(cell(g, "g1", "contacts", "median"), "0");
  EXPECT_EQ(cell(g, "g1", "contacts", "median_ci95_low"), "0");
  EXPECT_EQ(cell(g, "g1", "contacts", "median_ci95_high"), "16");
  EXPECT_EQ(cell(g, "g1", "contacts", "median_ci95_level"), "0.96875");
  EXPECT_EQ(cell(g, "g1", "time_to_covered", "median_ci95_low"), "10");
  EXPECT_EQ(cell(g, "g1", "time_to_covered", "median_ci95_high"), "60");
  const std::string md = read_file(root_ / "sweep" / "report" / "report.md");
  EXPECT_TRUE(has(md, "| 2.667 [0, 9.522] |")) << md;
  EXPECT_FALSE(has(md, "[-")) << md;
}

// scripts/comparison_table.py reads the groups.csv that covsim report writes: each cell the
// median and its interval, and where a group is too small for one, it says so.
TEST_F(ReportCommand, ComparisonTableShowsMediansWithTheirIntervals) {
  const std::string python = "/usr/bin/python3";
  if (!fs::exists(python)) GTEST_SKIP() << python << " not installed";
  for (const std::string mode : {"paper", "safe"}) {
    for (std::int64_t seed = 1; seed <= (mode == "paper" ? 6 : 5); ++seed) {
      FakeRun r;
      r.overrides = {{"controller", "paper"}, {"mode", mode}, {"seed", std::to_string(seed)}};
      r.seed = seed;
      r.time_to_E_1pct = 10.0 * static_cast<double>(seed);
      r.distance = 100.0 * static_cast<double>(seed);
      r.contacts = seed == 6 ? 16 : 0;
      make_run(root_ / "sweep" / (mode + "_" + std::to_string(seed)), r);
    }
  }
  ASSERT_EQ(report({(root_ / "sweep").string(), "--quiet"}), 0) << err_.str();
  const fs::path table = root_ / "table.md";
  const std::string command = python + " " + COVSIM_SOURCE_DIR + "/scripts/comparison_table.py " +
                              (root_ / "sweep" / "report" / "groups.csv").string() + " > " +
                              table.string() + " 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << read_file(table);
  const std::vector<std::string> rows = lines(read_file(table));
  ASSERT_EQ(rows.size(), 4u) << read_file(table);
  EXPECT_EQ(rows[2],
            "| paper | paper | 6 | 35 [10, 60] (6/6) | never (0/6) | never (0/6) | - | "
            "350 [100, 600] | 700 [200, 1200] | 0 [0, 0] | 0 [0, 16] |");
  const std::string none = " [no interval: n < 6]";
  EXPECT_EQ(rows[3], "| paper | safe | 5 | 30" + none +
                         " (5/5) | never (0/5) | never (0/5) | - | 300" + none + " | 600" + none +
                         " | 0" + none + " | 0" + none + " |");
}

// Boxes are named by what sets their groups apart (a setting all runs share is not), not by
// the group ids g1, g2 that only report.md explains.
TEST_F(ReportCommand, BoxesAreNamedByTheirGroupsSettings) {
  if (!gnuplot_available()) GTEST_SKIP() << "gnuplot not installed";
  for (const std::string mode : {"paper", "safe"}) {
    for (std::int64_t seed : {1, 2}) {
      FakeRun r = run_of("2", seed,
                         mode == "safe" && seed == 2 ? std::nullopt : std::optional<double>(10.0),
                         0.0, 2.0);
      r.overrides["mode"] = mode;
      make_run(root_ / "sweep" / (mode + "_" + std::to_string(seed)), r);
    }
  }
  ASSERT_EQ(report({(root_ / "sweep").string(), "--quiet"}), 0) << err_.str();
  const std::string gp = read_file(root_ / "sweep" / "report" / "report.gp");
  EXPECT_TRUE(has(gp, "set xtics (\"paper\" 1, \"safe\" 2) noenhanced")) << gp;
  EXPECT_TRUE(has(gp, "set xtics (\"paper\\n2/2\" 1, \"safe\\n1/2\" 2) noenhanced")) << gp;
  EXPECT_TRUE(has(gp, "set xlabel \"mode\" offset 0,0 noenhanced")) << gp;
  EXPECT_TRUE(has(gp, "set xlabel \"mode / runs that reached it\" offset 0,-1 noenhanced")) << gp;
  EXPECT_TRUE(has(gp, "set title \"Time to covered (E <= 1 %) per group")) << gp;
  for (const std::string& line : lines(gp)) {
    if (line.rfind("set xtics (", 0) == 0) {
      EXPECT_FALSE(has(line, "g1")) << line;
    }
  }
}

TEST_F(ReportCommand, ErrorBandAlignsRunsThatEndEarly) {
  if (!gnuplot_available()) GTEST_SKIP() << "gnuplot not installed";
  const fs::path sweep = root_ / "sweep";
  FakeRun a = run_of("2", 1, 2.0, 0.2, 2.0);
  a.E = {{0, 1}, {1, 0.5}, {2, 0.2}};
  FakeRun b = run_of("2", 2, 2.0, 0.4, 2.0);
  b.E = {{0, 1}, {1, 0.7}, {2, 0.4}};
  FakeRun c = run_of("2", 3, 1.0, 0.6, 2.0);
  c.E = {{0, 1}, {0.5, 0.8}, {1, 0.6}};  // stopped at t = 1, off the others' grid
  make_run(sweep / "a", a);
  make_run(sweep / "b", b);
  make_run(sweep / "c", c);
  ASSERT_EQ(report({sweep.string(), "--quiet"}), 0) << err_.str();
  const fs::path out = sweep / "report";
  const std::vector<std::string> rows = lines(read_file(out / "error_band.csv"));
  ASSERT_EQ(rows.size(), 5u);  // header, t = 0, 0.5, 1, 2
  EXPECT_EQ(rows[0], "group,t,runs,min,q1,median,q3,max");
  // t = 0.5: a and b halfway (0.75, 0.85), c at its row (0.8).
  const std::vector<std::string> half = fields(rows[2]);
  EXPECT_EQ(half[1], "0.5");
  EXPECT_DOUBLE_EQ(number(half[5]), 0.8);
  EXPECT_DOUBLE_EQ(number(half[3]), 0.75);
  // t = 2: c holds 0.6, its final E.
  const std::vector<std::string> end = fields(rows[4]);
  EXPECT_EQ(end[0], "g1");
  EXPECT_EQ(end[2], "3");
  EXPECT_DOUBLE_EQ(number(end[3]), 0.2);
  EXPECT_DOUBLE_EQ(number(end[4]), 0.3);
  EXPECT_DOUBLE_EQ(number(end[5]), 0.4);
  EXPECT_DOUBLE_EQ(number(end[6]), 0.5);
  EXPECT_DOUBLE_EQ(number(end[7]), 0.6);
  for (const char* f : {"plot_error_band.png", "plot_time_to_covered.png",
                        "plot_min_pair_distance.png", "report.gp"}) {
    EXPECT_GT(fs::file_size(out / f), 0u) << f;
  }
  // No run has an obstacle: no clearance plot, and report.md shows only what exists.
  EXPECT_FALSE(fs::exists(out / "plot_min_obstacle_clearance.png"));
  const std::string md = read_file(out / "report.md");
  EXPECT_TRUE(has(md, "](plot_error_band.png)"));
  EXPECT_FALSE(has(md, "plot_min_obstacle_clearance.png"));
  EXPECT_EQ(err_.str(), "");
}

TEST_F(ReportCommand, InterruptedAndFailedRunsAreListedNotAveraged) {
  const fs::path sweep = root_ / "sweep";
  make_run(sweep / "s1", run_of("2", 1, 10.0, 0.0, 2.0));
  make_run(sweep / "s2", run_of("2", 2, 20.0, 0.0, 2.0));
  FakeRun stopped = run_of("2", 3, 1000.0, 0.9, 0.01);
  stopped.status = "interrupted";
  stopped.stop_reason = "SIGTERM";
  make_run(sweep / "s3", stopped);
  FakeRun broken = run_of("2", 4, std::nullopt, 0.9, 0.01);
  broken.status = "failed";
  broken.stop_reason = "robot 1 x at step 12";
  make_run(sweep / "s4", broken);

  ASSERT_EQ(report({sweep.string()}), 0) << err_.str();
  const fs::path out = sweep / "report";
  auto g = groups_table(out / "groups.csv");
  EXPECT_EQ(g.size(), 14u);  // one group, fourteen metrics
  EXPECT_EQ(cell(g, "g1", "time_to_covered", "runs"), "2");
  EXPECT_EQ(cell(g, "g1", "time_to_covered", "mean"), "15");
  EXPECT_EQ(cell(g, "g1", "min_pair_distance", "min"), "2");
  const std::string results = read_file(out / "results.csv");
  EXPECT_TRUE(has(results, "\n../s3,interrupted,")) << results;
  EXPECT_TRUE(has(results, "\n../s4,failed,")) << results;
  EXPECT_EQ(fields(lines(results)[3]).back(), "");  // s3 is in no group

  const std::string md = read_file(out / "report.md");
  const std::size_t interrupted = md.find("## Interrupted runs");
  const std::size_t failed = md.find("## Failed runs");
  ASSERT_NE(interrupted, std::string::npos) << md;
  ASSERT_NE(failed, std::string::npos) << md;
  const std::string interrupted_part = md.substr(interrupted, failed - interrupted);
  EXPECT_TRUE(has(interrupted_part, "| `../s3` |")) << interrupted_part;
  EXPECT_TRUE(has(interrupted_part, "SIGTERM"));
  // The command to run it again, as it was given.
  EXPECT_TRUE(
      has(interrupted_part, "`covsim run scenes/small.yaml --set coverage.k_u=2 --set seed=3`"))
      << interrupted_part;
  EXPECT_TRUE(has(md.substr(failed), "robot 1 x at step 12"));
  EXPECT_TRUE(has(md, "4 run folders; 2 complete in 1 group, 1 interrupted, 1 failed")) << md;
  // The one setting all complete runs share is said once, not as what sets groups apart.
  EXPECT_TRUE(has(md, "Every complete run was given `coverage.k_u=2`.")) << md;
  EXPECT_TRUE(has(md, "| g1 | small |  | 2 | E <= 1 % | 2/2 | 15 [")) << md;
}

TEST_F(ReportCommand, OtherSchemasAndBadJsonAreSkippedAndListed) {
  const fs::path sweep = root_ / "sweep";
  make_run(sweep / "good", run_of("2", 1, 10.0, 0.0, 2.0));
  make_run(sweep / "old", run_of("2", 2, 20.0, 0.0, 2.0), 1);
  make_run(sweep / "broken", run_of("2", 3, 30.0, 0.0, 2.0));
  write(sweep / "broken" / "summary.json", "{\"schema_version\": 2, \"status\": ");

  ASSERT_EQ(report({sweep.string()}), 0) << err_.str();
  const std::string broken = (sweep / "broken" / "summary.json").string();
  EXPECT_TRUE(has(err_.str(), "'" + broken + "' is not valid JSON")) << err_.str();
  EXPECT_TRUE(has(err_.str(), "schema_version 1")) << err_.str();
  const fs::path out = sweep / "report";
  EXPECT_EQ(cell(groups_table(out / "groups.csv"), "g1", "final_uncovered_fraction", "runs"), "1");
  EXPECT_EQ(lines(read_file(out / "results.csv")).size(), 2u);
  const std::string md = read_file(out / "report.md");
  const std::size_t skipped = md.find("## Skipped folders");
  ASSERT_NE(skipped, std::string::npos) << md;
  EXPECT_TRUE(has(md.substr(skipped), broken));
  EXPECT_TRUE(has(md.substr(skipped), (sweep / "old" / "summary.json").string()));
}

TEST_F(ReportCommand, OnlyOtherSchemasIsBadInput) {
  const fs::path sweep = root_ / "sweep";
  make_run(sweep / "a", run_of("2", 1, 10.0, 0.0, 2.0), 1);
  make_run(sweep / "b", run_of("2", 2, 10.0, 0.0, 2.0), 3);
  EXPECT_EQ(report({sweep.string()}), 2);
  EXPECT_TRUE(has(err_.str(), "no run to report below '" + sweep.string() + "'")) << err_.str();
  EXPECT_TRUE(has(err_.str(), "the summaries of all 2 run folders are of another schema"))
      << err_.str();
  EXPECT_TRUE(has(err_.str(), "schema_version 3")) << err_.str();
  EXPECT_FALSE(fs::exists(sweep / "report"));
}

TEST_F(ReportCommand, FoldersWithoutRunsAreBadInput) {
  const fs::path empty = root_ / "sweep";
  fs::create_directories(empty / "logs");
  EXPECT_EQ(report({empty.string()}), 2);
  EXPECT_TRUE(has(err_.str(), "no covsim run folder")) << err_.str();
  EXPECT_TRUE(has(err_.str(), "'" + empty.string() + "'")) << err_.str();
  EXPECT_FALSE(fs::exists(empty / "report"));

  const fs::path missing = root_ / "nope";
  EXPECT_EQ(report({missing.string()}), 2);
  EXPECT_TRUE(has(err_.str(), "'" + missing.string() + "' does not exist")) << err_.str();

  write(root_ / "file", "x");
  EXPECT_EQ(report({(root_ / "file").string()}), 2);
  EXPECT_TRUE(has(err_.str(), "is not a folder")) << err_.str();

  make_run(root_ / "other" / "r", run_of("2", 1, 10.0, 0.0, 2.0));
  EXPECT_EQ(report({(root_ / "other").string(), empty.string()}), 2);
  EXPECT_TRUE(has(err_.str(), "--out DIR is needed")) << err_.str();
  EXPECT_EQ(report({(root_ / "other").string(), empty.string(), "--out", (root_ / "r").string()}),
            2);
  EXPECT_TRUE(has(err_.str(), "below '" + empty.string() + "'")) << err_.str();
  EXPECT_FALSE(fs::exists(root_ / "r"));
  EXPECT_EQ(report({"--bogus"}), 2);
  EXPECT_TRUE(has(err_.str(), "unknown option '--bogus'")) << err_.str();
}

TEST_F(ReportCommand, ReplacesAnEarlierReportAndNothingElse) {
  const fs::path sweep = root_ / "sweep";
  make_run(sweep / "a", run_of("2", 1, 10.0, 0.0, 2.0));
  ASSERT_EQ(report({sweep.string()}), 0) << err_.str();
  // The user's notes in the report folder make it the user's: refused, nothing removed.
  write(sweep / "report" / "notes.txt", "mine");
  make_run(sweep / "b", run_of("2", 2, 20.0, 0.0, 2.0));
  EXPECT_EQ(report({sweep.string()}), 2);
  EXPECT_TRUE(has(err_.str(), "'notes.txt' (a file), which covsim did not write")) << err_.str();
  EXPECT_EQ(read_file(sweep / "report" / "notes.txt"), "mine");
  fs::remove(sweep / "report" / "notes.txt");
  ASSERT_EQ(report({sweep.string()}), 0) << err_.str();
  EXPECT_EQ(lines(read_file(sweep / "report" / "results.csv")).size(), 3u);

  // A forged report marker beside the user's file.
  const fs::path forged = root_ / "U";
  fs::create_directories(forged);
  write(forged / ".covsim-report", "covsim report\nstatus: complete\n");
  write(forged / "keep.txt", "keep");
  EXPECT_EQ(report({sweep.string(), "--out", forged.string()}), 2);
  EXPECT_TRUE(has(err_.str(), "no manifest")) << err_.str();
  EXPECT_EQ(read_file(forged / "keep.txt"), "keep");

  // A folder of the user's, and a run folder, are never replaced.
  const fs::path mine = root_ / "mine";
  fs::create_directories(mine);
  write(mine / "thesis.tex", "precious");
  EXPECT_EQ(report({sweep.string(), "--out", mine.string()}), 2);
  EXPECT_TRUE(has(err_.str(), "refusing the output folder: '" + mine.string() + "'")) << err_.str();
  EXPECT_EQ(read_file(mine / "thesis.tex"), "precious");
  EXPECT_EQ(std::distance(fs::directory_iterator(mine), fs::directory_iterator()), 1);
  EXPECT_EQ(report({sweep.string(), "--out=" + (sweep / "a").string()}), 2);
  EXPECT_TRUE(fs::exists(sweep / "a" / "summary.json"));
  for (const auto& e : fs::directory_iterator(root_)) {
    EXPECT_EQ(e.path().filename().string().find(".partial"), std::string::npos) << e.path();
  }
}

TEST_F(ReportCommand, SameRunTwiceIsWarnedAbout) {
  FakeRun r = run_of("2", 1, 10.0, 0.0, 2.0);
  make_run(root_ / "sweep" / "a", r);
  make_run(root_ / "again" / "a", r);
  ASSERT_EQ(report({(root_ / "sweep").string(), (root_ / "again").string(), "--out",
                    (root_ / "r").string()}),
            0)
      << err_.str();
  EXPECT_TRUE(has(err_.str(), "g1 holds the same run twice")) << err_.str();
  EXPECT_TRUE(has(read_file(root_ / "r" / "report.md"), "same run twice"));
  // One folder given twice is read once.
  ASSERT_EQ(report({(root_ / "sweep").string(), (root_ / "sweep" / "a").string(), "--out",
                    (root_ / "r").string()}),
            0)
      << err_.str();
  EXPECT_EQ(lines(read_file(root_ / "r" / "results.csv")).size(), 2u);
}

TEST_F(ReportCommand, ARunWithoutItsLogIsLeftOutOfTheBandOnly) {
  make_run(root_ / "sweep" / "a", run_of("2", 1, 10.0, 0.0, 2.0));
  make_run(root_ / "sweep" / "b", run_of("2", 2, 20.0, 0.0, 2.0));
  fs::remove(root_ / "sweep" / "b" / "global.csv");
  ASSERT_EQ(report({(root_ / "sweep").string()}), 0) << err_.str();
  const std::string missing = (root_ / "sweep" / "b" / "global.csv").string();
  EXPECT_TRUE(has(err_.str(), "cannot read '" + missing + "': left out of g1's E(t)"))
      << err_.str();
  EXPECT_EQ(cell(groups_table(root_ / "sweep" / "report" / "groups.csv"), "g1",
                 "final_uncovered_fraction", "n"),
            "2");
}

TEST_F(ReportCommand, MarkerAndSummaryDisagreeingIsSkipped) {
  make_run(root_ / "sweep" / "a", run_of("2", 1, 10.0, 0.0, 2.0));
  make_run(root_ / "sweep" / "b", run_of("2", 2, 10.0, 0.0, 2.0));
  write(root_ / "sweep" / "b" / kRunMarker, "covsim run\nstatus: failed\n");
  ASSERT_EQ(report({(root_ / "sweep").string()}), 0) << err_.str();
  EXPECT_TRUE(has(err_.str(), "says status complete but")) << err_.str();
  EXPECT_EQ(lines(read_file(root_ / "sweep" / "report" / "results.csv")).size(), 2u);
}

}  // namespace
}  // namespace covsim
