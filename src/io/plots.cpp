#include "covsim/io/plots.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "covsim/io/gnuplot.hpp"
#include "covsim/io/output_dir.hpp"

namespace fs = std::filesystem;

namespace covsim {
namespace {

// Robot colours (one per robot, cycling): distinct on white.
const char* const kColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd",
                                "#8c564b", "#e377c2", "#17becf", "#bcbd22", "#7f7f7f"};
constexpr int kColourCount = sizeof kColours / sizeof kColours[0];
constexpr int kMaxKeyedRobots = 12;  // more robots share one legend entry

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

// A gnuplot single-quoted string: only the quote itself needs doubling.
std::string gp_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'')
      out += "''";
    else if (c == '\n' || c == '\r')
      out += ' ';
    else
      out += c;
  }
  return out + "'";
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  std::istringstream in(line);
  while (std::getline(in, cur, ',')) out.push_back(cur);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

bool to_double(const std::string& s, double& v) {
  if (s.empty()) return false;
  char* end = nullptr;
  v = std::strtod(s.c_str(), &end);
  return end != s.c_str() && *end == '\0';
}

// Calls f(fields) for every data row of a CSV (header skipped); false when it cannot be read.
template <typename F>
bool for_each_row(const fs::path& file, F f) {
  std::ifstream in(file);
  if (!in) return false;
  std::string line;
  if (!std::getline(in, line)) return true;  // empty file: no header, no rows
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    f(split(line));
  }
  return true;
}

struct Track {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};

struct Box {
  double xmin = INFINITY, xmax = -INFINITY, ymin = INFINITY, ymax = -INFINITY;
  void add(double x, double y) {
    xmin = std::min(xmin, x);
    xmax = std::max(xmax, x);
    ymin = std::min(ymin, y);
    ymax = std::max(ymax, y);
  }
};

// What the logs hold: the time range, activation times, each robot's first and last point.
struct LogDigest {
  double t0 = 0, t1 = 0;
  std::size_t global_rows = 0;
  std::vector<double> activations;  ///< sorted, each once
  std::map<int, Track> tracks;
  Box extent;  ///< of the paths
};

// Reads global.csv, events.csv and timeseries.csv; each one missing or empty is a warning
// that names the plots it costs.
LogDigest read_logs(const fs::path& dir, std::vector<std::string>& warnings) {
  const fs::path global_csv = dir / "global.csv";
  const fs::path series_csv = dir / "timeseries.csv";
  const fs::path events_csv = dir / "events.csv";
  LogDigest logs;
  if (!for_each_row(global_csv, [&](const std::vector<std::string>& f) {
        double t;
        if (f.empty() || !to_double(f[0], t)) return;
        if (logs.global_rows == 0) logs.t0 = t;
        logs.t0 = std::min(logs.t0, t);
        logs.t1 = std::max(logs.t1, t);
        ++logs.global_rows;
      })) {
    warnings.push_back("cannot read " + global_csv.string() + ": error and distance plots skipped");
  } else if (logs.global_rows == 0) {
    warnings.push_back(global_csv.string() + " has no rows: error and distance plots skipped");
  }
  if (!for_each_row(events_csv, [&](const std::vector<std::string>& f) {
        double t;
        if (f.size() >= 2 && f[1] == "activated" && to_double(f[0], t))
          logs.activations.push_back(t);
      })) {
    warnings.push_back("cannot read " + events_csv.string() + ": no supervisor activations drawn");
  }
  if (!for_each_row(series_csv, [&](const std::vector<std::string>& f) {
        double k, x, y;
        if (f.size() < 4 || !to_double(f[1], k) || !to_double(f[2], x) || !to_double(f[3], y))
          return;
        const int robot = static_cast<int>(k);
        auto it = logs.tracks.find(robot);
        if (it == logs.tracks.end()) it = logs.tracks.emplace(robot, Track{x, y, x, y}).first;
        logs.extent.add(x, y);
        it->second.x1 = x;
        it->second.y1 = y;
      })) {
    warnings.push_back("cannot read " + series_csv.string() + ": paths plot skipped");
  } else if (logs.tracks.empty()) {
    warnings.push_back(series_csv.string() + " has no rows: paths plot skipped");
  }
  // One line per activation: the supervisor logs one row for the team and one per agent.
  std::vector<double>& a = logs.activations;
  std::sort(a.begin(), a.end());
  a.erase(std::unique(a.begin(), a.end()), a.end());
  return logs;
}

