#include "covsim/io/report_plots.hpp"

#include <algorithm>
#include <cstdio>
#include <set>
#include <sstream>

#include "covsim/io/gnuplot.hpp"
#include "covsim/io/output_dir.hpp"
#include "covsim/io/run_log.hpp"

namespace fs = std::filesystem;

namespace covsim {
namespace {

// Group colours (one per group, cycling), as the run plots' robot colours.
const char* const kColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd",
                                "#8c564b", "#e377c2", "#17becf", "#bcbd22", "#7f7f7f"};
constexpr int kColourCount = sizeof kColours / sizeof kColours[0];

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

// A gnuplot double-quoted string, in which "\n" breaks a tic label onto two lines.
std::string gp_quote(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\')
      out += std::string("\\") + c;
    else if (c == '\n')
      out += "\\n";
    else if (c != '\r')
      out += c;
  }
  return out + "\"";
}

int linetype(std::size_t group) { return static_cast<int>(group % kColourCount) + 1; }

// One box per group at x = 1, 2, ...: quartile 1 to 3, whiskers to the extremes, a black
// line at the median, the runs as dots spread across the box so equal values stay visible.
// `tic` names each group on the x axis, `xlabel` says what its lines are. False when no group
// has a value to draw.
template <typename Values, typename Tic>
bool box_plot(std::ostream& gp, const std::vector<ReportPlotGroup>& groups, const std::string& stem,
              const std::string& title, const std::string& xlabel, const std::string& ylabel,
              Values values, Tic tic, bool draw_r) {
  std::ostringstream boxes, dots, radii, tics;
  std::size_t tic_lines = 1;
  for (std::size_t k = 0; k < groups.size(); ++k) {
    const double x = static_cast<double>(k + 1);
    const std::string name = tic(groups[k]);
    tic_lines = std::max(tic_lines,
                         static_cast<std::size_t>(std::count(name.begin(), name.end(), '\n')) + 1);
    // gnuplot reads an explicit tic label as a format: "E <= 1 %" needs its '%' doubled.
    std::string label;
    for (char c : name) label += c == '%' ? std::string("%%") : std::string(1, c);
    tics << (k > 0 ? ", " : "") << gp_quote(label) << " " << num(x);
    const std::vector<double>& v = values(groups[k]);
    if (draw_r && groups[k].r) radii << num(x) << "," << num(*groups[k].r) << "\n";
    if (v.empty()) continue;
    const SampleSummary s = summarise(v);
    boxes << num(x) << "," << num(s.min) << "," << num(s.q1) << "," << num(s.median) << ","
          << num(s.q3) << "," << num(s.max) << "," << linetype(k) << "\n";
    for (std::size_t i = 0; i < v.size(); ++i) {
      const double spread =
          v.size() > 1 ? 0.3 * (static_cast<double>(i) / static_cast<double>(v.size() - 1) - 0.5)
                       : 0.0;
      dots << num(x + spread) << "," << num(v[i]) << "\n";
    }
  }
  if (boxes.str().empty()) return false;
  // gnuplot leaves room for one line of tic labels above the axis label.
  const int xlabel_offset = -static_cast<int>(tic_lines - 1);
  gp << "\n# --- " << title << " ---\n"
     << "$boxes << EOD\n"
     << "# x,min,q1,median,q3,max,linetype\n"
     << boxes.str() << "EOD\n"
     << "$dots << EOD\n"
     << dots.str() << "EOD\n";
  if (!radii.str().empty()) gp << "$radii << EOD\n" << radii.str() << "EOD\n";
  gp << gnuplot_output(stem) << "\n"
     << "set title " << gp_quote(title) << " noenhanced\n"
     << "set xlabel " << gp_quote(xlabel) << " offset 0," << xlabel_offset << " noenhanced\n"
     << "set ylabel " << gp_quote(ylabel) << " noenhanced\n"
     << "set xrange [0.4:" << num(static_cast<double>(groups.size()) + 0.6) << "]\n"
     << "set yrange [0:*]\n"
     << "set offsets 0, 0, graph 0.2, 0  # headroom for the key\n"
     << "set xtics (" << tics.str() << ") noenhanced\n"
     << (tic_lines > 1 ? "set bmargin " + std::to_string(tic_lines + 3) + "\n" : "")
     << "set style fill solid 0.35 border\n"
     << "set boxwidth 0.5\n"
     << "plot $boxes using 1:3:2:6:5:7 with candlesticks whiskerbars 0.5 lc variable notitle, \\\n"
     << "     $boxes using 1:4:4:4:4 with candlesticks lw 3 lc rgb 'black' title 'median', \\\n"
     << "     $dots using 1:2 with points pt 7 ps 0.9 lc rgb '#303030' title 'runs'";
  if (!radii.str().empty()) {
    gp << ", \\\n     $radii using ($1-0.35):2:(0.7):(0) with vectors nohead lw 2 dt 2 "
          "lc rgb 'red' title 'avoidance radius r'";
  }
  gp << "\nset xtics autofreq\nset offsets 0, 0, 0, 0\nunset bmargin\n";
  return true;
}

