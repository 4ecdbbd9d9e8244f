// The figures of a report over many runs, drawn by gnuplot: E(t) of each group of runs as a
// median with its interquartile band, and box plots of the time to covered and of the
// minimum distances per group. The script (report.gp) and the E(t) data (error_band.csv)
// are kept next to the PNGs so users can edit and re-run them.
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "covsim/core/statistics.hpp"
#include "covsim/io/gnuplot.hpp"

namespace covsim {

/// One group of runs (the same scene and settings, seeds differing), as the plots see it.
struct ReportPlotGroup {
  std::string label;     ///< its id in the E(t) key and error_band.csv, e.g. "g1"
  std::string settings;  ///< what sets it apart, for the E(t) key, e.g. "mode=safe"
  /// Its name under its box, a line for each of ReportPlotInputs::name_axis, e.g.
  /// "paper\nsafe"; empty: `label`.
  std::string name;
  std::size_t runs = 0;        ///< complete runs in the group
  SeriesBand error;            ///< E(t) across its runs; empty: none had a readable global.csv
  std::size_t error_runs = 0;  ///< the runs in `error`
  std::string covered;         ///< what covered means for its runs, e.g. "E <= 1 %"; empty: unknown
  std::vector<double> time_to_covered;         ///< s, of the runs that reached it
  std::vector<double> min_pair_distance;       ///< m, of the runs that have one
  std::vector<double> min_obstacle_clearance;  ///< m, of the runs that have one
  std::optional<double> r;  ///< the avoidance radius, m, when all its runs share one
};

struct ReportPlotInputs {
  std::filesystem::path dir;  ///< receives the plots, the script and error_band.csv
  std::vector<ReportPlotGroup> groups;
  std::string name_axis;  ///< what the lines of the groups' names are, e.g. "controller / mode"
  std::vector<std::string> formats = plot_extensions(PlotFormats::png_svg);  ///< png first
};

struct ReportPlots {
  std::vector<std::string> files;  ///< the PNGs written, in the order to show them
  std::vector<std::string> warnings;
};

/// Writes, in dir, plot_error_band.png (median E(t) per group with its interquartile band),
/// plot_time_to_covered.png, plot_min_pair_distance.png (with each group's r) and
/// plot_min_obstacle_clearance.png (boxes from quartile 1 to 3, a line at the median,
/// whiskers to the minimum and maximum, one dot per run), each only when some group has
/// data for it, each also in the other `formats` (plot_time_to_covered.svg...), and the script
/// report.gp with error_band.csv. Without gnuplot writes nothing and returns only the warning
/// kGnuplotMissing. Throws std::runtime_error naming the script when gnuplot fails or leaves a
/// plot unwritten (run_gnuplot: then no plot is written).
ReportPlots write_report_plots(const ReportPlotInputs& in);

}  // namespace covsim
