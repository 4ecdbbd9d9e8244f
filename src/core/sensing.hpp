// The sensing function S of a footprint and its gradient: the paper's conic footprint (spec
// section 1), or the isotropic baseline's disk of the same area.
#pragma once

#include <Eigen/Core>

#include "covsim/core/geometry.hpp"

namespace covsim {

/// The footprint's shape. cone: the paper's. disk: the isotropic baseline of the effective-coverage
/// work the paper builds on (Hussein and Stipanovic 2007), a disk centred on the robot with the
/// cone's area, pi rho0^2 = alpha R^2, and the cone's total coverage a second, integral of S.
enum class FootprintShape { cone, disk };

/// Sensing cone: a circular sector of radius R (metres) and half-angle alpha (radians,
/// in (0, pi/2)) centred on the robot and pointing along its heading. With shape disk, R and
/// alpha define the cone whose area and integral of S the disk takes.
struct SensingParams {
  double R = 6.0;
  double alpha = 0.5235987755982988;  // pi/6
  FootprintShape shape = FootprintShape::cone;
};

/// S at point p for an agent at q. Cone: 1/(1/C1 + 1/C2 + 1/C3) strictly inside the sector.
/// Disk: M (1 - |p - q|^2 / rho0^2)^2 strictly inside the disk, H&S's smooth bump. 0 outside.
double sensing(const SensingParams& sp, const Pose& q, const Eigen::Vector2d& p);

/// The disk's radius rho0 = R sqrt(alpha / pi), m (2.449 for R = 6, alpha = pi/6).
double disk_radius(const SensingParams& sp);
/// The disk's peak M = 3 I / (pi rho0^2), where I = cone_sensing_integral(sp) (the bump's
/// integral is M pi rho0^2 / 3): about 0.508 for R = 6, alpha = pi/6.
double disk_peak(const SensingParams& sp);
/// The integral of the cone's S over its sector, m^2 (3.1921 for R = 6, alpha = pi/6). Closed in
/// rho: with g = 1/(1/C2 + 1/C3) = (alpha^2 - phi^2) / (2 alpha), the integral over rho of
/// S rho is (g / 2) (R^2 - g ln(1 + R^2 / g)), so I = R^2 alpha^2 / 3 - integral over [0, alpha]
/// of g^2 ln(1 + R^2 / g) dphi; that last one by a 1024-point midpoint rule (its integrand
/// vanishes at alpha like g^2 ln g: relative error below 1e-11).
double cone_sensing_integral(const SensingParams& sp);

/// S and dS/d(x, y, theta) with respect to the agent's state; zero outside the footprint. For the
/// disk dS/dtheta = 0 and dS/d(x, y) = 4 M (1 - |p - q|^2 / rho0^2) (p - q) / rho0^2.
struct SensingValue {
  double S = 0.0;
  Eigen::Vector3d dS_dq = Eigen::Vector3d::Zero();
};
SensingValue sensing_with_gradient(const SensingParams& sp, const Pose& q,
                                   const Eigen::Vector2d& p);

/// Cone: sup S = 1/(1/R^2 + 2/alpha), approached at the apex on the axis (about 0.260 for
/// R = 6, alpha = pi/6). Disk: max S = disk_peak(sp), at the centre.
double sensing_supremum(const SensingParams& sp);

/// True when p is strictly inside the footprint (sector or disk) of an agent at q (same test
/// as S > 0).
bool in_sector(const SensingParams& sp, const Pose& q, const Eigen::Vector2d& p);

/// Axis-aligned bounds of the closed footprint (sector or disk).
struct Bounds {
  double xmin, xmax, ymin, ymax;
};
Bounds sector_bounds(const SensingParams& sp, const Pose& q);

/// A sector with its edge directions worked out once, for scanning it row by row; a disk is
/// its radius (R = rho0) and no edges.
struct SectorScan {
  double x, y, R;
  double er_x, er_y;  ///< unit vector of the right edge, heading - alpha
  double el_x, el_y;  ///< unit vector of the left edge, heading + alpha
  bool disk = false;
};
SectorScan sector_scan(const SensingParams& sp, const Pose& q);

/// The x-interval [x0, x1] where the horizontal line at height y crosses the closed footprint.
/// The sector (alpha < pi/2) and the disk are convex, so the crossing is one interval; false
/// when empty.
bool sector_row_span(const SectorScan& s, double y, double& x0, double& x1);
bool sector_row_span(const SensingParams& sp, const Pose& q, double y, double& x0, double& x1);

}  // namespace covsim
