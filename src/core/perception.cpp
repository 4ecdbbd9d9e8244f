#include "covsim/core/perception.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace covsim {

CameraFrame camera_frame(const Pose& robot, const CameraSpec& cam) {
  const double ct = std::cos(robot.theta), st = std::sin(robot.theta);
  const double cp = std::cos(cam.pitch), sp = std::sin(cam.pitch);
  CameraFrame f;
  f.forward = {ct * cp, st * cp, -sp};
  const Eigen::Vector3d left(-st, ct, 0.0);
  f.right = -left;
  f.down = -f.forward.cross(left);
  f.eye = {robot.x + cam.mount_x * ct, robot.y + cam.mount_x * st, cam.mount_z};
  return f;
}

Eigen::Vector3d back_project(const CameraFrame& f, const CameraIntrinsics& k, double u, double v,
                             double depth) {
  const double x = (u - k.cx) / k.fx * depth;
  const double y = (v - k.cy) / k.fy * depth;
  return f.eye + x * f.right + y * f.down + depth * f.forward;
}

Eigen::Vector3d project(const CameraFrame& f, const CameraIntrinsics& k, const Eigen::Vector3d& p) {
  const Eigen::Vector3d d = p - f.eye;
  const double z = d.dot(f.forward);
  return {k.fx * d.dot(f.right) / z + k.cx, k.fy * d.dot(f.down) / z + k.cy, z};
}

namespace {

struct Circle {
  Eigen::Vector2d centre;
  double radius;
};

// The algebraic least-squares circle (Kasa) through planar points, centred on their mean
// for conditioning; false when they are (nearly) collinear or too few.
bool fit_circle(const std::vector<Eigen::Vector2d>& pts, Circle& out) {
  if (pts.size() < 3) return false;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const Eigen::Vector2d& p : pts) mean += p;
  mean /= static_cast<double>(pts.size());
  Eigen::Matrix3d a = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  for (const Eigen::Vector2d& p : pts) {
    const Eigen::Vector3d row(p.x() - mean.x(), p.y() - mean.y(), 1.0);
    const double z = row.head<2>().squaredNorm();
    a += row * row.transpose();
    b -= row * z;
  }
  const Eigen::Matrix2d spread = a.topLeftCorner<2, 2>();
  // The smaller principal spread against the larger: an arc too flat to place a centre.
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(spread);
  if (!(es.eigenvalues()(0) > 1e-8 * es.eigenvalues()(1))) return false;
  const Eigen::Vector3d s = a.ldlt().solve(b);
  if (!s.allFinite()) return false;
  out.centre = mean - 0.5 * s.head<2>();
  const double r2 = 0.25 * s.head<2>().squaredNorm() - s(2);
  if (!(r2 > 0.0)) return false;
  out.radius = std::sqrt(r2);
  return true;
}

// The circle of known radius r nearest (least squares of the distances) to the points, from
// c by damped Gauss-Newton: on a short arc the step along it is ill-posed, and the damping
// keeps c there.
Eigen::Vector2d fit_circle_of_radius(const std::vector<Eigen::Vector2d>& pts, double r,
                                     Eigen::Vector2d c) {
  const double damping = 1e-6 * static_cast<double>(pts.size());
  for (int it = 0; it < 50; ++it) {
    Eigen::Matrix2d jtj = damping * Eigen::Matrix2d::Identity();
    Eigen::Vector2d jte = Eigen::Vector2d::Zero();
    for (const Eigen::Vector2d& p : pts) {
      const Eigen::Vector2d d = p - c;
      const double n = d.norm();
      if (!(n > 1e-9)) continue;
      const Eigen::Vector2d j = -d / n;
      jtj += j * j.transpose();
      jte += j * (n - r);
    }
    const Eigen::Vector2d step = jtj.ldlt().solve(-jte);
    if (!step.allFinite()) break;
    c += step;
    if (step.norm() < 1e-7) break;
  }
  return c;
}

