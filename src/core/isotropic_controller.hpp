// The isotropic baseline (Hussein and Stipanovic 2007): the paper's controller with a disk
// footprint of the cone's area (SensingParams::shape = disk) and H&S's gradient law in place of
// law (11); the switching strategy and the supervisor stay the paper's, so a comparison of the
// two measures the footprint and the law alone.
#pragma once

#include "core/coverage_law.hpp"
#include "core/paper_controller.hpp"

namespace covsim {

/// wrap_angle(a) folded onto (-pi/2, pi/2]: the angle from the heading to the nearer direction
/// of the line at angle a (the robot may drive either way along it).
double wrap_to_half_pi(double a);

/// H&S's point-robot law v = k (a1 e_theta + a2 n_theta) tracked by a unicycle: u = k_u a1 (the
/// law's velocity along the heading, signed, so it may back along the gradient) and
/// omega = k_omega wrap_to_half_pi(atan2(a2, a1)), which turns the heading axis onto the
/// gradient's line. k_omega (s^-1) serves as that heading gain: it is the law's turn gain, 1.0
/// in every scene, which aligns the axis in about a second. No gradient, no command: a gradient
/// below 1e-9 of its scale hS / rho0 (rho0 the disk's radius, m) counts as none, since a robot at
/// rest on its own symmetric coverage has a gradient of rounding noise whose atan2 would turn it
/// at random.
Command isotropic_command(const CoverageParams& cp, const FootprintSums& s, double rho0);

class IsotropicController : public PaperController {
 public:
  /// p.sensing.shape must be disk (the footprint sums the command reads are the disk's).
  IsotropicController(const PaperControllerParams& p, std::size_t robots);

  std::string name() const override { return "isotropic"; }

 private:
  Command coverage_command_of(const FootprintSums& s) const override;

  CoverageParams coverage_;
  double rho0_;  ///< the disk's radius, m
};

}  // namespace covsim
