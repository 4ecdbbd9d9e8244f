#include "covsim/app/run_outputs.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "covsim/app/chatter.hpp"
#include "covsim/app/frames.hpp"
#include "covsim/app/render_options.hpp"
#include "covsim/app/scene_check.hpp"
#include "covsim/app/stretches.hpp"
#include "covsim/io/coverage_keyframes.hpp"
#include "covsim/io/heatmap.hpp"
#include "covsim/io/npy.hpp"

namespace covsim {

namespace {

std::int64_t stride_of(const Scene& s) {
  return std::max<std::int64_t>(1, std::llround(s.outputs.record_every / s.dt));
}

// A timeseries row holds a robot's pose and e_i at t and the command it applied over
// [t, t + dt]: so it is written once the step from t has run. The last row, at the end of the
// run, has no command.
class TimeseriesLog final : public Recorder {
 public:
  TimeseriesLog(const Scene& s, const std::filesystem::path& dir)
      : log_(dir / "timeseries.csv", kTimeseriesHeader), stride_(stride_of(s)) {}
  void on_step(const StepRecord& rec) override {
    if ((rec.step - 1) % stride_ != 0) return;
    for (std::size_t i = 0; i < rec.robots.size(); ++i) {
      const RobotStep& r = rec.robots[i];
      log_.row(format_robot_row({rec.t, static_cast<int>(i), r.pose, r.cmd.u, r.cmd.omega,
                                 mode_label(r), r.e, r.law.u, r.law.omega, cut_labels(r)}));
    }
  }
  void on_close(const StepRecord& last, bool whole) override {
    if (whole) {
      for (std::size_t i = 0; i < last.poses.size(); ++i) {
        log_.row(format_final_robot_row(last.t_end, static_cast<int>(i), last.poses[i], last.e[i]));
      }
    }
    log_.close();
  }

 private:
  CsvLog log_;
  std::int64_t stride_;
};

class GlobalLog final : public Recorder {
 public:
  GlobalLog(const Scene& s, const std::filesystem::path& dir, const StepRecord& first)
      : log_(dir / "global.csv", kGlobalHeader), stride_(stride_of(s)) {
    row(first);
  }
  void on_step(const StepRecord& rec) override {
    if (rec.step % stride_ == 0) row(rec);
  }
  void on_close(const StepRecord& last, bool whole) override {
    if (whole && last.step % stride_ != 0) row(last);
    log_.close();
  }

 private:
  void row(const StepRecord& rec) {
    log_.row(format_global_row({rec.t_end, rec.E, rec.metrics.min_pair_distance,
                                rec.metrics.min_obstacle_clearance, rec.metrics.contacts}));
  }
  CsvLog log_;
  std::int64_t stride_;
};

class ContactsLog final : public Recorder {
 public:
  explicit ContactsLog(const std::filesystem::path& dir)
      : log_(dir / "contacts.csv", "t,body_a,body_b,depth") {}
  void on_step(const StepRecord& rec) override {
    for (const Contact& c : *rec.contacts) {
      log_.row(format_time(rec.t_end) + "," + body_name(c.kind_a, c.a) + "," +
               body_name(c.kind_b, c.b) + "," + format_double(c.depth));
    }
  }
  void on_close(const StepRecord&, bool) override { log_.close(); }

 private:
  CsvLog log_;
};

// Every step's stretches in non-coverage states, so that nothing hides between timeseries
// rows; summary.json's longest_stretch.
class ModesLog final : public Recorder {
 public:
  explicit ModesLog(const std::filesystem::path& dir)
      : log_(dir / "modes.csv", kModesHeader),
        stretches_([this](const Stretch& st) { log_.row(format_stretch_row(st)); }) {}
  void on_step(const StepRecord& rec) override { stretches_.feed(rec); }
  void on_close(const StepRecord&, bool) override {
    stretches_.close();  // the stretches still open end with the run
    log_.close();
  }
  void summarise(JsonObject& summary, std::vector<std::string>&) const override {
    summary.add("longest_stretch", stretches_.longest_json());
  }