// The script's preamble: terminal, CSV input, the groups' line colours.
void write_preamble(std::ostream& gp) {
  gp << "# covsim report plots.\n"
     << gnuplot_terminal("report.gp", 1000, 700) << "set datafile separator comma\n"
     << "set grid\n"
     << "set key top right box opaque\n";
  for (int k = 0; k < kColourCount; ++k) {
    gp << "set linetype " << (k + 1) << " lc rgb '" << kColours[k] << "' lw 2\n";
  }
  gp << "set linetype cycle " << kColourCount << "\n";
}

// E(t): rows of all groups in one file, `band_csv` (error_band.csv's text), each group's rows
// picked by their range (`every`). False when no group has an E(t) band to draw.
bool error_band_plot(std::ostream& gp, const std::vector<ReportPlotGroup>& groups,
                     std::string& band_csv) {
  std::ostringstream csv;
  csv << "group,t,runs,min,q1,median,q3,max\n";
  std::vector<std::string> curves;
  std::size_t row = 0;
  for (std::size_t k = 0; k < groups.size(); ++k) {
    const ReportPlotGroup& g = groups[k];
    const SeriesBand& b = g.error;
    if (b.t.empty()) continue;
    const std::size_t first = row;
    for (std::size_t i = 0; i < b.t.size(); ++i, ++row) {
      csv << g.label << ',' << format_double(b.t[i]) << ',' << g.error_runs << ','
          << format_double(b.min[i]) << ',' << format_double(b.q1[i]) << ','
          << format_double(b.median[i]) << ',' << format_double(b.q3[i]) << ','
          << format_double(b.max[i]) << '\n';
    }
    const std::string rows = "every ::" + std::to_string(first) + "::" + std::to_string(row - 1);
    const std::string lt = std::to_string(linetype(k));
    curves.push_back("'error_band.csv' skip 1 " + rows + " using 2:5:7 with filledcurves lt " + lt +
                     " fs transparent solid 0.2 noborder notitle");
    curves.push_back("'error_band.csv' skip 1 " + rows + " using 2:6 with lines lt " + lt +
                     " title " +
                     gp_quote(g.label + (g.settings.empty() ? "" : ": " + g.settings) + " (" +
                              std::to_string(g.error_runs) + " runs)") +
                     " noenhanced");
  }
  band_csv = csv.str();
  if (curves.empty()) return false;
  gp << "\n# --- E(t) across the runs of each group ---\n"
     << gnuplot_output("plot_error_band") << "\n"
     << "set title 'Global coverage error E(t): median over the runs of each group, band "
        "from quartile 1 to 3'\n"
     << "set xlabel 't [s]'\n"
     << "set ylabel 'E(t): fraction of D with Q < C* [-]'\n"
     << "set xrange [*:*]\n"
     << "set yrange [0:1.05]\n"
     << "plot ";
  for (std::size_t i = 0; i < curves.size(); ++i) gp << (i > 0 ? ", \\\n     " : "") << curves[i];
  gp << "\n";
  return true;
}

