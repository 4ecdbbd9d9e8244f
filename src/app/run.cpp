#include "app/run.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <iostream>
#include <limits>
#include <optional>

#include "app/camera_perception.hpp"
#include "app/chatter.hpp"
#include "app/frames.hpp"
#include "app/interrupt.hpp"
#include "app/scene_check.hpp"
#include "app/simulation.hpp"
#include "app/state_check.hpp"
#include "app/stretches.hpp"
#include "core/reachable.hpp"
#include "core/robot_profile.hpp"
#include "io/heatmap.hpp"
#include "io/npy.hpp"
#include "io/output_dir.hpp"
#include "io/plots.hpp"
#include "io/run_log.hpp"
#include "io/run_results.hpp"

namespace covsim {

namespace {

using Clock = std::chrono::steady_clock;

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

// Provenance of a run, for summary.json.
struct RunIdentity {
  std::vector<std::string> command_line;
  std::vector<Override> overrides;
  std::string host;
  std::string started_at;
  std::string ended_at;
  int stop_signal = 0;
  /// What stopped an interrupted run: the signal's name, or what the caller said (a Python
  /// KeyboardInterrupt); empty while it runs on.
  std::string interrupted_by{};
};

std::string heatmap_name(double t) {
  char buf[64];
  if (std::abs(t - std::round(t)) < 1e-9) {
    std::snprintf(buf, sizeof buf, "heatmap_t%04ld.png", std::lround(t));
  } else {
    std::snprintf(buf, sizeof buf, "heatmap_t%07.2f.png", t);
  }
  return buf;
}

HeatmapOverlay overlay_of(const Scene& scene, const StepRecord& rec) {
  HeatmapOverlay o;
  o.robots = rec.poses;
  o.sensing = scene.sensing;
  o.obstacles = scene.obstacles;
  for (const auto& w : rec.waypoints) {
    if (w) o.waypoints.push_back(*w);
  }
  return o;
}

void write_global_heatmap(const Scene& scene, const StepRecord& rec,
                          const std::filesystem::path& file, const std::string& title) {
  const CoverageMap& m = rec.team->global_map();
  write_heatmap_png(file, m.grid(), m.values(), m.mask(), m.c_star(), overlay_of(scene, rec),
                    scene.outputs.heatmap_pixels_per_metre, title);
  write_coverage_npy(std::filesystem::path(file).replace_extension(".npy"), m.grid(), m.values());
}

// What a run ends with, for people: E and its times, the closest approaches, the violations
// of r and the contacts (the numbers summary.json holds in full).
std::string end_of_run_line(const Scene& scene, const StepRecord& last) {
  const RunCounters& c = *last.totals;
  char buf[320];
  std::snprintf(buf, sizeof buf,
                "%s: t = %.1f s, E = %.3g %%, min pair distance %.3g m, min obstacle clearance "
                "%.3g m (r = %.3g m), %lld violation%s of r, %lld contact%s",
                scene.name.c_str(), last.t_end, 100.0 * last.E, c.min_pair_distance,
                c.min_obstacle_clearance, scene.avoidance.r, static_cast<long long>(c.violations),
                c.violations == 1 ? "" : "s", static_cast<long long>(c.contact_onsets),
                c.contact_onsets == 1 ? "" : "s");
  return buf;
}

std::string clock_text(double seconds) {
  const long s = std::lround(std::max(0.0, seconds));
  char buf[32];
  if (s >= 3600)
    std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", s / 3600, s / 60 % 60, s % 60);
  else
    std::snprintf(buf, sizeof buf, "%ld:%02ld", s / 60, s % 60);
  return buf;
}

// Progress on stderr: a bar on a terminal, a plain line every few seconds otherwise. The time
// left is what the pace so far gives for the rest of the duration: a run that stops once D is
// covered may end sooner.
class Progress {
 public:
  Progress(bool quiet, double duration)
      : quiet_(quiet), tty_(isatty(STDERR_FILENO) != 0), duration_(duration) {}
  void update(const StepRecord& rec, bool force = false) {
    if (quiet_) return;
    const auto now = Clock::now();
    const double since = std::chrono::duration<double>(now - last_).count();
    if (!force && since < (tty_ ? 0.2 : 5.0)) return;
    last_ = now;
    const double wall = std::chrono::duration<double>(now - start_).count();
    const double speed = wall > 0.0 ? rec.t_end / wall : 0.0;
    const double frac = duration_ > 0.0 ? std::min(1.0, rec.t_end / duration_) : 1.0;
    const std::string left = force         ? "done in " + clock_text(wall)
                             : speed > 0.0 ? clock_text((duration_ - rec.t_end) / speed) + " left"
                                           : "";
    if (tty_) {
      const int width = 30;
      const int filled = static_cast<int>(frac * width);
      std::fprintf(stderr, "\r[%.*s%*s] %3.0f %%  t = %.1f s  E = %.3g  %.3gx real time  %s   ",
                   filled, "##############################", width - filled, "", 100.0 * frac,
                   rec.t_end, rec.E, speed, left.c_str());
      if (force) std::fputc('\n', stderr);
    } else {
      std::fprintf(stderr, "%3.0f %%  t = %.1f of %.1f s  E = %.3g  %.3gx real time  %s\n",
                   100.0 * frac, rec.t_end, duration_, rec.E, speed, left.c_str());
    }
    std::fflush(stderr);
  }

