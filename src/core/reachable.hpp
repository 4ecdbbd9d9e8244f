// Which cells of D a footprint can ever cover. Robots keep a stand-off from obstacle surfaces
// (the avoidance radius r), so a cell nearer an obstacle than that is seen only by a footprint
// that reaches past the stand-off: a disk of radius 2.45 m held r = 3 m from an obstacle never
// sees the ring beside its surface, and no controller of such a disk can bring E below that
// ring's share of D.
#pragma once

#include <cstdint>
#include <vector>

#include "covsim/core/coverage_map.hpp"
#include "covsim/core/geometry.hpp"

namespace covsim {

/// 1 for cells of D (mask) whose centre lies strictly nearer than `reach` (m) to some robot
/// position that keeps `standoff` (m) from every obstacle surface and lies in the grid's
/// rectangle; 0 otherwise. The free set's boundary is sampled at h / 4, so a distance is
/// within h / 8 of the exact one.
std::vector<std::uint8_t> reachable_cells(const Grid& g, const std::vector<std::uint8_t>& mask,
                                          const std::vector<Obstacle>& obstacles, double standoff,
                                          double reach);

}  // namespace covsim
