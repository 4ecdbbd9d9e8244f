// Frames made for people: the robot cameras' mosaic, each tile bordered and labelled with its
// robot, and the overview's decorations (time, E, a scale bar, a colour bar for Q, robot ids).
// Plain images in and out; OpenCV stays inside frame_panels.cpp.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "covsim/core/image.hpp"

namespace covsim {

/// Where the tiles of a mosaic go. Tiles sit in a grid of cols x rows cells of tile size plus a
/// border; the rows hold tiles left to right, then top to bottom, and the cells the tiles leave
/// (at most cols - 1) hold the legend. A caption strip runs under the grid.
struct MosaicLayout {
  int cols = 0, rows = 0;
  int tile_width = 0, tile_height = 0;
  int border = 0;   ///< pixels around each tile
  int caption = 0;  ///< height of the strip under the grid
  int width = 0, height = 0;
};

/// The layout for `tiles` tiles of one size: of the grids whose aspect stays within 3:1 (or a
/// single row where none does), the one that leaves the fewest cells to the legend, the squarer
/// on a tie. Throws std::invalid_argument on no tiles or a non-positive tile size.
MosaicLayout mosaic_layout(std::size_t tiles, int tile_width, int tile_height);

/// What a mosaic's tiles and caption say.
struct MosaicText {
  std::vector<std::string> labels;       ///< one per tile, drawn in its top-left corner
  std::vector<Eigen::Vector3f> colours;  ///< one per tile (RGB in [0, 1]): label and border
  std::string caption;                   ///< the strip under the grid, e.g. the time
  /// When positive, the strip's right end holds the colour bar of Q from 0 to this C* (the
  /// heatmaps' colours), for tiles whose ground shows coverage.
  double colour_bar_c_star = 0.0;
  std::vector<std::string> legend;  ///< lines for the legend cells
};

/// Tiles of one size into `out` at mosaic_layout's size. Throws std::invalid_argument on no
/// tiles, a null, empty or mismatched tile, pixels of the wrong length, or labels or colours
/// that do not match the tiles' count.
void labelled_mosaic(const std::vector<const BgrImage*>& tiles, const MosaicText& text,
                     BgrImage& out);

/// What the overview's decorations show.
struct OverviewText {
  double t = 0.0;                         ///< s
  double E = 0.0;                         ///< fraction of D not yet covered
  double c_star = 1.0;                    ///< the colour bar's top
  double metres_per_pixel = 0.0;          ///< of the rendered image (square pixels)
  std::vector<Eigen::Vector2d> robots;    ///< robots' positions in the image's pixels
  std::vector<std::string> robot_labels;  ///< drawn beside each robot
  int footprint_line_width = 2;           ///< pixels, of the render's footprint outlines
};

/// Width of the panel decorate_overview adds on the right for an overview `height` pixels
/// high, so that the video's size is known before the first frame.
int overview_panel_width(int height);

/// `render` with the time and E in its top-left corner (drawn last, on an opaque box, so that
/// whatever crosses the corner leaves it readable), a scale bar in its bottom-left corner
/// and each robot's label beside it, and a panel on the right with the colour bar of Q from 0 to
/// C* (the heatmap's colours) and the colours' key. Throws std::invalid_argument on an empty or
/// malformed image, a non-positive scale, or labels that do not match the robots.
void decorate_overview(const BgrImage& render, const OverviewText& text, BgrImage& out);

/// E as the overview's label gives it, in percent: one decimal down to 0.1 %, two significant
/// digits below ("0.00087 %": a few cells left must not read as "0.0 %"), "0 %" only at 0.
std::string coverage_percent(double E);

}  // namespace covsim
