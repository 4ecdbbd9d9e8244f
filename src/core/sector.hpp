// The footprint's shape where it is drawn or sensed rather than integrated: the outline of
// the sensing sector, and the bearings of the rear proximity fan (the sector mirrored behind
// the robot).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "covsim/core/geometry.hpp"
#include "covsim/core/sensing.hpp"

namespace covsim {

/// The closed outline of the footprint of an agent at q: the apex (q's position), then
/// arc_segments + 1 points on the arc of radius R from heading - alpha to heading + alpha;
/// the last point joins back to the apex. Throws std::invalid_argument for arc_segments < 1.
std::vector<Eigen::Vector2d> sector_outline(const SensingParams& sp, const Pose& q,
                                            int arc_segments);

/// Bearings (rad, relative to the heading, not wrapped) of `rays` rays spread evenly over the
/// rear footprint [pi - alpha, pi + alpha], the first and last on its edges. Throws
/// std::invalid_argument for rays < 2.
std::vector<double> rear_fan_bearings(double alpha, int rays);

}  // namespace covsim
