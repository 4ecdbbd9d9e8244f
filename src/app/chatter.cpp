#include "covsim/app/chatter.hpp"

#include <cstring>

namespace covsim {

ChatterRecorder::ChatterRecorder(std::size_t robots, ChatterRule rule)
    : rule_(rule), robots_(robots) {}

void ChatterRecorder::feed(const StepRecord& rec) {
  if (rec.step < 1) return;
  for (std::size_t i = 0; i < robots_.size() && i < rec.robots.size(); ++i) {
    Robot& r = robots_[i];
    const Eigen::Vector2d here = rec.robots[i].pose.position();
    if (started_) r.path += (here - r.last).norm();
    r.last = here;
    const char* label = mode_label(rec.robots[i]);
    const bool switched = started_ && r.label != nullptr && std::strcmp(label, r.label) != 0;
    r.label = label;
    if (!switched) continue;
    ++r.switches;
    const double t = rec.t;
    if (r.open && t - r.latest > rule_.gap) end_run(i);
    if (!r.open) {
      r.open = true;
      r.first = t;
      r.path_at_first = r.path;
      r.in_run = 0;
    }
    ++r.in_run;
    r.latest = t;
    r.path_at_latest = r.path;
  }
  started_ = true;
}

void ChatterRecorder::end_run(std::size_t i) {
  Robot& r = robots_[i];
  r.open = false;
  const double span = r.latest - r.first;
  const double moved = r.path_at_latest - r.path_at_first;
  if (r.in_run < rule_.min_switches || !(span > 0.0) || moved / span >= rule_.max_speed) return;
  ++r.stretches;
  r.total += span;
  const ChatterStretch s{static_cast<int>(i), r.first, r.latest, r.in_run, moved};
  if (!r.longest || s.seconds() > r.longest->seconds()) r.longest = s;
}

void ChatterRecorder::close() {
  for (std::size_t i = 0; i < robots_.size(); ++i) {
    if (robots_[i].open) end_run(i);
  }
}

std::optional<ChatterStretch> ChatterRecorder::longest() const {
  std::optional<ChatterStretch> best;
  for (const Robot& r : robots_) {
    if (r.longest && (!best || r.longest->seconds() > best->seconds())) best = r.longest;
  }
  return best;
}

double ChatterRecorder::total_seconds() const {
  double t = 0.0;
  for (const Robot& r : robots_) t += r.total;
  return t;
}

JsonObject ChatterRecorder::json() const {
  JsonObject rule;
  rule.add("gap_s", rule_.gap)
      .add("min_switches", static_cast<std::int64_t>(rule_.min_switches))
      .add("max_mean_speed", rule_.max_speed);
  std::vector<JsonObject> per_robot;
  std::int64_t switches = 0;
  for (const Robot& r : robots_) {
    JsonObject o;
    o.add("switches", r.switches)
        .add("stretches", r.stretches)
        .add("longest_s", r.longest ? r.longest->seconds() : 0.0)
        .add("total_s", r.total);
    per_robot.push_back(o);
    switches += r.switches;
  }
  JsonObject out;
  out.add("rule", rule);
  out.add("switches", switches);
  out.add("robot_seconds", total_seconds());
  if (const std::optional<ChatterStretch> s = longest()) {
    JsonObject l;
    l.add("seconds", s->seconds())
        .add("robot", static_cast<std::int64_t>(s->robot))
        .add("start", s->start)
        .add("switches", s->switches)
        .add("path", s->path);
    out.add("longest", l);
  } else {
    out.add_null("longest");
  }
  out.add("robots", per_robot);
  return out;
}

}  // namespace covsim
