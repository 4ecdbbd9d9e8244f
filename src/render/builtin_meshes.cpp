#include "covsim/render/builtin_meshes.hpp"

#include <cmath>
#include <cstdint>

#include "covsim/core/geometry.hpp"

namespace covsim::render {
namespace {

void add_prism(TriangleMesh& m, int sides, float r, float z0, float z1,
               const Eigen::Vector3f& colour) {
  auto add = [&](const Eigen::Vector3f& p, const Eigen::Vector3f& n) {
    m.vertices.push_back(p);
    m.normals.push_back(n);
    m.colours.push_back(colour);
    return static_cast<std::uint32_t>(m.vertices.size() - 1);
  };
  const double step = 2 * kPi / sides;
  for (int k = 0; k < sides; ++k) {
    const double a0 = k * step, a1 = (k + 1) * step;
    const Eigen::Vector3f p0(r * static_cast<float>(std::cos(a0)),
                             r * static_cast<float>(std::sin(a0)), 0.0f);
    const Eigen::Vector3f p1(r * static_cast<float>(std::cos(a1)),
                             r * static_cast<float>(std::sin(a1)), 0.0f);
    const Eigen::Vector3f n0(p0.x() / r, p0.y() / r, 0.0f), n1(p1.x() / r, p1.y() / r, 0.0f);
    const Eigen::Vector3f lo(0, 0, z0), hi(0, 0, z1);
    const std::uint32_t a = add(p0 + lo, n0), b = add(p1 + lo, n1), c = add(p1 + hi, n1),
                        e = add(p0 + hi, n0);
    m.indices.insert(m.indices.end(), {a, b, c, a, c, e});
    const std::uint32_t t0 = add(hi, {0, 0, 1}), t1 = add(p0 + hi, {0, 0, 1}),
                        t2 = add(p1 + hi, {0, 0, 1});
    m.indices.insert(m.indices.end(), {t0, t1, t2});
    const std::uint32_t b0 = add(lo, {0, 0, -1}), b1 = add(p1 + lo, {0, 0, -1}),
                        b2 = add(p0 + lo, {0, 0, -1});
    m.indices.insert(m.indices.end(), {b0, b1, b2});
  }
}

void add_box(TriangleMesh& m, const Eigen::Vector3f& lo, const Eigen::Vector3f& hi,
             const Eigen::Vector3f& colour) {
  for (int axis = 0; axis < 3; ++axis) {
    for (int side = 0; side < 2; ++side) {
      Eigen::Vector3f n = Eigen::Vector3f::Zero();
      n[axis] = side == 0 ? -1.0f : 1.0f;
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      const auto base = static_cast<std::uint32_t>(m.vertices.size());
      for (int k = 0; k < 4; ++k) {
        Eigen::Vector3f p;
        p[axis] = side == 0 ? lo[axis] : hi[axis];
        p[u] = (k == 1 || k == 2) ? hi[u] : lo[u];
        p[v] = (k >= 2) ? hi[v] : lo[v];
        m.vertices.push_back(p);
        m.normals.push_back(n);
        m.colours.push_back(colour);
      }
      m.indices.insert(m.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
    }
  }
}

}  // namespace

TriangleMesh default_obstacle_mesh() {
  TriangleMesh m;
  add_prism(m, 32, 1.0f, 0.0f, 1.0f, {0.55f, 0.47f, 0.38f});
  return m;
}

TriangleMesh default_robot_mesh() {
  TriangleMesh m;
  add_prism(m, 24, 0.40f, 0.05f, 0.30f, {0.8f, 0.8f, 0.8f});
  add_box(m, {0.24f, -0.07f, 0.30f}, {0.36f, 0.07f, 0.40f}, {0.05f, 0.05f, 0.05f});
  return m;
}

std::array<float, 12> unit_square() { return {0, 0, 1, 0, 1, 1, 0, 0, 1, 1, 0, 1}; }

void GroundLines::add_segment(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double hw,
                              double z, const Eigen::Vector3f& c) {
  const Eigen::Vector2d ab = b - a;
  const double len = ab.norm();
  if (!(len > 0.0)) return;
  const Eigen::Vector2d d = ab / len * hw, n(-d.y(), d.x());
  const Eigen::Vector2d p0 = a - d - n, p1 = b + d - n, p2 = b + d + n, p3 = a - d + n;
  for (const Eigen::Vector2d* p : {&p0, &p1, &p2, &p0, &p2, &p3}) {
    vertices.insert(vertices.end(), {static_cast<float>(p->x()), static_cast<float>(p->y()),
                                     static_cast<float>(z), c.x(), c.y(), c.z()});
  }
}

void GroundLines::add_closed(const std::vector<Eigen::Vector2d>& points, double hw, double z,
                             const Eigen::Vector3f& c) {
  for (std::size_t k = 0; k < points.size(); ++k)
    add_segment(points[k], points[(k + 1) % points.size()], hw, z, c);
}

void GroundLines::add_waypoint(const Eigen::Vector2d& w, double r, double hw, double z,
                               const Eigen::Vector3f& c) {
  constexpr int kCircle = 16;
  for (int k = 0; k < kCircle; ++k) {
    const double a0 = 2 * kPi * k / kCircle, a1 = 2 * kPi * (k + 1) / kCircle;
    add_segment(w + r * Eigen::Vector2d(std::cos(a0), std::sin(a0)),
                w + r * Eigen::Vector2d(std::cos(a1), std::sin(a1)), hw, z, c);
  }
  const double cr = r * 0.7;
  add_segment(w + Eigen::Vector2d(-cr, -cr), w + Eigen::Vector2d(cr, cr), hw, z, c);
  add_segment(w + Eigen::Vector2d(-cr, cr), w + Eigen::Vector2d(cr, -cr), hw, z, c);
}

}  // namespace covsim::render
