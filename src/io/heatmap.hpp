// Coverage maps as images in the paper's colours: dark blue for Q = 0 up to dark red for
// Q >= C* (OpenCV's JET colour map on Q / C*). OpenCV stays inside heatmap.cpp.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "covsim/core/coverage_map.hpp"
#include "covsim/core/geometry.hpp"
#include "covsim/core/image.hpp"
#include "covsim/core/sensing.hpp"

namespace covsim {

/// What is drawn over the map: footprints (white sector outlines), obstacles (discs of
/// obstacle_colour), robots (small discs with a heading line, each with its label beside it)
/// and waypoints (black circles).
struct HeatmapOverlay {
  std::vector<Pose> robots;
  SensingParams sensing;
  bool draw_footprints = true;
  std::vector<Obstacle> obstacles;
  std::vector<Eigen::Vector2d> waypoints;
  /// One per robot, drawn beside it (its id), or none.
  std::vector<std::string> robot_labels;
  /// RGB in [0, 1], one per robot: its body and label; none: black bodies, white labels.
  std::vector<Eigen::Vector3f> robot_colours;
  /// RGB in [0, 1]: as the overview shows obstacles (the default obstacle mesh's tan).
  Eigen::Vector3f obstacle_colour{0.55f, 0.47f, 0.38f};
};

/// Writes `file` (PNG) showing values `q` on grid `g` (cells with mask 0 are obstacle cells,
/// drawn grey), y up, at `pixels_per_metre` (>= 1), with axes ticked every 5 m, a colour bar
/// from 0 to C*, and `title` above. Throws std::runtime_error naming the file when it cannot
/// be written, std::invalid_argument on sizes that do not match the grid or labels or colours
/// that do not match the robots.
void write_heatmap_png(const std::filesystem::path& file, const Grid& g,
                       const std::vector<float>& q, const std::vector<std::uint8_t>& mask,
                       double c_star, const HeatmapOverlay& overlay, int pixels_per_metre,
                       const std::string& title);

/// The same colours, one pixel per cell, no decorations: nx x ny, row 0 = cell row ny - 1 (the
/// top), cells with mask 0 mid grey. For tests and ground textures.
BgrImage heatmap_bgr(const Grid& g, const std::vector<float>& q,
                     const std::vector<std::uint8_t>& mask, double c_star);

/// The values a colour bar from 0 to `c_star` labels between its ends (0 and C* are labelled
/// apart): the multiples of 0.1, 0.2, 0.25 or 0.5 times a power of ten below C* of the step
/// that gives 3 to 6 of them, nearest 4 (the fewer on a tie), ascending. C* = 0.7 gives 0.2,
/// 0.4, 0.6; C* = 1 gives 0.2, 0.4, 0.6, 0.8. Throws std::invalid_argument unless C* is
/// positive and finite.
std::vector<double> colour_bar_ticks(double c_star);

/// A tick's label: the value to at most four significant digits, no trailing zeros ("0.2").
std::string colour_bar_label(double v);

/// Reads an image file (PNG, JPEG...) as BGR; throws std::runtime_error naming the file when it
/// cannot. For tests and golden-image comparisons without OpenCV in their includes.
BgrImage read_image_bgr(const std::filesystem::path& file);

}  // namespace covsim
