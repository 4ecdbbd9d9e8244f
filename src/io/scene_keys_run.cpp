// The run's own keys: the top-level ones, then the domain, its grid and time.
#include "covsim/io/scene_keys_sections.hpp"

namespace covsim::scene_table {

std::vector<Key> run_keys() {
  return {
      {"name",
       Kind::name,
       kNone,
       "",
       "output folder name: letters, digits, '_', '-' and '.'",
       {},
       COVSIM_TEXT(name),
       "the file's stem"},
      {"seed",
       Kind::seed,
       kNone,
       "",
       "random seed (placement, supervisor), 0 to 2^64 - 1",
       {},
       [](const Scene& s) {
         Value v;
         v.text = std::to_string(s.seed);
         return v;
       },
       nullptr},
      {"mode",
       Kind::choice,
       kNone,
       "",
       "paper: the paper's controller alone; safe: with the safety layer",
       {"paper", "safe"},
       COVSIM_ENUM(mode, ControlMode)},
      {"controller",
       Kind::choice,
       kNone,
       "",
       "paper: law (11), the switching strategy and the supervisor; isotropic: the same on a "
       "disk footprint of the cone's area (baseline); lawnmower: lanes over the boustrophedon "
       "cells, headlands, equal shares among the robots, then the supervisor's waypoints to "
       "what is left (baseline); voronoi: each robot to the centroid of its Voronoi cell "
       "weighted by the coverage still missing, max(0, C* - Q) (baseline)",
       {"paper", "isotropic", "lawnmower", "voronoi"},
       COVSIM_ENUM(controller, ControllerKind)},
      {"world",
       Kind::choice,
       kNone,
       "",
       "bullet: rigid bodies; kinematic: exact unicycles, no physics",
       {"bullet", "kinematic"},
       [](const Scene& s) {
         Value v;
         v.choice = s.world == WorldKind::bullet ? 0 : 1;
         return v;
       },
       [](Scene& s, const Value& v) {
         s.world = v.choice == 0 ? WorldKind::bullet : WorldKind::kinematic;
       }},
      {"stop_when_covered",
       Kind::boolean,
       kNone,
       "",
       "end the run once E <= covered_threshold",
       {},
       COVSIM_BOOL(stop_when_covered)},
      {"covered_threshold",
       Kind::number,
       open(0, 1),
       "",
       "E at which D counts as covered",
       {},
       COVSIM_NUMBER(covered_threshold)},
  };
}

std::vector<Key> domain_keys() {
  return {
      {"domain.min",
       Kind::point,
       closed(-kMaxCoordinate, kMaxCoordinate),
       "m",
       "lower-left corner of D [x, y]",
       {},
       [](const Scene& s) {
         Value v;
         v.numbers = {s.domain.xmin, s.domain.ymin};
         return v;
       },
       nullptr,
       nullptr,
       "[0, 0]",
       true},
      {"domain.max",
       Kind::point,
       closed(-kMaxCoordinate, kMaxCoordinate),
       "m",
       "upper-right corner of D [x, y]",
       {},
       [](const Scene& s) {
         Value v;
         v.numbers = {s.domain.xmax, s.domain.ymax};
         return v;
       },
       nullptr,
       nullptr,
       "[25, 25]",
       true},
  };
}

std::vector<Key> grid_keys() {
  return {
      {"grid.resolution",
       Kind::number,
       open_closed(0, kMaxCoordinate),
       "m",
       "cell size h; D's sides must be multiples of it",
       {},
       COVSIM_NUMBER(grid_resolution),
       nullptr,
       "0.05",
       true},
  };
}

std::vector<Key> time_keys() {
  return {
      {"time.dt",
       Kind::number,
       open_closed(0, 1),
       "s",
       "control step",
       {},
       COVSIM_NUMBER(dt),
       nullptr,
       "0.01",
       true},
      {"time.duration",
       Kind::number,
       kTime,
       "s",
       "simulated time, a whole number of steps",
       {},
       COVSIM_NUMBER(duration),
       nullptr,
       "100",
       true},
  };
}

}  // namespace covsim::scene_table