 private:
  bool quiet_;
  bool tty_;
  double duration_;
  Clock::time_point start_ = Clock::now();
  Clock::time_point last_ = Clock::now();
};

// When E first fell to 1 %, 0.1 % and 0.
struct CoverageTimes {
  /// The time at which coverage comparisons read E (the paper's figures end at 180 s).
  static constexpr double kHorizon = 180.0;
  std::optional<double> one_percent, tenth_percent, zero;
  std::optional<double> E_at_horizon;
  void update(const StepRecord& rec) {
    if (!one_percent && rec.E <= 0.01) one_percent = rec.t_end;
    if (!tenth_percent && rec.E <= 0.001) tenth_percent = rec.t_end;
    if (!zero && rec.E <= 0.0) zero = rec.t_end;
    if (!E_at_horizon && rec.t_end >= kHorizon - 1e-9) E_at_horizon = rec.E;
  }
  /// E at the horizon; a run that stopped covered before it holds its final E (E never
  /// rises); a run cut short otherwise has none.
  std::optional<double> E_180(const StepRecord& rec, bool covered) const {
    if (E_at_horizon) return E_at_horizon;
    if (covered) return rec.E;
    return std::nullopt;
  }
};

// E over the cells some footprint can reach (core/reachable.hpp), held r from obstacles: E
// itself counts cells that no robot of the run can see, which no controller brings E below.
struct ReachableCoverage {
  double standoff = 0.0, reach = 0.0;
  std::vector<std::size_t> unreachable;
  std::int64_t reachable = 0;
  double E = 1.0;
  std::optional<double> one_percent, tenth_percent;

