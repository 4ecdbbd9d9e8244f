// The keys of what drives a covering robot: its sensing, the coverage law and avoidance.
#include "covsim/io/scene_keys_sections.hpp"

namespace covsim::scene_table {

std::vector<Key> sensing_keys() {
  return {
      {"sensing.range",
       Kind::number,
       kLength,
       "m",
       "R, the sensing (and camera) range",
       {},
       COVSIM_NUMBER(sensing.R)},
      {"sensing.half_angle",
       Kind::angle,
       open(0, kPi / 2),
       "rad",
       "alpha, half the sensing cone's angle",
       {},
       COVSIM_NUMBER(sensing.alpha)},
      {"sensing.occlusion",
       Kind::boolean,
       kNone,
       "",
       "a cell counts for a robot only where the segment from its camera to the cell misses "
       "every obstacle (the camera sees it)",
       {},
       COVSIM_BOOL(occlusion)},
      {"sensing.occluded_by_robots",
       Kind::boolean,
       kNone,
       "",
       "with sensing.occlusion: other robots' bodies block the view too",
       {},
       COVSIM_BOOL(occluded_by_robots)},
  };
}

std::vector<Key> coverage_keys() {
  return {
      {"coverage.c_star",
       Kind::number,
       open_closed(0, 1e4),
       "",
       "C*, the coverage level to reach",
       {},
       COVSIM_NUMBER(coverage.c_star)},
      {"coverage.k_u",
       Kind::number,
       kGain,
       "",
       "gain of u in law (11)",
       {},
       COVSIM_NUMBER(coverage.k_u)},
      {"coverage.k_omega",
       Kind::number,
       kGain,
       "",
       "gain of omega in law (11)",
       {},
       COVSIM_NUMBER(coverage.k_omega)},
      {"coverage.map",
       Kind::choice,
       kNone,
       "",
       "map of the law: own (Q_i, the paper) or global (Q)",
       {"own", "global"},
       COVSIM_ENUM(law_map, LawMap)},
  };
}

// A data table, one entry per avoidance.* key: its length is the keys' count, not logic.
std::vector<Key> avoidance_keys() {
  return {
      {"avoidance.r",
       Kind::number,
       kLength,
       "m",
       "r, the safety radius",
       {},
       COVSIM_NUMBER(avoidance.r)},
      {"avoidance.detection_radius",
       Kind::derived_number,
       kLength,
       "m",
       "R_d, where avoidance starts; > r",
       {},
       COVSIM_NUMBER(avoidance.R_d),
       "sensing.range"},
      {"avoidance.beta",
       Kind::derived_angle,
       open(0, kPi / 2),
       "rad",
       "beta of the switching strategy; < alpha",
       {},
       COVSIM_NUMBER(avoidance.beta),
       "sensing.half_angle / 2"},
      {"avoidance.k_i",
       Kind::k_i,
       kSpeed,
       "m/s",
       "backing-away speed: paper (k_i_margin x bound (27a)), tight (k_i_margin x the tight "
       "bound, about a tenth of (27a)) or a number",
       {},
       [](const Scene& s) {
         Value v;
         v.number = s.avoidance.k_i;
         if (s.k_i_rule == KiRule::paper) v.text = "paper";
         if (s.k_i_rule == KiRule::tight) v.text = "tight";
         return v;
       },
       nullptr,
       "paper"},
      {"avoidance.k_i_margin",
       Kind::number,
       open_closed(0, 100),
       "",
       "k_i = this x the bound of the paper or tight rule",
       {},
       COVSIM_NUMBER(k_i_margin)},
      {"avoidance.obstacles",
       Kind::choice,
       kNone,
       "",
       "surface: an obstacle limits the speed towards its surface, u cos(phi) <= "
       "obstacle_gain (gap - r), so cones may point at it; paper: an obstacle in the cone "
       "nearer than R_d is a neighbour to back away from",
       {"surface", "paper"},
       [](const Scene& s) {
         Value v;
         v.choice = s.avoidance.obstacles_as_neighbours ? 1 : 0;
         return v;
       },
       [](Scene& s, const Value& v) { s.avoidance.obstacles_as_neighbours = v.choice == 1; }},
      {"avoidance.safe_guard",
       Kind::choice,
       kNone,
       "",
       "safe mode: what guards a covering robot besides the safety layer; barrier: nothing (the "
       "layer alone, as on supervisor legs); strategy: the paper's switching strategy and rear "
       "rule too, under the layer (its cases chatter at a barrier's edge)",
       {"barrier", "strategy"},
       [](const Scene& s) {
         Value v;
         v.choice = s.avoidance.strategy_in_safe_mode ? 1 : 0;
         return v;
       },
       [](Scene& s, const Value& v) { s.avoidance.strategy_in_safe_mode = v.choice == 1; }},
      {"avoidance.perception",
       Kind::choice,
       kNone,
       "",
       "where the switching strategy's forward-cone neighbours come from: poses (ground "
       "truth) or camera (each robot's rendered depth and body-id images; needs rendering)",
       {"poses", "camera"},
       COVSIM_ENUM(perception, PerceptionSource)},
      {"avoidance.perception_rate",
       Kind::number,
       open_closed(0, 1e4),
       "frames/s",
       "camera perception frames a simulated second (at most 1 / dt); detections hold between",
       {},
       COVSIM_NUMBER(perception_rate)},
      {"avoidance.hysteresis",
       Kind::number,
       closed(0.0, kMaxLength),
       "m",
       "safe mode, where the strategy acts under the safety layer (safe_guard: strategy, or the "
       "lawnmower's give-way): a robot backing away keeps backing until its neighbours are this "
       "much beyond detection_radius; default 0.5 there, 0 (none) elsewhere, as in paper mode, "
       "which never has any",
       {},
       COVSIM_NUMBER(avoidance.hysteresis)},
      {"avoidance.wedge_hold",
       Kind::number,
       closed(0.0, 60.0),
       "s",
       "safe mode, where the strategy acts under the safety layer (safe_guard: strategy, or the "
       "lawnmower's give-way): a robot whose backing was refused (something behind it) keeps to "
       "its law or plan under the barrier this long before it backs away again; default 3 "
       "there, 0 (none) elsewhere",
       {},
       COVSIM_NUMBER(avoidance.wedge_hold)},
      {"avoidance.obstacle_gain",
       Kind::number,
       kGain,
       "1/s",
       "surface rule: how fast the allowed approach speed falls with the gap to r",
       {},
       COVSIM_NUMBER(avoidance.obstacle_gain)},
  };
}

}  // namespace covsim::scene_table
