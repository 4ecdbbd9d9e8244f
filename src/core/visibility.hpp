// Exact 2D visibility from a camera among discs (obstacles, robot bodies): which cells of a
// footprint the camera sees. The per-cell predicate is the definition; the row runs are its
// fast form, equal to it cell for cell.
#pragma once

#include <Eigen/Core>
#include <utility>
#include <vector>

#include "covsim/core/coverage_map.hpp"
#include "covsim/core/geometry.hpp"

namespace covsim {

/// The definition: does the segment from the camera e to p pass through the open disc d (some
/// point of it strictly closer to the centre than the radius)? A segment that only grazes the
/// circle is not blocked, so a point exactly on a tangent ray from e is seen; a point inside
/// the disc is hidden, and from a camera inside the disc everything is.
bool blocks(const Disc& d, const Eigen::Vector2d& e, const Eigen::Vector2d& p);

/// p is seen from e when no disc blocks the segment between them.
bool visible(const Eigen::Vector2d& e, const Eigen::Vector2d& p, const std::vector<Disc>& discs);

/// The cells of row iy among lo..hi whose centres d hides from e: one run i0..i1 (the shadow
/// of a disc is convex, so it meets a row in one interval), false when none. The interval
/// comes from the shadow's three bounding lines and the disc, widened by one cell and then
/// trimmed and extended at its ends by blocks(), so that it holds exactly the cells blocks()
/// hides as long as the closed form is off by less than one cell.
bool shadow_on_row(const Grid& g, int iy, int lo, int hi, const Eigen::Vector2d& e, const Disc& d,
                   int& i0, int& i1);

/// The cells a camera sees of the footprint rows it plans: its position and the discs that may
/// hide part of its footprint. Holds the scratch of a row's shadows.
class Viewpoint {
 public:
  Eigen::Vector2d eye = Eigen::Vector2d::Zero();
  std::vector<Disc> discs;

  /// The runs (first cell, cell count) of row iy's cells lo..hi that are seen from eye, left to
  /// right, into runs (cleared first): lo..hi itself when no disc hides any of them.
  void visible_runs(const Grid& g, int iy, int lo, int hi,
                    std::vector<std::pair<int, int>>& runs) const;

 private:
  mutable std::vector<std::pair<int, int>> hidden_;
};

/// What hides a robot's footprint from its camera (sensing.occlusion): the obstacles and, with
/// robots set (sensing.occluded_by_robots), the other robots' bodies. The camera sits
/// camera_ahead metres ahead of the robot's position along its heading (render.camera.mount_x).
struct OcclusionParams {
  bool robots = false;
  double body_radius = 0.0;   ///< m, every robot's
  double camera_ahead = 0.0;  ///< m
};

}  // namespace covsim