// A body's pixels: their count, and in each image column the point nearest the camera in the
// plane. In a column (a plane through the eye) a disc's nearest point is on its circle (the
// side wall), while its cap, and whatever sits on or inside it, lie farther: so the columns'
// nearest points are points of the circle, one per column.
struct BodyPixels {
  int count = 0;
  double nearest = std::numeric_limits<double>::infinity();  ///< planar distance from the eye
  Eigen::Vector2d nearest_point = Eigen::Vector2d::Zero();
  std::vector<double> column_rho;  ///< per column, inf where the body does not show
  std::vector<Eigen::Vector2d> column_point;
};

bool segment_hits_disc(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
                       double r) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((c - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - c).norm() < r;
}

}  // namespace

std::vector<Detection> detect_bodies(const DepthImage& depth, const IdImage& ids,
                                     const CameraSpec& cam, const CameraIntrinsics& k,
                                     const Pose& robot, std::size_t observer, std::size_t obstacles,
                                     const PerceptionParams& p) {
  auto size_text = [](int w, int h) { return std::to_string(w) + " x " + std::to_string(h); };
  if (depth.width != k.width || depth.height != k.height ||
      depth.pixels.size() != depth.value_count())
    throw std::invalid_argument("detect_bodies: depth image " +
                                size_text(depth.width, depth.height) +
                                " does not match the camera's " + size_text(k.width, k.height));
  if (ids.width != k.width || ids.height != k.height || ids.pixels.size() != ids.value_count())
    throw std::invalid_argument("detect_bodies: id image " + size_text(ids.width, ids.height) +
                                " does not match the camera's " + size_text(k.width, k.height));
  const CameraFrame f = camera_frame(robot, cam);
  const Eigen::Vector2d eye = f.eye.head<2>();
  const std::uint32_t own = robot_body_id(observer);
  const std::size_t bodies = p.robots + obstacles;
  std::vector<BodyPixels> seen(bodies + 1);
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      const std::size_t at = static_cast<std::size_t>(v) * static_cast<std::size_t>(k.width) +
                             static_cast<std::size_t>(u);
      const std::uint32_t id = ids.pixels[at];
      const double z = depth.pixels[at];
      if (id == 0 || id == own || id > bodies || !(z > 0.0)) continue;
      const Eigen::Vector3d w = back_project(f, k, u, v, z);
      BodyPixels& b = seen[id];
      if (b.count++ == 0) {
        b.column_rho.assign(static_cast<std::size_t>(k.width),
                            std::numeric_limits<double>::infinity());
        b.column_point.resize(static_cast<std::size_t>(k.width));
      }
      const double rho = (w.head<2>() - eye).norm();
      if (rho < b.nearest) {
        b.nearest = rho;
        b.nearest_point = w.head<2>();
      }
      const std::size_t col = static_cast<std::size_t>(u);
      if (rho < b.column_rho[col]) {
        b.column_rho[col] = rho;
        b.column_point[col] = w.head<2>();
      }
    }
  }
  std::vector<Detection> out;
  std::vector<Eigen::Vector2d> wall;
  for (std::uint32_t id = 1; id <= bodies; ++id) {
    const BodyPixels& b = seen[id];
    if (b.count < p.min_pixels) continue;
    Detection d;
    d.body = id;
    d.pixels = b.count;
    d.is_obstacle = id > p.robots;
    d.index = static_cast<int>(d.is_obstacle ? id - p.robots - 1 : id - 1);
    wall.clear();
    for (std::size_t col = 0; col < b.column_rho.size(); ++col) {
      if (std::isfinite(b.column_rho[col])) wall.push_back(b.column_point[col]);
    }
    // A fitted circle must hold the camera outside, pass the points (rms 2 cm + 0.5 % of the
    // range: the meshes are polygons) and come no farther than the nearest pixel (nearer where
    // the image's edge or another body cuts the nearest part off).
    auto plausible = [&](const Eigen::Vector2d& c, double r) {
      const double to_eye = (c - eye).norm();
      if (!c.allFinite() || !(to_eye > r) || to_eye - r > b.nearest + 0.02) return false;
      double sq = 0.0;
      for (const Eigen::Vector2d& w : wall) sq += std::pow((w - c).norm() - r, 2);
      return std::sqrt(sq / static_cast<double>(wall.size())) <= 0.02 + 0.005 * b.nearest;
    };
    const Eigen::Vector2d ray = (b.nearest_point - eye) / b.nearest;
    if (!d.is_obstacle) {
      const Eigen::Vector2d guess = b.nearest_point + p.body_radius * ray;
      const Eigen::Vector2d c =
          wall.size() >= 3 ? fit_circle_of_radius(wall, p.body_radius, guess) : guess;
      d.position = plausible(c, p.body_radius) ? c : guess;
    } else {
      Circle c{};
      if (fit_circle(wall, c) && plausible(c.centre, c.radius)) {
        d.position = c.centre;
        d.radius = c.radius;
      } else {
        d.position = b.nearest_point;
      }
    }
    d.range = (d.position - robot.position()).norm();
    d.bearing = bearing(robot, d.position);
    out.push_back(d);
  }
  return out;
}