// The per-group box plots (time to covered, minimum pair distance, minimum obstacle
// clearance); appends the stem of each one drawn to `stems`.
void group_box_plots(std::ostream& gp, const ReportPlotInputs& in,
                     std::vector<std::string>& stems) {
  // Groups of one scene and settings differ in their covered threshold (the scene file was
  // edited between runs): only that line tells their boxes apart.
  const auto name = [](const ReportPlotGroup& g) { return g.name.empty() ? g.label : g.name; };
  std::set<std::string> names, covered;
  for (const ReportPlotGroup& g : in.groups) {
    names.insert(name(g));
    covered.insert(g.covered.empty() ? "-" : g.covered);
  }
  const bool names_clash = names.size() < in.groups.size();
  const auto covered_line = [](const ReportPlotGroup& g) {
    return "\n" + (g.covered.empty() ? std::string("-") : g.covered);
  };
  const std::string axis = in.name_axis.empty() ? std::string("group") : in.name_axis;
  const std::string covered_axis = " / covered at";
  const auto label = [&](const ReportPlotGroup& g) {
    return name(g) + (names_clash ? covered_line(g) : "");
  };
  const std::string label_axis = axis + (names_clash ? covered_axis : "");
  // Groups of different scenes may be covered at different E: then each box says at which.
  const bool one_covered = covered.size() == 1;
  const std::string title = "Time to covered" +
                            (one_covered && !in.groups.empty() && !in.groups.front().covered.empty()
                                 ? " (" + in.groups.front().covered + ")"
                                 : std::string()) +
                            " per group (runs that reached it)";
  if (box_plot(
          gp, in.groups, "plot_time_to_covered", title,
          axis + (one_covered ? "" : covered_axis) + " / runs that reached it",
          "time to covered [s]",
          [](const ReportPlotGroup& g) -> const std::vector<double>& { return g.time_to_covered; },
          [&](const ReportPlotGroup& g) {
            return name(g) + (one_covered ? "" : covered_line(g)) + "\n" +
                   std::to_string(g.time_to_covered.size()) + "/" + std::to_string(g.runs);
          },
          false)) {
    stems.push_back("plot_time_to_covered");
  }
  if (box_plot(
          gp, in.groups, "plot_min_pair_distance",
          "Minimum distance between two robots over each run", label_axis,
          "minimum pair distance [m]",
          [](const ReportPlotGroup& g) -> const std::vector<double>& {
            return g.min_pair_distance;
          },
          label, true)) {
    stems.push_back("plot_min_pair_distance");
  }
  if (box_plot(
          gp, in.groups, "plot_min_obstacle_clearance",
          "Minimum clearance between a robot and an obstacle over each run", label_axis,
          "minimum obstacle clearance [m]",
          [](const ReportPlotGroup& g) -> const std::vector<double>& {
            return g.min_obstacle_clearance;
          },
          label, false)) {
    stems.push_back("plot_min_obstacle_clearance");
  }
}

}  // namespace

ReportPlots write_report_plots(const ReportPlotInputs& in) {
  ReportPlots out;
  if (!gnuplot_available()) {
    out.warnings.push_back(kGnuplotMissing);
    return out;
  }
  std::ostringstream gp;
  write_preamble(gp);
  std::vector<std::string> stems;
  std::string band_csv;
  const bool band = error_band_plot(gp, in.groups, band_csv);
  if (band) stems.push_back("plot_error_band");
  group_box_plots(gp, in, stems);
  if (stems.empty()) return out;
  gp << "\nunset output\n";

  if (band) write_file_atomic(in.dir / "error_band.csv", band_csv);
  write_file_atomic(in.dir / "report.gp", gp.str());
  out.warnings = run_gnuplot(in.dir, "report.gp", stems, in.formats);
  for (const std::string& stem : stems) out.files.push_back(stem + ".png");
  return out;
}

}  // namespace covsim