// The script's preamble: terminal, CSV input, the robots' line colours.
void write_preamble(std::ostringstream& gp, const std::string& scene_name) {
  std::string one_line = scene_name;
  std::replace(one_line.begin(), one_line.end(), '\n', ' ');
  std::replace(one_line.begin(), one_line.end(), '\r', ' ');
  gp << "# covsim plots of scene " << one_line << ".\n"
     << gnuplot_terminal("plots.gp", 1000, 700) << "set datafile separator comma\n"
     << "# NaN is 'missing': a robot's path connects across the other robots' rows\n"
     << "set datafile missing NaN\n"
     << "set grid\n"
     << "set key box opaque\n";
  for (int k = 0; k < kColourCount; ++k) {
    gp << "set linetype " << (k + 1) << " lc rgb '" << kColours[k] << "' lw 2\n";
  }
  gp << "set linetype cycle " << kColourCount << "\n";
}

// Fig. 10: the normalised global coverage error with the supervisor's activations. `scene`
// is the titles' suffix, `xr` the time range command (or empty).
void write_error_plot(std::ostringstream& gp, const std::vector<double>& activations,
                      const std::string& scene, const std::string& xr) {
  gp << "\n# --- E(t) ---\n"
     << gnuplot_output("plot_error") << "\n"
     << "set title " << gp_quote("Global coverage error E(t)" + scene) << " noenhanced\n"
     << "set xlabel 't [s]'\n"
     << "set ylabel 'E(t): fraction of D with Q < C* [-]'\n"
     << xr << "set yrange [0:1.05]\n"
     << "set key default\n"
     << "set key top right box opaque\n";
  for (double t : activations) {
    gp << "set arrow from " << num(t) << ", graph 0 to " << num(t)
       << ", graph 1 nohead dt 2 lw 1.5 lc rgb '#404040'\n";
  }
  gp << "plot 'global.csv' skip 1 using 1:2 with lines lw 2 lc rgb '#1f77b4' title 'E(t)'";
  if (!activations.empty()) {
    gp << ", \\\n     NaN with lines dt 2 lw 1.5 lc rgb '#404040' title 'supervisor activation'";
  }
  gp << "\nunset arrow\n";
}

// Fig. 11A: minimum distances against the avoidance and detection radii.
void write_distance_plot(std::ostringstream& gp, const PlotInputs& in, int robots,
                         const std::string& scene, const std::string& xr,
                         std::vector<std::string>& warnings) {
  gp << "\n# --- distances ---\n"
     << gnuplot_output("plot_distances") << "\n"
     << "set title " << gp_quote("Minimum distances" + scene) << " noenhanced\n"
     << "set xlabel 't [s]'\n"
     << "set ylabel 'distance [m]'\n"
     << xr << "set yrange [0:*]\n"
     << "set key default\n"
     << "set key top right box opaque\n"
     << "set offsets 0, 0, graph 0.3, 0  # headroom for the key\n"
     << "plot ";
  std::vector<std::string> items;
  if (robots >= 2) {
    items.push_back(
        "'global.csv' skip 1 using 1:3 with lines lw 2 lc rgb '#1f77b4' "
        "title 'min inter-agent distance'");
  }
  if (!in.obstacles.empty()) {
    items.push_back(
        "'global.csv' skip 1 using 1:4 with lines lw 2 lc rgb '#ff7f0e' "
        "title 'min agent-obstacle clearance'");
  }
  items.push_back(num(in.r) + " with lines lw 2 dt 2 lc rgb 'red' title " +
                  gp_quote("avoidance radius r = " + num(in.r) + " m"));
  items.push_back(num(in.R_d) + " with lines lw 2 dt 2 lc rgb '#00a000' title " +
                  gp_quote("detection radius R_d = " + num(in.R_d) + " m"));
  for (std::size_t i = 0; i < items.size(); ++i) gp << (i > 0 ? ", \\\n     " : "") << items[i];
  gp << "\n";
  if (robots < 2 && in.obstacles.empty()) {
    warnings.push_back("one robot and no obstacles: the distance plot shows only r and R_d");
  }
}

