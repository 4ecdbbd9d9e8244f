#include "covsim/core/avoidance.hpp"

#include <cmath>
#include <limits>

namespace covsim {

double avoidance_v(const PairRadii& pr, double d) {
  if (d <= pr.r) return std::numeric_limits<double>::infinity();
  const double d2 = d * d;
  const double ratio = (d2 - pr.R_d * pr.R_d) / (d2 - pr.r * pr.r);
  const double m = std::min(0.0, ratio);
  return m * m;
}

double avoidance_V(const PairRadii& pr, double d) { return 1.0 - std::exp(-avoidance_v(pr, d)); }

double avoidance_Omega(const PairRadii& pr, double d) {
  if (d <= pr.r || d >= pr.R_d) return 0.0;
  const double d2 = d * d, r2 = pr.r * pr.r, R2 = pr.R_d * pr.R_d;
  const double den = d2 - r2;
  return 4.0 * (R2 - r2) * (d2 - R2) / (den * den * den);
}

namespace {
double f_of(double alpha, double beta, double phi) {
  return 2.0 * (alpha * beta - phi * phi) / (beta * beta - phi * phi);
}
}  // namespace

double avoidance_w(double alpha, double beta, double phi) {
  const double ap = std::abs(phi);
  if (ap <= beta) return 0.0;  // f > 0 there; at |phi| = beta f has a pole and w's limit is 0
  const double m = std::min(0.0, f_of(alpha, beta, phi));
  return m * m;
}

double avoidance_W(double alpha, double beta, double phi) {
  return 1.0 - std::exp(-avoidance_w(alpha, beta, phi));
}

double avoidance_dw_dphi(double alpha, double beta, double phi) {
  if (avoidance_w(alpha, beta, phi) <= 0.0) return 0.0;
  const double den = beta * beta - phi * phi;
  return 16.0 * phi * beta * (alpha - beta) * (alpha * beta - phi * phi) / (den * den * den);
}

double avoidance_sigma(double alpha, double beta, double phi) {
  const double ap = std::abs(phi);
  if (ap < beta) return 0.0;
  if (ap > alpha) return 1.0;
  return (ap - beta) / (alpha - beta);
}

double avoidance_A(const AvoidanceParams& ap, const PairRadii& pr, double d, double phi) {
  const double V = avoidance_V(pr, d);
  const double P = V * avoidance_W(ap.alpha, ap.beta, phi);
  const double s = avoidance_sigma(ap.alpha, ap.beta, phi);
  return s * P + (1.0 - s) * V;
}

double bearing(const Pose& qi, const Eigen::Vector2d& pj) {
  return wrap_angle(std::atan2(pj.y() - qi.y, pj.x() - qi.x) - qi.theta);
}

double backing_speed_bound(double k_u, double alpha, double c_star, double R) {
  const double cr = c_star * R;
  return 3.0 * k_u * alpha * cr * cr / std::cos(alpha);
}

double mean_heading_gradient(const SensingParams& sp, int radial, int angular) {
  // At pose (0, 0, 0) the heading is +x, so dS/ds = dS/dx. Cell (i, j) has area rho drho dphi.
  const Pose origin{0.0, 0.0, 0.0};
  const double drho = sp.R / radial;
  const double dphi = 2.0 * sp.alpha / angular;
  double integral = 0.0;
  for (int i = 0; i < radial; ++i) {
    const double rho = (i + 0.5) * drho;
    double ring = 0.0;
    for (int j = 0; j < angular; ++j) {
      const double phi = -sp.alpha + (j + 0.5) * dphi;
      const Eigen::Vector2d p(rho * std::cos(phi), rho * std::sin(phi));
      ring += std::abs(sensing_with_gradient(sp, origin, p).dS_dq.x());
    }
    integral += ring * rho * drho * dphi;
  }
  return integral / (sp.alpha * sp.R * sp.R);
}

double tight_backing_speed_bound(const SensingParams& sp, double k_u, double c_star) {
  return backing_speed_bound(k_u, sp.alpha, c_star, sp.R) * mean_heading_gradient(sp);
}

}  // namespace covsim