 private:
  CsvLog log_;
  StretchRecorder stretches_;
};

class ChatterCount final : public Recorder {
 public:
  explicit ChatterCount(std::size_t robots) : chatter_(robots) {}
  void on_step(const StepRecord& rec) override { chatter_.feed(rec); }
  void on_close(const StepRecord&, bool) override { chatter_.close(); }
  void summarise(JsonObject& summary, std::vector<std::string>&) const override {
    summary.add("chatter", chatter_.json());
  }

 private:
  ChatterRecorder chatter_;
};

// The supervisor's decisions, written at the end from its event list.
class EventsLog final : public Recorder {
 public:
  explicit EventsLog(const std::filesystem::path& dir) : file_(dir / "events.csv") {}
  void on_step(const StepRecord&) override {}
  void on_close(const StepRecord& last, bool) override {
    CsvLog events(file_, kEventsHeader);
    if (last.supervisor) {
      for (const SupervisorEvent& e : last.supervisor->events()) events.row(format_event_row(e));
    }
    events.close();
  }

 private:
  std::filesystem::path file_;
};

// What the heatmaps draw over the map at `rec`: the robots with their ids in their colours,
// and the obstacles in `obstacles`, both as the overview shows them.
HeatmapOverlay overlay_of(const Scene& scene, const StepRecord& rec,
                          const Eigen::Vector3f& obstacles) {
  HeatmapOverlay o;
  o.robots = rec.poses;
  o.sensing = scene.sensing;
  o.obstacles = scene.obstacles;
  o.obstacle_colour = obstacles;
  for (std::size_t i = 0; i < rec.poses.size(); ++i) {
    o.robot_labels.push_back(std::to_string(i));
    o.robot_colours.push_back(robot_colour(i));
  }
  for (const auto& w : rec.waypoints) {
    if (w) o.waypoints.push_back(*w);
  }
  return o;
}

std::string heatmap_name(double t) {
  char buf[64];
  if (std::abs(t - std::round(t)) < 1e-9) {
    std::snprintf(buf, sizeof buf, "heatmap_t%04ld.png", std::lround(t));
  } else {
    std::snprintf(buf, sizeof buf, "heatmap_t%07.2f.png", t);
  }
  return buf;
}

void write_global_heatmap(const Scene& scene, const StepRecord& rec,
                          const Eigen::Vector3f& obstacles, const std::filesystem::path& file,
                          const std::string& title) {
  const CoverageMap& m = rec.team->global_map();
  write_heatmap_png(file, m.grid(), m.values(), m.mask(), m.c_star(),
                    overlay_of(scene, rec, obstacles), scene.outputs.heatmap_pixels_per_metre,
                    title);
  write_coverage_npy(std::filesystem::path(file).replace_extension(".npy"), m.grid(), m.values());
}

// The heatmaps of Q at outputs.heatmap_times and at the end, each robot's own map at the end
// (outputs.robot_heatmaps), and the grid they share.
class Heatmaps final : public Recorder {
 public:
  Heatmaps(const Scene& s, const std::filesystem::path& dir, const StepRecord& first)
      : scene_(s), dir_(dir), obstacles_(obstacle_colour(s)), times_(heatmap_times_within(s)) {
    on_step(first);
  }
  void on_step(const StepRecord& rec) override {
    while (next_ < times_.size() && rec.t_end >= times_[next_] - 1e-9) {
      write_global_heatmap(scene_, rec, obstacles_, dir_ / heatmap_name(times_[next_]),
                           scene_.name + "  t = " + format_double(times_[next_]) + " s");
      ++next_;
    }
  }
  void on_close(const StepRecord& last, bool) override {
    write_global_heatmap(scene_, last, obstacles_, dir_ / "heatmap_final.png",
                         scene_.name + "  final, t = " + format_double(last.t_end) + " s");
    const CoverageMap& global = last.team->global_map();
    write_coverage_grid(dir_, global.grid(), global.mask(), global.c_star());
    if (!scene_.outputs.robot_heatmaps) return;
    for (std::size_t i = 0; i < last.poses.size(); ++i) {
      const CoverageMap& m = last.team->own_map(i);
      HeatmapOverlay o = overlay_of(scene_, last, obstacles_);
      o.robots = {last.poses[i]};
      o.robot_labels = {o.robot_labels[i]};
      o.robot_colours = {o.robot_colours[i]};
      o.waypoints.clear();
      const std::vector<float> q = m.to_dense();
      const std::string name = "robot_" + std::to_string(i) + "_final";
      write_heatmap_png(
          dir_ / (name + ".png"), m.grid(), q, m.mask(), m.c_star(), o,
          scene_.outputs.heatmap_pixels_per_metre,
          scene_.name + "  robot " + std::to_string(i) + " own map Q_" + std::to_string(i));
      write_coverage_npy(dir_ / (name + ".npy"), m.grid(), q);
    }
  }

