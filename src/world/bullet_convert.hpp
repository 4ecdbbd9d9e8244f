// The one conversion point between covsim's types (Eigen, double) and Bullet's (btScalar).
// Included by src/world/bullet_*.cpp only: Bullet lives in the world layer and nowhere else.
//
// Frame convention, the same on both sides: SI units, right-handed, z up; the ground is the
// plane z = 0; yaw theta is the rotation about +z measured from +x; a robot's body frame has
// +x forward (its heading), +y to its left, +z up, and its origin on the robot's vertical
// axis. A planar Pose (x, y, theta) maps to the transform with rotation Rz(theta) and origin
// (x, y, z), z given separately (bodies move in the plane at a fixed height).
//
// Precision: Debian's default libbullet (libbullet-dev, Bullet 3.24) is built single
// precision, btScalar = float; the double build is the separate bullet-float64 package and
// needs BT_USE_DOUBLE_PRECISION on every translation unit that includes Bullet. A mismatch
// links and then corrupts memory (every Bullet class changes layout), so it is made a compile
// error below. Float resolves ~1e-6 m at 10 m from the origin, enough for scenes of tens of
// metres; covsim keeps double everywhere else and converts only here.
#pragma once

#include <LinearMath/btScalar.h>
#include <LinearMath/btTransform.h>
#include <LinearMath/btVector3.h>

#include <Eigen/Core>
#include <cmath>

#include "covsim/core/geometry.hpp"

static_assert(
    sizeof(btScalar) == sizeof(float),
    "covsim links Debian's single-precision libbullet (btScalar = float): build without "
    "BT_USE_DOUBLE_PRECISION, or, to use the double build (bullet-float64), define it for every "
    "Bullet translation unit, link that library and change this assertion: the define must match "
    "the library, or Bullet's classes have a different layout than the code that links them");

namespace covsim::bt {

inline btScalar scalar(double v) { return static_cast<btScalar>(v); }

inline btVector3 to_bt(const Eigen::Vector3d& v) {
  return {scalar(v.x()), scalar(v.y()), scalar(v.z())};
}
inline btVector3 to_bt(const Eigen::Vector3f& v) { return {v.x(), v.y(), v.z()}; }
/// A planar vector lifted to height z.
inline btVector3 to_bt(const Eigen::Vector2d& v, double z) {
  return {scalar(v.x()), scalar(v.y()), scalar(z)};
}

inline Eigen::Vector3d to_eigen3(const btVector3& v) { return {v.x(), v.y(), v.z()}; }
/// The xy part.
inline Eigen::Vector2d to_eigen2(const btVector3& v) { return {v.x(), v.y()}; }

/// Pose (x, y, yaw) at height z -> transform with rotation Rz(theta).
inline btTransform to_bt(const Pose& p, double z) {
  btTransform t;
  t.setIdentity();
  t.setOrigin(btVector3(scalar(p.x), scalar(p.y), scalar(z)));
  t.setRotation(btQuaternion(btVector3(0, 0, 1), scalar(p.theta)));
  return t;
}

/// Yaw of a rotation: the angle of the body's +x axis projected on the xy plane, in (-pi, pi].
inline double yaw(const btMatrix3x3& r) {
  // Column 0 is the body +x axis in world coordinates: (r[0][0], r[1][0], r[2][0]).
  return wrap_angle(std::atan2(static_cast<double>(r[1][0]), static_cast<double>(r[0][0])));
}

/// Transform -> planar pose (the z part is dropped).
inline Pose to_pose(const btTransform& t) {
  return {static_cast<double>(t.getOrigin().x()), static_cast<double>(t.getOrigin().y()),
          yaw(t.getBasis())};
}

}  // namespace covsim::bt
