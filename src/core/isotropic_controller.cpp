#include "core/isotropic_controller.hpp"

#include <cmath>
#include <stdexcept>

namespace covsim {

double wrap_to_half_pi(double a) {
  const double w = wrap_angle(a);
  if (w > kPi / 2) return w - kPi;
  if (w <= -kPi / 2) return w + kPi;
  return w;
}

Command isotropic_command(const CoverageParams& cp, const FootprintSums& s, double rho0) {
  if (!(std::hypot(s.a1, s.a2) > 1e-9 * std::abs(s.hS) / rho0)) return {};
  return {cp.k_u * s.a1, cp.k_omega * wrap_to_half_pi(std::atan2(s.a2, s.a1))};
}

IsotropicController::IsotropicController(const PaperControllerParams& p, std::size_t robots)
    : PaperController(p, robots), coverage_(p.coverage), rho0_(disk_radius(p.sensing)) {
  if (p.sensing.shape != FootprintShape::disk)
    throw std::invalid_argument("isotropic controller: sensing.shape must be disk, got cone");
}

Command IsotropicController::coverage_command_of(const FootprintSums& s) const {
  return isotropic_command(coverage_, s, rho0_);
}

}  // namespace covsim
