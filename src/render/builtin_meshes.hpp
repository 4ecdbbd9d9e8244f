// Geometry the renderer makes itself, GL-free: the default robot and obstacle meshes (for
// options that leave a mesh empty), the ground's unit square, and the overview's lines
// (footprint outlines, waypoint markers) as flat-coloured triangles.
#pragma once

#include <Eigen/Core>
#include <array>
#include <vector>

#include "covsim/core/mesh.hpp"

namespace covsim::render {

/// A grey disc chassis (radius 0.40 m, z 0.05 to 0.30 m) with a dark camera box at its front.
TriangleMesh default_robot_mesh();
/// A unit cylinder (radius 1, height 1, base at z = 0) of 32 sides, brown.
TriangleMesh default_obstacle_mesh();

/// Two triangles over [0, 1]^2, (u, v) per vertex: the ground shader stretches them over its
/// extent.
std::array<float, 12> unit_square();

/// Lines on the ground as triangles, x y z r g b per vertex.
struct GroundLines {
  std::vector<float> vertices;

  void clear() { vertices.clear(); }
  /// A segment a-b as a quad of half-width hw (m) at height z (m), with square caps.
  void add_segment(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double hw, double z,
                   const Eigen::Vector3f& c);
  /// A closed polyline: every point to the next, the last back to the first.
  void add_closed(const std::vector<Eigen::Vector2d>& points, double hw, double z,
                  const Eigen::Vector3f& c);
  /// A waypoint: a circle of radius r (m, 16 segments) with a cross through it.
  void add_waypoint(const Eigen::Vector2d& w, double r, double hw, double z,
                    const Eigen::Vector3f& c);
};

}  // namespace covsim::render
