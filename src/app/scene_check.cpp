#include "covsim/app/scene_check.hpp"

#include <algorithm>
#include <cstdio>

#include "covsim/app/resources.hpp"
#include "covsim/core/avoidance.hpp"
#include "covsim/core/robot_profile.hpp"
#include "covsim/io/depth_preview.hpp"
#include "covsim/io/frame_panels.hpp"

namespace covsim {

namespace {

std::string speed(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g m/s", v);
  return buf;
}

std::string seconds(double t) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g s", t);
  return buf;
}

// The paper's avoidance (27) keeps robots apart only if they can back away at k_i. Safe mode
// with the default safe_guard leaves the guarding to the safety layer, where k_i promises
// nothing, so only the runs that rely on it are warned.
void warn_backing_speed(const Scene& s, std::vector<std::string>& warnings) {
  if (s.mode == ControlMode::safe && !s.avoidance.strategy_in_safe_mode) return;
  const double k_i = s.avoidance.k_i;
  const double tight =
      s.k_i_margin * tight_backing_speed_bound(s.sensing, s.coverage.k_u, s.coverage.c_star);
  auto ways_out = [&](double top) {
    std::string w = "; for it use --set robots.profile=ideal";
    if (s.k_i_rule != KiRule::tight && tight <= top)
      w += " or --set avoidance.k_i=tight (" + speed(tight) + ")";
    return w + ", or let the safety layer guard: --set mode=safe";
  };
  if (!s.profile.ideal && max_speed(s.profile) < k_i) {
    warnings.push_back("avoidance.k_i = " + speed(k_i) + " but robots.profile " + s.profile.name +
                       " backs away at " + speed(max_speed(s.profile)) +
                       " at most: the paper's guarantee (27a) does not hold" +
                       ways_out(max_speed(s.profile)));
  }
  if (s.limits.u_max && *s.limits.u_max < k_i) {
    warnings.push_back("avoidance.k_i = " + speed(k_i) +
                       " is above limits.u_max = " + speed(*s.limits.u_max) +
                       ": backing away is clipped and the guarantee (27a) does not hold" +
                       ways_out(*s.limits.u_max));
  }
}

bool within_run(const Scene& s, double t) { return t <= s.duration + 1e-9; }

void warn_late_heatmaps(const Scene& s, std::vector<std::string>& warnings) {
  std::string list;
  int late = 0;
  for (double t : s.outputs.heatmap_times) {
    if (within_run(s, t)) continue;
    list += (list.empty() ? "" : ", ") + seconds(t);
    ++late;
  }
  if (late == 0) return;
  warnings.push_back("outputs.heatmap_times: " + list + (late == 1 ? " is" : " are") +
                     " after the end of the run (" + seconds(s.duration) + "): no heatmap for " +
                     (late == 1 ? "it" : "them"));
}

}  // namespace

void check_frame_outputs(const Scene& s, bool render) {
  if (!render || !s.render.enabled || !s.render.video || !s.render.robots) return;
  // The depth mosaic's tiles carry their legend strip: it is the taller of the two.
  const int tile_h = s.render.camera.height + (s.render.depth ? kDepthLegendHeight : 0);
  const MosaicLayout l = mosaic_layout(s.robots.size(), s.render.camera.width, tile_h);
  constexpr double kMaxSide = 8192, kMaxPixels = 139264.0 * 256.0;
  if (l.width > kMaxSide || l.height > kMaxSide ||
      static_cast<double>(l.width) * l.height > kMaxPixels) {
    throw SceneError(s.source_path + ": render.robots: the mosaic of " +
                     std::to_string(s.robots.size()) + " cameras of " +
                     std::to_string(s.render.camera.width) + " x " + std::to_string(tile_h) +
                     " px is " + std::to_string(l.width) + " x " + std::to_string(l.height) +
                     " px, more than a video frame may be (8192 px a side, 35.7 Mpx); lower "
                     "render.camera.width and height, or set render.robots or render.video false");
  }
}

void check_perception(const Scene& s, bool render) {
  if (s.perception != PerceptionSource::camera || (render && s.render.enabled)) return;
  throw SceneError(s.source_path +
                   ": avoidance.perception: camera reads each robot's rendered depth and "
                   "body-id images, but rendering is off (" +
                   (render ? "render.enabled is false" : "--no-render was given") +
                   "); turn rendering on or set avoidance.perception: poses");
}

std::vector<std::string> validate(const Scene& scene, const RunConditions& run) {
  check_frame_outputs(scene, run.render);
  check_perception(scene, run.render);
  if (run.memory) check_memory(scene, run.render, run.memory->bytes, run.memory->source);
  std::vector<std::string> warnings = scene.warnings;
  warn_backing_speed(scene, warnings);
  warn_late_heatmaps(scene, warnings);
  return warnings;
}

std::vector<double> heatmap_times_within(const Scene& scene) {
  std::vector<double> times;
  for (double t : scene.outputs.heatmap_times) {
    if (within_run(scene, t)) times.push_back(t);
  }
  std::sort(times.begin(), times.end());
  return times;
}

}  // namespace covsim