  void init(const Scene& s, const CoverageMap& global) {
    standoff = s.avoidance.r;
    reach = s.sensing.shape == FootprintShape::disk ? disk_radius(s.sensing) : s.sensing.R;
    const std::vector<std::uint8_t> in =
        reachable_cells(global.grid(), global.mask(), s.obstacles, standoff, reach);
    for (std::size_t k = 0; k < in.size(); ++k)
      if (global.mask()[k] && !in[k]) unreachable.push_back(k);
    reachable = global.domain_cells() - static_cast<std::int64_t>(unreachable.size());
  }
  void update(const StepRecord& rec) {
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
  JsonObject json(const CoverageMap& global) const {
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
};

// The state after the step, for the check that it is finite.
std::optional<std::string> state_fault(const StepRecord& rec) {
  std::vector<RobotCheck> robots(rec.robots.size());
  for (std::size_t i = 0; i < robots.size(); ++i)
    robots[i] = {rec.poses[i], rec.robots[i].cmd, rec.e[i]};
  return state_fault(rec.step, rec.t_end, robots, rec.E);
}

JsonObject summary_of(const Scene& s, const StepRecord& rec, double wall_s,
                      std::optional<double> time_to_covered, const CoverageTimes& times,
                      int threads, const JsonObject& render,
                      const std::vector<std::string>& warnings, RunStatus status,
                      const std::optional<std::string>& failure, const RunIdentity& id) {
  const RunCounters& c = *rec.totals;
  auto finite_or_nan = [](double v) {
    return std::isfinite(v) ? v : std::numeric_limits<double>::quiet_NaN();
  };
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
  if (time_to_covered) {
    coverage.add("time_to_covered", *time_to_covered);
  } else {
    coverage.add_null("time_to_covered");
  }
  coverage.add("covered_threshold", s.covered_threshold);
  JsonObject reached;
  for (const auto& [name, t] : std::vector<std::pair<std::string, std::optional<double>>>{
           {"1%", times.one_percent}, {"0.1%", times.tenth_percent}, {"0", times.zero}}) {
    if (t)
      reached.add(name, *t);
    else
      reached.add_null(name);
  }
  coverage.add("time_to_E", reached);
  if (const std::optional<double> e = times.E_180(rec, time_to_covered.has_value()))
    coverage.add("E_180", *e);
  else
    coverage.add_null("E_180");
  // A controller without a supervisor never activates one.
  coverage.add("supervisor_activations",
               static_cast<std::int64_t>(rec.supervisor ? rec.supervisor->activations() : 0));
  coverage.add("robots_sent_alone",
               static_cast<std::int64_t>(rec.supervisor ? rec.supervisor->sends_alone() : 0));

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

  JsonObject arena;
  arena.add("walls", s.physics.walls);  // both worlds wall D in when it is set
  arena.add("time_outside", c.time_outside);
  arena.add("max_excursion", c.max_excursion);
  arena.add("return_steps", c.returns);

  JsonObject motion;
  motion.add("distance_travelled", c.distance);
  motion.add("control_energy", c.control_energy);
  motion.add("mean_distance_per_robot",
             s.robots.empty() ? 0.0 : c.distance / static_cast<double>(s.robots.size()));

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
  if (s.limits.u_max)
    limits.add("u_max", *s.limits.u_max);
  else
    limits.add_null("u_max");
  if (s.limits.omega_max)
    limits.add("omega_max", *s.limits.omega_max);
  else
    limits.add_null("omega_max");
  limits.add("u_binds", c.u_limit_binds);
  limits.add("omega_binds", c.omega_limit_binds);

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
  out.add("coverage", coverage);
  out.add("safety", safety);
  out.add("limits", limits);
  out.add("arena", arena);
  out.add("motion", motion);
  out.add("render", render);
  out.add("warnings", warnings);
  return out;
}

}  // namespace

std::filesystem::path default_run_folder(const Scene& scene) {
  return std::filesystem::path("output") / scene.name /
         (std::to_string(scene.seed) + "-" + scene_hash(scene).substr(0, 8));
}

// Everything a run holds between its steps: the staged folder, the simulation and the
// recorders that read its records.
struct Run::Impl {
  Impl(const Scene& sc, const RunOptions& o) : scene(sc), opt(o) {}

  Scene scene;
  RunOptions opt;
  RunIdentity id;
  std::filesystem::path out;
  std::string hash;
  bool skipped = false;
  bool over = false;
  bool finished = false;
  std::optional<StagedDir> staged;
  std::filesystem::path dir;
  std::vector<std::string> warnings;
  std::unique_ptr<Simulation> sim;
  std::optional<FrameRecorder> frames;
  std::optional<CsvLog> timeseries, global, contacts, modes;
  std::optional<StretchRecorder> stretches;
  std::optional<ChatterRecorder> chatter;
  std::int64_t record_stride = 1;
  std::int64_t total_steps = 0;
  std::vector<double> heat_times;
  std::size_t next_heat = 0;
  std::optional<Progress> progress;
  Clock::time_point start;
  std::optional<double> time_to_covered;
  CoverageTimes times;
  ReachableCoverage reachable;
  std::optional<std::string> failure;  ///< what summary.json says
  std::string failure_sentence;        ///< and the error thrown at the end
  bool diverged = false;               ///< the last state is not finite: no final rows
  std::optional<ControllerError> controller_failure;
  bool told_stop = false;

