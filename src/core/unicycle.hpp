// The unicycle's motion under a constant command: the exact model both worlds are tested
// against.
#pragma once

#include "covsim/core/command.hpp"
#include "covsim/core/geometry.hpp"

namespace covsim {

/// The pose after dt seconds of constant (u, omega) from q: an arc of radius u / omega, or a
/// straight line when omega * dt is below 1e-9; theta wrapped to (-pi, pi].
Pose integrate_unicycle(const Pose& q, const Command& c, double dt);

/// Go-to-goal: u = min(speed, distance) cos(error) (never backwards), omega = gain * error,
/// error being the bearing of `target`; slows on arrival, turns on the spot when it is behind.
Command go_to(const Pose& q, const Eigen::Vector2d& target, double speed, double heading_gain);

}  // namespace covsim