// Fig. 11B: the paths, start dots and end crosses, equal scale; `extent` is the paths' box.
void write_paths_plot(std::ostringstream& gp, const PlotInputs& in,
                      const std::map<int, Track>& tracks, Box extent, int robots,
                      const std::string& scene) {
  gp << "\n# --- paths ---\n"
     << "$ends << EOD\n";
  for (const auto& [k, tr] : tracks) {
    gp << num(tr.x0) << ',' << num(tr.y0) << ',' << num(tr.x1) << ',' << num(tr.y1) << ','
       << (k % kColourCount + 1) << "\n";
  }
  gp << "EOD\n"
     << gnuplot_output("plot_paths") << "\n"
     << "set title " << gp_quote("Robot paths" + scene) << " noenhanced\n"
     << "set xlabel 'x [m]'\n"
     << "set ylabel 'y [m]'\n"
     << "set size ratio -1\n"
     << "set offsets 0, 0, 0, 0\n"
     << "set key default\n"
     << "set key outside right top box opaque\n";
  int object = 1;
  if (in.domain) {
    // D's outline; the view holds D and every path (robots may leave D), with a margin.
    const Domain& d = *in.domain;
    extent.add(d.xmin, d.ymin);
    extent.add(d.xmax, d.ymax);
    gp << "set object " << object++ << " rect from " << num(d.xmin) << "," << num(d.ymin) << " to "
       << num(d.xmax) << "," << num(d.ymax)
       << " behind fs empty border lc rgb 'black' lw 1.5 dt 2\n";
  }
  const double margin =
      0.03 * std::max({extent.xmax - extent.xmin, extent.ymax - extent.ymin, 1.0});
  gp << "set xrange [" << num(extent.xmin - margin) << ":" << num(extent.xmax + margin) << "]\n"
     << "set yrange [" << num(extent.ymin - margin) << ":" << num(extent.ymax + margin) << "]\n";
  for (const Obstacle& o : in.obstacles) {
    gp << "set object " << object++ << " circle at " << num(o.centre.x()) << ","
       << num(o.centre.y()) << " size " << num(o.radius)
       << " front fc rgb '#b0b0b0' fs solid 0.8 border lc rgb 'black'\n";
  }
  gp << "plot ";
  bool first = true;
  for (int k = 0; k < robots; ++k) {
    if (tracks.count(k) == 0) continue;
    gp << (first ? "" : ", \\\n     ") << "'timeseries.csv' skip 1 using ($2==" << k
       << " ? $3 : NaN):4 with lines lt " << (k % kColourCount + 1) << " "
       << (k < kMaxKeyedRobots ? "title 'robot " + std::to_string(k) + "'"
                               : std::string("notitle"));
    first = false;
  }
  gp << ", \\\n     $ends using 1:2:5 with points pt 7 ps 1.6 lc variable notitle"
     << ", \\\n     $ends using 3:4:5 with points pt 2 ps 2 lw 3 lc variable notitle"
     << ", \\\n     NaN with points pt 7 ps 1.6 lc rgb 'black' title 'start'"
     << ", \\\n     NaN with points pt 2 ps 2 lw 3 lc rgb 'black' title 'end'"
     << (in.domain ? ", \\\n     NaN with lines lw 1.5 dt 2 lc rgb 'black' title 'domain D'" : "")
     << "\n"
     << "unset object\n";
}

}  // namespace

std::vector<std::string> write_plots(const PlotInputs& in) {
  if (!gnuplot_available()) return {kGnuplotMissing};
  std::vector<std::string> warnings;
  const LogDigest logs = read_logs(in.dir, warnings);
  int robots = in.robots;
  if (robots <= 0 && !logs.tracks.empty()) robots = logs.tracks.rbegin()->first + 1;

  std::ostringstream gp;
  write_preamble(gp, in.scene_name);
  const std::string scene = in.scene_name.empty() ? std::string() : " (" + in.scene_name + ")";
  const std::string xr =
      logs.t1 > logs.t0 ? "set xrange [" + num(logs.t0) + ":" + num(logs.t1) + "]\n" : "";
  if (logs.global_rows > 0) {
    write_error_plot(gp, logs.activations, scene, xr);
    write_distance_plot(gp, in, robots, scene, xr, warnings);
  }
  if (!logs.tracks.empty()) write_paths_plot(gp, in, logs.tracks, logs.extent, robots, scene);
  gp << "\nunset output\n";

  if (logs.global_rows == 0 && logs.tracks.empty()) return warnings;
  write_file_atomic(in.dir / "plots.gp", gp.str());
  std::vector<std::string> stems;
  if (logs.global_rows > 0) stems = {"plot_error", "plot_distances"};
  if (!logs.tracks.empty()) stems.push_back("plot_paths");
  for (std::string& w : run_gnuplot(in.dir, "plots.gp", stems, in.formats))
    warnings.push_back(std::move(w));
  return warnings;
}

}  // namespace covsim
