// The anisotropic sensing function S of a conic footprint and its gradient (spec section 1).
#pragma once

#include <Eigen/Core>

#include "core/geometry.hpp"

namespace covsim {

/// Sensing cone: a circular sector of radius R (metres) and half-angle alpha (radians,
/// in (0, pi/2)) centred on the robot and pointing along its heading.
struct SensingParams {
  double R = 6.0;
  double alpha = 0.5235987755982988;  // pi/6
};

/// S at point p for an agent at q: 1/(1/C1 + 1/C2 + 1/C3) strictly inside the sector, else 0.
double sensing(const SensingParams& sp, const Pose& q, const Eigen::Vector2d& p);

/// S and dS/d(x, y, theta) with respect to the agent's state; zero outside the sector.
struct SensingValue {
  double S = 0.0;
  Eigen::Vector3d dS_dq = Eigen::Vector3d::Zero();
};
SensingValue sensing_with_gradient(const SensingParams& sp, const Pose& q,
                                   const Eigen::Vector2d& p);

/// sup S = 1/(1/R^2 + 2/alpha), approached at the apex on the axis (about 0.260 for R = 6,
/// alpha = pi/6).
double sensing_supremum(const SensingParams& sp);

/// True when p is strictly inside the sector of an agent at q (same test as S > 0).
bool in_sector(const SensingParams& sp, const Pose& q, const Eigen::Vector2d& p);

/// Axis-aligned bounds of the closed sector.
struct Bounds {
  double xmin, xmax, ymin, ymax;
};
Bounds sector_bounds(const SensingParams& sp, const Pose& q);

/// A sector with its edge directions worked out once, for scanning it row by row.
struct SectorScan {
  double x, y, R;
  double er_x, er_y;  ///< unit vector of the right edge, heading - alpha
  double el_x, el_y;  ///< unit vector of the left edge, heading + alpha
};
SectorScan sector_scan(const SensingParams& sp, const Pose& q);

/// The x-interval [x0, x1] where the horizontal line at height y crosses the closed sector.
/// The sector is convex (alpha < pi/2), so the crossing is one interval; false when empty.
bool sector_row_span(const SectorScan& s, double y, double& x0, double& x1);
bool sector_row_span(const SensingParams& sp, const Pose& q, double y, double& x0, double& x1);

}  // namespace covsim
