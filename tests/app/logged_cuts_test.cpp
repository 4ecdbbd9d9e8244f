// Every cut in the logs: a check of the controller's law that reads only timeseries.csv as
// written. A coverage row without cuts applies exactly the law's (u, omega); each rule that
// changed the command is named in the row, and what it did is what that rule can do.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "covsim/app/cli.hpp"
#include "support/files.hpp"

namespace covsim {
namespace {

namespace fs = std::filesystem;

struct Row {
  std::string mode, cuts;
  double u = 0, omega = 0, law_u = 0, law_omega = 0;
  std::string u_text, omega_text, law_u_text, law_omega_text;
};

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) out.push_back(cell);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

std::vector<Row> read_rows(const fs::path& csv) {
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "t,robot,x,y,theta,u,omega,mode,e,law_u,law_omega,cuts");
  std::vector<Row> rows;
  while (std::getline(in, line)) {
    const std::vector<std::string> c = split(line);
    EXPECT_EQ(c.size(), 12u) << line;
    if (c.size() != 12u || c[7] == "end") continue;
    Row r;
    r.mode = c[7];
    r.cuts = c[11];
    r.u_text = c[5];
    r.omega_text = c[6];
    r.law_u_text = c[9];
    r.law_omega_text = c[10];
    r.u = std::stod(c[5]);
    r.omega = std::stod(c[6]);
    r.law_u = std::stod(c[9]);
    r.law_omega = std::stod(c[10]);
    rows.push_back(r);
  }
  return rows;
}

bool has_cut(const Row& r, const std::string& cut) {
  return ("+" + r.cuts + "+").find("+" + cut + "+") != std::string::npos;
}

// The paper's scene with the obstacles' surface rule, every step logged: the rows of the run
// that hid the cut (robot 3 near 55.7 s of seed 1) are among them.
TEST(LoggedCuts, EveryDifferenceBetweenLawAndCommandIsNamedInTheRow) {
  const fs::path out = fresh_temp_dir("logged_cuts");
  std::ostringstream o, e;
  ASSERT_EQ(
      cli_main({"run", std::string(COVSIM_SOURCE_DIR) + "/scenes/panagou2015_local.yaml", "--seed",
                "1", "--duration", "60", "--no-render", "--quiet", "--out", out.string(), "--set",
                "outputs.record_every=0.01", "--set", "outputs.plots=false"},
               o, e),
      0)
      << e.str();
  const std::vector<Row> rows = read_rows(out / "timeseries.csv");
  ASSERT_GT(rows.size(), 20000u);
  std::map<std::string, int> count;
  for (const Row& r : rows) {
    for (const char* cut :
         {"obstacle_bound", "rear_rule", "limits", "safety", "deadlock", "drive_limit"}) {
      if (has_cut(r, cut)) ++count[cut];
    }
    if (r.mode == "coverage" && r.cuts.empty()) {
      // Exactly the law: the very same text, so the very same double.
      EXPECT_EQ(r.u_text, r.law_u_text);
      EXPECT_EQ(r.omega_text, r.law_omega_text);
    }
    if (r.mode == "coverage" && has_cut(r, "obstacle_bound") && !has_cut(r, "drive_limit")) {
      // The surface rule cuts u towards zero and leaves omega alone.
      EXPECT_LE(r.u, r.law_u + 1e-15);
      EXPECT_GE(r.u, std::min(0.0, r.law_u) - 1e-15);
      EXPECT_EQ(r.omega_text, r.law_omega_text);
    }
  }
  // The rule that used to hide in coverage rows does act in this run, and is named.
  EXPECT_GT(count["obstacle_bound"], 100);
  EXPECT_GT(count["drive_limit"], 100);
  fs::remove_all(out);
}

}  // namespace
}  // namespace covsim