 private:
  const Scene& scene_;
  std::filesystem::path dir_;
  Eigen::Vector3f obstacles_;  ///< the obstacles' colour in the overview
  std::vector<double> times_;
  std::size_t next_ = 0;
};

// Q once every simulated second and at the end, for covsim replay (outputs.replay).
class Keyframes final : public Recorder {
 public:
  explicit Keyframes(const std::filesystem::path& dir, const StepRecord& first) : dir_(dir) {
    on_step(first);
  }
  void on_step(const StepRecord& rec) override {
    if (rec.t_end < next_ - 1e-9) return;
    take(rec);
    next_ = std::floor(rec.t_end + 1e-9) + 1.0;
  }
  void on_close(const StepRecord& last, bool) override {
    if (times_.empty() || last.t_end > times_.back() + 1e-9) take(last);
    write_coverage_keyframes(dir_, last.team->global_map().grid(), times_, frames_);
  }

 private:
  void take(const StepRecord& rec) {
    const CoverageMap& m = rec.team->global_map();
    times_.push_back(rec.t_end);
    frames_.push_back(coverage_keyframe(m.grid(), m.values(), m.mask(), m.c_star()));
  }
  std::filesystem::path dir_;
  double next_ = 0.0;
  std::vector<double> times_;
  std::vector<std::vector<std::uint8_t>> frames_;
};

}  // namespace

std::vector<std::unique_ptr<Recorder>> make_run_outputs(const Scene& scene,
                                                        const std::filesystem::path& dir,
                                                        const StepRecord& first) {
  std::vector<std::unique_ptr<Recorder>> out;
  out.push_back(std::make_unique<TimeseriesLog>(scene, dir));
  out.push_back(std::make_unique<GlobalLog>(scene, dir, first));
  out.push_back(std::make_unique<ContactsLog>(dir));
  out.push_back(std::make_unique<ModesLog>(dir));
  out.push_back(std::make_unique<ChatterCount>(scene.robots.size()));
  out.push_back(std::make_unique<EventsLog>(dir));
  out.push_back(std::make_unique<Heatmaps>(scene, dir, first));
  if (scene.outputs.replay) out.push_back(std::make_unique<Keyframes>(dir, first));
  return out;
}

FramesOutput::FramesOutput(const Scene& scene, const std::filesystem::path& dir,
                           std::shared_ptr<Renderer> renderer, const StepRecord& first)
    : frames_(std::make_unique<FrameRecorder>(scene, dir, std::move(renderer))) {
  frames_->maybe_capture(first);
}
FramesOutput::~FramesOutput() = default;
void FramesOutput::on_step(const StepRecord& rec) { frames_->maybe_capture(rec); }
void FramesOutput::on_close(const StepRecord&, bool) { frames_->close(); }
void FramesOutput::summarise(JsonObject&, std::vector<std::string>& warnings) const {
  for (const std::string& w : frames_->warnings()) warnings.push_back(w);
}
JsonObject FramesOutput::render_summary() const { return frames_->summary(); }
std::string FramesOutput::device_line() const { return frames_->device_line(); }

}  // namespace covsim
