// Plain geometric types shared by every layer: poses, the domain rectangle, obstacles.
#pragma once

#include <Eigen/Core>

namespace covsim {

/// The one pi of the project.
inline constexpr double kPi = 3.14159265358979323846;

/// Planar pose of a unicycle: position in metres, heading theta in radians about +z from +x.
struct Pose {
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;

  Eigen::Vector2d position() const { return {x, y}; }
};

/// Axis-aligned rectangle D in the xy plane, metres.
struct Domain {
  double xmin = 0.0;
  double ymin = 0.0;
  double xmax = 1.0;
  double ymax = 1.0;

  double width() const { return xmax - xmin; }
  double height() const { return ymax - ymin; }
  bool contains(const Eigen::Vector2d& p) const {
    return p.x() >= xmin && p.x() <= xmax && p.y() >= ymin && p.y() <= ymax;
  }
};

/// Static vertical cylinder; its interior is not part of D.
struct Obstacle {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  double radius = 1.0;  ///< metres
  double height = 1.0;  ///< metres, used by the physical and rendered worlds only
};

/// A disc, metres: what blocks a view (an obstacle, a robot's body), or an obstacle inflated
/// by the clearance the robots keep from it.
struct Disc {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  double radius = 0.0;
};

/// What a ray or a contact touched.
enum class HitKind { none, robot, obstacle, wall };

/// Maps an angle to (-pi, pi].
double wrap_angle(double a);

}  // namespace covsim
