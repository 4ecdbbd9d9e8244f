#include "covsim/app/run_summary.hpp"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <ctime>
#include <limits>

#include "covsim/core/reachable.hpp"
#include "covsim/core/robot_profile.hpp"
#include "covsim/core/sensing.hpp"
#include "covsim/io/run_results.hpp"

namespace covsim {

std::string utc_now() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::string host_name() {
  char buf[256] = {};
  if (gethostname(buf, sizeof buf - 1) != 0) return "unknown";
  return buf;
}

namespace {

double finite_or_nan(double v) {
  return std::isfinite(v) ? v : std::numeric_limits<double>::quiet_NaN();
}

// The value, or null where there is none: "not reached" reads as null, never as a number.
void add_or_null(JsonObject& o, const std::string& key, const std::optional<double>& v) {
  if (v)
    o.add(key, *v);
  else
    o.add_null(key);
}

// "coverage": how far E fell and when, and what the supervisor did about stalls.
JsonObject coverage_json(const Scene& s, const StepRecord& rec,
                         std::optional<double> time_to_covered, const CoverageTimes& times) {
  JsonObject coverage;
  coverage.add("final_uncovered_fraction", rec.E);
  const std::optional<double> stall =
      rec.supervisor ? rec.supervisor->first_stall_time() : std::nullopt;
  if (stall) {
    coverage.add("first_stall_time", *stall);
    coverage.add("uncovered_at_first_stall", rec.supervisor->uncovered_at_first_stall());
  } else {
    coverage.add_null("first_stall_time");
    coverage.add_null("uncovered_at_first_stall");
  }
  add_or_null(coverage, "time_to_covered", time_to_covered);
  coverage.add("covered_threshold", s.covered_threshold);
  JsonObject reached;
  add_or_null(reached, "1%", times.one_percent);
  add_or_null(reached, "0.1%", times.tenth_percent);
  add_or_null(reached, "0", times.zero);
  coverage.add("time_to_E", reached);
  add_or_null(coverage, "E_180", times.E_180(rec, time_to_covered.has_value()));
  // A controller without a supervisor never activates one.
  coverage.add("supervisor_activations",
               static_cast<std::int64_t>(rec.supervisor ? rec.supervisor->activations() : 0));
  coverage.add("robots_sent_alone",
               static_cast<std::int64_t>(rec.supervisor ? rec.supervisor->sends_alone() : 0));
  return coverage;
}

// "safety": the closest approaches, the contacts and what the safety layer had to do.
JsonObject safety_json(const Scene& s, const RunCounters& c) {
  JsonObject safety;
  safety.add("mode", s.mode == ControlMode::safe ? std::string("safe") : std::string("paper"));
  safety.add("r", s.avoidance.r);
  safety.add("min_pair_distance", finite_or_nan(c.min_pair_distance));
  safety.add("min_obstacle_clearance", finite_or_nan(c.min_obstacle_clearance));
  safety.add("contacts", c.contact_onsets);
  safety.add("robot_contacts", c.robot_contacts);
  safety.add("obstacle_contacts", c.obstacle_contacts);
  safety.add("wall_contacts", c.wall_contacts);
  safety.add("violations", c.violations);
  safety.add("safety_interventions", c.safety_interventions);
  safety.add("avoidance_steps", c.avoid_steps);
  safety.add("rear_blocks", c.rear_blocks);
  safety.add("infeasible_steps", c.safety_infeasible);
  safety.add("capped_steps", c.safety_capped);
  JsonObject unmet;
  unmet.add("robot", c.infeasible_robot);
  unmet.add("obstacle", c.infeasible_obstacle);
  unmet.add("arena", c.infeasible_arena);
  safety.add("infeasible_unmet", unmet);
  safety.add("deadlocks_resolved", c.deadlocks);
  return safety;
}

// "arena": whether D is walled and how long and how far the robots strayed outside it.
JsonObject arena_json(const Scene& s, const RunCounters& c) {
  JsonObject arena;
  arena.add("walls", s.physics.walls);  // both worlds wall D in when it is set
  arena.add("time_outside", c.time_outside);
  arena.add("max_excursion", c.max_excursion);
  arena.add("return_steps", c.returns);
  return arena;
}

// "motion": how far the team drove and at what control effort.
JsonObject motion_json(const Scene& s, const RunCounters& c) {
  JsonObject motion;
  motion.add("distance_travelled", c.distance);
  motion.add("control_energy", c.control_energy);
  motion.add("mean_distance_per_robot",
             s.robots.empty() ? 0.0 : c.distance / static_cast<double>(s.robots.size()));
  return motion;
}

// "limits": the robot profile's and the scene's velocity limits, and how often they bound.
JsonObject limits_json(const Scene& s, const RunCounters& c) {
  JsonObject limits;
  limits.add("profile", s.profile.name);
  limits.add("k_i", s.avoidance.k_i);
  limits.add("k_i_rule", std::string(s.k_i_rule == KiRule::paper   ? "paper"
                                     : s.k_i_rule == KiRule::tight ? "tight"
                                                                   : "number"));
  const double reach =
      s.profile.ideal ? std::numeric_limits<double>::infinity() : max_speed(s.profile);
  limits.add("k_i_reachable", reach >= s.avoidance.k_i);
  if (s.profile.ideal)
    limits.add_null("max_speed");
  else
    limits.add("max_speed", reach);
  limits.add("max_abs_u", c.max_abs_u);
  limits.add("speed_binds", c.speed_binds);
  limits.add("acceleration_binds", c.accel_binds);
  add_or_null(limits, "u_max", s.limits.u_max);
  add_or_null(limits, "omega_max", s.limits.omega_max);
  limits.add("u_binds", c.u_limit_binds);
  limits.add("omega_binds", c.omega_limit_binds);
  return limits;
}

}  // namespace

JsonObject summary_of(const Scene& s, const StepRecord& rec, double wall_s,
                      std::optional<double> time_to_covered, const CoverageTimes& times,
                      int threads, const JsonObject& render,
                      const std::vector<std::string>& warnings, RunStatus status,
                      const std::optional<std::string>& failure, const RunIdentity& id) {
  // The numbers `covsim report` reads are declared in io/summary_fields.cpp, by their paths
  // here; a test fails when a run's summary lacks one of them.
  const RunCounters& c = *rec.totals;
  JsonObject overrides;
  for (const Override& o : id.overrides) overrides.add(o.path, o.value);

  JsonObject out;
  out.add("schema_version", kSummarySchemaVersion);
  out.add("status", std::string(to_string(status)));
  if (failure)
    out.add("failure", *failure);
  else
    out.add_null("failure");
  if (!id.interrupted_by.empty())
    out.add("interrupted_by", id.interrupted_by);
  else
    out.add_null("interrupted_by");
  out.add("scene", s.name);
  out.add("scene_hash", scene_hash(s));
  out.add("covsim_version", std::string(COVSIM_VERSION));
  out.add("git_describe", std::string(COVSIM_GIT_DESCRIBE));
  out.add("source", s.source_path);
  out.add("command_line", id.command_line);
  out.add("overrides", overrides);
  out.add("host", id.host);
  out.add("started_at", id.started_at);
  out.add("ended_at", id.ended_at);
  out.add("seed", static_cast<std::int64_t>(s.seed));
  out.add("world", std::string(s.world == WorldKind::bullet ? "bullet" : "kinematic"));
  out.add("controller", std::string(to_string(s.controller)));
  out.add("robots", static_cast<std::int64_t>(s.robots.size()));
  out.add("sim_time", rec.t_end);
  out.add("steps", rec.step);
  out.add("dt", s.dt);
  out.add("threads", static_cast<std::int64_t>(threads));
  out.add("wall_s", wall_s);
  out.add("real_time_factor",
          wall_s > 0.0 ? rec.t_end / wall_s : std::numeric_limits<double>::quiet_NaN());
  out.add("coverage", coverage_json(s, rec, time_to_covered, times));
  out.add("safety", safety_json(s, c));
  out.add("limits", limits_json(s, c));
  out.add("arena", arena_json(s, c));
  out.add("motion", motion_json(s, c));
  out.add("render", render);
  out.add("warnings", warnings);
  return out;
}

void ReachableCoverage::init(const Scene& s, const CoverageMap& global) {
  standoff = s.avoidance.r;
  reach = s.sensing.shape == FootprintShape::disk ? disk_radius(s.sensing) : s.sensing.R;
  const std::vector<std::uint8_t> in =
      reachable_cells(global.grid(), global.mask(), s.obstacles, standoff, reach);
  for (std::size_t k = 0; k < in.size(); ++k)
    if (global.mask()[k] && !in[k]) unreachable.push_back(k);
  reachable = global.domain_cells() - static_cast<std::int64_t>(unreachable.size());
}
void ReachableCoverage::update(const StepRecord& rec) {
  const CoverageMap& g = rec.team->global_map();
  std::int64_t unseen = 0;
  const float c = static_cast<float>(g.c_star());
  for (std::size_t k : unreachable) unseen += g.values()[k] < c ? 1 : 0;
  E = reachable > 0
          ? static_cast<double>(g.uncovered_cells() - unseen) / static_cast<double>(reachable)
          : 0.0;
  if (!one_percent && E <= 0.01) one_percent = rec.t_end;
  if (!tenth_percent && E <= 0.001) tenth_percent = rec.t_end;
}
JsonObject ReachableCoverage::json(const CoverageMap& global) const {
  JsonObject o;
  o.add("standoff", standoff);
  o.add("reach", reach);
  o.add("fraction", static_cast<double>(reachable) / static_cast<double>(global.domain_cells()));
  o.add("final_uncovered_fraction", E);
  JsonObject t;
  for (const auto& [name, v] : std::vector<std::pair<std::string, std::optional<double>>>{
           {"1%", one_percent}, {"0.1%", tenth_percent}}) {
    if (v)
      t.add(name, *v);
    else
      t.add_null(name);
  }
  o.add("time_to_E", t);
  return o;
}

}  // namespace covsim
