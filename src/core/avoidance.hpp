// Pairwise avoidance functions of spec section 3 (paper eqs 12-23), as free functions.
#pragma once

#include <Eigen/Core>

#include "covsim/core/geometry.hpp"
#include "covsim/core/sensing.hpp"

namespace covsim {

/// Safety radius r < detection radius R_d (metres), cone half-angles 0 < beta < alpha
/// (radians). For an obstacle of radius r_o both radii grow by r_o, so that r and R_d bound
/// the distance to its surface (see pair_radii).
struct AvoidanceParams {
  double r = 3.0;
  double R_d = 6.0;
  double alpha = 0.5235987755982988;
  double beta = 0.2617993877991494;
  double k_i = 10.0;  ///< backing-away speed |u_av|, m/s; must satisfy bound (27a)
  /// true: the paper's rule, an obstacle is a neighbour that does not move, so any obstacle
  /// in the cone nearer than R_d (to its surface) makes the robot back away. false: an
  /// obstacle is judged by the distance to its surface along the motion: the speed towards
  /// it, u cos(phi), may not exceed obstacle_gain (gap - r), so a robot can point its cone at
  /// an obstacle and cover the ground beside it, and never comes nearer than r.
  bool obstacles_as_neighbours = false;
  double obstacle_gain = 1.0;  ///< 1/s
  /// Safe mode: the switching strategy and the rear rule guard a covering robot too, under the
  /// safety layer. false: the layer alone, as on supervisor legs. Measured: the strategy's
  /// cases switch a robot at a barrier's edge a few times a second for up to minutes, and
  /// the layer alone covers as fast without it (docs/comparison.md).
  bool strategy_in_safe_mode = false;
  /// m, safe mode with the strategy only: a robot that backs away goes on backing until its
  /// neighbours are this much beyond R_d, instead of turning back to the law the moment one
  /// crosses R_d (0: off). Measured: less chatter, slower coverage of crowded scenes
  /// (docs/comparison.md).
  double hysteresis = 0.0;
  /// s, safe mode with the strategy only: a wedged robot (its backing refused: something is
  /// behind it) stays on the law under the barrier this long before it tries to back away
  /// again, instead of switching between the two a few times a second (0: off). Measured: no
  /// chattering stretch over 10 s in any scene, and slower coverage of the obstacle course.
  double wedge_hold = 0.0;
};

/// r and R_d for one pair; a static obstacle's radius is added to both.
struct PairRadii {
  double r;
  double R_d;
};
inline PairRadii pair_radii(const AvoidanceParams& ap, double obstacle_radius) {
  return {ap.r + obstacle_radius, ap.R_d + obstacle_radius};
}

/// v = (min{0, (d^2 - R_d^2)/(d^2 - r^2)})^2 for d > r, +inf for d <= r.
double avoidance_v(const PairRadii& pr, double d);
/// V = 1 - exp(-v), in [0, 1].
double avoidance_V(const PairRadii& pr, double d);
/// dv/dp_i = Omega p_ij; Omega = 4 (R_d^2 - r^2)(d^2 - R_d^2)/(d^2 - r^2)^3 for r < d < R_d.
double avoidance_Omega(const PairRadii& pr, double d);

/// f(phi) = 2(alpha beta - phi^2)/(beta^2 - phi^2); w = (min{0, f})^2: w > 0 only for
/// beta < |phi| < sqrt(alpha beta).
double avoidance_w(double alpha, double beta, double phi);
double avoidance_W(double alpha, double beta, double phi);
/// dw/dphi = 16 phi beta (alpha - beta)(alpha beta - phi^2)/(beta^2 - phi^2)^3 where w > 0.
double avoidance_dw_dphi(double alpha, double beta, double phi);

/// sigma: 0 for |phi| < beta, linear to 1 at |phi| = alpha, 1 beyond.
double avoidance_sigma(double alpha, double beta, double phi);
/// A = sigma P + (1 - sigma) V with P = V W (eq. 22).
double avoidance_A(const AvoidanceParams& ap, const PairRadii& pr, double d, double phi);

/// Bearing of point pj in the body frame of an agent at qi, wrapped to (-pi, pi].
double bearing(const Pose& qi, const Eigen::Vector2d& pj);

/// Lower bound (27a) on k_i: 3 k_u alpha (C* R)^2 / cos(alpha).
double backing_speed_bound(double k_u, double alpha, double c_star, double R);

/// I / A: the mean over the footprint (area A = alpha R^2) of |dS/ds|, s the displacement
/// along the heading. The integral I is a midpoint quadrature on a polar grid of `radial` x
/// `angular` cells (the midpoint rule in radius skips the integrable singularity at the apex).
double mean_heading_gradient(const SensingParams& sp, int radial = 2000, int angular = 400);

/// The tight bound on k_i (spec section 6): bound (27a) with |dS/ds| <= 1 replaced by its mean
/// over the footprint, 3 k_u alpha (C* R)^2 / cos(alpha) x I / A (about 3.2 k_u for C* = 0.7,
/// R = 6, alpha = pi/6, against 32 k_u for (27a)).
double tight_backing_speed_bound(const SensingParams& sp, double k_u, double c_star);

}  // namespace covsim
