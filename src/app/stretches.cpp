#include "covsim/app/stretches.hpp"

#include <algorithm>
#include <cstring>
#include <utility>

namespace covsim {

namespace {

constexpr std::array<StretchState, kStretchStates> kStates = {
    StretchState::avoid,       StretchState::avoid_ahead, StretchState::rear_blocked,
    StretchState::to_waypoint, StretchState::turning,     StretchState::obstacle_bound,
    StretchState::rear_rule,   StretchState::limits,      StretchState::safety,
    StretchState::drive_limit, StretchState::deadlock,    StretchState::outside};

// The states sorted by name: the order in which stretches that end together are handed out.
std::array<std::size_t, kStretchStates> by_name() {
  std::array<std::size_t, kStretchStates> order{};
  for (std::size_t k = 0; k < kStretchStates; ++k) order[k] = k;
  std::sort(order.begin(), order.end(), [](std::size_t a, std::size_t b) {
    return std::strcmp(to_string(kStates[a]), to_string(kStates[b])) < 0;
  });
  return order;
}

const std::array<std::size_t, kStretchStates>& name_order() {
  static const std::array<std::size_t, kStretchStates> order = by_name();
  return order;
}

// Whether robot step r is in each state, in kStates order.
std::array<bool, kStretchStates> states_of(const RobotStep& r) {
  return {r.strategy == StrategyCase::avoid,
          r.strategy == StrategyCase::avoid_ahead,
          r.strategy == StrategyCase::rear_blocked,
          r.mode == AgentMode::to_waypoint,
          r.mode == AgentMode::turning,
          r.obstacle_bound,
          r.rear_refused,
          r.limited,
          r.safety_modified,
          r.drive_limited,
          r.deadlock,
          r.excursion > 0.0};
}

}  // namespace

const std::array<StretchState, kStretchStates>& all_stretch_states() { return kStates; }

const char* to_string(StretchState s) {
  switch (s) {
    case StretchState::avoid:
      return to_string(StrategyCase::avoid);
    case StretchState::avoid_ahead:
      return to_string(StrategyCase::avoid_ahead);
    case StretchState::rear_blocked:
      return to_string(StrategyCase::rear_blocked);
    case StretchState::to_waypoint:
      return to_string(AgentMode::to_waypoint);
    case StretchState::turning:
      return to_string(AgentMode::turning);
    case StretchState::obstacle_bound:
      return "obstacle_bound";
    case StretchState::rear_rule:
      return "rear_rule";
    case StretchState::limits:
      return "limits";
    case StretchState::safety:
      return "safety";
    case StretchState::drive_limit:
      return "drive_limit";
    case StretchState::deadlock:
      return "deadlock";
    case StretchState::outside:
      return "outside";
  }
  return "unknown";
}

std::string format_stretch_row(const Stretch& s) {
  std::string out = std::to_string(s.robot);
  out += ',';
  out += to_string(s.state);
  for (double v : {s.start, s.end, s.duration()}) {
    out += ',';
    out += format_time(v);
  }
  out += ',';
  out += std::to_string(s.steps);
  for (double v : {s.u_min, s.u_max, s.omega_min, s.omega_max, s.wanted_u_min, s.wanted_u_max,
                   s.excursion_max}) {
    out += ',';
    out += format_double(v);
  }
  return out;
}

StretchRecorder::StretchRecorder(std::function<void(const Stretch&)> on_end)
    : on_end_(std::move(on_end)) {}

void StretchRecorder::end(Open& o) {
  o.active = false;
  const std::size_t k = static_cast<std::size_t>(o.s.state);
  const double seconds = o.s.duration();
  if (!longest_[k] || seconds > longest_[k]->seconds) {
    longest_[k] = LongestStretch{seconds, o.s.robot, o.s.start};
  }
  if (on_end_) on_end_(o.s);
}

void StretchRecorder::feed(const StepRecord& rec) {
  if (rec.step <= 0) return;  // the state before the first step: nothing was done yet
  if (last_step_ >= 0 && rec.step != last_step_ + 1) close();
  last_step_ = rec.step;
  if (open_.size() < rec.robots.size()) open_.resize(rec.robots.size());
  const auto& order = name_order();
  for (std::size_t i = 0; i < rec.robots.size(); ++i) {
    const RobotStep& r = rec.robots[i];
    const std::array<bool, kStretchStates> in = states_of(r);
    std::array<Open, kStretchStates>& open = open_[i];
    for (std::size_t k : order) {
      if (open[k].active && !in[k]) end(open[k]);  // ended at the previous step's t_end
    }
    for (std::size_t k = 0; k < kStretchStates; ++k) {
      if (!in[k]) continue;
      Stretch& s = open[k].s;
      if (!open[k].active) {
        open[k].active = true;
        s = Stretch{};
        s.robot = static_cast<int>(i);
        s.state = kStates[k];
        s.start = rec.t;
        s.u_min = s.u_max = r.cmd.u;
        s.omega_min = s.omega_max = r.cmd.omega;
        s.wanted_u_min = s.wanted_u_max = r.wanted.u;
        s.excursion_max = r.excursion;
      } else {
        s.u_min = std::min(s.u_min, r.cmd.u);
        s.u_max = std::max(s.u_max, r.cmd.u);
        s.omega_min = std::min(s.omega_min, r.cmd.omega);
        s.omega_max = std::max(s.omega_max, r.cmd.omega);
        s.wanted_u_min = std::min(s.wanted_u_min, r.wanted.u);
        s.wanted_u_max = std::max(s.wanted_u_max, r.wanted.u);
        s.excursion_max = std::max(s.excursion_max, r.excursion);
      }
      s.end = rec.t_end;
      ++s.steps;
    }
  }
}

void StretchRecorder::close() {
  const auto& order = name_order();
  for (std::array<Open, kStretchStates>& open : open_) {
    for (std::size_t k : order) {
      if (open[k].active) end(open[k]);
    }
  }
  last_step_ = -1;
}

JsonObject StretchRecorder::longest_json() const {
  JsonObject out;
  for (std::size_t k = 0; k < kStretchStates; ++k) {
    const char* name = to_string(kStates[k]);
    if (!longest_[k]) {
      out.add_null(name);
      continue;
    }
    JsonObject o;
    o.add("seconds", longest_[k]->seconds);
    o.add("robot", longest_[k]->robot);
    o.add("start", longest_[k]->start);
    out.add(name, o);
  }
  return out;
}

}  // namespace covsim
