// The run's figures, drawn by gnuplot from the CSV logs (like figs. 10 and 11 of the paper).
// The gnuplot script is kept next to the PNGs (plots.gp) so users can edit and re-run it.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "covsim/core/geometry.hpp"
#include "covsim/io/gnuplot.hpp"

namespace covsim {

struct PlotInputs {
  std::filesystem::path dir;  ///< holds timeseries.csv, global.csv, events.csv; receives the plots
  double r = 0.0;             ///< avoidance radius, m (red line)
  double R_d = 0.0;           ///< detection radius, m (green line)
  int robots = 0;             ///< team size; <= 0: taken from timeseries.csv
  std::string scene_name;
  std::vector<Obstacle> obstacles;  ///< optional: drawn on the paths plot
  std::optional<Domain> domain;     ///< optional: the paths plot's extent and D's outline
  std::vector<std::string> formats = plot_extensions(PlotFormats::png_svg);  ///< png first
};

/// Writes dir/plot_error.png (E(t), dashed lines at supervisor activations from events.csv),
/// dir/plot_distances.png (minimum inter-agent distance and obstacle clearance vs t, lines
/// at r and R_d), dir/plot_paths.png (each robot's x-y path, start dot, end cross, equal
/// scale), each also in the other `formats` (plot_paths.svg...), and the script dir/plots.gp.
/// Returns warnings (missing or empty logs, gnuplot's own warnings); without gnuplot returns
/// only kGnuplotMissing and writes nothing. Throws std::runtime_error naming the script when
/// gnuplot fails or leaves a plot unwritten (run_gnuplot: then no plot is written).
std::vector<std::string> write_plots(const PlotInputs& in);

}  // namespace covsim
