// Optional safety layer (mode: safe): a decentralised control barrier function filter on
// the forward speed, after Wang, Ames and Egerstedt, "Safety barrier certificates for
// collisions-free multirobot systems", IEEE T-RO 33(3), 2017.
#pragma once

#include <vector>

#include "core/coverage_law.hpp"
#include "core/geometry.hpp"
#include "core/strategy.hpp"

namespace covsim {

/// h_ij = d^2 - r_s^2 with r_s = r + margin (r + r_o for obstacles); each agent keeps
/// dh/dt >= -gamma h for its own share (half for agent pairs, all for obstacles).
struct SafetyParams {
  double r = 3.0;        ///< the guaranteed separation, metres
  double margin = 0.05;  ///< extra metres that absorb the time discretisation
  double gamma = 2.0;    ///< 1/s: how fast the barrier lets a pair close in
};

struct SafetyResult {
  Command cmd;
  bool modified = false;  ///< the layer changed u
};

/// Smallest change of the forward speed u that satisfies every barrier constraint; omega is
/// kept. The constraints are linear in u (the unicycle cannot move sideways), so the
/// feasible set is an interval that contains u = 0 whenever the pairs are safe.
SafetyResult safety_filter(const SafetyParams& sp, const Pose& q, const Command& nominal,
                           const std::vector<Neighbour>& neighbours);

}  // namespace covsim
