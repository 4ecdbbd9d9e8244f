// Random start poses: robots placed by rejection sampling from a seed, inside the domain, apart
// from each other and from the obstacles' surfaces. The same request gives the same poses, on
// every platform (the draws take the generator's top 53 bits, not a library distribution).
#pragma once

#include <cstdint>
#include <limits>
#include <vector>

#include "covsim/core/geometry.hpp"

namespace covsim {

/// Draws a robot gets before its placement gives up.
inline constexpr int kPlacementAttempts = 100000;

/// What to place: `count` robots whose centres keep `margin` from every edge of D and
/// `from_surface` from every obstacle's surface, at least `between` apart; at least `spread`
/// apart where D can hold that (typically the avoidance detection radius, so that no robot
/// starts inside another's avoidance zone). Metres.
struct PlacementRequest {
  int count = 0;
  double between = 0.0;
  double spread = 0.0;
  double from_surface = 0.0;
  double margin = 0.0;
  std::uint64_t seed = 0;
};

enum class PlacementOutcome {
  spread,       ///< placed, at least max(between, spread) apart
  close,        ///< placed at least `between` apart only: `spread` did not fit
  no_room,      ///< the margin leaves no room inside D (width or height <= 0)
  cannot_pack,  ///< `count` discs `between` wide cannot pack into the room left
  no_spot,      ///< robot `failed` found no spot in kPlacementAttempts draws
};

struct PlacementResult {
  PlacementOutcome outcome = PlacementOutcome::no_room;
  std::vector<Pose> poses;  ///< headings in (-pi, pi]; with no_spot, the robots placed before
  int failed = -1;          ///< with no_spot: the index of the robot that found no spot
  double width = 0.0;       ///< of the rectangle that the centres may take, metres
  double height = 0.0;
  /// With close: the smallest distance between two centres, metres.
  double closest = std::numeric_limits<double>::infinity();
};

/// Whether `count` discs of diameter `between` could pack into a w x h rectangle of centres:
/// discs pack no denser than pi / (2 sqrt 3), so more would search for ever.
bool could_pack(int count, double between, double w, double h);

/// Places the robots: first at least `spread` apart where spread > between and could_pack
/// allows it; then, if that pass was not made or found no spot, at least `between` apart. Each
/// pass draws from a generator seeded with `seed`: the robots in order, each drawing x, y and
/// its heading until its centre keeps every distance.
PlacementResult place_robots(const PlacementRequest& request, const Domain& d,
                             const std::vector<Obstacle>& obstacles);

}  // namespace covsim