std::optional<Eigen::Vector2d> tracked_velocity(const Eigen::Vector2d& last,
                                                const Eigen::Vector2d& now, double period,
                                                double top_speed) {
  const Eigen::Vector2d v = (now - last) / period;
  if (!(v.norm() <= 1.5 * top_speed)) return std::nullopt;
  return v;
}

Neighbour to_neighbour(const Detection& d, const Eigen::Vector2d& velocity) {
  return {d.position,   d.is_obstacle ? Eigen::Vector2d::Zero() : velocity, d.radius, 0.0, d.index,
          d.is_obstacle};
}

double PerceptionScore::recall() const {
  return truth_in_view > 0 ? static_cast<double>(found) / static_cast<double>(truth_in_view) : 1.0;
}

double PerceptionScore::recall_unoccluded() const {
  return truth_unoccluded > 0
             ? static_cast<double>(unoccluded_found) / static_cast<double>(truth_unoccluded)
             : 1.0;
}

double PerceptionScore::precision() const {
  return detected_in_view > 0
             ? static_cast<double>(detected_correct) / static_cast<double>(detected_in_view)
             : 1.0;
}

void score_frame(const AvoidanceParams& ap, const Pose& robot, std::size_t observer,
                 const Eigen::Vector2d& eye, const std::vector<TrueBody>& truth,
                 const std::vector<Detection>& detections, PerceptionScore& score) {
  ++score.frames;
  auto is_observer = [&](const TrueBody& t) {
    return !t.is_obstacle && t.index == static_cast<int>(observer);
  };
  auto truly_in_view = [&](const TrueBody& t) {
    Neighbour n;
    n.position = t.position;
    n.radius = t.is_obstacle ? t.radius : 0.0;
    return !is_observer(t) && in_view(ap, robot, n);
  };
  auto estimate_in_view = [&](const Detection& d) {
    return in_view(ap, robot, to_neighbour(d, Eigen::Vector2d::Zero()));
  };
  for (const TrueBody& t : truth) {
    if (!truly_in_view(t)) continue;
    ++score.truth_in_view;
    bool occluded = false;
    for (const TrueBody& o : truth) {
      if (&o == &t || is_observer(o)) continue;
      if (segment_hits_disc(eye, t.position, o.position, o.radius)) {
        occluded = true;
        break;
      }
    }
    const auto d = std::find_if(detections.begin(), detections.end(), [&](const Detection& x) {
      return x.is_obstacle == t.is_obstacle && x.index == t.index;
    });
    const bool found = d != detections.end() && estimate_in_view(*d);
    score.found += found ? 1 : 0;
    if (!occluded) {
      ++score.truth_unoccluded;
      score.unoccluded_found += found ? 1 : 0;
    }
    if (d == detections.end()) continue;
    score.range_error.push_back(std::abs(d->range - (t.position - robot.position()).norm()));
    score.bearing_error.push_back(std::abs(wrap_angle(d->bearing - bearing(robot, t.position))));
    if (t.is_obstacle) score.radius_error.push_back(d->radius - t.radius);
  }
  for (const Detection& d : detections) {
    if (!estimate_in_view(d)) continue;
    ++score.detected_in_view;
    const auto t = std::find_if(truth.begin(), truth.end(), [&](const TrueBody& x) {
      return x.is_obstacle == d.is_obstacle && x.index == d.index;
    });
    if (t != truth.end() && truly_in_view(*t)) ++score.detected_correct;
  }
}

}  // namespace covsim