  void heatmaps_due(const StepRecord& rec) {
    while (next_heat < heat_times.size() && rec.t_end >= heat_times[next_heat] - 1e-9) {
      write_global_heatmap(scene, rec, dir / heatmap_name(heat_times[next_heat]),
                           scene.name + "  t = " + format_double(heat_times[next_heat]) + " s");
      ++next_heat;
    }
  }
  // A timeseries row holds a robot's pose and e_i at t and the command it applied over
  // [t, t + dt]: so it is written once the step from t has run. The last row, at the end of
  // the run, has no command.
  void robot_rows(const StepRecord& rec) {
    for (std::size_t i = 0; i < rec.robots.size(); ++i) {
      const RobotStep& r = rec.robots[i];
      timeseries->row(format_robot_row({rec.t, static_cast<int>(i), r.pose, r.cmd.u, r.cmd.omega,
                                        mode_label(r), r.e, r.law.u, r.law.omega, cut_labels(r)}));
    }
  }
  void final_robot_rows(const StepRecord& rec) {
    for (std::size_t i = 0; i < rec.poses.size(); ++i) {
      timeseries->row(
          format_final_robot_row(rec.t_end, static_cast<int>(i), rec.poses[i], rec.e[i]));
    }
  }
  void global_row(const StepRecord& rec) {
    global->row(format_global_row({rec.t_end, rec.E, rec.metrics.min_pair_distance,
                                   rec.metrics.min_obstacle_clearance, rec.metrics.contacts}));
  }
  RunOutcome write_outputs();
};

Run::Run(const Scene& scene, const RunOptions& opt) : impl_(std::make_unique<Impl>(scene, opt)) {
  Impl& r = *impl_;
  const std::vector<std::string> warnings = validate(scene, {opt.render, opt.memory});
  r.id = RunIdentity{opt.command_line, opt.overrides, host_name(), utc_now(), {}, 0};
  // The default folder is named by the resolved scene and seed, so what it holds is this
  // very run (deterministic): replacing it loses nothing. An explicit folder is the user's.
  const bool explicit_out = opt.out_dir.has_value();
  r.out = explicit_out ? *opt.out_dir : default_run_folder(scene);
  r.hash = scene_hash(scene);
  const std::optional<RunMarker> earlier = read_run_marker(r.out);
  // A complete run of this scene is kept even when the user added files to it; a marker that
  // does not match its folder is not covsim's and vouches for nothing.
  const FolderCheck::State state = check_folder(r.out).state;
  if (opt.skip_complete && earlier && earlier->status == RunStatus::complete &&
      earlier->scene_hash == r.hash &&
      (state == FolderCheck::State::owned || state == FolderCheck::State::foreign)) {
    if (!opt.quiet)
      std::cerr << "covsim: " << r.out.string() << " already holds this run: skipped\n";
    r.skipped = true;
    r.over = true;
    return;
  }
  const bool replace = opt.overwrite || !explicit_out ||
                       (opt.skip_complete && earlier && earlier->status != RunStatus::complete);
  r.staged.emplace(r.out, replace);
  if (earlier && replace && !opt.quiet) {
    std::cerr << "covsim: replacing the earlier run (" << to_string(earlier->status) << ") in "
              << r.out.string() << '\n';
  }
  r.dir = r.staged->path();
  r.warnings = warnings;
  for (const std::string& w : r.warnings) std::cerr << "covsim: warning: " << w << '\n';

  write_file_atomic(r.dir / "scene.yaml", scene_to_yaml(scene));
  r.sim = std::make_unique<Simulation>(
      scene, SimulationOptions{opt.threads, opt.device, opt.dense_own_maps});
  r.reachable.init(scene, r.sim->team().global_map());
  if (r.sim->perception() && !opt.quiet)
    std::cerr << "covsim: camera perception on " << r.sim->perception()->device_line() << '\n';
  if (scene.render.enabled && opt.render) {
    r.frames.emplace(scene, r.dir, opt.device);
    if (!opt.quiet) std::cerr << "covsim: rendering on " << r.frames->device_line() << '\n';
  }
  r.timeseries.emplace(r.dir / "timeseries.csv", kTimeseriesHeader);
  r.global.emplace(r.dir / "global.csv", kGlobalHeader);
  r.contacts.emplace(r.dir / "contacts.csv", "t,body_a,body_b,depth");
  // Every step's stretches in non-coverage states, so nothing hides between timeseries rows.
  r.modes.emplace(r.dir / "modes.csv", kModesHeader);
  CsvLog* modes = &*r.modes;
  r.stretches.emplace([modes](const Stretch& st) { modes->row(format_stretch_row(st)); });
  r.chatter.emplace(scene.robots.size());

  r.record_stride = std::max<std::int64_t>(1, std::llround(scene.outputs.record_every / scene.dt));
  r.total_steps = std::llround(scene.duration / scene.dt);
  for (double t : scene.outputs.heatmap_times) {
    if (t <= scene.duration + 1e-9) r.heat_times.push_back(t);
  }
  std::sort(r.heat_times.begin(), r.heat_times.end());
  r.progress.emplace(opt.quiet, scene.duration);
  r.start = Clock::now();
  r.global_row(r.sim->record());
  r.heatmaps_due(r.sim->record());
  if (r.frames) r.frames->maybe_capture(r.sim->record());
  r.over = r.total_steps <= 0;
}

Run::~Run() = default;

bool Run::skipped() const { return impl_->skipped; }
bool Run::over() const { return impl_->over; }
const std::filesystem::path& Run::folder() const { return impl_->out; }
const std::vector<std::string>& Run::warnings() const { return impl_->warnings; }

Simulation& Run::simulation() {
  if (!impl_->sim) throw std::logic_error("a skipped run has no simulation");
  return *impl_->sim;
}

void Run::fail(const std::string& why) {
  impl_->failure = why;
  impl_->failure_sentence = why;
  impl_->over = true;
}

void Run::interrupt(const std::string& by) {
  if (impl_->id.interrupted_by.empty()) impl_->id.interrupted_by = by;
  impl_->over = true;
}

bool Run::step() {
  Impl& r = *impl_;
  if (r.over) return false;
  if (const int sig = interrupt_signal(); sig != 0) {
    r.id.stop_signal = sig;
    r.id.interrupted_by = signal_name(sig);
    r.over = true;
    return false;
  }
  try {
    r.sim->step();
  } catch (const ControllerError& e) {
    r.failure = e.what();
    r.failure_sentence = e.what();
    r.controller_failure = e;
    r.over = true;
    return false;
  }
  const StepRecord& rec = r.sim->record();
  if (const std::optional<std::string> fault = state_fault(rec)) {
    r.failure = *fault;
    r.diverged = true;
    r.failure_sentence = "the simulation diverged at " + *fault;
    r.over = true;
    return false;
  }
  r.stretches->feed(rec);
  r.chatter->feed(rec);
  if (r.frames) r.frames->maybe_capture(rec);
  for (const Contact& c : *rec.contacts) {
    r.contacts->row(format_time(rec.t_end) + "," + body_name(c.kind_a, c.a) + "," +
                    body_name(c.kind_b, c.b) + "," + format_double(c.depth));
  }
  if ((rec.step - 1) % r.record_stride == 0) r.robot_rows(rec);
  if (rec.step % r.record_stride == 0) r.global_row(rec);
  r.heatmaps_due(rec);
  r.times.update(rec);
  r.reachable.update(rec);
  if (!r.time_to_covered && rec.E <= r.scene.covered_threshold) {
    r.time_to_covered = rec.t_end;
    if (r.scene.stop_when_covered) r.over = true;
  }
  r.progress->update(rec);
  if (interrupt_signal() != 0 && !r.told_stop && !r.opt.quiet) {
    r.told_stop = true;
    std::cerr << "\ncovsim: " << signal_name(interrupt_signal())
              << ": stopping after this step and writing the outputs (again to stop at once)\n";
  }
  if (r.sim->steps() >= r.total_steps) r.over = true;
  return true;
}

RunOutcome Run::finish() {
  Impl& r = *impl_;
  if (r.skipped) return {RunStatus::complete, 0, true, r.out};
  if (r.finished) throw std::logic_error("the run of " + r.out.string() + " is finished already");
  r.finished = true;
  r.over = true;
  return r.write_outputs();
}

RunOutcome Run::Impl::write_outputs() {
  if (!diverged) {
    final_robot_rows(sim->record());
    if (sim->steps() % record_stride != 0) global_row(sim->record());
  }
  const double wall_s = std::chrono::duration<double>(Clock::now() - start).count();
  progress->update(sim->record(), true);
  timeseries->close();
  global->close();
  contacts->close();
  stretches->close();  // the stretches still open end with the run
  chatter->close();
  modes->close();

  const StepRecord& last = sim->record();
  JsonObject render;
  if (frames) {
    frames->close();
    render = frames->summary();
    for (const std::string& w : frames->warnings()) warnings.push_back(w);
  } else {
    render.add("enabled", false);
  }

  CsvLog events(dir / "events.csv", kEventsHeader);
  if (last.supervisor) {
    for (const SupervisorEvent& e : last.supervisor->events()) events.row(format_event_row(e));
  }
  events.close();

  write_global_heatmap(scene, last, dir / "heatmap_final.png",
                       scene.name + "  final, t = " + format_double(last.t_end) + " s");
  write_coverage_grid(dir, last.team->global_map().grid(), last.team->global_map().mask(),
                      last.team->global_map().c_star());
  if (scene.outputs.robot_heatmaps) {
    for (std::size_t i = 0; i < last.poses.size(); ++i) {
      const CoverageMap& m = last.team->own_map(i);
      HeatmapOverlay o = overlay_of(scene, last);
      o.robots = {last.poses[i]};
      o.waypoints.clear();
      const std::vector<float> q = m.to_dense();
      const std::string name = "robot_" + std::to_string(i) + "_final";
      write_heatmap_png(
          dir / (name + ".png"), m.grid(), q, m.mask(), m.c_star(), o,
          scene.outputs.heatmap_pixels_per_metre,
          scene.name + "  robot " + std::to_string(i) + " own map Q_" + std::to_string(i));
      write_coverage_npy(dir / (name + ".npy"), m.grid(), q);
    }
  }
  if (scene.outputs.plots) {
    PlotInputs pi;
    pi.dir = dir;
    pi.r = scene.avoidance.r;
    pi.R_d = scene.avoidance.R_d;
    pi.robots = static_cast<int>(scene.robots.size());
    pi.scene_name = scene.name;
    pi.obstacles = scene.obstacles;
    pi.domain = scene.domain;
    pi.formats = plot_extensions(scene.outputs.plot_formats);
    for (const std::string& w : write_plots(pi)) {
      std::cerr << "covsim: warning: " << w << '\n';
      warnings.push_back(w);
    }
  }
  const RunStatus status = failure                      ? RunStatus::failed
                           : !id.interrupted_by.empty() ? RunStatus::interrupted
                                                        : RunStatus::complete;
  id.ended_at = utc_now();
  JsonObject summary = summary_of(scene, last, wall_s, time_to_covered, times, opt.threads, render,
                                  warnings, status, failure, id);
  summary.add("longest_stretch", stretches->longest_json());
  summary.add("chatter", chatter->json());
  summary.add("reachable", reachable.json(sim->team().global_map()));
  summary.add("perception", perception_summary(scene, sim->perception()));
  // Where the simulation's wall time went, per phase of a step (recorders and encoders apart).
  const PhaseTimes& p = sim->phase_times();
  JsonObject phases;
  phases.add("sense", p.sense)
      .add("coverage", p.coverage)
      .add("supervisor", p.supervisor)
      .add("control", p.control)
      .add("world", p.world)
      .add("measure", p.measure);
  summary.add("phase_wall_s", phases);
  write_file_atomic(dir / "summary.json", summary.dump() + "\n");
  if (const std::string kept = staged->commit(status, hash); !kept.empty())
    std::cerr << "covsim: warning: " << kept << '\n';
  if (failure) {
    const std::string where =
        "; the run stopped there, its outputs are in " + out.string() + " (status failed)";
    if (controller_failure) {
      throw ControllerError(scene.source_path + ": " + failure_sentence + where,
                            controller_failure->robot, controller_failure->step);
    }
    throw std::runtime_error(scene.source_path + ": " + failure_sentence + where);
  }
  if (!opt.quiet) std::cerr << "covsim: " << end_of_run_line(scene, last) << '\n';
  if (status == RunStatus::interrupted) {
    std::cerr << "covsim: interrupted by " << id.interrupted_by
              << " at t = " << format_double(last.t_end) << " s; the outputs so far are in "
              << out.string() << " (status interrupted)\n";
  }
  std::cout << "covsim: outputs in " << out.string() << '\n';
  return {status, id.stop_signal, false, out};
}

RunOutcome run_scene(const Scene& scene, const RunOptions& opt) {
  Run run(scene, opt);
  while (run.step()) {
  }
  return run.finish();
}

}  // namespace covsim
