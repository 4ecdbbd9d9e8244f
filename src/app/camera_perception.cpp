#include "covsim/app/camera_perception.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "covsim/app/render_options.hpp"
#include "covsim/core/robot_profile.hpp"
#include "covsim/core/statistics.hpp"
#include "covsim/render/renderer.hpp"

namespace covsim {

struct CameraPerception::Impl {
  const Scene& scene;
  std::shared_ptr<Renderer> renderer;
  CameraIntrinsics k;
  PerceptionParams params;
  double period;
  double top_speed;       ///< m/s: the profile's, or the scene's limit where lower
  std::int64_t next = 0;  ///< index of the next frame; its time is next * period
  RenderScene frame;
  DepthImage depth;
  IdImage ids;
  std::vector<std::vector<Neighbour>> neighbours;
  /// Per observer, per robot: the last frame's estimate of its centre and that frame's index.
  std::vector<std::vector<std::pair<Eigen::Vector2d, std::int64_t>>> last_seen;
  std::vector<TrueBody> truth;
  PerceptionScore score;
  std::vector<double> velocity_error;

  Impl(const Scene& s, std::shared_ptr<Renderer> r)
      : scene(s),
        renderer(std::move(r)),
        k(camera_intrinsics(s.render.camera, s.sensing.alpha,
                            camera_far_plane(s.domain, s.sensing.R))),
        period(1.0 / s.perception_rate),
        top_speed(std::min(
            s.profile.ideal ? std::numeric_limits<double>::infinity() : max_speed(s.profile),
            s.limits.u_max.value_or(std::numeric_limits<double>::infinity()))) {
    const std::size_t n = s.robots.size();
    params.robots = n;
    params.body_radius = s.profile.body_radius;
    neighbours.resize(n);
    last_seen.assign(
        n, std::vector<std::pair<Eigen::Vector2d, std::int64_t>>(n, {Eigen::Vector2d::Zero(), -2}));
    for (std::size_t j = 0; j < n; ++j)
      truth.push_back({Eigen::Vector2d::Zero(), s.profile.body_radius, static_cast<int>(j), false});
    for (std::size_t o = 0; o < s.obstacles.size(); ++o)
      truth.push_back({s.obstacles[o].centre, s.obstacles[o].radius, static_cast<int>(o), true});
  }
};

CameraPerception::CameraPerception(const Scene& scene, std::shared_ptr<Renderer> renderer)
    : impl_(std::make_unique<Impl>(scene, std::move(renderer))) {
  if (!impl_->renderer) throw std::logic_error("camera perception without a renderer");
}

CameraPerception::~CameraPerception() = default;

bool CameraPerception::update(double t, const std::vector<Pose>& poses,
                              const std::vector<Eigen::Vector2d>& velocities) {
  Impl& m = *impl_;
  if (t + 1e-9 < static_cast<double>(m.next) * m.period) return false;
  const std::int64_t now = m.next++;
  const std::size_t n = poses.size();
  m.frame = render_scene(m.scene, poses);
  for (std::size_t j = 0; j < n; ++j) m.truth[j].position = poses[j].position();
  for (std::size_t i = 0; i < n; ++i) {
    m.renderer->robot_sensor(m.frame, i, m.depth, m.ids);
    const std::vector<Detection> seen =
        detect_bodies(m.depth, m.ids, m.scene.render.camera, m.k, poses[i], i,
                      m.scene.obstacles.size(), m.params);
    std::vector<Neighbour>& nb = m.neighbours[i];
    nb.clear();
    for (const Detection& d : seen) {
      Eigen::Vector2d v = Eigen::Vector2d::Zero();
      bool tracked = false;
      if (!d.is_obstacle) {
        auto& [last, when] = m.last_seen[i][static_cast<std::size_t>(d.index)];
        if (when == now - 1) {
          const std::optional<Eigen::Vector2d> tv =
              tracked_velocity(last, d.position, m.period, m.top_speed);
          tracked = tv.has_value();
          if (tracked) v = *tv;
        }
        last = d.position;
        when = now;
      }
      nb.push_back(to_neighbour(d, v));
      if (tracked && in_view(m.scene.avoidance, poses[i], nb.back()))
        m.velocity_error.push_back((v - velocities[static_cast<std::size_t>(d.index)]).norm());
    }
    score_frame(m.scene.avoidance, poses[i], i,
                camera_frame(poses[i], m.scene.render.camera).eye.head<2>(), m.truth, seen,
                m.score);
  }
  return true;
}

const std::vector<Neighbour>& CameraPerception::neighbours(std::size_t robot) const {
  return impl_->neighbours[robot];
}

std::int64_t CameraPerception::frames() const { return impl_->next; }

const PerceptionScore& CameraPerception::score() const { return impl_->score; }

const std::vector<double>& CameraPerception::velocity_error() const {
  return impl_->velocity_error;
}

std::string CameraPerception::device_line() const {
  return impl_->renderer->device() + ", GL_RENDERER " + impl_->renderer->gl_renderer();
}

JsonObject perception_summary(const Scene& scene, const CameraPerception* perception) {
  JsonObject out;
  out.add("source", std::string(perception ? "camera" : "poses"));
  // The barriers of safe mode and the measures (violations, contacts) always read the poses.
  out.add("barrier", std::string("poses"));
  if (!perception) return out;
  const PerceptionScore& s = perception->score();
  auto stats = [](const std::vector<double>& x, double scale) {
    JsonObject o;
    o.add("samples", static_cast<std::int64_t>(x.size()));
    o.add("mean", sample_mean(x) * scale);
    o.add("p95", quantile(x, 0.95) * scale);
    return o;
  };
  out.add("rate", scene.perception_rate);
  out.add("frames", perception->frames());
  out.add("device", perception->device_line());
  out.add("min_pixels", static_cast<std::int64_t>(PerceptionParams{}.min_pixels));
  out.add("truth", std::string("bodies whose true centre is in the strategy's view: within "
                               "R_d of the centre (robots) or surface (obstacles), "
                               "|bearing| < alpha"));
  out.add("truth_in_view", s.truth_in_view);
  out.add("recall", s.recall());
  out.add("recall_unoccluded", s.recall_unoccluded());
  out.add("precision", s.precision());
  out.add("range_error_m", stats(s.range_error, 1.0));
  out.add("bearing_error_deg", stats(s.bearing_error, 180.0 / kPi));
  std::vector<double> radius_error = s.radius_error;
  for (double& e : radius_error) e = std::abs(e);
  out.add("obstacle_radius_error_m", stats(radius_error, 1.0));
  out.add("velocity_error_m_s", stats(perception->velocity_error(), 1.0));
  return out;
}

}  // namespace covsim
